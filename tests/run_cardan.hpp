// Running a cardan binary from a test, as a user would: its exit status and standard error; and
// a file's bytes.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

namespace cardan::testing {

struct RunResult {
  int status;        // the exit status, -1 when it did not exit (a signal)
  std::string err;   // what it wrote to standard error
};

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `binary args` (args: shell words) in `folder`; standard output is dropped, standard error
// kept in folder/stderr.txt and returned.
inline RunResult run_in(const std::filesystem::path& folder, const std::string& binary, const std::string& args) {
  const std::filesystem::path err = folder / "stderr.txt";
  const std::string cmd = "cd '" + folder.string() + "' && '" + binary + "' " + args + " > /dev/null 2> '" + err.string() + "'";
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_file(err)};
}

}  // namespace cardan::testing
