// PNG files in and out. Writing (our own encoder on libdeflate): deterministic bytes (no time
// chunk), optional pHYs for a dpi and text chunks, RGB or RGBA, to a temporary name renamed when
// complete, so a file under its final name is always whole. Reading (libpng): RGBA8, top row
// first, with a size limit checked before anything is allocated; text chunks with a size limit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cardan::image {

struct Rgba8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;   // width * height * 4 bytes, top row first
};

// Text of a PNG: (keyword, value) pairs, UTF-8 in memory.
using PngText = std::vector<std::pair<std::string, std::string>>;

// Bounds of the text that write_png writes and read_png_text reads by default.
inline constexpr std::size_t kMaxPngTextBytes = 1u << 20;   // keywords + values
inline constexpr std::size_t kMaxPngTextChunks = 4096;

struct PngOptions {
  double dpi = 0;                     // > 0: written as pHYs (pixels per metre)
  // 0..9 as zlib's levels (0 stores, 1 fastest, 9 smallest), mapped to libdeflate's 0..12:
  // 0..8 to the same level (libdeflate's 1..9 are close to zlib's), 9 to 10 (about the time
  // zlib's 9 took; 11 and 12 cost 2 to 3 times that for 2 % smaller frames).
  int compression = 1;
  bool bottom_up = false;             // true: pixels are bottom row first (glReadPixels order)
  // false: RGB (colour type 2) when every alpha is 255, RGBA (6) otherwise; the pixels decode
  // exactly as given. true: always RGB, the alpha channel dropped unread: for frames the caller
  // has composited onto an opaque background (they then decode with alpha 255).
  bool rgb = false;
  // Written as tEXt chunks before the image data, in order. A keyword is 1 to 79 Latin-1
  // characters (given in UTF-8): printable, no leading, trailing or double spaces. A value in
  // ASCII goes into a tEXt chunk; any other value must be valid UTF-8 and goes into an
  // uncompressed iTXt chunk (tEXt can only hold Latin-1). No NUL anywhere. Keywords and values
  // together at most kMaxPngTextBytes.
  PngText text = {};
};

class PngError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `image` to `path` via `path` + ".tmp-<pid>-<n>" and a rename; throws PngError naming the
// file. On failure the temporary is removed and an existing file at `path` is left as it was.
void write_png(const std::filesystem::path& path, const Rgba8& image, const PngOptions& options = {});

// The bytes write_png writes, in memory; throws PngError for a bad image or bad options.
std::vector<std::uint8_t> encode_png(const Rgba8& image, const PngOptions& options = {});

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

// The text chunks of a PNG (tEXt, zTXt, iTXt) in file order, as UTF-8 (tEXt and zTXt are
// Latin-1 in the file). Throws PngError naming the file when it is not a PNG, is truncated, has a
// corrupt text chunk (bad CRC, keyword, compression), or its text holds more than `max_bytes`
// bytes (keywords plus decompressed values) or more than kMaxPngTextChunks chunks: nothing is
// allocated beyond those bounds, so a small file cannot expand into a huge text.
PngText read_png_text(const std::filesystem::path& path, std::size_t max_bytes = kMaxPngTextBytes);

// Copies a bottom-row-first RGBA8 buffer (e.g. from glReadPixels) into a top-row-first image.
Rgba8 rgba8_from_bottom_up(int width, int height, const std::uint8_t* pixels);

}  // namespace cardan::image
