// Frames to several sinks at once: the PNG sequence and the videos of one animation, rendered once.
//
// Each sink keeps its own buffers, threads and pace. The renderer reads a frame into a buffer of
// the first sink; submit() copies it into a buffer of every other sink that needs the frame, then
// hands the original to the first. Why copies rather than one buffer shared by all: a shared
// buffer would need every sink to report when it is done with a frame it does not own (a
// reference count in each sink), and the renderer could reuse it only once the slowest sink had
// encoded it, which would tie the PNG workers to the video's one thread. A copy of a 1280x720
// frame is 3.7 MB, a fraction of a millisecond against the tens of milliseconds of rendering it.
//
// has(i) is whether every sink has frame i (render --resume: a kept PNG frame is still rendered
// when a video needs it, and then not handed to the PNG sequence again). The first sink must take
// every frame (a video, whose has() is always false): its buffer is the one the renderer fills.
#pragma once

#include <vector>

#include "render/frame_sink.hpp"

namespace cardan::output {

class FrameFanOut final : public render::FrameSink {
 public:
  // The sinks, the one that takes every frame first; they must outlive the fan-out.
  explicit FrameFanOut(std::vector<render::FrameSink*> sinks);

  bool has(std::int64_t frame) const override;
  image::Rgba8* acquire() override;
  void submit(std::int64_t frame, image::Rgba8* pixels) override;
  // Finishes every sink, even after one failed; rethrows the first failure.
  void finish() override;
  std::string summary() const override;

 private:
  std::vector<render::FrameSink*> sinks_;
};

}  // namespace cardan::output
