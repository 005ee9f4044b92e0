// Scratch folders for tests: work_dir(prefix, name) is a fresh, empty folder
// <tmp>/<prefix>_<pid>/<name>; the <prefix>_<pid> folder is removed when the test program exits,
// so parallel ctest runs (one process per test) never share one.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

namespace cardan::testing {

inline std::filesystem::path work_dir(const std::string& prefix, const std::string& name) {
  struct Root {
    std::filesystem::path path;
    ~Root() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Root root{std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()))};
  std::filesystem::path dir = root.path / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace cardan::testing
