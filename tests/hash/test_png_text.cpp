// read_png_text: the text of a file Pillow wrote (tEXt, zTXt, iTXt), and hostile or broken files
// refused with a message naming the file, without allocating beyond the limit.
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>
#include <zlib.h>

#include "alloc_probe.hpp"
#include "image/png.hpp"

namespace fs = std::filesystem;
using cardan::image::PngError;
using cardan::image::PngText;
using cardan::image::read_png_text;

namespace {

fs::path scratch_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cardan_png_text_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string be32(std::uint32_t v) { return {char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; }

// One chunk with its CRC computed by zlib (independently of the library under test).
std::string chunk(const std::string& type, const std::string& data) {
  const std::string body = type + data;
  const auto crc = std::uint32_t(crc32(0, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size())));
  return be32(std::uint32_t(data.size())) + body + be32(crc);
}

std::string zlib(const std::string& s) {
  std::vector<Bytef> z(compressBound(uLong(s.size())));
  uLongf size = z.size();
  compress2(z.data(), &size, reinterpret_cast<const Bytef*>(s.data()), uLong(s.size()), 9);
  return {reinterpret_cast<char*>(z.data()), size};
}

// A valid 1x1 grey PNG with `before` chunks ahead of IDAT and `after` chunks after it.
std::string png_with(const std::string& before, const std::string& after = "") {
  const std::string ihdr = be32(1) + be32(1) + std::string("\x08\x00\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + before +
         chunk("IDAT", zlib(std::string("\0\x80", 2))) + after + chunk("IEND", "");
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const PngError& e) {
    return e.what();
  }
  return "(no PngError)";
}

// The error of read_png_text on these bytes (with this limit), and the largest allocation it made.
std::pair<std::string, std::size_t> text_error(const std::string& bytes,
                                               std::size_t max_bytes = cardan::image::kMaxPngTextBytes) {
  const fs::path p = scratch_file("t.png");
  write_file(p, bytes);
  g_largest_new = 0;
  const std::string msg = error_of([&] { read_png_text(p, max_bytes); });
  return {msg, g_largest_new.load()};
}

PngText read_bytes(const std::string& bytes, std::size_t max_bytes = cardan::image::kMaxPngTextBytes) {
  const fs::path p = scratch_file("ok.png");
  write_file(p, bytes);
  return read_png_text(p, max_bytes);
}

}  // namespace

TEST_CASE("read_png_text reads tEXt, zTXt and iTXt as Pillow wrote them, in order, as UTF-8", "[png]") {
  const fs::path fixture = fs::path(CARDAN_SOURCE_DIR) / "tests/hash/fixtures/text_chunks_rgb_16x8.png";
  std::string zipped;
  for (int i = 0; i < 40; ++i) zipped += "zTXt ";
  std::string description;
  for (int i = 0; i < 10; ++i) description += "compressed iTXt \xc3\xbcn\xc3\xaf" "c\xc3\xb6" "d\xc3\xa9 ";
  const PngText want = {{"Title", "plain tEXt"},
                        {"Comment", zipped + "end"},
                        {"Author", "J\xc3\xbcrgen \xe2\x88\x91 plain iTXt"},
                        {"Description", description},
                        {"Gr\xc3\xb6\xc3\x9f" "e", "Latin-1 tEXt: gro\xc3\x9f"}};
  CHECK(read_png_text(fixture) == want);
  // Files without text, and text after the image data.
  CHECK(read_png_text(fs::path(CARDAN_SOURCE_DIR) / "tests/hash/fixtures/noise_rgb_97x61.png").empty());
  CHECK(read_bytes(png_with("", chunk("tEXt", std::string("After\0idat", 10)))) ==
        PngText{{"After", "idat"}});
}

TEST_CASE("read_png_text stops a zTXt or iTXt bomb at the limit without allocating past it", "[png]") {
  const std::string bomb = zlib(std::string(16u << 20, 'a'));  // 16 MiB of text in about 16 KiB
  REQUIRE(bomb.size() < 100000);
  for (const std::string& c : {chunk("zTXt", std::string("Bomb\0\0", 6) + bomb),
                               chunk("iTXt", std::string("Bomb\0\x01\0\0\0", 9) + bomb)}) {
    auto [msg, largest] = text_error(png_with(c));
    CHECK_THAT(msg, Catch::Contains("t.png") && Catch::Contains("inflates to more than") &&
                        Catch::Contains("limit of 1048576 bytes"));
    CHECK(largest <= (std::size_t(1) << 20) + 64);
    // A caller that allows more gets all of it.
    const PngText all = read_bytes(png_with(c), 32u << 20);
    REQUIRE(all.size() == 1);
    CHECK(all[0].second == std::string(16u << 20, 'a'));
  }
}

