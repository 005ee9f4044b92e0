// Small pieces every subcommand shares.
#pragma once

#include <cstdio>
#include <string>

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

// A JSON string literal for `s` (UTF-8 passed through, control characters escaped).
inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out + "\"";
}

}  // namespace cardan::app
