// Perceptual hashes: against Python imagehash 4.3.2 + Pillow 9.4 on the fixtures (values in
// tests/hash/fixtures/expected.tsv, written by tests/hash/python/make_hash_fixtures.py), and
// against values worked out by hand from the definitions.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "hash/dct.hpp"
#include "hash/hash_file.hpp"
#include "hash/imagehash.hpp"
#include "hash/pillow.hpp"
#include "io/sha256.hpp"
#include "image/png.hpp"

namespace fs = std::filesystem;
using namespace cardan::hash;

namespace {

const fs::path kFixtures = fs::path(CARDAN_SOURCE_DIR) / "tests/hash/fixtures";

struct Expected {
  std::string file;
  int width = 0, height = 0;
  std::string sha256, a8, d8, p8, a16, d16, p16;
};

std::vector<Expected> load_expected() {
  std::ifstream in(kFixtures / "expected.tsv");
  std::vector<Expected> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Expected e;
    s >> e.file >> e.width >> e.height >> e.sha256 >> e.a8 >> e.d8 >> e.p8 >> e.a16 >> e.d16 >> e.p16;
    rows.push_back(e);
  }
  return rows;
}

Gray8 gray(int w, int h, std::vector<std::uint8_t> px) { return Gray8{w, h, std::move(px)}; }

BitHash bits_from_string(const std::string& s, int size) {
  BitHash h{size, {}};
  for (char c : s) h.bits.push_back(c == '1');
  return h;
}

}  // namespace

TEST_CASE("every fixture hashes exactly as Python imagehash 4.3.2 on Pillow 9.4", "[imagehash]") {
  const auto rows = load_expected();
  REQUIRE(rows.size() >= 30);
  int mismatches = 0;
  for (const Expected& e : rows) {
    INFO(e.file);
    FileHashes h8 = hash_png_file(kFixtures / e.file, 8);
    FileHashes h16 = hash_png_file(kFixtures / e.file, 16);
    CHECK(h8.width == e.width);
    CHECK(h8.height == e.height);
    CHECK(h8.sha256 == e.sha256);
    CHECK(h8.ahash == e.a8);
    CHECK(h8.dhash == e.d8);
    CHECK(h8.phash == e.p8);
    CHECK(h16.ahash == e.a16);
    CHECK(h16.dhash == e.d16);
    CHECK(h16.phash == e.p16);
    mismatches += (h8.ahash != e.a8) + (h8.dhash != e.d8) + (h8.phash != e.p8) +
                  (h16.ahash != e.a16) + (h16.dhash != e.d16) + (h16.phash != e.p16);
  }
  CHECK(mismatches == 0);
}

TEST_CASE("hashes of an image in memory equal those of the PNG written from it", "[imagehash]") {
  const fs::path p = fs::temp_directory_path() / ("cardan_hash_mem_" + std::to_string(::getpid()) + ".png");
  for (bool opaque : {true, false}) {
    cardan::image::Rgba8 im{83, 41, std::vector<std::uint8_t>(83u * 41u * 4u)};
    std::uint32_t s = 7;
    for (std::size_t i = 0; i < im.pixels.size(); ++i) {
      s = s * 1664525u + 1013904223u;
      im.pixels[i] = (opaque && i % 4 == 3) ? 255 : std::uint8_t(s >> 24);
    }
    cardan::image::write_png(p, im);
    for (int size : {8, 16}) {
      FileHashes a = hash_rgba8(im, size), b = hash_png_file(p, size);
      CHECK(a.sha256 == b.sha256);
      CHECK(a.ahash == b.ahash);
      CHECK(a.dhash == b.dhash);
      CHECK(a.phash == b.phash);
    }
  }
  fs::remove(p);
}

TEST_CASE("Pillow's fixed-point luma of pure colours", "[pillow]") {
  // (19595 R + 38470 G + 7471 B + 0x8000) >> 16, worked out by hand:
  // red 255*19595 = 4996725 -> 76; green 255*38470 = 9809850 -> 150; blue 255*7471 = 1905105 -> 29.
  cardan::image::Rgba8 im{5, 1, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 0, 255, 255, 255, 7,
                                 10, 10, 10, 255}};
  Gray8 l = luma_from_rgba8(im);
  CHECK(l.pixels == std::vector<std::uint8_t>{76, 150, 29, 255, 10});
  // Grey (R = G = B) is unchanged, because the weights sum to 65536.
  cardan::image::Rgba8 greys{256, 1, {}};
  for (int v = 0; v < 256; ++v) greys.pixels.insert(greys.pixels.end(), {std::uint8_t(v), std::uint8_t(v), std::uint8_t(v), 255});
  Gray8 g = luma_from_rgba8(greys);
  for (int v = 0; v < 256; ++v) REQUIRE(g.pixels[v] == v);
}

