// The uncertainty exponent (Grebogi, McDonald, Ott and Yorke, Phys. Lett. A 99, 415 (1983);
// McDonald, Grebogi, Ott and Yorke, Physica D 17, 125 (1985)).
//
// Scale the scan's rectangle to the unit square, u = ((x - x_min) / (x_max - x_min),
// (y - y_min) / (y_max - y_min)). A start u is epsilon-uncertain when u and u + epsilon e, e a
// unit vector, reach different attractors. Near a boundary of box-counting dimension D in the
// plane (d = 2), the uncertain starts fill a band about it whose area scales as the number of
// epsilon-boxes covering the boundary times epsilon^2, epsilon^-D epsilon^2, so
//
//   f(epsilon) ~ epsilon^alpha,  alpha = d - D.
//
// A smooth curve of length L (in the scaled units) has D = 1 and, for a random direction,
// f = (2 / pi) L epsilon for small epsilon (the segment crosses the curve when the start lies
// within epsilon |cos| of it, and the mean of |cos| over the circle is 2 / pi). A fractal boundary
// has D > 1, alpha < 1: knowing the starts ten times more precisely makes fewer of them uncertain
// by only 10^alpha.
//
// Estimate. For each epsilon, N pairs are drawn independently: u uniform in the unit square (the
// top 53 bits of each draw of mt19937_64, as the Monte Carlo samples are), e uniform on the
// circle by rejection from the square [-1, 1]^2 (only sums, products and a square root: the same
// draws on every machine). A pair counts when both starts settled on an attractor; a pair with an
// unsettled start is excluded (counted apart), since its fate is not known. Over the M counted
// pairs, f = uncertain / M with the binomial error sqrt(f (1 - f) / M). alpha is the least-squares
// slope of ln f against ln epsilon over the epsilons with f > 0, with the standard error of the
// slope from the fit's residuals. An epsilon with f = 0 carries no logarithm: it is left out of
// the fit (at an epsilon where N f is below 1 the pairs that do count are the lucky ones, so such
// an epsilon biases alpha low; N must be large enough that N f(epsilon_min) >> 1).
#include "basins/uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "io/format.hpp"

namespace cardan::basins {

std::vector<double> default_epsilons() {
  std::vector<double> e;
  for (int k = 0; k < 6; ++k) e.push_back(std::pow(10.0, -1.0 - 0.6 * k));
  return e;
}

void check_uncertainty(const UncertaintySettings& s) {
  if (s.epsilons.empty()) throw std::invalid_argument("--epsilons: give at least one epsilon");
  for (double e : s.epsilons)
    if (!(e > 0 && e < 1))
      throw std::invalid_argument("--epsilons " + format_number(e) +
                                  ": each epsilon must lie in (0, 1) (a fraction of each axis's range)");
  std::vector<double> sorted = s.epsilons;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw std::invalid_argument("--epsilons: each epsilon may appear once");
  if (s.pairs <= 0)
    throw std::invalid_argument("--uncertainty-starts " + std::to_string(s.pairs) + ": must be > 0 (pairs per epsilon)");
}

void check_uncertainty_scan(const SceneSpec& scene) {
  for (const ScanAxis* axis : {&scene.scan->x, &scene.scan->y}) {
    const auto [lo, hi] = std::minmax_element(axis->values.begin(), axis->values.end());
    if (!(*hi > *lo))
      throw std::invalid_argument(scene.file.string() + ": scan." + (axis == &scene.scan->x ? "x" : "y") +
                                  " spans no range: --uncertainty scales epsilon to each axis's range");
  }
}

std::vector<std::array<double, 2>> uncertainty_starts(const ScanSpec& scan, const UncertaintySettings& s,
                                                      std::uint64_t seed) {
  // "unc": a stream apart from the Monte Carlo samples, which are seeded with the seed alone.
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), 0x756e63u};
  std::mt19937_64 bits(sequence);
  auto uniform = [&] { return static_cast<double>(bits() >> 11) * 0x1p-53; };
  const auto [x_lo, x_hi] = std::minmax_element(scan.x.values.begin(), scan.x.values.end());
  const auto [y_lo, y_hi] = std::minmax_element(scan.y.values.begin(), scan.y.values.end());
  const double wx = *x_hi - *x_lo, wy = *y_hi - *y_lo;
  std::vector<std::array<double, 2>> out;
  out.reserve(2 * s.epsilons.size() * static_cast<std::size_t>(s.pairs));
  for (double eps : s.epsilons)
    for (std::int64_t j = 0; j < s.pairs; ++j) {
      const double u = uniform(), v = uniform();
      double p = 0, q = 0, r2 = 0;
      do {
        p = 2 * uniform() - 1;
        q = 2 * uniform() - 1;
        r2 = p * p + q * q;
      } while (!(r2 > 0 && r2 <= 1));
      const double r = std::sqrt(r2);
      const double x = *x_lo + u * wx, y = *y_lo + v * wy;
      out.push_back({x, y});
      out.push_back({x + eps * (p / r) * wx, y + eps * (q / r) * wy});
    }
  return out;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2) return {};
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  if (!(sxx > 0)) return {};
  LineFit fit;
  const double b = sxy / sxx, a = my - b * mx;
  fit.slope = b;
  if (n > 2) {
    double ss = 0;
    for (std::size_t i = 0; i < n; ++i) ss += (y[i] - a - b * x[i]) * (y[i] - a - b * x[i]);
    fit.slope_error = std::sqrt(ss / static_cast<double>(n - 2) / sxx);
  }
  return fit;
}

