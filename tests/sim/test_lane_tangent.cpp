// The variational system in lanes (model/lane_dynamics.hpp, make_lane_tangent_dynamics) against
// TangentSystem::rhs (integrate/tangent_system.hpp) of each lane alone, bit for bit: random
// chains of 1 to 4 links, both kinematics, axisymmetric or not (the closed form too), damped or
// not, a different model, state, tangent vector, time and MEGNO start in every lane, quadratures
// on and off. A singular lane reports the pivot the scalar tangent dynamics throws at.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <vector>

#include "helpers.hpp"
#include "integrate/tangent_system.hpp"
#include "model/lane_dynamics.hpp"

using namespace cardan;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::vector<int> widths_here() {
  std::vector<int> w{2};
  if (lanes_available(4)) {
    w.push_back(4);
  } else {
    WARN("this CPU has no AVX2: width 4 is skipped");
  }
  return w;
}

int compare_tangent_lanes(int width, std::mt19937_64& rng, int links, Kinematics kin, bool axisymmetric, bool damped) {
  std::vector<Model> models;
  for (int l = 0; l < width; ++l) models.push_back(test::random_model(rng, links, kin, axisymmetric, damped));
  const LaneShape shape = LaneShape::of(models[0]);
  auto lanes = make_lane_tangent_dynamics(width, shape);
  const int n4 = models[0].state_size();
  const std::size_t n = tangent_state_size(models[0], 1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), time(0.0, 5e5);
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<double> s(n * static_cast<std::size_t>(width)), t(width), ds(s.size());
    std::vector<std::vector<double>> ss;
    std::vector<TangentSpec> specs;
    for (int l = 0; l < width; ++l) {
      std::vector<double> sl = test::random_state(rng, models[l]);
      for (int i = 0; i < n4; ++i) sl.push_back(unit(rng));
      for (int i = 0; i < 3; ++i) sl.push_back(unit(rng));
      t[l] = trial % 2 ? time(rng) : 0.01 * trial;
      // Quadratures off, counting since before t, or starting at t itself (tau = 0).
      const int mode = (trial + l) % 3;
      const TangentSpec spec{1, mode != 0, mode == 2 ? t[l] : t[l] * 0.5};
      lanes->set_model(l, models[l]);
      lanes->set_quadratures(l, spec.counting, spec.t0);
      for (std::size_t i = 0; i < n; ++i) s[i * width + l] = sl[i];
      ss.push_back(sl);
      specs.push_back(spec);
    }
    LanePivot pivots[kMaxLanes];
    REQUIRE(lanes->evaluate(s.data(), t.data(), ds.data(), pivots) == 0u);
    for (int l = 0; l < width; ++l) {
      const TangentSystem alone(models[l], specs[l]);
      std::vector<double> want(n);
      alone.rhs(ss[l].data(), want.data(), t[l]);
      for (std::size_t i = 0; i < n; ++i) {
        INFO("width " << width << ", " << links << " links, lane " << l << ", entry " << i << ": " << ds[i * width + l]
                      << " vs " << want[i]);
        CHECK(same_bits(ds[i * width + l], want[i]));
        ++compared;
      }
    }
  }
  return compared;
}

}  // namespace

TEST_CASE("the variational system in lanes is bit for bit TangentSystem of each lane", "[lanes][tangent]") {
  std::mt19937_64 rng(211);
  for (int width : widths_here()) {
    int compared = 0;
    for (int links = 1; links <= 4; ++links)
      for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke})
        for (bool axisymmetric : {false, true})
          for (bool damped : {false, true})
            compared += compare_tangent_lanes(width, rng, links, kin, axisymmetric, damped);
    CHECK(compared > 20000);
  }
}

TEST_CASE("a singular lane of the variational system reports the scalar tangent's pivot", "[lanes][tangent]") {
  ModelSpec spec;
  spec.omega = 0.5;
  for (int i = 0; i < 2; ++i) spec.links.push_back(LinkSpec{1.0, 1.0, 0.5, {0.1, 0.1, 0.05}, false, 1.0, 0.0, 0.1});
  spec.links[1].inertia = {0.0, 0.0, 0.0};
  const Model model = Model::compile(spec);
  const std::size_t n = tangent_state_size(model, 1);
  for (int width : widths_here()) {
    auto lanes = make_lane_tangent_dynamics(width, LaneShape::of(model));
    std::vector<double> s(n * static_cast<std::size_t>(width)), t(width, 0.3), ds(s.size());
    std::vector<double> base{0.1, 0.2, 0.3, -0.2, 0.0, 0.1, 0.2, 0.0, 0.5, 0.5, 0.5, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    REQUIRE(base.size() == n);
    std::vector<std::vector<double>> ss(width, base);
    ss[1][2] = 1.5707963267948966;  // lane 1 singular
    for (int l = 0; l < width; ++l) {
      lanes->set_model(l, model);
      lanes->set_quadratures(l, true, 0.0);
      for (std::size_t i = 0; i < n; ++i) s[i * width + l] = ss[l][i];
    }
    LanePivot pivots[kMaxLanes];
    CHECK(lanes->evaluate(s.data(), t.data(), ds.data(), pivots) == 2u);
    const TangentSystem alone(model, TangentSpec{1, true, 0.0});
    std::vector<double> want(n);
    try {
      alone.rhs(ss[1].data(), want.data(), 0.3);
      FAIL("the scalar tangent dynamics did not throw");
    } catch (const SingularMassMatrix& e) {
      CHECK(pivots[1].dof == e.dof);
      CHECK(same_bits(pivots[1].pivot, e.pivot));
      CHECK(same_bits(pivots[1].scale, e.scale));
    }
    for (int l = 0; l < width; ++l) {
      if (l == 1) continue;
      alone.rhs(ss[l].data(), want.data(), 0.3);
      for (std::size_t i = 0; i < n; ++i) CHECK(same_bits(ds[i * width + l], want[i]));
    }
  }
}

TEST_CASE("the plain lane dynamics have no quadratures", "[lanes][tangent]") {
  std::mt19937_64 rng(5);
  const Model m = test::random_model(rng, 2, Kinematics::gimbal, false);
  auto lanes = make_lane_dynamics(2, LaneShape::of(m));
  CHECK_THROWS_AS(lanes->set_quadratures(0, true, 0.0), std::logic_error);
}
