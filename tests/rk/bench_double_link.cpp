// Work-precision of the Verner and DOP853 steppers on the paper's double link (issue 3): two
// gimbal links, m = 1, L = 20, e = 10, I = (0.005, 0.005, 33), k = 35.005, omega = 0.5, g = 9.81,
// phi = (0.2, -0.1), theta = (0.1, 0.3), at rest, 0..200 s, samples every 2 s (101).
//
// Error: the largest |angle - reference| over the samples and the four angles; the reference is
// Verner98 at rtol = atol = 1e-14, and its own error is estimated against DOP853 at 1e-14.
// Steps are cut to land on the sample times, as the stepping loop of integrate.cpp does; the
// first trial step is 1e-3 s. odeint's dopri5 and fehlberg78 run through cardan::integrate_at.
//
// Usage: cardan_bench_rk [--quick|--full] [METHOD]   (--quick: tolerances 1e-6, 1e-8, 1e-10 only)
// Methods: verner65, verner87, verner98, dop853 (dop853.f's controller), dop853_scipyctl (scipy's
// step ratio limits), *_pi04 (Lund stabilisation beta = 0.04), and odeint's dopri5, fehlberg78.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "integrate/dop853.hpp"
#include "integrate/integrate.hpp"
#include "integrate/verner.hpp"
#include "model/dynamics.hpp"
#include "model/model.hpp"

