// The period-by-period driver of tangent_flow.hpp.
//
// Each period [n T, (n + 1) T], T = 2 pi / |omega|, is one integration (integrate_extended_at) from
// the state the last one left, renormalised by the caller in between, so every method and its
// error control run unchanged on the whole state s (x, the tangent vectors and the quadratures
// all in the error norm). A restart would begin with the scene's first trial step dt; an adaptive
// method starts each period with the mean accepted step of the one before instead, which it
// accepts or adjusts in a step or two. Fixed-step methods keep their dt (it is their grid).
#include "chaos/tangent_flow.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/QR>

#include "integrate/methods.hpp"
#include "integrate/poincare.hpp"
#include "model/variational.hpp"

namespace cardan::chaos {

Eigen::MatrixXd initial_tangents(int n, int K) {
  std::mt19937_64 bits(20260101);
  Eigen::MatrixXd A(n, K);
  // Uniform in [-1, 1) from the top 53 bits: the same numbers wherever mt19937_64 is the standard's.
  for (int j = 0; j < K; ++j)
    for (int i = 0; i < n; ++i) A(i, j) = static_cast<double>(bits() >> 11) * 0x1p-52 - 1.0;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, K);
  for (int j = 0; j < K; ++j)
    if (qr.matrixQR()(j, j) < 0) Q.col(j) = -Q.col(j);
  return Q;
}

namespace detail {

std::int64_t integrate_period(const ExtendedSystem& system, IntegratorSpec& integrator, std::vector<double>& s, double t,
                              double t_next) {
  const std::function<double(std::int64_t)> at = [&](std::int64_t) { return t_next; };
  const RunStats st = integrate_extended_at(system, integrator, s, t, 1, at, [&](double, std::span<const double> end) {
    std::copy(end.begin(), end.end(), s.begin());
  });
  next_first_step(system.model(), integrator, st, t, t_next);
  return st.rhs_evals;
}

void next_first_step(const Model& model, IntegratorSpec& integrator, const RunStats& stats, double t, double t_next) {
  const MethodKind kind = method_info(resolve_method(model, integrator.method)).kind;
  if (kind != MethodKind::fixed_step && stats.steps > 0) integrator.dt = (t_next - t) / static_cast<double>(stats.steps);
}

std::vector<double> renormalise_tangents(double* data, int n, int K) {
  Eigen::Map<Eigen::MatrixXd> V(data, n, K);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(V);
  std::vector<double> log_r(static_cast<std::size_t>(K));
  Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, K);
  for (int j = 0; j < K; ++j) {
    const double r = qr.matrixQR()(j, j);
    log_r[static_cast<std::size_t>(j)] = std::log(std::abs(r));
    if (r < 0) Q.col(j) = -Q.col(j);
  }
  V = Q;
  return log_r;
}

double megno_of(const double* q, double tau) {
  if (!(tau > 0)) return 0.0;
  return 2 * (q[1] - q[2]) / (kQuadratureScale * tau);
}

std::vector<double> start_state(const Model& model, const std::vector<double>& x0, int K) {
  if (model.omega == 0.0)
    throw std::invalid_argument("chaos indicators renormalise once per drive period T = 2 pi / |omega|: model.omega must not be 0");
  if (K < 1) throw std::invalid_argument("tangent flow: K must be >= 1");
  const std::size_t n4 = static_cast<std::size_t>(model.state_size());
  if (x0.size() != n4) throw std::invalid_argument("tangent flow: the state has the wrong size");
  std::vector<double> s(tangent_state_size(model, K), 0.0);
  std::copy(x0.begin(), x0.end(), s.begin());
  const Eigen::MatrixXd V = initial_tangents(static_cast<int>(n4), K);
  std::copy(V.data(), V.data() + V.size(), s.begin() + static_cast<std::ptrdiff_t>(n4));
  return s;
}

// (The system is made before start_state checks K, so it gets at least one vector.)
TangentFlow::TangentFlow(const Model& model, const IntegratorSpec& integrator, const std::vector<double>& x0, int K)
    : system_(model, TangentSpec{std::max(K, 1), false, 0.0}), integrator_(integrator),
      n4_(static_cast<std::size_t>(model.state_size())), K_(K), s_(start_state(model, x0, K)) {
  T_ = drive_period(model);
}

void TangentFlow::advance() {
  const double t_next = static_cast<double>(n_ + 1) * T_;
  evaluations_ += integrate_period(system_, integrator_, s_, t_, t_next);
  t_ = t_next;
  ++n_;
}

std::vector<double> TangentFlow::renormalise() {
  return renormalise_tangents(s_.data() + n4_, static_cast<int>(n4_), K_);
}

void TangentFlow::start_megno() {
  system_.spec.counting = true;
  system_.spec.t0 = t_;
  const auto q = s_.begin() + static_cast<std::ptrdiff_t>(n4_ * (1 + static_cast<std::size_t>(K_)));
  std::fill(q, q + 3, 0.0);
}

double TangentFlow::megno() const {
  if (!system_.spec.counting) return 0.0;
  return megno_of(s_.data() + n4_ * (1 + static_cast<std::size_t>(K_)), t_ - system_.spec.t0);
}

}  // namespace detail

}  // namespace cardan::chaos
