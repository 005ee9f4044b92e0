// Integration: invariants along trajectories (docs/model.md checks 2, 3, 5), convergence orders
// (check 6), exact sample times, and runs that must stop with a clear reason.
#include <catch2/catch.hpp>

#include <boost/numeric/odeint.hpp>

#include <numbers>

#include "helpers.hpp"
#include "integrate/integrate.hpp"
#include "integrate/methods.hpp"
#include "integrate/time_grid.hpp"
#include "model/dynamics.hpp"
#include "model/energy.hpp"

using namespace cardan;
using namespace cardan::test;

namespace {

ModelSpec paper_links(int n, Kinematics kin = Kinematics::gimbal) {
  ModelSpec spec;
  spec.kinematics = kin;
  spec.omega = 0.5;
  for (int i = 0; i < n; ++i) spec.links.push_back(LinkSpec{1.0, 20.0, 10.0, {0.005, 0.005, 33.0}, false, 35.005, 0.0, 0.1});
  return spec;
}

IntegratorSpec tight(Method method = Method::dopri5, double tol = 1e-11) {
  IntegratorSpec s;
  s.method = method;
  s.rtol = s.atol = tol;
  return s;
}

struct Sample {
  double t;
  std::vector<double> x;
  Energies e;
};

std::vector<Sample> run(const Model& model, const IntegratorSpec& integrator, std::vector<double> x0, double t_end,
                        double dt) {
  std::vector<Sample> out;
  const auto times = sample_times(t_end, dt);
  const int d = model.dofs();
  integrate_at(model, integrator, std::move(x0), 0.0, times, [&](double t, std::span<const double> x) {
    out.push_back({t, {x.begin(), x.end()}, energies(model, x.subspan(0, d), x.subspan(d, d), t)});
  });
  return out;
}

}  // namespace

TEST_CASE("the Jacobi integral is conserved where L has no explicit t", "[integrate][check2]") {
  struct Case {
    const char* name;
    ModelSpec spec;
  };
  std::vector<Case> cases{{"one gimbal link, I1 = I2", paper_links(1)},
                          {"two hooke links", paper_links(2, Kinematics::hooke)},
                          {"three hooke links", paper_links(3, Kinematics::hooke)}};
  cases[1].spec.links[1].inertia = {0.3, 0.2, 0.1};
  for (const auto& c : cases) {
    const Model model = Model::compile(c.spec);
    REQUIRE(model.autonomous());
    std::vector<double> x0(model.state_size(), 0.0);
    x0[0] = 0.3;
    x0[1] = 0.2;
    if (model.links() > 1) x0[3] = -0.25;
    const auto samples = run(model, tight(), x0, 60.0, 0.5);
    double drift = 0;
    for (const auto& s : samples) drift = std::max(drift, std::abs(s.e.h - samples[0].e.h));
    INFO(c.name << ": h(0) = " << samples[0].e.h << ", drift " << drift);
    CHECK(drift < 1e-7 * std::max(1.0, std::abs(samples[0].e.h)));
    // and something happened: the energy of the swing is not trivially constant
    double swing = 0;
    for (const auto& s : samples) swing = std::max(swing, std::abs(s.x[0] - x0[0]));
    CHECK(swing > 0.1);
  }
}

TEST_CASE("power balance holds for the nonautonomous double gimbal chain", "[integrate][check3]") {
  for (const double c : {0.0, 0.3}) {
    ModelSpec spec = paper_links(2);
    spec.links[1].inertia = {2.0, 1.5, 0.4};  // link 2 not axisymmetric: the drive does work
    spec.links[0].damping = spec.links[1].damping = c;
    const Model model = Model::compile(spec);
    REQUIRE_FALSE(model.autonomous());
    const double dt = 0.01;
    const auto s = run(model, tight(Method::dopri5, 1e-12), {0.2, 0.1, -0.1, 0.3, 0, 0, 0, 0}, 20.0, dt);
    // Simpson's rule on the power dL/dt + sum c q'^2, compared at every even sample.
    double integral = 0, worst = 0, change = 0;
    for (std::size_t i = 2; i < s.size(); i += 2) {
      auto p = [&](std::size_t k) { return s[k].e.dLdt + s[k].e.dissipation; };
      integral += dt / 3 * (p(i - 2) + 4 * p(i - 1) + p(i));
      worst = std::max(worst, std::abs(s[i].e.h - s[0].e.h + integral));
      change = std::max(change, std::abs(s[i].e.h - s[0].e.h));
    }
    INFO("damping " << c << ": h varies by " << change << ", balance residual " << worst);
    CHECK(change > 1e-2);  // the drive really does work on the chain
    CHECK(worst < 1e-6 * change);
  }
}

