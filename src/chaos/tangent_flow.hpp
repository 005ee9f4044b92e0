// One orbit and K tangent vectors along it, advanced one drive period at a time: the driver the
// Lyapunov spectrum (lyapunov.hpp) and MEGNO (megno.hpp) share. The state is
//
//   s = (x, v_1, ..., v_K, w, u, p),   x' = F(x, t),   v_j' = J(x, t) v_j   (J = dF/dx, exact),
//
// and w, u, p are MEGNO's quadratures of v_1, counted from a time t0 (zero before it), tau = t - t0:
//
//   w' = (v_1 . v_1') / (v_1 . v_1)  (= d ln|v_1| / dt),   u' = w,   p' = u / tau,
//
// so that, integrating Y's definition (megno.hpp) by parts,
//
//   Y(t) = 2 / tau int_0^tau s w'(s) ds = 2 (w - u / tau),    <Y>(t) = 2 (u - p) / tau.
//
// w' does not change when v_1 is scaled, so renormalising the tangent vectors between periods
// leaves the quadratures exact. The system is integrate/tangent_system.hpp's. The state carries
// sigma (w, u, p), sigma = 2^-7 (exact in binary):
// the quadratures are in the error norm with 128 times x's absolute tolerance (their relative one
// unchanged), as CVODES leaves quadratures out of its error test by default, so they steer the
// step size no more than x does. On the paper's double link at rtol 1e-10 the quadratures then cost
// 3% more steps than the tangent vector alone, where unscaled they cost 11%, and REBOUND's pair
// (y1' = 2 tau w', y2' = y1 / tau, with integrands growing like tau around values that cross zero) 20%.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "integrate/integrate.hpp"
#include "integrate/tangent_system.hpp"
#include "model/dynamics.hpp"

namespace cardan::chaos {

// Told (periods done, periods in all) after each period; the long runs show progress with it.
using Progress = std::function<void(std::int64_t done, std::int64_t total)>;

// K orthonormal vectors of size n, the same on every machine (a fixed seed through mt19937_64's
// specified output, orthonormalised by Householder QR): n x K, column-major.
Eigen::MatrixXd initial_tangents(int n, int K);

namespace detail {

// Integrates `system` from (t, s) to t_next, s in place, and returns the evaluations. An adaptive
// method's first trial step in the next call becomes this run's mean accepted step.
std::int64_t integrate_period(const ExtendedSystem& system, IntegratorSpec& integrator, std::vector<double>& s, double t,
                              double t_next);
// That rule: the integrator's dt after a period [t, t_next] of `stats` on `model`.
void next_first_step(const Model& model, IntegratorSpec& integrator, const RunStats& stats, double t, double t_next);

// Re-orthonormalises the K tangent vectors V (n x K, column-major, in place): V = Q R by
// Householder, V becomes Q with diag R > 0; returns ln R_ii, i = 1..K.
std::vector<double> renormalise_tangents(double* V, int n, int K);

// The state s = (x0, initial_tangents(4N, K), 0, 0, 0) a tangent flow starts from. Throws
// std::invalid_argument for omega = 0 (no drive period), K < 1 or an x0 of the wrong size.
std::vector<double> start_state(const Model& model, const std::vector<double>& x0, int K);

// <Y> from the quadratures q = (w, u, p) counted over tau (0 when tau is not > 0).
double megno_of(const double* q, double tau);

class TangentFlow {
 public:
  // From x0 at t = 0 with the tangent vectors initial_tangents(4N, K), K >= 1.
  TangentFlow(const Model& model, const IntegratorSpec& integrator, const std::vector<double>& x0, int K);

  // Integrates to the end of the next drive period. Throws NumericalError.
  void advance();
  // Re-orthonormalises the tangent vectors (V = Q R, Householder; V becomes Q with diag R > 0) and
  // returns ln R_ii, i = 1..K: how much each direction grew, after the ones before it, since the last call.
  std::vector<double> renormalise();
  // Starts MEGNO's quadratures at the current time (w = u = p = 0 there).
  void start_megno();
  // <Y> since start_megno (0 until a period has passed).
  double megno() const;

  double period() const { return T_; }
  double time() const { return t_; }
  std::int64_t evaluations() const { return evaluations_; }
  std::span<const double> x() const { return {s_.data(), n4_}; }

 private:
  TangentSystem system_;
  IntegratorSpec integrator_;
  std::size_t n4_;
  int K_;
  double T_;
  std::vector<double> s_;
  double t_ = 0;
  std::int64_t n_ = 0;
  std::int64_t evaluations_ = 0;
};

}  // namespace detail

}  // namespace cardan::chaos
