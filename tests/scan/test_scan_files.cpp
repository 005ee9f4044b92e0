// Scan files: written, read back exactly, sharded and merged to the bytes of the whole file, and
// every kind of part that does not belong refused with its file, line and reason, nothing written.
// The cells are made up here (tests/scan/scan_cli_test.sh runs real scans through the command line).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <unistd.h>

#include "output/merge.hpp"
#include "output/scan_csv.hpp"
#include "runs/scan.hpp"
#include "scene/scene.hpp"
#include "run_cardan.hpp"
#include "scan_scene.hpp"

using namespace cardan;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

// A folder of this process, removed at exit.
fs::path work_dir() {
  struct Root {
    fs::path path = fs::temp_directory_path() / ("cardan_scan_files_test_" + std::to_string(::getpid()));
    Root() { fs::create_directories(path); }
    ~Root() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Root root;
  return root.path;
}

SceneSpec scene(const std::vector<std::string>& overrides = {}) {
  return parse_scene(test::scan_scene_text(), "scan_test.toml", overrides);
}

// Made-up cells of a shard: values with all 17 digits, chaotic where the value is above 2.5.
std::vector<runs::ScanCell> cells(const SceneSpec& s, const runs::Shard& shard = {}) {
  std::vector<runs::ScanCell> out;
  for (std::size_t c : runs::scan_shard_cells(*s.scan, shard)) {
    runs::ScanCell cell = runs::scan_cell_at(*s.scan, c);
    cell.value = 2.0 + 1.0 / 3.0 * static_cast<double>(c * c) / 7.0;
    cell.chaotic = cell.value > 2.5;
    cell.time = 251.32741228718345 + static_cast<double>(c);
    cell.evaluations = 100000 + static_cast<std::int64_t>(c) * 977;
    out.push_back(cell);
  }
  return out;
}

fs::path write(const std::string& name, const SceneSpec& s, const runs::Shard& shard = {}) {
  const fs::path p = work_dir() / name;
  std::ofstream out(p);
  output::write_scan_csv(out, output::scan_provenance(s, 2.5, shard), cells(s, shard));
  return p;
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// The message of merging `parts` into a file that must not appear.
std::string refusal(const std::vector<fs::path>& parts) {
  const fs::path out = work_dir() / "refused.csv";
  fs::remove(out);
  try {
    output::merge_parts(out, parts);
  } catch (const std::runtime_error& e) {
    CHECK_FALSE(fs::exists(out));
    return e.what();
  }
  FAIL("merge accepted the parts");
  return "";
}

}  // namespace

TEST_CASE("a scan file reads back every cell exactly, in cell order", "[scan][files]") {
  const SceneSpec s = scene();
  const fs::path p = write("whole.csv", s);
  const std::string text = testing::read_file(p);
  CHECK(text.rfind("ix,iy,x,y,indicator,verdict,time,evaluations\n# cardan: ", 0) == 0);
  CHECK_THAT(text, Contains("\n# scan.x.key: model.link[*].stiffness\n# scan.x.values: 33,34.5,36,37.5\n"));
  CHECK_THAT(text, Contains("\n# scan.threshold: 2.5\n"));
  const output::ScanFile f = output::read_scan_csv(p);
  const auto want = cells(s);
  REQUIRE(f.cells.size() == 12);
  CHECK(f.threshold == 2.5);
  for (std::size_t c = 0; c < 12; ++c) {
    CHECK(f.cells[c].ix == c % 4);
    CHECK(f.cells[c].iy == c / 4);
    CHECK(f.cells[c].x == want[c].x);
    CHECK(f.cells[c].y == want[c].y);
    CHECK(f.cells[c].value == want[c].value);
    CHECK(f.cells[c].chaotic == want[c].chaotic);
    CHECK(f.cells[c].time == want[c].time);
    CHECK(f.cells[c].evaluations == want[c].evaluations);
  }
  // Cell (ix 1, iy 2) is row 1 + 2 * 4 = 9 and holds the scene's values 34.5 and 0.3.
  CHECK(f.cells[9].x == 34.5);
  CHECK(f.cells[9].y == 0.3);
}

TEST_CASE("scan shards merge into the bytes of the whole file, in any order", "[scan][files]") {
  const SceneSpec s = scene();
  const fs::path whole = write("whole.csv", s);
  const fs::path a = write("s1.csv", s, {1, 3}), b = write("s2.csv", s, {2, 3}), c = write("s3.csv", s, {3, 3});
  CHECK_THAT(testing::read_file(b), Contains("\n# shard: 2/3\n"));
  // Shard 2/3 holds the cells 1, 4, 7, 10.
  const output::Part part = [&] {
    std::ifstream in(b);
    return output::read_part(in, b);
  }();
  CHECK(part.units == std::vector<std::size_t>{1, 4, 7, 10});
  const fs::path merged = work_dir() / "merged.csv";
  output::merge_parts(merged, {c, a, b});
  CHECK(testing::read_file(merged) == testing::read_file(whole));
}

TEST_CASE("merge refuses scan parts that do not belong, naming file, line and reason", "[scan][files]") {
  const SceneSpec s = scene();
  const fs::path a = write("s1.csv", s, {1, 2}), b = write("s2.csv", s, {2, 2});
  const std::string text_b = testing::read_file(b);

  SECTION("a missing shard") {
    CHECK_THAT(refusal({a}), Contains("cells missing from the parts: 1 3 5 7 9 11 (run shard 2/2)"));
  }
  SECTION("a row cut short: fewer fields") {
    const fs::path cut = work_dir() / "cut.csv";
    put(cut, text_b.substr(0, text_b.size() - 20));
    CHECK_THAT(refusal({a, cut}), Contains("cut.csv:") && Contains(" fields, the header 8 (a truncated or damaged file)"));
  }
  SECTION("a row cut inside its last field: no newline at the end") {
    const fs::path cut = work_dir() / "cut2.csv";
    put(cut, text_b.substr(0, text_b.size() - 2));
    const std::string lines = std::to_string(std::count(text_b.begin(), text_b.end(), '\n'));
    CHECK_THAT(refusal({a, cut}), Contains("cut2.csv:" + lines + ": the last row does not end its line (a cut file)"));
  }
  SECTION("a verdict that is not a word of the file") {
    std::string t = text_b;
    t.replace(t.find(",regular,"), 9, ",maybe,");
    const fs::path bad = work_dir() / "verdict.csv";
    put(bad, t);
    CHECK_THAT(refusal({a, bad}), Contains("verdict.csv:") && Contains(": field 6 `maybe` is not regular or chaotic"));
  }
  SECTION("a row of a cell the shard does not hold") {
    std::string t = text_b;
    const std::string row = "\n1,0,34.5,";   // cell 1 is shard 2's; make it cell 0, with cell 0's values
    t.replace(t.find(row), row.size(), "\n0,0,33,");
    const fs::path bad = work_dir() / "foreign.csv";
    put(bad, t);
    CHECK_THAT(refusal({a, bad}),
               Contains("foreign.csv:") && Contains("a row of cell 0 (ix 0, iy 0), which the shard does not hold (shard 2/2 of 12 cells)"));
  }
  SECTION("a shard of another scene") {
    const fs::path other = write("other.csv", scene({"model.link[*].stiffness=36"}), {2, 2});
    CHECK_THAT(refusal({a, other}), Contains("merge: " + other.string() + ": comes from another run than " + a.string() +
                                             ": its `fingerprint` is "));
  }
  SECTION("a shard of other axes") {
    const fs::path other = write("axes.csv", scene({"scan.y.values=[0.001, 0.1, 0.4]"}), {2, 2});
    CHECK_THAT(refusal({a, other}), Contains("axes.csv: comes from another run than"));
  }
  SECTION("a sweep file among scan parts") {
    const fs::path sweep = work_dir() / "sweep.csv";
    put(sweep, "index,value,n,t,phi1\n# cardan: x\n# sweep.values: 1,2\n# shard: 2/2\n# shard.values: 1\n1,2,0,0,0\n");
    CHECK_THAT(refusal({a, sweep}), Contains("sweep.csv:1: is a sweep file, " + a.string() + " a scan file"));
  }
  SECTION("a shard claiming far more cells than it has rows for") {
    std::string t = testing::read_file(a);
    const std::string key = "# scan.y.values: 0.001,0.10000000000000001,0.29999999999999999";
    std::string more = key;
    for (int i = 3; i < 100000; ++i) more += "," + std::to_string(i);
    t.replace(t.find(key), key.size(), more);
    const fs::path bad = work_dir() / "claim.csv";
    put(bad, t);
    CHECK_THAT(refusal({bad, b}), Contains("claim.csv: cell 12 (ix 0, iy 3) has 0 rows, the scene asks for 1"));
  }
  SECTION("the same shard twice") {
    CHECK_THAT(refusal({a, a, b}), Contains(a.string() + ": given twice"));
  }
  SECTION("a whole file is not a shard") {
    CHECK_THAT(refusal({write("whole.csv", s), b}), Contains("whole.csv:") && Contains("not a shard: it records no `shard`"));
  }
}

TEST_CASE("a scanmap's scan file must be of the scene's scan, whatever its figures", "[scan][files]") {
  const SceneSpec s = scene();
  const fs::path p = write("whole.csv", s);
  // Another figure, or another scene name, is the same scan.
  const SceneSpec styled = parse_scene(test::scan_scene_text("[[output]]\nname = \"map\"\nkind = \"scanmap\"\nwidth = 300\n"),
                                       "other_name.toml");
  CHECK(output::read_scene_scan(styled, p).cells.size() == 12);
  // Another stiffness is not.
  try {
    output::read_scene_scan(scene({"model.link[1].stiffness=36"}), p);
    FAIL("a scan of another model was accepted");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Contains(p.string() + ": the scan in it is not this scene's [scan]") &&
                             Contains("model.link[1].stiffness = 35.005 -> 36"));
  }
  // A shard, or a cut file, is not a whole scan.
  CHECK_THROWS_WITH(output::read_scan_csv(write("s1.csv", s, {1, 2})), Contains("is shard 1/2 of a run, not the whole file"));
  const std::string text = testing::read_file(p);
  const fs::path cut = work_dir() / "short.csv";
  put(cut, text.substr(0, text.rfind('\n', text.size() - 2) + 1));
  CHECK_THROWS_WITH(output::read_scan_csv(cut), Contains(cut.string() + ": cell 11 (ix 3, iy 2) has 0 rows, the scene asks for 1 (a run that stopped early, or a cut file)"));
}
