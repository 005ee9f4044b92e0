// Verner's "most efficient" Runge-Kutta pairs 6(5), 8(7) and 9(8) as odeint controlled steppers
// (try_step on std::vector<double>), with Hairer's standard controller: safety 0.9, step ratio
// within [0.2, 10], exponent 1/(q+1) for the embedded order q, RMS error norm (explicit_rk.hpp).
// Evaluations per accepted step: Verner65 8 (FSAL), Verner87 13, Verner98 16; a rejected step
// reuses its first stage.
#pragma once

#include "integrate/explicit_rk.hpp"
#include "integrate/verner_tableaus.hpp"

namespace cardan::rk {

using Verner65 = EmbeddedRungeKutta<Vern6Tableau>;
using Verner87 = EmbeddedRungeKutta<Vern8Tableau>;
using Verner98 = EmbeddedRungeKutta<Vern9Tableau>;

}  // namespace cardan::rk
