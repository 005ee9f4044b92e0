// Basins in a scene's [[output]] (kind = "basins"): the still figure and the movie over a third
// key drawn by `cardan render`, their frames decoded and compared with each other (a movie frame
// is the still figure of its value while its attractors keep their ids, the same bytes for any
// --threads), the colours a movie keeps for attractors that go on (SlotTracker on hand-made
// frames), and the load's refusals of a basins output that cannot be drawn.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "basins/basins.hpp"
#include "image/png.hpp"
#include "model/model.hpp"
#include "output/basin_data.hpp"
#include "run_cardan.hpp"
#include "work_dir.hpp"

using namespace cardan;
namespace fs = std::filesystem;

namespace {

// scenes/basins.toml's flat link (rest and two period-1 swings at omega = 1.22) on 4 x 4 starts.
std::string flat_link(const std::string& outputs) {
  return R"([scene]
name = "flat"
[model]
kinematics = "gimbal"
omega = 1.22
[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [20.0, 45.0, 30.0]
stiffness = 35.005
damping = 1.0
[initial]
phi = [0.0]
theta = [0.0]
[integrator]
rtol = 1e-10
atol = 1e-10
[scan]
x = {key = "initial.phi[0]", from = -1.5, to = 1.5, count = 4}
y = {key = "initial.theta[0]", from = -1.5, to = 1.5, count = 4}
)" + outputs;
}

testing::RunResult render(const fs::path& dir, const std::string& scene, const std::string& args = "") {
  std::ofstream(dir / "scene.toml") << scene;
  return testing::run_in(dir, CARDAN_BINARY, "render scene.toml -q " + args);
}

bool same_pixels(const fs::path& a, const fs::path& b) {
  const image::Rgba8 x = image::read_png(a), y = image::read_png(b);
  return x.width == y.width && x.height == y.height && x.pixels == y.pixels;
}

basins::Attractor periodic(int id, double phi) {
  basins::Attractor a;
  a.id = id;
  a.kind = basins::AttractorKind::periodic;
  a.period = 1;
  a.width = 4;
  a.point = {phi, 0, 0, 0};
  a.points = a.point;
  return a;
}

basins::Attractor rest(int id) {
  basins::Attractor a = periodic(id, 0.0);
  a.kind = basins::AttractorKind::fixed_point;
  return a;
}

}  // namespace

TEST_CASE("a basins movie's frames are the still figures of its values, the same for any --threads", "[gl][basins]") {
  const fs::path dir = testing::work_dir("cardan_basin_outputs", "movie");
  const std::string size = "width = 600\nheight = 500";
  // Twice the same value: the second frame's attractors go on from the first's and keep their colours.
  const std::string outputs = "[[output]]\nname = \"still\"\nkind = \"basins\"\n" + size + "\n" +
                              "[[output]]\nname = \"movie\"\nkind = \"basins\"\n" + size +
                              "\nmovie = {key = \"model.omega\", values = [1.22, 1.22, 1.1]}\n";
  const testing::RunResult r = render(dir, flat_link(outputs), "--threads 2");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const fs::path movie = dir / "out/flat/movie";
  REQUIRE(fs::exists(movie / "frame_000002.png"));
  CHECK_FALSE(fs::exists(movie / "frame_000003.png"));
  CHECK(same_pixels(movie / "frame_000000.png", dir / "out/flat/still.png"));
  CHECK(same_pixels(movie / "frame_000000.png", movie / "frame_000001.png"));
  // At omega = 1.1 the rest state is unstable and only the swings remain: another picture.
  CHECK_FALSE(same_pixels(movie / "frame_000001.png", movie / "frame_000002.png"));
  const fs::path once = testing::work_dir("cardan_basin_outputs", "threads");
  REQUIRE(render(once, flat_link(outputs), "--threads 1 --only movie").status == 0);
  for (const char* f : {"frame_000000.png", "frame_000001.png", "frame_000002.png"})
    CHECK(testing::read_file(movie / f) == testing::read_file(once / "out/flat/movie" / f));
}

TEST_CASE("a movie keeps the colour of an attractor that goes on and gives new ones the free colours", "[basins]") {
  const Model model = Model::compile([] {
    ModelSpec m;
    m.omega = 1.0;
    m.links.resize(1);
    m.links[0].stiffness = 1.0;
    m.links[0].inertia = {1.0, 2.0, 1.0};
    return m;
  }());
  const basins::StateMetric metric(model);
  output::SlotTracker slots(0.5);
  basins::BasinResult a;
  a.attractors = {rest(0), periodic(1, 0.7), periodic(2, -0.7)};
  CHECK(slots.next(a, metric) == std::vector<std::size_t>{0, 1, 2});
  // Rest is gone, the swings moved a little and come in the other order: they keep 2 and 1.
  basins::BasinResult b;
  b.attractors = {periodic(0, -0.75), periodic(1, 0.75)};
  CHECK(slots.next(b, metric) == std::vector<std::size_t>{2, 1});
  // Rest again (colour 0 is free), and a swing too far from both (> 0.5) is a new one.
  basins::BasinResult c;
  c.attractors = {rest(0), periodic(1, 0.8), periodic(2, 2.0)};
  CHECK(slots.next(c, metric) == std::vector<std::size_t>{0, 1, 2});
  // A period-2 orbit where a period-1 was is another attractor.
  basins::BasinResult d;
  d.attractors = {periodic(0, 0.8)};
  d.attractors[0].period = 2;
  d.attractors[0].points = {0.8, 0, 0, 0, 0.9, 0, 0, 0};
  CHECK(slots.next(d, metric) == std::vector<std::size_t>{0});
}

