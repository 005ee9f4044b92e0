// The dynamics against independent formulations (docs/model.md checks 1 and 4, and the general
// N-link equations against a Lagrangian differentiated exactly).
#include <catch2/catch.hpp>

#include <functional>
#include <random>

#include <Eigen/Eigenvalues>

#include "helpers.hpp"
#include "lagrangian_ad.hpp"
#include "model/dynamics.hpp"
#include "model/energy.hpp"
#include "model/sincos.hpp"

using namespace cardan;
using namespace cardan::test;

TEST_CASE("general dynamics at N = 1 equal the corrected Eq. (5) at random states", "[dynamics][check1]") {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const Model model = random_model(rng, 1, Kinematics::gimbal, true);
    const auto x = random_state(rng, model);
    Dynamics dyn(model);
    double general[2], closed[2];
    dyn.accelerations_general(x.data(), x.data() + 2, 0.7, general);
    closed_form_accelerations(model, x.data(), x.data() + 2, closed);
    for (int i = 0; i < 2; ++i) CHECK(close(general[i], closed[i], 1e-12));
  }
}

TEST_CASE("the paper's single link is solved by the closed form, others by the general form", "[dynamics]") {
  ModelSpec spec;
  spec.links.push_back(LinkSpec{1.0, 20.0, 10.0, {0.005, 0.005, 33.0}, false, 35.005, 0.0, 0.1});
  CHECK(Model::compile(spec).closed_form());
  spec.links[0].inertia = {0.005, 0.006, 33.0};
  CHECK_FALSE(Model::compile(spec).closed_form());
  spec.links[0].inertia = {0.005, 0.005, 33.0};
  spec.links.push_back(spec.links[0]);
  CHECK_FALSE(Model::compile(spec).closed_form());
  spec.links.pop_back();
  spec.kinematics = Kinematics::hooke;
  CHECK_FALSE(Model::compile(spec).closed_form());
}

TEST_CASE("general N-link dynamics equal Lagrange's equations of the rotation-matrix Lagrangian", "[dynamics]") {
  std::mt19937_64 rng(2);
  for (int n = 1; n <= 4; ++n) {
    for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
      for (int trial = 0; trial < 20; ++trial) {
        // Half the trials with I1 = I2, which takes the axisymmetric form of R diag(I) R^T.
        const Model model = random_model(rng, n, kin, trial % 2 == 1);
        const auto x = random_state(rng, model);
        const double t = 0.37 * trial;
        Dynamics dyn(model);
        MatrixX M;
        VectorX f;
        dyn.equations(x.data(), x.data() + model.dofs(), t, M, f);
        const LagrangeResult ref = lagrange(model, x.data(), x.data() + model.dofs(), t);
        INFO("links " << n << (kin == Kinematics::gimbal ? " gimbal" : " hooke") << " trial " << trial);
        CHECK((M - ref.M).cwiseAbs().maxCoeff() <= 1e-11 * ref.M.cwiseAbs().maxCoeff());
        CHECK((f - ref.f).cwiseAbs().maxCoeff() <= 1e-10 * std::max(1.0, ref.f.cwiseAbs().maxCoeff()));
        std::vector<double> qdd(model.dofs());
        dyn.accelerations(x.data(), x.data() + model.dofs(), t, qdd.data());
        for (int i = 0; i < model.dofs(); ++i) CHECK(close(qdd[i], ref.qdd(i), 1e-9));
      }
    }
  }
}

TEST_CASE("energies, Jacobi integral, explicit dL/dt and drive torque equal the Lagrangian's", "[dynamics][energy]") {
  std::mt19937_64 rng(3);
  for (int n = 1; n <= 3; ++n) {
    for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
      for (int trial = 0; trial < 5; ++trial) {
        const Model model = random_model(rng, n, kin, false);
        const auto x = random_state(rng, model);
        const double t = 1.1 * trial;
        const int d = model.dofs();
        const Energies e = energies(model, std::span(x).subspan(0, d), std::span(x).subspan(d, d), t);
        const LagrangeResult ref = lagrange(model, x.data(), x.data() + d, t);
        INFO("links " << n << (kin == Kinematics::gimbal ? " gimbal" : " hooke"));
        CHECK(close(e.T - e.V - e.U, ref.L, 1e-12));
        CHECK(close(e.h, ref.h, 1e-12));
        CHECK(close(e.dLdt, ref.dLdt, 1e-10));
        CHECK(close(e.drive_torque, ref.drive_torque, 1e-9));
        if (kin == Kinematics::hooke) CHECK(std::abs(e.dLdt) < 1e-12 * std::max(1.0, std::abs(e.T)));
      }
    }
  }
}

