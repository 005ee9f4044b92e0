// The version of cardan, for `cardan --version` and for records of what made a file: the project
// version of the top-level CMakeLists.txt and `git describe --always --dirty` of the source tree,
// taken at every build (cmake/version.cmake rewrites the generated version.cpp only when it changes,
// so an unchanged tree rebuilds nothing).
//
// Usage:
//   std::printf("cardan %s\n", cardan::version_string().c_str());   // "cardan 0.1.0 (git fb292ea-dirty)"
#pragma once

#include <string>

namespace cardan {

// PROJECT_VERSION, e.g. "0.1.0".
const char* project_version();

// `git describe --always --dirty` at build time, e.g. "fb292ea-dirty"; "" when built outside a git
// checkout or without git.
const char* git_describe();

// "0.1.0 (git fb292ea-dirty)", or "0.1.0" without a git description.
std::string version_string();

}  // namespace cardan
