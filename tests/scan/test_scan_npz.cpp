// Scan archives (.npz) and the streaming merge: an archive decoded here byte by byte (zip
// headers, the .npy header, every record) holds the cells bit for bit; shards of either format
// merge into the bytes of a whole run of either format; damaged or foreign archives, rows out of
// order and a problem met while streaming are refused as a reader of whole parts refuses them.
// The cells are made up (tests/scan/scan_npz_test.sh loads real scans with numpy).
#include <catch2/catch.hpp>

#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <zlib.h>

#include "output/merge.hpp"
#include "output/scan_csv.hpp"
#include "output/scan_npz.hpp"
#include "runs/scan.hpp"
#include "run_cardan.hpp"
#include "scan_scene.hpp"
#include "scene/scene.hpp"
#include "work_dir.hpp"

using namespace cardan;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

const fs::path& dir() {
  static const fs::path d = testing::work_dir("cardan_scan_npz_test", "files");
  return d;
}

SceneSpec scene(const std::vector<std::string>& overrides = {}) {
  return parse_scene(test::scan_scene_text(), "scan_test.toml", overrides);
}

// Made-up cells of a shard: values with all 17 digits, some negative, chaotic above 2.5.
std::vector<runs::ScanCell> cells(const SceneSpec& s, const runs::Shard& shard = {}) {
  std::vector<runs::ScanCell> out;
  for (std::size_t c : runs::scan_shard_cells(*s.scan, shard)) {
    runs::ScanCell cell = runs::scan_cell_at(*s.scan, c);
    cell.value = -1.0 / 7.0 + 0.1 * static_cast<double>(c * c) / 3.0;
    cell.chaotic = cell.value > 2.5;
    cell.time = 251.32741228718345 + static_cast<double>(c);
    cell.evaluations = (std::int64_t{1} << 40) + static_cast<std::int64_t>(c) * 977;
    out.push_back(cell);
  }
  return out;
}

fs::path write(const std::string& name, const SceneSpec& s, const runs::Shard& shard = {}) {
  const fs::path p = dir() / name;
  std::ofstream out(p, std::ios::binary);
  const io::Provenance prov = output::scan_provenance(s, 2.5, shard);
  if (p.extension() == ".npz") output::write_scan_npz(out, prov, cells(s, shard));
  else output::write_scan_csv(out, prov, cells(s, shard));
  return p;
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::uint64_t le(const std::string& s, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int k = 0; k < bytes; ++k) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s.at(at + k))) << (8 * k);
  return v;
}

double le_double(const std::string& s, std::size_t at) { return std::bit_cast<double>(le(s, at, 8)); }