TEST_CASE("Lanczos resize: same size is a copy, constant stays constant", "[pillow]") {
  std::vector<std::uint8_t> px(7 * 3);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = std::uint8_t(i * 37);
  Gray8 in = gray(7, 3, px);
  CHECK(resize_lanczos(in, 7, 3).pixels == px);
  for (int v : {0, 1, 128, 254, 255}) {
    Gray8 c = gray(1000, 3, std::vector<std::uint8_t>(3000, std::uint8_t(v)));
    for (auto [w, h] : {std::pair{8, 8}, {9, 8}, {32, 32}, {1, 1}, {2000, 7}}) {
      Gray8 r = resize_lanczos(c, w, h);
      REQUIRE(r.width == w);
      REQUIRE(r.height == h);
      for (auto p : r.pixels) REQUIRE(int(p) == v);
    }
  }
}

// Pillow's own golden data (Tests/test_image_resample.py, TestImagingCoreResampleAccuracy):
// two dark and two bright squares, resized with LANCZOS; the expected values are given for the
// top-left quarter, the other quarters follow by symmetry (mirrored, and 255 - v).
namespace {

Gray8 pillow_case(int size, int color) {
  Gray8 g{size, size, std::vector<std::uint8_t>(std::size_t(size) * size)};
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      bool bright = (x < size / 2) == (y < size / 2);
      g.pixels[std::size_t(y) * size + x] = std::uint8_t(bright ? color : 255 - color);
    }
  return g;
}

Gray8 pillow_sample(const std::string& hex, int size) {
  std::string data;
  for (char c : hex)
    if (c != ' ') data += c;
  Gray8 g{size, size, std::vector<std::uint8_t>(std::size_t(size) * size)};
  const int w = size / 2, h = size / 2;
  auto at = [&](int x, int y) -> std::uint8_t& { return g.pixels[std::size_t(y) * size + x]; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto v = std::uint8_t(std::stoi(data.substr(std::size_t(y * w + x) * 2, 2), nullptr, 16));
      at(x, y) = v;
      at(size - x - 1, size - y - 1) = v;
      at(x, size - y - 1) = std::uint8_t(255 - v);
      at(size - x - 1, y) = std::uint8_t(255 - v);
    }
  return g;
}

}  // namespace

TEST_CASE("Lanczos resize reproduces Pillow's published test data", "[pillow]") {
  SECTION("reduce 16x16 -> 8x8") {
    Gray8 out = resize_lanczos(pillow_case(16, 0xe1), 8, 8);
    CHECK(out.pixels == pillow_sample("e1 e0 e4 d7 e0 df e3 d6 e4 e3 e7 da d7 d6 d9 ce", 8).pixels);
  }
  SECTION("enlarge 6x6 -> 12x12") {
    Gray8 out = resize_lanczos(pillow_case(6, 0xe1), 12, 12);
    CHECK(out.pixels == pillow_sample("e1 e0 db ed f5 b8 e0 df da ec f3 b7 db db d6 e7 ee b5 "
                                      "ed ec e6 fb ff bf f5 f4 ee ff ff c4 b8 b7 b4 bf c4 a0",
                                      12)
                            .pixels);
  }
  SECTION("CoreResampleConsistencyTest: 512x9 constant -> 9x512 stays constant") {
    Gray8 out = resize_lanczos(gray(512, 9, std::vector<std::uint8_t>(512 * 9, 12)), 9, 512);
    for (auto p : out.pixels) REQUIRE(p == 12);
  }
}

