// Damped links whose dynamics do not depend on t settle to rest from every start.
//
// One axisymmetric gimbal link (I1 = I2) has the Lagrangian of docs/model.md,
//   T = 1/2 J1 (phi'^2 + cos^2(phi) theta'^2) + 1/2 I3 (omega - theta' sin(phi))^2,
// with no explicit t: the drive enters only through the constant omega (a gyroscopic term). So the
// Jacobi integral h falls as dh/dt = -c |q'|^2 and the motion ends on an equilibrium, a critical
// point of V + U = -m g e cos(phi) cos(theta) + k/2 (phi^2 + theta^2):
//   m g e sin(phi) cos(theta) = -k phi,   m g e cos(phi) sin(theta) = -k theta.
// Away from 0 these need |sin(x)/x| >= k / (m g e) for both angles, so (k > 0.318 m g e, as here:
// 0.357) |phi|, |theta| < pi, then cos of each < 0; multiplying the two equations,
// [sin(2 phi) / (2 phi)] [sin(2 theta) / (2 theta)] = (k / m g e)^2 > 0.1, while each factor lies in
// [-0.2172, 0]: impossible. So the only equilibrium is phi = theta = 0: the rest state, the drive
// spinning the link about its own axis. Whatever omega is, and however small I3 is (a link the
// drive hardly touches: "undriven"), every start of any grid ends there.
#include <catch2/catch.hpp>

#include <cmath>

#include "basins/basins.hpp"
#include "scenes.hpp"

using namespace cardan;
using namespace cardan::basins;

namespace {

BasinSettings quick() {
  BasinSettings s;
  s.settle.transient = 20;
  s.settle.periods = 600;
  return s;
}

// One attractor, at rest, reached by every cell.
void check_rest(const BasinResult& r) {
  REQUIRE(r.attractors.size() == 1);
  const Attractor& a = r.attractors[0];
  CHECK(a.kind == AttractorKind::fixed_point);
  CHECK(a.period == 1);
  for (double v : a.point) CHECK(std::abs(v) < 1e-8);
  CHECK(a.stable);
  CHECK(r.cell_counts[0] == r.cells.size());
  for (const Start& s : r.cells) CHECK(s.label == 0);
  const auto [S, err] = fraction_of(r.cell_counts[0], r.cells.size());
  CHECK(S == 1.0);
  CHECK(err == 0.0);
}

}  // namespace

TEST_CASE("A damped link the drive hardly touches settles to rest from every start of any grid", "[basins]") {
  test::LinkCase c;
  c.inertia = "[0.005, 0.005, 1e-4]";   // I3 omega 2e3 times smaller than the paper's
  c.damping = 20.0;
  for (int count : {3, 6}) {
    for (double w : {0.5, 1.2}) {
      c.count = count;
      c.half_width = w;
      INFO("grid " << count << " x " << count << " over [-" << w << ", " << w << "]^2");
      check_rest(find_attractors(test::link_spec(c), quick()));
    }
  }
}

TEST_CASE("A damped axisymmetric gimbal link settles to rest at any drive speed", "[basins]") {
  test::LinkCase c;   // the paper's link, I3 = 33: the drive's gyroscopic term is large
  c.count = 4;
  c.half_width = 1.2;
  for (double omega : {0.5, 2.0, -3.0}) {
    c.omega = omega;
    INFO("omega = " << omega);
    check_rest(find_attractors(test::link_spec(c), quick()));
  }
}
