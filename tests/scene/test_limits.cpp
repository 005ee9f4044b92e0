// What the loader refuses up front because it could not finish: more than the memory budget
// holds (io::memory_budget), more steps than integrator.max_steps, a mass matrix double
// precision cannot factor. Each refusal names its keys; each limit is checked on both sides.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "io/system.hpp"
#include "scene/chain_limits.hpp"
#include "scene/scene.hpp"

using cardan::SceneError;
using cardan::SceneSpec;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

constexpr std::uint64_t MiB = std::uint64_t{1} << 20;

SceneSpec parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return cardan::parse_scene(text, "scenes/limits.toml", overrides);
}

// The error a scene raises; fails the test if it is accepted.
SceneError scene_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse(text, overrides);
  } catch (const SceneError& e) {
    return e;
  }
  FAIL("the scene was accepted");
  throw std::logic_error("unreachable");
}

// The paper's double link at omega = 0.5 (as scenes/kseries.toml), with a map.
const std::string paper_double = R"([model]
omega = 0.5

[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005

[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005

[initial]
phi = [0.2, -0.1]
theta = [0.1, 0.3]

[integrator]
rtol = 1e-8
atol = 1e-8

[poincare]
periods = 30
transient = 5
)";

// Two rods on Hooke joints (as scenes/swing.toml); line 6 is link 1's length.
const std::string rods = R"([model]
kinematics = "hooke"
omega = 3.14159265358979

[[model.link]]
length = 1.0
mass = 1.0
com = 0.5
radius = 0.03
inertia = "cylinder"

[[model.link]]
mass = 0.6
length = 0.8
com = 0.4
radius = 0.025
inertia = "cylinder"

[initial]
phi = [0.9, -0.5]
theta = [0.4, 1.1]
)";

}  // namespace

TEST_CASE("the memory budget is half of the least room: free memory, ulimit -v, the cgroup") {
  cardan::io::MemoryFacts f;
  CHECK(cardan::io::memory_budget(f).bytes == 0);  // nothing known: nothing refused

  f.available = 21000 * MiB;
  auto b = cardan::io::memory_budget(f);
  CHECK(b.bytes == 10500 * MiB);
  CHECK(b.why == "half of the 21000 MiB this machine has free");

  // An address-space limit counts what the process maps already.
  f.address_limit = 6000 * MiB;
  f.address_used = 400 * MiB;
  b = cardan::io::memory_budget(f);
  CHECK(b.bytes == 2800 * MiB);
  CHECK_THAT(b.why, StartsWith("half of the 5600 MiB of address space") && Contains("6000 MiB (ulimit -v)"));

  // A cgroup limit with most of it in use is the tightest.
  f.cgroup_limit = 4096 * MiB;
  f.cgroup_used = 3096 * MiB;
  f.cgroup_file = "/sys/fs/cgroup/memory.max";
  b = cardan::io::memory_budget(f);
  CHECK(b.bytes == 500 * MiB);
  CHECK_THAT(b.why, StartsWith("half of the 1000 MiB its cgroup leaves") && Contains("/sys/fs/cgroup/memory.max"));

  // A looser limit does not matter; one used up leaves next to nothing (not "unknown").
  f.address_limit = 0;
  f.cgroup_used = f.cgroup_limit + MiB;
  CHECK(cardan::io::memory_budget(f).bytes == 1);
}

TEST_CASE("this process's memory figures are read") {
  const cardan::io::MemoryFacts f = cardan::io::memory_facts();
  CHECK(f.available > 0);
  if (f.address_limit > 0) CHECK(f.address_used > 0);
  if (f.cgroup_limit > 0) CHECK_THAT(f.cgroup_file, Contains("memory."));
}

TEST_CASE("a sample_dt whose samples do not fit the budget is refused, saying why") {
  // One link's rows are 8 (1 + 4) bytes: 9e8 of them are 34 GiB.
  const std::string one_link = "[model]\n[[model.link]]\nmass = 1\nlength = 1\ninertia = [0.1, 0.1, 0.01]\n"
                               "[initial]\nphi = [0.1]\ntheta = [0.0]\n";
  const cardan::io::MemoryBudget budget = cardan::io::memory_budget();
  const double bytes = (9e8 + 1) * 40;
  const std::string run = "[integrator]\nmax_steps = 1e15\n[simulation]\nt_end = 9e8\nsample_dt = 1\n";
  if (budget.bytes > 0 && bytes > static_cast<double>(budget.bytes)) {
    const SceneError e = scene_error(one_link + run);
    CHECK(e.key == "simulation.sample_dt");
    CHECK_THAT(e.message, Contains("asks for 900000001 samples") && Contains("more than " + budget.why) &&
                              Contains("Raise sample_dt"));
  }
  // Beyond 1e9 samples whatever the memory.
  const SceneError e = scene_error(one_link + "[integrator]\nmax_steps = 1e15\n[simulation]\nt_end = 1e9\nsample_dt = 0.5\n");
  CHECK_THAT(e.message, Contains("more than the 1e9 a run keeps"));
}

TEST_CASE("a fixed step is refused exactly when t_end / dt passes max_steps") {
  const std::string one_link = "[model]\n[[model.link]]\nmass = 1\nlength = 1\ninertia = [0.1, 0.1, 0.01]\n"
                               "[initial]\nphi = [0.1]\ntheta = [0.0]\n"
                               "[integrator]\nmethod = \"rk4\"\ndt = 0.01\nmax_steps = 1000\n";
  CHECK_NOTHROW(parse(one_link + "[simulation]\nt_end = 9.9\nsample_dt = 9.9\n"));
  const SceneError e = scene_error(one_link + "[simulation]\nt_end = 10.1\nsample_dt = 10.1\n");
  CHECK(e.key == "simulation.t_end");
  CHECK_THAT(e.message, Contains("at least 1.01e+03 steps") && Contains("rk4 steps by integrator.dt = 0.01 s") &&
                            Contains("Raise integrator.max_steps, or shorten simulation.t_end"));
}

