// The exact tangent dynamics (Dynamics::tangent, Dynamics::jacobian) against central differences,
// against the Jacobian of the independent dual-number Lagrangian, and against itself (J V, the
// closed form against the general form).
#include <catch2/catch.hpp>

#include <cstring>

#include "helpers.hpp"
#include "lagrangian_ad.hpp"
#include "model/dynamics.hpp"

using namespace cardan;
using namespace cardan::test;

namespace {

const char* name_of(Kinematics kin) { return kin == Kinematics::gimbal ? "gimbal" : "hooke"; }

Eigen::MatrixXd jacobian_of(const Dynamics& dyn, const std::vector<double>& x, double t) {
  const int n = dyn.model().state_size();
  Eigen::MatrixXd J(n, n);
  dyn.jacobian(x.data(), t, J.data());
  return J;
}

// dF/dx by central differences of F (the accelerations), step h on every state entry.
Eigen::MatrixXd central_differences(const Dynamics& dyn, const std::vector<double>& x, double t, double h) {
  const int n = dyn.model().state_size();
  Eigen::MatrixXd J(n, n);
  std::vector<double> xp = x, xm = x, fp(n), fm(n);
  for (int j = 0; j < n; ++j) {
    xp[j] = x[j] + h;
    xm[j] = x[j] - h;
    dyn(xp, fp, t);
    dyn(xm, fm, t);
    for (int i = 0; i < n; ++i) J(i, j) = (fp[i] - fm[i]) / (2 * h);
    xp[j] = xm[j] = x[j];
  }
  return J;
}

double largest(const Eigen::MatrixXd& A) { return A.cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("the exact Jacobian agrees with central differences of the accelerations", "[tangent]") {
  std::mt19937_64 rng(21);
  for (int n = 1; n <= 4; ++n) {
    for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
      for (int trial = 0; trial < 6; ++trial) {
        const Model model = random_model(rng, n, kin, false);  // I1 != I2, damped
        const auto x = random_state(rng, model);
        const double t = 0.29 * trial;
        const Dynamics dyn(model);
        const Eigen::MatrixXd J = jacobian_of(dyn, x, t), fd = central_differences(dyn, x, t, 1e-6);
        INFO("links " << n << " " << name_of(kin) << " trial " << trial << ": |J - FD| " << largest(J - fd)
                      << " of |J| " << largest(J));
        CHECK(largest(J - fd) <= 1e-7 * std::max(1.0, largest(J)));
      }
    }
  }
}

TEST_CASE("the exact Jacobian equals the Jacobian of the dual-number Lagrangian", "[tangent]") {
  std::mt19937_64 rng(22);
  for (int n = 1; n <= 4; ++n) {
    for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
      for (int trial = 0; trial < (n <= 2 ? 4 : 2); ++trial) {
        // Every other trial with I1 = I2 (the axisymmetric form of R diag(I) R^T), all damped.
        const Model model = random_model(rng, n, kin, trial % 2 == 1);
        const auto x = random_state(rng, model);
        const double t = 0.41 * trial + 0.1;
        const Dynamics dyn(model);
        const Eigen::MatrixXd J = jacobian_of(dyn, x, t), ref = lagrange_jacobian(model, x.data(), t);
        INFO("links " << n << " " << name_of(kin) << " trial " << trial << ": |J - ref| " << largest(J - ref)
                      << " of |ref| " << largest(ref));
        CHECK(largest(J - ref) <= 1e-10 * std::max(1.0, largest(ref)));
      }
    }
  }
}

TEST_CASE("tangent(V) is J V for any number of vectors, and its x' is operator()'s bit for bit", "[tangent]") {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> normal;
  for (int n : {1, 2, 3, 5}) {
    for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
      const Model model = random_model(rng, n, kin, false);
      const int n4 = model.state_size();
      const auto x = random_state(rng, model);
      const Dynamics dyn(model);
      const Eigen::MatrixXd J = jacobian_of(dyn, x, 0.5);
      std::vector<double> plain(n4);
      dyn(x, plain, 0.5);
      for (int K : {0, 1, 2, 3, 4, 5, 8, 9, 13, 2 * n4 + 1}) {
        Eigen::MatrixXd V(n4, std::max(K, 1)), dV(n4, std::max(K, 1));
        for (int i = 0; i < V.size(); ++i) V.data()[i] = normal(rng);
        std::vector<double> dxdt(n4);
        dyn.tangent(x.data(), 0.5, V.data(), K, dxdt.data(), dV.data());
        INFO("links " << n << " " << name_of(kin) << " K " << K);
        CHECK(std::memcmp(dxdt.data(), plain.data(), sizeof(double) * n4) == 0);
        if (K == 0) continue;
        const Eigen::MatrixXd JV = J * V;
        CHECK(largest(dV - JV) <= 1e-13 * std::max(1.0, largest(JV)));
      }
    }
  }
}

TEST_CASE("the closed-form and general tangents agree for one axisymmetric gimbal link", "[tangent][check1]") {
  std::mt19937_64 rng(24);
  for (int trial = 0; trial < 50; ++trial) {
    const Model closed = random_model(rng, 1, Kinematics::gimbal, true);
    REQUIRE(closed.closed_form());
    Model general = closed;
    general.use_closed_form = false;
    const auto x = random_state(rng, closed);
    const Eigen::MatrixXd Jc = jacobian_of(Dynamics(closed), x, 0.2), Jg = jacobian_of(Dynamics(general), x, 0.2);
    INFO("trial " << trial << ": |Jc - Jg| " << largest(Jc - Jg));
    CHECK(largest(Jc - Jg) <= 1e-11 * std::max(1.0, largest(Jg)));
  }
}

TEST_CASE("the tangent throws SingularMassMatrix where the mass matrix loses rank", "[tangent]") {
  // A point-mass link at phi = 90 deg: theta turns it about its own axis, moving nothing.
  ModelSpec spec;
  spec.omega = 0.5;
  spec.links.push_back(LinkSpec{1.0, 2.0, 1.0, {0.0, 0.0, 0.0}, false, 1.0, 0.0, 0.1});
  spec.dynamics = cardan::DynamicsForm::general;
  const Model model = Model::compile(spec);
  const std::vector<double> x{1.5707963267948966, 0.1, 0.2, 0.3};
  const Dynamics dyn(model);
  std::vector<double> J(16), dxdt(4);
  CHECK_THROWS_AS(dyn.jacobian(x.data(), 0.0, J.data(), dxdt.data()), SingularMassMatrix);
  std::vector<double> plain(4);
  CHECK_THROWS_AS(dyn(x, plain, 0.0), SingularMassMatrix);
}