std::string refusal(const fs::path& out, const std::vector<fs::path>& parts) {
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

TEST_CASE("a scan archive is a stored zip whose cells.npy holds every cell bit for bit", "[scan][npz]") {
  const SceneSpec s = scene();
  const fs::path p = write("whole.npz", s);
  const std::string z = testing::read_file(p);
  const auto want = cells(s);
  // The first member, by its local header (APPNOTE 4.3.7): provenance.npy, stored.
  REQUIRE(le(z, 0, 4) == 0x04034b50);
  CHECK(le(z, 8, 2) == 0);
  const std::size_t n0 = le(z, 26, 2), size0 = le(z, 22, 4);
  CHECK(z.substr(30, n0) == "provenance.npy");
  const std::string prov = z.substr(30 + n0, size0);
  CHECK(le(z, 14, 4) == crc32(0, reinterpret_cast<const Bytef*>(prov.data()), static_cast<uInt>(prov.size())));
  CHECK_THAT(prov, Contains("scan.x.key: model.link[*].stiffness\n") && Contains("scan.threshold: 2.5\n"));
  // The second: cells.npy, its .npy header padded to 64 bytes, then 49 bytes a cell.
  const std::size_t h1 = 30 + n0 + size0;
  REQUIRE(le(z, h1, 4) == 0x04034b50);
  const std::size_t n1 = le(z, h1 + 26, 2), size1 = le(z, h1 + 22, 4);
  CHECK(z.substr(h1 + 30, n1) == "cells.npy");
  const std::string npy = z.substr(h1 + 30 + n1, size1);
  CHECK(le(z, h1 + 14, 4) == crc32(0, reinterpret_cast<const Bytef*>(npy.data()), static_cast<uInt>(npy.size())));
  REQUIRE(npy.substr(0, 8) == std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t data = 10 + le(npy, 8, 2);
  CHECK(data % 64 == 0);
  CHECK_THAT(npy.substr(10, data - 10), Contains("'shape': (12,)") && Contains("'fortran_order': False") &&
                                            Contains("('chaotic', '|b1'), ('time', '<f8'), ('evaluations', '<i8')]"));
  REQUIRE(npy.size() == data + 12 * 49);
  for (std::size_t c = 0; c < 12; ++c) {
    const std::size_t r = data + 49 * c;
    CHECK(le(npy, r, 4) == want[c].ix);
    CHECK(le(npy, r + 4, 4) == want[c].iy);
    CHECK(le(npy, r + 8, 8) == std::bit_cast<std::uint64_t>(want[c].x));
    CHECK(le_double(npy, r + 16) == want[c].y);
    CHECK(le(npy, r + 24, 8) == std::bit_cast<std::uint64_t>(want[c].value));
    CHECK(static_cast<bool>(npy[r + 32]) == want[c].chaotic);
    CHECK(le_double(npy, r + 33) == want[c].time);
    CHECK(static_cast<std::int64_t>(le(npy, r + 41, 8)) == want[c].evaluations);
  }
  // The end record counts both members and points at the directory after them.
  const std::size_t end = z.size() - 22;
  CHECK(le(z, end, 4) == 0x06054b50);
  CHECK(le(z, end + 10, 2) == 2);
  CHECK(le(z, end + 16, 4) == h1 + 30 + n1 + size1);
  // Read back as a scanmap reads it: the same cells.
  const output::ScanFile f = output::read_scan_csv(p);
  REQUIRE(f.cells.size() == 12);
  CHECK(f.threshold == 2.5);
  for (std::size_t c = 0; c < 12; ++c) {
    CHECK(f.cells[c].value == want[c].value);
    CHECK(f.cells[c].evaluations == want[c].evaluations);
  }
}

TEST_CASE("shards of either format merge into the bytes of a whole run of either format", "[scan][npz]") {
  const SceneSpec s = scene();
  const fs::path whole_csv = write("whole.csv", s), whole_npz = write("whole.npz", s);
  std::vector<fs::path> csv, npz;
  for (int i = 1; i <= 3; ++i) {
    const std::string stem = std::string(1, 's') + std::to_string(i);
    csv.push_back(write(stem + ".csv", s, {i, 3}));
    npz.push_back(write(stem + ".npz", s, {i, 3}));
  }
  const fs::path a = dir() / "a.npz", b = dir() / "b.npz", c = dir() / "c.csv", d = dir() / "d.csv";
  output::merge_parts(a, {npz[2], npz[0], npz[1]});
  output::merge_parts(b, csv);
  output::merge_parts(c, npz);
  output::merge_parts(d, {csv[0], npz[1], csv[2]});
  CHECK(testing::read_file(a) == testing::read_file(whole_npz));
  CHECK(testing::read_file(b) == testing::read_file(whole_npz));
  CHECK(testing::read_file(c) == testing::read_file(whole_csv));
  CHECK(testing::read_file(d) == testing::read_file(whole_csv));
  // A shard archive records its shard, as the CSV does.
  std::ifstream in(npz[1], std::ios::binary);
  CHECK(output::read_part(in, npz[1]).units == std::vector<std::size_t>{1, 4, 7, 10});
}

TEST_CASE("merge refuses archives that are cut, damaged or of another run", "[scan][npz]") {
  const SceneSpec s = scene();
  const fs::path a = write("r1.npz", s, {1, 2}), b = write("r2.npz", s, {2, 2});
  const std::string text_b = testing::read_file(b);
  const fs::path out = dir() / "refused.npz";

  SECTION("cut short") {
    const fs::path cut = dir() / "cut.npz";
    put(cut, text_b.substr(0, text_b.size() - 30));
    CHECK_THAT(refusal(out, {a, cut}), Contains("merge: " + cut.string() + ": not a whole .npz"));
  }
  SECTION("a flipped bit in a cell") {
    std::string t = text_b;
    t[t.size() - 22 - (46 + 14) - (46 + 9) - 49 * 3 + 30] ^= 0x10;   // cells.npy's third record from the end, its indicator
    const fs::path bad = dir() / "flipped.npz";
    put(bad, t);
    CHECK_THAT(refusal(out, {a, bad}), Contains("flipped.npz: its cells.npy does not match its CRC-32 (a damaged file)"));
  }
  SECTION("a shard of another scene") {
    const fs::path other = write("other.npz", scene({"model.link[*].stiffness=36"}), {2, 2});
    CHECK_THAT(refusal(out, {a, other}), Contains("other.npz: comes from another run than " + a.string() + ": its `fingerprint` is "));
  }
  SECTION("cells the shard does not hold") {
    // Shard 2's cells under shard 1's record.
    const fs::path bad = dir() / "foreign.npz";
    std::ofstream o(bad, std::ios::binary);
    output::write_scan_npz(o, output::scan_provenance(s, 2.5, {1, 2}), cells(s, {2, 2}));
    o.close();
    CHECK_THAT(refusal(out, {bad, b}),
               Contains("foreign.npz: cells.npy record 1: a row of cell 1 (ix 1, iy 0), which the shard does not hold (shard 1/2 of 12 cells)"));
  }
  SECTION("a missing shard, and a whole archive among shards") {
    CHECK_THAT(refusal(out, {a}), Contains("cells missing from the parts: 1 3 5 7 9 11 (run shard 2/2)"));
    CHECK_THAT(refusal(out, {write("whole.npz", s), b}), Contains("whole.npz: not a shard: it records no `shard`"));
  }
  SECTION("a sweep merges to CSV only") {
    const fs::path s1 = dir() / "sw1.csv", s2 = dir() / "sw2.csv";
    put(s1, "index,value,n,t,phi1\n# cardan: x\n# sweep.values: 1,2\n# shard: 1/2\n# shard.values: 0\n0,1,0,0,0\n");
    put(s2, "index,value,n,t,phi1\n# cardan: x\n# sweep.values: 1,2\n# shard: 2/2\n# shard.values: 1\n1,2,0,0,0\n");
    CHECK_THAT(refusal(out, {s1, s2}), Contains("refused.npz: an .npz holds a scan's cells; a sweep merges to CSV"));
  }
}

TEST_CASE("the streaming merge refuses rows out of order and reports problems as whole parts show them", "[scan][files]") {
  const SceneSpec s = scene();
  const fs::path a = write("o1.csv", s, {1, 2}), b = write("o2.csv", s, {2, 2});
  const std::string text_a = testing::read_file(a), text_b = testing::read_file(b);
  const fs::path out = dir() / "refused.csv";

  SECTION("two rows swapped") {
    // Shard 2/2 holds 1, 3, 5, ...: put cell 5's row before cell 3's.
    std::string t = text_b;
    const std::size_t r3 = t.find("\n3,0,"), r5 = t.find("\n1,1,");
    const std::string row3 = t.substr(r3 + 1, t.find('\n', r3 + 1) - r3), row5 = t.substr(r5 + 1, t.find('\n', r5 + 1) - r5);
    t.replace(r5 + 1, row5.size(), row3);
    t.replace(r3 + 1, row3.size(), row5);
    const fs::path bad = dir() / "swapped.csv";
    put(bad, t);
    CHECK_THAT(refusal(out, {a, bad}),
               Contains("swapped.csv:") && Contains(": a row of cell 3 (ix 3, iy 0) after rows of cell 5 (ix 1, iy 1): not in the order cardan writes (cells ascending)"));
  }
  SECTION("a row given twice") {
    std::string t = text_b;
    const std::size_t r3 = t.find("\n3,0,");
    t.insert(r3 + 1, t.substr(r3 + 1, t.find('\n', r3 + 1) - r3));
    const fs::path bad = dir() / "doubled.csv";
    put(bad, t);
    CHECK_THAT(refusal(out, {a, bad}), Contains("doubled.csv: cell 3 (ix 3, iy 0) has 2 rows, the scene asks for 1"));
  }
  SECTION("damage late in the first part and early in the second: the first part's, as whole parts read") {
    std::string ta = text_a, tb = text_b;
    ta.replace(ta.rfind(",regular,"), 9, ",maybe,");     // the last row of part 1
    tb.replace(tb.find(",regular,"), 9, ",perhaps,");    // the first regular row of part 2
    const fs::path late = dir() / "late.csv", early = dir() / "early.csv";
    put(late, ta);
    put(early, tb);
    const std::string m = refusal(out, {late, early});
    CHECK_THAT(m, Contains("late.csv:") && Contains("`maybe` is not regular or chaotic"));
  }
  SECTION("a cut part and a part of other axes: the cut one's, as whole parts read") {
    const fs::path cut = dir() / "short.csv";
    put(cut, text_a.substr(0, text_a.rfind('\n', text_a.size() - 2) + 1));
    const fs::path other = write("axes.csv", scene({"scan.y.values=[0.001, 0.1, 0.4]"}), {2, 2});
    CHECK_THAT(refusal(out, {cut, other}), Contains("short.csv: cell 10 (ix 2, iy 2) has 0 rows, the scene asks for 1"));
  }
}
