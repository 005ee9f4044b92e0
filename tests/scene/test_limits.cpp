// What the loader refuses up front because it could not finish: more than the memory budget
// holds (io::memory_budget). Each refusal names its keys.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "io/system.hpp"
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
