// Hash libraries: the TOML round trip, errors naming line and key, the pass / near / fail rules
// on hand-made hashes, the render stack parsed from GL strings, and the difference image.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "hash/library.hpp"

using namespace cardan::hash;

namespace {

const std::string kShaA(64, 'a'), kShaB(64, 'b'), kShaC(64, 'c');
const std::string kZero(64, '0');

// kZero with the lowest `n` bits set (n <= 64 * 4 and n % 4 == 0 for simplicity: whole 'f' digits).
std::string with_low_bits(int n) {
  std::string s = kZero;
  for (int i = 0; i < n / 4; ++i) s[63 - i] = 'f';
  return s;
}

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::temp_directory_path() / "cardan_test_library";
  std::filesystem::create_directories(dir);
  auto p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

}  // namespace

TEST_CASE("library: save and load keep every baseline, sorted, with the same bytes") {
  Library lib;
  lib.stack = parse_render_stack("llvmpipe (LLVM 15.0.6, 256 bits)", "4.5 (Core Profile) Mesa 22.3.6", "");
  add_baseline(lib, {"b/frame_000001.png", kShaB, with_low_bits(4)}, "s1");
  add_baseline(lib, {"a/fig.png", kShaA, kZero}, "s1");
  add_baseline(lib, {"a/fig.png", kShaA, kZero}, "s2");       // same sha256: not added again
  add_baseline(lib, {"a/fig.png", kShaC, with_low_bits(8)}, "s2 \"quoted\"");
  REQUIRE(lib.entries.size() == 2);
  CHECK(lib.entries[0].file == "a/fig.png");
  REQUIRE(lib.entries[0].accepted.size() == 2);

  const std::string text = library_text(lib);
  CHECK(text.find("[[output]]\nfile = \"a/fig.png\"\naccepted = [\n  { sha256 = \"" + kShaA) != std::string::npos);
  CHECK(text.find("mesa = \"22.3.6\"\nllvm = \"15.0.6\"\n") != std::string::npos);

  auto path = std::filesystem::temp_directory_path() / "cardan_test_library" / "roundtrip.toml";
  std::filesystem::remove(path);
  save_library(path, lib);
  const Library back = load_library(path);
  CHECK(library_text(back) == text);
  REQUIRE(back.find("a/fig.png") != nullptr);
  CHECK(back.find("a/fig.png")->accepted[1].stack == "s2 \"quoted\"");
  CHECK(back.find("c.png") == nullptr);
  for (const auto& e : std::filesystem::directory_iterator(path.parent_path()))
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("library: the GL backend is in the stack when known, and left out otherwise") {
  Library lib;
  lib.stack = parse_render_stack("llvmpipe (LLVM 15.0.6, 256 bits)", "4.5 (Core Profile) Mesa 22.3.6", "");
  CHECK(lib.stack.backend.empty());
  const std::string without = library_text(lib);
  CHECK(without.find("backend") == std::string::npos);
  CHECK(lib.stack.label() == "Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits), " + lib.stack.cpu);

  lib.stack.backend = "egl-surfaceless";
  const std::string with = library_text(lib);
  CHECK(with.find("\nbackend = \"egl-surfaceless\"\n") != std::string::npos);
  CHECK(lib.stack.label() == "Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits), " + lib.stack.cpu + ", egl-surfaceless");
  const Library back = load_library(temp_file("backend.toml", with));
  CHECK(back.stack.backend == "egl-surfaceless");
  CHECK(library_text(back) == with);
  CHECK(load_library(temp_file("no_backend.toml", without)).stack.backend.empty());
}

TEST_CASE("library: bad content is an error naming the file, line and key") {
  const auto check_error = [](const std::string& text, const std::string& expected) {
    auto p = temp_file("bad.toml", text);
    try {
      load_library(p);
      FAIL("no error for: " << text);
    } catch (const std::runtime_error& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(expected) != std::string::npos);
    }
  };
  check_error("[[output]]\nfile = \"x.png\"\naccepted = [ { sha256 = \"12\", phash = \"" + kZero + "\" } ]\n",
              "bad.toml:3:25: output[0].accepted[0].sha256: must be 64 lower-case hex digits");
  check_error("[[output]]\naccepted = []\n", "bad.toml:1:1: output[0].file: missing");
  check_error("[[output]]\nfile = \"x.png\"\naccepted = []\n", "output[0].accepted: lists no baseline");
  check_error("colour = 1\n", "bad.toml:1:1: colour: unknown key");
  check_error("[[output]]\nfile = \"x.png\"\naccepted = [ { sha256 = \"" + kShaA + "\", phash = \"" + kZero +
                  "\" } ]\n[[output]]\nfile = \"x.png\"\naccepted = [ { sha256 = \"" + kShaA + "\", phash = \"" +
                  kZero + "\" } ]\n",
              "bad.toml:5:8: output[1].file: \"x.png\" is listed twice");
  check_error("[[output]\n", "bad.toml:1:10: ");
  CHECK_THROWS_WITH(load_library("/nonexistent/lib.toml"), Catch::Contains("/nonexistent/lib.toml") && Catch::Contains("cannot read"));
}

