// Lane evaluators (model/lane_dynamics.hpp) against the scalar Dynamics, bit for bit: random
// chains of 1 to 4 links, both kinematics, with and without damping, axisymmetric or not (the
// closed form too), a different model, state and time in every lane; angles beyond pi/4 and
// large drive angles take the reduction of sincos.hpp, the largest libm's sincos. A singular
// lane is reported with the pivot the scalar code throws, and leaves the others exact. Width 4
// runs only on CPUs with AVX2.
// The variational system's evaluator (make_lane_tangent_dynamics) the same way against
// TangentSystem::rhs (integrate/tangent_system.hpp): a tangent vector, a time and a MEGNO start
// per lane, the quadratures off, running, or starting at that very time.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "helpers.hpp"
#include "integrate/tangent_system.hpp"
#include "model/dynamics.hpp"
#include "model/lane_dynamics.hpp"
#include "model/lanes.hpp"

using namespace cardan;

namespace {

using test::same_bits;

std::vector<int> widths_here() {
  std::vector<int> w{2};
  if (lanes_available(4)) {
    w.push_back(4);
  } else {
    WARN("this CPU has no AVX2: width 4 is skipped");
  }
  return w;
}

// W lanes of models of one shape, states and times; returns the number of entries compared.
int compare_lanes(int width, std::mt19937_64& rng, int links, Kinematics kin, bool axisymmetric, bool damped) {
  std::vector<Model> models;
  for (int l = 0; l < width; ++l) models.push_back(test::random_model(rng, links, kin, axisymmetric, damped));
  const LaneShape shape = LaneShape::of(models[0]);
  for (const Model& m : models) REQUIRE(LaneShape::of(m) == shape);
  auto lanes = make_lane_dynamics(width, shape);
  for (int l = 0; l < width; ++l) lanes->set_model(l, models[l]);

  const int n = models[0].state_size();
  // Times to 5e5 s put drive angles past pi/4 and up to about 1e6 rad (the reduction); from 2e6 s
  // some lanes' drive angles pass 2^20 pi/2 (libm's sincos) beside lanes that do not.
  std::uniform_real_distribution<double> wide(-2.5, 2.5), time(0.0, 5e5), far(2e6, 2e7);
  int compared = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> x(static_cast<std::size_t>(n * width)), t(width), dx(x.size());
    std::vector<std::vector<double>> xs;
    for (int l = 0; l < width; ++l) {
      std::vector<double> xl = test::random_state(rng, models[l]);
      if (trial % 3 == 1)
        for (int i = 0; i < models[l].dofs(); ++i) xl[i] = wide(rng);  // past pi/4: the reduction
      t[l] = trial % 2 ? (trial % 4 == 3 && rng() % 2 ? far(rng) : time(rng)) : 0.01 * trial;
      for (int i = 0; i < n; ++i) x[i * width + l] = xl[i];
      xs.push_back(xl);
    }
    LanePivot pivots[kMaxLanes];
    const unsigned singular = lanes->evaluate(x.data(), t.data(), dx.data(), pivots);
    REQUIRE(singular == 0u);
    for (int l = 0; l < width; ++l) {
      Dynamics dyn(models[l]);
      std::vector<double> want(n);
      dyn(xs[l], want, t[l]);
      for (int i = 0; i < n; ++i) {
        INFO("width " << width << ", " << links << " links, lane " << l << ", entry " << i << ": " << dx[i * width + l]
                      << " vs " << want[i]);
        CHECK(same_bits(dx[i * width + l], want[i]));
        ++compared;
      }
    }
  }
  return compared;
}

// The variational system's lanes against TangentSystem::rhs of each lane alone.
int compare_tangent_lanes(int width, std::mt19937_64& rng, int links, Kinematics kin, bool axisymmetric, bool damped) {
  std::vector<Model> models;
  for (int l = 0; l < width; ++l) models.push_back(test::random_model(rng, links, kin, axisymmetric, damped));
  const LaneShape shape = LaneShape::of(models[0]);
  auto lanes = make_lane_tangent_dynamics(width, shape);
  const int n4 = models[0].state_size();
  const std::size_t n = tangent_state_size(models[0], 1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), time(0.0, 5e5), far(2e6, 2e7);
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<double> s(n * static_cast<std::size_t>(width)), t(width), ds(s.size());
    std::vector<std::vector<double>> ss;
    std::vector<TangentSpec> specs;
    for (int l = 0; l < width; ++l) {
      std::vector<double> sl = test::random_state(rng, models[l]);
      for (int i = 0; i < n4; ++i) sl.push_back(unit(rng));
      for (int i = 0; i < 3; ++i) sl.push_back(unit(rng));
      t[l] = trial % 2 ? (trial % 4 == 3 && rng() % 2 ? far(rng) : time(rng)) : 0.01 * trial;  // as above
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

TEST_CASE("lane evaluations are bit for bit the scalar dynamics of each lane", "[lanes]") {
  std::mt19937_64 rng(101);
  for (int width : widths_here()) {
    int compared = 0;
    for (int links = 1; links <= 4; ++links)
      for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke})
        for (bool axisymmetric : {false, true})
          for (bool damped : {false, true}) compared += compare_lanes(width, rng, links, kin, axisymmetric, damped);
    CHECK(compared > 10000);
  }
}

TEST_CASE("the closed form of one axisymmetric gimbal link runs in lanes too", "[lanes]") {
  std::mt19937_64 rng(102);
  const Model m = test::random_model(rng, 1, Kinematics::gimbal, true);
  REQUIRE(m.closed_form());
  for (int width : widths_here()) CHECK(compare_lanes(width, rng, 1, Kinematics::gimbal, true, true) > 0);
}

