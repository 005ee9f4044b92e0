// The Lyapunov spectrum against what the mechanics says it must be, each computed independently
// of the tangent dynamics: the phase-volume balance from the mass matrix and the damping (sum),
// the symplectic pairing (undamped), the flow direction (autonomous), ln(t)/t decay on a regular
// orbit, the stroboscopic map's exponents from finite differences of the period map, and the
// two-trajectory estimate.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

#include <Eigen/Dense>

#include "chaos/lyapunov.hpp"
#include "integrate/poincare.hpp"
#include "model/dynamics.hpp"
#include "scenes.hpp"

using namespace cardan;
using namespace cardan::test;

namespace {

// The mass matrix M(q, t) at x = (q, q') from the equations of motion.
MatrixX mass_matrix(const Model& model, std::span<const double> x, double t) {
  const Dynamics dyn(model);
  MatrixX M;
  VectorX f;
  dyn.equations(x.data(), x.data() + model.dofs(), t, M, f);
  return M;
}

double log_det_mass(const Model& model, std::span<const double> x, double t) {
  return std::log(mass_matrix(model, x, t).determinant());
}

// tr(M^-1 C), C = diag(c_1, c_1, c_2, c_2, ...): the joint dampings on (phi_i, theta_i).
double damping_trace(const Model& model, std::span<const double> x, double t) {
  const MatrixX M = mass_matrix(model, x, t);
  const Eigen::MatrixXd Minv = Eigen::MatrixXd(M).inverse();
  double tr = 0;
  for (int i = 0; i < model.dofs(); ++i) tr += Minv(i, i) * model.link[static_cast<std::size_t>(i / 2)].damping;
  return tr;
}

// The exponents sorted descending.
std::vector<double> sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end(), std::greater<>());
  return v;
}

// The largest |lambda_i + lambda_{K+1-i}| of the sorted exponents.
double worst_pair(const std::vector<double>& exponents) {
  const std::vector<double> l = sorted(exponents);
  double worst = 0;
  for (std::size_t i = 0; i < l.size() / 2; ++i) worst = std::max(worst, std::abs(l[i] + l[l.size() - 1 - i]));
  return worst;
}

struct Orbit {
  SceneSpec scene;
  Model model;
  std::vector<double> x0;
  explicit Orbit(const std::string& text, const std::vector<std::string>& overrides = {})
      : scene(scene_of(text, overrides)), model(Model::compile(scene.model)), x0(initial_state(model, scene.initial)) {}
};

// The paper's double link with Hooke joints from a larger start: strongly chaotic, autonomous.
Orbit hooke_chaotic() {
  return Orbit(paper_double(0.0, "hooke"), {"initial.phi=[0.6, -0.4]", "initial.theta=[0.5, 0.8]", "integrator.rtol=1e-8",
                                           "integrator.atol=1e-8"});
}

// Its full spectrum over 400 periods, computed once for the tests that read it.
const chaos::Spectrum& hooke_spectrum() {
  static const chaos::Spectrum s = [] {
    const Orbit orbit = hooke_chaotic();
    return chaos::lyapunov_spectrum(orbit.model, orbit.scene.integrator, orbit.x0, orbit.model.state_size(), 400, 0);
  }();
  return s;
}

}  // namespace

TEST_CASE("undamped, the full spectrum sums to the phase-volume balance and comes in +- pairs", "[chaos][lyapunov]") {
  // In (q, q') the flow changes phase volume only through the Jacobian det M of (q, q') -> (q, p):
  // div F = -tr(M^-1 C) - d/dt ln det M, so (Liouville) sum lambda_i = -(ln det M(t) - ln det M(0)) / t
  // without damping, which -> 0; and Hamiltonian flows pair lambda_i with -lambda_i, up to O(1/t).
  struct Case {
    const char* what;
    Orbit orbit;
    int periods;
    double chaos;   // lambda_1 tau at least this (0: a regular orbit)
  };
  for (const Case& c : {Case{"one link (N = 1), regular", Orbit(paper_single()), 200, 0.0},
                        Case{"double link (N = 2), gimbal, chaotic",
                             Orbit(paper_double(), {"integrator.rtol=1e-8", "integrator.atol=1e-8"}), 100, 10.0},
                        Case{"double link (N = 2), hooke, chaotic", hooke_chaotic(), 400, 100.0}}) {
    const Model& model = c.orbit.model;
    const int K = model.state_size();
    const chaos::Spectrum s = c.orbit.model.autonomous() && model.links() == 2
                                  ? hooke_spectrum()
                                  : chaos::lyapunov_spectrum(model, c.orbit.scene.integrator, c.orbit.x0, K, c.periods, 0);
    double sum = 0;
    for (double l : s.exponents) sum += l;
    const double balance = -(log_det_mass(model, s.state, s.time) - log_det_mass(model, c.orbit.x0, 0.0)) / s.time;
    const double pair = worst_pair(s.exponents);
    INFO(c.what << ": lambda_1 " << s.exponents[0] << " 1/s, sum " << sum << ", volume balance " << balance
                << ", sum - balance " << sum - balance << ", worst pair sum " << pair << " 1/s (x tau = " << pair * s.time << ")");
    CHECK(std::abs(sum - balance) < 1e-8);
    CHECK(std::abs(sum) < 1.0 / s.time);
    CHECK(s.exponents[0] * s.time >= c.chaos);
    // Pairs cancel to within e^5 of growth over the run, while the largest grows by e^c.chaos
    // (measured: 0.2, 2.2 and 2.6 for the three orbits). The bound was 3, fitted to one
    // realisation: when the orbits' last bits moved (cardan's own sin and cos), the Hooke orbit
    // gave 3.36 over 200 periods.
    CHECK(pair * s.time < 5.0);
    REQUIRE(s.running.size() == static_cast<std::size_t>(c.periods));
    CHECK(s.running.back()[0] == Approx(s.time).epsilon(1e-14));
  }
}