TEST_CASE("with damping the Jacobi integral decreases monotonically", "[integrate][check5]") {
  for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
    ModelSpec spec = paper_links(kin == Kinematics::gimbal ? 1 : 2, kin);
    for (auto& l : spec.links) l.damping = 0.5;
    const Model model = Model::compile(spec);
    REQUIRE(model.autonomous());
    std::vector<double> x0(model.state_size(), 0.0);
    x0[0] = 0.4;
    x0[1] = -0.3;
    const auto s = run(model, tight(), x0, 30.0, 0.05);
    for (std::size_t i = 1; i < s.size(); ++i) CHECK(s[i].e.h <= s[i - 1].e.h + 1e-10);
    CHECK(s.back().e.h < s.front().e.h - 0.5);
  }
}

namespace {

// Final-state error of a fixed-step stepper against a tight reference.
template <class Stepper>
double fixed_step_error(const Model& model, const std::vector<double>& x0, double t_end, int steps,
                        const std::vector<double>& reference) {
  Dynamics dyn(model);
  Stepper stepper;
  std::vector<double> x = x0;
  const double dt = t_end / steps;
  for (int i = 0; i < steps; ++i) stepper.do_step(std::ref(dyn), x, i * dt, dt);
  double err = 0;
  for (int i = 0; i < model.dofs(); ++i) err = std::max(err, std::abs(x[i] - reference[i]));
  return err;
}

template <class Stepper>
double observed_order(const Model& model, const std::vector<double>& x0, double t_end, int steps,
                      const std::vector<double>& reference) {
  const double e1 = fixed_step_error<Stepper>(model, x0, t_end, steps, reference);
  const double e2 = fixed_step_error<Stepper>(model, x0, t_end, 2 * steps, reference);
  return std::log2(e1 / e2);
}

}  // namespace

TEST_CASE("errors fall at each stepper's order as the step shrinks", "[integrate][check6]") {
  namespace odeint = boost::numeric::odeint;
  using State = std::vector<double>;
  ModelSpec spec = paper_links(2);
  spec.links[1].inertia = {2.0, 1.5, 0.4};
  const Model model = Model::compile(spec);
  const std::vector<double> x0{0.2, 0.1, -0.1, 0.3, 0, 0, 0, 0};
  const double t_end = 4.0;
  std::vector<double> reference;
  run(model, tight(Method::fehlberg78, 1e-14), x0, t_end, t_end).back().x.swap(reference);
  CHECK(observed_order<odeint::runge_kutta4<State>>(model, x0, t_end, 100, reference) == Approx(4).margin(0.3));
  CHECK(observed_order<odeint::runge_kutta_cash_karp54<State>>(model, x0, t_end, 200, reference) == Approx(5).margin(0.4));
  CHECK(observed_order<odeint::runge_kutta_dopri5<State>>(model, x0, t_end, 200, reference) == Approx(5).margin(0.4));
  CHECK(observed_order<odeint::runge_kutta_fehlberg78<State>>(model, x0, t_end, 40, reference) == Approx(8).margin(0.8));
  // cardan's own fixed-step path (grid plus partial steps) keeps rk4's order at off-grid samples
  auto rk4 = [&](double dt) {
    IntegratorSpec s;
    s.method = Method::rk4;
    s.dt = dt;
    const auto out = run(model, s, x0, 3.9, 3.9);
    double err = 0;
    const auto ref = run(model, tight(Method::fehlberg78, 1e-14), x0, 3.9, 3.9).back().x;
    for (int i = 0; i < 4; ++i) err = std::max(err, std::abs(out.back().x[i] - ref[i]));
    return err;
  };
  CHECK(std::log2(rk4(0.04) / rk4(0.02)) == Approx(4).margin(0.4));
}

