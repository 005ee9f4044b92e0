// `cardan lyapunov` end to end: the JSON it writes (read back with nlohmann), its provenance,
// the SVG plot's record, and the exit status and message of bad input (nothing written then).
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "chaos/lyapunov.hpp"
#include "run_cardan.hpp"
#include "scenes.hpp"

using namespace cardan;
namespace fs = std::filesystem;

namespace {

using Result = testing::RunResult;
using testing::read_file;

// A folder of its own for this process, with the one-link scene in it; removed at exit.
struct Folder {
  fs::path path = fs::temp_directory_path() / ("cardan_lyapunov_cli_" + std::to_string(::getpid()));
  Folder() {
    fs::remove_all(path);
    fs::create_directories(path);
    std::ofstream(path / "single.toml") << "[scene]\nname = \"single\"\n" << test::paper_single();
  }
  ~Folder() { fs::remove_all(path); }
};

const fs::path& folder() {
  static const Folder f;
  return f.path;
}

// Runs cardan with `args` (shell words) in the folder; its status and standard error.
Result run_cardan(const std::string& args) { return testing::run_in(folder(), CARDAN_BINARY, args); }

}  // namespace

TEST_CASE("cardan lyapunov writes the exponents, the running values and the provenance as JSON", "[chaos][cli]") {
  const Result r = run_cardan("lyapunov single.toml --exponents 4 --periods 20 --transient 5 --json out/l.json -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  const nlohmann::json j = nlohmann::json::parse(read_file(folder() / "out/l.json"));
  for (const char* key : {"exponents", "largest", "largest_two_trajectory", "time", "periods", "unit", "running", "megno", "provenance"})
    CHECK(j.contains(key));
  CHECK(j.size() == 9);
  REQUIRE(j["exponents"].size() == 4);
  CHECK(j["largest"] == j["exponents"][0]);
  CHECK(j["unit"] == "1/s");
  CHECK(j["periods"] == 20);
  CHECK(j["time"].get<double>() == Approx(20 * 2 * std::numbers::pi / 0.5).epsilon(1e-14));
  REQUIRE(j["running"].size() == 20);
  for (const auto& row : j["running"]) CHECK(row.size() == 5);
  CHECK(j["running"][19][0].get<double>() == Approx(25 * 4 * std::numbers::pi).epsilon(1e-14));   // t from 0, after the transient
  for (int i = 0; i < 4; ++i) CHECK(j["running"][19][i + 1] == j["exponents"][i]);
  CHECK(j["largest_two_trajectory"].is_number());
  CHECK(j["megno"].is_number());
  // The same numbers as the library gives for the same scene.
  const SceneSpec scene = test::scene_of(test::paper_single());
  const Model model = Model::compile(scene.model);
  const chaos::Spectrum s = chaos::lyapunov_spectrum(model, scene.integrator, initial_state(model, scene.initial), 4, 20, 5);
  for (int i = 0; i < 4; ++i) CHECK(j["exponents"][i].get<double>() == s.exponents[static_cast<std::size_t>(i)]);
  const auto& p = j["provenance"];
  CHECK(p["scene"] == "single.toml");
  CHECK(p["fingerprint"].get<std::string>().size() == 64);
  CHECK(p["command"] == "lyapunov");
  CHECK(p["exponents"] == "4");
  CHECK(p["transient"] == "5");
  // Written under a temporary name and renamed: nothing else is left in the folder.
  CHECK(std::distance(fs::directory_iterator(folder() / "out"), fs::directory_iterator{}) == 1);
}

#if CARDAN_WITH_GL
TEST_CASE("cardan lyapunov --plot draws the running exponents with the run's record", "[chaos][cli]") {
  const Result r = run_cardan("lyapunov single.toml --periods 10 --json out/p.json --plot out/p.svg -q");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string svg = read_file(folder() / "out/p.svg");
  CHECK(svg.find("<svg") != std::string::npos);
  CHECK(svg.find("command: lyapunov") != std::string::npos);
  CHECK(svg.find("single/lyapunov") != std::string::npos);
}
#endif

TEST_CASE("cardan lyapunov refuses bad input, naming the option or the file", "[chaos][cli]") {
  struct Case {
    std::string args;
    int status;
    std::vector<std::string> says;
  };
  std::ofstream(folder() / "bad.toml") << test::paper_single() << "[simulation]\nt_ends = 3\n";
  for (const Case& c : {Case{"--exponents 0", 2, {"--exponents 0", "1 .. 4"}},
                        Case{"--exponents 5", 2, {"--exponents 5", "1 .. 4"}},
                        Case{"--periods 0", 2, {"--periods 0", "at least 1"}},
                        Case{"--transient -1", 2, {"--transient -1"}},
                        Case{"--plot out/x.txt", 2, {"--plot", ".png"}},
                        Case{"--set model.link[0].stifness=3", 1, {"stifness", "did you mean `stiffness`"}},
                        Case{"--set model.omega=0.0", 1, {"single.toml", "model.omega is 0"}}}) {
    const Result r = run_cardan("lyapunov single.toml --json out/bad.json " + c.args);
    INFO(c.args << ": " << r.err);
    CHECK(r.status == c.status);
    for (const auto& s : c.says) CHECK(r.err.find(s) != std::string::npos);
    CHECK_FALSE(fs::exists(folder() / "out/bad.json"));
  }
  const Result unknown = run_cardan("lyapunov bad.toml --json out/bad.json");
  INFO(unknown.err);
  CHECK(unknown.status == 1);
  CHECK(unknown.err.find("bad.toml:") != std::string::npos);
  CHECK(unknown.err.find("t_ends") != std::string::npos);
  const Result missing = run_cardan("lyapunov none.toml");
  CHECK(missing.status == 2);
  CHECK(missing.err.find("none.toml") != std::string::npos);
}
