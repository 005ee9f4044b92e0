// Coexisting attractors with an independent answer: one link on a Hooke joint whose input shaft
// turns fast about the vertical, a flyball governor.
//
// With hooke kinematics L has no explicit t (docs/model.md), so a damped link ends at rest in the
// frame turning with the shaft, at a critical point of V + U - T0, T0 the kinetic energy of the
// still joint angles carried round at omega. Tilted by theta about the cross arm (phi = 0), the
// link turns about the vertical with its centre of mass at e sin(theta) from the axis and its
// inertia about the axis I1 sin^2 + I3 cos^2, so T0 = 1/2 omega^2 (J1 sin^2(theta) + I3 cos^2(theta)),
// J1 = I1 + m e^2, and the equilibrium condition is
//   m g e sin(theta) + k theta = omega^2 (J1 - I3) sin(theta) cos(theta),
// the same for a tilt phi about the other arm (the link is axisymmetric). Above
// omega^2 = (m g e + k) / (J1 - I3) (omega = 1.409 rad/s for the paper's link) the hanging state is
// unstable and four tilted rest states take over: theta = +-a, phi = +-a, a the root above. The
// map is symmetric under q -> -q (a half turn about the vertical), so on a grid of starts
// symmetric about 0, +a and -a attract equally many cells.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "basins/basins.hpp"
#include "scenes.hpp"

using namespace cardan;
using namespace cardan::basins;