TEST_CASE("every method reaches the same trajectory, sampled at exactly the requested times", "[integrate]") {
  ModelSpec spec = paper_links(2);
  const Model model = Model::compile(spec);
  const std::vector<double> x0{0.2, 0.1, -0.1, 0.3, 0, 0, 0, 0};
  const auto ref = run(model, tight(Method::fehlberg78, 1e-13), x0, 10.0, 0.37);
  for (std::size_t m = 1; m < method_names.size(); ++m) {
    const Method method = static_cast<Method>(m);
    // rosenbrock4's embedded order-3 estimate is looser for the same tolerance.
    IntegratorSpec s = tight(method, method == Method::rosenbrock4 ? 1e-11 : 1e-10);
    s.dt = method == Method::rk4 || method == Method::adams_bashforth_moulton ? 2e-3 : 1e-3;
    const auto out = run(model, s, x0, 10.0, 0.37);
    REQUIRE(out.size() == ref.size());
    double err = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      CHECK(out[i].t == ref[i].t);
      for (int k = 0; k < 4; ++k) err = std::max(err, std::abs(out[i].x[k] - ref[i].x[k]));
    }
    INFO(cardan::method_names[static_cast<std::size_t>(method)] << ": largest angle error " << err);
    CHECK(err < 1e-6);
  }
}

TEST_CASE("a zero-inertia link reaching phi = 90 degrees stops with the link, the time and the cause",
          "[integrate][hard]") {
  ModelSpec spec = paper_links(2);
  spec.links[1].inertia = {0.0, 0.0, 0.0};
  spec.links[1].stiffness = 0.0;
  spec.links[0].stiffness = 0.0;
  spec.omega = 0.0;
  const Model model = Model::compile(spec);
  // Link 2 swung in the plane theta = 0 hard enough to go over the top through phi_2 = 90 deg:
  // the steps jump over the exact point, where M has rank 3, yet the run must not go on.
  std::vector<double> x0{0.0, 0.0, 1.2, 0.0, 0.0, 0.0, 3.0, 0.0};
  double last_t = -1, last_phi2 = 0;
  try {
    const auto times = sample_times(20.0, 0.01);
    integrate_at(model, tight(), x0, 0.0, times, [&](double t, std::span<const double> x) {
      for (double v : x) REQUIRE(std::isfinite(v));
      last_t = t;
      last_phi2 = x[2];
    });
    FAIL("the run should have stopped");
  } catch (const NumericalError& e) {
    INFO(e.what());
    CHECK(e.link == 2);
    CHECK(e.t > 0);
    CHECK(e.t >= last_t);
    CHECK(e.t < last_t + 0.01);  // the crossing, not the end of the step that jumped it
    CHECK(std::abs(last_phi2 - std::numbers::pi / 2) < 0.05);
    CHECK(std::string(e.what()).find("singular mass matrix") != std::string::npos);
    CHECK(std::string(e.what()).find("zero inertia") != std::string::npos);
  }
}

TEST_CASE("a step budget stops the run with a clear message", "[integrate]") {
  const Model model = Model::compile(paper_links(2));
  IntegratorSpec s = tight();
  s.method = Method::cash_karp54;
  s.max_steps = 50;
  try {
    run(model, s, {0.2, 0.1, -0.1, 0.3, 0, 0, 0, 0}, 100.0, 1.0);
    FAIL("should stop");
  } catch (const NumericalError& e) {
    CHECK(std::string(e.what()).find("step budget exceeded") != std::string::npos);
  }
}

TEST_CASE("a non-finite state stops the run instead of being integrated", "[integrate]") {
  const Model model = Model::compile(paper_links(1));
  std::vector<double> x0{0.2, std::nan(""), 0, 0};
  CHECK_THROWS_AS(run(model, tight(), x0, 1.0, 0.1), NumericalError);
}

TEST_CASE("the method table has one row per name, in the enum's order", "[integrate]") {
  for (std::size_t m = 0; m < cardan::method_names.size(); ++m)
    CHECK(static_cast<std::size_t>(cardan::method_table[m].method) == m);
  CHECK((cardan::method_info(cardan::Method::rk4).kind == cardan::MethodKind::fixed_step));
  CHECK((cardan::method_info(cardan::Method::dopri5).kind == cardan::MethodKind::dense_output));
}
