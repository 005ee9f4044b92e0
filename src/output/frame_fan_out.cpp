#include "output/frame_fan_out.hpp"

#include <algorithm>
#include <exception>
#include <stdexcept>

namespace cardan::output {

FrameFanOut::FrameFanOut(std::vector<render::FrameSink*> sinks) : sinks_(std::move(sinks)) {
  if (sinks_.empty()) throw std::logic_error("FrameFanOut: no sink");
}

bool FrameFanOut::has(std::int64_t frame) const {
  return std::all_of(sinks_.begin(), sinks_.end(), [&](const render::FrameSink* s) { return s->has(frame); });
}

image::Rgba8* FrameFanOut::acquire() { return sinks_.front()->acquire(); }

void FrameFanOut::submit(std::int64_t frame, image::Rgba8* pixels) {
  if (sinks_.front()->has(frame))
    throw std::logic_error("FrameFanOut: the first sink already has frame " + std::to_string(frame));
  for (std::size_t i = 1; i < sinks_.size(); ++i) {
    if (sinks_[i]->has(frame)) continue;
    image::Rgba8* copy = sinks_[i]->acquire();
    if (copy->pixels.size() != pixels->pixels.size()) throw std::logic_error("FrameFanOut: sinks of different frame sizes");
    std::copy(pixels->pixels.begin(), pixels->pixels.end(), copy->pixels.begin());
    sinks_[i]->submit(frame, copy);
  }
  sinks_.front()->submit(frame, pixels);
}

void FrameFanOut::finish() {
  std::exception_ptr first;
  for (render::FrameSink* s : sinks_) {
    try {
      s->finish();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

std::string FrameFanOut::summary() const {
  std::string s;
  for (const render::FrameSink* sink : sinks_) s += (s.empty() ? "" : "; ") + sink->summary();
  return s;
}

}  // namespace cardan::output
