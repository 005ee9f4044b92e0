#include "output/video_sink.hpp"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include "video/video_tags.hpp"

namespace cardan::output {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kBuffers = 3;

video::VideoOptions writer_options(int width, int height, double fps, const io::Provenance& provenance,
                                   const std::string& title, const VideoSinkOptions& options) {
  video::VideoOptions o;
  o.format = options.format;
  o.width = width;
  o.height = height;
  o.fps = fps;
  o.quality = options.quality;
  o.bottom_up = true;   // as the renderer reads frames back
  o.threads = options.encoder_threads;
  o.tags = video_tags(provenance, title);
  return o;
}

// Refuses an existing read-only file as io::AtomicFile does (a rename would replace it).
const std::filesystem::path& writable(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && ::access(path.c_str(), W_OK) != 0)
    throw std::runtime_error("cannot write " + path.string() + ": the file exists and is read-only (" +
                             std::strerror(errno) + "); it is left as it is: remove it, make it writable or "
                             "choose another output");
  return path;
}

// "12.3 KiB", "1.2 MiB".
std::string size_text(std::uint64_t bytes) {
  char s[32];
  const double b = static_cast<double>(bytes);
  if (b < 1024.0 * 1024.0) std::snprintf(s, sizeof s, "%.1f KiB", b / 1024.0);
  else std::snprintf(s, sizeof s, "%.1f MiB", b / (1024.0 * 1024.0));
  return s;
}

}  // namespace

VideoSink::VideoSink(std::filesystem::path path, int width, int height, double fps, const io::Provenance& provenance,
                     const std::string& title, const VideoSinkOptions& options)
    : path_(std::move(path)),
      writer_(writable(path_), writer_options(width, height, fps, provenance, title, options)),
      cleanup_(writer_.temporary()),
      buffers_(kBuffers) {
  for (image::Rgba8& b : buffers_) {
    b.width = width;
    b.height = height;
    b.pixels.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
    free_.push_back(&b);
  }
  worker_ = std::thread([this] { work(); });
}

VideoSink::~VideoSink() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

image::Rgba8* VideoSink::acquire() {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return !free_.empty() || error_; });
  if (error_) std::rethrow_exception(error_);
  image::Rgba8* b = free_.front();
  free_.pop_front();
  return b;
}

void VideoSink::submit(std::int64_t frame, image::Rgba8* pixels) {
  {
    std::lock_guard lock(mutex_);
    if (frame != next_)
      throw std::logic_error("video " + path_.string() + ": frame " + std::to_string(frame) + " submitted, expected " +
                             std::to_string(next_));
    ++next_;
    queue_.push_back(pixels);
  }
  cv_.notify_all();
}

void VideoSink::finish() {
  {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return (queue_.empty() && !busy_) || error_; });
    if (error_) std::rethrow_exception(error_);
  }
  writer_.finish();
  std::error_code ec;
  bytes_ = std::filesystem::file_size(path_, ec);
}

void VideoSink::work() {
  for (;;) {
    image::Rgba8* buffer;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;
      buffer = queue_.front();
      queue_.pop_front();
      busy_ = true;
    }
    const auto t0 = Clock::now();
    std::exception_ptr failure;
    try {
      writer_.write(*buffer);   // after a failure it only throws again: the first error is kept
    } catch (...) {
      failure = std::current_exception();
    }
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    {
      std::lock_guard lock(mutex_);
      busy_ = false;
      encode_seconds_ += dt;
      if (failure && !error_) error_ = failure;
      free_.push_back(buffer);
    }
    cv_.notify_all();
  }
}

std::string VideoSink::summary() const { return path_.string() + " (" + size_text(bytes_) + ")"; }

std::vector<std::pair<std::string, std::string>> video_tags(const io::Provenance& provenance, const std::string& title) {
  return {{"title", title}, {"comment", io::record_text(provenance)}};
}

std::optional<io::Provenance> video_provenance(const std::filesystem::path& path) {
  return io::from_record_text(video::tag_value(video::read_video_tags(path), "comment"));
}

bool looks_like_video(const std::string& head) {
  const bool mp4 = head.size() >= 8 && head.compare(4, 4, "ftyp") == 0;
  const bool matroska = head.rfind("\x1a\x45\xdf\xa3", 0) == 0;
  const bool gif = head.rfind("GIF87a", 0) == 0 || head.rfind("GIF89a", 0) == 0;
  return mp4 || matroska || gif;
}

}  // namespace cardan::output
