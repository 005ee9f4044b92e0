// The Verner and DOP853 steppers: convergence orders with fixed steps against the exact Kepler
// orbit (periodic, so the exact state after whole periods is the initial one), the order of the
// embedded error estimates, tolerance proportionality, evaluation counts (FSAL and first-stage
// reuse), the step-size controller's limits, NaN handling, and use through odeint's
// integrate_adaptive.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include <boost/numeric/odeint/integrate/integrate_adaptive.hpp>

#include "integrate/dop853.hpp"
#include "integrate/verner.hpp"

using namespace cardan::rk;
using State = std::vector<double>;
namespace odeint = boost::numeric::odeint;

namespace {

// Kepler problem with GM = 1, a = 1: period 2 pi.
struct Kepler {
  long* evals = nullptr;
  void operator()(const State& x, State& d, double) const {
    const double r2 = x[0] * x[0] + x[1] * x[1];
    const double r3 = r2 * std::sqrt(r2);
    d[0] = x[2];
    d[1] = x[3];
    d[2] = -x[0] / r3;
    d[3] = -x[1] / r3;
    if (evals) ++*evals;
  }
};

// Periapsis of the orbit with eccentricity e.
State periapsis(double e) { return {1 - e, 0.0, 0.0, std::sqrt((1 + e) / (1 - e))}; }

double max_diff(const State& a, const State& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// Least-squares slope of log2(error) against log2(h) for fixed steps over 10 periods, using the
// runs whose error lies between rounding (1e-10) and the pre-asymptotic range (1e-4).
template <class Stepper>
double fixed_step_order(int& points) {
  const State x0 = periapsis(0.5);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  points = 0;
  for (int n = 20; n <= 2000; n = n * 5 / 4) {
    Stepper st(1.0, 0.0);
    State x = x0;
    double t = 0;
    const double h = 2 * std::numbers::pi / n;
    for (int i = 0; i < 10 * n; ++i) st.do_step(Kepler{}, x, t, h);
    const double err = max_diff(x, x0);
    if (err > 1e-4 || err < 1e-10) continue;
    const double lx = std::log2(h), ly = std::log2(err);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
    ++points;
  }
  return (points * sxy - sx * sy) / (points * sxx - sx * sx);
}

// log2 of the ratio of the embedded estimates (atol 1, rtol 0: the RMS of the raw estimate) of
// one step of h and of h/2 from a generic point of the orbit, averaged over the last two halvings
// of h (from 0.4) whose estimates stay above rounding (1e-15).
template <class Stepper>
double estimate_order() {
  const State x0 = {0.8, 0.2, 0.1, 1.7};
  auto estimate = [&](double h) {
    Stepper st(1.0, 0.0);
    State x = x0;
    double t = 0;
    st.do_step(Kepler{}, x, t, h);
    return st.last_error();
  };
  std::vector<double> slopes;
  for (double h = 0.4; estimate(h / 2) > 1e-15; h /= 2) slopes.push_back(std::log2(estimate(h) / estimate(h / 2)));
  REQUIRE(slopes.size() >= 2);
  return (slopes[slopes.size() - 1] + slopes[slopes.size() - 2]) / 2;
}

struct Run {
  double error;
  long evals = 0, accepted = 0, rejected = 0;
};

// One period with the controlled stepper, the last step cut to land on 2 pi.
template <class Stepper>
Run one_period(double tol) {
  Run run;
  Stepper st(tol, tol);
  const State x0 = periapsis(0.5);
  State x = x0;
  const double T = 2 * std::numbers::pi;
  double t = 0, dt = 1e-3;
  const Kepler sys{&run.evals};
  while (t < T) {
    double step = std::min(dt, T - t);
    const bool cut = step < dt;
    double t_new = t;
    if (st.try_step(sys, x, t_new, step) == odeint::success) {
      ++run.accepted;
      t = t_new;
      dt = cut ? std::max(dt, step) : step;
    } else {
      ++run.rejected;
      dt = step;
    }
  }
  run.error = max_diff(x, x0);
  return run;
}

template <class Stepper>
void check_orders(int p, int q) {
  int points = 0;
  const double slope = fixed_step_order<Stepper>(points);
  INFO("global order " << slope << " from " << points << " runs");
  CHECK(points >= 5);
  // Verner's pairs are tuned for small principal error terms, so the next order shows through
  // until rounding: the measured slope may exceed p.
  CHECK(slope > p - 0.5);
  CHECK(slope < p + 1.5);
  const double est = estimate_order<Stepper>();
  INFO("embedded estimate order " << est);
  CHECK(est > q + 1 - 0.8);  // approached from below
  CHECK(est < q + 1 + 0.7);
}

template <class Stepper>
void check_tolerance() {
  double previous = 1.0;
  for (double tol : {1e-6, 1e-8, 1e-10, 1e-12}) {
    const Run run = one_period<Stepper>(tol);
    INFO("tol " << tol << " error " << run.error);
    CHECK(run.error < 200 * tol);
    CHECK(run.error < previous);
    previous = run.error;
  }
  // Six decades of tolerance buy at least three of error (DOP853 gains the least: 5e-7 to 8e-11).
  CHECK(previous < 1e-3 * one_period<Stepper>(1e-6).error);
}

// Evaluations: (s - 1) per try, plus k_1 = f(x, t) for each accepted step, except for an FSAL
// pair, which has f(x_new) from its last stage and needs only the very first one.
template <class Stepper, bool fsal>
void check_evaluations() {
  const Run run = one_period<Stepper>(1e-8);
  const long s = Stepper::stages;
  REQUIRE(run.rejected > 0);
  if (fsal) {
    CHECK(run.evals == 1 + (s - 1) * (run.accepted + run.rejected));
  } else {
    CHECK(run.evals == run.accepted + (s - 1) * (run.accepted + run.rejected));
  }
}

}  // namespace

TEST_CASE("Verner 6(5): fixed-step order 6, estimate order 6", "[rk]") { check_orders<Verner65>(6, 5); }
TEST_CASE("Verner 8(7): fixed-step order 8, estimate order 8", "[rk]") { check_orders<Verner87>(8, 7); }
TEST_CASE("Verner 9(8): fixed-step order 9, estimate order 9", "[rk]") { check_orders<Verner98>(9, 8); }
TEST_CASE("DOP853: fixed-step order 8, combined estimate order 8", "[rk]") { check_orders<Dop853>(8, 7); }

TEST_CASE("controlled steppers: the error follows the tolerance over a Kepler period", "[rk]") {
  SECTION("verner65") { check_tolerance<Verner65>(); }
  SECTION("verner87") { check_tolerance<Verner87>(); }
  SECTION("verner98") { check_tolerance<Verner98>(); }
  SECTION("dop853") { check_tolerance<Dop853>(); }
}

TEST_CASE("controlled steppers: FSAL and first-stage reuse in the evaluation count", "[rk]") {
  SECTION("verner65") { check_evaluations<Verner65, true>(); }
  SECTION("verner87") { check_evaluations<Verner87, false>(); }
  SECTION("verner98") { check_evaluations<Verner98, false>(); }
  SECTION("dop853") { check_evaluations<Dop853, false>(); }
}

TEST_CASE("controlled steppers: step ratio limits and no growth right after a rejection", "[rk]") {
  // x' = 1 is integrated exactly: E = 0 and the step grows by fac_max.
  auto constant = [](const State&, State& d, double) { d[0] = 1.0; };
  {
    Verner98 st(1e-8, 1e-8);
    State x{0.0};
    double t = 0, dt = 0.5;
    REQUIRE(st.try_step(constant, x, t, dt) == odeint::success);
    CHECK(t == 0.5);
    CHECK(x[0] == Approx(0.5).epsilon(1e-15));
    CHECK(dt == 5.0);
  }
  {
    Dop853 hairer(1e-8, 1e-8);
    State x{0.0};
    double t = 0, dt = 0.5;
    REQUIRE(hairer.try_step(constant, x, t, dt) == odeint::success);
    CHECK(dt == 3.0);
    Dop853 scipy(1e-8, 1e-8, scipy_control);
    x = {0.0};
    t = 0, dt = 0.5;
    REQUIRE(scipy.try_step(constant, x, t, dt) == odeint::success);
    CHECK(dt == 5.0);
  }
  // A step far too large is rejected and shrinks by at most fac_min; the accepted step that
  // follows does not propose a larger one.
  Verner65 st(1e-10, 1e-10);
  State x = periapsis(0.5);
  double t = 0, dt = 3.0;
  long evals = 0;
  const Kepler sys{&evals};
  REQUIRE(st.try_step(sys, x, t, dt) == odeint::fail);
  CHECK(t == 0.0);
  CHECK(x == periapsis(0.5));
  CHECK(dt == Approx(0.6));
  double tried = dt;
  while (st.try_step(sys, x, t, dt) == odeint::fail) tried = dt;
  CHECK(dt <= tried);
}

TEST_CASE("controlled steppers: a NaN right-hand side is a rejection, never a pass", "[rk]") {
  auto poisoned = [](const State& x, State& d, double t) { d[0] = t > 0.25 ? std::nan("") : -x[0]; };
  Verner98 vern(1e-8, 1e-8);
  Dop853 dop(1e-8, 1e-8);
  State x{1.0};
  double t = 0, dt = 1.0;
  CHECK(vern.try_step(poisoned, x, t, dt) == odeint::fail);
  CHECK(dt == Approx(0.2));
  CHECK(x[0] == 1.0);
  dt = 1.0;
  CHECK(dop.try_step(poisoned, x, t, dt) == odeint::fail);
  CHECK(dt == Approx(0.333));
}

TEST_CASE("controlled steppers work with odeint's integrate_adaptive", "[rk]") {
  Verner98 st(1e-12, 1e-12);
  State x = periapsis(0.5);
  const std::size_t steps = odeint::integrate_adaptive(st, Kepler{}, x, 0.0, 2 * std::numbers::pi, 1e-3);
  CHECK(steps > 10);
  CHECK(max_diff(x, periapsis(0.5)) < 1e-10);
}
