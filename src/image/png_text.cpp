// Reading the text chunks of a PNG: a walk over the chunks that reads only tEXt, zTXt and iTXt
// and seeks past all others, so the image data is never decompressed.
//
// Chunk layouts (PNG spec 11.3.4): tEXt = keyword NUL text (Latin-1); zTXt = keyword NUL method
// zlib-stream (Latin-1 once inflated); iTXt = keyword NUL flag method language NUL translated
// NUL text (UTF-8, a zlib stream when flag = 1). Keywords are 1 to 79 Latin-1 bytes.
//
// Bounds, all checked before allocating: a chunk's stored bytes count against the budget
// (max_bytes) before they are read; a compressed value is inflated into a buffer that starts
// small and doubles up to what is left of the budget (and never past deflate's 1032:1 ratio), so
// a zlib bomb stops at the budget; at most kMaxPngTextChunks text chunks. Every text chunk's CRC
// is checked, so a damaged value is an error rather than silently wrong text.
#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include <libdeflate.h>

#include "image/png.hpp"

namespace cardan::image {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
struct DecompressorDeleter {
  void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

std::uint32_t be32(const unsigned char* p) {
  return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | p[3];
}

// Latin-1 bytes to UTF-8.
std::string utf8_from_latin1(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (unsigned char c : s) {
    if (c < 0x80) {
      out += char(c);
    } else {
      out += char(0xC0 | c >> 6);
      out += char(0x80 | (c & 0x3F));
    }
  }
  return out;
}

}  // namespace

PngText read_png_text(const std::filesystem::path& path, std::size_t max_bytes) {
  const auto fail = [&](const std::string& why) -> void {
    throw PngError("cannot read PNG text of '" + path.string() + "': " + why);
  };
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) fail(std::string("cannot open: ") + std::strerror(errno));
  // Reads exactly n bytes or fails saying why.
  const auto read = [&](void* to, std::size_t n) {
    if (n > 0 && std::fread(to, 1, n, file.get()) != n) {
      fail(std::ferror(file.get()) ? std::string("cannot read: ") + std::strerror(errno)
                                   : std::string("file is truncated"));
    }
  };
  unsigned char head[8];
  const std::size_t got = std::fread(head, 1, 8, file.get());
  if (got < 8 && std::ferror(file.get())) fail(std::string("cannot read: ") + std::strerror(errno));
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (got == 0) fail("file is empty, not a PNG");
  if (got < 8 || std::memcmp(head, kSignature, 8) != 0) fail("not a PNG file (bad signature)");

  std::unique_ptr<libdeflate_decompressor, DecompressorDeleter> inflater;
  // Inflates a zlib stream into at most `limit` bytes.
  const auto inflate = [&](const char* in, std::size_t size, std::size_t limit, const char* type) {
    if (!inflater) inflater.reset(libdeflate_alloc_decompressor());
    if (!inflater) fail("out of memory for the decompressor");
    constexpr std::size_t kMaxRatio = 1032, kSlack = 64;
    const std::size_t ceiling = std::min(limit, size > (SIZE_MAX - kSlack) / kMaxRatio
                                                    ? limit : size * kMaxRatio + kSlack);
    // A plain array per attempt: a growing std::string or vector may allocate up to twice the
    // size asked for, past the limit.
    std::unique_ptr<char[]> out;
    for (std::size_t capacity = std::min(ceiling, 4 * size + 256);; capacity = std::min(ceiling, 2 * capacity)) {
      out.reset();
      out.reset(new char[capacity]);
      std::size_t produced = 0;
      const libdeflate_result r =
          libdeflate_zlib_decompress(inflater.get(), in, size, out.get(), capacity, &produced);
      if (r == LIBDEFLATE_SUCCESS) return std::string(out.get(), produced);
      if (r != LIBDEFLATE_INSUFFICIENT_SPACE) fail(std::string("corrupt compressed text in a ") + type + " chunk");
      if (capacity == ceiling) {
        fail(std::string("a ") + type + " chunk inflates to more than the " + std::to_string(limit) +
             " bytes left of the text limit of " + std::to_string(max_bytes) + " bytes");
      }
    }
  };

  PngText text;
  std::size_t used = 0;
  bool first = true;
  for (;;) {
    unsigned char chunk[8];
    read(chunk, 8);
    const std::uint32_t length = be32(chunk);
    const std::string type(reinterpret_cast<char*>(chunk + 4), 4);
    if (length > 0x7fffffffu) fail("chunk " + type + " has an invalid length");
    if (first && type != "IHDR") fail("the first chunk is " + type + ", not IHDR");
    first = false;
    if (type == "IEND") return text;
    if (type != "tEXt" && type != "zTXt" && type != "iTXt") {
      if (std::fseek(file.get(), long(length) + 4, SEEK_CUR) != 0) {
        fail(std::string("cannot read: ") + std::strerror(errno));
      }
      continue;
    }
    if (text.size() == kMaxPngTextChunks) {
      fail("more than " + std::to_string(kMaxPngTextChunks) + " text chunks");
    }
    if (length > max_bytes - used) {
      fail("a " + type + " chunk of " + std::to_string(length) + " bytes takes the text past the limit of " +
           std::to_string(max_bytes) + " bytes");
    }
    std::string data(length, '\0');
    read(data.data(), length);
    unsigned char crc[4];
    read(crc, 4);
    const std::uint32_t want = libdeflate_crc32(libdeflate_crc32(0, chunk + 4, 4), data.data(), length);
    if (be32(crc) != want) fail("CRC error in a " + type + " chunk");

    const std::size_t nul = data.find('\0');
    if (nul == std::string::npos || nul == 0 || nul > 79) {
      fail("a " + type + " chunk has no keyword of 1 to 79 bytes ended by NUL");
    }
    std::string keyword = data.substr(0, nul);
    std::string value;
    if (type == "tEXt") {
      used += length;
      value = utf8_from_latin1(data.substr(nul + 1));
    } else if (type == "zTXt") {
      if (nul + 1 >= data.size() || data[nul + 1] != 0) fail("a zTXt chunk has an unknown compression method");
      used += nul;
      const std::string latin1 = inflate(data.data() + nul + 2, data.size() - nul - 2, max_bytes - used, "zTXt");
      used += latin1.size();
      value = utf8_from_latin1(latin1);
    } else {
      // iTXt: flag, method, language NUL, translated keyword NUL, text.
      std::size_t at = nul + 1;
      if (at + 2 > data.size()) fail("an iTXt chunk is cut short");
      const int flag = std::uint8_t(data[at]), method = std::uint8_t(data[at + 1]);
      if (flag > 1 || (flag == 1 && method != 0)) fail("an iTXt chunk has an unknown compression flag or method");
      at += 2;
      for (int field = 0; field < 2; ++field) {
        const std::size_t end = data.find('\0', at);
        if (end == std::string::npos) fail("an iTXt chunk is cut short");
        at = end + 1;
      }
      if (flag == 1) {
        used += nul;
        value = inflate(data.data() + at, data.size() - at, max_bytes - used, "iTXt");
        used += value.size();
      } else {
        used += length;
        value = data.substr(at);
      }
    }
    text.emplace_back(utf8_from_latin1(keyword), std::move(value));
  }
}

}  // namespace cardan::image
