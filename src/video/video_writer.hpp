// Animations as video files, encoded in-process with FFmpeg's libraries (libavcodec,
// libavformat, libswscale, libavutil): frames go to the encoder as they are written, so memory
// does not grow with the length, and the file appears under its name only when finish() succeeds.
//
//   format  codec (library)        stored as                            quality = CRF
//   mp4     H.264 (libx264)        yuv420p, BT.709, limited range,      0..51, default 20
//                                  moov first (+faststart)
//   webm    VP9 (libvpx-vp9)       yuv420p, BT.709, limited range       0..63, default 31
//   gif     GIF (FFmpeg's)         one global 255-colour palette        ignored
//
// Lower CRF is better and bigger. mp4 CRF 0 is lossless, but needs the High 4:4:4 Predictive
// profile, which browsers do not play; 18..23 is what slides and web pages want.
//
// Colour. Frames are sRGB (the renderer's output). mp4 and webm store Y'CbCr with the BT.709
// matrix in limited ("TV", 16..235 / 16..240) range, the range every player and browser assumes,
// at every size (no BT.601 for small frames: the matrix is written into the stream, so players
// need not guess from the size). The stream is tagged: primaries BT.709 (the same as sRGB's),
// matrix BT.709, range limited, transfer IEC 61966-2-1 (sRGB), chroma sited left (MPEG-2).
// Alpha is dropped: none of the three formats is written with transparency.
//
// Sizes. H.264 in 4:2:0 needs even sizes: an odd width or height is padded by one column or row
// at the right or bottom that repeats the edge pixels (no black line when a player scales), and
// the stream stores the padded size (coded_width(), coded_height()). VP9 and GIF store any size.
//
// Frame rate. fps is turned into the nearest fraction with a denominator up to 100000
// (frame_rate()): 30 -> 30/1, 29.97 -> 2997/100, 12.5 -> 25/2, 30000/1001.0 -> 30000/1001. mp4
// stores it exactly (timestamps are frame numbers in 1/fps). WebM stores milliseconds (the
// format's fixed clock): each frame's time is rounded to 1 ms, never accumulated, and the exact
// frame duration is written as the track's default duration. GIF stores delays in 1/100 s: each
// frame's time is rounded to 1/100 s, so 30 fps alternates delays of 3 and 4 (the average is
// exact); fps above 50 is refused, since browsers show delays under 2/100 s as 1/10 s.
//
// GIF palette. One palette of 255 colours, median cut of the first frame (so colours that only
// appear later are drawn with the nearest of them), plus one transparent entry that lets FFmpeg's
// encoder leave unchanged pixels out of later frames. Pixels are mapped with an 8x8 ordered
// (Bayer) dither: it hides the banding of gradients, and unlike error diffusion the pattern stays
// put from frame to frame, so still areas stay still and compress. The cost, on the test
// animation (640x360, 60 frames): 37 dB PSNR against 38 for mp4 at CRF 20 (whose loss is mostly
// the halved chroma resolution at sharp coloured edges), but a file 5 times the mp4's, and
// visible dots in smooth gradients.
//
// Speed (cardan_bench_video: 1280x720 render-like frames, one thread): mp4 costs what
// image::write_png at level 1 does for the same frames (about 9 ms of CPU a frame each on the
// 2-core machine) for files 11 times smaller (24 with the macroblock tree, below); webm about
// 11 ms, gif about 7 ms. The encoder's threads help mp4 (frame threads) and webm (threads share
// out VP9 tile columns, each at least 256 pixels wide: up to 4 at 1280 wide) when a core is free.
//
// Determinism. The same frames, options and thread count give the same bytes on every run (no
// dates, no random ids: the muxer and encoder run in bit-exact mode, swscale too, so its output
// does not depend on the CPU's SIMD). mp4 bytes change with the thread count (x264's frame
// threads see less of the frames they refer to; the first frame decodes the same), so keep
// `threads` fixed where hashes of the file are kept; webm and gif bytes do not depend on it.
// x264 runs without its macroblock tree (mbtree=0): with it, the bytes depended on what the heap
// held before (different files from one run to the next in one process at 641x361, 160x96,
// 64x48), which is more than a hash can live with; the cost is larger files of still scenes.
//
// Tags. VideoOptions::tags go into the container (read back by read_video_tags, video_tags.hpp):
// mp4 keeps the keys of its iTunes-style list (title, comment, description, ...; other keys are
// dropped by the muxer), webm every key (Matroska tags), gif only "comment", written as a GIF
// comment extension right after the global palette (after the encoder has finished: the rest of
// the file is moved up in place, a block at a time).
//
// Files. The file is written to "<path>.tmp-<pid>-<n>.<ext>" in the same folder (missing
// folders are created) and renamed over `path` by finish(); a writer destroyed without finish(),
// or after an error, removes its temporary and leaves an existing file at `path` as it was.
// Errors are VideoError, naming the file and FFmpeg's own message. FFmpeg's log is not printed:
// the writer installs a log callback (for the whole process) that keeps each thread's last error
// line for the next VideoError.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "image/png.hpp"

