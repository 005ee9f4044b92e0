// A periodic orbit of the strobe map, made exact and judged: Newton's method on P^m(x) = x,
// its Floquet multipliers, and whether it is a rest state.
//
// Newton: the monodromy D = dP^m/dx at x comes from 4N tangent vectors started at the identity
// and integrated with the orbit over m periods (model/variational.hpp, the exact linearised flow),
// and x <- x - (D - I)^+ r with r = P^m(x) - x (periodic coordinates wrapped, docs/basins.md), the
// pseudo-inverse (a complete orthogonal decomposition) so that a neutral direction (a multiplier
// at 1, as a family of orbits has) leaves the step along it at zero instead of blowing it up.
// Iterations stop when the residual no longer halves; the best point is kept, so a refinement can
// only improve on the point the iteration of the map reached.
//
// The multipliers are the eigenvalues of D at the final point: an attracting orbit has all of
// them inside the unit circle, and ln max|mu| / (m T) is its largest Lyapunov exponent (1/s).
//
// Rest: a fixed point of the flow (the joint angles still, the drive turning the chain about its
// axis) is a period-1 orbit that does not move within the period either: its largest distance
// from x over 32 instants of one period is below a tolerance.
#pragma once

#include <complex>
#include <cstdint>
#include <vector>

#include "basins/state_metric.hpp"
#include "basins/strobe_map.hpp"

namespace cardan::basins {

struct RefinedOrbit {
  std::vector<double> point;                        // x, refined
  int period = 1;                                   // m
  double start_residual = 0;                        // |P^m(x) - x| at the point given
  double residual = 0;                              // and at the refined point (StateMetric)
  int newton_steps = 0;                             // accepted
  std::vector<std::complex<double>> multipliers;    // of D at the refined point, by decreasing modulus
  double largest_multiplier = 0;                    // max |mu|
  double exponent = 0;                              // ln max|mu| / (m T), 1/s
  std::int64_t evaluations = 0;
};

// Refines x, a point of a period-m orbit. Throws NumericalError.
RefinedOrbit refine_orbit(const StrobeMap& map, const StateMetric& metric, const std::vector<double>& x, int m);

// The largest distance of the motion from strobe point x over one period (33 instants, both ends).
double motion_in_period(const StrobeMap& map, const StateMetric& metric, const std::vector<double>& x);

}  // namespace cardan::basins
