// The PNG encoder: rows filtered here, the whole image compressed in one call to libdeflate's
// zlib compressor, the chunks written with their CRCs (libdeflate_crc32).
//
// File layout: signature, IHDR (8-bit, colour type 2 or 6, no interlace), pHYs when dpi > 0,
// one tEXt or iTXt per text entry, the zlib stream split into IDAT chunks of at most 1 MiB,
// IEND. Nothing depends on the time or the machine: the same input gives the same bytes.
//
// Filtering (PNG filter method 0) works on the raw bytes of a row x and the row above b (zeros
// above the first row), with a the byte one pixel to the left and c the one above it (zero left
// of the first pixel):
//   Sub: x - a   Up: x - b   Average: x - floor((a + b) / 2)   Paeth: x - P(a, b, c)
// where P picks whichever of a, b, c is nearest p = a + b - c (ties in the order a, b, c).
// Encoding needs only raw bytes, never reconstructed ones, so every byte of a row is independent
// and the loops vectorise.
//
// Why no filter (type 0 on every row): cardan's frames are antialiased shapes on smooth, mostly
// flat backgrounds, where deflate's matches against the row above and long runs do better on
// the raw bytes than on filtered ones, and unfiltered rows compress faster. Bytes per frame
// (cardan_png_bench FRAME --filters, levels 1 / 6) on a 1280x720 frame of scenes/swing.toml:
//   none 275110 / 197677, sub 274446 / 212935, up 285293 / 239258, paeth 275310 / 228344,
//   adaptive 276067 / 214900,
// with none taking 1.5 to 2.8 times less CPU than any filter. On its top view and on a
// double_overlay frame none is the smallest at both levels too; only on a figure (white, thin
// lines) do Up and adaptive win, by 1 to 8 %.
//
// Levels: PngOptions::compression 0..8 maps to libdeflate's level of the same number (its 1..9
// are on zlib's scale), 9 (zlib's "smallest") to 10. On the swing frame each of levels 1..9
// takes 1.5 to 7 times less CPU than libpng + zlib at the same level and gives 16 to 24 %
// smaller files; libdeflate's 11 and 12 take 1.8 and 3.1 times as long as 10 for 1.6 and 2.3 %
// smaller files.
#include "image/png_encode.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include <libdeflate.h>

