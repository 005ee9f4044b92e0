// Scene text -> spec: plain structs that describe one run, with defaults and units.
// The scene loader (scene.hpp) fills them from TOML; model::compile turns the model part
// into a Model. Nothing here touches TOML except the raw tables kept for outputs, whose
// kind-specific keys are read by the stage that draws them (through scene/table_reader.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace cardan {

enum class Kinematics { gimbal, hooke };

struct LinkSpec {
  double mass = 1.0;                            // kg
  double length = 1.0;                          // L: this joint to the next joint, m
  double com = 0.5;                             // e: this joint to the centre of mass, m
  std::array<double, 3> inertia{0.0, 0.0, 0.0}; // I1, I2, I3 about the centre of mass, link frame
                                                // (axis 3 along the link), kg m^2
  bool inertia_from_cylinder = false;           // inertia = "cylinder": computed from mass, radius, length
  double stiffness = 0.0;                       // k of the joint above this link, N m/rad
  double damping = 0.0;                         // c of the joint above this link, N m s/rad
  double radius = 0.05;                         // m; drawing, and inertia = "cylinder"
};

struct ModelSpec {
  Kinematics kinematics = Kinematics::gimbal;
  double gravity = 9.81;                        // m/s^2, along -X3
  double omega = 0.0;                           // drive speed of the first shaft, rad/s
  double psi0 = 0.0;                            // drive angle at t = 0, rad
  std::string dynamics = "auto";                // "auto", "general" or "closed_form"
  std::vector<LinkSpec> links;                  // top to bottom, at least one
};

struct InitialSpec {                            // one entry per link
  std::vector<double> phi, theta;               // rad
  std::vector<double> dphi, dtheta;             // rad/s
};

struct IntegratorSpec {
  std::string method = "auto";                  // "auto": verner87, or rosenbrock4 for stiff joints
  double rtol = 1e-10;
  double atol = 1e-10;
  double dt = 1e-3;                             // s: fixed step (rk4), first trial step otherwise
  double dt_min = 1e-12;                        // s: smaller accepted steps stop the run
  std::int64_t max_steps = 100'000'000;         // step budget for one run
};

struct SimulationSpec {
  double t_end = 10.0;                          // s
  double sample_dt = 0.1;                       // spacing of trajectory samples, s
};

struct PoincareSpec {
  std::string kind = "strobe";                  // "strobe" or "section"
  std::int64_t periods = 1000;                  // drive periods T = 2 pi / omega to integrate
  std::int64_t transient = 0;                   // leading periods dropped
  double phase = 0.0;                           // t0 = phase * T
  std::string section;                          // state column name, kind = "section"
  double value = 0.0;                           // section value
  std::string direction = "up";                 // "up", "down" or "both"
};

struct SweepSpec {
  std::string key;                              // toml++ path, wildcards allowed: model.link[*].stiffness
  std::vector<double> values;
};

// An [[output]] entry: common keys parsed here, the rest left to the stage of its kind.
struct OutputSpec {
  std::string name;
  std::string kind;                             // "animation", "timeseries", "phase", ...
  toml::table table;                            // the whole entry, with source positions
};

struct SceneSpec {
  std::filesystem::path file;                   // where it came from ("<string>" for inline scenes)
  std::string name;                             // file stem unless [scene] name = "..."
  std::string description;                      // [scene] description, may be empty
  std::string text;                             // the scene text as read, before overrides
  std::vector<std::string> overrides;           // the --set KEY=VALUE arguments applied, in order
  ModelSpec model;
  InitialSpec initial;
  IntegratorSpec integrator;
  SimulationSpec simulation;
  std::optional<PoincareSpec> poincare;
  std::optional<SweepSpec> sweep;
  std::vector<OutputSpec> outputs;
  toml::table source;                           // the scene after --set overrides, for stages that read more
  std::vector<std::string> warnings;            // non-fatal findings (e.g. inertia triangle inequality)
};

}  // namespace cardan
