// The numeric scene keys that sweeps, scans and parameter movies step: set on a loaded spec
// directly (no TOML read again per value), with the model's derived values (a "cylinder" inertia)
// recomputed. The loader checks each value once by reading the scene with it (scene.cpp), so
// its errors carry the scene position; here a value is only set.
//
//   model.gravity, model.omega, model.psi0
//   model.link[i].{mass, length, com, stiffness, damping, radius}, model.link[i].inertia[j]
//   initial.{phi, theta, dphi, dtheta}[i]
// where i is a link index or * (every link).
#pragma once

#include <string>
#include <vector>

#include "scene/spec.hpp"

namespace cardan {

class Parameter {
 public:
  // Throws std::invalid_argument naming the keys that can be set when `key` is not one of them
  // or names a link the scene does not have.
  static Parameter resolve(const SceneSpec& scene, const std::string& key);

  const std::string& key() const { return key_; }
  // Sets the value on the model and initial state of a scene point.
  void apply(ModelSpec& model, InitialSpec& initial, double value) const;
  // The value the scene itself gives (of the first link for [*]).
  double value_in(const ModelSpec& model, const InitialSpec& initial) const;

 private:
  enum class Field { gravity, omega, psi0, mass, length, com, stiffness, damping, radius, inertia, phi, theta, dphi, dtheta };
  std::string key_;
  Field field_ = Field::omega;
  int link_ = -1;    // 0-based, -1: every link
  int index_ = 0;    // inertia component
  std::size_t links_ = 0;
};

// A copy of `scene` with each parameter set to its value.
SceneSpec with_parameters(const SceneSpec& scene, const std::vector<Parameter>& parameters,
                          const std::vector<double>& values);

}  // namespace cardan
