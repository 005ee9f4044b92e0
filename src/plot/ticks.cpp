// Ticks at round numbers.
//
// Linear: step = m 10^e with m in {1, 2, 5}, the one whose interval count span / step is closest
// to the target (in ratio), made smaller until two ticks fit; ticks at
// ceil(lo / step) .. floor(hi / step) times step, each computed as an integer times the step (not
// accumulated), so 0 is exactly 0 and labels do not drift. Labels get max(0, -e) decimals.
// Log: ticks at 10^k for integer k in [log10 lo, log10 hi]; if that gives fewer than three, the
// 2 and 5 multiples become labelled major ticks too; minor ticks at 2..9 10^k otherwise.
#include "plot/ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace cardan::plot {

double nice_step(double span, int target) {
  if (!(span > 0) || !std::isfinite(span)) return 1;
  target = std::max(1, target);
  double raw = span / target;
  double e = std::floor(std::log10(raw));
  double best = 1, best_cost = 1e300;
  for (int k = -1; k <= 1; ++k) {
    double p = std::pow(10.0, e + k);
    for (double m : {1.0, 2.0, 5.0}) {
      double cost = std::fabs(std::log(span / (m * p) / target));
      if (cost < best_cost - 1e-12) {
        best_cost = cost;
        best = m * p;
      }
    }
  }
  return best;
}

// The next 1-2-5 step below `step`.
static double smaller_step(double step) {
  double e = std::floor(std::log10(step) + 1e-9);
  double m = step / std::pow(10.0, e);
  if (m > 4.5) return 2 * std::pow(10.0, e);
  if (m > 1.5) return std::pow(10.0, e);
  return 5 * std::pow(10.0, e - 1);
}

std::string format_tick(double value, double step) {
  double mag = std::fabs(value);
  std::string sign = value < 0 ? "\u2212" : "";
  int step_exp = static_cast<int>(std::floor(std::log10(std::fabs(step)) + 1e-9));
  if (mag == 0) sign.clear();
  if (mag != 0 && (mag >= 1e5 || mag < 1e-4)) {
    // a x 10^k with the mantissa to the step's precision.
    int k = static_cast<int>(std::floor(std::log10(mag) + 1e-12));
    double m = mag / std::pow(10.0, k);
    int decimals = std::clamp(k - step_exp, 0, 6);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, m);
    std::string ms = buf;
    if (ms == "1") return sign + "10^{" + (k < 0 ? "\u2212" : "") + std::to_string(std::abs(k)) + "}";
    return sign + ms + "\u00D710^{" + (k < 0 ? "\u2212" : "") + std::to_string(std::abs(k)) + "}";
  }
  int decimals = std::clamp(-step_exp, 0, 10);
  // A step like 2.5 (never produced here, but possible for callers) needs one more digit.
  double scaled = std::fabs(step) * std::pow(10.0, decimals);
  if (std::fabs(scaled - std::round(scaled)) > 1e-6) ++decimals;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, mag);
  return sign + buf;
}

std::vector<Tick> make_ticks(double lo, double hi, Scale scale, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo))
    throw std::invalid_argument("axis range must be finite with lo < hi");
  std::vector<Tick> ticks;
  if (scale == Scale::linear) {
    double step = nice_step(hi - lo, target_count);
    double tol = 1e-9 * (hi - lo);
    auto first = static_cast<long long>(std::ceil((lo - tol) / step));
    auto last = static_cast<long long>(std::floor((hi + tol) / step));
    while (last - first < 1) {   // at least two ticks
      step = smaller_step(step);
      first = static_cast<long long>(std::ceil((lo - tol) / step));
      last = static_cast<long long>(std::floor((hi + tol) / step));
    }
    for (long long i = first; i <= last; ++i) {
      double v = static_cast<double>(i) * step;
      if (std::fabs(v) < 1e-12 * step) v = 0;
      ticks.push_back({v, format_tick(v, step), true});
    }
    return ticks;
  }
  if (!(lo > 0)) throw std::invalid_argument("log axis range must be positive");
  double llo = std::log10(lo), lhi = std::log10(hi);
  double tol = 1e-9 * (lhi - llo);
  int k0 = static_cast<int>(std::floor(llo - tol)), k1 = static_cast<int>(std::ceil(lhi + tol));
  int decades = static_cast<int>(std::floor(lhi + tol)) - static_cast<int>(std::ceil(llo - tol)) + 1;
  // Label every n-th decade when there are many.
  int every = std::max(1, static_cast<int>(std::ceil(decades / static_cast<double>(target_count + 2))));
  bool label_25 = decades < 3;
  for (int k = k0; k <= k1; ++k) {
    for (int m = 1; m <= 9; ++m) {
      double v = m * std::pow(10.0, k);
      double lv = std::log10(v);
      if (lv < llo - tol || lv > lhi + tol) continue;
      bool major = (m == 1 && k % every == 0) || (label_25 && (m == 2 || m == 5));
      std::string label;
      if (major) {
        if (m == 1) {
          label = "10^{" + std::string(k < 0 ? "\u2212" : "") + std::to_string(std::abs(k)) + "}";
        } else {
          label = format_tick(v, std::pow(10.0, k));
        }
      }
      if (m == 1 || label_25 || every == 1) ticks.push_back({v, label, major});
    }
  }
  return ticks;
}

Limits data_limits(std::span<const double> values, Scale scale, double pad) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (!std::isfinite(v) || (scale == Scale::log && !(v > 0))) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) return scale == Scale::log ? Limits{1, 10} : Limits{0, 1};
  if (scale == Scale::log) {
    double a = std::log10(lo), b = std::log10(hi);
    if (b - a < 1e-12) return {lo / 2, hi * 2};
    double p = pad * (b - a);
    return {std::pow(10.0, a - p), std::pow(10.0, b + p)};
  }
  if (hi - lo <= 1e-12 * std::max(1.0, std::fabs(hi))) return {lo - 0.5, hi + 0.5};
  double p = pad * (hi - lo);
  return {lo - p, hi + p};
}

Limits merge(Limits a, Limits b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }

}  // namespace cardan::plot
