// The PNG encoder: every size, content and option decodes with libpng (and with Pillow, where
// it is installed) to exactly the input pixels; colour types, chunk layout, text chunks and the
// refusal of bad text.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include "image/png.hpp"
#include "image/png_encode.hpp"

namespace fs = std::filesystem;
using cardan::image::PngError;
using cardan::image::PngOptions;
using cardan::image::PngText;
using cardan::image::Rgba8;
using cardan::image::detail::RowFilter;

namespace {

// A fresh empty folder under the system temp dir, removed at scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = fs::temp_directory_path() /
           ("cardan_png_encode_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f.write(bytes.data(), std::streamsize(bytes.size()));
}

void write_bytes(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  write_file(p, std::string(bytes.begin(), bytes.end()));
}

enum class Content { noise, opaque_noise, render_like, constant };

std::uint32_t next(std::uint32_t& s) { return s = s * 1664525u + 1013904223u; }

// Test images: uniform noise (with or without alpha), a render-like picture (smooth gradient,
// an antialiased disc with partial alpha at its border, dark specks), and one constant colour.
Rgba8 make_image(int w, int h, Content content, std::uint32_t seed = 7) {
  Rgba8 im{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.pixels.data() + (std::size_t(y) * w + x) * 4;
      switch (content) {
        case Content::noise:
        case Content::opaque_noise:
          for (int c = 0; c < 4; ++c) p[c] = std::uint8_t(next(seed) >> 24);
          if (content == Content::opaque_noise) p[3] = 255;
          break;
        case Content::render_like: {
          const double r = std::hypot(x - 0.6 * w, y - 0.4 * h), edge = 0.3 * std::min(w, h) + 0.5 - r;
          const double cover = std::clamp(edge, 0.0, 1.0);
          p[0] = std::uint8_t(230 - 40.0 * y / h + (30 - 230) * cover);
          p[1] = std::uint8_t(234 - 40.0 * y / h + (90 - 234) * cover);
          p[2] = std::uint8_t(240 - 30.0 * x / w + (200 - 240) * cover);
          p[3] = std::uint8_t(cover > 0 && cover < 1 ? 160 + 90 * cover : 255);
          if (next(seed) >> 28 == 0) p[0] = p[1] = p[2] = 40;
          break;
        }
        case Content::constant:
          p[0] = 12, p[1] = 200, p[2] = 99, p[3] = 255;
          break;
      }
    }
  }
  return im;
}

// What a decoder must return for `in` written with these options.
Rgba8 expected_decode(const Rgba8& in, bool bottom_up, bool rgb) {
  Rgba8 out = bottom_up ? cardan::image::rgba8_from_bottom_up(in.width, in.height, in.pixels.data()) : in;
  if (rgb) {
    for (std::size_t i = 3; i < out.pixels.size(); i += 4) out.pixels[i] = 255;
  }
  return out;
}

std::vector<std::string> chunk_types(const std::string& png) {
  std::vector<std::string> types;
  for (std::size_t at = 8; at + 8 <= png.size();) {
    const auto b = [&](std::size_t k) { return std::uint32_t(std::uint8_t(png[at + k])); };
    const std::uint32_t len = b(0) << 24 | b(1) << 16 | b(2) << 8 | b(3);
    types.push_back(png.substr(at + 4, 4));
    at += 12 + len;
  }
  return types;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const PngError& e) {
    return e.what();
  }
  return "(no PngError)";
}

bool has_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  }
  return false;
}

const std::vector<std::pair<int, int>> kSizes = {{1, 1}, {2, 1}, {1, 3}, {3, 5},  {17, 9},
                                                 {37, 23}, {127, 64}, {320, 240}};
const Content kContents[] = {Content::noise, Content::opaque_noise, Content::render_like, Content::constant};

}  // namespace

TEST_CASE("write_png decodes to the input pixels for every size, content, level, flip and colour mode",
          "[png]") {
  TempDir dir;
  const fs::path p = dir.path / "frame.png";
  for (auto [w, h] : kSizes) {
    for (Content content : kContents) {
      const Rgba8 im = make_image(w, h, content);
      for (int level = 0; level <= 9; ++level) {
        for (bool bottom_up : {false, true}) {
          for (bool rgb : {false, true}) {
            INFO(w << "x" << h << " content " << int(content) << " level " << level << " bottom_up "
                   << bottom_up << " rgb " << rgb);
            PngOptions o;
            o.compression = level;
            o.bottom_up = bottom_up;
            o.rgb = rgb;
            cardan::image::write_png(p, im, o);
            const Rgba8 back = cardan::image::read_png(p);
            REQUIRE(back.width == w);
            REQUIRE(back.height == h);
            REQUIRE(back.pixels == expected_decode(im, bottom_up, rgb).pixels);
          }
        }
      }
    }
  }
  CHECK_FALSE(has_temporaries(dir.path));
}