TEST_CASE("a map too long for the budget is refused at load, naming model.omega and poincare.periods") {
  // The paper's 30 periods at omega = 1e-6 last 1.9e8 s, 3.5e7 swings of 5.45 s: more than 1e8
  // steps by any method at 1e-8 (the run would go ~25 minutes before the budget stopped it).
  SceneError e = scene_error(paper_double, {"model.omega=1e-6"});
  CHECK(e.key == "poincare.periods");
  CHECK_THAT(e.message, Contains("model.omega = 1e-06 rad/s, at --set model.omega=1e-6") &&
                            Contains("more than integrator.max_steps = 100000000") &&
                            Contains("5.45 s swing of the joint above link 2") &&
                            Contains("Raise integrator.max_steps, or ask for fewer poincare.periods or drive faster"));
  // A single period already too long: the error is at model.omega, and names the periods.
  e = scene_error(paper_double, {"model.omega=1e-9"});
  CHECK(e.key == "model.omega");
  CHECK(e.file == "--set model.omega=1e-9");
  CHECK_THAT(e.message, Contains("of the map's 30 (poincare.periods = 30, at scenes/limits.toml:27:11)") &&
                            Contains("drive faster"));
  // Either is fine with the budget raised, or at the paper's omega.
  CHECK_NOTHROW(parse(paper_double, {"model.omega=1e-6", "integrator.max_steps=1e10"}));
  CHECK_NOTHROW(parse(paper_double, {"poincare.periods=40000"}));
}

TEST_CASE("the step bound grows with the tolerance asked and the motion's frequency") {
  SceneSpec s = parse(paper_double);
  const auto at = [&](double rtol) {
    cardan::IntegratorSpec i = s.integrator;
    i.rtol = i.atol = rtol;
    return cardan::minimum_steps(s.model, s.initial, i, 1000.0, 0).steps;
  };
  CHECK(at(1e-12) > at(1e-8));
  CHECK(at(1e-8) > at(1e-4));
  // The fastest motion is link 2's joint: sqrt((k + m g e) / (I1 + m e^2)).
  const double w = std::sqrt((35.005 + 9.81 * 10) / (0.005 + 100));
  CHECK(cardan::fastest_motion(s.model, false).omega == Approx(w).epsilon(1e-12));
  CHECK(cardan::fastest_motion(s.model, false).link == 1);
  // At rest nothing needs resolving: only the stops count.
  s.initial.phi = {0, 0};
  s.initial.theta = {0, 0};
  CHECK(cardan::minimum_steps(s.model, s.initial, s.integrator, 1000.0, 0).steps == 0);
  CHECK(cardan::minimum_steps(s.model, s.initial, s.integrator, 1000.0, 80).steps == 80);
}

TEST_CASE("a chain whose mass matrix double precision cannot factor is refused at its key") {
  CHECK_NOTHROW(parse(rods, {"model.link[0].length=1e3"}));
  // Link 1 a million times longer than link 2: 1e6 .. 1e150 m all fail (1e200 overflows the cylinder).
  for (const char* length : {"1e6", "1e20", "1e150"}) {
    const SceneError e = scene_error(rods, {std::string("model.link[0].length=") + length});
    CHECK(e.key == "model.link[0].length");
    CHECK_THAT(e.message, Contains("link 1 turns about its joint with at least") && Contains("link 2 with at most") &&
                              Contains("singular mass matrix") && Contains("link 1's length"));
  }
  // In the file, the error has its line.
  std::string in_file = rods;
  in_file.replace(in_file.find("length = 1.0"), 12, "length = 1e6");
  const SceneError e = scene_error(in_file);
  CHECK(e.line == 6);
  CHECK(e.key == "model.link[0].length");
  // A vanishing link 2 is its own cause.
  const SceneError light = scene_error(rods, {"model.link[1].mass=1e-15"});
  CHECK(light.key == "model.link[1].mass");
  CHECK_THAT(light.message, Contains("link 1's mass 1 kg against link 2's 1e-15 kg"));
}

TEST_CASE("the mass span's bounds, worked by hand for two point masses") {
  // Point masses m1, m2 at e1 = 1, e2 = 2 on L1 = 3: link 1 carries m1 e1^2 + m2 (L1 - e2)^2 at
  // least (the chain folded), (m1 + m2 (3 + 2)^2) at most; link 2 m2 e2^2 both ways.
  cardan::ModelSpec m;
  m.links.resize(2);
  m.links[0].mass = 2, m.links[0].length = 3, m.links[0].com = 1, m.links[0].inertia = {0, 0, 0};
  m.links[1].mass = 5, m.links[1].length = 4, m.links[1].com = 2, m.links[1].inertia = {0, 0, 0};
  const auto b = cardan::mass_bounds(m);
  CHECK(b[0].low == Approx((2 * 1 + 5 * 1) / 2.0));
  CHECK(b[0].high == Approx(2 * 1 + 5 * 25));
  CHECK(b[1].low == Approx(5 * 4 / 2.0));
  CHECK(b[1].high == Approx(5 * 4));
  const cardan::MassSpan s = cardan::mass_span(m);
  CHECK(s.large == 1);
  CHECK(s.small == 1);
  CHECK_FALSE(s.singular());
}
