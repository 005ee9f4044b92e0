// The attractors found so far, and which of them a settled start reached (docs/basins.md,
// "Identity").
//
//   periodic       a start that settled on a periodic orbit reached a known periodic attractor when
//                  one of its points lies within match_tol of one of the attractor's points
//                  (StateMetric), whatever period each was detected with (a slow spiral onto a fixed
//                  point can pass the recurrence test at m = 3 first). A new one is refined by
//                  Newton's method (periodic_orbit.hpp), its orbit generated from the refined point,
//                  its period reduced to the least d dividing m with |P^d(x) - x| < match_tol, and it
//                  is a fixed_point (rest) when that is 1 and the motion within a period stays within
//                  match_tol of the point. It is stable when its multipliers lie inside the unit
//                  circle (a start placed exactly on an unstable rest state stays there).
//   quasi_periodic, chaotic
//                  the window's points are a sample of the attractor. With r twice the larger of
//                  the two samples' 90th-percentile nearest-neighbour distance, the start reached a
//                  known non-periodic attractor (of either kind: the verdict is a finite-time one)
//                  when at least half of its points lie within r of the attractor's sample.
//   unsettled      every start that did not settle is counted in one entry.
//
// Starts are identified one by one in a fixed order (cell order), so the ids, representatives and
// counts do not depend on how many threads settled the starts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "basins/periodic_orbit.hpp"
#include "basins/settle.hpp"

namespace cardan::basins {

struct Attractor {
  int id = 0;
  AttractorKind kind = AttractorKind::unsettled;
  int period = 0;                 // m (1 for a fixed point); 0 when not periodic
  int width = 0;
  std::vector<double> point;      // representative strobe point, periodic angles wrapped
  std::vector<double> points;     // periodic: the orbit P^k(point), k = 0 .. m-1; else the first start's sample
  double radius = 0;              // not periodic: the sample's 90th-percentile nearest-neighbour distance
  double exponent = 0;            // 1/s: ln max|mu| / (m T) when periodic, else the finite-time lambda_1
  double megno = 0;               // not periodic: <Y>
  std::optional<RefinedOrbit> orbit;   // periodic: the refinement
  double motion = 0;              // m = 1: largest distance from the point within one period
  bool stable = true;             // periodic: max |mu| < 1 (not periodic: not judged)
  std::size_t first = 0;          // the first start (in order) that reached it
  std::size_t count = 0;          // starts that reached it

  std::span<const double> orbit_point(std::size_t k) const {
    return {points.data() + k * static_cast<std::size_t>(width), static_cast<std::size_t>(width)};
  }
  std::size_t orbit_points() const { return width ? points.size() / static_cast<std::size_t>(width) : 0; }
};

class Catalogue {
 public:
  Catalogue(const StrobeMap& map, const StateMetric& metric, double match_tol);

  // The id of the attractor start `start` settled on (counted), adding the attractor when it is
  // new. Throws NumericalError when refining a new orbit meets numerical trouble.
  int identify(const Settled& settled, std::size_t start);
  // The id it would get, or -1 for a new attractor, counting nothing.
  int match(const Settled& settled) const;

  const std::vector<Attractor>& attractors() const { return list_; }
  double match_tol() const { return match_tol_; }

 private:
  const StrobeMap& map_;
  const StateMetric& metric_;
  double match_tol_;
  std::vector<Attractor> list_;
};

// The 90th percentile, over the points of a sample, of the distance to its nearest other point.
double neighbour_radius(const StateMetric& metric, const std::vector<double>& points);
// The fraction of `points` within r of some point of `sample` (both flattened, width entries each).
double fraction_near(const StateMetric& metric, const std::vector<double>& points, const std::vector<double>& sample, double r);

// A reported attractor followed again from its representative point for `periods` periods.
struct Confirmation {
  std::int64_t periods = 0;
  double distance = 0;            // periodic: the largest distance of P^j(point) from orbit point j mod m
  double fraction = 0;            // not periodic: of the new points near the sample, by the matching rule
  bool confirmed = false;         // periodic: distance < match_tol; else fraction >= 1/2
};
Confirmation confirm(const StrobeMap& map, const StateMetric& metric, const Attractor& a, std::int64_t periods,
                     double match_tol);

}  // namespace cardan::basins
