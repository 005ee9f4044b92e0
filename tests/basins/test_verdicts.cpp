// The verdicts on a start that does not settle, on orbits whose nature is known independently
// (docs/chaos.md measured them): the paper's undamped single link from (0.3, 0.2) lies on a torus
// (MEGNO -> 2), the undamped double link from (0.2, -0.1; 0.1, 0.3) is chaotic (MEGNO 12 .. 28 after
// 200 periods at every k of the k-series); and a damped double link too slow to settle within the
// budget is still converging, which a budget 20 times longer confirms by settling it at rest.
#include <catch2/catch.hpp>

#include <cmath>

#include "basins/basins.hpp"
#include "scenes.hpp"

using namespace cardan;
using namespace cardan::basins;

namespace {

const char* kLink = R"(
[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005
damping = DAMPING
)";

// The paper's chain of `links` links with damping c, one start (phi_1(0), theta_1(0)) as its [scan].
SceneSpec chain(int links, double c, const std::string& start) {
  std::string link = kLink;
  link.replace(link.find("DAMPING"), 7, format_number(c));
  std::string text = "[model]\nomega = 0.5\n";
  for (int i = 0; i < links; ++i) text += link;
  text += start + "[integrator]\nrtol = 1e-10\natol = 1e-10\n";
  return parse_scene(text, "verdicts.toml");
}

BasinSettings budget(std::int64_t periods) {
  BasinSettings s;
  s.settle.transient = 50;
  s.settle.periods = periods;
  return s;
}

}  // namespace

TEST_CASE("A start on a torus is quasi_periodic, a chaotic one chaotic", "[basins]") {
  {
    const SceneSpec single = chain(1, 0.0,
                                   "[initial]\nphi = [0.3]\ntheta = [0.2]\n[scan]\nx = {key = \"initial.phi[0]\", values = [0.3]}\n"
                                   "y = {key = \"initial.theta[0]\", values = [0.2]}\n");
    const BasinResult r = find_attractors(single, budget(400));
    REQUIRE(r.attractors.size() == 1);
    CHECK(r.attractors[0].kind == AttractorKind::quasi_periodic);
    CHECK(r.attractors[0].megno > 1.0);
    CHECK(r.attractors[0].megno < 2.5);
    CHECK(r.attractors[0].period == 0);
  }
  {
    const SceneSpec twin = chain(2, 0.0,
                                 "[initial]\nphi = [0.2, -0.1]\ntheta = [0.1, 0.3]\n[scan]\n"
                                 "x = {key = \"initial.phi[0]\", values = [0.2]}\ny = {key = \"initial.theta[1]\", values = [0.3]}\n");
    const BasinResult r = find_attractors(twin, budget(200));
    REQUIRE(r.attractors.size() == 1);
    CHECK(r.attractors[0].kind == AttractorKind::chaotic);
    CHECK(r.attractors[0].megno > 4);
    CHECK(r.attractors[0].exponent > 0.005);
  }
}

TEST_CASE("A damped start still converging when the budget ends is unsettled, and settles at rest given longer", "[basins]") {
  const SceneSpec slow = chain(2, 1.0,
                               "[initial]\nphi = [0.0, 0.2]\ntheta = [0.0, 0.0]\n[scan]\n"
                               "x = {key = \"initial.phi[1]\", values = [0.2]}\ny = {key = \"initial.theta[1]\", values = [0.0]}\n");
  const BasinResult short_run = find_attractors(slow, budget(300));
  REQUIRE(short_run.attractors.size() == 1);
  CHECK(short_run.attractors[0].kind == AttractorKind::unsettled);
  const BasinResult long_run = find_attractors(slow, budget(6000));
  REQUIRE(long_run.attractors.size() == 1);
  CHECK(long_run.attractors[0].kind == AttractorKind::fixed_point);
  for (double v : long_run.attractors[0].point) CHECK(std::abs(v) < 1e-8);
  CHECK(long_run.attractors[0].stable);
}
