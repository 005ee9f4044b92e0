// `cardan attractors` end to end: the JSON it writes (read back with nlohmann), the same bytes for
// any --threads, fractions and errors recomputed from the grid's labels, the provenance, and the
// exit status and message of bad input (nothing written then).
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "run_cardan.hpp"
#include "scenes.hpp"
#include "work_dir.hpp"

using namespace cardan;
namespace fs = std::filesystem;

namespace {

using Result = testing::RunResult;
using testing::read_file;

// The governor (test_governor.cpp) on a 4 x 4 grid, in a folder of its own.
const fs::path& folder() {
  static const fs::path dir = [] {
    const fs::path d = testing::work_dir("cardan_attractors_cli", "run");
    test::LinkCase c;
    c.kinematics = "hooke";
    c.omega = 2.0;
    std::ofstream(d / "gov.toml") << "[scene]\nname = \"gov\"\n" << test::link_scene(c);
    std::string moved = test::link_scene(c);
    moved.replace(moved.find("initial.theta[0]"), 16, "model.link[0].stiffness");
    moved.replace(moved.find("from = -1, to = 1, count = 4}", moved.find("stiffness\"")), 29, "from = 30, to = 40, count = 4}");
    std::ofstream(d / "model_axis.toml") << moved;
    return d;
  }();
  return dir;
}

Result run_cardan(const std::string& args) { return testing::run_in(folder(), CARDAN_BINARY, args); }

}  // namespace

TEST_CASE("cardan attractors writes the attractors, their fractions and the grid as JSON, the same for any --threads",
          "[basins][cli]") {
  const std::string budget = " --transient 30 --periods 1500 -q";
  const Result one = run_cardan("attractors gov.toml --threads 1 --json out/one.json" + budget);
  INFO(one.err);
  REQUIRE(one.status == 0);
  const Result two = run_cardan("attractors gov.toml --threads 2 --json out/two.json" + budget);
  INFO(two.err);
  REQUIRE(two.status == 0);
  const std::string text = read_file(folder() / "out/one.json");
  CHECK(text == read_file(folder() / "out/two.json"));

  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
  for (const char* key : {"attractors", "cells", "grid", "settings", "provenance"}) CHECK(j.contains(key));
  const std::size_t N = j["cells"];
  CHECK(N == 16);
  const auto& labels = j["grid"]["labels"];
  REQUIRE(labels.size() == N);
  CHECK(j["grid"]["x"]["key"] == "initial.phi[0]");
  CHECK(j["grid"]["y"]["values"].size() == 4);
  std::map<int, std::size_t> counts;
  for (const auto& l : labels) ++counts[l.get<int>()];
  double sum = 0;
  REQUIRE(j["attractors"].size() == 4);
  for (const auto& a : j["attractors"]) {
    const int id = a["id"];
    CHECK(a["kind"] == "fixed_point");
    CHECK(a["period"] == 1);
    std::vector<std::string> names;
    for (const auto& [k, v] : a["point"].items()) names.push_back(k);
    CHECK(names == std::vector<std::string>{"phi1", "theta1", "dphi1", "dtheta1"});
    const double S = static_cast<double>(counts[id]) / static_cast<double>(N);
    CHECK(a["cells"] == counts[id]);
    CHECK(a["fraction"].get<double>() == Approx(S).epsilon(1e-15));
    CHECK(a["fraction_error"].get<double>() == Approx(std::sqrt(S * (1 - S) / static_cast<double>(N))).epsilon(1e-15));
    CHECK(a["stable"] == true);
    sum += a["fraction"].get<double>();
  }
  CHECK(sum == Approx(1.0));
  const auto& p = j["provenance"];
  CHECK(p["scene"] == "gov.toml");
  CHECK(p["fingerprint"].get<std::string>().size() == 64);
  CHECK(p["command"] == "attractors");
  CHECK(p["attractors.settings"].get<std::string>().find("periods 1500") != std::string::npos);
  // Written under a temporary name and renamed: only the two files are in the folder.
  CHECK(std::distance(fs::directory_iterator(folder() / "out"), fs::directory_iterator{}) == 2);
}

