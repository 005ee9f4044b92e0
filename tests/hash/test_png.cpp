// PNG writing and reading: round trips, fixed bytes, and every failure giving a clear error that
// names the file, with nothing half-written left behind and nothing huge allocated.
#include <catch2/catch.hpp>

#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <new>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>
#include <zlib.h>

#include "alloc_probe.hpp"
#include "image/png.hpp"

namespace fs = std::filesystem;
using cardan::image::PngError;
using cardan::image::Rgba8;

std::atomic<std::size_t> g_largest_new{0};

// Every plain new/delete form is replaced, so that all of them pair malloc with free.
static void* counted_malloc(std::size_t size) noexcept {
  std::size_t seen = g_largest_new.load();
  while (size > seen && !g_largest_new.compare_exchange_weak(seen, size)) {
  }
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new(std::size_t size) {
  if (void* p = counted_malloc(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace {

// A fresh empty folder under the system temp dir, removed at scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("cardan_png_test_" + std::to_string(::getpid()) + "_" +
                                        std::to_string(counter()++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  static int& counter() {
    static int c = 0;
    return c;
  }
};

Rgba8 pattern(int w, int h, bool opaque, std::uint32_t seed = 1) {
  Rgba8 im{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
  std::uint32_t s = seed;
  for (std::size_t i = 0; i < im.pixels.size(); ++i) {
    s = s * 1664525u + 1013904223u;
    im.pixels[i] = (opaque && i % 4 == 3) ? 255 : std::uint8_t(s >> 24);
  }
  return im;
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f.write(bytes.data(), std::streamsize(bytes.size()));
}

// The chunk types of a PNG file, in order.
std::vector<std::string> chunk_types(const std::string& png) {
  std::vector<std::string> types;
  for (std::size_t at = 8; at + 8 <= png.size();) {
    std::uint32_t len = std::uint32_t(std::uint8_t(png[at])) << 24 |
                        std::uint32_t(std::uint8_t(png[at + 1])) << 16 |
                        std::uint32_t(std::uint8_t(png[at + 2])) << 8 | std::uint8_t(png[at + 3]);
    types.push_back(png.substr(at + 4, 4));
    at += 12 + len;
  }
  return types;
}

std::string be32(std::uint32_t v) {
  return {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
}

std::string make_chunk(const std::string& type, const std::string& data) {
  std::string body = type + data;
  auto crc = std::uint32_t(crc32(0, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size())));
  return be32(std::uint32_t(data.size())) + body + be32(crc);
}

// A syntactically valid PNG whose IHDR declares width x height RGBA8, with a tiny IDAT.
std::string png_declaring(std::uint32_t width, std::uint32_t height) {
  std::string ihdr = be32(width) + be32(height) + std::string("\x08\x06\x00\x00\x00", 5);
  std::string raw(16, '\0');
  std::vector<Bytef> z(64);
  uLongf zlen = z.size();
  compress(z.data(), &zlen, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()));
  return std::string("\x89PNG\r\n\x1a\n", 8) + make_chunk("IHDR", ihdr) +
         make_chunk("IDAT", std::string(reinterpret_cast<char*>(z.data()), zlen)) +
         make_chunk("IEND", "");
}

bool has_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  }
  return false;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const PngError& e) {
    return e.what();
  }
  return "(no PngError)";
}

}  // namespace

TEST_CASE("write_png then read_png gives the same pixels", "[png]") {
  TempDir dir;
  for (bool opaque : {true, false}) {
    Rgba8 im = pattern(37, 23, opaque);
    fs::path p = dir.path / (opaque ? "opaque.png" : "alpha.png");
    cardan::image::write_png(p, im);
    Rgba8 back = cardan::image::read_png(p);
    CHECK(back.width == 37);
    CHECK(back.height == 23);
    CHECK(back.pixels == im.pixels);
    // Opaque images are stored as RGB: 3 channels -> colour type 2 in IHDR byte 25.
    CHECK(int(std::uint8_t(read_file(p)[25])) == (opaque ? 2 : 6));
  }
  CHECK_FALSE(has_temporaries(dir.path));
}

TEST_CASE("write_png with bottom_up flips rows like rgba8_from_bottom_up", "[png]") {
  TempDir dir;
  Rgba8 im = pattern(5, 4, false);
  cardan::image::write_png(dir.path / "flip.png", im, {.dpi = 0, .compression = 1, .bottom_up = true});
  Rgba8 back = cardan::image::read_png(dir.path / "flip.png");
  Rgba8 flipped = cardan::image::rgba8_from_bottom_up(5, 4, im.pixels.data());
  CHECK(back.pixels == flipped.pixels);
  CHECK(back.pixels != im.pixels);
}

TEST_CASE("write_png output is fixed: same bytes twice, no time or text chunks, pHYs from dpi",
          "[png]") {
  TempDir dir;
  Rgba8 im = pattern(64, 16, true);
  cardan::image::write_png(dir.path / "a.png", im, {.dpi = 300});
  cardan::image::write_png(dir.path / "b.png", im, {.dpi = 300});
  const std::string a = read_file(dir.path / "a.png");
  CHECK(a == read_file(dir.path / "b.png"));
  auto types = chunk_types(a);
  CHECK(types == std::vector<std::string>{"IHDR", "pHYs", "IDAT", "IEND"});
  // 300 dpi = 11811 pixels per metre, unit byte 1.
  std::size_t at = a.find("pHYs");
  REQUIRE(at != std::string::npos);
  CHECK(a.substr(at + 4, 9) == be32(11811) + be32(11811) + std::string("\x01", 1));

  cardan::image::write_png(dir.path / "c.png", im);
  CHECK(chunk_types(read_file(dir.path / "c.png")) ==
        std::vector<std::string>{"IHDR", "IDAT", "IEND"});
}

TEST_CASE("write_png into a folder that cannot exist fails naming the file", "[png]") {
  TempDir dir;
  write_file(dir.path / "plainfile", "x");
  fs::path target = dir.path / "plainfile" / "frame.png";  // parent is a file: ENOTDIR, even as root
  std::string msg = error_of([&] { cardan::image::write_png(target, pattern(4, 4, true)); });
  CHECK_THAT(msg, Catch::Contains(target.string()));
  CHECK_THAT(msg, Catch::Contains("cannot create folder") && Catch::Contains("Not a directory"));
  CHECK_FALSE(fs::exists(target));
  CHECK_FALSE(has_temporaries(dir.path));
}

TEST_CASE("write_png on a full disk fails, removes the temporary and keeps the old file", "[png]") {
  TempDir dir;
  fs::path target = dir.path / "frame.png";
  write_file(target, "previous complete file");
  // The file size limit makes write() fail with EFBIG, as a full disk fails with ENOSPC.
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  REQUIRE(getrlimit(RLIMIT_FSIZE, &old) == 0);
  rlimit small = old;
  small.rlim_cur = 8192;
  REQUIRE(setrlimit(RLIMIT_FSIZE, &small) == 0);
  std::string msg = error_of([&] { cardan::image::write_png(target, pattern(300, 300, false)); });
  REQUIRE(setrlimit(RLIMIT_FSIZE, &old) == 0);
  std::signal(SIGXFSZ, SIG_DFL);
  CHECK_THAT(msg, Catch::Contains(target.string()));
  CHECK_THAT(msg, Catch::Contains("failed: File too large"));
  CHECK(read_file(target) == "previous complete file");
  CHECK_FALSE(has_temporaries(dir.path));
}

TEST_CASE("read_png rejects missing, empty, non-PNG and truncated files with clear messages",
          "[png]") {
  TempDir dir;
  using cardan::image::read_png;
  fs::path missing = dir.path / "missing.png";
  CHECK_THAT(error_of([&] { read_png(missing); }), Catch::Contains(missing.string()) &&
                                                       Catch::Contains("cannot open"));
  CHECK_THAT(error_of([&] { read_png(dir.path); }), Catch::Contains("cannot read") &&
                                                     Catch::Contains("Is a directory"));
  write_file(dir.path / "empty.png", "");
  CHECK_THAT(error_of([&] { read_png(dir.path / "empty.png"); }), Catch::Contains("empty"));
  write_file(dir.path / "text.png", "this is not a picture, just some text\n");
  CHECK_THAT(error_of([&] { read_png(dir.path / "text.png"); }),
             Catch::Contains("text.png") && Catch::Contains("not a PNG"));

  cardan::image::write_png(dir.path / "whole.png", pattern(120, 80, false));
  const std::string whole = read_file(dir.path / "whole.png");
  for (std::size_t keep : {std::size_t(12), std::size_t(40), whole.size() / 2, whole.size() - 13}) {
    write_file(dir.path / "cut.png", whole.substr(0, keep));
    INFO("kept " << keep << " of " << whole.size() << " bytes");
    std::string msg = error_of([&] { read_png(dir.path / "cut.png"); });
    CHECK_THAT(msg, Catch::Contains("cut.png") && Catch::Contains("truncated"));
  }
}

TEST_CASE("read_png refuses absurd dimensions before allocating anything big", "[png]") {
  TempDir dir;
  fs::path p = dir.path / "huge.png";
  write_file(p, png_declaring(100000, 100000));
  g_largest_new = 0;
  std::string msg = error_of([&] { cardan::image::read_png(p); });
  CHECK(g_largest_new.load() < (1u << 20));
  CHECK_THAT(msg, Catch::Contains("huge.png") && Catch::Contains("100000x100000") &&
                      Catch::Contains("limit"));
  // Under the pixel limit (256 Mpixel), but far more than a 100-byte file can decompress to.
  write_file(p, png_declaring(16000, 16000));
  g_largest_new = 0;
  msg = error_of([&] { cardan::image::read_png(p); });
  CHECK(g_largest_new.load() < (1u << 20));
  CHECK_THAT(msg, Catch::Contains("huge.png") && Catch::Contains("16000x16000") &&
                      Catch::Contains("truncated or corrupt"));
  // Beyond libpng's own limits the message still names the file.
  write_file(p, png_declaring(0x7fffffffu, 1));
  CHECK_THAT(error_of([&] { cardan::image::read_png(p); }), Catch::Contains("huge.png"));
  // A caller's own limit applies too.
  cardan::image::write_png(dir.path / "small.png", pattern(40, 40, true));
  CHECK_THAT(error_of([&] { cardan::image::read_png(dir.path / "small.png", 1000); }),
             Catch::Contains("40x40"));
}

TEST_CASE("read_png_gray16 keeps 16-bit samples and refuses colour files", "[png]") {
  const fs::path fixtures = fs::path(CARDAN_SOURCE_DIR) / "tests/hash/fixtures";
  auto g = cardan::image::read_png_gray16(fixtures / "gray16_wide_60x40.png");
  CHECK(g.width == 60);
  CHECK(g.height == 40);
  std::uint16_t top = 0;
  for (auto v : g.pixels) top = std::max(top, v);
  CHECK(top > 255);
  auto rgba = cardan::image::read_png(fixtures / "gray16_wide_60x40.png");
  // RGBA8 keeps the high byte of each sample.
  for (std::size_t i = 0; i < g.pixels.size(); ++i) {
    REQUIRE(rgba.pixels[4 * i] == g.pixels[i] >> 8);
    REQUIRE(rgba.pixels[4 * i + 3] == 255);
  }
  CHECK_THROWS_AS(cardan::image::read_png_gray16(fixtures / "noise_rgb_97x61.png"), PngError);
}
