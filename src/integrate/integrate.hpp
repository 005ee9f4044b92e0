// Integration of a Model with Boost.Odeint steppers chosen by name, in a stepping loop cardan
// owns: samples are taken at exactly the requested times (dense output or steps cut to land on
// them), and non-finite states, step-size underflow, singular mass matrices and an exceeded
// step budget stop the run with a NumericalError naming the time, the link and the cause.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/model.hpp"
#include "model/numerical_error.hpp"
#include "scene/spec.hpp"

namespace cardan {

struct RunStats {
  std::int64_t steps = 0;       // accepted steps
  std::int64_t rejected = 0;    // rejected trial steps
  std::int64_t rhs_evals = 0;   // right-hand-side evaluations
  double seconds = 0;           // wall time of the run
};

// Observer: called at each requested time with the state x = (q, q') there.
using Observer = std::function<void(double t, std::span<const double> x)>;

// The state x0 = (q, q') of a scene's [initial] table.
std::vector<double> initial_state(const Model& model, const InitialSpec& initial);

// Integrates from (t0, x0) and calls observe at each time of `times` (ascending, >= t0) exactly.
RunStats integrate_at(const Model& model, const IntegratorSpec& integrator, std::vector<double> x0,
                      double t0, std::span<const double> times, const Observer& observe);

// Same, for times generated on the fly (long strobe runs): time(i) for i = 0 .. count-1.
RunStats integrate_at(const Model& model, const IntegratorSpec& integrator, std::vector<double> x0,
                      double t0, std::int64_t count, const std::function<double(std::int64_t)>& time,
                      const Observer& observe);


// A system whose state extends a Model's x = (q, q') (its first 4N entries) with more entries:
// tangent vectors (model/variational.hpp), quadratures along the motion (src/chaos). The stepping
// loop checks, counts and controls the whole state as it does x alone.
class ExtendedSystem {
 public:
  virtual ~ExtendedSystem() = default;
  virtual const Model& model() const = 0;
  // Entries of the state, x first.
  virtual std::size_t state_size() const = 0;
  // ds/dt at (s, t): one evaluation. May throw SingularMassMatrix.
  virtual void rhs(const double* s, double* ds, double t) const = 0;
};

// integrate_at for an extended system: from (t0, s0), observe gets the whole state at time(i).
RunStats integrate_extended_at(const ExtendedSystem& system, const IntegratorSpec& integrator, std::vector<double> s0,
                               double t0, std::int64_t count, const std::function<double(std::int64_t)>& time,
                               const Observer& observe);

// The method "auto" stands for on this model: rosenbrock4 when a joint is stiff (its spring
// frequency sqrt(k / J) above 300 rad/s, J = I1 + m e^2 of the link below), else verner87, which
// needs the fewest evaluations for errors of 1e-6 .. 1e-10 rad in `cardan bench` (README).
Method resolve_method(const Model& model, Method method);

}  // namespace cardan