TEST_CASE("a singular lane reports the scalar code's pivot and message, and leaves the other lanes exact", "[lanes]") {
  // Link 2 without inertia at phi_2 = 90 deg: theta_2 no longer moves the chain.
  ModelSpec spec;
  spec.omega = 0.5;
  for (int i = 0; i < 2; ++i) spec.links.push_back(LinkSpec{1.0, 1.0, 0.5, {0.1, 0.1, 0.05}, false, 1.0, 0.0, 0.1});
  spec.links[1].inertia = {0.0, 0.0, 0.0};
  const Model model = Model::compile(spec);
  for (int width : widths_here()) {
    auto lanes = make_lane_dynamics(width, LaneShape::of(model));
    const int n = model.state_size();
    std::vector<double> x(static_cast<std::size_t>(n * width)), t(width, 0.3), dx(x.size());
    std::vector<std::vector<double>> xs(width, std::vector<double>{0.1, 0.2, 0.3, -0.2, 0.0, 0.1, 0.2, 0.0});
    xs[1][2] = 1.5707963267948966;  // lane 1 singular
    for (int l = 0; l < width; ++l) {
      lanes->set_model(l, model);
      for (int i = 0; i < n; ++i) x[i * width + l] = xs[l][i];
    }
    LanePivot pivots[kMaxLanes];
    const unsigned singular = lanes->evaluate(x.data(), t.data(), dx.data(), pivots);
    CHECK(singular == 2u);
    Dynamics dyn(model);
    std::vector<double> want(n);
    try {
      dyn(xs[1], want, 0.3);
      FAIL("the scalar dynamics did not throw");
    } catch (const SingularMassMatrix& e) {
      CHECK(pivots[1].dof == e.dof);
      CHECK(same_bits(pivots[1].pivot, e.pivot));
      CHECK(same_bits(pivots[1].scale, e.scale));
      // The ensemble driver's error for the lane: the scalar run's text, time and link.
      const detail::LostPivot lost(pivots[1].dof, pivots[1].pivot, pivots[1].diagonal, pivots[1].scale);
      const SingularMassMatrix from_lane(model, lost, xs[1].data(), 0.3);
      CHECK(std::string(from_lane.what()) == e.what());
      CHECK(from_lane.link == e.link);
      CHECK(same_bits(from_lane.t, e.t));
    }
    for (int l = 0; l < width; ++l) {
      if (l == 1) continue;
      dyn(xs[l], want, 0.3);
      for (int i = 0; i < n; ++i) CHECK(same_bits(dx[i * width + l], want[i]));
    }
  }
}

TEST_CASE("lanes' sin_cos is the scalar sin_cos in every lane", "[lanes][sincos]") {
  std::mt19937_64 rng(103);
  std::uniform_real_distribution<double> u(-1.2, 1.2), drive(-2e6, 2e6);
  const double edge = detail::kQuarterPi, far = detail::kReducedMax;
  std::vector<double> xs = {0.0, -0.0, edge, -edge, std::nextafter(edge, 1.0), std::nextafter(-edge, -1.0), 1e5,
                            -3.0, INFINITY, -INFINITY, std::nan(""), 1e-300, 5e-324, far, -far,
                            std::nextafter(far, INFINITY), 1e300, 1.5707963267948966, 3.141592653589793};
  for (int i = 0; i < 40000; ++i) {
    switch (i % 5) {
      case 0: xs.push_back(std::ldexp(u(rng), -(i % 40))); break;
      case 1: xs.push_back(drive(rng)); break;                                        // the three paths mixed
      case 2: xs.push_back(static_cast<double>(rng() % (1u << 20)) * 1.5707963267948966); break;  // near k pi/2
      default: xs.push_back(u(rng));
    }
  }
  std::shuffle(xs.begin(), xs.end(), rng);
  auto check = [&]<int W>(std::integral_constant<int, W>) {
    using L = Lanes<W>;
    for (std::size_t i = 0; i + W <= xs.size(); i += W) {
      const L x = L::load(&xs[i]);
      L s, c;
      sin_cos(x, s, c);
      for (int l = 0; l < W; ++l) {
        double ws, wc;
        detail::sin_cos(xs[i + l], ws, wc);
        INFO("width " << W << ", x = " << xs[i + l]);
        CHECK(same_bits(s[l], ws));
        CHECK(same_bits(c[l], wc));
      }
    }
  };
  // Width 4 is the AVX2 unit's, tested through its evaluator (above): this unit has no AVX.
  check(std::integral_constant<int, 2>{});
}

TEST_CASE("lanes' abs, max and comparisons choose as the scalar functions do", "[lanes]") {
  using L2 = Lanes<2>;
  const std::vector<double> v = {0.0, -0.0, 1.0, -1.0, std::nan(""), INFINITY, -INFINITY, 5e-324};
  for (double a : v)
    for (double b : v) {
      const double pa[2] = {a, b}, pb[2] = {b, a};
      const L2 x = L2::load(pa), y = L2::load(pb);
      const L2 mx = max(x, y), ab = abs(x);
      for (int l = 0; l < 2; ++l) {
        INFO(pa[l] << " and " << pb[l]);
        CHECK(same_bits(mx[l], std::max(pa[l], pb[l])));
        CHECK(same_bits(ab[l], std::abs(pa[l])));
        CHECK(((x < y)[l] != 0) == (pa[l] < pb[l]));
        CHECK(((x <= y)[l] != 0) == (pa[l] <= pb[l]));
        CHECK(((x == y)[l] != 0) == (pa[l] == pb[l]));
      }
    }
}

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
