// The bounds the loader refuses scenes on (scene/chain_limits.hpp), against the dynamics and
// the integrator themselves: the step bound is below the steps every method takes, the fastest
// motion below the chain's fastest small oscillation, the mass-matrix bounds hold in every
// configuration, and a chain they call unfactorable cannot be factored.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include <Eigen/Eigenvalues>

#include "integrate/integrate.hpp"
#include "model/dynamics.hpp"
#include "model/energy.hpp"
#include "scene/chain_limits.hpp"
#include "scene/scene.hpp"

using namespace cardan;

namespace {

namespace fs = std::filesystem;

// A random chain of n links, as a spec (the bounds read specs).
ModelSpec random_chain(std::mt19937_64& rng, int n, Kinematics kin) {
  std::uniform_real_distribution<double> u(0.1, 3.0);
  ModelSpec m;
  m.kinematics = kin;
  m.gravity = 9.81;
  m.omega = 0;
  for (int i = 0; i < n; ++i) {
    LinkSpec l;
    l.mass = u(rng);
    l.length = u(rng);
    l.com = l.length * u(rng) / 3.0;
    l.inertia = {0.1 * u(rng), 0.1 * u(rng), 0.05 * u(rng)};
    l.stiffness = u(rng) * 5;
    m.links.push_back(l);
  }
  return m;
}

MatrixX mass_matrix(const Model& model, const std::vector<double>& q) {
  const Dynamics dyn(model);
  const std::vector<double> qd(q.size(), 0.0);
  MatrixX M;
  VectorX f;
  dyn.equations(q.data(), qd.data(), 0.0, M, f);
  return M;
}

// The Hessian of V + U at q (central differences of the energies).
Eigen::MatrixXd stiffness_matrix(const Model& model, const std::vector<double>& q0) {
  const int n = model.dofs();
  const std::vector<double> qd(static_cast<std::size_t>(n), 0.0);
  auto potential = [&](std::vector<double> q) {
    const Energies e = energies(model, q, qd, 0.0);
    return e.V + e.U;
  };
  const double h = 1e-4;
  Eigen::MatrixXd K(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      auto at = [&](double di, double dj) {
        std::vector<double> q = q0;
        q[static_cast<std::size_t>(i)] += di;
        q[static_cast<std::size_t>(j)] += dj;
        return potential(q);
      };
      K(i, j) = (at(h, h) - at(h, -h) - at(-h, h) + at(-h, -h)) / (4 * h * h);
    }
  return K;
}

}  // namespace

