// VideoWriter on FFmpeg: libswscale converts each RGBA8 frame (or the GIF palette maps it), the
// encoder (libavcodec) is fed frame by frame with pts = frame number in a time base of 1/fps, and
// every packet it returns is rescaled to the muxer's time base and written at once (libavformat).
// So memory holds one frame, the encoder's look-ahead and the muxer's index, whatever the length.
//
// RGB to Y'CbCr (BT.709, limited range, from full-range sRGB values R', G', B' in 0..1):
//   Y' = 0.2126 R' + 0.7152 G' + 0.0722 B',  Cb = (B' - Y') / 1.8556,  Cr = (R' - Y') / 1.5748
//   stored as Y = 16 + 219 Y', Cb = 128 + 224 Cb, Cr = 128 + 224 Cr (8 bits)
// done by swscale with bicubic chroma decimation and its accurate rounding; the same coefficients
// and range are written as the stream's colour metadata, which is what players read.
//
// Byte-identical reruns: the muxer and encoder are in bit-exact mode (no library version strings,
// no creation time, no random Matroska segment id); x264 is deterministic for a fixed thread count
// (its default, without --non-deterministic); libvpx and the GIF encoder are deterministic.
//
// FFmpeg's error details come from its log (ffmpeg_log.hpp).
//
// GIF comment: FFmpeg's GIF muxer writes no metadata, so finish() inserts the "comment" tag as a
// Comment Extension (0x21 0xFE, sub-blocks of at most 255 bytes, a zero-length terminator) after
// the header, the logical screen descriptor (13 bytes) and the global colour table (3 * 2^(n+1)
// bytes when flag 0x80 of byte 10 is set, n its low 3 bits), where the GIF demuxer reads it.
#include "video/video_writer.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/opt.h>
#include <libavutil/rational.h>
#include <libswscale/swscale.h>
}

#include "video/ffmpeg_log.hpp"
#include "video/palette.hpp"

