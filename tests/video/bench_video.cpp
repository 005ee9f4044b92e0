// Encoding benchmark (not a test): N frames of render-like content (synthetic.hpp) written as one
// video with VideoWriter, against the same frames written as a PNG sequence with
// image::write_png (compression 1) on one thread. Wall time and the process's CPU time (every
// thread), median of R runs, interleaved (video, PNGs, video, ...) so both see the same load on a
// shared machine, where CPU time is the steadier figure.
//
//   cardan_bench_video [--frames 601] [--runs 3] [--width 1280] [--height 720] [--fps 30]
//                      [--format mp4|webm|gif] [--quality CRF] [--threads 1] [--out DIR]
//
// The files go to a folder of their own under --out (default: the temporary folder), removed at
// the end. The frames are made before timing: one 2 s swing of 60 distinct frames, repeated, so the
// timed loops do nothing but encode and write (the frame maker is far slower than either).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <time.h>
#include <unistd.h>

#include "decode.hpp"
#include "image/png.hpp"
#include "synthetic.hpp"
#include "video/video_writer.hpp"

namespace fs = std::filesystem;
using namespace cardan;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of the whole process (every thread: the encoder's too), s.
double cpu_seconds() {
  timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

[[noreturn]] void usage(const char* bad) {
  std::fprintf(stderr, "cardan_bench_video: bad argument '%s'\nusage: cardan_bench_video [--frames N] [--runs R] "
                       "[--width W] [--height H] [--fps F] [--format mp4|webm|gif] [--quality CRF] [--threads T] [--out DIR]\n", bad);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 601, runs = 3, width = 1280, height = 720, threads = 1, quality = -1;
  double fps = 30;
  video::VideoFormat format = video::VideoFormat::mp4;
  fs::path parent = fs::temp_directory_path();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage(argv[i]);
    const char* v = argv[++i];
    try {
      if (a == "--frames") frames = std::stoi(v);
      else if (a == "--runs") runs = std::stoi(v);
      else if (a == "--width") width = std::stoi(v);
      else if (a == "--height") height = std::stoi(v);
      else if (a == "--fps") fps = std::stod(v);
      else if (a == "--threads") threads = std::stoi(v);
      else if (a == "--quality") quality = std::stoi(v);
      else if (a == "--format") format = video::parse_video_format(v);
      else if (a == "--out") parent = v;
      else usage(argv[i - 1]);
    } catch (const std::exception&) {
      usage(v);
    }
  }
  if (frames < 1 || runs < 1) usage("--frames/--runs");

  constexpr int kDistinct = 60;
  std::vector<image::Rgba8> ring;
  for (int k = 0; k < std::min(frames, kDistinct); ++k)
    ring.push_back(video::test::synthetic_frame(width, height, k, kDistinct));

  const fs::path out = parent / ("cardan_bench_video-" + std::to_string(::getpid()));   // removed at the end
  fs::create_directories(out / "png");
  const fs::path video_path = out / (std::string("bench.") + video::format_name(format));
  video::VideoOptions options;
  options.format = format;
  options.width = width;
  options.height = height;
  options.fps = fps;
  options.quality = quality;
  options.threads = threads;

  std::vector<double> video_s, png_s, video_cpu, png_cpu;
  std::uintmax_t png_bytes = 0;
  try {
    for (int run = 0; run < runs; ++run) {
      auto t0 = std::chrono::steady_clock::now();
      double c0 = cpu_seconds();
      {
        video::VideoWriter writer(video_path, options);
        for (int i = 0; i < frames; ++i) writer.write(ring[i % ring.size()]);
        writer.finish();
      }
      video_s.push_back(seconds_since(t0));
      video_cpu.push_back(cpu_seconds() - c0);

      t0 = std::chrono::steady_clock::now();
      c0 = cpu_seconds();
      for (int i = 0; i < frames; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06d.png", i);
        image::write_png(out / "png" / name, ring[i % ring.size()], image::PngOptions{0, 1, false});
      }
      png_s.push_back(seconds_since(t0));
      png_cpu.push_back(cpu_seconds() - c0);
      std::printf("run %d: %s %.2f s (CPU %.2f s), PNGs %.2f s (CPU %.2f s)\n", run + 1, video::format_name(format),
                  video_s.back(), video_cpu.back(), png_s.back(), png_cpu.back());
      std::fflush(stdout);
    }
    png_bytes = 0;
    for (const auto& e : fs::directory_iterator(out / "png")) png_bytes += e.file_size();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cardan_bench_video: %s\n", e.what());
    std::error_code ec;
    fs::remove_all(out, ec);
    return 1;
  }

  const video::test::DecodedVideo decoded = video::test::decode_video(video_path);
  const double v = median(video_s), p = median(png_s), vc = median(video_cpu), pc = median(png_cpu);
  const std::uintmax_t video_bytes = fs::file_size(video_path);
  const int crf = quality == -1 ? video::default_quality(format) : quality;
  std::printf("%d frames %dx%d at %g fps, %s%s, %d encoder thread%s (median of %d runs)\n", frames, width, height, fps,
              video::format_name(format), crf < 0 ? "" : (" CRF " + std::to_string(crf)).c_str(), threads,
              threads == 1 ? "" : "s", runs);
  std::printf("  video: %.2f s, %.2f ms/frame, CPU %.2f ms/frame, %.2f MB (%s %s %dx%d, %lld frames decoded)\n", v,
              1e3 * v / frames, 1e3 * vc / frames, video_bytes / 1e6, decoded.codec.c_str(), decoded.pixel_format.c_str(), decoded.width, decoded.height,
              static_cast<long long>(decoded.frames));
  std::printf("  PNGs:  %.2f s, %.2f ms/frame, CPU %.2f ms/frame, %.2f MB (write_png, compression 1, one thread)\n", p,
              1e3 * p / frames, 1e3 * pc / frames, png_bytes / 1e6);
  std::printf("  video / PNG: wall time %.2f, CPU time %.2f, size %.4f\n", v / p, vc / pc, double(video_bytes) / double(png_bytes));
  fs::remove_all(out);
  return decoded.frames == frames ? 0 : 1;
}
