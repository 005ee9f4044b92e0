#include "basins/periodic_orbit.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "integrate/integrate.hpp"
#include "model/variational.hpp"

namespace cardan::basins {

namespace {

// x and 4N tangent vectors behind the integrator's extended-system interface.
class Monodromy final : public ExtendedSystem {
 public:
  explicit Monodromy(const Model& model) : var_(model, model.state_size()) {}
  const Model& model() const override { return var_.model(); }
  std::size_t state_size() const override { return static_cast<std::size_t>(var_.state_size()); }
  void rhs(const double* s, double* ds, double t) const override {
    const int n = var_.model().state_size();
    var_.dynamics().tangent(s, t, s + n, n, ds, ds + n);
  }

 private:
  Variational var_;
};

struct Step {
  std::vector<double> image;   // P^m(x)
  Eigen::MatrixXd D;           // dP^m/dx
  std::int64_t evaluations = 0;
};

// P^m(x) and its derivative, integrated as one system from time 0 to m T.
Step monodromy(const StrobeMap& map, const std::vector<double>& x, int m) {
  const int n = static_cast<int>(x.size());
  Monodromy system(map.model());
  std::vector<double> s(x);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  s.insert(s.end(), I.data(), I.data() + static_cast<std::ptrdiff_t>(n) * n);
  const double t_end = m * map.period();
  Step out;
  const RunStats st = integrate_extended_at(system, map.integrator(), s, 0.0, 1, [t_end](std::int64_t) { return t_end; },
                                            [&](double, std::span<const double> end) {
                                              out.image.assign(end.begin(), end.begin() + n);
                                              out.D = Eigen::Map<const Eigen::MatrixXd>(end.data() + n, n, n);
                                            });
  out.evaluations = st.rhs_evals;
  return out;
}

}  // namespace

RefinedOrbit refine_orbit(const StrobeMap& map, const StateMetric& metric, const std::vector<double>& x0, int m) {
  RefinedOrbit out;
  out.period = m;
  const int n = static_cast<int>(x0.size());
  std::vector<double> x = x0;
  Step step = monodromy(map, x, m);
  out.evaluations += step.evaluations;
  double residual = metric.distance(x, step.image);
  out.start_residual = residual;
  std::vector<double> best = x;
  Step best_step = step;
  double best_residual = residual;
  for (int it = 0; it < 12 && best_residual > 0; ++it) {
    const std::vector<double> r = metric.difference(x, step.image);
    const Eigen::Map<const Eigen::VectorXd> rv(r.data(), n);
    const Eigen::MatrixXd A = step.D - Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd dx = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(A).solve(-rv);
    std::vector<double> y(x);
    for (int j = 0; j < n; ++j) y[static_cast<std::size_t>(j)] += dx(j);
    Step next = monodromy(map, y, m);
    out.evaluations += next.evaluations;
    const double next_residual = metric.distance(y, next.image);
    if (!(next_residual < 0.5 * best_residual)) {
      if (next_residual < best_residual) best = y, best_step = next, best_residual = next_residual, ++out.newton_steps;
      break;
    }
    best = y;
    best_step = next;
    best_residual = next_residual;
    ++out.newton_steps;
    x = std::move(y);
    step = std::move(next);
  }
  out.point = best;
  out.residual = best_residual;
  const Eigen::VectorXcd mu = Eigen::EigenSolver<Eigen::MatrixXd>(best_step.D, false).eigenvalues();
  for (int j = 0; j < n; ++j) out.multipliers.push_back(mu(j));
  std::sort(out.multipliers.begin(), out.multipliers.end(),
            [](const auto& a, const auto& b) { return std::abs(a) > std::abs(b); });
  out.largest_multiplier = std::abs(out.multipliers.front());
  out.exponent = std::log(out.largest_multiplier) / (m * map.period());
  return out;
}

double motion_in_period(const StrobeMap& map, const StateMetric& metric, const std::vector<double>& x) {
  double d = 0;
  for (const auto& s : map.within_period(x, 32)) d = std::max(d, metric.distance(x, s));
  return d;
}

}  // namespace cardan::basins