namespace cardan::video {
namespace {

using detail::av_message;

std::string quoted(const std::filesystem::path& path) {
  std::string q(1, '\'');
  q += path.string();
  q += '\'';
  return q;
}

struct FormatInfo {
  const char* muxer;                // libavformat short name
  const char* encoder;              // libavcodec encoder name
  int max_quality;                  // CRF range 0..max
  int default_quality;
};

FormatInfo info(VideoFormat format) {
  switch (format) {
    case VideoFormat::mp4: return {"mp4", "libx264", 51, 20};
    case VideoFormat::webm: return {"webm", "libvpx-vp9", 63, 31};
    case VideoFormat::gif: return {"gif", "gif", -1, -1};
  }
  return {"mp4", "libx264", 51, 20};
}

std::atomic<unsigned> temp_counter{0};

// The Comment Extension blocks of `text` (see the top of this file).
std::string gif_comment_block(const std::string& text) {
  std::string block = "\x21\xfe";
  for (std::size_t at = 0; at < text.size(); at += 255) {
    const std::size_t n = std::min<std::size_t>(255, text.size() - at);
    block += static_cast<char>(n);
    block.append(text, at, n);
  }
  block += '\0';
  return block;
}

// Inserts `block` after the global colour table of the GIF file at `path`, moving the rest of
// the file up by its size in place, 1 MiB at a time from the end; returns an error text or "".
std::string insert_after_gif_palette(const std::filesystem::path& path, const std::string& block) {
  const int fd = ::open(path.c_str(), O_RDWR);
  if (fd < 0) return std::string("cannot reopen it: ") + std::strerror(errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  unsigned char head[13];
  if (::fstat(fd, &st) != 0 || ::pread(fd, head, sizeof head, 0) != ssize_t(sizeof head) ||
      std::memcmp(head, "GIF8", 4) != 0)
    return "the encoder wrote no GIF header";
  const off_t at = 13 + ((head[10] & 0x80) ? 3 << ((head[10] & 7) + 1) : 0);
  const off_t shift = static_cast<off_t>(block.size());
  std::vector<char> buffer(std::size_t(1) << 20);
  for (off_t end = st.st_size; end > at;) {
    const off_t n = std::min<off_t>(static_cast<off_t>(buffer.size()), end - at);
    const off_t from = end - n;
    if (::pread(fd, buffer.data(), std::size_t(n), from) != ssize_t(n) ||
        ::pwrite(fd, buffer.data(), std::size_t(n), from + shift) != ssize_t(n))
      return std::string("moving its frames up failed: ") + std::strerror(errno);
    end = from;
  }
  if (::pwrite(fd, block.data(), block.size(), at) != ssize_t(block.size()))
    return std::string("writing the comment failed: ") + std::strerror(errno);
  return "";
}

}  // namespace

const char* format_name(VideoFormat format) { return info(format).muxer; }

VideoFormat parse_video_format(std::string_view name) {
  for (VideoFormat f : {VideoFormat::mp4, VideoFormat::webm, VideoFormat::gif})
    if (name == format_name(f)) return f;
  throw VideoError("unknown video format '" + std::string(name) + "': expected mp4, webm or gif");
}

VideoFormat video_format_from_path(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  for (VideoFormat f : {VideoFormat::mp4, VideoFormat::webm, VideoFormat::gif})
    if (ext == std::string(".") + format_name(f)) return f;
  throw VideoError("cannot tell the video format of " + quoted(path) +
                   ": the name should end in .mp4, .webm or .gif");
}

int default_quality(VideoFormat format) { return info(format).default_quality; }

FrameRate frame_rate(double fps) {
  if (!(fps > 0 && fps <= 1000))
    throw VideoError("video frame rate " + std::to_string(fps) + " is out of range: expected 0 < fps <= 1000");
  const AVRational q = av_d2q(fps, 100000);
  return {q.num, q.den};
}

struct VideoWriter::Impl {
  std::filesystem::path path, temp;
  VideoOptions options;
  FrameRate rate;
  int coded_width = 0, coded_height = 0;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  std::optional<Palette> palette;
  std::string gif_comment;          // the "comment" tag of a GIF, inserted by finish()
  std::int64_t frames = 0;
  bool failed = false, finished = false;

  ~Impl() {
    release();
    if (!finished && !temp.empty()) {
      std::error_code ec;
      std::filesystem::remove(temp, ec);
    }
  }

  // Frees every FFmpeg object; closes the temporary file (without an index if not finished).
  void release() {
    sws_freeContext(sws);
    sws = nullptr;
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr) {
      if (format->pb != nullptr) avio_closep(&format->pb);
      avformat_free_context(format);
      format = nullptr;
    }
  }

  // Marks the writer failed, removes the temporary and throws naming the file.
  [[noreturn]] void fail(const std::string& what) {
    failed = true;
    release();
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw VideoError("cannot write video " + quoted(path) + ": " + what);
  }
  [[noreturn]] void fail(const std::string& what, int err) { fail(what + ": " + av_message(err)); }

  void check_options() {
    const VideoOptions& o = options;
    auto bad = [&](const std::string& what) {
      throw VideoError("cannot write video " + quoted(path) + ": " + what);
    };
    if (o.width < 1 || o.width > 16384 || o.height < 1 || o.height > 16384)
      bad("size " + std::to_string(o.width) + "x" + std::to_string(o.height) + " is out of range 1..16384");
    try {
      rate = frame_rate(o.fps);
    } catch (const VideoError& e) {
      bad(e.what());
    }
    if (o.format == VideoFormat::gif && o.fps > 50)
      bad("GIF frame rate " + std::to_string(o.fps) +
          " is above 50: GIF delays are in 1/100 s and browsers show delays under 2/100 s as 1/10 s");
    const int max_q = info(o.format).max_quality;
    if (o.format != VideoFormat::gif && o.quality != -1 && (o.quality < 0 || o.quality > max_q))
      bad("quality (CRF) " + std::to_string(o.quality) + " is out of range 0.." + std::to_string(max_q) +
          " for " + format_name(o.format) + " (-1: the default, " + std::to_string(info(o.format).default_quality) + ")");
    if (o.threads < 1 || o.threads > 64) bad("threads " + std::to_string(o.threads) + " is out of range 1..64");
  }

