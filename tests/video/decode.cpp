// Demux and decode with libavformat / libavcodec; see decode.hpp.
#include "decode.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

namespace cardan::video::test {
namespace {

std::string error_text(int err) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(err, text, sizeof text);
  return text;
}

std::string name_or(const char* name) { return name != nullptr ? name : "?"; }

std::uint8_t to_byte(double v) { return std::uint8_t(std::lround(std::clamp(v, 0.0, 255.0))); }

// yuv420p (BT.709, limited range) to RGBA8 by the textbook formulas.
void yuv420p_to_rgba(const AVFrame* f, image::Rgba8& out) {
  for (int y = 0; y < f->height; ++y) {
    const std::uint8_t* Y = f->data[0] + y * f->linesize[0];
    const std::uint8_t* U = f->data[1] + (y / 2) * f->linesize[1];
    const std::uint8_t* V = f->data[2] + (y / 2) * f->linesize[2];
    for (int x = 0; x < f->width; ++x) {
      const double yy = (Y[x] - 16) / 219.0, cb = (U[x / 2] - 128) / 224.0, cr = (V[x / 2] - 128) / 224.0;
      const double r = yy + 1.5748 * cr;
      const double b = yy + 1.8556 * cb;
      const double g = (yy - 0.2126 * r - 0.0722 * b) / 0.7152;
      std::uint8_t* p = &out.pixels[(std::size_t(y) * f->width + x) * 4];
      p[0] = to_byte(255 * r), p[1] = to_byte(255 * g), p[2] = to_byte(255 * b), p[3] = 255;
    }
  }
}

struct Demuxer {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  ~Demuxer() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    avformat_close_input(&format);
  }
};

}  // namespace

DecodedVideo decode_video(const std::filesystem::path& path,
                          const std::function<void(std::int64_t, const image::Rgba8&)>& on_frame) {
  auto fail = [&](const std::string& what, int err) -> void {
    throw std::runtime_error("cannot decode '" + path.string() + "': " + what + ": " + error_text(err));
  };
  Demuxer d;
  int err = avformat_open_input(&d.format, path.c_str(), nullptr, nullptr);
  if (err < 0) fail("open", err);
  err = avformat_find_stream_info(d.format, nullptr);
  if (err < 0) fail("stream info", err);
  const int index = av_find_best_stream(d.format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (index < 0) fail("no video stream", index);
  AVStream* st = d.format->streams[index];
  const AVCodec* decoder = avcodec_find_decoder(st->codecpar->codec_id);
  if (decoder == nullptr) fail("no decoder", AVERROR_DECODER_NOT_FOUND);
  d.codec = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(d.codec, st->codecpar);
  d.codec->thread_count = 1;
  err = avcodec_open2(d.codec, decoder, nullptr);
  if (err < 0) fail("open decoder", err);

  DecodedVideo v;
  v.container = d.format->iformat->name;
  v.codec = decoder->name;
  v.pixel_format = name_or(av_get_pix_fmt_name(AVPixelFormat(st->codecpar->format)));
  v.width = st->codecpar->width;
  v.height = st->codecpar->height;
  v.rate_num = st->avg_frame_rate.num;
  v.rate_den = st->avg_frame_rate.den;
  v.tb_num = st->time_base.num;
  v.tb_den = st->time_base.den;
  v.color_range = name_or(av_color_range_name(st->codecpar->color_range));
  v.color_primaries = name_or(av_color_primaries_name(st->codecpar->color_primaries));
  v.color_trc = name_or(av_color_transfer_name(st->codecpar->color_trc));
  v.color_space = name_or(av_color_space_name(st->codecpar->color_space));

  d.frame = av_frame_alloc();
  d.packet = av_packet_alloc();
  image::Rgba8 rgba;
  auto receive = [&]() {
    for (;;) {
      err = avcodec_receive_frame(d.codec, d.frame);
      if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
      if (err < 0) fail("decode", err);
      v.pts.push_back(d.frame->best_effort_timestamp);
      if (on_frame) {
        rgba.width = d.frame->width;
        rgba.height = d.frame->height;
        rgba.pixels.assign(std::size_t(rgba.width) * rgba.height * 4, 0);
        if (d.frame->format == AV_PIX_FMT_YUV420P) {
          yuv420p_to_rgba(d.frame, rgba);
        } else {
          d.sws = sws_getCachedContext(d.sws, d.frame->width, d.frame->height, AVPixelFormat(d.frame->format),
                                       d.frame->width, d.frame->height, AV_PIX_FMT_RGBA, SWS_POINT, nullptr, nullptr, nullptr);
          std::uint8_t* dst[1] = {rgba.pixels.data()};
          const int stride[1] = {rgba.width * 4};
          sws_scale(d.sws, d.frame->data, d.frame->linesize, 0, d.frame->height, dst, stride);
        }
        on_frame(v.frames, rgba);
      }
      ++v.frames;
      av_frame_unref(d.frame);
    }
  };
  while ((err = av_read_frame(d.format, d.packet)) >= 0) {
    if (d.packet->stream_index == index) {
      const int sent = avcodec_send_packet(d.codec, d.packet);
      if (sent < 0) fail("send packet", sent);
      receive();
    }
    av_packet_unref(d.packet);
  }
  if (err != AVERROR_EOF) fail("read", err);
  avcodec_send_packet(d.codec, nullptr);
  receive();
  return v;
}

double psnr(const image::Rgba8& a, const image::Rgba8& b) {
  double sum = 0;
  std::size_t n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double e = double(a.pixels[(std::size_t(y) * a.width + x) * 4 + c]) -
                         double(b.pixels[(std::size_t(y) * b.width + x) * 4 + c]);
        sum += e * e;
        ++n;
      }
  const double mse = sum / double(n);
  return mse == 0 ? 99.0 : 10 * std::log10(255.0 * 255.0 / mse);
}

}  // namespace cardan::video::test