#if CARDAN_WITH_GL
TEST_CASE("cardan attractors --plot draws the basins with the run's record", "[basins][cli]") {
  const Result r = run_cardan("attractors gov.toml --transient 30 --periods 1500 --json out/plot.json --plot out/plot.svg -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string svg = read_file(folder() / "out/plot.svg");
  CHECK(svg.find("<svg") != std::string::npos);
  CHECK(svg.find("command: attractors") != std::string::npos);
  CHECK(svg.find("gov/basins") != std::string::npos);
  fs::remove(folder() / "out/plot.svg");
  fs::remove(folder() / "out/plot.json");
}
#endif

TEST_CASE("cardan attractors refuses bad input, naming the key or the option", "[basins][cli]") {
  struct Case {
    std::string args;
    int status;
    std::vector<std::string> says;
  };
  for (const Case& c : {Case{"model_axis.toml", 2, {"scan.y.key = model.link[0].stiffness", "plane of starts"}},
                        Case{"gov.toml --max-period 0", 2, {"--max-period 0"}},
                        Case{"gov.toml --periods 50", 2, {"--periods 50", "transient"}},
                        Case{"gov.toml --tol -1", 2, {"--tol"}},
                        Case{"gov.toml --cycles 40 --window 100", 2, {"--window 100", "cycles * max-period (320)"}},
                        Case{"gov.toml --plot out/x.txt", 2, {"--plot", ".png"}},
                        Case{"gov.toml --set model.omega=0.0", 1, {"omega"}}}) {
    const Result r = run_cardan("attractors " + c.args + " --json out/bad.json");
    INFO(c.args << ": " << r.err);
    CHECK(r.status == c.status);
    for (const auto& s : c.says) CHECK(r.err.find(s) != std::string::npos);
    CHECK_FALSE(fs::exists(folder() / "out/bad.json"));
  }
}

// The flat link of scenes/basins.toml has L(-q, -q', t) = L(q, q', t): q -> -q turns the link a
// half turn about the vertical and the drive angle by pi, and a link whose inertia is diagonal in
// its frame looks the same turned by pi about its own axis (docs/basins.md, "Symmetries"). So the
// strobe map commutes with x -> -x: attractors come in mirror pairs (or are their own mirror) and
// the mirror start reaches the mirror attractor, except where rounding decides on the fractal
// boundary between the basins.
TEST_CASE("mirror starts of the flat link reach mirror attractors", "[basins][cli]") {
  const fs::path dir = testing::work_dir("cardan_attractors_cli", "mirror");
  std::ofstream(dir / "flat.toml") << R"([scene]
name = "flat"
[model]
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
x = {key = "initial.phi[0]", values = [-1.5, -0.9, -0.3, 0.3, 0.9, 1.5]}
y = {key = "initial.theta[0]", values = [-1.5, -0.9, -0.3, 0.3, 0.9, 1.5]}
)";
  const Result r = testing::run_in(dir, CARDAN_BINARY, "attractors flat.toml -q --threads 2 --json a.json");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto doc = nlohmann::json::parse(read_file(dir / "a.json"));
  const auto& attractors = doc["attractors"];
  REQUIRE(attractors.size() >= 2);
  // The mirror of each attractor: the one whose point is its point negated.
  std::map<int, int> mirror;
  for (const auto& a : attractors) {
    double best = 1e300;
    for (const auto& b : attractors) {
      double d = 0;
      for (auto it = a["point"].begin(); it != a["point"].end(); ++it)
        d = std::max(d, std::abs(it.value().get<double>() + b["point"][it.key()].get<double>()));
      if (d < best) best = d, mirror[a["id"].get<int>()] = b["id"].get<int>();
    }
    INFO("attractor " << a["id"] << " (" << a["kind"] << ")");
    CHECK(best < 1e-6);
  }
  const auto& labels = doc["grid"]["labels"];
  const std::size_t n = 6;
  std::size_t broken = 0;
  for (std::size_t iy = 0; iy < n; ++iy)
    for (std::size_t ix = 0; ix < n; ++ix)
      broken += mirror.at(labels[iy * n + ix].get<int>()) != labels[(n - 1 - iy) * n + (n - 1 - ix)].get<int>();
  // scenes/basins.toml's 32 x 32 grid: 28 of 1024 cells (3%) break the symmetry, all on the boundary.
  CHECK(broken <= 4);
}