  // Codec options of each format: constant quality, speed, colour metadata, threads.
  AVDictionary* configure_codec() {
    const VideoOptions& o = options;
    codec->width = coded_width;
    codec->height = coded_height;
    codec->time_base = AVRational{rate.den, rate.num};
    codec->framerate = AVRational{rate.num, rate.den};
    codec->sample_aspect_ratio = AVRational{1, 1};
    codec->thread_count = o.threads;
    codec->flags |= AV_CODEC_FLAG_BITEXACT;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* opts = nullptr;
    if (o.format == VideoFormat::gif) {
      codec->pix_fmt = AV_PIX_FMT_PAL8;
      return opts;
    }
    codec->pix_fmt = AV_PIX_FMT_YUV420P;
    codec->color_range = AVCOL_RANGE_MPEG;
    codec->color_primaries = AVCOL_PRI_BT709;
    codec->color_trc = AVCOL_TRC_IEC61966_2_1;
    codec->colorspace = AVCOL_SPC_BT709;
    codec->chroma_sample_location = AVCHROMA_LOC_LEFT;
    codec->bit_rate = 0;                       // constant quality, no bitrate target
    const int crf = o.quality == -1 ? info(o.format).default_quality : o.quality;
    av_dict_set_int(&opts, "crf", crf, 0);
    if (o.format == VideoFormat::mp4) {
      // veryfast: at 1280x720 it costs what write_png at level 1 does (superfast is no faster
      // here, files 2.8 times larger; faster costs 1.6 times more for 3% smaller files).
      av_dict_set(&opts, "preset", "veryfast", 0);
      // No macroblock tree: x264's mbtree reads memory it never wrote (the bytes came out
      // different with MALLOC_PERTURB_=1 and =165 at 641x361, 160x96, 64x48, and from one file
      // to the next in one process). Without it the bytes are a function of the frames.
      // It made files of mostly still frames smaller (0.17 MB against 0.38 MB for
      // cardan_bench_video's 120 frames at 1280x720), but a file must be the same bytes each time.
      av_dict_set(&opts, "x264-params", "mbtree=0", 0);
    } else {
      // Real-time mode at speed 6: at 1280x720 about 23 ms a frame, 3 times faster than the
      // "good" mode at speed 4 for files 1.45 times larger at the same PSNR.
      av_dict_set(&opts, "deadline", "realtime", 0);
      av_dict_set_int(&opts, "cpu-used", 6, 0);
      // Threads then work on tile columns only, which leaves the bytes independent of their
      // number; row-mt's row threads change them.
      av_dict_set_int(&opts, "row-mt", 0, 0);
    }
    return opts;
  }

