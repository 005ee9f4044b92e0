// Poincare maps at exact times, section crossings on the interpolant, and sweeps that give the
// same points whatever the thread count or sharding.
#include <catch2/catch.hpp>

#include "helpers.hpp"

#include <cmath>
#include <numbers>

#include "integrate/poincare.hpp"
#include "scene/scene.hpp"

using namespace cardan;

namespace {

const char* kScene = R"(
[model]
omega = 0.5
[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005
[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005
[initial]
phi = [0.2, -0.1]
theta = [0.1, 0.3]
[integrator]
method = "dopri5"
rtol = 1e-11
atol = 1e-11
[poincare]
kind = "strobe"
periods = 12
transient = 2
phase = 0.25
[sweep]
key = "model.link[*].stiffness"
values = [34.0, 35.005, 36.0]
)";

}  // namespace

TEST_CASE("strobe points are the states at t0 + n T exactly, transient dropped", "[poincare]") {
  const SceneSpec scene = parse_scene(kScene, "inline.toml");
  const Model model = Model::compile(scene.model);
  const MapPoints points = test::scene_map(scene);
  REQUIRE(points.count() == 10);
  const double T = 2 * std::numbers::pi / 0.5;
  // The same states by integrating to each time on its own, with another method.
  IntegratorSpec other = scene.integrator;
  other.method = Method::fehlberg78;
  other.rtol = other.atol = 1e-13;
  for (std::int64_t i = 0; i < points.count(); ++i) {
    const auto row = points.row(i);
    CHECK(row[0] == static_cast<double>(i + 2));
    CHECK(row[1] == (0.25 + row[0]) * T);
    const double t = row[1];
    std::vector<double> x;
    integrate_at(model, other, initial_state(model, scene.initial), 0.0, std::span<const double>(&t, 1),
                 [&](double, std::span<const double> s) { x.assign(s.begin(), s.end()); });
    for (int k = 0; k < 4; ++k) CHECK(std::abs(row[2 + k] - x[k]) < 1e-7);
  }
}

TEST_CASE("section crossings lie on the section to interpolant accuracy, in the asked direction", "[poincare]") {
  SceneSpec scene = parse_scene(kScene, "inline.toml",
                                {"poincare.kind=\"section\"", "poincare.section=\"dtheta1\"", "poincare.value=0.0",
                                 "poincare.direction=\"up\"", "poincare.transient=0"});
  const Model model = Model::compile(scene.model);
  const MapPoints points = test::scene_map(scene);
  REQUIRE(points.count() > 5);
  double t_prev = 0;
  for (std::int64_t i = 0; i < points.count(); ++i) {
    const auto row = points.row(i);
    CHECK(std::abs(row[2 + 5]) < 1e-7);  // dtheta1 on the section (interpolant error only)
    CHECK(row[1] > t_prev);
    t_prev = row[1];
    // upward: a little later dtheta1 is positive
    const double t_after = row[1] + 1e-3;
    double after = 0;
    IntegratorSpec tight = scene.integrator;
    tight.method = Method::fehlberg78;
    tight.rtol = tight.atol = 1e-13;
    integrate_at(model, tight, initial_state(model, scene.initial), 0.0, std::span<const double>(&t_after, 1),
                 [&](double, std::span<const double> s) { after = s[5]; });
    CHECK(after > 0);
  }
}

TEST_CASE("each sweep value's points equal a run of that value alone, for any thread count and shard", "[poincare][sweep]") {
  const SceneSpec scene = parse_scene(kScene, "inline.toml");
  const auto one = test::sweep_maps(scene, 1);
  const auto two = test::sweep_maps(scene, 2);
  const auto shard2 = test::sweep_maps(scene, 2, runs::Shard{2, 2});
  REQUIRE(one.size() == 3);
  REQUIRE(shard2.size() == 1);
  CHECK(shard2[0].index == 1);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(one[i].error.empty());
    CHECK(one[i].map.rows == two[i].map.rows);
    const MapPoints alone = test::scene_map(
        parse_scene(kScene, "inline.toml", {override_text(scene.sweep->key, scene.sweep->values[i])}));
    CHECK(alone.rows == one[i].map.rows);
  }
  CHECK(shard2[0].map.rows == one[1].map.rows);
  CHECK(one[0].map.rows != one[1].map.rows);  // the swept value matters
}

TEST_CASE("sweep workers even out the rounds on the cores", "[poincare][sweep]") {
  CHECK(balanced_workers(2, 9) == 3);   // 4.5 rounds of work instead of 5
  CHECK(balanced_workers(2, 8) == 2);
  CHECK(balanced_workers(2, 7) == 7);
  CHECK(balanced_workers(2, 11) == 2);  // no divisor up to 4 cores: plain
  CHECK(balanced_workers(2, 1) == 2);   // run_sweep caps workers at the job count
  CHECK(balanced_workers(4, 9) == 9);
  CHECK(balanced_workers(0, 5) == 1);   // an unknown core count (0) counts as one
  CHECK(balanced_workers(1, 9) == 1);
}
