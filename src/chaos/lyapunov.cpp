// Benettin's method and the two-trajectory estimate (lyapunov.hpp).
//
// Spectrum: per drive period, the tangent flow (tangent_flow.hpp) integrates x and V = (v_1..v_K)
// over [n T, (n + 1) T], then V = Q R (Householder) and V <- Q; once counting, S_i += ln|R_ii| and
// lambda_i = S_i / (t - t0). MEGNO's quadratures of v_1 run along at the cost of two dot products
// an evaluation (Q's first column is v_1 / |v_1|, and MEGNO does not see the scale).
//
// Two trajectories: the state (x, y), y = x + d0 u, integrated as one system of twice the size
// (y's steps are x's, so their truncation errors nearly cancel in y - x, which a separate run of
// y would not give: there the two errors, up to rtol, would swamp d0 = 1e-8); per period
// d = |y - x|, S += ln(d / d0) once counting, y <- x + d0 (y - x) / d; lambda_1 = S / (t - t0).
#include "chaos/lyapunov.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "integrate/poincare.hpp"
#include "model/dynamics.hpp"

namespace cardan::chaos {

namespace {

void check_counts(std::int64_t periods, std::int64_t transient) {
  if (periods < 1) throw std::invalid_argument("Lyapunov exponents: periods must be >= 1 (got " + std::to_string(periods) + ")");
  if (transient < 0)
    throw std::invalid_argument("Lyapunov exponents: transient must be >= 0 (got " + std::to_string(transient) + ")");
}

// (x, y) -> (F(x, t), F(y, t)): two copies of the chain on one step sequence.
class TwinSystem final : public ExtendedSystem {
 public:
  explicit TwinSystem(const Model& model) : dyn_(model) {}
  const Model& model() const override { return dyn_.model(); }
  std::size_t state_size() const override { return 2 * static_cast<std::size_t>(dyn_.model().state_size()); }
  void rhs(const double* s, double* ds, double t) const override {
    const int n = dyn_.model().state_size(), dofs = dyn_.model().dofs();
    for (int h = 0; h < 2 * n; h += n) {
      for (int i = 0; i < dofs; ++i) ds[h + i] = s[h + dofs + i];
      dyn_.accelerations(s + h, s + h + dofs, t, ds + h + dofs);
    }
  }

 private:
  Dynamics dyn_;
};

}  // namespace

Spectrum lyapunov_spectrum(const Model& model, const IntegratorSpec& integrator, const std::vector<double>& x0, int K,
                           std::int64_t periods, std::int64_t transient, const Progress& progress) {
  const int n = model.state_size();
  if (K < 1 || K > n)
    throw std::invalid_argument("Lyapunov exponents: K = " + std::to_string(K) + " tangent vectors, but a chain of " +
                                std::to_string(model.links()) + " link(s) has 1 .. " + std::to_string(n));
  check_counts(periods, transient);
  detail::TangentFlow flow(model, integrator, x0, K);
  const std::int64_t total = transient + periods;
  std::vector<double> sums(static_cast<std::size_t>(K), 0.0);
  Spectrum out;
  out.running.reserve(static_cast<std::size_t>(periods));
  for (std::int64_t p = 0; p < total; ++p) {
    if (p == transient) flow.start_megno();
    flow.advance();
    const std::vector<double> log_r = flow.renormalise();
    if (p >= transient) {
      const double tau = static_cast<double>(p + 1 - transient) * flow.period();
      std::vector<double> row{flow.time()};
      for (int i = 0; i < K; ++i) {
        sums[static_cast<std::size_t>(i)] += log_r[static_cast<std::size_t>(i)];
        row.push_back(sums[static_cast<std::size_t>(i)] / tau);
      }
      out.running.push_back(std::move(row));
    }
    if (progress) progress(p + 1, total);
  }
  out.exponents.assign(out.running.back().begin() + 1, out.running.back().end());
  out.megno = flow.megno();
  out.time = static_cast<double>(periods) * flow.period();
  out.periods = periods;
  out.evaluations = flow.evaluations();
  out.state.assign(flow.x().begin(), flow.x().end());
  return out;
}

TwoTrajectory largest_two_trajectory(const Model& model, const IntegratorSpec& integrator, const std::vector<double>& x0,
                                     std::int64_t periods, std::int64_t transient, double d0, const Progress& progress) {
  check_counts(periods, transient);
  if (!(d0 > 0)) throw std::invalid_argument("Lyapunov exponents: the two trajectories' distance d0 must be > 0");
  if (model.omega == 0.0)
    throw std::invalid_argument("chaos indicators renormalise once per drive period T = 2 pi / |omega|: model.omega must not be 0");
  const std::size_t n = static_cast<std::size_t>(model.state_size());
  if (x0.size() != n) throw std::invalid_argument("Lyapunov exponents: the state has the wrong size");
  const double T = drive_period(model);
  const TwinSystem twin(model);
  const Eigen::MatrixXd u = initial_tangents(static_cast<int>(n), 1);
  std::vector<double> s(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    s[i] = x0[i];
    s[n + i] = x0[i] + d0 * u(static_cast<Eigen::Index>(i), 0);
  }
  IntegratorSpec spec = integrator;
  const std::int64_t total = transient + periods;
  double sum = 0, t = 0;
  TwoTrajectory out;
  for (std::int64_t p = 0; p < total; ++p) {
    const double t_next = static_cast<double>(p + 1) * T;
    out.evaluations += detail::integrate_period(twin, spec, s, t, t_next);
    t = t_next;
    double dd = 0;
    for (std::size_t i = 0; i < n; ++i) dd += (s[n + i] - s[i]) * (s[n + i] - s[i]);
    const double d = std::sqrt(dd);
    if (!(d > 0)) throw std::runtime_error("Lyapunov exponents: the two trajectories met (distance 0) at t = " + std::to_string(t) + " s");
    if (p >= transient) {
      sum += std::log(d / d0);
      out.running.push_back(sum / (static_cast<double>(p + 1 - transient) * T));
    }
    for (std::size_t i = 0; i < n; ++i) s[n + i] = s[i] + d0 / d * (s[n + i] - s[i]);
    if (progress) progress(p + 1, total);
  }
  out.time = static_cast<double>(periods) * T;
  out.largest = sum / out.time;
  return out;
}

}  // namespace cardan::chaos
