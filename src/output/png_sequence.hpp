// The PNG-sequence frame sink: <dir>/frame_<i, 6 digits>.png, each encoded on a worker thread
// while the next frames render, written under a temporary name and renamed, opaque (RGB: what the
// renderer showed), with the run's provenance in its text chunks (and the frame's number and time).
//
// The sink holds `threads + 2` frame buffers, allocated once: the renderer takes a free buffer,
// reads the frame into it and queues it; a worker encodes it and hands the buffer back. Memory is
// bounded by the buffers whatever the animation's length, and each frame is encoded on its own,
// so the bytes do not depend on which worker took it.
//
// Resume (render --resume): frames already there are kept when they decode fully and record the
// same cardan version and scene fingerprint as this run; a frame that records anything else stops
// the render, naming what differs (--force renders every frame again instead). Temporaries of an
// interrupted run are removed, and so are frames beyond the last one of a longer, earlier render.
#pragma once

#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <condition_variable>
#include <string>
#include <thread>
#include <vector>

#include "io/provenance.hpp"
#include "render/frame_sink.hpp"

namespace cardan::output {

struct PngSequenceOptions {
  int threads = 2;          // encoding threads (>= 1)
  int compression = 1;      // 0..9
  bool resume = false;
  bool force = false;       // with resume: frames of another scene or build are rendered again, not refused
};

class PngSequence final : public render::FrameSink {
 public:
  PngSequence(std::filesystem::path dir, int width, int height, std::int64_t count, io::Provenance provenance,
              std::vector<double> times, const PngSequenceOptions& options);
  ~PngSequence() override;

  bool has(std::int64_t frame) const override;
  image::Rgba8* acquire() override;
  void submit(std::int64_t frame, image::Rgba8* pixels) override;
  void finish() override;
  std::string summary() const override;

  std::int64_t kept() const { return kept_; }
  double encode_seconds() const { return encode_seconds_; }   // summed over the workers
  std::uint64_t bytes() const { return bytes_; }
  // Every frame of the sequence, in order.
  std::vector<std::filesystem::path> files() const;

 private:
  struct Job {
    image::Rgba8* buffer;
    std::int64_t frame;
  };
  void work();
  void check_existing(const PngSequenceOptions& options);

  std::filesystem::path dir_;
  int width_, height_;
  std::int64_t count_;
  io::Provenance provenance_;
  std::vector<double> times_;
  int compression_;
  std::vector<char> keep_;
  std::int64_t kept_ = 0;
  std::vector<image::Rgba8> buffers_;
  std::deque<image::Rgba8*> free_;
  std::deque<Job> jobs_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  int busy_ = 0;
  std::exception_ptr error_;
  double encode_seconds_ = 0;
  std::uint64_t bytes_ = 0;
};

// The file name of frame i: frame_000000.png.
std::string frame_name(std::int64_t i);

// The frame's record minus what differs from frame to frame (its number and time).
io::Provenance frame_independent(io::Provenance p);

}  // namespace cardan::output