TEST_CASE("damped, the spectrum sums to -<tr(M^-1 C)> along the orbit", "[chaos][lyapunov]") {
  // sum lambda_i = -(1/t) int_0^t tr(M^-1 C) dt - (ln det M(t) - ln det M(0)) / t, the integral by
  // Simpson's rule over a plain run sampled 256 times a period (the damped orbit is contracting,
  // so it is the spectrum's orbit to rounding).
  for (const Orbit& orbit : {Orbit(paper_single(0.5)), Orbit(paper_double(0.2))}) {
    const Model& model = orbit.model;
    const int periods = 20, per = 256;
    const chaos::Spectrum s =
        chaos::lyapunov_spectrum(model, orbit.scene.integrator, orbit.x0, model.state_size(), periods, 0);
    const double h = drive_period(model) / per;
    std::vector<double> trace;
    integrate_at(model, orbit.scene.integrator, orbit.x0, 0.0, periods * per + 1,
                 [&](std::int64_t i) { return static_cast<double>(i) * h; },
                 [&](double t, std::span<const double> x) { trace.push_back(damping_trace(model, x, t)); });
    double integral = trace.front() + trace.back();
    for (std::size_t i = 1; i + 1 < trace.size(); ++i) integral += (i % 2 ? 4 : 2) * trace[i];
    integral *= h / 3;
    double sum = 0;
    for (double l : s.exponents) sum += l;
    const double expected =
        -integral / s.time - (log_det_mass(model, s.state, s.time) - log_det_mass(model, orbit.x0, 0.0)) / s.time;
    INFO(model.links() << " link(s): sum " << sum << " 1/s, -<tr(M^-1 C)> " << -integral / s.time << ", with the det M term "
                       << expected << ", residual " << sum - expected);
    CHECK(std::abs(sum - expected) < 1e-8);
    CHECK(sum < -0.1 * integral / s.time);   // the damping, not the boundary term, sets it
  }
}

TEST_CASE("autonomous (Hooke joints), two exponents vanish: the flow and the energy", "[chaos][lyapunov]") {
  // Along the orbit F(x(t)) is itself a tangent solution, bounded on a bounded orbit: exponent 0;
  // its symplectic partner (the Jacobi integral's gradient) is the second 0.
  // Bounded: |lambda| tau stays of order 1 (measured 3.9 and 5.2 over 400 periods; below 8 is at
  // most e^8 of growth or decay), while the third smallest grows with tau (42 here). Over 200
  // periods the two gave 3.4 and 3.8 and the third 15.2, too close to tell growing from
  // bounded, so the run is 400 periods.
  REQUIRE(hooke_chaotic().model.autonomous());
  const chaos::Spectrum& s = hooke_spectrum();
  std::vector<double> size(s.exponents);
  for (double& l : size) l = std::abs(l);
  std::sort(size.begin(), size.end());
  INFO("|lambda| tau ascending: " << size[0] * s.time << ", " << size[1] * s.time << ", " << size[2] * s.time
                                  << " ...; lambda_1 " << s.exponents[0] << " 1/s over " << s.time << " s");
  CHECK(size[0] * s.time < 8.0);
  CHECK(size[1] * s.time < 8.0);
  CHECK(size[2] * s.time > 25.0);
}

TEST_CASE("a regular orbit's largest exponent falls like ln(t) / t", "[chaos][lyapunov]") {
  // On a torus tangent vectors grow at most linearly (shear): lambda_1(t) <= (ln t + c) / t.
  const Orbit orbit(paper_double(), {"initial.phi=[0.02, -0.01]", "initial.theta=[0.01, 0.03]"});
  const chaos::Spectrum s = chaos::lyapunov_spectrum(orbit.model, orbit.scene.integrator, orbit.x0, 1, 400, 0);
  double worst = 0;
  for (std::size_t i = s.running.size() / 4; i < s.running.size(); ++i) {
    const double t = s.running[i][0], l = s.running[i][1];
    worst = std::max(worst, l * t / std::log(t));
  }
  const double at_quarter = s.running[s.running.size() / 4][1], at_end = s.exponents[0];
  INFO("max lambda_1 t / ln t over the last 3/4: " << worst << "; lambda_1 at t/4 " << at_quarter << ", at t " << at_end);
  CHECK(worst < 1.0);
  CHECK(at_end < at_quarter);
}