TEST_CASE("the one-link Jacobi integral has the closed form of docs/model.md", "[dynamics][energy]") {
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    const Model model = random_model(rng, 1, Kinematics::gimbal, true);
    const auto x = random_state(rng, model);
    const Link& L = model.link[0];
    const double J1 = L.inertia.x() + L.mass * L.com * L.com, I3 = L.inertia.z();
    const double phi = x[0], theta = x[1], dphi = x[2], dtheta = x[3];
    const double V = -L.mass * model.gravity * L.com * std::cos(phi) * std::cos(theta);
    const double U = 0.5 * L.stiffness * (phi * phi + theta * theta);
    const double h = 0.5 * J1 * (dphi * dphi + std::cos(phi) * std::cos(phi) * dtheta * dtheta) +
                     0.5 * I3 * std::sin(phi) * std::sin(phi) * dtheta * dtheta - 0.5 * I3 * model.omega * model.omega +
                     V + U;
    const Energies e = energies(model, std::span(x).subspan(0, 2), std::span(x).subspan(2, 2), 0.3);
    CHECK(close(e.h, h, 1e-12));
    CHECK(close(e.V, V, 1e-12));
    CHECK(std::abs(e.dLdt) < 1e-12);
  }
}

// Eigenvalues of the dynamics linearised about q = q' = 0 by central differences.
static Eigen::VectorXcd linear_modes(const Model& model) {
  const int n = model.state_size(), d = model.dofs();
  Dynamics dyn(model);
  Eigen::MatrixXd A(n, n);
  const double h = 1e-6;
  for (int j = 0; j < n; ++j) {
    std::vector<double> xp(n, 0.0), xm(n, 0.0), fp(n), fm(n);
    xp[j] = h;
    xm[j] = -h;
    dyn(xp, fp, 0.0);
    dyn(xm, fm, 0.0);
    for (int i = 0; i < n; ++i) A(i, j) = (fp[i] - fm[i]) / (2 * h);
  }
  (void)d;
  return A.eigenvalues();
}

TEST_CASE("small oscillations of one gimbal link have the two circular mode frequencies", "[dynamics][check4]") {
  for (const bool general : {false, true}) {
    ModelSpec spec;
    spec.omega = 0.5;
    spec.dynamics = general ? DynamicsForm::general : DynamicsForm::closed_form;
    spec.links.push_back(LinkSpec{1.0, 20.0, 10.0, {0.005, 0.005, 33.0}, false, 35.005, 0.0, 0.1});
    const Model model = Model::compile(spec);
    const Link& L = model.link[0];
    const double J1 = L.inertia.x() + L.mass * L.com * L.com, I3 = L.inertia.z();
    const double K = L.stiffness + L.mass * model.gravity * L.com;
    const double root = std::sqrt(I3 * I3 * model.omega * model.omega + 4 * J1 * K);
    std::vector<double> expected{(root + I3 * model.omega) / (2 * J1), (root - I3 * model.omega) / (2 * J1)};
    std::vector<double> found;
    for (const auto& lambda : linear_modes(model)) {
      CHECK(std::abs(lambda.real()) < 1e-6);
      if (lambda.imag() > 0) found.push_back(lambda.imag());
    }
    std::sort(found.begin(), found.end(), std::greater<>());
    REQUIRE(found.size() == 2);
    INFO((general ? "general" : "closed form"));
    CHECK(found[0] == Approx(expected[0]).epsilon(1e-7));
    CHECK(found[1] == Approx(expected[1]).epsilon(1e-7));
    CHECK(found[0] != Approx(found[1]).epsilon(1e-3));  // the drive splits the modes
  }
}

