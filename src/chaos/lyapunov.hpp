// Lyapunov exponents of an orbit x(t) of the chain, in 1/s:
//
//   lambda_i = lim (1 / t) ln( vol_i(t) / vol_{i-1}(t) ),
//
// vol_i the volume spanned by i tangent vectors under the linearised flow v' = J(x, t) v.
// Benettin's method: K tangent vectors (1 <= K <= 4N) integrated with the orbit (exact J,
// model/variational.hpp), re-orthonormalised by Householder QR, V = Q R, once per drive period
// T = 2 pi / |omega|, and lambda_i(t) = (1 / (t - t0)) sum ln|R_ii| over the periods counted since t0.
// The exponents come in the QR's column order, which is descending once they have converged.
// Undamped, the flow preserves phase volume, so the full spectrum (K = 4N) sums to 0 and comes in
// +- pairs; with damping it sums to -<tr(M^-1 C)> along the orbit; an autonomous flow has a 0
// exponent (along the orbit); the stroboscopic map's exponents are T times the flow's (docs/chaos.md).
//
// The largest exponent again from two trajectories a distance d0 apart, integrated as one system
// (the same steps for both, so their truncation errors cancel in the difference), the
// neighbour put back at distance d0 along the difference after every period: a cross-check that
// uses no tangent dynamics.
#pragma once

#include <cstdint>
#include <vector>

#include "chaos/tangent_flow.hpp"
#include "integrate/integrate.hpp"
#include "model/model.hpp"

namespace cardan::chaos {

struct Spectrum {
  std::vector<double> exponents;               // lambda_1 .. lambda_K, 1/s
  std::vector<std::vector<double>> running;    // per counted period: t (s, from 0), lambda_1 .. lambda_K over [t0, t]
  double megno = 0;                            // <Y> of the first tangent vector over [t0, t] (megno.hpp)
  double time = 0;                             // s averaged over, t - t0
  std::int64_t periods = 0;                    // counted
  std::int64_t evaluations = 0;                // of (F, J V), the transient's too
  std::vector<double> state;                   // x at the end, t = (transient + periods) T
};

// The first K exponents of the orbit from x0 at t = 0: `transient` drive periods first (the
// tangent vectors align, nothing is counted), then `periods` counted, t0 = transient T. Throws
// NumericalError, and std::invalid_argument for K outside 1 .. 4N, periods < 1, transient < 0 or
// omega = 0.
Spectrum lyapunov_spectrum(const Model& model, const IntegratorSpec& integrator, const std::vector<double>& x0, int K,
                           std::int64_t periods, std::int64_t transient, const Progress& progress = {});

struct TwoTrajectory {
  double largest = 0;                          // 1/s
  std::vector<double> running;                 // lambda_1 over [t0, t] at the end of each counted period
  double time = 0;                             // s averaged over
  std::int64_t evaluations = 0;                // of the pair (two F each)
};

// The largest exponent from the orbit of x0 and a neighbour d0 away (along initial_tangents(4N, 1)),
// with the same transient and count as lyapunov_spectrum. Throws as it does, and for d0 <= 0.
TwoTrajectory largest_two_trajectory(const Model& model, const IntegratorSpec& integrator, const std::vector<double>& x0,
                                     std::int64_t periods, std::int64_t transient, double d0 = 1e-8,
                                     const Progress& progress = {});

}  // namespace cardan::chaos
