// Which cardan made a file: the project version and the git commit it was built from.
#pragma once

#include <string>
#include <string_view>

namespace cardan::io {

// "<project version>+<git describe --always --dirty>", fixed at build time.
std::string_view build_version();

// build_version(), unless the environment variable CARDAN_TEST_FAKE_VERSION is set: the tests
// use it to stand in for another build (files from two builds must not be merged).
std::string version();

}  // namespace cardan::io