  void open() {
    detail::install_log_callback();
    detail::clear_log();
    check_options();
    const VideoOptions& o = options;
    const bool even = o.format == VideoFormat::mp4;
    coded_width = even ? (o.width + 1) / 2 * 2 : o.width;
    coded_height = even ? (o.height + 1) / 2 * 2 : o.height;

    const std::filesystem::path dir = path.parent_path();
    if (!dir.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      if (ec)
        throw VideoError("cannot write video " + quoted(path) + ": cannot create folder " + quoted(dir) + ": " +
                         ec.message());
    }
    temp = path;
    temp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(temp_counter++) + "." + format_name(o.format);

    const FormatInfo fi = info(o.format);
    int err = avformat_alloc_output_context2(&format, nullptr, fi.muxer, temp.c_str());
    if (err < 0) fail(std::string("no ") + fi.muxer + " muxer in libavformat", err);
    format->flags |= AVFMT_FLAG_BITEXACT;
    const AVCodec* encoder = avcodec_find_encoder_by_name(fi.encoder);
    if (encoder == nullptr) fail(std::string("libavcodec has no ") + fi.encoder + " encoder");
    codec = avcodec_alloc_context3(encoder);
    if (codec == nullptr) fail("out of memory", AVERROR(ENOMEM));
    AVDictionary* opts = configure_codec();
    err = avcodec_open2(codec, encoder, &opts);
    const AVDictionaryEntry* unused = av_dict_get(opts, "", nullptr, AV_DICT_IGNORE_SUFFIX);
    const std::string unused_key = unused != nullptr ? unused->key : "";
    av_dict_free(&opts);
    if (err < 0) fail(std::string("cannot open the ") + fi.encoder + " encoder", err);
    if (!unused_key.empty()) fail(std::string("the ") + fi.encoder + " encoder has no option '" + unused_key + "'");

    stream = avformat_new_stream(format, nullptr);
    if (stream == nullptr) fail("out of memory", AVERROR(ENOMEM));
    err = avcodec_parameters_from_context(stream->codecpar, codec);
    if (err < 0) fail("cannot set the stream parameters", err);
    stream->time_base = codec->time_base;
    stream->avg_frame_rate = codec->framerate;
    stream->sample_aspect_ratio = codec->sample_aspect_ratio;

    err = avio_open(&format->pb, temp.c_str(), AVIO_FLAG_WRITE);
    if (err < 0) fail("cannot create " + quoted(temp), err);
    for (const auto& [key, value] : o.tags) {
      if (o.format != VideoFormat::gif) av_dict_set(&format->metadata, key.c_str(), value.c_str(), 0);
      else if (key == "comment") gif_comment = value;
    }
    AVDictionary* mux = nullptr;
    if (o.format == VideoFormat::mp4) av_dict_set(&mux, "movflags", "+faststart", 0);
    err = avformat_write_header(format, &mux);
    av_dict_free(&mux);
    if (err < 0) fail("cannot write the file header", err);

    frame = av_frame_alloc();
    packet = av_packet_alloc();
    if (frame == nullptr || packet == nullptr) fail("out of memory", AVERROR(ENOMEM));
    frame->format = codec->pix_fmt;
    frame->width = coded_width;
    frame->height = coded_height;
    frame->color_range = codec->color_range;
    frame->color_primaries = codec->color_primaries;
    frame->color_trc = codec->color_trc;
    frame->colorspace = codec->colorspace;
    frame->chroma_location = codec->chroma_sample_location;
    err = av_frame_get_buffer(frame, 0);
    if (err < 0) fail("cannot allocate a frame", err);

    if (o.format != VideoFormat::gif) {
      // Bit-exact: the same Y'CbCr whichever SIMD the CPU has, so the bytes do not change with the machine.
      sws = sws_getContext(o.width, o.height, AV_PIX_FMT_RGBA, o.width, o.height, AV_PIX_FMT_YUV420P,
                           SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INP | SWS_BITEXACT, nullptr, nullptr, nullptr);
      if (sws == nullptr) fail("libswscale cannot convert RGBA to yuv420p at this size");
      const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
      if (sws_setColorspaceDetails(sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16) < 0)
        fail("libswscale refused the BT.709 limited-range conversion");
    }
  }

  // Writes every packet the encoder has ready (all of them after a flush).
  void drain() {
    for (;;) {
      int err = avcodec_receive_packet(codec, packet);
      if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
      if (err < 0) fail("encoding failed", err);
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      err = av_interleaved_write_frame(format, packet);
      if (err < 0) fail("writing " + quoted(temp) + " failed", err);
    }
  }