TEST_CASE("the stroboscopic map's exponents are T times the flow's", "[chaos][lyapunov]") {
  // The map P: x(n T) -> x((n + 1) T); its Jacobian DP at each strobe point by central
  // differences of P (plain runs at rtol 1e-12, step 1e-5), its exponents by QR of the product
  // DP(x_{n-1}) ... DP(x_0) Q_0 from the same Q_0: mu_i = (1/n) sum ln|R_ii|.
  const Orbit orbit(paper_double());
  const Model& model = orbit.model;
  const int n = model.state_size(), periods = 30;
  const double T = drive_period(model);
  const chaos::Spectrum s = chaos::lyapunov_spectrum(model, orbit.scene.integrator, orbit.x0, n, periods, 0);

  IntegratorSpec tight = orbit.scene.integrator;
  tight.rtol = tight.atol = 1e-12;
  auto period_map = [&](const Eigen::VectorXd& x, double t0) {
    Eigen::VectorXd out(n);
    const std::vector<double> times{t0 + T};
    integrate_at(model, tight, std::vector<double>(x.data(), x.data() + n), t0, times,
                 [&](double, std::span<const double> y) { out = Eigen::Map<const Eigen::VectorXd>(y.data(), n); });
    return out;
  };
  const double eps = 1e-5;
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(orbit.x0.data(), n);
  Eigen::MatrixXd Q = chaos::initial_tangents(n, n);
  Eigen::VectorXd sums = Eigen::VectorXd::Zero(n);
  for (int p = 0; p < periods; ++p) {
    const double t0 = p * T;
    Eigen::MatrixXd DP(n, n);
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd up = x, down = x;
      up(j) += eps;
      down(j) -= eps;
      DP.col(j) = (period_map(up, t0) - period_map(down, t0)) / (2 * eps);
    }
    x = period_map(x, t0);
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(DP * Q);
    Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
    for (int i = 0; i < n; ++i) {
      const double r = qr.matrixQR()(i, i);
      sums(i) += std::log(std::abs(r));
      if (r < 0) Q.col(i) = -Q.col(i);
    }
  }
  double worst = 0;
  for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(sums(i) / periods - T * s.exponents[static_cast<std::size_t>(i)]));
  INFO("map mu_1 " << sums(0) / periods << " against T lambda_1 " << T * s.exponents[0] << "; worst |mu_i - T lambda_i| "
                   << worst);
  CHECK(worst < 1e-5);
  CHECK(sums(0) / periods > 0.05);   // a chaotic stretch: the comparison is not of zeros
}

TEST_CASE("two trajectories give the largest exponent Benettin's method does", "[chaos][lyapunov]") {
  // On the same stretch of a chaotic orbit (60 periods) the estimates agree to what the two runs'
  // own integration differences allow: 1e-10 e^(lambda t) grows to 1.5e-4 by the end (measured
  // 1.6e-4 apart), so to 5e-4.
  const Orbit orbit(paper_double());
  const chaos::Spectrum s = chaos::lyapunov_spectrum(orbit.model, orbit.scene.integrator, orbit.x0, 1, 60, 0);
  const chaos::TwoTrajectory two = chaos::largest_two_trajectory(orbit.model, orbit.scene.integrator, orbit.x0, 60, 0);
  INFO("Benettin " << s.exponents[0] << " 1/s, two trajectories " << two.largest << " 1/s");
  CHECK(s.exponents[0] > 0.005);
  CHECK(two.largest == Approx(s.exponents[0]).epsilon(5e-4));
  CHECK(two.time == s.time);
  REQUIRE(two.running.size() == 60);
  CHECK(two.running.back() == two.largest);
}

TEST_CASE("the spectrum's arguments are checked", "[chaos][lyapunov]") {
  const Orbit orbit(paper_double());
  const IntegratorSpec& spec = orbit.scene.integrator;
  CHECK_THROWS_WITH(chaos::lyapunov_spectrum(orbit.model, spec, orbit.x0, 0, 10, 0), Catch::Contains("1 .. 8"));
  CHECK_THROWS_WITH(chaos::lyapunov_spectrum(orbit.model, spec, orbit.x0, 9, 10, 0), Catch::Contains("K = 9"));
  CHECK_THROWS_WITH(chaos::lyapunov_spectrum(orbit.model, spec, orbit.x0, 1, 0, 0), Catch::Contains("periods must be >= 1"));
  CHECK_THROWS_WITH(chaos::largest_two_trajectory(orbit.model, spec, orbit.x0, 10, 0, 0.0), Catch::Contains("d0"));
}
