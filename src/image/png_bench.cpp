// cardan_png_bench: the cost of encoding one animation frame, median ms and bytes per frame,
// for libpng + zlib (the encoder cardan used before, kept here only for comparison: filter Up,
// zlib level = compression) and for encode_png at each level; --filters compares the row
// filter strategies of encode_png; --opaque sets every alpha to 255 first (a frame composited
// onto its background), so that both encoders write RGB.
//   cardan_png_bench [FRAME.png] [--repeat N] [--levels 0,1,6,9] [--filters] [--opaque]
// Without FRAME.png it encodes a synthetic 1280x720 render-like frame (see synthetic_frame).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ctime>
#include <string>
#include <vector>

#include <png.h>
#include <unistd.h>

#include "image/png.hpp"
#include "image/png_encode.hpp"

namespace {

using cardan::image::Rgba8;
using cardan::image::detail::RowFilter;

// A render-like frame: a smooth light background with a vignette, an antialiased floor grid in
// perspective, shaded rods with soft edges and partial alpha at their borders (as the GL
// blending leaves it), and a few lines of text-like dark specks.
Rgba8 synthetic_frame(int w, int h) {
  Rgba8 im{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
  std::uint32_t seed = 12345;
  const auto rnd = [&] {
    seed = seed * 1664525u + 1013904223u;
    return double(seed >> 8) / double(1u << 24);
  };
  const auto put = [&](int x, int y, double r, double g, double b, double cover, double alpha) {
    if (x < 0 || y < 0 || x >= w || y >= h || cover <= 0) return;
    std::uint8_t* p = im.pixels.data() + (std::size_t(y) * w + x) * 4;
    cover = std::min(1.0, cover);
    p[0] = std::uint8_t(std::lround(p[0] + (r - p[0]) * cover));
    p[1] = std::uint8_t(std::lround(p[1] + (g - p[1]) * cover));
    p[2] = std::uint8_t(std::lround(p[2] + (b - p[2]) * cover));
    p[3] = std::uint8_t(std::lround(p[3] + (alpha - p[3]) * cover));
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double dx = (x - 0.5 * w) / w, dy = (y - 0.8 * h) / h;
      const double shade = 242 - 30 * std::exp(-(dx * dx + dy * dy) * 6) * (y > h / 2);
      std::uint8_t* p = im.pixels.data() + (std::size_t(y) * w + x) * 4;
      p[0] = std::uint8_t(shade - 2), p[1] = std::uint8_t(shade), p[2] = std::uint8_t(shade + 3);
      p[3] = 255;
    }
  }
  // Floor grid: lines through a vanishing point, and horizontal lines closer together far away.
  for (int k = -12; k <= 12; ++k) {
    const double x0 = 0.5 * w + k * 0.02 * w, x1 = 0.5 * w + k * 0.25 * w;
    for (int y = h / 2; y < h; ++y) {
      const double t = double(y - h / 2) / (h / 2), x = x0 + (x1 - x0) * t;
      for (int xi = int(x) - 1; xi <= int(x) + 1; ++xi) put(xi, y, 180, 182, 186, 1 - std::abs(xi - x), 255);
    }
  }
  for (int k = 1; k < 14; ++k) {
    const double y = h / 2 + (h / 2) * std::pow(k / 14.0, 1.8);
    for (int x = 0; x < w; ++x)
      for (int yi = int(y) - 1; yi <= int(y) + 1; ++yi) put(x, yi, 180, 182, 186, 1 - std::abs(yi - y), 255);
  }
  // Rods: thick shaded segments with antialiased borders.
  const double rods[3][7] = {{790, 300, 700, 405, 14, 230, 110}, {700, 405, 490, 428, 12, 40, 110},
                             {790, 230, 790, 300, 10, 140, 140}};
  for (const auto& r : rods) {
    const double ax = r[0], ay = r[1], bx = r[2], by = r[3], rad = r[4];
    const double len = std::hypot(bx - ax, by - ay), ux = (bx - ax) / len, uy = (by - ay) / len;
    for (int y = int(std::min(ay, by) - rad - 2); y <= int(std::max(ay, by) + rad + 2); ++y) {
      for (int x = int(std::min(ax, bx) - rad - 2); x <= int(std::max(ax, bx) + rad + 2); ++x) {
        const double px = x - ax, py = y - ay, along = px * ux + py * uy;
        if (along < 0 || along > len) continue;
        const double across = -px * uy + py * ux, cover = rad + 0.5 - std::abs(across);
        const double light = 0.55 + 0.45 * std::cos(across / rad * 1.4 - 0.5);
        put(x, y, r[5] * light, r[6] * light, (255 - r[5]) * light, cover, 255 - 80 * (cover < 1));
      }
    }
  }
  // Text-like specks: glyph-sized clusters in two lines at the top left.
  for (int line = 0; line < 2; ++line) {
    for (int g = 0; g < 14 - 6 * line; ++g) {
      const int gx = 32 + g * (line == 0 ? 12 : 9), gy = 30 + line * 32;
      for (int k = 0; k < 40; ++k) {
        put(gx + int(rnd() * (line == 0 ? 10 : 7)), gy + int(rnd() * (line == 0 ? 18 : 12)), 40, 44, 52,
            0.4 + 0.6 * rnd(), 255);
      }
    }
  }
  return im;
}

// The old encoder: libpng into memory, filter Up, zlib level, RGB when opaque.
struct Sink {
  std::vector<std::uint8_t> bytes;
  std::jmp_buf jump;
};

void sink_write(png_structp png, png_bytep data, png_size_t size) {
  auto* s = static_cast<Sink*>(png_get_io_ptr(png));
  s->bytes.insert(s->bytes.end(), data, data + size);
}
void sink_flush(png_structp) {}
[[noreturn]] void sink_error(png_structp png, png_const_charp message) {
  std::fprintf(stderr, "cardan_png_bench: libpng: %s\n", message);
  std::longjmp(static_cast<Sink*>(png_get_error_ptr(png))->jump, 1);
}

// Encodes `im` with libpng; rows point into `rgb` (packed when opaque) or into the image.
void libpng_encode(Sink& sink, const Rgba8& im, int level, bool alpha, png_bytep* rows) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, sink_error, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(sink.jump)) std::exit(1);
  png_set_write_fn(png, &sink, sink_write, sink_flush);
  png_set_compression_level(png, level);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_IHDR(png, info, png_uint_32(im.width), png_uint_32(im.height), 8,
               alpha ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

// As the old write_png prepared them: the alpha test and the RGB packing count as encoding.
std::vector<std::uint8_t> old_encode(const Rgba8& im, int level) {
  bool alpha = false;
  for (std::size_t i = 3; i < im.pixels.size(); i += 4) alpha = alpha || im.pixels[i] != 255;
  const std::size_t w = std::size_t(im.width), c = alpha ? 4 : 3;
  std::vector<std::uint8_t> packed;
  const std::uint8_t* source = im.pixels.data();
  if (!alpha) {
    packed.resize(w * im.height * 3);
    for (std::size_t i = 0, j = 0; i < im.pixels.size(); i += 4, j += 3) {
      packed[j] = im.pixels[i], packed[j + 1] = im.pixels[i + 1], packed[j + 2] = im.pixels[i + 2];
    }
    source = packed.data();
  }
  std::vector<png_bytep> rows(std::size_t(im.height));
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = const_cast<png_bytep>(source + y * w * c);
  Sink sink;
  libpng_encode(sink, im, level, alpha, rows.data());
  return std::move(sink.bytes);
}

// Median wall and CPU time of one encoding; the CPU time of this thread is what a shared,
// loaded machine disturbs least.
struct Result {
  double wall_ms = 0, cpu_ms = 0;
  std::size_t bytes = 0;
};

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

template <class Encode>
Result measure(int repeat, Encode encode) {
  std::vector<double> wall, cpu;
  std::size_t bytes = 0;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    bytes = encode().size();
    cpu.push_back(thread_cpu_ms() - c0);
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return {median(wall), median(cpu), bytes};
}

// Writes `bytes` to a scratch file and checks that libpng decodes them to `im`'s pixels.
void check_decodes(const std::vector<std::uint8_t>& bytes, const Rgba8& im, const std::string& what) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("cardan_png_bench_" + std::to_string(::getpid()) + ".png");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0) {
    std::fprintf(stderr, "cardan_png_bench: cannot write %s\n", path.c_str());
    std::exit(1);
  }
  const Rgba8 back = cardan::image::read_png(path);
  std::filesystem::remove(path);
  if (back.pixels != im.pixels) {
    std::fprintf(stderr, "cardan_png_bench: %s does not decode to the input pixels\n", what.c_str());
    std::exit(1);
  }
}