namespace {

constexpr double kOmega = 2.0;

// The tilt a > 0 of the equilibrium condition, by bisection on (0, pi/2).
double tilt(double omega) {
  const double mge = 1.0 * 9.81 * 10.0, k = 35.005, J1 = 0.005 + 100.0, I3 = 33.0;
  auto f = [&](double a) { return mge * std::sin(a) + k * a - omega * omega * (J1 - I3) * std::sin(a) * std::cos(a); };
  double lo = 1e-3, hi = std::numbers::pi / 2;
  REQUIRE(f(lo) < 0);
  REQUIRE(f(hi) > 0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

test::LinkCase governor(int count) {
  test::LinkCase c;
  c.kinematics = "hooke";
  c.omega = kOmega;
  c.count = count;   // even: the grid misses the unstable upright start (0, 0)
  c.half_width = 1.0;
  return c;
}

BasinSettings quick() {
  BasinSettings s;
  s.settle.transient = 30;
  s.settle.periods = 1500;
  return s;
}

// Which of the four tilted states attractor `a` is: 0 theta = +a, 1 theta = -a, 2 phi = +a, 3 phi = -a.
int which(const Attractor& a, double tilt_angle) {
  const double phi = a.point[0], theta = a.point[1];
  for (int k = 0; k < 4; ++k) {
    const double sign = k % 2 == 0 ? 1.0 : -1.0;
    const double want_phi = k >= 2 ? sign * tilt_angle : 0.0, want_theta = k < 2 ? sign * tilt_angle : 0.0;
    if (std::abs(phi - want_phi) < 1e-6 && std::abs(theta - want_theta) < 1e-6) return k;
  }
  return -1;
}

}  // namespace

TEST_CASE("The Hooke governor has four tilted rest states, at the roots of the equilibrium condition", "[basins]") {
  const double a = tilt(kOmega);
  CHECK(a == Approx(1.0211).margin(1e-3));   // the value the condition gives, as a sanity check of tilt()
  const BasinResult r = find_attractors(test::link_spec(governor(8)), quick());
  REQUIRE(r.attractors.size() == 4);
  int seen[4] = {-1, -1, -1, -1};
  for (const Attractor& att : r.attractors) {
    INFO("attractor " << att.id << " at phi " << att.point[0] << ", theta " << att.point[1]);
    CHECK(att.kind == AttractorKind::fixed_point);
    CHECK(att.stable);
    CHECK(att.orbit->largest_multiplier < 1);
    for (int j = 2; j < 4; ++j) CHECK(std::abs(att.point[static_cast<std::size_t>(j)]) < 1e-8);   // at rest
    const int k = which(att, a);
    REQUIRE(k >= 0);
    seen[k] = att.id;
  }
  for (int k = 0; k < 4; ++k) CHECK(seen[k] >= 0);
  // q -> -q: theta = +a and -a attract equally many cells, phi = +a and -a too.
  CHECK(r.cell_counts[static_cast<std::size_t>(seen[0])] == r.cell_counts[static_cast<std::size_t>(seen[1])]);
  CHECK(r.cell_counts[static_cast<std::size_t>(seen[2])] == r.cell_counts[static_cast<std::size_t>(seen[3])]);
  // And each cell's mirror image reached the mirror attractor.
  const std::size_t n = r.cells.size();
  const int mirror[4] = {1, 0, 3, 2};
  for (std::size_t c = 0; c < n; ++c) {
    const int k = which(r.attractors[static_cast<std::size_t>(r.cells[c].label)], a);
    const int km = which(r.attractors[static_cast<std::size_t>(r.cells[n - 1 - c].label)], a);
    CHECK(km == mirror[k]);
  }
}

TEST_CASE("The hanging state of the governor is unstable: a start 1e-6 away leaves it", "[basins]") {
  test::LinkCase c = governor(3);   // odd: the middle cell starts exactly on the upright state
  const BasinResult r = find_attractors(test::link_spec(c), quick());
  const Attractor& middle = r.attractors[static_cast<std::size_t>(r.cells[4].label)];
  CHECK(middle.kind == AttractorKind::fixed_point);
  for (double v : middle.point) CHECK(v == 0.0);
  CHECK_FALSE(middle.stable);
  CHECK(middle.orbit->largest_multiplier > 1);
  // Independently: nudged by 1e-6, the map carries the start away from it.
  const StrobeMap map(test::link_spec(c));
  std::vector<double> x{1e-6, 1e-6, 0, 0};
  map.iterate(x, 200);
  CHECK(std::hypot(x[0], x[1]) > 0.5);
}

TEST_CASE("Basin fractions converge as the grid refines and agree with random starts", "[basins]") {
  const double a = tilt(kOmega);
  BasinSettings s = quick();
  s.monte_carlo = 400;
  s.seed = 7;
  const BasinResult coarse = find_attractors(test::link_spec(governor(6)), quick());
  const BasinResult fine = find_attractors(test::link_spec(governor(20)), s);
  REQUIRE(coarse.attractors.size() == 4);
  REQUIRE(fine.attractors.size() == 4);
  // The fractions of each tilted state: coarse grid, fine grid, random starts.
  double f_coarse[4] = {}, f_fine[4] = {}, f_random[4] = {}, e_coarse[4] = {}, e_fine[4] = {}, e_random[4] = {};
  for (const Attractor& att : coarse.attractors) {
    const int k = which(att, a);
    REQUIRE(k >= 0);
    const auto [S, e] = fraction_of(coarse.cell_counts[static_cast<std::size_t>(att.id)], coarse.cells.size());
    f_coarse[k] = S, e_coarse[k] = e;
  }
  for (const Attractor& att : fine.attractors) {
    const int k = which(att, a);
    REQUIRE(k >= 0);
    const auto [S, e] = fraction_of(fine.cell_counts[static_cast<std::size_t>(att.id)], fine.cells.size());
    const auto [Sr, er] = fraction_of(fine.sample_counts[static_cast<std::size_t>(att.id)], fine.samples.size());
    f_fine[k] = S, e_fine[k] = e, f_random[k] = Sr, e_random[k] = er;
  }
  double sum = 0;
  for (int k = 0; k < 4; ++k) {
    INFO("state " << k << ": coarse " << f_coarse[k] << " +- " << e_coarse[k] << ", fine " << f_fine[k] << " +- "
                  << e_fine[k] << ", random " << f_random[k] << " +- " << e_random[k]);
    CHECK(std::abs(f_fine[k] - f_random[k]) < 3 * std::hypot(e_fine[k], e_random[k]));
    CHECK(std::abs(f_coarse[k] - f_fine[k]) < 3 * std::hypot(e_coarse[k], e_fine[k]));
    CHECK(e_fine[k] < e_coarse[k]);
    sum += f_random[k];
  }
  CHECK(sum == Approx(1.0));   // every random start reached one of the four
}
