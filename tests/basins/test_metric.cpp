// The state metric of the attractor search: which coordinates are compared modulo 2 pi (the angles
// of joints without a spring), and the distance's scaling of rates by 1/|omega|.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "basins/state_metric.hpp"
#include "scenes.hpp"

using namespace cardan;
using namespace cardan::basins;

TEST_CASE("Angles of springless joints compare modulo 2 pi; sprung angles and rates do not", "[basins]") {
  constexpr double pi = std::numbers::pi;
  SceneSpec s = parse_scene(
      "[model]\nomega = -0.25\n"
      "[[model.link]]\nmass = 1.0\nlength = 1.0\ninertia = [0.1, 0.1, 0.01]\nstiffness = 0.0\n"
      "[[model.link]]\nmass = 1.0\nlength = 1.0\ninertia = [0.1, 0.1, 0.01]\nstiffness = 3.0\n"
      "[initial]\nphi = [0.0, 0.0]\ntheta = [0.0, 0.0]\n",
      "metric.toml");
  const Model model = Model::compile(s.model);
  const StateMetric metric(model);
  REQUIRE(metric.size() == 8);
  CHECK(metric.periodic(0));    // phi1: link 1 has no spring
  CHECK(metric.periodic(1));    // theta1
  CHECK_FALSE(metric.periodic(2));   // phi2: k = 3
  CHECK_FALSE(metric.periodic(3));
  for (int j = 4; j < 8; ++j) CHECK_FALSE(metric.periodic(j));   // rates

  const std::vector<double> a(8, 0.0);
  std::vector<double> b(8, 0.0);
  b[1] = 4 * pi + 1e-7;   // theta1 wound twice more
  CHECK(metric.distance(a, b) == Approx(1e-7).epsilon(1e-6));
  b[1] = 0;
  b[3] = 2 * pi;          // theta2 wound once: the spring holds 2 pi^2 k more
  CHECK(metric.distance(a, b) == Approx(2 * pi));
  b[3] = 0;
  b[5] = 0.01;            // dtheta1, 0.01 rad/s at |omega| = 0.25: 0.04 rad per radian of drive
  CHECK(metric.distance(a, b) == Approx(0.04));
  CHECK(wrap_angle(pi) == Approx(pi));
  CHECK(wrap_angle(-pi) == Approx(pi));
  CHECK(wrap_angle(3 * pi + 0.5) == Approx(-pi + 0.5));
}

TEST_CASE("A scene without a drive has no strobe map", "[basins]") {
  ModelSpec m = test::link_spec({}).model;
  m.omega = 0.0;
  CHECK_THROWS_WITH(StateMetric(Model::compile(m)), Catch::Contains("omega"));
}
