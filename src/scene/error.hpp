// Errors in scene input: where (file, line, column, key path) and what.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace cardan {

// A bad scene value. what() reads `scenes/x.toml:12:3: model.link[1].mass: must be > 0 (got -1)`;
// line and column are 0 when unknown (a missing file, a --set argument), and are then left out.
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string file, std::uint32_t line, std::uint32_t column, std::string key,
             std::string message);

  std::string file;       // scene path as given, or `--set KEY=VALUE` for an override
  std::uint32_t line;     // 1-based, 0 if unknown
  std::uint32_t column;   // 1-based, 0 if unknown
  std::string key;        // toml++ path, e.g. model.link[1].mass; empty for the whole file
  std::string message;    // without the location
};

// `file:line:col: key: message`, leaving out the parts that are unknown.
std::string format_location(const std::string& file, std::uint32_t line, std::uint32_t column,
                            const std::string& key, const std::string& message);

// The prefix that marks nodes created by a --set override (their source path is `--set KEY=VALUE`).
inline constexpr std::string_view override_source_prefix = "--set ";

}  // namespace cardan
