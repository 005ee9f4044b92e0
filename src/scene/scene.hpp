// Scene files: TOML text (+ --set overrides) -> SceneSpec, validated, with file:line:col errors.
//
//   SceneSpec spec = load_scene("scenes/paper.toml", {"model.link[*].stiffness=36"});
//   for (const auto& w : spec.warnings) std::cerr << "warning: " << w << '\n';
//
// Errors are SceneError (scene/error.hpp). toml++ drops source positions when a table is copied:
// pass SceneSpec (and its toml tables) by reference or move it, so later errors keep their lines.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "scene/error.hpp"
#include "scene/spec.hpp"

namespace cardan {

// Integrator names a scene may give in integrator.method (the integrate stage implements them).
inline constexpr std::array<std::string_view, 12> integrator_methods{
    "auto",        "rk4",          "dopri5",      "cash_karp54", "fehlberg78", "bulirsch_stoer",
    "rosenbrock4", "adams_bashforth_moulton",     "verner65",    "verner87",   "verner98", "dop853"};

// Top-level tables read by later stages from SceneSpec::source; the loader only lets them through.
inline constexpr std::array<std::string_view, 4> stage_tables{"camera", "render", "figure", "hashes"};

// Reads and validates a scene file, after applying `overrides` (each `KEY=VALUE`) in order.
SceneSpec load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

// The same for scene text; `name_for_errors` is the file name errors show and the default name.
SceneSpec parse_scene(std::string_view text, const std::filesystem::path& name_for_errors,
                      const std::vector<std::string>& overrides = {});

// Sets one value of a parsed scene: `model.link[0].stiffness=36`, `model.link[*].stiffness=36`,
// `initial.phi=[0.3, 0.1]`, `integrator.method="rk4"` (a bare word is taken as a string, since
// shells eat the quotes). The parent of the key must exist; the key itself may be new.
// Throws SceneError whose file is `--set KEY=VALUE`.
void apply_override(toml::table& root, std::string_view key_eq_value);

// `KEY=VALUE` that sets value i of the sweep (17 significant digits at most, exact round trip).
std::string sweep_override(const SweepSpec& sweep, std::size_t i);

// The scene of sweep value i: the scene re-read with its overrides plus sweep_override(i), and
// without the [sweep] table (so result.sweep is empty and result.source has no "sweep").
SceneSpec sweep_point(const SceneSpec& scene, std::size_t i);

// State column names for n links: phi1, theta1, ..., phiN, thetaN, dphi1, dtheta1, ..., dthetaN
// (the order of the trajectory CSV and of the state vector).
std::vector<std::string> state_columns(std::size_t links);

}  // namespace cardan
