// The hard cases of scenes/hard/: each integrates correctly with its scene's (the README's
// recommended) method, checked against another method or an invariant, or stops with a message
// a user understands.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "integrate/integrate.hpp"
#include "integrate/time_grid.hpp"
#include "integrate/poincare.hpp"
#include "model/energy.hpp"
#include "scene/scene.hpp"

using namespace cardan;

namespace {

const std::string kHard = std::string(CARDAN_SOURCE_DIR) + "/scenes/hard/";

struct Run {
  std::vector<double> t;
  std::vector<std::vector<double>> x;
  std::vector<Energies> e;
  RunStats stats;
};

Run run(const SceneSpec& scene) {
  const Model model = Model::compile(scene.model);
  Run r;
  const int d = model.dofs();
  r.stats = integrate_at(model, scene.integrator, initial_state(model, scene.initial), 0.0,
                         sample_times(scene.simulation.t_end, scene.simulation.sample_dt),
                         [&](double t, std::span<const double> x) {
                           r.t.push_back(t);
                           r.x.emplace_back(x.begin(), x.end());
                           r.e.push_back(energies(model, x.subspan(0, d), x.subspan(d, d), t));
                         });
  return r;
}

double angle_difference(const Run& a, const Run& b, int dofs) {
  double worst = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i)
    for (int k = 0; k < dofs; ++k) worst = std::max(worst, std::abs(a.x[i][k] - b.x[i][k]));
  return worst;
}

}  // namespace

TEST_CASE("stiff joint (k = 1e6): rosenbrock4 agrees with a tight explicit run and damping only removes energy",
          "[hard]") {
  const SceneSpec scene = load_scene(kHard + "stiff_joint.toml");
  REQUIRE((scene.integrator.method == Method::rosenbrock4));
  const Run implicit = run(scene);
  const Run explicit_ = run(load_scene(kHard + "stiff_joint.toml",
                                       {"integrator.method=\"verner87\"", "integrator.rtol=1e-12", "integrator.atol=1e-12"}));
  INFO("rosenbrock4 " << implicit.stats.steps << " steps, verner87 " << explicit_.stats.steps << " steps");
  CHECK(angle_difference(implicit, explicit_, 2) < 1e-6);
  for (std::size_t i = 1; i < implicit.e.size(); ++i) CHECK(implicit.e[i].h <= implicit.e[i - 1].h + 1e-9);
}

TEST_CASE("fast drive (omega = 200): two high-order methods agree and the power balance closes", "[hard]") {
  const SceneSpec scene = load_scene(kHard + "fast_drive.toml");
  const Run a = run(scene);
  const Run b = run(load_scene(kHard + "fast_drive.toml",
                               {"integrator.method=\"dop853\"", "integrator.rtol=1e-12", "integrator.atol=1e-12"}));
  CHECK(angle_difference(a, b, 4) < 1e-6);
  // h(t) - h(0) + int (dL/dt) dt = 0, by Simpson on samples fine enough for the 2 omega terms.
  const Run c = run(load_scene(kHard + "fast_drive.toml", {"simulation.sample_dt=0.0001"}));
  double integral = 0, worst = 0, swing = 0;
  const double dt = 0.0001;
  const Run& b_fine = c;
  for (std::size_t i = 2; i < b_fine.e.size(); i += 2) {
    integral += dt / 3 * (b_fine.e[i - 2].dLdt + 4 * b_fine.e[i - 1].dLdt + b_fine.e[i].dLdt);
    worst = std::max(worst, std::abs(b_fine.e[i].h - b_fine.e[0].h + integral));
    swing = std::max(swing, std::abs(b_fine.e[i].h - b_fine.e[0].h));
  }
  INFO("h varies by " << swing << ", residual " << worst);
  CHECK(worst < 1e-4 * std::max(1.0, swing));
}

TEST_CASE("near gimbal lock with a small I3: integrates, the Jacobi integral holds, methods agree", "[hard]") {
  const SceneSpec scene = load_scene(kHard + "near_gimbal_lock.toml");
  REQUIRE(std::abs(scene.initial.phi[0] - (std::numbers::pi / 2 - 1e-3)) < 1e-12);
  const Run a = run(scene);
  const Run b = run(load_scene(kHard + "near_gimbal_lock.toml",
                               {"integrator.method=\"dop853\"", "integrator.rtol=1e-13", "integrator.atol=1e-13"}));
  CHECK(angle_difference(a, b, 2) < 1e-6);
  double drift = 0, theta_range = 0;
  for (std::size_t i = 0; i < a.e.size(); ++i) {
    drift = std::max(drift, std::abs(a.e[i].h - a.e[0].h));
    theta_range = std::max(theta_range, std::abs(a.x[i][1]));
  }
  INFO("Jacobi drift " << drift << ", |theta_1| up to " << theta_range);
  CHECK(drift < 1e-7);
}

