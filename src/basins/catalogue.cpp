#include "basins/catalogue.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cardan::basins {

namespace {

std::span<const double> row(const std::vector<double>& flat, std::size_t i, int width) {
  return {flat.data() + i * static_cast<std::size_t>(width), static_cast<std::size_t>(width)};
}

bool is_periodic(AttractorKind k) { return k == AttractorKind::fixed_point || k == AttractorKind::periodic; }

// Every point of a flattened sample wrapped.
std::vector<double> wrapped_points(const StateMetric& metric, const std::vector<double>& flat) {
  const int w = metric.size();
  std::vector<double> out;
  out.reserve(flat.size());
  for (std::size_t i = 0; i < flat.size() / static_cast<std::size_t>(w); ++i) {
    const std::vector<double> p = metric.wrapped(row(flat, i, w));
    out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

// The matching rule for samples: at least half of `points` within twice the larger radius of `sample`.
double sample_overlap(const StateMetric& metric, const std::vector<double>& points, const std::vector<double>& sample,
                      double sample_radius) {
  const double r = 2 * std::max(sample_radius, neighbour_radius(metric, points));
  return fraction_near(metric, points, sample, r);
}

}  // namespace

double neighbour_radius(const StateMetric& metric, const std::vector<double>& points) {
  const int w = metric.size();
  const std::size_t n = points.size() / static_cast<std::size_t>(w);
  if (n < 2) return 0;
  std::vector<double> nn(n, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = metric.distance(row(points, i, w), row(points, j, w));
      nn[i] = std::min(nn[i], d);
      nn[j] = std::min(nn[j], d);
    }
  const auto q = nn.begin() + static_cast<std::ptrdiff_t>((n - 1) * 9 / 10);
  std::nth_element(nn.begin(), q, nn.end());
  return *q;
}

double fraction_near(const StateMetric& metric, const std::vector<double>& points, const std::vector<double>& sample,
                     double r) {
  const int w = metric.size();
  const std::size_t n = points.size() / static_cast<std::size_t>(w), m = sample.size() / static_cast<std::size_t>(w);
  if (n == 0) return 0;
  std::size_t near = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < m; ++j)
      if (metric.distance(row(points, i, w), row(sample, j, w)) <= r) {
        ++near;
        break;
      }
  return static_cast<double>(near) / static_cast<double>(n);
}

Catalogue::Catalogue(const StrobeMap& map, const StateMetric& metric, double match_tol)
    : map_(map), metric_(metric), match_tol_(match_tol) {}

int Catalogue::match(const Settled& s) const {
  for (const Attractor& a : list_) {
    if (s.kind == AttractorKind::unsettled) {
      if (a.kind == AttractorKind::unsettled) return a.id;
      continue;
    }
    if (s.kind == AttractorKind::periodic) {
      // By the points alone: a slow spiral onto a fixed point can pass the recurrence test at
      // m = 3 before it passes at m = 1 (multipliers near e^(+-2 pi i / 3)).
      if (!is_periodic(a.kind)) continue;
      for (std::size_t i = 0; i < s.count(); ++i)
        for (std::size_t j = 0; j < a.orbit_points(); ++j)
          if (metric_.distance(s.point(i), a.orbit_point(j)) < match_tol_) return a.id;
      continue;
    }
    if (is_periodic(a.kind) || a.kind == AttractorKind::unsettled) continue;
    if (sample_overlap(metric_, wrapped_points(metric_, s.points), a.points, a.radius) >= 0.5) return a.id;
  }
  return -1;
}

int Catalogue::identify(const Settled& s, std::size_t start) {
  if (const int id = match(s); id >= 0) {
    ++list_[static_cast<std::size_t>(id)].count;
    return id;
  }
  Attractor a;
  a.id = static_cast<int>(list_.size());
  a.kind = s.kind;
  a.width = metric_.size();
  a.first = start;
  a.count = 1;
  const std::vector<double> last(s.last().begin(), s.last().end());
  if (s.kind == AttractorKind::periodic) {
    RefinedOrbit orbit = refine_orbit(map_, metric_, last, s.period);
    // Newton from a point this close to an attracting orbit stays on it; a step that went further
    // than the matching tolerance found some other orbit and is not taken.
    std::vector<double> x = metric_.distance(orbit.point, last) < match_tol_ ? orbit.point : last;
    // The orbit from the point, and its least period: the smallest divisor d of m with P^d(x) = x.
    std::vector<std::vector<double>> cycle{x};
    for (int k = 0; k < s.period; ++k) {
      map_.iterate(x, 1);
      cycle.push_back(x);
    }
    a.period = s.period;
    for (int d = 1; d < s.period; ++d)
      if (s.period % d == 0 && metric_.distance(cycle[0], cycle[static_cast<std::size_t>(d)]) < match_tol_) {
        a.period = d;
        break;
      }
    if (a.period != s.period) orbit = refine_orbit(map_, metric_, cycle[0], a.period);
    a.exponent = orbit.exponent;
    a.point = metric_.wrapped(cycle[0]);
    for (int k = 0; k < a.period; ++k) {
      const std::vector<double> p = metric_.wrapped(cycle[static_cast<std::size_t>(k)]);
      a.points.insert(a.points.end(), p.begin(), p.end());
    }
    if (a.period == 1) {
      a.motion = motion_in_period(map_, metric_, a.point);
      if (a.motion < match_tol_) a.kind = AttractorKind::fixed_point;
    }
    a.stable = orbit.largest_multiplier < 1;
    a.orbit = std::move(orbit);
  } else {
    a.point = metric_.wrapped(last);
    a.exponent = s.exponent;
    a.megno = s.megno;
    if (s.kind != AttractorKind::unsettled) {
      a.points = wrapped_points(metric_, s.points);
      a.radius = neighbour_radius(metric_, a.points);
    }
  }
  list_.push_back(std::move(a));
  return list_.back().id;
}

Confirmation confirm(const StrobeMap& map, const StateMetric& metric, const Attractor& a, std::int64_t periods,
                     double match_tol) {
  Confirmation c;
  if (a.kind == AttractorKind::unsettled || periods <= 0) return c;
  std::vector<double> x = a.point;
  if (a.period > 0) {
    const std::int64_t m = a.period;
    c.periods = (periods + m - 1) / m * m;
    std::int64_t j = 0;
    map.iterate(x, c.periods, [&](std::span<const double> p) {
      ++j;
      c.distance = std::max(c.distance, metric.distance(p, a.orbit_point(static_cast<std::size_t>(j % m))));
    });
    c.confirmed = c.distance < match_tol;
    return c;
  }
  c.periods = periods;
  std::vector<double> sample;
  map.iterate(x, periods, [&](std::span<const double> p) {
    const std::vector<double> w = metric.wrapped(p);
    sample.insert(sample.end(), w.begin(), w.end());
  });
  c.fraction = sample_overlap(metric, sample, a.points, a.radius);
  c.confirmed = c.fraction >= 0.5;
  return c;
}

}  // namespace cardan::basins
