#include "basins/state_metric.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cardan::basins {

double wrap_angle(double x) {
  constexpr double two_pi = 2 * std::numbers::pi;
  double r = std::remainder(x, two_pi);   // in [-pi, pi]
  if (r <= -std::numbers::pi) r += two_pi;
  return r;
}

StateMetric::StateMetric(const Model& model) {
  const int n = model.state_size(), dofs = model.dofs();
  if (model.omega == 0.0) throw std::invalid_argument("attractors: model.omega is 0: the strobe map needs a drive period");
  periodic_.assign(static_cast<std::size_t>(n), false);
  scale_.assign(static_cast<std::size_t>(n), 1.0);
  for (int j = 0; j < dofs; ++j) periodic_[static_cast<std::size_t>(j)] = model.link[static_cast<std::size_t>(j / 2)].stiffness == 0.0;
  for (int j = dofs; j < n; ++j) scale_[static_cast<std::size_t>(j)] = 1.0 / std::abs(model.omega);
}

std::vector<double> StateMetric::difference(std::span<const double> a, std::span<const double> b) const {
  std::vector<double> d(a.size());
  for (std::size_t j = 0; j < a.size(); ++j) d[j] = periodic_[j] ? wrap_angle(b[j] - a[j]) : b[j] - a[j];
  return d;
}

double StateMetric::distance(std::span<const double> a, std::span<const double> b) const {
  double d = 0;
  for (std::size_t j = 0; j < a.size(); ++j) {
    const double e = periodic_[j] ? wrap_angle(b[j] - a[j]) : b[j] - a[j];
    d = std::max(d, std::abs(e) * scale_[j]);
  }
  return d;
}

std::vector<double> StateMetric::wrapped(std::span<const double> x) const {
  std::vector<double> w(x.begin(), x.end());
  for (std::size_t j = 0; j < w.size(); ++j)
    if (periodic_[j]) w[j] = wrap_angle(w[j]);
  return w;
}

}  // namespace cardan::basins
