#include "output/png_sequence.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <system_error>

#include "io/atomic_file.hpp"
#include "io/format.hpp"
#include "io/system.hpp"
#include "image/png.hpp"

namespace cardan::output {

namespace {

using Clock = std::chrono::steady_clock;

// frame_NNNNNN.png -> NNNNNN, or -1.
std::int64_t frame_number(const std::string& name) {
  if (name.size() < 16 || name.rfind("frame_", 0) != 0 || name.substr(name.size() - 4) != ".png") return -1;
  const std::string digits = name.substr(6, name.size() - 10);
  if (digits.size() < 6 || digits.size() > 12 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  return std::stoll(digits);
}

}  // namespace

std::string frame_name(std::int64_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(i));
  return name;
}

io::Provenance frame_independent(io::Provenance p) {
  std::erase_if(p.fields, [](const auto& f) { return f.first == "frame" || f.first == "t"; });
  return p;
}

PngSequence::PngSequence(std::filesystem::path dir, int width, int height, std::int64_t count, io::Provenance provenance,
                         std::vector<double> times, const PngSequenceOptions& options)
    : dir_(std::move(dir)), width_(width), height_(height), count_(count), provenance_(std::move(provenance)), times_(std::move(times)),
      compression_(options.compression), keep_(static_cast<std::size_t>(count), 0) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create folder " + dir_.string() + ": " + ec.message());
  if (options.resume) check_existing(options);
  const int threads = std::max(1, options.threads);
  buffers_.resize(static_cast<std::size_t>(threads + 2));
  for (image::Rgba8& b : buffers_) {
    b.width = width;
    b.height = height;
    b.pixels.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
    free_.push_back(&b);
  }
  for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

PngSequence::~PngSequence() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void PngSequence::check_existing(const PngSequenceOptions& options) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir_, ec))
    if (io::is_temporary_name(entry.path().filename().string())) std::filesystem::remove(entry.path(), ec);
  const io::Provenance mine = frame_independent(provenance_);
  for (std::int64_t i = 0; i < count_; ++i) {
    const std::filesystem::path f = dir_ / frame_name(i);
    if (!std::filesystem::exists(f, ec)) continue;
    bool complete = false;
    io::Provenance theirs;
    try {
      const image::Rgba8 im = image::read_png(f);
      complete = im.width == width_ && im.height == height_;
      theirs = frame_independent(io::from_png_text_chunks(image::read_png_text(f)));
    } catch (const std::exception&) {
      complete = false;   // a truncated frame of an interrupted run: rendered again
    }
    if (!complete) {
      std::filesystem::remove(f, ec);
      continue;
    }
    const bool same = theirs.fingerprint == mine.fingerprint && theirs.version == mine.version &&
                      theirs.get("output") == mine.get("output");
    if (!same) {
      if (options.force) {
        keep_.assign(keep_.size(), 0);
        kept_ = 0;
        return;
      }
      std::string what;
      if (theirs.fingerprint.empty()) {
        what = "  it records no cardan provenance (an older cardan, or not a cardan frame)\n";
      } else {
        const auto diff = io::differences(theirs, mine);
        for (std::size_t k = 0; k < diff.size() && k < 12; ++k) what += "  " + diff[k] + "\n";
        if (diff.size() > 12) what += "  ... and " + std::to_string(diff.size() - 12) + " more\n";
      }
      throw std::runtime_error("--resume: " + f.string() + " was rendered from another scene or build than this run:\n" +
                               what + "  render --resume --force renders every frame again; or render into another --out");
    }
    keep_[static_cast<std::size_t>(i)] = 1;
    ++kept_;
  }
}

bool PngSequence::has(std::int64_t frame) const {
  return frame >= 0 && frame < count_ && keep_[static_cast<std::size_t>(frame)];
}

image::Rgba8* PngSequence::acquire() {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return !free_.empty() || error_; });
  if (error_) std::rethrow_exception(error_);
  image::Rgba8* b = free_.front();
  free_.pop_front();
  return b;
}

void PngSequence::submit(std::int64_t frame, image::Rgba8* pixels) {
  {
    std::lock_guard lock(mutex_);
    jobs_.push_back({pixels, frame});
  }
  cv_.notify_all();
}

void PngSequence::finish() {
  {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return (jobs_.empty() && busy_ == 0) || error_; });
    if (error_) std::rethrow_exception(error_);
  }
  // Frames of an earlier, longer render beyond this one's last.
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir_, ec))
    if (frame_number(entry.path().filename().string()) >= count_) std::filesystem::remove(entry.path(), ec);
}

void PngSequence::work() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
      if (jobs_.empty()) return;
      job = jobs_.front();
      jobs_.pop_front();
      ++busy_;
    }
    const auto t0 = Clock::now();
    std::exception_ptr failure;
    std::uint64_t size = 0;
    try {
      io::Provenance p = provenance_;
      p.set("frame", std::to_string(job.frame));
      p.set("t", format_number(times_.at(static_cast<std::size_t>(job.frame))));
      image::PngOptions o;
      o.compression = compression_;
      o.bottom_up = true;
      o.rgb = true;   // the renderer composites onto its opaque background
      o.text = io::png_text_chunks(p);
      const std::filesystem::path path = dir_ / frame_name(job.frame);
      image::write_png(path, *job.buffer, o);
      size = std::filesystem::file_size(path);
    } catch (...) {
      failure = std::current_exception();
    }
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    {
      std::lock_guard lock(mutex_);
      --busy_;
      encode_seconds_ += dt;
      bytes_ += size;
      if (failure && !error_) error_ = failure;
      free_.push_back(job.buffer);
    }
    cv_.notify_all();
  }
}

std::string PngSequence::summary() const {
  return std::to_string(count_) + " PNG frames -> " + dir_.string();
}

std::vector<std::filesystem::path> PngSequence::files() const {
  std::vector<std::filesystem::path> out;
  for (std::int64_t i = 0; i < count_; ++i) out.push_back(dir_ / frame_name(i));
  return out;
}

}  // namespace cardan::output
