// The statistics of `cardan bench --maps`: maps that agree point by point, two runs of one chaotic
// map that agree in region and density only, and maps that truly differ.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "integrate/map_compare.hpp"

using namespace cardan;

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// n points of Chirikov's standard map p' = p + K sin x, x' = x + p' (both mod 2 pi), from (x0, p0):
// for K = 10 chaotic nearly everywhere, so two nearby starts part and then sample one density.
AngleMap standard_map(double x, double p, double K, int n) {
  AngleMap m;
  m.dims = 2;
  for (int i = 0; i < n; ++i) {
    p = std::fmod(p + K * std::sin(x), kTwoPi);
    if (p < 0) p += kTwoPi;
    x = std::fmod(x + p, kTwoPi);
    if (x < 0) x += kTwoPi;
    m.n.push_back(i);
    m.angles.push_back(x);
    m.angles.push_back(p);
  }
  return m;
}

// n points from independent normal distributions about (mx, my) with deviation s.
AngleMap gaussian_cloud(double mx, double my, double s, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gx(mx, s), gy(my, s);
  AngleMap m;
  m.dims = 2;
  for (int i = 0; i < n; ++i) {
    m.n.push_back(i);
    m.angles.push_back(gx(rng));
    m.angles.push_back(gy(rng));
  }
  return m;
}

}  // namespace

TEST_CASE("identical maps agree point by point with zero statistics", "[map_compare]") {
  const AngleMap a = standard_map(0.3, 0.2, 10.0, 5000);
  const MapComparison c = compare_maps(a, a);
  CHECK(c.points == 5000);
  CHECK(c.max_point_diff == 0.0);
  CHECK(c.first_exceed == -1);
  CHECK(c.box_diff == 0.0);
  CHECK(c.tv == 0.0);
  CHECK(c.tv_noise > 0.0);
  CHECK(c.verdict == MapVerdict::regular_agree);
  CHECK(verdict_name(c.verdict) == "regular-agree");
}

TEST_CASE("point by point: the first point past the tolerance is found by its n", "[map_compare]") {
  AngleMap a = standard_map(0.3, 0.2, 10.0, 2000);
  for (auto& n : a.n) n += 500;  // numbered like a strobe map with 500 transient periods
  AngleMap b = a;
  for (std::size_t i = 0; i < b.angles.size(); ++i) b.angles[i] += 3e-7;  // within 1e-6 everywhere
  MapComparison c = compare_maps(a, b);
  CHECK(c.verdict == MapVerdict::regular_agree);
  CHECK(c.max_point_diff == Approx(3e-7).epsilon(1e-6));

  b.angles[2 * 1234 + 1] += 2e-6;  // point 1234, second column
  b.angles[2 * 1500] += 5e-6;
  c = compare_maps(a, b);
  CHECK(c.first_exceed == 1734);
  CHECK(c.max_point_diff == Approx(5.3e-6).epsilon(1e-6));
  // One stray point leaves region and density as they were: not regular, still the same map.
  CHECK(c.verdict == MapVerdict::chaotic_agree);
}

TEST_CASE("two runs of one chaotic map part but agree in region and density", "[map_compare]") {
  const AngleMap a = standard_map(0.3, 0.2, 10.0, 20000);
  const AngleMap b = standard_map(0.3 + 1e-9, 0.2, 10.0, 20000);
  const MapComparison c = compare_maps(a, b);
  REQUIRE(c.first_exceed >= 0);
  CHECK(c.first_exceed < 100);       // a Lyapunov exponent of ~1.6 per step parts them fast
  CHECK(c.max_point_diff > 1.0);
  CHECK(c.box_rel < 0.01);
  CHECK(c.tv > 0.0);
  CHECK(c.tv < c.tv_noise);
  CHECK(c.verdict == MapVerdict::chaotic_agree);
}

TEST_CASE("a shifted density disagrees although the region is the same", "[map_compare]") {
  const AngleMap a = gaussian_cloud(0.0, 0.0, 1.0, 20000, 1);
  const AngleMap same = gaussian_cloud(0.0, 0.0, 1.0, 20000, 2);
  const AngleMap shifted = gaussian_cloud(0.5, 0.0, 1.0, 20000, 2);
  CHECK(compare_maps(a, same).verdict == MapVerdict::chaotic_agree);
  const MapComparison c = compare_maps(a, shifted);
  CHECK(c.tv > 2 * c.tv_noise);
  CHECK(c.verdict == MapVerdict::disagree);
  CHECK(verdict_name(c.verdict) == "DISAGREE");
}

TEST_CASE("a larger region disagrees", "[map_compare]") {
  const AngleMap a = standard_map(0.3, 0.2, 10.0, 20000);
  AngleMap b = standard_map(0.3 + 1e-9, 0.2, 10.0, 20000);
  for (auto& v : b.angles) v *= 1.1;
  const MapComparison c = compare_maps(a, b);
  CHECK(c.box_rel > 0.05);
  CHECK(c.verdict == MapVerdict::disagree);
}

