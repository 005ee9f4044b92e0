// Decoding for hashing. The SHA-256 covers the RGBA8 pixels (so it does not change with zlib,
// filters or metadata). The perceptual hashes start from the luma Pillow would compute from the
// same file: for every stored format that is L(RGBA8) (grey expands to equal R, G, B, for which
// the luma formula is exact, and 16-bit samples keep their high byte, as in Pillow), except
// 16-bit grey without alpha, which Pillow opens as mode "I" and converts to L by clipping the
// 16-bit value to 255.
#include "hash/hash_file.hpp"

#include "hash/imagehash.hpp"
#include "io/sha256.hpp"
#include "image/png.hpp"

namespace cardan::hash {
namespace {

bool is_pillow_mode_i(const image::PngFormat& format) {
  return format.color_type == 0 && format.bit_depth == 16;
}

}  // namespace

Gray8 pillow_luma(const std::filesystem::path& path, std::uint64_t max_pixels) {
  image::PngFormat format;
  image::Rgba8 rgba = image::read_png(path, max_pixels, format);
  if (is_pillow_mode_i(format)) return luma_from_gray16(image::read_png_gray16(path, max_pixels));
  return luma_from_rgba8(rgba);
}

namespace {

FileHashes hashes_of(const image::Rgba8& rgba, const Gray8& luma, int hash_size) {
  FileHashes h;
  h.width = rgba.width;
  h.height = rgba.height;
  h.sha256 = io::sha256_hex(rgba.pixels.data(), rgba.pixels.size());
  h.ahash = to_hex(average_hash(luma, hash_size));
  h.dhash = to_hex(dhash(luma, hash_size));
  h.phash = to_hex(phash(luma, hash_size));
  return h;
}

}  // namespace

FileHashes hash_rgba8(const image::Rgba8& image, int hash_size) {
  return hashes_of(image, luma_from_rgba8(image), hash_size);
}

FileHashes hash_png_file(const std::filesystem::path& path, int hash_size, std::uint64_t max_pixels) {
  image::PngFormat format;
  image::Rgba8 rgba = image::read_png(path, max_pixels, format);
  Gray8 luma = is_pillow_mode_i(format) ? luma_from_gray16(image::read_png_gray16(path, max_pixels))
                                        : luma_from_rgba8(rgba);
  FileHashes h = hashes_of(rgba, luma, hash_size);
  h.file = path.string();
  return h;
}

}  // namespace cardan::hash
