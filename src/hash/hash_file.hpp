// Hashes of one PNG file: SHA-256 of its decoded pixels and imagehash-compatible perceptual hashes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "hash/pillow.hpp"
#include "image/png.hpp"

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

// Every hash of an in-memory RGBA8 image, equal to hash_png_file of that image written by
// image::write_png (which stores 8-bit RGB or RGBA); `file` is left empty.
FileHashes hash_rgba8(const image::Rgba8& image, int hash_size = 8);

// Reads `path` and computes every hash; hash_size 8 gives 64-bit hashes, 16 gives 256-bit ones.
// Throws image::PngError (naming the file) for unreadable, truncated, non-PNG or oversized files.
FileHashes hash_png_file(const std::filesystem::path& path, int hash_size = 8,
                         std::uint64_t max_pixels = 1ull << 28);

}  // namespace cardan::hash
