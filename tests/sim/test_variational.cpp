// The variational system (x, V) -> (F, J V) integrated by a plain fixed-step RK4 against the
// finite-difference sensitivity of trajectories integrated the same way.
#include <catch2/catch.hpp>

#include <cstring>

#include "helpers.hpp"
#include "model/variational.hpp"

using namespace cardan;
using namespace cardan::test;

namespace {

// Classical RK4 with fixed step dt from t = 0 for `steps` steps, in place.
template <class System>
void rk4(const System& sys, std::vector<double>& s, double dt, int steps) {
  const std::size_t n = s.size();
  std::vector<double> k1(n), k2(n), k3(n), k4(n), y(n);
  for (int i = 0; i < steps; ++i) {
    const double t = i * dt;
    sys(s, k1, t);
    for (std::size_t j = 0; j < n; ++j) y[j] = s[j] + 0.5 * dt * k1[j];
    sys(y, k2, t + 0.5 * dt);
    for (std::size_t j = 0; j < n; ++j) y[j] = s[j] + 0.5 * dt * k2[j];
    sys(y, k3, t + 0.5 * dt);
    for (std::size_t j = 0; j < n; ++j) y[j] = s[j] + dt * k3[j];
    sys(y, k4, t + dt);
    for (std::size_t j = 0; j < n; ++j) s[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
}

}  // namespace

TEST_CASE("integrated tangent vectors equal the finite-difference sensitivity of trajectories", "[tangent][variational]") {
  std::mt19937_64 rng(31);
  std::normal_distribution<double> normal;
  const double dt = 2e-3, eps = 1e-6;
  const int steps = 500;  // 1 s
  for (int links : {1, 2, 3}) {
    for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
      const Model model = random_model(rng, links, kin, false);  // I1 != I2, damped
      const int n = model.state_size();
      const auto x0 = random_state(rng, model);
      // The full set of unit vectors (the flow's Jacobian), then three random ones.
      for (const int K : {n, 3}) {
        std::vector<std::vector<double>> V0(K, std::vector<double>(n, 0.0));
        for (int j = 0; j < K; ++j) {
          for (int i = 0; i < n; ++i) V0[j][i] = K == n ? (i == j ? 1.0 : 0.0) : normal(rng);
        }
        const Variational var(model, K);
        REQUIRE(var.state_size() == n * (1 + K));
        std::vector<double> s(x0);
        for (const auto& v : V0) s.insert(s.end(), v.begin(), v.end());
        rk4(var, s, dt, steps);
        CHECK(var.evaluations == 4 * steps);

        const Dynamics dyn(model);
        std::vector<double> x(x0);
        rk4(dyn, x, dt, steps);
        INFO("links " << links << (kin == Kinematics::gimbal ? " gimbal" : " hooke") << " K " << K);
        CHECK(std::memcmp(x.data(), s.data(), sizeof(double) * n) == 0);  // the same trajectory

        double worst = 0, scale = 0;
        for (int j = 0; j < K; ++j) {
          std::vector<double> xp(x0), xm(x0);
          for (int i = 0; i < n; ++i) {
            xp[i] += eps * V0[j][i];
            xm[i] -= eps * V0[j][i];
          }
          rk4(dyn, xp, dt, steps);
          rk4(dyn, xm, dt, steps);
          for (int i = 0; i < n; ++i) {
            const double fd = (xp[i] - xm[i]) / (2 * eps), v = s[n * (1 + j) + i];
            worst = std::max(worst, std::abs(v - fd));
            scale = std::max(scale, std::abs(fd));
          }
        }
        INFO("|V - FD| " << worst << " of |FD| " << scale);
        CHECK(scale > 0.1);  // the tangents moved: the comparison is not of zeros
        CHECK(worst <= 1e-7 * std::max(1.0, scale));
      }
    }
  }
}

TEST_CASE("the variational system throws SingularMassMatrix like the dynamics", "[tangent][variational]") {
  ModelSpec spec;
  spec.omega = 0.5;
  spec.dynamics = cardan::DynamicsForm::general;
  spec.links.push_back(LinkSpec{1.0, 2.0, 1.0, {0.0, 0.0, 0.0}, false, 1.0, 0.0, 0.1});
  const Model model = Model::compile(spec);
  const Variational var(model, 2);
  std::vector<double> s(var.state_size(), 0.0), ds(var.state_size());
  s[0] = 1.5707963267948966;  // phi = 90 deg: theta turns the point-mass link about its own axis
  CHECK_THROWS_AS(var(s, ds, 0.0), SingularMassMatrix);
  s[0] = 0.3;
  CHECK_NOTHROW(var(s, ds, 0.0));
  CHECK(var.evaluations == 1);
}