TEST_CASE("a basins output that cannot be drawn stops the load, naming the key", "[basins]") {
  const fs::path dir = testing::work_dir("cardan_basin_outputs", "refusals");
  struct Case {
    std::string scene, key;
  };
  std::string no_scan = flat_link("[[output]]\nname = \"b\"\nkind = \"basins\"\n");
  no_scan.erase(no_scan.find("[scan]"), no_scan.find("[[output]]") - no_scan.find("[scan]"));
  std::string model_axis = flat_link("[[output]]\nname = \"b\"\nkind = \"basins\"\n");
  model_axis.replace(model_axis.find("initial.theta[0]"), 16, "model.link[0].damping");
  const Case cases[] = {
      {no_scan, "output[0].kind"},
      {model_axis, "output[0].kind"},
      {flat_link("[[output]]\nname = \"b\"\nkind = \"basins\"\nfps = 4\n"), "output[0].fps"},
      {flat_link("[[output]]\nname = \"b\"\nkind = \"basins\"\nmovie = {key = \"initial.phi[0]\", values = [0.1, 0.2]}\n"),
       "output[0].movie.key"},
      {flat_link("[[output]]\nname = \"b\"\nkind = \"basins\"\nmovie = {key = \"model.omgea\", values = [1, 2]}\n"),
       "output[0].movie.key"},
      {flat_link("[[output]]\nname = \"b\"\nkind = \"basins\"\ntransient = 50\nperiods = 50\n"), "output[0].periods"},
  };
  for (const Case& c : cases) {
    const testing::RunResult r = render(dir, c.scene);
    INFO(c.key << "\n" << r.err);
    CHECK(r.status == 1);
    CHECK(r.err.find(c.key) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
}

TEST_CASE("a basins figure and a movie drawn from `cardan attractors` files are the computed ones", "[gl][basins]") {
  const fs::path dir = testing::work_dir("cardan_basin_outputs", "from");
  const std::string size = "width = 500\nheight = 400\n";
  const std::string computed = "[[output]]\nname = \"still\"\nkind = \"basins\"\n" + size +
                               "[[output]]\nname = \"movie\"\nkind = \"basins\"\n" + size +
                               "movie = {key = \"model.omega\", values = [1.22, 1.1]}\n";
  const std::string read = "[[output]]\nname = \"still\"\nkind = \"basins\"\nfrom = \"still.json\"\n" + size +
                           "[[output]]\nname = \"movie\"\nkind = \"basins\"\nfrom = \"frames\"\n" + size +
                           "movie = {key = \"model.omega\", values = [1.22, 1.1]}\n";
  REQUIRE(render(dir, flat_link(computed)).status == 0);
  fs::rename(dir / "out", dir / "computed");
  std::ofstream(dir / "read.toml") << flat_link(read);
  fs::create_directories(dir / "frames");
  // The frames' files, made as a cluster would make them: one `cardan attractors` per value (the
  // second in shards).
  REQUIRE(testing::run_in(dir, CARDAN_BINARY, "attractors read.toml -q --json still.json").status == 0);
  REQUIRE(testing::run_in(dir, CARDAN_BINARY, "attractors read.toml -q --json frames/frame_000000.json").status == 0);
  // Missing frame 1: the render says how to make it, and writes no movie.
  const testing::RunResult missing = testing::run_in(dir, CARDAN_BINARY, "render read.toml -q --only movie");
  INFO(missing.err);
  CHECK(missing.status == 1);
  CHECK(missing.err.find("frames/frame_000001.json is missing: make it with `cardan attractors 'read.toml' --set "
                         "'model.omega=1.1' --json 'frames/frame_000001.json'`") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out/flat/movie/frame_000000.png"));
  for (const char* shard : {"1/2", "2/2"})
    REQUIRE(testing::run_in(dir, CARDAN_BINARY, std::string("attractors read.toml -q --set model.omega=1.1 --shard ") + shard +
                                                    " --json part" + shard[0] + ".json").status == 0);
  REQUIRE(testing::run_in(dir, CARDAN_BINARY,
                          "attractors read.toml -q --set model.omega=1.1 --merge part1.json part2.json --json frames/frame_000001.json")
              .status == 0);
  const testing::RunResult r = testing::run_in(dir, CARDAN_BINARY, "render read.toml -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(same_pixels(dir / "out/flat/still.png", dir / "computed/flat/still.png"));
  for (const char* f : {"frame_000000.png", "frame_000001.png"})
    CHECK(same_pixels(dir / "out/flat/movie" / f, dir / "computed/flat/movie" / f));
  // A file of another plane is refused, naming the line that differs.
  REQUIRE(testing::run_in(dir, CARDAN_BINARY, "attractors read.toml -q --set model.omega=1.3 --json frames/frame_000001.json").status == 0);
  const testing::RunResult stale = testing::run_in(dir, CARDAN_BINARY, "render read.toml -q --only movie");
  CHECK(stale.status == 1);
  CHECK(stale.err.find("model.omega = 1.3 -> 1.1") != std::string::npos);
  // Another strobe phase is another map: refused too, before anything is drawn.
  REQUIRE(testing::run_in(dir, CARDAN_BINARY,
                          "attractors read.toml -q --set 'poincare={kind=\"strobe\", periods=10, phase=0.25}' --json still.json")
              .status == 0);
  fs::remove_all(dir / "out");
  const testing::RunResult phase = testing::run_in(dir, CARDAN_BINARY, "render read.toml -q");
  CHECK(phase.status == 1);
  CHECK(phase.err.find("attractors.phase: 0.25 -> 0") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
}