TEST_CASE("zero-inertia link 2 reaching phi_2 = 90 degrees stops with the link, the time and the cause", "[hard]") {
  const SceneSpec scene = load_scene(kHard + "zero_inertia_link2.toml");
  std::vector<double> last;
  try {
    run(scene);
    FAIL("the run should stop at the singularity");
  } catch (const NumericalError& e) {
    const std::string msg = e.what();
    INFO(msg);
    CHECK(e.link == 2);
    CHECK(e.t > 0);
    CHECK(e.t < 0.01);
    CHECK(msg.find("link 2") != std::string::npos);
    CHECK(msg.find("singular mass matrix") != std::string::npos);
    CHECK(msg.find("hint:") != std::string::npos);
  }
}

TEST_CASE("40000 periods of one link: the Jacobi integral stays bounded", "[hard][long]") {
  const SceneSpec scene = load_scene(kHard + "long_single.toml");
  const Model model = Model::compile(scene.model);
  REQUIRE(model.autonomous());
  REQUIRE(scene.poincare->periods == 40000);
  double h0 = 0, drift = 0;
  std::int64_t count = 0;
  poincare_map(model, scene.integrator, *scene.poincare, initial_state(model, scene.initial),
               [&](std::int64_t n, double t, std::span<const double> x) {
                 const double h = energies(model, x.subspan(0, 2), x.subspan(2, 2), t).h;
                 if (n == 0) h0 = h;
                 drift = std::max(drift, std::abs(h - h0));
                 ++count;
               });
  INFO("Jacobi integral h0 = " << h0 << ", largest drift over 40000 periods " << drift);
  CHECK(count == 40000);
  CHECK(drift < 1e-6 * std::abs(h0));
}

TEST_CASE("chaotic double link: runs diverge as a tiny change of the initial state does, whatever the method",
          "[hard]") {
  const SceneSpec scene = load_scene(kHard + "chaotic_double.toml");
  const Run a = run(scene);
  const Run tighter = run(load_scene(kHard + "chaotic_double.toml", {"integrator.rtol=1e-12", "integrator.atol=1e-12"}));
  const Run nudged = run(load_scene(kHard + "chaotic_double.toml",
                                    {"integrator.rtol=1e-12", "integrator.atol=1e-12", "initial.phi=[0.2000000001, -0.1]"}));
  auto diff_at = [](const Run& p, const Run& q, std::size_t i) {
    double d = 0;
    for (int k = 0; k < 4; ++k) d = std::max(d, std::abs(p.x[i][k] - q.x[i][k]));
    return d;
  };
  const std::size_t early = 10, last = a.x.size() - 1;  // t = 20 s and t = 2000 s
  INFO("tolerance 1e-10 vs 1e-12: " << diff_at(a, tighter, early) << " at t = 20 s, " << diff_at(a, tighter, last)
                                    << " at t = 2000 s; a 1e-10 nudge: " << diff_at(nudged, tighter, early) << ", "
                                    << diff_at(nudged, tighter, last));
  CHECK(diff_at(a, tighter, early) < 1e-7);       // short-time agreement: the method is accurate
  CHECK(diff_at(a, tighter, last) > 1e-3);        // long-time divergence ...
  CHECK(diff_at(nudged, tighter, last) > 1e-3);   // ... which a 1e-10 nudge of phi_1 shows too
}

TEST_CASE("rotations past +-pi stay continuous: angles are not wrapped", "[hard]") {
  const SceneSpec scene = load_scene(kHard + "past_pi.toml");
  const Run a = run(scene);
  double most = 0, jump = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    most = std::max(most, std::abs(a.x[i][1]));
    if (i) jump = std::max(jump, std::abs(a.x[i][1] - a.x[i - 1][1]));
  }
  CHECK(most > 4 * std::numbers::pi);
  CHECK(jump < 1.0);
  for (std::size_t i = 1; i < a.e.size(); ++i) CHECK(a.e[i].h == Approx(a.e[0].h).epsilon(1e-8));
}
