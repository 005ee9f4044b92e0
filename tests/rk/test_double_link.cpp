// The new steppers on the real right-hand side: the paper's double link (issue 3 parameters)
// over 20 s, sampled every 2 s with steps cut to land on the samples. All four pairs at
// rtol = atol = 1e-12 must agree with Verner98 at 1e-14 to 1e-8 rad, and so must odeint's
// fehlberg78 through cardan::integrate_at, an independent implementation.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "integrate/dop853.hpp"
#include "integrate/integrate.hpp"
#include "integrate/verner.hpp"
#include "model/dynamics.hpp"

using State = std::vector<double>;

namespace {

cardan::Model double_link() {
  cardan::ModelSpec spec;
  spec.omega = 0.5;
  for (int i = 0; i < 2; ++i) spec.links.push_back(cardan::LinkSpec{1.0, 20.0, 10.0, {0.005, 0.005, 33.0}, false, 35.005, 0.0, 0.1});
  return cardan::Model::compile(spec);
}

State start(const cardan::Model& model) {
  cardan::InitialSpec init;
  init.phi = {0.2, -0.1};
  init.theta = {0.1, 0.3};
  return cardan::initial_state(model, init);
}

const std::vector<double> kTimes = {0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20};

template <class Stepper>
std::vector<State> samples(const cardan::Model& model, Stepper stepper) {
  const cardan::Dynamics dyn(model);
  auto sys = [&dyn](const State& x, State& dxdt, double t) { dyn(x, dxdt, t); };
  State x = start(model);
  double t = 0, dt = 1e-3;
  std::vector<State> out;
  for (double target : kTimes) {
    while (t < target) {
      double step = std::min(dt, target - t);
      const bool cut = step < dt;
      double t_new = t;
      if (stepper.try_step(sys, x, t_new, step) == boost::numeric::odeint::success) {
        t = cut ? target : t_new;
        dt = cut ? std::max(dt, step) : step;
      } else {
        dt = step;
        REQUIRE(dt > 1e-10);
      }
    }
    out.push_back(x);
  }
  return out;
}

double angle_error(const std::vector<State>& a, const std::vector<State>& b) {
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 4; ++k) e = std::max(e, std::abs(a[i][k] - b[i][k]));
  }
  return e;
}

}  // namespace

TEST_CASE("double link: the Verner pairs, DOP853 and odeint's fehlberg78 agree", "[rk]") {
  using namespace cardan::rk;
  const cardan::Model model = double_link();
  const auto ref = samples(model, Verner98(1e-14, 1e-14));
  const double tol = 1e-12;
  CHECK(angle_error(samples(model, Verner65(tol, tol)), ref) < 1e-8);
  CHECK(angle_error(samples(model, Verner87(tol, tol)), ref) < 1e-8);
  CHECK(angle_error(samples(model, Verner98(tol, tol)), ref) < 1e-8);
  CHECK(angle_error(samples(model, Dop853(tol, tol)), ref) < 1e-8);

  cardan::IntegratorSpec spec;
  spec.method = cardan::Method::fehlberg78;
  spec.rtol = spec.atol = 1e-13;
  std::vector<State> odeint_samples;
  cardan::integrate_at(model, spec, start(model), 0.0, kTimes, [&](double, std::span<const double> x) {
    odeint_samples.emplace_back(x.begin(), x.end());
  });
  CHECK(angle_error(odeint_samples, ref) < 1e-8);
}
