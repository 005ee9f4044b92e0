// Scene files: TOML text (+ --set overrides) -> SceneSpec, every key validated, with
// file:line:col errors and a did-you-mean for unknown keys and values.
//
//   SceneSpec spec = load_scene("scenes/paper.toml", {"model.link[*].stiffness=36"});
//   for (const auto& w : spec.warnings) std::cerr << "warning: " << w << '\n';
//
// Errors are SceneError (scene/error.hpp). The spec holds no TOML: it is complete.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "scene/error.hpp"
#include "scene/spec.hpp"

namespace cardan {

// Reads and validates a scene file, after applying `overrides` (each `KEY=VALUE`) in order.
SceneSpec load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

// The same for scene text; `name_for_errors` is the file name errors show and the default name.
SceneSpec parse_scene(std::string_view text, const std::filesystem::path& name_for_errors,
                      const std::vector<std::string>& overrides = {});

// `KEY=VALUE` that sets `value` on `key` (17 significant digits at most, exact round trip).
std::string override_text(const std::string& key, double value);

// The symbol and unit of a scene key for labels, from its last segment: stiffness -> k [N m/rad],
// initial.phi[1] -> \phi_0 [rad].
struct SweepSymbol {
  std::string symbol, unit;   // markup
};
SweepSymbol sweep_symbol(const std::string& key);

// How a figure's axis names the values of a key that sweeps and scans set: the symbol with the
// link it belongs to, the unit, and the factor from the scene's unit to the one drawn (angles
// are drawn in degrees): model.link[*].stiffness -> k [N m/rad]; model.link[1].stiffness -> k_2;
// initial.phi[1] -> \phi_2(0) [deg], scale 180/pi. A key it does not know keeps its text.
struct KeyLabel {
  std::string symbol, unit;   // markup
  double scale = 1;           // drawn value = scale * scene value
};
KeyLabel key_label(const std::string& key);

}  // namespace cardan
