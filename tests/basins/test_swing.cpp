// Periodic swings locked to the drive and a chaotic tumble, side by side: one gimbal link whose
// transverse inertias differ (I1 = 5, I2 = 60). Its swing inertia turns with the drive angle, so
// the drive pumps the swing parametrically (twice per turn); near omega = the swing's own
// frequency (about 1.03 rad/s) the damped link locks onto period-1 swings, or tumbles.
//
// Every reported attractor is followed again here, independently of the search: from its
// representative point with the scene's own model and integrator, on the strobe times n T.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "basins/basins.hpp"
#include "integrate/poincare.hpp"
#include "scenes.hpp"

using namespace cardan;
using namespace cardan::basins;

namespace {

test::LinkCase swing_case() {
  test::LinkCase c;
  c.inertia = "[5.0, 60.0, 33.0]";
  c.omega = 1.15;
  c.damping = 1.0;
  c.count = 4;        // even: no start exactly on the (unstable) hanging state
  c.half_width = 1.0;
  return c;
}

// The strobe points x(n T), n = 1 .. count, of the scene's model from x0 at t = 0.
std::vector<std::vector<double>> strobe(const SceneSpec& scene, const std::vector<double>& x0, std::int64_t count) {
  const Model model = Model::compile(scene.model);
  const double T = drive_period(model);
  std::vector<std::vector<double>> out;
  integrate_at(model, scene.integrator, x0, 0.0, count, [T](std::int64_t i) { return static_cast<double>(i + 1) * T; },
               [&](double, std::span<const double> x) { out.emplace_back(x.begin(), x.end()); });
  return out;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t j = 0; j < a.size(); ++j) d = std::max(d, std::abs(a[j] - b[j]));
  return d;
}

}  // namespace

TEST_CASE("Every attractor of the parametric link is confirmed by following its point again", "[basins]") {
  const SceneSpec scene = test::link_spec(swing_case());
  BasinSettings s;
  s.settle.periods = 1500;
  const BasinResult r = find_attractors(scene, s);
  int periodic = 0, chaotic = 0;
  std::vector<const Attractor*> orbits;
  for (const Attractor& a : r.attractors)
    if (a.kind == AttractorKind::periodic) orbits.push_back(&a);
  for (const Attractor& a : r.attractors) {
    INFO("attractor " << a.id << ": " << name_of(a.kind, attractor_kind_names) << ", phi " << a.point[0] << ", theta "
                      << a.point[1]);
    if (a.kind == AttractorKind::periodic) {
      ++periodic;
      CHECK(a.stable);
      // Stays on it: every m periods for 300 m periods, back within 1e-7 (the angles are sprung:
      // compared as they are).
      const int m = a.period;
      const auto pts = strobe(scene, a.point, 300 * m);
      double worst = 0, spread = 0;
      for (std::size_t n = 0; n < pts.size(); ++n) {
        if ((n + 1) % static_cast<std::size_t>(m) == 0) worst = std::max(worst, max_diff(pts[n], a.point));
      }
      CHECK(worst < 1e-7);
      // A swing, not rest: within a period it moves far from the strobe point.
      const Model model = Model::compile(scene.model);
      const double T = drive_period(model);
      integrate_at(model, scene.integrator, a.point, 0.0, 16, [T](std::int64_t i) { return T * static_cast<double>(i + 1) / 16; },
                   [&](double, std::span<const double> x) {
                     spread = std::max(spread, max_diff(std::vector<double>(x.begin(), x.end()), a.point));
                   });
      CHECK(spread > 0.3);
    } else if (a.kind == AttractorKind::chaotic) {
      ++chaotic;
      // Sensitive: two starts 1e-9 apart are 1e-3 apart within 400 periods.
      std::vector<double> y = a.point;
      y[0] += 1e-9;
      const auto p = strobe(scene, a.point, 400), q = strobe(scene, y, 400);
      double sep = 0;
      for (std::size_t n = 0; n < p.size(); ++n) sep = std::max(sep, max_diff(p[n], q[n]));
      CHECK(sep > 1e-3);
      // And not on its way to a periodic one: no point of the 400 comes within 1e-2 of their orbits.
      double nearest = 1e300;
      for (const auto& x : p)
        for (const Attractor* o : orbits) nearest = std::min(nearest, max_diff(x, o->point));
      CHECK(nearest > 1e-2);
    } else {
      // A start still converging when the budget ran out is no attractor to confirm.
      CHECK(a.kind == AttractorKind::unsettled);
    }
  }
  CHECK(periodic == 2);   // the swing and its mirror image q -> -q
  CHECK(chaotic == 1);
}