TEST_CASE("the fastest motion is never above the chain's fastest small oscillation", "[limits]") {
  std::mt19937_64 rng(7);
  for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
    for (int n = 1; n <= 4; ++n) {
      for (int trial = 0; trial < 5; ++trial) {
        const ModelSpec spec = random_chain(rng, n, kin);
        const Model model = Model::compile(spec);
        const std::vector<double> rest(static_cast<std::size_t>(model.dofs()), 0.0);
        const MatrixX M = mass_matrix(model, rest);
        const Eigen::MatrixXd K = stiffness_matrix(model, rest);
        const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(K, Eigen::MatrixXd(M));
        const double fastest = std::sqrt(modes.eigenvalues().maxCoeff());
        const double bound = fastest_motion(spec, false).omega;
        INFO(name_of(kin, kinematics_names) << ", " << n << " links: modes up to " << fastest << " rad/s, bound " << bound);
        CHECK(bound <= fastest * (1 + 1e-6));
        CHECK(bound > 0);
        // One link with I1 = I2: the bound is the frequency.
        if (n == 1 && spec.links[0].inertia[0] == spec.links[0].inertia[1]) CHECK(bound == Approx(fastest).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE("the mass-matrix bounds hold in every configuration", "[limits]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-3.2, 3.2);
  for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
    for (int n = 1; n <= 5; ++n) {
      const ModelSpec spec = random_chain(rng, n, kin);
      const Model model = Model::compile(spec);
      const std::vector<MassBounds> bounds = mass_bounds(spec);
      for (int trial = 0; trial < 200; ++trial) {
        std::vector<double> q(static_cast<std::size_t>(model.dofs()));
        for (double& a : q) a = angle(rng);
        const MatrixX M = mass_matrix(model, q);
        for (int k = 0; k < n; ++k) {
          const double a = M(2 * k, 2 * k), b = M(2 * k + 1, 2 * k + 1);
          const MassBounds& bk = bounds[static_cast<std::size_t>(k)];
          CHECK((a + b) / 2 >= bk.low * (1 - 1e-12));
          CHECK(std::max(a, b) <= bk.high * (1 + 1e-12));
        }
      }
    }
  }
}

TEST_CASE("a chain the mass span calls unfactorable cannot be factored at any state", "[limits]") {
  // scenes/swing.toml's rods with link 1 a million times longer.
  ModelSpec spec;
  spec.kinematics = Kinematics::hooke;
  spec.omega = 3.14;
  for (const auto [m, L, e, r] : {std::array{1.0, 1e6, 0.5, 0.03}, std::array{0.6, 0.8, 0.4, 0.025}}) {
    LinkSpec l;
    l.mass = m, l.length = L, l.com = e, l.radius = r, l.inertia = cylinder_inertia(m, r, L);
    spec.links.push_back(l);
  }
  REQUIRE(mass_span(spec).singular());
  const Model model = Model::compile(spec);
  const Dynamics dyn(model);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> x(8);
    for (double& v : x) v = angle(rng);
    std::vector<double> dx(8);
    CHECK_THROWS_AS(dyn(x, dx, 0.0), SingularMassMatrix);
  }
  // A thousand times longer is fine.
  spec.links[0].length = 1e3;
  spec.links[0].inertia = cylinder_inertia(1.0, 0.03, 1e3);
  CHECK_FALSE(mass_span(spec).singular());
}

TEST_CASE("the step bound is below the steps every method takes on the shipped scenes", "[limits]") {
  const fs::path root = fs::path(CARDAN_SOURCE_DIR) / "scenes";
  std::vector<fs::path> scenes;
  for (const fs::path& dir : {root, root / "hard"})
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".toml") scenes.push_back(entry.path());
  std::sort(scenes.begin(), scenes.end());
  REQUIRE(scenes.size() >= 14);
  // Each scene as it is, and the double link started near rest and near upside down.
  std::vector<std::pair<std::string, SceneSpec>> cases;
  for (const fs::path& file : scenes) cases.emplace_back(file.filename().string(), load_scene(file));
  for (const double a : {1e-3, 3.0}) {
    SceneSpec s = load_scene(root / "double.toml");
    s.initial.phi = {a, -a / 2};
    s.initial.theta = {a / 2, a};
    cases.emplace_back("double.toml at " + std::to_string(a) + " rad", s);
  }
  double worst = 1e300;
  std::string worst_case;
  for (const auto& [name, scene] : cases) {
    const Model model = Model::compile(scene.model);
    const std::vector<double> x0 = initial_state(model, scene.initial);
    // Ten swings of the fastest motion (the bound is linear in the length).
    const double w = fastest_motion(scene.model, false).omega;
    const double seconds = std::min(scene.simulation.t_end, 10 * 2 * 3.14159 / w);
    for (Method method : {Method::verner87, Method::dopri5, Method::dop853, Method::bulirsch_stoer, Method::fehlberg78,
                          Method::cash_karp54, Method::verner65, Method::verner98, Method::rosenbrock4}) {
      for (double tol : {1e-3, 1e-9}) {
        if (method == Method::rosenbrock4 && tol < 1e-6) continue;  // 1e5 steps a swing: slow, and far above
        IntegratorSpec spec = scene.integrator;
        spec.method = method;
        spec.rtol = spec.atol = tol;
        const StepBound bound = minimum_steps(scene.model, scene.initial, spec, seconds, 1);
        const std::vector<double> times{seconds};
        RunStats stats;
        try {
          stats = integrate_at(model, spec, x0, 0.0, times, [](double, std::span<const double>) {});
        } catch (const NumericalError& e) {
          // zero_inertia_link2 stops at its singularity: the steps until then still count.
          if (name != "zero_inertia_link2.toml") FAIL(name << ": " << e.what());
          continue;
        }
        const double margin = static_cast<double>(stats.steps) / std::max(bound.steps, 1.0);
        INFO(name << " " << name_of(method, method_names) << " at " << tol << ": "
             << stats.steps << " steps, bound " << bound.steps << " (" << bound.why << ")");
        CHECK(static_cast<double>(stats.steps) >= bound.steps);
        if (margin < worst) worst = margin, worst_case = name + " " + std::string(name_of(method, method_names));
      }
    }
  }
  WARN("the closest: " << worst_case << " takes " << worst << " times the bound");
}

TEST_CASE("a fixed step takes exactly the bound's steps", "[limits]") {
  SceneSpec scene = load_scene(fs::path(CARDAN_SOURCE_DIR) / "scenes/double.toml");
  scene.integrator.method = Method::rk4;
  scene.integrator.dt = 0.01;
  const Model model = Model::compile(scene.model);
  const std::vector<double> times{5.0};
  const RunStats stats = integrate_at(model, scene.integrator, initial_state(model, scene.initial), 0.0, times,
                                      [](double, std::span<const double>) {});
  CHECK(static_cast<double>(stats.steps) == Approx(minimum_steps(scene.model, scene.initial, scene.integrator, 5.0, 1).steps));
}

namespace {

// The message of the SingularMassMatrix `f` throws; fails the test if it throws none.
template <class F>
std::string singular_message(F&& f) {
  try {
    f();
  } catch (const SingularMassMatrix& e) {
    return e.what();
  }
  FAIL("no SingularMassMatrix");
  return "";
}

}  // namespace

TEST_CASE("every singular mass matrix names the time, the link, the cause and a hint", "[limits]") {
  using Catch::Matchers::Contains;
  using Catch::Matchers::StartsWith;
  // scenes/hard/zero_inertia_link2.toml's link 2 exactly at phi_2 = 90 deg: theta_2 moves nothing.
  SceneSpec lock = load_scene(fs::path(CARDAN_SOURCE_DIR) / "scenes/hard/zero_inertia_link2.toml");
  const Model point = Model::compile(lock.model);
  const std::vector<double> q{0.1, 0.2, 1.5707963267948966, 0.3}, qd{0.0, 0.1, 0.2, 0.0};
  auto lost_theta2 = [](const std::string& message) {
    CHECK_THAT(message, StartsWith("numerical trouble at t = 1.25 s, link 2: singular mass matrix: theta_2 no "
                                   "longer moves the chain") &&
                            Contains("hint: link 2 has zero inertia"));
  };
  // Where the integrator does not look: the energies of a state (a CSV row), and the tangent.
  lost_theta2(singular_message([&] { energies(point, q, qd, 1.25); }));
  std::vector<double> x(q);
  x.insert(x.end(), qd.begin(), qd.end());
  std::vector<double> J(64), dxdt(8);
  lost_theta2(singular_message([&] { Dynamics(point).jacobian(x.data(), 1.25, J.data(), dxdt.data()); }));

  // One axisymmetric gimbal link without I3 at phi = 90 deg, through the closed form.
  ModelSpec one;
  one.omega = 0.5;
  one.links.push_back(LinkSpec{1.0, 2.0, 1.0, {0.2, 0.2, 0.0}, false, 1.0, 0.0, 0.1});
  const Model closed = Model::compile(one);
  REQUIRE(closed.closed_form());
  std::vector<double> qdd(2);
  CHECK_THAT(singular_message([&] { Dynamics(closed).accelerations(q.data() + 2, qd.data(), 3.5, qdd.data()); }),
             StartsWith("numerical trouble at t = 3.5 s, link 1: singular mass matrix: theta_1 no longer moves") &&
                 Contains("hint: link 1 has zero inertia"));

  // Rods 3e4 m and 0.8 m: inside the mass span's bounds, yet this state's pivot is lost.
  ModelSpec rods;
  rods.kinematics = Kinematics::hooke;
  for (const auto [m, L, e, r] : {std::array{1.0, 3e4, 0.5, 0.03}, std::array{0.6, 0.8, 0.4, 0.025}}) {
    LinkSpec l;
    l.mass = m, l.length = L, l.com = e, l.radius = r, l.inertia = cylinder_inertia(m, r, L);
    rods.links.push_back(l);
  }
  REQUIRE_FALSE(mass_span(rods).singular());
  const Model long_rod = Model::compile(rods);
  const std::vector<double> bent{0.9, 0.4, -0.5, 1.1, 0, 0, 0, 0};
  std::vector<double> dbent(8);
  const Dynamics dyn(long_rod);
  CHECK_THAT(singular_message([&] { dyn(bent, dbent, 0.5); }),
             StartsWith("numerical trouble at t = 0.5 s, link 2: singular mass matrix: the pivot of phi_2") &&
                 Contains("hint: the chain's inertias span more than double precision resolves: link 1 (mass 1 kg, "
                          "length 3e+04 m") &&
                 Contains("Bring the links' sizes closer"));
}