namespace cardan::video {

enum class VideoFormat { mp4, webm, gif };

class VideoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "mp4", "webm" or "gif" (also the file extension of each format).
const char* format_name(VideoFormat format);

// The format named "mp4", "webm" or "gif"; throws VideoError listing the choices otherwise.
VideoFormat parse_video_format(std::string_view name);

// The format of a file name's extension (.mp4, .webm, .gif, any case); throws VideoError naming
// the file otherwise.
VideoFormat video_format_from_path(const std::filesystem::path& path);

// The CRF used when VideoOptions::quality is -1: 20 for mp4, 31 for webm, -1 for gif.
int default_quality(VideoFormat format);

struct FrameRate {
  int num = 0, den = 1;             // frames per second = num / den
};

// fps as the nearest fraction with den <= 100000 (see above); throws VideoError unless
// 0 < fps <= 1000.
FrameRate frame_rate(double fps);

struct VideoOptions {
  VideoFormat format = VideoFormat::mp4;
  int width = 0, height = 0;        // pixels of the frames passed to write(), 1 .. 16384
  double fps = 30;                  // frames per second (non-integer allowed, e.g. 29.97, 12.5)
  int quality = -1;                 // CRF (see the table above); -1: default_quality(format)
  bool bottom_up = false;           // frames are bottom row first, as glReadPixels returns them
  int threads = 1;                  // encoder threads, 1 .. 64 (the bytes depend on it for mp4)
  std::vector<std::pair<std::string, std::string>> tags;   // container tags (see "Tags" above)
};

class VideoWriter {
 public:
  // Checks the options, opens the encoder and the temporary file; throws VideoError naming
  // `path` (bad options, unknown codec, a folder that cannot be made or written).
  VideoWriter(std::filesystem::path path, const VideoOptions& options);
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  // Without a successful finish(): stops the encoder and removes the temporary.
  ~VideoWriter();

  // Converts and encodes one frame (width x height RGBA8, rows as options.bottom_up says); the
  // encoder keeps only a bounded number of frames (its look-ahead). Throws VideoError for a frame
  // of another size or an encoder or write error; after any error the writer only cleans up.
  void write(const image::Rgba8& frame);

  // Flushes the encoder, writes the index, renames the temporary to `path`; throws VideoError
  // (and removes the temporary) on failure or when no frame was written.
  void finish();

  const std::filesystem::path& path() const;
  // The temporary the file is written to until finish() renames it (for interrupt cleanup).
  const std::filesystem::path& temporary() const;
  std::int64_t frames() const;      // frames written so far
  int coded_width() const;          // the stored size: width, or width + 1 for odd mp4 widths
  int coded_height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cardan::video