TEST_CASE("the halves floor sees the correlation that the even/odd floor misses", "[map_compare]") {
  // A slow drift round a circle, like a regular orbit's points: even and odd points cover the
  // same arc, the first and second halves different arcs.
  AngleMap m;
  m.dims = 2;
  for (int i = 0; i < 10000; ++i) {
    const double s = 1e-4 * i;
    m.n.push_back(i);
    m.angles.push_back(std::cos(s));
    m.angles.push_back(std::sin(s));
  }
  const MapComparison c = compare_maps(m, m);
  CHECK(c.tv_noise_parity < 0.01);
  CHECK(c.tv_noise_halves > 0.5);
  CHECK(c.tv_noise == c.tv_noise_halves);
}

TEST_CASE("tv_distance is 0 for equal and 1 for disjoint point sets", "[map_compare]") {
  AngleMap m;
  m.dims = 2;
  for (int i = 0; i < 8; ++i) {
    m.n.push_back(i);
    m.angles.push_back(i < 4 ? 0.0 : 1.0);
    m.angles.push_back(0.5);
  }
  const Interval box{0.0, 1.0};
  CHECK(tv_distance(m, 0, 4, 1, m, 0, 4, 1, 0, 1, box, box, 4) == 0.0);
  CHECK(tv_distance(m, 0, 4, 1, m, 4, 8, 1, 0, 1, box, box, 4) == 1.0);
  CHECK(tv_distance(m, 0, 8, 2, m, 1, 8, 2, 0, 1, box, box, 4) == 0.0);
}

TEST_CASE("maps with different columns or an empty map are rejected or disagree", "[map_compare]") {
  AngleMap a = standard_map(0.3, 0.2, 10.0, 100);
  AngleMap b;
  b.dims = 3;
  CHECK_THROWS_AS(compare_maps(a, b), std::invalid_argument);
  b.dims = 2;
  CHECK(compare_maps(a, b).verdict == MapVerdict::disagree);
}

TEST_CASE("a replica that differs as much makes a disagreement inconclusive, one that agrees does not", "[map_compare]") {
  // Two clouds a sampling-noise apart would agree; these are 0.5 apart in x, beyond the floor.
  const AngleMap a = gaussian_cloud(0.5, 0.0, 1.0, 20000, 1);
  const AngleMap b = gaussian_cloud(0.0, 0.0, 1.0, 20000, 2);
  MapComparison c = compare_maps(a, b);
  REQUIRE(c.verdict == MapVerdict::disagree);
  // A rerun of b that lands as far off (the other way): the map is not determined at this length.
  judge_with_replicas(c, {compare_maps(gaussian_cloud(0.0, 0.0, 1.0, 20000, 4), b),
                          compare_maps(gaussian_cloud(-0.5, 0.0, 1.0, 20000, 3), b)});
  CHECK(c.replicas == 2);
  CHECK(c.replica_tv > 2 * c.tv_noise);
  CHECK(c.verdict == MapVerdict::inconclusive);
  CHECK(verdict_name(c.verdict) == "inconclusive");
  // A rerun that agrees with b: a stays wrong.
  MapComparison d = compare_maps(a, b);
  judge_with_replicas(d, {compare_maps(gaussian_cloud(0.0, 0.0, 1.0, 20000, 3), b)});
  CHECK(d.verdict == MapVerdict::disagree);
  // A rerun that differs, but far less than a: a stays wrong.
  MapComparison e = compare_maps(gaussian_cloud(1.5, 0.0, 1.0, 20000, 1), b);
  judge_with_replicas(e, {compare_maps(a, b)});
  CHECK(e.verdict == MapVerdict::disagree);
}

TEST_CASE("growth of the differences tells chaos from a regular orbit's phase drift", "[map_compare]") {
  const MapComparison chaos = compare_maps(standard_map(0.3, 0.2, 10.0, 20000), standard_map(0.3 + 1e-9, 0.2, 10.0, 20000));
  CHECK(chaos.decorrelated);
  // Points on a circle whose phase error grows like 1e-13 n^2, numbered from n = 5000.
  AngleMap a, b;
  a.dims = b.dims = 2;
  for (int n = 5000; n < 40000; ++n) {
    const double s = 0.1 * n, e = 1e-13 * n * n;
    for (AngleMap* m : {&a, &b}) m->n.push_back(n);
    a.angles.insert(a.angles.end(), {0.1 * std::cos(s), 0.1 * std::sin(s)});
    b.angles.insert(b.angles.end(), {0.1 * std::cos(s + e), 0.1 * std::sin(s + e)});
  }
  const MapComparison c = compare_maps(a, b);
  CHECK_FALSE(c.decorrelated);
  CHECK(c.growth_exponent == Approx(2.0).margin(0.05));
  // An angle differs by up to 0.1 e (when the point crosses an axis): above 1e-6 from n ~ 10^4.
  CHECK(c.first_exceed >= 10000);
  CHECK(c.first_exceed < 10100);
  CHECK(c.verdict == MapVerdict::chaotic_agree);
}
