// libFuzzer target: any bytes given to read_png / hash_png_file / read_png_text either decode or
// throw PngError, never crash, hang, leak or allocate beyond the limits. Seed corpus:
// tests/hash/fixtures/*.png (text_chunks_rgb_16x8.png has each kind of text chunk).
//   cardan_fuzz_png -max_total_time=60 -rss_limit_mb=1024 CORPUS_DIR tests/hash/fixtures
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>
#include <zlib.h>

#include "hash/hash_file.hpp"
#include "image/png.hpp"

// Rewrites every chunk's CRC so that mutations reach the decoder instead of failing the CRC check.
static void fix_crcs(std::vector<std::uint8_t>& b) {
  for (std::size_t at = 8; at + 12 <= b.size();) {
    std::uint64_t len = std::uint64_t(b[at]) << 24 | b[at + 1] << 16 | b[at + 2] << 8 | b[at + 3];
    if (at + 12 + len > b.size()) break;
    auto crc = std::uint32_t(crc32(0, b.data() + at + 4, uInt(len + 4)));
    for (int i = 0; i < 4; ++i) b[at + 8 + len + i] = std::uint8_t(crc >> (24 - 8 * i));
    at += 12 + len;
  }
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* input, std::size_t size) {
  std::vector<std::uint8_t> bytes(input, input + size);
  fix_crcs(bytes);
  const std::uint8_t* data = bytes.data();
  // read_png takes a path, so each input goes through a scratch file (in memory under /dev/shm).
  static const std::string path = (std::filesystem::exists("/dev/shm") ? std::string("/dev/shm")
                                                                        : std::filesystem::temp_directory_path().string()) +
                                  "/cardan_fuzz_png_" + std::to_string(::getpid()) + ".png";
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
    // 2^22 pixels keeps each run small; the size checks are the same at any limit.
    cardan::hash::FileHashes h = cardan::hash::hash_png_file(path, 8, 1u << 22);
    if (h.width <= 0 || h.height <= 0 || h.sha256.size() != 64 || h.phash.size() != 16) __builtin_trap();
  } catch (const cardan::image::PngError&) {
  }
  try {
    // A small text limit, so that the limit checks are reached often.
    constexpr std::size_t kLimit = 1u << 16;
    std::size_t bytes = 0;
    for (const auto& [key, value] : cardan::image::read_png_text(path, kLimit)) {
      if (key.empty() || key.size() > 2 * 79) __builtin_trap();
      bytes += key.size() + value.size();
    }
    // Latin-1 to UTF-8 at most doubles what the limit counts.
    if (bytes > 2 * kLimit) __builtin_trap();
  } catch (const cardan::image::PngError&) {
  }
  return 0;
}
