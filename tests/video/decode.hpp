// Reads a video file back with libavformat and libavcodec, for the tests and the benchmark:
// what the container and the decoder say, and every decoded frame as RGBA8.
//
// Y'CbCr frames are turned into RGB here, by the BT.709 limited-range formulas written out
// (not by libswscale, which the writer uses), with each chroma sample spread over its 2x2 luma
// block; other pixel formats (the GIF decoder's) are already RGB and are only repacked.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "image/png.hpp"

namespace cardan::video::test {

struct DecodedVideo {
  std::string container;            // libavformat's name of the format, e.g. "mov,mp4,m4a,3gp,3g2,mj2"
  std::string codec;                // e.g. "h264", "vp9", "gif"
  std::string pixel_format;         // e.g. "yuv420p"
  int width = 0, height = 0;        // stored size
  int rate_num = 0, rate_den = 0;   // the stream's average frame rate
  int tb_num = 0, tb_den = 1;       // the stream's time base
  std::string color_range, color_primaries, color_trc, color_space;  // libavutil's names
  std::int64_t frames = 0;          // frames decoded
  std::vector<std::int64_t> pts;    // presentation time of each frame, in the time base
};

// Decodes `path`, calling `on_frame(index, rgba)` with each frame (top row first, stored size);
// throws std::runtime_error naming the file on any error.
DecodedVideo decode_video(const std::filesystem::path& path,
                          const std::function<void(std::int64_t, const image::Rgba8&)>& on_frame = {});

// PSNR in dB over the RGB channels of the top-left a.width x a.height pixels of both images.
double psnr(const image::Rgba8& a, const image::Rgba8& b);

}  // namespace cardan::video::test
