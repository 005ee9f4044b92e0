// Map comparison statistics; the definitions are in map_compare.hpp.
#include "integrate/map_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cardan {

namespace {

// Bounding box of points [i0, i1) of `m` in column c; {0, 0} when empty.
Interval column_box(const AngleMap& m, std::int64_t i0, std::int64_t i1, int c) {
  if (i1 <= i0) return {};
  Interval r{m.at(i0, c), m.at(i0, c)};
  for (std::int64_t i = i0 + 1; i < i1; ++i) {
    r.lo = std::min(r.lo, m.at(i, c));
    r.hi = std::max(r.hi, m.at(i, c));
  }
  return r;
}

// Bin of v in [box.lo, box.hi] split into `bins`; points on or past the edges go to the end bins.
int bin_of(double v, Interval box, int bins) {
  const double w = box.hi - box.lo;
  if (!(w > 0)) return 0;
  const int k = static_cast<int>(std::floor((v - box.lo) / w * bins));
  return std::clamp(k, 0, bins - 1);
}

// Largest bound difference of two boxes over all columns, absolute and relative to the union's
// extent (0 where the union has no extent).
void box_difference(const std::vector<Interval>& a, const std::vector<Interval>& b, double& abs_diff, double& rel_diff) {
  abs_diff = rel_diff = 0;
  for (std::size_t c = 0; c < a.size(); ++c) {
    const double d = std::max(std::abs(a[c].lo - b[c].lo), std::abs(a[c].hi - b[c].hi));
    const double extent = std::max(a[c].hi, b[c].hi) - std::min(a[c].lo, b[c].lo);
    abs_diff = std::max(abs_diff, d);
    if (extent > 0) rel_diff = std::max(rel_diff, d / extent);
  }
}

std::string format(const char* fmt, auto... args) {
  char buf[400];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

}  // namespace

double tv_distance(const AngleMap& a, std::int64_t a0, std::int64_t a1, std::int64_t a_step, const AngleMap& b,
                   std::int64_t b0, std::int64_t b1, std::int64_t b_step, int cx, int cy, Interval bx, Interval by,
                   int bins) {
  std::vector<double> p(static_cast<std::size_t>(bins * bins), 0.0), q(p.size(), 0.0);
  auto fill = [&](const AngleMap& m, std::int64_t i0, std::int64_t i1, std::int64_t step, std::vector<double>& h) {
    std::int64_t count = 0;
    for (std::int64_t i = i0; i < i1; i += step, ++count) {
      h[static_cast<std::size_t>(bin_of(m.at(i, cx), bx, bins) * bins + bin_of(m.at(i, cy), by, bins))] += 1;
    }
    for (auto& v : h) v /= static_cast<double>(std::max<std::int64_t>(count, 1));
    return count;
  };
  if (fill(a, a0, a1, a_step, p) == 0 || fill(b, b0, b1, b_step, q) == 0) return 0.0;
  double s = 0;
  for (std::size_t k = 0; k < p.size(); ++k) s += std::abs(p[k] - q[k]);
  return 0.5 * s;
}

MapComparison compare_maps(const AngleMap& a, const AngleMap& b, const MapCompareOptions& o) {
  if (a.dims != b.dims) throw std::invalid_argument("compare_maps: the maps have different angle columns");
  if (o.plane_x < 0 || o.plane_x >= a.dims || o.plane_y < 0 || o.plane_y >= a.dims) {
    throw std::invalid_argument("compare_maps: plane columns out of range");
  }
  if (o.bins < 1) throw std::invalid_argument("compare_maps: bins must be positive");
  MapComparison r;
  r.points_a = a.count();
  r.points_b = b.count();
  r.points = std::min(r.points_a, r.points_b);

  const std::int64_t mid = r.points / 2;
  double max_to_mid = 0;
  for (std::int64_t i = 0; i < r.points; ++i) {
    double d = 0;
    for (int c = 0; c < a.dims; ++c) d = std::max(d, std::abs(a.at(i, c) - b.at(i, c)));
    if (std::isnan(d)) d = INFINITY;
    if (d > o.point_tolerance && r.first_exceed < 0) r.first_exceed = a.n[static_cast<std::size_t>(i)];
    r.max_point_diff = std::max(r.max_point_diff, d);
    if (i <= mid) max_to_mid = r.max_point_diff;
  }

  const std::int64_t half = r.points_b / 2;
  std::vector<Interval> box_a, box_b, box_b1, box_b2;
  for (int c = 0; c < a.dims; ++c) {
    box_a.push_back(column_box(a, 0, r.points_a, c));
    box_b.push_back(column_box(b, 0, r.points_b, c));
    box_b1.push_back(column_box(b, 0, half, c));
    box_b2.push_back(column_box(b, half, r.points_b, c));
    r.lo_a.push_back(box_a.back().lo);
    r.hi_a.push_back(box_a.back().hi);
    r.lo_b.push_back(box_b.back().lo);
    r.hi_b.push_back(box_b.back().hi);
  }
  box_difference(box_a, box_b, r.box_diff, r.box_rel);
  double unused = 0;
  box_difference(box_b1, box_b2, unused, r.box_noise_rel);

  double extent = 0;
  for (int c = 0; c < a.dims; ++c) {
    const auto k = static_cast<std::size_t>(c);
    extent = std::max(extent, std::max(box_a[k].hi, box_b[k].hi) - std::min(box_a[k].lo, box_b[k].lo));
  }
  r.decorrelated = r.max_point_diff > 0.1 * extent;
  if (r.points > 1) {
    // Point numbers count periods from t = 0, where the error starts, not from the first kept point.
    const double n_mid = static_cast<double>(a.n[static_cast<std::size_t>(mid)]) + 1;
    const double n_end = static_cast<double>(a.n[static_cast<std::size_t>(r.points - 1)]) + 1;
    if (max_to_mid > 0 && r.max_point_diff > 0 && n_end > n_mid) {
      r.growth_exponent = std::log(r.max_point_diff / max_to_mid) / std::log(n_end / n_mid);
    }
  }

  auto union_box = [&](int c) {
    if (r.points_a == 0) return box_b[static_cast<std::size_t>(c)];
    if (r.points_b == 0) return box_a[static_cast<std::size_t>(c)];
    return Interval{std::min(box_a[c].lo, box_b[c].lo), std::max(box_a[c].hi, box_b[c].hi)};
  };
  const Interval bx = union_box(o.plane_x), by = union_box(o.plane_y);
  const int cx = o.plane_x, cy = o.plane_y;
  r.tv = tv_distance(a, 0, r.points_a, 1, b, 0, r.points_b, 1, cx, cy, bx, by, o.bins);
  r.tv_noise_parity = tv_distance(b, 0, r.points_b, 2, b, 1, r.points_b, 2, cx, cy, bx, by, o.bins);
  r.tv_noise_halves = tv_distance(b, 0, half, 1, b, half, r.points_b, 1, cx, cy, bx, by, o.bins);
  r.tv_noise = std::max(r.tv_noise_parity, r.tv_noise_halves);

  const bool pointwise = r.points_a == r.points_b && r.points > 0 && r.first_exceed < 0;
  // A short map's box is itself uncertain: allow what the tight map's halves differ by.
  const double box_limit = std::max(o.box_tolerance, o.noise_factor * r.box_noise_rel);
  const bool region = r.box_rel <= box_limit;
  const bool density = r.tv <= o.noise_factor * r.tv_noise;
  if (r.points_a == 0 || r.points_b == 0) {
    r.verdict = MapVerdict::disagree;
    r.reason = format("a map has no points (%lld against %lld)", static_cast<long long>(r.points_a),
                      static_cast<long long>(r.points_b));
  } else if (pointwise) {
    r.verdict = MapVerdict::regular_agree;
    r.reason = format("all %lld points within %.3g rad (largest %.2g)", static_cast<long long>(r.points),
                      o.point_tolerance, r.max_point_diff);
  } else {
    const std::string parted =
        r.first_exceed >= 0 ? format("points part (> %.3g rad) from n = %lld", o.point_tolerance,
                                     static_cast<long long>(r.first_exceed))
                            : format("point counts differ (%lld against %lld)", static_cast<long long>(r.points_a),
                                     static_cast<long long>(r.points_b));
    const std::string stats = format("box differs by %.2g%% of its size (limit %.2g%%), TV %.3g against %.3g x floor %.3g",
                                     100 * r.box_rel, 100 * box_limit, r.tv, o.noise_factor, r.tv_noise);
    const std::string growth = r.decorrelated ? std::string(" and decorrelate (chaos, or a phase drift grown to the orbit's size)")
                                              : format(", slowly (D(n) ~ n^%.1f: a regular orbit's phase drift)",
                                                       r.growth_exponent);
    r.verdict = region && density ? MapVerdict::chaotic_agree : MapVerdict::disagree;
    r.reason = parted + (r.first_exceed >= 0 ? growth : std::string()) + "; " + stats +
               (region && density ? ": same region and density"
                : !region && !density ? ": different region and density"
                : !region             ? ": different region"
                                      : ": different density");
  }
  return r;
}

void judge_with_replicas(MapComparison& test, const std::vector<MapComparison>& replicas, const MapCompareOptions& o) {
  bool some_fail = false;
  for (const auto& r : replicas) {
    ++test.replicas;
    test.replica_tv = std::max(test.replica_tv, r.tv);
    test.replica_box_rel = std::max(test.replica_box_rel, r.box_rel);
    some_fail = some_fail || r.verdict == MapVerdict::disagree;
  }
  if (test.verdict != MapVerdict::disagree || test.points_a == 0 || test.points_b == 0 || !some_fail) return;
  const double box_limit =
      std::max({o.box_tolerance, o.noise_factor * test.box_noise_rel, o.noise_factor * test.replica_box_rel});
  if (test.tv <= o.noise_factor * std::max(test.tv_noise, test.replica_tv) && test.box_rel <= box_limit) {
    test.verdict = MapVerdict::inconclusive;
    test.reason += format("; but a rerun at the tight tolerance (nudged) differs as much (TV %.3g, box %.2g%%): "
                          "at this length the map depends on the run, not on the tolerance; run longer",
                          test.replica_tv, 100 * test.replica_box_rel);
  }
}

std::string_view verdict_name(MapVerdict v) {
  switch (v) {
    case MapVerdict::regular_agree: return "regular-agree";
    case MapVerdict::chaotic_agree: return "chaotic-agree";
    case MapVerdict::inconclusive: return "inconclusive";
    case MapVerdict::disagree: break;
  }
  return "DISAGREE";
}

}  // namespace cardan
