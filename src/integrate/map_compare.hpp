// Is a Poincare map honest at its tolerance? Compare it (A) with the same map computed at a
// tighter tolerance (B), three ways:
//   point by point: d_i = max_c |A_ic - B_ic| over the angle columns c, for the points both have;
//     a regular orbit's map must keep d_i <= 1e-6 rad for every i. How d grows tells chaos
//     (d reaches the size of the region) from a regular orbit's slow phase drift (a power of n).
//   region: the bounding boxes of A and B in every angle column; their largest bound difference,
//     also relative to the union box's extent in that column; its floor is the same between B's
//     first and second halves.
//   density: the total-variation distance TV = 1/2 sum_k |p_k - q_k| between the normalised
//     bins x bins histograms of A and B in one plane (two angle columns) over the union box. Its
//     noise floor is the same statistic between two halves of B: its even and odd points, and its
//     first and second halves. Consecutive points of a slowly mixing orbit are correlated, so the
//     parity split alone underrates the noise of two independent runs; the halves split sees that
//     correlation (and slow drift), and the floor used is the larger of the two.
// A chaotic orbit's points part from each other after a while whatever the tolerance; what must
// agree then is where they lie and how densely. Over a finite run that is not always determined:
// an orbit that lingers near islands fills a different part of its region in each run, and a
// change of 1 ulp in the tolerance is enough to give another run. Replicas B' (B again with the
// tolerance nudged) measure that: when one differs from B as much as A does, the comparison
// cannot blame the tolerance and the verdict is "inconclusive" (run longer).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cardan {

// A map reduced to what is compared: each point's number n and its angles, row-major.
struct AngleMap {
  int dims = 0;
  std::vector<std::int64_t> n;
  std::vector<double> angles;      // n.size() * dims
  std::int64_t count() const { return static_cast<std::int64_t>(n.size()); }
  double at(std::int64_t i, int c) const { return angles[static_cast<std::size_t>(i * dims + c)]; }
};

struct MapCompareOptions {
  double point_tolerance = 1e-6;   // rad, point-by-point agreement
  int bins = 16;                   // histogram bins per axis
  int plane_x = 0, plane_y = 1;    // the angle columns of the density histogram
  double box_tolerance = 0.05;     // box difference / extent for "same region" (or noise_factor x
                                   // the halves' box difference, when larger)
  double noise_factor = 1.5;       // TV <= noise_factor * floor for "same density"
};

enum class MapVerdict { regular_agree, chaotic_agree, disagree, inconclusive };

struct MapComparison {
  std::int64_t points = 0;         // compared point by point: min of the two counts
  std::int64_t points_a = 0, points_b = 0;
  double max_point_diff = 0;       // rad
  std::int64_t first_exceed = -1;  // n of the first point with d_i > point_tolerance; -1: never
  // How d grows: decorrelated when max d exceeds a tenth of the region (the points no longer
  // follow each other: chaos, or a regular orbit's phase error grown that large); else the exponent p of D(n) ~ n^p, D(n) = max of d up to n,
  // between the middle and the last point (a regular orbit's phase error: p ~ 1, or ~ 2 when
  // the tolerance lets the orbit's frequency drift).
  bool decorrelated = false;
  double growth_exponent = 0;
  std::vector<double> lo_a, hi_a, lo_b, hi_b;  // bounding boxes, one entry per angle column
  double box_diff = 0;             // rad, largest bound difference over the columns
  double box_rel = 0;              // largest bound difference / union extent over the columns
  double box_noise_rel = 0;        // the same between B's first and second halves
  double tv = 0;                   // TV distance of A's and B's histograms
  double tv_noise_parity = 0;      // TV of B's even against odd points
  double tv_noise_halves = 0;      // TV of B's first against second half
  double tv_noise = 0;             // the floor used: the larger of the two
  int replicas = 0;                // how many replicas judge_with_replicas saw
  double replica_tv = 0;           // largest TV of a replica B' against B
  double replica_box_rel = 0;      // largest box_rel of a replica B' against B
  MapVerdict verdict = MapVerdict::disagree;
  std::string reason;              // one line
};

// Union bounding box of point sets in one column; {0, 0} when all are empty.
struct Interval {
  double lo = 0, hi = 0;
};

// TV distance between the normalised bins x bins histograms of the points [a0, a1) of `a` and
// [b0, b1) of `b` (stride `step`) in columns (cx, cy), over the box bx x by. 0 if either is empty.
double tv_distance(const AngleMap& a, std::int64_t a0, std::int64_t a1, std::int64_t a_step, const AngleMap& b,
                   std::int64_t b0, std::int64_t b1, std::int64_t b_step, int cx, int cy, Interval bx, Interval by,
                   int bins);

// Compares `a` (the map under test) with `b` (the tighter one). Throws std::invalid_argument if
// their dims differ or the plane columns are out of range.
MapComparison compare_maps(const AngleMap& a, const AngleMap& b, const MapCompareOptions& options = {});

// Records the replicas' comparisons compare_maps(B'_j, B) in `test` = compare_maps(A, B), and
// turns a DISAGREE into inconclusive when some B'_j fails against B too and A is within
// noise_factor x of the replicas' largest differences (TV and box): a rerun at the tight
// tolerance differs as much. replica_tv and replica_box_rel become the largest over the replicas.
void judge_with_replicas(MapComparison& test, const std::vector<MapComparison>& replicas,
                         const MapCompareOptions& options = {});

// "regular-agree", "chaotic-agree", "DISAGREE" or "inconclusive".
std::string_view verdict_name(MapVerdict v);

}  // namespace cardan
