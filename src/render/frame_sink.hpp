// Where rendered frames go: a PNG sequence, a video (src/output). The renderer asks the sink for a
// buffer, reads a frame into it and submits it; the sink writes it (on threads of its own) and
// hands the buffer back, so memory is bounded by the sink's buffers whatever the length.
#pragma once

#include <cstdint>
#include <string>

#include "image/png.hpp"

namespace cardan::render {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Whether frame i is already written and kept (render --resume): it is only posed, for the trails.
  virtual bool has(std::int64_t frame) const { return frame < 0; }
  // A free width x height buffer (waits for one); rethrows a writer's failure.
  virtual image::Rgba8* acquire() = 0;
  // Frame i, pixels bottom row first (as read back); the sink owns the buffer until it is free again.
  virtual void submit(std::int64_t frame, image::Rgba8* pixels) = 0;
  // Waits until everything submitted is written and completes the output; rethrows failures.
  virtual void finish() = 0;
  // One line on what was written ("301 PNG frames -> out/x/y", "out/x/y.mp4 (12.3 MiB)").
  virtual std::string summary() const = 0;
};

}  // namespace cardan::render
