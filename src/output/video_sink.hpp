// The video frame sink: an animation streamed into one video::VideoWriter (mp4, webm or gif,
// video/video_writer.hpp) on a worker thread of its own, while the GL thread renders the next
// frame: out/<scene>/<output>.<ext>.
//
// A video is one stream, so its frames are encoded in order on one thread; the sink holds three
// frame buffers, allocated once (one being rendered into, one waiting, one being encoded), and
// the renderer waits for a free one, so memory is bounded whatever the length: the buffers, the
// encoder's look-ahead and the muxer's index. The encoder runs `encoder_threads` threads of its
// own (x264's frame threads, VP9's tile columns); it is a fixed number, not --threads, because
// mp4 bytes depend on it: the same scene gives the same file on any machine and any --threads.
//
// The file is always written whole: render --resume keeps PNG frames, never part of a video. It
// appears under its name only when finish() succeeds; until then it is a temporary beside it,
// removed on failure, on destruction without finish() and on SIGINT/SIGTERM. An existing file
// that is read-only is refused, as io::AtomicFile refuses one.
//
// Provenance: the container's tags hold the run's record: "title" is "<scene>/<output>",
// "comment" the record as text (io::record_text: cardan version, scene, fingerprint, output,
// resolved lines), read back by video_provenance() and `cardan info FILE.mp4`.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/provenance.hpp"
#include "render/frame_sink.hpp"
#include "video/video_writer.hpp"

namespace cardan::output {

struct VideoSinkOptions {
  video::VideoFormat format = video::VideoFormat::mp4;
  int quality = -1;          // CRF; -1: the format's default (video::default_quality)
  int encoder_threads = 2;   // the encoder's own threads (the mp4 bytes depend on it)
};

class VideoSink final : public render::FrameSink {
 public:
  // Opens the encoder and the temporary file (errors name the file, before any frame renders).
  VideoSink(std::filesystem::path path, int width, int height, double fps, const io::Provenance& provenance,
            const std::string& title, const VideoSinkOptions& options);
  ~VideoSink() override;

  image::Rgba8* acquire() override;
  // Frames must come in order 0, 1, 2, ... (a video has no gaps); anything else is a logic error.
  void submit(std::int64_t frame, image::Rgba8* pixels) override;
  void finish() override;
  std::string summary() const override;

  const std::filesystem::path& path() const { return path_; }
  double encode_seconds() const { return encode_seconds_; }  // on the worker thread
  std::uint64_t bytes() const { return bytes_; }             // the file's size, after finish()

 private:
  void work();

  std::filesystem::path path_;
  video::VideoWriter writer_;
  io::InterruptCleanup cleanup_;
  std::vector<image::Rgba8> buffers_;
  std::deque<image::Rgba8*> free_, queue_;
  std::int64_t next_ = 0;
  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false, busy_ = false;
  std::exception_ptr error_;
  double encode_seconds_ = 0;
  std::uint64_t bytes_ = 0;
};

// The container tags of a run's video: title and the record (see above).
std::vector<std::pair<std::string, std::string>> video_tags(const io::Provenance& provenance, const std::string& title);

// The record of a video file cardan wrote, from its "comment" tag; nullopt when it has none.
// Throws (naming the file) when libavformat cannot open it.
std::optional<io::Provenance> video_provenance(const std::filesystem::path& path);

// Whether the file starts like an mp4, webm or gif (its first bytes, not its name).
bool looks_like_video(const std::string& head);

}  // namespace cardan::output