namespace {

using State = std::vector<double>;
namespace odeint = boost::numeric::odeint;

struct Result {
  std::vector<State> samples;
  long evals = 0, steps = 0, rejected = 0;
  double seconds = 0;
};

cardan::Model double_link() {
  cardan::ModelSpec spec;
  spec.omega = 0.5;
  spec.gravity = 9.81;
  for (int i = 0; i < 2; ++i) spec.links.push_back(cardan::LinkSpec{1.0, 20.0, 10.0, {0.005, 0.005, 33.0}, false, 35.005, 0.0, 0.1});
  return cardan::Model::compile(spec);
}

// The controlled loop of integrate.cpp: steps cut to land on each sample time.
template <class Stepper>
Result run(const cardan::Model& model, Stepper stepper, const State& x0, const std::vector<double>& times) {
  Result r;
  const auto start = std::chrono::steady_clock::now();
  cardan::Dynamics dyn(model);
  auto sys = [&dyn](const State& x, State& dxdt, double t) { dyn(x, dxdt, t); };
  State x = x0;
  double t = 0, dt = 1e-3;
  for (double target : times) {
    while (t < target) {
      double step = std::min(dt, target - t);
      const bool cut = step < dt;
      double t_new = t;
      if (stepper.try_step(sys, x, t_new, step) == odeint::success) {
        t = cut ? target : t_new;
        dt = cut ? std::max(dt, step) : step;
        ++r.steps;
      } else {
        ++r.rejected;
        dt = step;
        if (dt < 1e-12) {
          std::fprintf(stderr, "step size underflow at t = %g\n", t);
          std::exit(1);
        }
      }
    }
    r.samples.push_back(x);
  }
  r.evals = dyn.evaluations;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

Result run_odeint(const cardan::Model& model, const std::string& method, double tol, const State& x0,
                  const std::vector<double>& times) {
  cardan::IntegratorSpec spec;
  const auto it = std::find(cardan::method_names.begin(), cardan::method_names.end(), method);
  if (it == cardan::method_names.end()) throw std::invalid_argument("unknown method " + method);
  spec.method = static_cast<cardan::Method>(it - cardan::method_names.begin());
  spec.rtol = spec.atol = tol;
  Result r;
  const auto stats = cardan::integrate_at(model, spec, x0, 0.0, times, [&](double, std::span<const double> x) {
    r.samples.emplace_back(x.begin(), x.end());
  });
  r.evals = stats.rhs_evals;
  r.steps = stats.steps;
  r.rejected = stats.rejected;
  r.seconds = stats.seconds;
  return r;
}

double angle_error(const Result& a, const Result& ref) {
  double e = 0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    for (int k = 0; k < 4; ++k) e = std::max(e, std::abs(a.samples[i][k] - ref.samples[i][k]));
  }
  return e;
}

Result run_method(const std::string& m, const cardan::Model& model, double tol, const State& x0,
                  const std::vector<double>& times) {
  using namespace cardan::rk;
  if (m == "verner65") return run(model, Verner65(tol, tol), x0, times);
  if (m == "verner87") return run(model, Verner87(tol, tol), x0, times);
  if (m == "verner98") return run(model, Verner98(tol, tol), x0, times);
  if (m == "dop853") return run(model, Dop853(tol, tol), x0, times);
  if (m == "dop853_scipyctl") return run(model, Dop853(tol, tol, scipy_control), x0, times);
  if (m == "verner87_pi04") return run(model, Verner87(tol, tol, {0.9, 0.2, 10.0, 0.04}), x0, times);
  if (m == "verner98_pi04") return run(model, Verner98(tol, tol, {0.9, 0.2, 10.0, 0.04}), x0, times);
  if (m == "dop853_pi04") return run(model, Dop853(tol, tol, {0.9, 0.333, 6.0, 0.04}), x0, times);
  return run_odeint(model, m, tol, x0, times);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const cardan::Model model = double_link();
  cardan::InitialSpec init;
  init.phi = {0.2, -0.1};
  init.theta = {0.1, 0.3};
  const State x0 = cardan::initial_state(model, init);
  std::vector<double> times;
  for (int i = 0; i <= 100; ++i) times.push_back(2.0 * i);

  const Result ref = run(model, cardan::rk::Verner98(1e-14, 1e-14), x0, times);
  const Result check = run(model, cardan::rk::Dop853(1e-14, 1e-14), x0, times);
  std::printf("reference: verner98 at 1e-14, %ld evaluations; |verner98 - dop853| at 1e-14: %.2e rad\n", ref.evals,
              angle_error(check, ref));

  std::vector<double> tols;
  if (quick) {
    tols = {1e-6, 1e-8, 1e-10};
  } else {
    for (int k = 6; k <= 13; ++k) tols.push_back(std::pow(10.0, -k));
  }
  std::vector<std::string> methods = {"verner65", "verner87", "verner98", "dop853", "dop853_scipyctl",
                                      "verner87_pi04", "verner98_pi04", "dop853_pi04",
                                      "dopri5", "fehlberg78"};
  if (argc > 2) methods = {argv[2]};
  std::printf("%-16s %8s %10s %10s %8s %8s %9s\n", "method", "tol", "error", "rhs_evals", "steps", "rejected", "seconds");
  for (const auto& m : methods) {
    double prev_err = 0, prev_evals = 0;
    double at_1e8 = -1;
    for (double tol : tols) {
      const Result r = run_method(m, model, tol, x0, times);
      const double err = angle_error(r, ref);
      std::printf("%-16s %8.0e %10.2e %10ld %8ld %8ld %9.3f\n", m.c_str(), tol, err, r.evals, r.steps, r.rejected,
                  r.seconds);
      // Evaluations for an error of 1e-8, interpolated in log-log between bracketing runs.
      if (at_1e8 < 0 && prev_err > 1e-8 && err <= 1e-8) {
        const double s = (std::log(1e-8) - std::log(prev_err)) / (std::log(err) - std::log(prev_err));
        at_1e8 = std::exp(std::log(prev_evals) + s * (std::log(double(r.evals)) - std::log(prev_evals)));
      }
      prev_err = err;
      prev_evals = double(r.evals);
    }
    if (at_1e8 > 0) std::printf("%-16s ~%.0f evaluations for 1e-8 rad\n", m.c_str(), at_1e8);
  }
  return 0;
}