TEST_CASE("library: sha256 passes, a close phash is near, a far one fails") {
  Library lib;
  add_baseline(lib, {"f.png", kShaA, kZero}, "one");
  add_baseline(lib, {"f.png", kShaB, with_low_bits(16)}, "two");
  // Listed sha256 (the alternate): pass, whatever the phash.
  Comparison c = compare_hash(lib.find("f.png"), {"f.png", kShaB, with_low_bits(64)}, 2);
  CHECK(c.verdict == Verdict::pass);
  CHECK(c.closest == 1);
  // 2 bits from the first baseline's phash: "0...03" has bits 0 and 1 set.
  std::string two_bits = kZero;
  two_bits[63] = '3';
  c = compare_hash(lib.find("f.png"), {"f.png", kShaC, two_bits}, 2);
  CHECK(c.verdict == Verdict::near);
  CHECK(c.distance == 2);
  CHECK(c.closest == 0);
  CHECK(compare_hash(lib.find("f.png"), {"f.png", kShaC, two_bits}, 1).verdict == Verdict::fail);
  // 12 bits set: 12 from the first, 4 from the second baseline.
  c = compare_hash(lib.find("f.png"), {"f.png", kShaC, with_low_bits(12)}, 2);
  CHECK(c.verdict == Verdict::fail);
  CHECK(c.distance == 4);
  CHECK(c.closest == 1);
  CHECK(compare_hash(lib.find("f.png"), {"f.png", kShaC, with_low_bits(12)}, 4).verdict == Verdict::near);

  const auto all = compare_library(lib, {{"g.png", kShaA, kZero}}, 2);
  REQUIRE(all.size() == 2);
  CHECK(all[0].verdict == Verdict::unlisted);
  CHECK(all[1].file == "f.png");
  CHECK(all[1].verdict == Verdict::missing);
}

TEST_CASE("library: the render stack from GL strings and /proc/cpuinfo text") {
  const std::string cpuinfo =
      "processor\t: 0\nvendor_id\t: GenuineIntel\nmodel name\t: Intel(R) Xeon(R) CPU @ 2.20GHz\n"
      "flags\t\t: fpu sse2 ssse3 sse4_1 sse4_2 avx avx2 fma\nbogomips\t: 4400.00\n";
  RenderStack s = parse_render_stack("llvmpipe (LLVM 15.0.6, 256 bits)", "4.5 (Core Profile) Mesa 22.3.6", cpuinfo);
  CHECK(s.mesa == "22.3.6");
  CHECK(s.llvm == "15.0.6");
  CHECK(s.renderer == "llvmpipe (LLVM 15.0.6, 256 bits)");
  CHECK(s.cpu.find("avx2 (Intel(R) Xeon(R) CPU @ 2.20GHz)") != std::string::npos);
  CHECK(s.label() == "Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits), " + s.cpu);
  // avx512f wins over avx2; a non-Mesa driver has no versions.
  s = parse_render_stack("NVIDIA GeForce", "4.6.0 NVIDIA 535.1", "model name : X\nflags : sse2 avx2 avx512f\n");
  CHECK(s.mesa.empty());
  CHECK(s.llvm.empty());
  CHECK(s.cpu.find("avx512 (X)") != std::string::npos);
}

TEST_CASE("library: the side-by-side difference image") {
  cardan::image::Rgba8 fresh{2, 1, {10, 20, 30, 255, 200, 200, 200, 255}};
  cardan::image::Rgba8 base{2, 1, {10, 20, 30, 255, 190, 200, 200, 255}};
  const auto img = side_by_side(fresh, &base);
  REQUIRE(img.width == 3 * 2 + 2 * 4);
  REQUIRE(img.height == 1);
  const auto px = [&](int x) { return std::vector<int>(img.pixels.begin() + 4 * x, img.pixels.begin() + 4 * x + 4); };
  CHECK(px(0) == std::vector<int>{10, 20, 30, 255});     // new
  CHECK(px(2) == std::vector<int>{128, 128, 128, 255});  // gap
  CHECK(px(7) == std::vector<int>{190, 200, 200, 255});  // baseline, second pixel
  // Equal pixel: luma (10*19595 + 20*38470 + 30*7471 + 32768) >> 16 = 18, a quarter = 4.
  CHECK(px(12) == std::vector<int>{4, 4, 4, 255});
  // Differing by 10: red 96 + 80.
  CHECK(px(13) == std::vector<int>{176, 0, 0, 255});
  // Different sizes: the uncovered part is magenta; no baseline: the image itself.
  cardan::image::Rgba8 wide{3, 1, {0, 0, 0, 255, 0, 0, 0, 255, 0, 0, 0, 255}};
  const auto img2 = side_by_side(wide, &base);
  CHECK(img2.width == 3 * 3 + 8);
  CHECK(std::vector<int>(img2.pixels.begin() + 4 * 16, img2.pixels.begin() + 4 * 17) ==
        std::vector<int>{255, 0, 255, 255});
  CHECK(side_by_side(fresh, nullptr).pixels == fresh.pixels);
}