namespace cardan::image {
namespace detail {
namespace {

constexpr std::size_t kMaxIdatChunk = std::size_t(1) << 20;
constexpr std::size_t kKeepScratch = std::size_t(64) << 20;

void put_be32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  const std::uint8_t b[4] = {std::uint8_t(v >> 24), std::uint8_t(v >> 16), std::uint8_t(v >> 8),
                             std::uint8_t(v)};
  out.insert(out.end(), b, b + 4);
}

// Appends one chunk: length, type, data, CRC-32 of type and data.
void put_chunk(std::vector<std::uint8_t>& out, const char (&type)[5], const std::uint8_t* data,
               std::size_t size) {
  put_be32(out, std::uint32_t(size));
  const std::size_t type_at = out.size();
  out.insert(out.end(), type, type + 4);
  if (size > 0) out.insert(out.end(), data, data + size);
  put_be32(out, libdeflate_crc32(0, out.data() + type_at, size + 4));
}

void put_chunk(std::vector<std::uint8_t>& out, const char (&type)[5], const std::string& data) {
  put_chunk(out, type, reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
}

// Decodes one UTF-8 sequence at s[i] (advancing i); -1 if it is not valid UTF-8 (overlong forms,
// surrogates and values above U+10FFFF are invalid).
long next_code_point(const std::string& s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return k < s.size() ? std::uint8_t(s[k]) : 0; };
  const std::uint8_t b0 = byte(i);
  int extra = 0;
  long cp = 0, min = 0;
  if (b0 < 0x80) {
    ++i;
    return b0;
  } else if ((b0 & 0xE0) == 0xC0) {
    extra = 1, cp = b0 & 0x1F, min = 0x80;
  } else if ((b0 & 0xF0) == 0xE0) {
    extra = 2, cp = b0 & 0x0F, min = 0x800;
  } else if ((b0 & 0xF8) == 0xF0) {
    extra = 3, cp = b0 & 0x07, min = 0x10000;
  } else {
    return -1;
  }
  for (int k = 1; k <= extra; ++k) {
    const std::uint8_t b = byte(i + k);
    if ((b & 0xC0) != 0x80) return -1;
    cp = cp << 6 | (b & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return -1;
  i += std::size_t(extra) + 1;
  return cp;
}

std::string shown(const std::string& s) {
  return "'" + (s.size() <= 40 ? s : s.substr(0, 40) + "...") + "'";
}

// The Latin-1 bytes of a UTF-8 keyword, or a PngError saying what is wrong with it.
std::string latin1_keyword(const std::string& keyword) {
  std::string out;
  for (std::size_t i = 0; i < keyword.size();) {
    const long cp = next_code_point(keyword, i);
    if (cp < 0) throw PngError("text keyword " + shown(keyword) + " is not valid UTF-8");
    if (cp < 32 || (cp > 126 && cp < 161) || cp > 255) {
      throw PngError("text keyword " + shown(keyword) +
                     " has a character outside printable Latin-1 (PNG keywords are Latin-1)");
    }
    out += char(cp);
  }
  if (out.empty() || out.size() > 79) {
    throw PngError("text keyword " + shown(keyword) + " has " + std::to_string(out.size()) +
                   " characters; PNG allows 1 to 79");
  }
  if (out.front() == ' ' || out.back() == ' ' || out.find("  ") != std::string::npos) {
    throw PngError("text keyword " + shown(keyword) + " has a leading, trailing or double space");
  }
  return out;
}

// Appends the tEXt (ASCII value) or iTXt (other UTF-8 value) chunk of one entry.
void put_text(std::vector<std::uint8_t>& out, const std::string& keyword, const std::string& value) {
  const std::string key = latin1_keyword(keyword);
  bool ascii = true;
  for (std::size_t i = 0; i < value.size();) {
    const long cp = next_code_point(value, i);
    if (cp < 0) throw PngError("text value of " + shown(keyword) + " is not valid UTF-8");
    if (cp == 0) throw PngError("text value of " + shown(keyword) + " contains a NUL character");
    ascii = ascii && cp < 0x80;
  }
  if (ascii) {
    put_chunk(out, "tEXt", key + '\0' + value);
  } else {
    // Not compressed, compression method 0, empty language tag and translated keyword.
    put_chunk(out, "iTXt", key + std::string("\0\0\0\0\0", 5) + value);
  }
}

template <int Bpp>
void filter_sub(const std::uint8_t* x, std::uint8_t* out, std::size_t n) {
  for (std::size_t i = 0; i < Bpp; ++i) out[i] = x[i];
  for (std::size_t i = Bpp; i < n; ++i) out[i] = std::uint8_t(x[i] - x[i - Bpp]);
}

void filter_up(const std::uint8_t* x, const std::uint8_t* b, std::uint8_t* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = std::uint8_t(x[i] - b[i]);
}

template <int Bpp>
void filter_average(const std::uint8_t* x, const std::uint8_t* b, std::uint8_t* out, std::size_t n) {
  for (std::size_t i = 0; i < Bpp; ++i) out[i] = std::uint8_t(x[i] - (b[i] >> 1));
  for (std::size_t i = Bpp; i < n; ++i) out[i] = std::uint8_t(x[i] - ((x[i - Bpp] + b[i]) >> 1));
}

// The Paeth predictor, branch-free so that the loop vectorises.
inline std::uint8_t paeth(int a, int b, int c) {
  const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
  const int bc = pb <= pc ? b : c;
  return std::uint8_t(pa <= pb && pa <= pc ? a : bc);
}

template <int Bpp>
void filter_paeth(const std::uint8_t* x, const std::uint8_t* b, std::uint8_t* out, std::size_t n) {
  for (std::size_t i = 0; i < Bpp; ++i) out[i] = std::uint8_t(x[i] - b[i]);  // P(0, b, 0) = b
  for (std::size_t i = Bpp; i < n; ++i) out[i] = std::uint8_t(x[i] - paeth(x[i - Bpp], b[i], b[i - Bpp]));
}

// Sum of |byte| with the bytes read as signed: small for rows that will compress well.
std::uint64_t signed_sum(const std::uint8_t* row, std::size_t n) {
  std::uint64_t s = 0;
  for (std::size_t i = 0; i < n; ++i) s += std::uint8_t(std::abs(int(std::int8_t(row[i]))));
  return s;
}

// Filters one row x (row above b) into out[0] = filter type, out[1..n] = filtered bytes.
// `candidates` holds 4 rows of n bytes, used by the adaptive strategy.
template <int Bpp>
void filter_row(RowFilter filter, const std::uint8_t* x, const std::uint8_t* b, std::uint8_t* out,
                std::size_t n, std::uint8_t* candidates) {
  std::uint8_t* bytes = out + 1;
  switch (filter) {
    case RowFilter::none:
      out[0] = 0;
      std::memcpy(bytes, x, n);
      return;
    case RowFilter::sub:
      out[0] = 1;
      filter_sub<Bpp>(x, bytes, n);
      return;
    case RowFilter::up:
      out[0] = 2;
      filter_up(x, b, bytes, n);
      return;
    case RowFilter::average:
      out[0] = 3;
      filter_average<Bpp>(x, b, bytes, n);
      return;
    case RowFilter::paeth:
      out[0] = 4;
      filter_paeth<Bpp>(x, b, bytes, n);
      return;
    case RowFilter::adaptive: {
      std::uint8_t* rows[4] = {candidates, candidates + n, candidates + 2 * n, candidates + 3 * n};
      filter_sub<Bpp>(x, rows[0], n);
      filter_up(x, b, rows[1], n);
      filter_average<Bpp>(x, b, rows[2], n);
      filter_paeth<Bpp>(x, b, rows[3], n);
      int best = 0;
      std::uint64_t best_sum = signed_sum(x, n);
      for (int k = 0; k < 4; ++k) {
        const std::uint64_t s = signed_sum(rows[k], n);
        if (s < best_sum) best = k + 1, best_sum = s;
      }
      out[0] = std::uint8_t(best);
      std::memcpy(bytes, best == 0 ? x : rows[best - 1], n);
      return;
    }
  }
}

// Working buffers of one thread: filtered rows, compressed stream, and 7 rows (zeros above the
// first row, two packed RGB rows, four adaptive candidates). Sized up as needed, never zeroed.
struct Scratch {
  std::vector<std::uint8_t> raw, z, rows;
  // Frees the buffers after an image too large to be worth keeping them for.
  void release_if_large() {
    if (raw.size() + z.size() > kKeepScratch) *this = Scratch();
  }
};

struct CompressorDeleter {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

}  // namespace

int deflate_level(int compression) { return compression <= 8 ? compression : 10; }

std::vector<std::uint8_t> encode_png(const Rgba8& image, const PngOptions& options, RowFilter filter) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != std::size_t(image.width) * std::size_t(image.height) * 4) {
    throw PngError("image size " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                   " does not match its " + std::to_string(image.pixels.size()) + " bytes");
  }
  if (options.compression < 0 || options.compression > 9) throw PngError("compression must be 0..9");
  constexpr double kMaxPpm = 2147483647.0;  // PNG's 4-byte fields hold at most 2^31 - 1
  const double ppm = options.dpi / 0.0254;
  if (options.dpi > 0 && !(ppm + 0.5 <= kMaxPpm)) {
    throw PngError("dpi " + std::to_string(options.dpi) + " is too large for a PNG");
  }
  std::size_t text_bytes = 0;
  for (const auto& [key, value] : options.text) text_bytes += key.size() + value.size();
  if (text_bytes > kMaxPngTextBytes || options.text.size() > kMaxPngTextChunks) {
    throw PngError("text of " + std::to_string(options.text.size()) + " entries and " +
                   std::to_string(text_bytes) + " bytes is above the limit of " +
                   std::to_string(kMaxPngTextChunks) + " entries and " +
                   std::to_string(kMaxPngTextBytes) + " bytes");
  }

  const std::size_t w = std::size_t(image.width), h = std::size_t(image.height);
  bool alpha = !options.rgb;
  if (alpha) {
    alpha = false;
    for (std::size_t i = 3; i < image.pixels.size(); i += 4) alpha = alpha || image.pixels[i] != 255;
  }
  const std::size_t bpp = alpha ? 4 : 3, n = w * bpp;

  // Everything before the image data first, so that bad text fails before any work.
  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<std::uint8_t> ihdr;
  put_be32(ihdr, std::uint32_t(w));
  put_be32(ihdr, std::uint32_t(h));
  // Bit depth 8, colour type, compression 0, filter method 0, no interlace.
  ihdr.insert(ihdr.end(), {8, std::uint8_t(alpha ? 6 : 2), 0, 0, 0});
  put_chunk(png, "IHDR", ihdr.data(), ihdr.size());
  if (options.dpi > 0) {
    std::vector<std::uint8_t> phys;
    const auto per_metre = std::uint32_t(ppm + 0.5);
    put_be32(phys, per_metre);
    put_be32(phys, per_metre);
    phys.push_back(1);  // unit: metre
    put_chunk(png, "pHYs", phys.data(), phys.size());
  }
  for (const auto& [key, value] : options.text) put_text(png, key, value);

  // Filtered rows, each a type byte then n bytes; RGB rows are packed into `packed` first.
  // The buffers are kept per thread: fresh ones cost more in page faults and zeroing than the
  // filtering does.
  thread_local Scratch scratch;
  const struct Release {
    Scratch& s;
    ~Release() { s.release_if_large(); }
  } release{scratch};
  const std::size_t raw_size = h * (n + 1);
  scratch.raw.resize(std::max(scratch.raw.size(), raw_size));
  scratch.rows.resize(std::max(scratch.rows.size(), 7 * n));
  std::uint8_t* const zeros = scratch.rows.data();
  std::uint8_t* const packed = zeros + n;
  std::uint8_t* const candidates = packed + 2 * n;
  std::memset(zeros, 0, n);
  const std::uint8_t* above = zeros;
  for (std::size_t y = 0; y < h; ++y) {
    const std::uint8_t* src = image.pixels.data() + (options.bottom_up ? h - 1 - y : y) * w * 4;
    const std::uint8_t* row = src;
    if (!alpha) {
      std::uint8_t* dst = packed + (y % 2) * n;
      for (std::size_t i = 0; i < w; ++i) {
        dst[3 * i] = src[4 * i];
        dst[3 * i + 1] = src[4 * i + 1];
        dst[3 * i + 2] = src[4 * i + 2];
      }
      row = dst;
    }
    std::uint8_t* out = scratch.raw.data() + y * (n + 1);
    if (alpha) {
      filter_row<4>(filter, row, above, out, n, candidates);
    } else {
      filter_row<3>(filter, row, above, out, n, candidates);
    }
    above = row;
  }

  // One compressor per thread and level, kept: allocating one costs up to a few hundred KiB.
  thread_local std::array<std::unique_ptr<libdeflate_compressor, CompressorDeleter>, 13> compressors;
  const int level = deflate_level(options.compression);
  auto& compressor = compressors[std::size_t(level)];
  if (!compressor) compressor.reset(libdeflate_alloc_compressor(level));
  if (!compressor) throw PngError("out of memory for the compressor");
  const std::size_t bound = libdeflate_zlib_compress_bound(compressor.get(), raw_size);
  scratch.z.resize(std::max(scratch.z.size(), bound));
  const std::uint8_t* const z = scratch.z.data();
  const std::size_t z_size =
      libdeflate_zlib_compress(compressor.get(), scratch.raw.data(), raw_size, scratch.z.data(), bound);
  if (z_size == 0) throw PngError("compression failed");
  png.reserve(png.size() + z_size + (z_size / kMaxIdatChunk + 2) * 12);

  for (std::size_t at = 0; at < z_size; at += kMaxIdatChunk) {
    put_chunk(png, "IDAT", z + at, std::min(kMaxIdatChunk, z_size - at));
  }
  put_chunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace detail

std::vector<std::uint8_t> encode_png(const Rgba8& image, const PngOptions& options) {
  try {
    return detail::encode_png(image, options, detail::kDefaultRowFilter);
  } catch (const PngError& e) {
    throw PngError(std::string("cannot encode PNG: ") + e.what());
  }
}

}  // namespace cardan::image
