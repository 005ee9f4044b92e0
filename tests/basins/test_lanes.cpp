// Starts settled in vector lanes (settle_starts through integrate_ensemble) against each start
// settled alone by settle() (StrobeMap::iterate, one integrate_at per chunk): every field of every
// Settled bit for bit the same at lane widths 1, 2 and 4 and 1 or 3 threads, on a 4 x 4 grid of
// scenes/basins.toml's link (rest and both swings reached) and on 3 x 3 starts of the tumbling
// link of test_swing.cpp with a short budget (chaotic verdicts, MEGNO after the chunks, beside a
// start that settles); a step budget that some starts exceed names the first of them in start
// order at every width; and `cardan attractors` writes the same bytes at CARDAN_LANES=1, 2 and 4.
// Width 4 runs only on a CPU with AVX2 (else a warning says it was skipped).
#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "basins/basins.hpp"
#include "model/lane_dynamics.hpp"
#include "run_cardan.hpp"
#include "scene/parameters.hpp"
#include "scenes.hpp"
#include "work_dir.hpp"

using namespace cardan;
using namespace cardan::basins;

namespace {

std::vector<int> widths_here() {
  std::vector<int> w{1, 2};
  if (lanes_available(4)) {
    w.push_back(4);
  } else {
    WARN("this CPU has no AVX2: lane width 4 is skipped");
  }
  return w;
}

// scenes/basins.toml's flat link (I = (20, 45, 30), omega = 1.22, c = 1) on 4 x 4 starts over [-2, 2]^2.
test::LinkCase basins_case() {
  test::LinkCase c;
  c.inertia = "[20.0, 45.0, 30.0]";
  c.omega = 1.22;
  c.damping = 1.0;
  c.half_width = 2.0;
  return c;
}

// test_swing.cpp's link (I = (5, 60, 33), omega = 1.15): swings and a chaotic tumble.
test::LinkCase tumble_case() {
  test::LinkCase c;
  c.inertia = "[5.0, 60.0, 33.0]";
  c.omega = 1.15;
  c.damping = 1.0;
  c.count = 3;
  return c;
}

// The grid's starts, y major (find_attractors' cell order).
std::vector<std::array<double, 2>> grid(const SceneSpec& scene) {
  std::vector<std::array<double, 2>> out;
  for (double y : scene.scan->y.values)
    for (double x : scene.scan->x.values) out.push_back({x, y});
  return out;
}

// Start k's first strobe point, built here from the scene's keys.
std::vector<double> first_point(const SceneSpec& scene, const StrobeMap& map, const std::array<double, 2>& start) {
  ModelSpec m = scene.model;
  InitialSpec init = scene.initial;
  Parameter::resolve(scene, scene.scan->x.key).apply(m, init, start[0]);
  Parameter::resolve(scene, scene.scan->y.key).apply(m, init, start[1]);
  return map.first_point(initial_state(Model::compile(m), init));
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

void check_same(const Settled& got, const Settled& want) {
  CHECK(got.kind == want.kind);
  CHECK(got.period == want.period);
  CHECK(got.width == want.width);
  CHECK(got.periods == want.periods);
  CHECK(got.evaluations == want.evaluations);
  CHECK(same_bits(got.residual, want.residual));
  CHECK(same_bits(got.megno, want.megno));
  CHECK(same_bits(got.exponent, want.exponent));
  REQUIRE(got.points.size() == want.points.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < got.points.size(); ++i) differing += same_bits(got.points[i], want.points[i]) ? 0 : 1;
  CHECK(differing == 0);
}

// Every start of the scene settled alone and by settle_starts at every width and 1 or 3 threads.
// Returns the starts settled alone.
std::vector<Settled> check_widths(const SceneSpec& scene, const SettleSettings& settings) {
  const StrobeMap map(scene);
  const StateMetric metric(map.model());
  const auto starts = grid(scene);
  std::vector<Settled> alone;
  for (const auto& s : starts) alone.push_back(settle(map, metric, first_point(scene, map, s), settings));
  for (int lanes : widths_here())
    for (int threads : {1, 3}) {
      BasinOptions options;
      options.lanes = lanes;
      options.threads = threads;
      const std::vector<Settled> got = settle_starts(scene, map, metric, starts, settings, options);
      REQUIRE(got.size() == alone.size());
      for (std::size_t k = 0; k < got.size(); ++k) {
        INFO("lanes " << lanes << ", threads " << threads << ", start " << k);
        check_same(got[k], alone[k]);
      }
    }
  return alone;
}

}  // namespace

TEST_CASE("Starts settled in lanes are those settled alone, at every lane width and thread count", "[basins][lanes]") {
  SECTION("scenes/basins.toml's link: rest and both swings") {
    const SceneSpec scene = test::link_spec(basins_case());
    const std::vector<Settled> alone = check_widths(scene, SettleSettings{});
    // More than one attractor: rest and swings far apart in phase space.
    const StrobeMap map(scene);
    const StateMetric metric(map.model());
    Catalogue catalogue(map, metric, 1e-3);
    for (std::size_t k = 0; k < alone.size(); ++k) {
      REQUIRE(alone[k].kind == AttractorKind::periodic);
      catalogue.identify(alone[k], k);
    }
    CHECK(catalogue.attractors().size() >= 3);
  }
  SECTION("the tumbling link on a short budget: verdicts after the chunks") {
    SettleSettings s;
    s.transient = 40;
    s.periods = 200;
    s.indicator_periods = 100;
    const std::vector<Settled> alone = check_widths(test::link_spec(tumble_case()), s);
    std::set<AttractorKind> kinds;
    for (const Settled& a : alone) kinds.insert(a.kind);
    // The tumble's verdicts, and the start on the hanging state settled at rest beside them.
    CHECK(kinds.count(AttractorKind::chaotic) == 1);
    CHECK(kinds.count(AttractorKind::periodic) == 1);
  }
}

TEST_CASE("A step budget some starts exceed names the first of them in start order, at every lane width",
          "[basins][lanes]") {
  test::LinkCase c = basins_case();
  std::string text = test::link_scene(c);
  text.replace(text.find("from = -2, to = 2"), 17, "from = 0.1, to = 2");
  text.replace(text.find("from = -2, to = 2"), 17, "from = 0.1, to = 2");
  text.replace(text.find("[scan]"), 6, "max_steps = 2000\n[scan]");
  const SceneSpec scene = parse_scene(text, "budget.toml");
  const StrobeMap map(scene);
  const StateMetric metric(map.model());
  const auto starts = grid(scene);
  // Alone, in order: which starts exceed it.
  std::vector<std::size_t> failing;
  std::string first_error;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    try {
      settle(map, metric, first_point(scene, map, starts[k]), SettleSettings{});
    } catch (const std::exception& e) {
      if (failing.empty()) first_error = e.what();
      failing.push_back(k);
    }
  }
  REQUIRE(failing.size() >= 2);
  REQUIRE(failing.front() > 0);
  for (int lanes : widths_here()) {
    BasinOptions options;
    options.lanes = lanes;
    options.threads = 2;
    INFO("lanes " << lanes);
    CHECK_THROWS_WITH(settle_starts(scene, map, metric, starts, SettleSettings{}, options),
                      Catch::StartsWith("attractors: start " + std::to_string(failing.front()) + " (") &&
                          Catch::EndsWith("): " + first_error));
  }
}