TEST_CASE("every row filter strategy decodes to the input pixels", "[png]") {
  TempDir dir;
  const fs::path p = dir.path / "f.png";
  for (auto [w, h] : kSizes) {
    for (Content content : kContents) {
      const Rgba8 im = make_image(w, h, content, 11);
      for (RowFilter f : {RowFilter::none, RowFilter::sub, RowFilter::up, RowFilter::average, RowFilter::paeth,
                          RowFilter::adaptive}) {
        for (bool rgb : {false, true}) {
          INFO(w << "x" << h << " content " << int(content) << " filter " << int(f) << " rgb " << rgb);
          PngOptions o;
          o.rgb = rgb;
          write_bytes(p, cardan::image::detail::encode_png(im, o, f));
          REQUIRE(cardan::image::read_png(p).pixels == expected_decode(im, false, rgb).pixels);
        }
      }
    }
  }
}

TEST_CASE("write_png colour types: RGB when asked or when opaque, RGBA otherwise", "[png]") {
  TempDir dir;
  const auto colour_type = [&](const Rgba8& im, bool rgb) {
    PngOptions o;
    o.rgb = rgb;
    cardan::image::write_png(dir.path / "c.png", im, o);
    return int(std::uint8_t(read_file(dir.path / "c.png")[25]));
  };
  const Rgba8 alpha = make_image(9, 7, Content::noise), opaque = make_image(9, 7, Content::opaque_noise);
  CHECK(colour_type(alpha, false) == 6);
  CHECK(colour_type(opaque, false) == 2);
  CHECK(colour_type(alpha, true) == 2);
  CHECK(colour_type(opaque, true) == 2);
  // RGB files read back with alpha 255 and the colour channels untouched.
  const Rgba8 back = cardan::image::read_png(dir.path / "c.png");
  CHECK(back.pixels == opaque.pixels);
}

TEST_CASE("encode_png gives the bytes write_png writes, the same each time", "[png]") {
  TempDir dir;
  const Rgba8 im = make_image(64, 40, Content::render_like);
  PngOptions o;
  o.dpi = 300;
  o.text = {{"Software", "cardan"}};
  const auto bytes = cardan::image::encode_png(im, o);
  cardan::image::write_png(dir.path / "a.png", im, o);
  CHECK(read_file(dir.path / "a.png") == std::string(bytes.begin(), bytes.end()));
  CHECK(cardan::image::encode_png(im, o) == bytes);
  o.compression = 10;
  CHECK_THAT(error_of([&] { cardan::image::encode_png(im, o); }),
             Catch::StartsWith("cannot encode PNG: ") && Catch::Contains("compression must be 0..9"));
  o.compression = 1;
  o.dpi = 1e12;
  CHECK_THAT(error_of([&] { cardan::image::write_png(dir.path / "b.png", im, o); }),
             Catch::Contains("b.png") && Catch::Contains("dpi"));
}

TEST_CASE("write_png text: tEXt for ASCII, iTXt for other UTF-8, Latin-1 keywords, before IDAT", "[png]") {
  TempDir dir;
  const fs::path p = dir.path / "t.png";
  const Rgba8 im = make_image(20, 10, Content::render_like);
  PngOptions o;
  o.dpi = 150;
  o.text = {{"Title", "swing, t = 0.10 s"},
            {"Comment", "two lines\nof text"},
            {"Gr\xc3\xb6\xc3\x9f" "e", "\xc2\xb5m and \xe2\x88\x91"},  // "Größe": "µm and ∑"
            {"Empty", ""},
            {std::string(79, 'k'), "longest keyword"}};
  cardan::image::write_png(p, im, o);
  const std::string bytes = read_file(p);
  CHECK(chunk_types(bytes) == std::vector<std::string>{"IHDR", "pHYs", "tEXt", "tEXt", "iTXt", "tEXt", "tEXt",
                                                       "IDAT", "IEND"});
  // The keyword is stored in Latin-1, the iTXt value in UTF-8 after the flag, method, and the
  // empty language tag and translated keyword.
  CHECK(bytes.find(std::string("iTXtGr\xf6\xdf" "e\0\0\0\0\0\xc2\xb5m and ", 18)) != std::string::npos);
  CHECK(bytes.find(std::string("tEXtTitle\0swing, t = 0.10 s", 27)) != std::string::npos);
  CHECK(cardan::image::read_png_text(p) == o.text);
  CHECK(cardan::image::read_png(p).pixels == im.pixels);
}

