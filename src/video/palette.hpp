// A fixed palette for GIF frames: median cut of one frame, and ordered-dither mapping of any
// frame onto it (see palette.cpp for the algorithm and video_writer.hpp for the trade-off).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace cardan::video {

class Palette {
 public:
  static constexpr int kColours = 255;         // entries 0..254 are opaque colours
  static constexpr int kTransparent = 255;     // entry 255 is transparent, never used by map()

  // The median-cut palette of an RGBA8 frame (alpha ignored), top row first, `stride` bytes a row.
  static Palette from_frame(const std::uint8_t* rgba, int width, int height, std::ptrdiff_t stride);

  // Entries as FFmpeg's PAL8 palette wants them: 0xAARRGGBB in native byte order.
  const std::array<std::uint32_t, 256>& argb() const { return argb_; }

  // Maps one RGBA8 row (y is the row's place in the picture, for the dither pattern) to indices.
  void map_row(const std::uint8_t* rgba, int width, int y, std::uint8_t* out);

 private:
  std::array<std::uint32_t, 256> argb_{};
  int size_ = 0;                               // opaque entries in use (1..255)
  std::vector<std::uint8_t> cache_;            // nearest entry per 6-bit RGB cell; kTransparent: not yet known

  std::uint8_t nearest(int cell);
};

}  // namespace cardan::video
