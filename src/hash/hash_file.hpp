// Hashes of one PNG file: SHA-256 of its decoded pixels and imagehash-compatible perceptual hashes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "hash/pillow.hpp"

namespace cardan::hash {

struct FileHashes {
  std::string file;      // as given
  int width = 0;         // pixels
  int height = 0;        // pixels
  std::string sha256;    // of the RGBA8 pixels, top row first, alpha 255 where the file has none
  std::string ahash;     // str(imagehash.average_hash(Image.open(file), hash_size))
  std::string dhash;     // str(imagehash.dhash(...))
  std::string phash;     // str(imagehash.phash(...))
};

// Image.open(path).convert("L") as Pillow 9.4 does it for this file's stored format.
Gray8 pillow_luma(const std::filesystem::path& path, std::uint64_t max_pixels = 1ull << 28);

// Reads `path` and computes every hash; hash_size 8 gives 64-bit hashes, 16 gives 256-bit ones.
// Throws image::PngError (naming the file) for unreadable, truncated, non-PNG or oversized files.
FileHashes hash_png_file(const std::filesystem::path& path, int hash_size = 8,
                         std::uint64_t max_pixels = 1ull << 28);

}  // namespace cardan::hash