TEST_CASE("hashes worked out by hand", "[imagehash]") {
  SECTION("average_hash of an 8x8 image with a tie at the mean") {
    // Rows 0-1 are 255, rows 2-5 are 128, rows 6-7 are 1: mean (16*255 + 32*128 + 16*1) / 64 = 128
    // exactly, so only the 255 rows are above it. An 8x8 input is not resampled.
    std::vector<std::uint8_t> px;
    for (int y = 0; y < 8; ++y) px.insert(px.end(), 8, std::uint8_t(y < 2 ? 255 : y < 6 ? 128 : 1));
    CHECK(to_hex(average_hash(gray(8, 8, px))) == "ffff000000000000");
  }
  SECTION("average_hash of a half-dark, half-bright image") {
    // Columns 0-3 of the 8x8 reduction lie mostly over the dark half, 4-7 over the bright half.
    std::vector<std::uint8_t> px;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) px.push_back(x < 32 ? 0 : 255);
    CHECK(to_hex(average_hash(gray(64, 64, px))) == "0f0f0f0f0f0f0f0f");
  }
  SECTION("dhash of columns that only increase, or only decrease") {
    // A 9x8 input is not resampled by dhash's 9x8 resize.
    std::vector<std::uint8_t> up, down;
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 9; ++x) {
        up.push_back(std::uint8_t(10 + 25 * x + y));
        down.push_back(std::uint8_t(250 - 25 * x - y));
      }
    CHECK(to_hex(dhash(gray(9, 8, up))) == "ffffffffffffffff");
    CHECK(to_hex(dhash(gray(9, 8, down))) == "0000000000000000");
  }
  SECTION("a constant image has no bit set in average_hash or dhash") {
    Gray8 c = gray(50, 40, std::vector<std::uint8_t>(2000, 99));
    CHECK(to_hex(average_hash(c)) == "0000000000000000");
    CHECK(to_hex(dhash(c, 16)) == std::string(64, '0'));
  }
}

TEST_CASE("hex string follows imagehash's bit order and padding", "[imagehash]") {
  std::string first(64, '0'), last(64, '0');
  first[0] = '1';
  last[63] = '1';
  CHECK(to_hex(bits_from_string(first, 8)) == "8000000000000000");
  CHECK(to_hex(bits_from_string(last, 8)) == "0000000000000001");
  CHECK(to_hex(bits_from_string("1011" "0000" "1111" "0001", 4)) == "b0f1");
  // 9 bits: int('100000001', 2) = 0x101, zero-padded to 3 digits.
  CHECK(to_hex(bits_from_string("100000001", 3)) == "101");
}

TEST_CASE("Hamming distance between hex hashes", "[imagehash]") {
  CHECK(hamming_distance("ff00", "0f0f") == 8);
  CHECK(hamming_distance("8000000000000000", "8000000000000000") == 0);
  CHECK(hamming_distance("ffffffffffffffff", "0000000000000000") == 64);
  CHECK(hamming_distance("ABCD", "abcd") == 0);
  CHECK_THROWS_AS(hamming_distance("ff", "fff"), std::invalid_argument);
  CHECK_THROWS_AS(hamming_distance("fg", "ff"), std::invalid_argument);
}

TEST_CASE("DCT-II agrees with its definition", "[dct]") {
  for (std::size_t n : {4u, 8u, 32u, 64u}) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = std::fmod(37.0 * i * i + 11.0 * i, 256.0);
    std::vector<double> y = x;
    Dct2 plan(n);
    plan(y.data());
    for (std::size_t k = 0; k < n; ++k) {
      double ref = 0;
      for (std::size_t i = 0; i < n; ++i) ref += 2 * x[i] * std::cos(M_PI * k * (2 * i + 1) / (2.0 * n));
      INFO("n " << n << " k " << k);
      CHECK(y[k] == Approx(ref).margin(1e-9 * n * 256));
    }
  }
  CHECK_THROWS_AS(Dct2(12), std::invalid_argument);
}

TEST_CASE("a truncated or non-PNG file fails naming the file", "[imagehash]") {
  const fs::path missing = kFixtures / "no_such_file.png";
  try {
    hash_png_file(missing);
    FAIL("no error");
  } catch (const cardan::image::PngError& e) {
    CHECK_THAT(e.what(), Catch::Contains("no_such_file.png"));
  }
  CHECK_THROWS_AS(hash_png_file(kFixtures / "expected.tsv"), cardan::image::PngError);
}

// Not run by default: prints how long hashing a 1920x1080 frame takes.
TEST_CASE("speed of hashing a 1920x1080 PNG", "[.][speed]") {
  const fs::path p = fs::temp_directory_path() / "cardan_speed_1920x1080.png";
  cardan::image::Rgba8 im{1920, 1080, std::vector<std::uint8_t>(1920u * 1080u * 4u)};
  for (int y = 0; y < 1080; ++y)
    for (int x = 0; x < 1920; ++x) {
      std::uint8_t* q = &im.pixels[(std::size_t(y) * 1920 + x) * 4];
      q[0] = std::uint8_t(x / 8);
      q[1] = std::uint8_t(y / 5);
      q[2] = std::uint8_t((x * y) >> 9);
      q[3] = 255;
    }
  cardan::image::write_png(p, im);
  for (int bits : {8, 16}) {
    auto t0 = std::chrono::steady_clock::now();
    FileHashes h = hash_png_file(p, bits);
    auto t1 = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    WARN("hash_size " << bits << ": " << ms << " ms " << h.phash);
  }
  fs::remove(p);
}