TEST_CASE("write_png refuses bad text naming the file and keeps the old file", "[png]") {
  TempDir dir;
  const fs::path target = dir.path / "frame.png";
  const Rgba8 im = make_image(8, 8, Content::noise);
  const std::vector<std::tuple<std::string, std::string, std::string>> bad = {
      {"", "v", "1 to 79"},
      {std::string(80, 'k'), "v", "has 80 characters"},
      {" lead", "v", "leading, trailing or double space"},
      {"trail ", "v", "leading, trailing or double space"},
      {"dou  ble", "v", "leading, trailing or double space"},
      {"tab\there", "v", "outside printable Latin-1"},
      {"euro \xe2\x82\xac", "v", "outside printable Latin-1"},
      {"nbsp\xc2\xa0", "v", "outside printable Latin-1"},
      {"bad\xff", "v", "not valid UTF-8"},
      {"overlong \xc1\xbf", "v", "not valid UTF-8"},
      {"Key", "cut \xc3", "not valid UTF-8"},
      {"Key", "surrogate \xed\xa0\x80", "not valid UTF-8"},
      {"Key", std::string("nul \0 inside", 12), "NUL"},
      {"Key", std::string(cardan::image::kMaxPngTextBytes, 'x'), "above the limit"},
  };
  for (const auto& [key, value, why] : bad) {
    INFO("keyword '" << key << "'");
    write_file(target, "previous complete file");
    PngOptions o;
    o.text = {{"Fine", "ok"}, {key, value}};
    const std::string msg = error_of([&] { cardan::image::write_png(target, im, o); });
    CHECK_THAT(msg, Catch::Contains(target.string()) && Catch::Contains(why));
    CHECK(read_file(target) == "previous complete file");
  }
  CHECK_FALSE(has_temporaries(dir.path));
}

#ifdef CARDAN_PILLOW_PYTHON
namespace {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out + "\"";
}

}  // namespace

TEST_CASE("encode_png files decode with Pillow to the same pixels and text", "[png][pillow_decode]") {
  TempDir dir;
  int n = 0;
  for (auto [w, h] : kSizes) {
    for (Content content : kContents) {
      const Rgba8 im = make_image(w, h, content, 3);
      for (int level : {0, 1, 6, 9}) {
        for (bool rgb : {false, true}) {
          PngOptions o;
          o.compression = level;
          o.rgb = rgb;
          o.bottom_up = n % 3 == 0;
          if (n % 2 == 0) o.text = {{"Software", "cardan \"test\" \\ 1"}, {"Gr\xc3\xb6\xc3\x9f" "e", "\xe2\x88\x91 = 1\n"}};
          const std::string name = "im" + std::to_string(n++);
          cardan::image::write_png(dir.path / (name + ".png"), im, o);
          const Rgba8 want = expected_decode(im, o.bottom_up, rgb);
          write_file(dir.path / (name + ".rgba"), std::string(want.pixels.begin(), want.pixels.end()));
          bool opaque = true;
          for (std::size_t i = 3; i < im.pixels.size(); i += 4) opaque = opaque && im.pixels[i] == 255;
          std::string json = "{\"width\": " + std::to_string(w) + ", \"height\": " + std::to_string(h) +
                             ", \"mode\": \"" + (rgb || opaque ? "RGB" : "RGBA") + "\", \"text\": [";
          for (std::size_t i = 0; i < o.text.size(); ++i) {
            json += (i ? ", [" : "[") + json_string(o.text[i].first) + ", " + json_string(o.text[i].second) + "]";
          }
          write_file(dir.path / (name + ".json"), json + "]}");
        }
      }
    }
  }
  const fs::path script = fs::path(CARDAN_SOURCE_DIR) / "tests/hash/python/check_png_pillow.py";
  const fs::path log = dir.path / "pillow.log";
  const std::string command = std::string(CARDAN_PILLOW_PYTHON) + " '" + script.string() + "' '" +
                              dir.path.string() + "' > '" + log.string() + "' 2>&1";
  const int rc = std::system(command.c_str());
  INFO(read_file(log));
  CHECK(rc == 0);
  CHECK_THAT(read_file(log), Catch::Contains(std::to_string(n) + " of " + std::to_string(n) + " files"));
}
#endif