// --shard I/N settles part of the plane into a shard file; --merge identifies every shard's cells
// in cell order, so the merged JSON is the one-machine JSON, byte for byte, whatever the threads
// and lane widths of the shards. Parts that do not make up one run are refused, naming the file.
TEST_CASE("cardan attractors --shard and --merge give the bytes of one run", "[basins][cli]") {
  const std::string plane = "gov.toml -q --periods 1500 ";
  REQUIRE(run_cardan("attractors " + plane + "--threads 2 --json one.json").status == 0);
  REQUIRE(run_cardan("attractors " + plane + "--threads 1 --shard 1/3 --json p1.json").status == 0);
  REQUIRE(testing::run_in(folder(), "/usr/bin/env", "CARDAN_LANES=2 '" + std::string(CARDAN_BINARY) + "' attractors " + plane +
                                                        "--threads 2 --shard 2/3 --json p2.json").status == 0);
  REQUIRE(run_cardan("attractors " + plane + "--shard 3/3 --json p3.json").status == 0);
  const Result merged = run_cardan("attractors " + plane + "--merge p3.json p1.json p2.json --json merged.json");
  INFO(merged.err);
  REQUIRE(merged.status == 0);
  const std::string one = read_file(folder() / "one.json");
  CHECK(one == read_file(folder() / "merged.json"));
  // Each shard holds its own cells only: 16 cells in 3 shards of 6, 5 and 5.
  CHECK(nlohmann::json::parse(read_file(folder() / "p1.json"))["settled"].size() == 6);
  CHECK(nlohmann::json::parse(read_file(folder() / "p2.json"))["settled"].size() == 5);

  struct Refusal {
    std::string args, says;
  };
  const Refusal refusals[] = {
      {"--merge p1.json p3.json", "shards missing: 2/3"},
      {"--merge p1.json p2.json p3.json p1.json", "p1.json: shard 1/3 is given twice"},
      {"--tol 1e-7 --merge p1.json p2.json p3.json", "p1.json: comes from another plane of starts or other settings than this run"},
      {"--tol 1e-7 --merge p1.json p2.json p3.json", "attractors.settings: transient 100, periods 1500, max_period 8, cycles 3, tol 1e-06"},
      {"--set model.omega=2.5 --merge p1.json p2.json p3.json", "model.omega = 2 -> 2.5"},
      {"--merge p1.json one.json", "one.json: not a shard of `cardan attractors --shard`"},
  };
  for (const Refusal& r : refusals) {
    fs::remove(folder() / "refused.json");
    const Result res = run_cardan("attractors " + plane + r.args + " --json refused.json");
    INFO(r.args << "\n" << res.err);
    CHECK(res.status == 1);
    CHECK(res.err.find(r.says) != std::string::npos);
    CHECK_FALSE(fs::exists(folder() / "refused.json"));
  }
  // What does not decide the cells (the scene's description, its outputs) may change between the shards and the merge.
  CHECK(run_cardan("attractors " + plane + "--set 'scene.description=\"edited\"' --merge p1.json p2.json p3.json --json edited.json")
            .status == 0);
  const Result plot = run_cardan("attractors " + plane + "--shard 1/3 --plot b.png --json refused.json");
  CHECK(plot.status == 2);
  CHECK(plot.err.find("--plot with --shard") != std::string::npos);
  CHECK(run_cardan("attractors " + plane + "--shard 17/16 --json refused.json").status == 2);
  CHECK_FALSE(fs::exists(folder() / "refused.json"));
}