  // Fills the frame's planes from RGBA8 rows (first row at `rgba`, `stride` bytes apart).
  void convert(const std::uint8_t* rgba, std::ptrdiff_t stride) {
    const int w = options.width, h = options.height;
    if (palette == std::nullopt) palette = Palette::from_frame(rgba, w, h, stride);
    if (sws == nullptr) {
      for (int y = 0; y < h; ++y) palette->map_row(rgba + y * stride, w, y, frame->data[0] + y * frame->linesize[0]);
      std::memcpy(frame->data[1], palette->argb().data(), AVPALETTE_SIZE);
      return;
    }
    const int src_stride[1] = {int(stride)};
    sws_scale(sws, &rgba, src_stride, 0, h, frame->data, frame->linesize);
    // Odd sizes: the padding column and row repeat the edge (chroma planes are ceil(w / 2) wide
    // already, so only luma needs it).
    std::uint8_t* luma = frame->data[0];
    const int ls = frame->linesize[0];
    if (coded_width > w)
      for (int y = 0; y < h; ++y) luma[y * ls + w] = luma[y * ls + w - 1];
    if (coded_height > h) std::memcpy(luma + h * ls, luma + (h - 1) * ls, coded_width);
  }

  // Throws once the writer has failed or finished.
  void check_usable() const {
    if (failed || finished)
      throw VideoError("cannot write video " + quoted(path) + ": the writer has " + (failed ? "failed" : "finished"));
  }

  void write(const image::Rgba8& image) {
    check_usable();
    const VideoOptions& o = options;
    if (image.width != o.width || image.height != o.height || image.pixels.size() != std::size_t(o.width) * o.height * 4)
      fail("frame " + std::to_string(frames) + " is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
           ", expected " + std::to_string(o.width) + "x" + std::to_string(o.height));
    int err = av_frame_make_writable(frame);
    if (err < 0) fail("cannot allocate a frame", err);
    const std::ptrdiff_t row = std::ptrdiff_t(o.width) * 4;
    const std::uint8_t* first = image.pixels.data();
    if (o.bottom_up) convert(first + (o.height - 1) * row, -row);
    else convert(first, row);
    frame->pts = frames;
    err = avcodec_send_frame(codec, frame);
    if (err < 0) fail("encoding frame " + std::to_string(frames) + " failed", err);
    ++frames;
    drain();
  }

  void finish() {
    check_usable();
    if (frames == 0) fail("no frame was written");
    int err = avcodec_send_frame(codec, nullptr);
    if (err < 0) fail("flushing the encoder failed", err);
    drain();
    err = av_write_trailer(format);
    if (err < 0) fail("writing the end of " + quoted(temp) + " failed", err);
    err = avio_closep(&format->pb);
    if (err < 0) fail("writing " + quoted(temp) + " failed", err);
    release();
    if (!gif_comment.empty())
      if (const std::string e = insert_after_gif_palette(temp, gif_comment_block(gif_comment)); !e.empty())
        fail("adding the comment to " + quoted(temp) + ": " + e);
    std::error_code ec;
    std::filesystem::rename(temp, path, ec);
    if (ec) fail("cannot rename " + quoted(temp) + " to it: " + ec.message());
    finished = true;
  }
};

VideoWriter::VideoWriter(std::filesystem::path path, const VideoOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->path = std::move(path);
  impl_->options = options;
  impl_->open();
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::write(const image::Rgba8& frame) { impl_->write(frame); }
void VideoWriter::finish() { impl_->finish(); }
const std::filesystem::path& VideoWriter::path() const { return impl_->path; }
const std::filesystem::path& VideoWriter::temporary() const { return impl_->temp; }
std::int64_t VideoWriter::frames() const { return impl_->frames; }
int VideoWriter::coded_width() const { return impl_->coded_width; }
int VideoWriter::coded_height() const { return impl_->coded_height; }

}  // namespace cardan::video
