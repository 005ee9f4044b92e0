// Internals of the PNG encoder shared with its benchmark (src/image/png_bench.cpp): the row
// filter strategies and the compression level mapping. Not part of the public API.
#pragma once

#include <cstdint>
#include <vector>

#include "image/png.hpp"

namespace cardan::image::detail {

// How each row is filtered before compression (PNG filter method 0).
enum class RowFilter {
  none,      // type 0 on every row
  sub,       // type 1: minus the pixel to the left
  up,        // type 2: minus the pixel above
  average,   // type 3: minus the mean of left and above
  paeth,     // type 4: minus the Paeth predictor
  adaptive,  // per row, the type with the smallest sum of |signed byte| (libpng's heuristic)
};

// The filter encode_png uses (see png_encode.cpp for the measurements behind it).
inline constexpr RowFilter kDefaultRowFilter = RowFilter::none;

// libdeflate's level (0..12) for PngOptions::compression (0..9).
int deflate_level(int compression);

// encode_png with a chosen filter; throws PngError with the bare cause (no file name).
std::vector<std::uint8_t> encode_png(const Rgba8& image, const PngOptions& options, RowFilter filter);

}  // namespace cardan::image::detail
