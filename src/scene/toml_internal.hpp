// toml++ helpers shared by the files of src/scene (and only by them: nothing outside this folder
// includes toml++).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <toml++/toml.h>

namespace cardan {

// Where a node or key came from: its own source (a --set argument has no line or column),
// else `fallback_file` with no position.
struct SourceLocation {
  std::string file;
  std::uint32_t line = 0;
  std::uint32_t column = 0;
};
SourceLocation locate(const toml::source_region& region, const std::string& fallback_file);

// A TOML value's type as a message names it: "a string", "an integer", "an array", ...
std::string describe_type(const toml::node& node);

// Sets one value of a parsed scene: `model.link[0].stiffness=36`, `model.link[*].stiffness=36`,
// `initial.phi=[0.3, 0.1]`, `integrator.method="rk4"` (a bare word is taken as a string, since
// shells eat the quotes). The parent of the key must exist; the key itself may be new.
// Throws SceneError whose file is `--set KEY=VALUE`.
void apply_override(toml::table& root, std::string_view key_eq_value);

// The table a TableReader reads.
inline const toml::table& table_of(const void* raw) { return *static_cast<const toml::table*>(raw); }

}  // namespace cardan