TEST_CASE("cardan attractors writes the same bytes at CARDAN_LANES=1, 2 and 4", "[basins][lanes][cli]") {
  const std::filesystem::path dir = testing::work_dir("cardan_attractors_lanes", "run");
  std::ofstream(dir / "basins.toml") << "[scene]\nname = \"basins\"\n" << test::link_scene(basins_case());
  const char* saved = std::getenv("CARDAN_LANES");
  const std::optional<std::string> keep = saved ? std::optional<std::string>(saved) : std::nullopt;
  std::vector<std::string> texts;
  for (int lanes : widths_here()) {
    setenv("CARDAN_LANES", std::to_string(lanes).c_str(), 1);
    const std::string json = "out/lanes" + std::to_string(lanes) + ".json";
    const testing::RunResult r = testing::run_in(dir, CARDAN_BINARY, "attractors basins.toml --threads 2 -q --json " + json);
    INFO("CARDAN_LANES=" << lanes << ": " << r.err);
    CHECK(r.status == 0);
    texts.push_back(testing::read_file(dir / json));
  }
  if (keep) setenv("CARDAN_LANES", keep->c_str(), 1);
  else unsetenv("CARDAN_LANES");
  REQUIRE(texts.front().find("\"kind\": \"periodic\"") != std::string::npos);
  for (std::size_t i = 1; i < texts.size(); ++i) CHECK(texts[i] == texts.front());
}
