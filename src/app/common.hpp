// Small pieces every subcommand shares.
#pragma once

#include <cstdio>

#include <unistd.h>

#include "scene/spec.hpp"

namespace cardan::app {

// Scene warnings go to stderr unless quiet.
inline void print_warnings(const SceneSpec& spec, bool quiet) {
  if (quiet) return;
  for (const auto& w : spec.warnings) std::fprintf(stderr, "cardan: warning: %s\n", w.c_str());
}

// Progress goes to stderr only when it is a terminal.
inline bool isatty_stderr() { return ::isatty(2) != 0; }

}  // namespace cardan::app
