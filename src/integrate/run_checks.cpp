#include "integrate/run_checks.hpp"

#include <cmath>
#include <cstdio>

namespace cardan::detail {

std::string dof_name(int dof) {
  return std::string(dof % 2 == 0 ? "phi_" : "theta_") + std::to_string(dof / 2 + 1);
}

RunChecks::RunChecks(const Model& model, const IntegratorSpec& spec) : model_(model), spec_(spec) {
  // A link with no inertia about its own axis (I3 = 0) makes M singular where the joint's
  // other angle turns it about that axis: the kinematics' locking angle at +-90 deg (phi for
  // gimbal, theta for hooke). Steps may jump over the exact point, so watch cos of that angle
  // change sign.
  for (int i = 0; i < model.links(); ++i) {
    if (model.link[i].inertia.z() == 0.0 && model.link[i].com > 0.0) {
      watch_.push_back(dof_of(model.joint->locking, i));
    }
  }
  watch_cos_.assign(watch_.size(), 0.0);
  watch_t_.assign(watch_.size(), std::nan(""));
}

void RunChecks::check_state(std::span<const double> x, double t) const {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      const int dofs = model_.dofs();
      if (static_cast<int>(i) >= 2 * dofs) {
        throw NumericalError(t, 0,
                             "the extended state became non-finite (entry " + std::to_string(i) +
                                 ", a tangent vector or quadrature beyond x, is " + std::to_string(x[i]) + ")",
                             "the linearised flow outgrew the double range between renormalisations, or the "
                             "step-size control lost it: tighten rtol");
      }
      const int dof = static_cast<int>(i) % dofs;
      const std::string name = std::string(static_cast<int>(i) >= dofs ? "d" : "").append(dof_name(dof));
      throw NumericalError(t, dof / 2 + 1, "the state became non-finite (" + name + " is " + std::to_string(x[i]) + ")",
                           "the step-size control lost the solution: tighten rtol, or use method = \"rosenbrock4\" "
                           "if a joint is stiff");
    }
  }
  for (std::size_t w = 0; w < watch_.size(); ++w) {
    const double c = std::cos(x[watch_[w]]);
    if (watch_t_[w] == watch_t_[w] && (c >= 0) != (watch_cos_[w] >= 0)) {
      const int dof = watch_[w], link = dof / 2 + 1;
      // Between the two states, where cos of the angle (linearly interpolated) is zero.
      const double t_cross = watch_t_[w] + (t - watch_t_[w]) * watch_cos_[w] / (watch_cos_[w] - c);
      throw NumericalError(t_cross, link,
                           "singular mass matrix: " + dof_name(dof) + " reached +-90 deg, where " +
                               dof_name(dof ^ 1) + " no longer moves the chain",
                           "link " + std::to_string(link) +
                               " has zero inertia about its own axis (I3 = 0), so this is a true singularity of the "
                               "model, not of the integrator. Give the link its inertia (e.g. inertia = \"cylinder\")");
    }
    watch_cos_[w] = c;
    watch_t_[w] = t;
  }
}

void RunChecks::count_step(double t) {
  if (++stats.steps + stats.rejected > spec_.max_steps) {
    throw NumericalError(t, 0, "step budget exceeded: " + std::to_string(spec_.max_steps) + " steps",
                         "raise integrator.max_steps, or loosen rtol/atol");
  }
}

void RunChecks::check_dt(double t, double dt) const {
  if (!(std::abs(dt) >= spec_.dt_min)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "step size underflow: dt = %.3g s is below integrator.dt_min = %.3g s", dt,
                  spec_.dt_min);
    throw NumericalError(t, 0, buf,
                         "the solution changes faster than the tolerance can follow: a stiff joint (try method = "
                         "\"rosenbrock4\"), or a singular configuration");
  }
}

}  // namespace cardan::detail