const char* filter_name(RowFilter f) {
  switch (f) {
    case RowFilter::none: return "none";
    case RowFilter::sub: return "sub";
    case RowFilter::up: return "up";
    case RowFilter::average: return "average";
    case RowFilter::paeth: return "paeth";
    case RowFilter::adaptive: return "adaptive";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  std::string frame;
  int repeat = 20;
  std::vector<int> levels = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  bool filters = false, make_opaque = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--levels" && i + 1 < argc) {
      levels.clear();
      for (const char* p = argv[++i]; *p != 0;) {
        char* end = nullptr;
        const long v = std::strtol(p, &end, 10);
        if (end == p || v < 0 || v > 9) {
          std::fprintf(stderr, "cardan_png_bench: --levels takes levels 0..9 separated by commas\n");
          return 2;
        }
        levels.push_back(int(v));
        p = *end == ',' ? end + 1 : end;
      }
    } else if (a == "--filters") {
      filters = true;
    } else if (a == "--opaque") {
      make_opaque = true;
    } else if (!a.empty() && a[0] != '-' && frame.empty()) {
      frame = a;
    } else {
      std::fprintf(stderr, "usage: cardan_png_bench [FRAME.png] [--repeat N] [--levels 0,1,6,9] [--filters] [--opaque]\n");
      return 2;
    }
  }
  Rgba8 im;
  try {
    im = frame.empty() ? synthetic_frame(1280, 720) : cardan::image::read_png(frame);
  } catch (const cardan::image::PngError& e) {
    std::fprintf(stderr, "cardan_png_bench: %s\n", e.what());
    return 1;
  }
  if (make_opaque) {
    for (std::size_t i = 3; i < im.pixels.size(); i += 4) im.pixels[i] = 255;
  }
  bool opaque = true;
  for (std::size_t i = 3; i < im.pixels.size(); i += 4) opaque = opaque && im.pixels[i] == 255;
  std::printf("frame: %s, %dx%d %s, %d encodes each; median ms per frame on one thread, CPU (wall)\n",
              frame.empty() ? "synthetic render-like" : frame.c_str(), im.width, im.height,
              opaque ? "opaque (RGB)" : "with alpha (RGBA)", repeat);

  std::printf("%-5s | %-31s | %-44s | %s\n", "level", "libpng + zlib, filter Up", "encode_png, no filter (libdeflate level)",
              "CPU speed-up, size ratio");
  for (int level : levels) {
    const Result old = measure(repeat, [&] { return old_encode(im, level); });
    cardan::image::PngOptions o;
    o.compression = level;
    const auto bytes = cardan::image::encode_png(im, o);
    check_decodes(bytes, im, "encode_png level " + std::to_string(level));
    const Result now = measure(repeat, [&] { return cardan::image::encode_png(im, o); });
    std::printf("%-5d | %7.2f (%7.2f) ms %9zu B | %7.2f (%7.2f) ms %9zu B (level %2d) | %6.2fx, %.3f\n", level,
                old.cpu_ms, old.wall_ms, old.bytes, now.cpu_ms, now.wall_ms, now.bytes,
                cardan::image::detail::deflate_level(level), old.cpu_ms / now.cpu_ms,
                double(now.bytes) / double(old.bytes));
  }

  if (filters) {
    std::printf("\nrow filters of encode_png (median CPU (wall) ms, bytes)\n");
    for (int level : levels) {
      for (RowFilter f : {RowFilter::none, RowFilter::sub, RowFilter::up, RowFilter::average, RowFilter::paeth,
                          RowFilter::adaptive}) {
        cardan::image::PngOptions o;
        o.compression = level;
        check_decodes(cardan::image::detail::encode_png(im, o, f), im, filter_name(f));
        const Result r = measure(repeat, [&] { return cardan::image::detail::encode_png(im, o, f); });
        std::printf("level %d %-8s %7.2f (%7.2f) ms %9zu B\n", level, filter_name(f), r.cpu_ms, r.wall_ms, r.bytes);
      }
    }
  }
  return 0;
}
