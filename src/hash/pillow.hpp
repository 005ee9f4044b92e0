// The two Pillow (9.4) operations imagehash relies on, reproduced exactly:
// Image.convert("L") and Image.resize(size, LANCZOS) on an "L" image.
#pragma once

#include <cstdint>
#include <vector>

#include "image/png.hpp"

namespace cardan::hash {

// An 8-bit single-channel image, row-major, top row first (Pillow mode "L").
struct Gray8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
};

// Pillow's RGB(A) -> L: L = (19595 R + 38470 G + 7471 B + 0x8000) >> 16; alpha is ignored.
Gray8 luma_from_rgba8(const image::Rgba8& image);

// Pillow's I -> L for a 16-bit grey PNG (mode "I"): each sample clipped to 0..255.
Gray8 luma_from_gray16(const image::Gray16& image);

// Pillow's Image.resize((width, height), Image.LANCZOS) of an "L" image, bit for bit.
Gray8 resize_lanczos(const Gray8& in, int width, int height);

}  // namespace cardan::hash
