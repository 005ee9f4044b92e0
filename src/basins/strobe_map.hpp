// The scene's stroboscopic map P: x(t_n) -> x(t_{n+1}), t_n = (phase + n) T, T = 2 pi / |omega|,
// phase from the scene's [poincare] table when it is a strobe map (else 0).
//
// The dynamics depend on t only through the drive angle psi_1 = omega t + psi0, so they are
// T-periodic in t and P is the same map at every n. Each iteration is integrated from time 0 on a
// copy of the model whose drive angle is shifted to t_0 (psi0 + 2 pi phase sign(omega)): times
// stay small however many periods a start runs, and a state can be restarted at any strobe time
// without carrying its n. Only the start, given at t = 0 like every scene's, is first carried to
// t_0 on the scene's own model.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "integrate/integrate.hpp"
#include "model/model.hpp"
#include "scene/spec.hpp"

namespace cardan::basins {

class StrobeMap {
 public:
  // The map of a scene's model and integrator; throws std::invalid_argument for omega = 0.
  explicit StrobeMap(const SceneSpec& scene);
  StrobeMap(const ModelSpec& model, const IntegratorSpec& integrator, double phase);

  // The model with time 0 at t_0 (what every iteration integrates).
  const Model& model() const { return shifted_; }
  const IntegratorSpec& integrator() const { return integrator_; }
  double period() const { return T_; }
  double phase() const { return phase_; }

  // The state at t_0 of a start given at t = 0: the start itself when phase = 0.
  std::vector<double> first_point(const std::vector<double>& x0) const;
  // The time of the strobe point i + 1 periods after an iteration's start at time 0: what
  // iterate stops on, and what a chunk of iterations run as an ensemble member stops on.
  double strobe_time(std::int64_t i) const { return static_cast<double>(i + 1) * T_; }
  // Iterates P `count` times from x (at a strobe time), x in place, calling observe(x) after each.
  // Returns the right-hand-side evaluations. Throws NumericalError.
  std::int64_t iterate(std::vector<double>& x, std::int64_t count,
                       const std::function<void(std::span<const double>)>& observe = {}) const;
  // The states at fractions k / per of one period after a strobe point x, k = 0 .. per.
  std::vector<std::vector<double>> within_period(const std::vector<double>& x, int per) const;

 private:
  Model scene_model_, shifted_;
  IntegratorSpec integrator_;
  double T_, phase_;
};

}  // namespace cardan::basins