UncertaintyResult measure_uncertainty(const UncertaintySettings& s, const std::vector<int>& labels,
                                      const std::vector<bool>& unsettled) {
  const std::size_t N = static_cast<std::size_t>(s.pairs);
  if (labels.size() != 2 * N * s.epsilons.size())
    throw std::logic_error("measure_uncertainty: " + std::to_string(labels.size()) + " labels for " +
                           std::to_string(s.epsilons.size()) + " epsilons of " + std::to_string(N) + " pairs");
  UncertaintyResult out;
  out.epsilons = s.epsilons;
  std::vector<double> log_eps, log_f;
  for (std::size_t i = 0; i < s.epsilons.size(); ++i) {
    std::size_t uncertain = 0, excluded = 0;
    for (std::size_t j = 0; j < N; ++j) {
      const int a = labels[2 * (i * N + j)], b = labels[2 * (i * N + j) + 1];
      if (unsettled[static_cast<std::size_t>(a)] || unsettled[static_cast<std::size_t>(b)]) ++excluded;
      else if (a != b) ++uncertain;
    }
    const std::size_t M = N - excluded;
    const double f = M ? static_cast<double>(uncertain) / static_cast<double>(M) : std::nan("");
    out.pairs.push_back(N);
    out.uncertain.push_back(uncertain);
    out.excluded.push_back(excluded);
    out.fraction.push_back(f);
    out.fraction_error.push_back(M ? std::sqrt(f * (1 - f) / static_cast<double>(M)) : std::nan(""));
    if (f > 0) log_eps.push_back(std::log(s.epsilons[i])), log_f.push_back(std::log(f));
  }
  out.fitted = log_eps.size();
  const LineFit fit = fit_line(log_eps, log_f);
  out.alpha = fit.slope;
  out.alpha_error = fit.slope_error;
  if (out.fitted == 0)
    out.message = "alpha undefined: f = 0 at every epsilon (no pair straddles a basin boundary)";
  else if (out.fitted == 1)
    out.message = "alpha undefined: f > 0 at one epsilon only (a slope needs two)";
  else if (out.fitted == 2)
    out.message = "alpha's error undefined: f > 0 at two epsilons only (the residuals need three)";
  return out;
}

}  // namespace cardan::basins