TEST_CASE("link poses follow docs/model.md: the third column of the paper's matrix (1)", "[kinematics]") {
  ModelSpec spec;
  spec.omega = 0.5;
  spec.links.push_back(LinkSpec{1.0, 2.0, 1.0, {0.1, 0.1, 0.2}, false, 0.0, 0.0, 0.1});
  spec.links.push_back(LinkSpec{1.0, 3.0, 1.0, {0.1, 0.1, 0.2}, false, 0.0, 0.0, 0.1});
  const Model model = Model::compile(spec);
  const double phi = 0.3, theta = -0.4;
  std::vector<double> q{phi, theta, 0.0, 0.0};
  std::vector<LinkPose> poses;
  link_poses(model, q, 2.0, poses);
  const Eigen::Vector3d z3(std::cos(phi) * std::sin(theta), -std::sin(phi), std::cos(phi) * std::cos(theta));
  CHECK((poses[0].world_R_link.col(2) - z3).norm() < 1e-15);
  CHECK((poses[0].world_p_end + 2.0 * z3).norm() < 1e-14);
  CHECK((poses[1].world_p_joint - poses[0].world_p_end).norm() == 0.0);
  // Link 2 straight on link 1 (relative angles zero): same axis, 5 m from the top.
  CHECK((poses[1].world_p_end + 5.0 * z3).norm() < 1e-14);
  CHECK(std::abs(poses[0].world_R_link.determinant() - 1.0) < 1e-14);
  // Drive: psi spins link 1 about its own axis, so the first column turns with omega t.
  const double psi = 0.5 * 2.0;
  const Eigen::Vector3d x1 = poses[0].world_R_link.col(0);
  const Eigen::Vector3d x_expected(std::cos(theta) * std::cos(psi) + std::sin(phi) * std::sin(theta) * std::sin(psi),
                                   std::cos(phi) * std::sin(psi),
                                   std::sin(phi) * std::cos(theta) * std::sin(psi) - std::sin(theta) * std::cos(psi));
  CHECK((x1 - x_expected).norm() < 1e-15);
}

TEST_CASE("sin and cos of joint and drive angles are within 1 ulp of the exact values, libm's past 2^20 pi/2", "[dynamics][sincos]") {
  // Exact: long double sinl/cosl (64-bit mantissa, their own reduction), rounded errors measured
  // in ulps of the result.
  auto ulps = [](long double exact, double got) {
    const double r = static_cast<double>(exact);
    const double ulp = std::nextafter(std::abs(r), INFINITY) - std::abs(r);
    return static_cast<double>(std::abs(static_cast<long double>(got) - exact) / ulp);
  };
  std::mt19937_64 rng(11);
  const double quarter = detail::kQuarterPi, far = detail::kReducedMax;
  std::uniform_int_distribution<long> multiple(1, 1L << 20);
  struct Range {
    const char* what;
    std::function<double()> draw;
  };
  std::uniform_real_distribution<double> inside(-quarter, quarter), near(quarter, 10.0), mid(10.0, 1e4), big(1e4, far);
  int i = 0;
  const Range ranges[] = {
      {"|x| <= pi/4 (the kernels alone), tiny arguments too",
       [&] { return ++i % 250 == 0 ? std::ldexp(inside(rng), -(i / 250 % 60)) : inside(rng); }},
      {"pi/4 < |x| <= 10", [&] { return (rng() & 1 ? 1 : -1) * near(rng); }},
      {"10 < |x| <= 1e4", [&] { return (rng() & 1 ? 1 : -1) * mid(rng); }},
      {"1e4 < |x| <= 2^20 pi/2 (drive angles)", [&] { return (rng() & 1 ? 1 : -1) * big(rng); }},
      // The hard cases of the reduction: within a few ulps of k pi/2, where sin or cos is tiny.
      {"next to k pi/2, k <= 2^20", [&] {
         double x = static_cast<double>(multiple(rng)) * 1.57079632679489661923;
         for (int k = static_cast<int>(rng() % 5); k > 0; --k) x = std::nextafter(x, rng() & 1 ? INFINITY : 0.0);
         return std::min(x, far);
       }},
  };
  for (const Range& r : ranges) {
    double worst_sin = 0, worst_cos = 0;
    for (int n = 0; n < 200000; ++n) {
      const double x = r.draw();
      double s, c;
      detail::sin_cos(x, s, c);
      worst_sin = std::max(worst_sin, ulps(sinl(x), s));
      worst_cos = std::max(worst_cos, ulps(cosl(x), c));
    }
    INFO(r.what << ": worst sin " << worst_sin << " ulp, worst cos " << worst_cos << " ulp");
    CHECK(worst_sin < 1.0);
    CHECK(worst_cos < 1.0);
  }
  for (double x : {std::nextafter(far, double(INFINITY)), -2 * far, 1e9 + 0.5, 1e300, double(INFINITY), -double(INFINITY)}) {
    double s, c, ls, lc;
    detail::sin_cos(x, s, c);
    ::sincos(x, &ls, &lc);
    INFO("x = " << x);
    CHECK((s == ls || (std::isnan(s) && std::isnan(ls))));
    CHECK((c == lc || (std::isnan(c) && std::isnan(lc))));
  }
  double s, c;
  detail::sin_cos(std::nan(""), s, c);
  CHECK(std::isnan(s));
  CHECK(std::isnan(c));
}

