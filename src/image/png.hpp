// PNG files in and out (libpng). Writing: fixed settings (no time chunk, no text, fast
// compression), optional pHYs for a dpi, to a temporary name renamed when complete, so a file
// under its final name is always whole. Reading: RGBA8, top row first, with a size limit
// checked before anything is allocated.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace cardan::image {

struct Rgba8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;   // width * height * 4 bytes, top row first
};

struct PngOptions {
  double dpi = 0;                     // > 0: written as pHYs (pixels per metre)
  int compression = 1;                // zlib level 0..9; low is fast
  bool bottom_up = false;             // true: pixels are bottom row first (glReadPixels order)
};

class PngError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `image` to `path` via `path` + ".tmp-<pid>-<n>" and a rename; throws PngError naming the
// file. On failure the temporary is removed and an existing file at `path` is left as it was.
void write_png(const std::filesystem::path& path, const Rgba8& image, const PngOptions& options = {});

// Reads any PNG as RGBA8 (alpha 255 where the file has none); refuses images above max_pixels.
Rgba8 read_png(const std::filesystem::path& path, std::uint64_t max_pixels = 1ull << 28);

// What the file itself stores (IHDR), for callers that must mimic another reader's conversions.
struct PngFormat {
  int bit_depth = 0;                  // 1, 2, 4, 8 or 16 bits per sample
  int color_type = 0;                 // PNG colour type: 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
  bool interlaced = false;            // Adam7
};

// As read_png, and also reports the stored format in `format`.
Rgba8 read_png(const std::filesystem::path& path, std::uint64_t max_pixels, PngFormat& format);

// Grey samples at their stored precision (0..65535 for 16-bit files, 0..255 otherwise).
struct Gray16 {
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> pixels;  // width * height samples, top row first
};

// Reads a greyscale PNG (colour type 0) without reducing 16-bit samples; throws for other types.
Gray16 read_png_gray16(const std::filesystem::path& path, std::uint64_t max_pixels = 1ull << 28);

// Copies a bottom-row-first RGBA8 buffer (e.g. from glReadPixels) into a top-row-first image.
Rgba8 rgba8_from_bottom_up(int width, int height, const std::uint8_t* pixels);

}  // namespace cardan::image
