#include "io/version.hpp"

#include <cstdlib>

namespace cardan::io {

std::string version() {
  if (const char* fake = std::getenv("CARDAN_TEST_FAKE_VERSION"); fake && *fake) return fake;
  return std::string(build_version());
}

}  // namespace cardan::io
