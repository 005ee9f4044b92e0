// The period-by-period driver of tangent_flow.hpp.
//
// Each period [n T, (n + 1) T], T = 2 pi / |omega|, is one integration (integrate_extended_at) from
// the state the last one left, renormalised by the caller in between, so every method and its
// error control run unchanged on the whole state s (x, the tangent vectors and the quadratures
// all in the error norm). A restart would begin with the scene's first trial step dt; an adaptive
// method starts each period with the mean accepted step of the one before instead, which it
// accepts or adjusts in a step or two. Fixed-step methods keep their dt (it is their grid).
#include "chaos/tangent_flow.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/QR>

#include "integrate/methods.hpp"
#include "integrate/poincare.hpp"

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

namespace {
constexpr double kQuadratureScale = 0x1p-7;  // sigma of tangent_flow.hpp
}  // namespace

std::int64_t integrate_period(const ExtendedSystem& system, IntegratorSpec& integrator, std::vector<double>& s, double t,
                              double t_next) {
  const std::function<double(std::int64_t)> at = [&](std::int64_t) { return t_next; };
  const RunStats st = integrate_extended_at(system, integrator, s, t, 1, at, [&](double, std::span<const double> end) {
    std::copy(end.begin(), end.end(), s.begin());
  });
  const MethodKind kind = method_info(resolve_method(system.model(), integrator.method)).kind;
  if (kind != MethodKind::fixed_step && st.steps > 0) integrator.dt = (t_next - t) / static_cast<double>(st.steps);
  return st.rhs_evals;
}

TangentFlow::System::System(const Model& model, int K_) : K(K_), dyn_(model) {}

std::size_t TangentFlow::System::state_size() const {
  return static_cast<std::size_t>(dyn_.model().state_size()) * (1 + static_cast<std::size_t>(K)) + 3;
}

void TangentFlow::System::rhs(const double* s, double* ds, double t) const {
  const int n = dyn_.model().state_size();
  dyn_.tangent(s, t, s + n, K, ds, ds + n);
  const std::size_t m = static_cast<std::size_t>(n) * (1 + static_cast<std::size_t>(K));
  if (!counting) {
    ds[m] = ds[m + 1] = ds[m + 2] = 0.0;
    return;
  }
  const double* v = s + n;
  const double* dv = ds + n;
  double vdv = 0, vv = 0;
  for (int i = 0; i < n; ++i) {
    vdv += v[i] * dv[i];
    vv += v[i] * v[i];
  }
  const double tau = t - t0;
  ds[m] = kQuadratureScale * vdv / vv;
  ds[m + 1] = s[m];
  ds[m + 2] = tau > 0 ? s[m + 1] / tau : 0.0;
}

TangentFlow::TangentFlow(const Model& model, const IntegratorSpec& integrator, const std::vector<double>& x0, int K)
    : system_(model, K), integrator_(integrator), n4_(static_cast<std::size_t>(model.state_size())), K_(K) {
  if (model.omega == 0.0)
    throw std::invalid_argument("chaos indicators renormalise once per drive period T = 2 pi / |omega|: model.omega must not be 0");
  T_ = drive_period(model);
  if (K < 1) throw std::invalid_argument("tangent flow: K must be >= 1");
  if (x0.size() != n4_) throw std::invalid_argument("tangent flow: the state has the wrong size");
  s_.assign(system_.state_size(), 0.0);
  std::copy(x0.begin(), x0.end(), s_.begin());
  const Eigen::MatrixXd V = initial_tangents(static_cast<int>(n4_), K);
  std::copy(V.data(), V.data() + V.size(), s_.begin() + static_cast<std::ptrdiff_t>(n4_));
}

void TangentFlow::advance() {
  const double t_next = static_cast<double>(n_ + 1) * T_;
  evaluations_ += integrate_period(system_, integrator_, s_, t_, t_next);
  t_ = t_next;
  ++n_;
}

std::vector<double> TangentFlow::renormalise() {
  Eigen::Map<Eigen::MatrixXd> V(s_.data() + n4_, static_cast<Eigen::Index>(n4_), K_);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(V);
  std::vector<double> log_r(static_cast<std::size_t>(K_));
  Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n4_), K_);
  for (int j = 0; j < K_; ++j) {
    const double r = qr.matrixQR()(j, j);
    log_r[static_cast<std::size_t>(j)] = std::log(std::abs(r));
    if (r < 0) Q.col(j) = -Q.col(j);
  }
  V = Q;
  return log_r;
}

void TangentFlow::start_megno() {
  system_.counting = true;
  system_.t0 = t_;
  const auto q = s_.begin() + static_cast<std::ptrdiff_t>(n4_ * (1 + static_cast<std::size_t>(K_)));
  std::fill(q, q + 3, 0.0);
}

double TangentFlow::megno() const {
  const double tau = t_ - system_.t0;
  if (!system_.counting || !(tau > 0)) return 0.0;
  const std::size_t m = n4_ * (1 + static_cast<std::size_t>(K_));
  return 2 * (s_[m + 1] - s_[m + 2]) / (kQuadratureScale * tau);
}

}  // namespace detail

}  // namespace cardan::chaos