TEST_CASE("read_png_text refuses too much text before reading it", "[png]") {
  // One stored chunk larger than the limit: refused from its length, nothing of its size allocated.
  auto [msg, largest] = text_error(png_with(chunk("tEXt", "Big" + std::string(1, '\0') + std::string(3u << 20, 'x'))));
  CHECK_THAT(msg, Catch::Contains("a tEXt chunk of 3145732 bytes") && Catch::Contains("limit"));
  CHECK(largest < (std::size_t(1) << 16));
  // Many small chunks adding up past a limit the caller set.
  std::string many;
  for (int i = 0; i < 20; ++i) many += chunk("tEXt", std::string("Key\0", 4) + std::string(100, 'v'));
  CHECK_THAT(text_error(png_with(many), 1000).first, Catch::Contains("limit of 1000 bytes"));
  CHECK(read_bytes(png_with(many), 2080).size() == 20);
  // More chunks than kMaxPngTextChunks.
  std::string lots;
  for (std::size_t i = 0; i <= cardan::image::kMaxPngTextChunks; ++i) lots += chunk("tEXt", std::string("K\0", 2));
  CHECK_THAT(text_error(png_with(lots)).first, Catch::Contains("more than 4096 text chunks"));
}

TEST_CASE("read_png_text refuses broken files with a message naming the file", "[png]") {
  const std::string good = png_with(chunk("tEXt", std::string("Title\0value", 11)));
  CHECK(read_bytes(good) == PngText{{"Title", "value"}});

  std::string bad_crc = good;
  bad_crc[bad_crc.find("value")] = 'V';
  CHECK_THAT(text_error(bad_crc).first, Catch::Contains("t.png") && Catch::Contains("CRC error in a tEXt chunk"));
  for (std::size_t keep : {std::size_t(20), good.find("value"), good.size() - 12}) {
    INFO("kept " << keep << " of " << good.size());
    CHECK_THAT(text_error(good.substr(0, keep)).first, Catch::Contains("t.png") && Catch::Contains("truncated"));
  }
  CHECK_THAT(text_error(png_with(chunk("tEXt", "no keyword end"))).first, Catch::Contains("keyword of 1 to 79"));
  CHECK_THAT(text_error(png_with(chunk("tEXt", std::string("\0v", 2)))).first, Catch::Contains("keyword of 1 to 79"));
  CHECK_THAT(text_error(png_with(chunk("tEXt", std::string(80, 'k') + '\0'))).first,
             Catch::Contains("keyword of 1 to 79"));
  CHECK(read_bytes(png_with(chunk("tEXt", std::string(79, 'k') + '\0'))).size() == 1);
  CHECK_THAT(text_error(png_with(chunk("zTXt", std::string("K\0\x01", 3) + zlib("x")))).first,
             Catch::Contains("unknown compression method"));
  CHECK_THAT(text_error(png_with(chunk("zTXt", std::string("K\0\0", 3) + "not zlib at all"))).first,
             Catch::Contains("corrupt compressed text in a zTXt chunk"));
  CHECK_THAT(text_error(png_with(chunk("iTXt", std::string("K\0\x02\0\0\0v", 7)))).first,
             Catch::Contains("unknown compression flag"));
  CHECK_THAT(text_error(png_with(chunk("iTXt", std::string("K\0\0\0lang", 8)))).first,
             Catch::Contains("iTXt chunk is cut short"));
  CHECK_THAT(text_error(std::string("\x89PNG\r\n\x1a\n", 8) + chunk("tEXt", std::string("K\0v", 3))).first,
             Catch::Contains("not IHDR"));
  CHECK_THAT(text_error("").first, Catch::Contains("empty"));
  CHECK_THAT(text_error("GIF89a and more bytes").first, Catch::Contains("not a PNG"));
  const fs::path missing = scratch_file("missing.png");
  CHECK_THAT(error_of([&] { read_png_text(missing); }), Catch::Contains(missing.string()) &&
                                                            Catch::Contains("cannot open"));
  std::error_code ec;
  fs::remove_all(scratch_file("x").parent_path(), ec);
}