TEST_CASE("Model::autonomous() holds exactly when the Lagrangian's dL/dt vanishes", "[dynamics][kinematics]") {
  std::mt19937_64 rng(12);
  for (int n = 1; n <= 3; ++n) {
    for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
      for (const bool axisymmetric : {false, true}) {
        const Model model = random_model(rng, n, kin, axisymmetric);
        double largest = 0;
        for (int trial = 0; trial < 5; ++trial) {
          const auto x = random_state(rng, model);
          largest = std::max(largest, std::abs(lagrange(model, x.data(), x.data() + model.dofs(), 0.3 * trial).dLdt));
        }
        INFO("links " << n << (kin == Kinematics::gimbal ? " gimbal" : " hooke") << (axisymmetric ? " I1 = I2" : ""));
        CHECK(model.autonomous() == (largest < 1e-12));
        if (!model.autonomous()) CHECK(largest > 1e-6);
      }
    }
  }
}

TEST_CASE("the yoke's cross arm is the joint's first axis, the inner arm its second", "[kinematics]") {
  // Independent of the registry: the first axis of a joint is a column of the parent's frame
  // (for link 1 the fixed frame under gimbal; under hooke the drive-turned shaft, so no column),
  // the second is perpendicular to it and a column of the link's frame (for link 1 under gimbal
  // it is fixed before the spin psi about the link's axis, so only across that axis).
  std::mt19937_64 rng(13);
  for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
    const Model model = random_model(rng, 3, kin, false);
    const auto x = random_state(rng, model);
    std::vector<LinkPose> poses;
    link_poses(model, std::span(x).subspan(0, model.dofs()), 0.4, poses);
    for (int i = 0; i < 3; ++i) {
      const LinkPose& p = poses[i];
      const Eigen::Vector3d outer_local = p.world_R_parent.transpose() * p.cross_axis_outer;
      const Eigen::Vector3d inner_local = p.world_R_link.transpose() * p.cross_axis_inner;
      INFO((kin == Kinematics::gimbal ? "gimbal" : "hooke") << " link " << i + 1);
      CHECK(std::abs(p.cross_axis_outer.dot(p.cross_axis_inner)) < 1e-14);
      if (i > 0 || kin == Kinematics::gimbal) {
        CHECK(outer_local.cwiseAbs().maxCoeff() == Approx(1.0).epsilon(1e-14));  // a column of the parent
      }
      if (i > 0 || kin == Kinematics::hooke) {
        CHECK(inner_local.cwiseAbs().maxCoeff() == Approx(1.0).epsilon(1e-14));  // a column of the link
      } else {
        CHECK(std::abs(inner_local.z()) < 1e-14);  // in the shaft, across the spin psi about the link axis
      }
    }
  }
}
