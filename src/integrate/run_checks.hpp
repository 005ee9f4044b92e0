// The checks every run makes, one trajectory each: a non-finite state (x, or an extended state's
// entries beyond it), a link without axial inertia reaching its singular angle, the step budget,
// a step below dt_min. (A singular mass matrix inside a stage is the dynamics' own
// SingularMassMatrix, model/dynamics.hpp.) The scalar stepping loop (integrate.cpp) and every
// lane of an ensemble (ensemble.cpp) run the same checks, so a lane stops where, and with the
// message, a run of its trajectory alone stops. Internal to src/integrate.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "integrate/integrate.hpp"
#include "model/dynamics.hpp"

namespace cardan::detail {

// "phi_2", "theta_1", ... for dof 2, 1, ...
std::string dof_name(int dof);

class RunChecks {
 public:
  RunChecks(const Model& model, const IntegratorSpec& spec);

  // Throws a NumericalError when x (at t) is not finite, or a link without axial inertia
  // (I3 = 0) passed its kinematics' locking angle at +-90 deg since the last state checked.
  void check_state(std::span<const double> x, double t) const;
  // Counts an accepted step; throws when the steps and rejections exceed max_steps.
  void count_step(double t);
  // Throws when a step size dt is below dt_min.
  void check_dt(double t, double dt) const;

  RunStats stats;

 private:
  const Model& model_;
  const IntegratorSpec& spec_;
  std::vector<int> watch_;
  mutable std::vector<double> watch_cos_, watch_t_;  // last checked state's cos and time
};

}  // namespace cardan::detail
