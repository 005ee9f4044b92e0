// VideoWriter: what it writes, read back with libavformat / libavcodec (and ffprobe), against the
// synthetic source frames; reruns, bottom-up input, bad options, unwritable and full outputs.
#include <catch2/catch.hpp>

#include <malloc.h>
#include <sys/resource.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>

#include "decode.hpp"
#include "synthetic.hpp"
#include "video/video_tags.hpp"
#include "video/video_writer.hpp"

#include "work_dir.hpp"

namespace fs = std::filesystem;
using namespace cardan;
using video::VideoFormat;
using video::VideoOptions;
using video::VideoWriter;

namespace {

constexpr int kFrames = 60;

fs::path work_dir(const std::string& name) { return cardan::testing::work_dir("cardan_video_test", name); }

// The source frames of one size, made once.
const std::vector<image::Rgba8>& source(int width, int height) {
  static std::map<std::pair<int, int>, std::vector<image::Rgba8>> cache;
  auto& frames = cache[{width, height}];
  if (frames.empty())
    for (int i = 0; i < kFrames; ++i) frames.push_back(video::test::synthetic_frame(width, height, i, kFrames));
  return frames;
}

VideoOptions options(VideoFormat format, int width, int height, double fps = 30) {
  VideoOptions o;
  o.format = format;
  o.width = width;
  o.height = height;
  o.fps = fps;
  return o;
}

void write_video(const fs::path& path, const VideoOptions& o) {
  VideoWriter writer(path, o);
  for (const image::Rgba8& frame : source(o.width, o.height)) writer.write(frame);
  writer.finish();
}

std::string bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// "" when the two files have the same bytes, else where they part (a binary dump tells nothing).
std::string difference(const fs::path& a, const fs::path& b) {
  const std::string x = bytes(a), y = bytes(b);
  if (x == y) return "";
  std::size_t k = 0;
  while (k < x.size() && k < y.size() && x[k] == y[k]) ++k;
  return a.filename().string() + " (" + std::to_string(x.size()) + " bytes) and " + b.filename().string() + " (" +
         std::to_string(y.size()) + " bytes) first differ at byte " + std::to_string(k);
}

// Files under `dir` whose name holds ".tmp-" (left-over temporaries).
int temporaries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) ++n;
  return n;
}

struct RoundTrip {
  video::test::DecodedVideo info;
  double psnr0 = 0, psnr_min = 0;     // frame 0, and the worst frame
  double pad_step = 0;                // mean |last column - the one before| of decoded frame 0 (odd widths)
  std::uintmax_t size = 0;
};

// Decodes `path` and compares every frame with its source frame.
RoundTrip read_back(const fs::path& path, int width, int height) {
  RoundTrip r;
  r.psnr_min = 1e9;
  const auto& src = source(width, height);
  r.info = video::test::decode_video(path, [&](std::int64_t i, const image::Rgba8& rgba) {
    REQUIRE(i < kFrames);
    const double p = video::test::psnr(src[i], rgba);
    if (i == 0) {
      r.psnr0 = p;
      if (rgba.width > width) {
        double sum = 0;
        for (int y = 0; y < height; ++y)
          for (int c = 0; c < 3; ++c)
            sum += std::abs(rgba.pixels[(std::size_t(y) * rgba.width + width) * 4 + c] -
                            rgba.pixels[(std::size_t(y) * rgba.width + width - 1) * 4 + c]);
        r.pad_step = sum / (3.0 * height);
      }
    }
    r.psnr_min = std::min(r.psnr_min, p);
  });
  r.size = fs::file_size(path);
  return r;
}

void report(const char* what, const RoundTrip& r) {
  std::printf("video: %-16s %s %s %dx%d %s rate %d/%d, %lld frames, %ju bytes, PSNR frame 0 %.2f dB, worst %.2f dB\n",
              what, r.info.codec.c_str(), r.info.pixel_format.c_str(), r.info.width, r.info.height,
              r.info.color_space.c_str(), r.info.rate_num, r.info.rate_den, static_cast<long long>(r.info.frames),
              r.size, r.psnr0, r.psnr_min);
}

// Every frame's time, in the stream's time base, is frame i / fps rounded to that base, or
// (`exact`) is i / fps exactly: pts tb_num / tb_den = i den / num in integers.
void check_times(const video::test::DecodedVideo& v, double fps, bool exact = false) {
  const video::FrameRate q = video::frame_rate(fps);
  REQUIRE(v.pts.size() == std::size_t(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    const double ticks = double(i) * q.den / q.num * v.tb_den / v.tb_num;
    INFO("frame " << i << " pts " << v.pts[i] << " in " << v.tb_num << "/" << v.tb_den << ", i / fps is " << ticks);
    if (exact) CHECK(v.pts[i] * v.tb_num * q.num == std::int64_t(i) * q.den * v.tb_den);
    else CHECK(std::abs(double(v.pts[i]) - ticks) <= 0.5 + 1e-9);
  }
}

}  // namespace

TEST_CASE("frame_rate: the exact fraction of common rates", "[video]") {
  auto q = [](double fps) { const auto r = video::frame_rate(fps); return std::to_string(r.num) + "/" + std::to_string(r.den); };
  CHECK(q(30) == "30/1");
  CHECK(q(29.97) == "2997/100");
  CHECK(q(12.5) == "25/2");
  CHECK(q(30000.0 / 1001) == "30000/1001");
  CHECK(q(24000.0 / 1001) == "24000/1001");
  CHECK(q(60) == "60/1");
  CHECK_THROWS_AS(video::frame_rate(0), video::VideoError);
  CHECK_THROWS_AS(video::frame_rate(-1), video::VideoError);
  CHECK_THROWS_AS(video::frame_rate(std::nan("")), video::VideoError);
  CHECK_THROWS_AS(video::frame_rate(1e4), video::VideoError);
}

TEST_CASE("video formats by name and by extension", "[video]") {
  CHECK(video::parse_video_format("webm") == VideoFormat::webm);
  CHECK(video::video_format_from_path("a/b.MP4") == VideoFormat::mp4);
  CHECK(video::video_format_from_path("x.gif") == VideoFormat::gif);
  CHECK_THROWS_WITH(video::parse_video_format("avi"), Catch::Contains("mp4, webm or gif"));
  CHECK_THROWS_WITH(video::video_format_from_path("out/x.mov"), Catch::Contains("out/x.mov"));
}

TEST_CASE("mp4: H.264 yuv420p, BT.709 limited range, exact frame rate, PSNR >= 35 dB", "[video]") {
  const fs::path dir = work_dir("mp4");
  for (auto [w, h, fps] : {std::tuple{640, 360, 30.0}, std::tuple{641, 361, 29.97}}) {
    const fs::path path = dir / ("a_" + std::to_string(w) + ".mp4");
    write_video(path, options(VideoFormat::mp4, w, h, fps));
    const RoundTrip r = read_back(path, w, h);
    report((std::to_string(w) + "x" + std::to_string(h) + " mp4").c_str(), r);
    const video::FrameRate q = video::frame_rate(fps);
    CHECK(r.info.codec == "h264");
    CHECK(r.info.pixel_format == "yuv420p");
    CHECK(r.info.width == (w + 1) / 2 * 2);
    CHECK(r.info.height == (h + 1) / 2 * 2);
    CHECK(r.info.frames == kFrames);
    CHECK(r.info.rate_num * std::int64_t(q.den) == r.info.rate_den * std::int64_t(q.num));
    CHECK(r.info.color_range == "tv");
    CHECK(r.info.color_space == "bt709");
    CHECK(r.info.color_primaries == "bt709");
    CHECK(r.info.color_trc == "iec61966-2-1");
    check_times(r.info, fps, true);
    CHECK(r.psnr0 >= 35);
    CHECK(r.psnr_min >= 35);
    if (w % 2 == 1) CHECK(r.pad_step < 4);   // the edge repeated: black would step by about 100
  }
  CHECK(temporaries(dir) == 0);
}

TEST_CASE("webm: VP9 yuv420p, any size, frame times to the millisecond", "[video]") {
  const fs::path dir = work_dir("webm");
  for (auto [w, h, fps] : {std::tuple{640, 360, 30.0}, std::tuple{641, 361, 12.5}}) {
    const fs::path path = dir / ("a_" + std::to_string(w) + ".webm");
    write_video(path, options(VideoFormat::webm, w, h, fps));
    const RoundTrip r = read_back(path, w, h);
    report((std::to_string(w) + "x" + std::to_string(h) + " webm").c_str(), r);
    CHECK(r.info.codec.find("vp9") != std::string::npos);
    CHECK(r.info.pixel_format == "yuv420p");
    CHECK(r.info.width == w);
    CHECK(r.info.height == h);
    CHECK(r.info.frames == kFrames);
    CHECK(double(r.info.rate_num) / r.info.rate_den == Approx(fps).epsilon(1e-6));
    CHECK(r.info.color_range == "tv");
    CHECK(r.info.color_space == "bt709");
    CHECK(r.info.color_primaries == "bt709");
    CHECK(r.info.color_trc == "iec61966-2-1");
    check_times(r.info, fps);
    CHECK(r.psnr0 >= 35);
    CHECK(r.psnr_min >= 33);
  }
  CHECK(temporaries(dir) == 0);
}

TEST_CASE("gif: one palette, every frame, delays in 1/100 s", "[video]") {
  const fs::path dir = work_dir("gif");
  for (auto [w, h, fps] : {std::tuple{640, 360, 25.0}, std::tuple{641, 361, 30.0}}) {
    const fs::path path = dir / ("a_" + std::to_string(w) + ".gif");
    write_video(path, options(VideoFormat::gif, w, h, fps));
    const RoundTrip r = read_back(path, w, h);
    report((std::to_string(w) + "x" + std::to_string(h) + " gif").c_str(), r);
    CHECK(r.info.codec == "gif");
    CHECK(r.info.width == w);
    CHECK(r.info.height == h);
    CHECK(r.info.frames == kFrames);
    check_times(r.info, fps);
    // 255 colours with an ordered dither: far below H.264, but every frame (the later ones are
    // only the changed pixels over the earlier ones) must come back as the picture.
    CHECK(r.psnr0 >= 28);
    CHECK(r.psnr_min >= 26);
  }
  CHECK(temporaries(dir) == 0);
}

TEST_CASE("colours: flat patches come back within 2 levels (BT.709, limited range, as tagged)", "[video]") {
  // Black, white, the primaries, yellow and two greys: a wrong matrix (BT.601) moves the
  // saturated ones by 5 to 30 levels, a wrong range every grey by up to 16.
  const int patches[8][3] = {{0, 0, 0}, {255, 255, 255}, {255, 0, 0}, {0, 255, 0},
                             {0, 0, 255}, {255, 255, 0}, {64, 64, 64}, {192, 192, 192}};
  image::Rgba8 frame{320, 240, std::vector<std::uint8_t>(320 * 240 * 4)};
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const int* c = patches[(y / 120) * 4 + x / 80];
      std::uint8_t* p = &frame.pixels[(std::size_t(y) * 320 + x) * 4];
      p[0] = std::uint8_t(c[0]), p[1] = std::uint8_t(c[1]), p[2] = std::uint8_t(c[2]), p[3] = 255;
    }
  const fs::path dir = work_dir("colours");
  for (VideoFormat f : {VideoFormat::mp4, VideoFormat::webm, VideoFormat::gif}) {
    const fs::path path = dir / (std::string("patches.") + video::format_name(f));
    {
      VideoWriter writer(path, options(f, 320, 240));
      for (int i = 0; i < 5; ++i) writer.write(frame);
      writer.finish();
    }
    video::test::decode_video(path, [&](std::int64_t i, const image::Rgba8& rgba) {
      if (i != 0) return;
      for (int k = 0; k < 8; ++k) {
        const int x0 = (k % 4) * 80 + 30, y0 = (k / 4) * 120 + 50;   // the patch's middle 20x20
        for (int c = 0; c < 3; ++c) {
          double sum = 0;
          for (int y = y0; y < y0 + 20; ++y)
            for (int x = x0; x < x0 + 20; ++x) sum += rgba.pixels[(std::size_t(y) * rgba.width + x) * 4 + c];
          INFO(video::format_name(f) << " patch " << k << " channel " << c);
          CHECK(std::abs(sum / 400 - patches[k][c]) <= 2);
        }
      }
    });
  }
}

// Writes `format` twice with 1 and twice with 2 threads, and once from bottom-up frames; checks
// reruns and bottom-up input give the same bytes. Returns whether 1 and 2 threads gave the same.
bool check_reruns(VideoFormat format, const fs::path& dir) {
  const std::string ext = video::format_name(format);
  auto name = [&](std::string run, int threads) {
    run += std::to_string(threads);
    run += '.';
    return dir / (run += ext);
  };
  for (int threads : {1, 2}) {
    VideoOptions o = options(format, 641, 361);
    o.threads = threads;
    write_video(name("a", threads), o);
    write_video(name("b", threads), o);
    INFO(ext << " threads " << threads);
    CHECK(difference(name("a", threads), name("b", threads)) == "");
  }
  VideoOptions o = options(format, 641, 361);
  o.bottom_up = true;
  {
    VideoWriter writer(name("c", 1), o);
    for (const image::Rgba8& frame : source(o.width, o.height)) {
      image::Rgba8 flipped = frame;
      const std::size_t row = std::size_t(frame.width) * 4;
      for (int y = 0; y < frame.height; ++y)
        std::copy_n(&frame.pixels[y * row], row, &flipped.pixels[(frame.height - 1 - y) * row]);
      writer.write(flipped);
    }
    writer.finish();
  }
  CHECK(difference(name("a", 1), name("c", 1)) == "");
  const bool same = bytes(name("a", 1)) == bytes(name("a", 2));
  std::printf("video: %s, 1 and 2 threads: %s\n", ext.c_str(), same ? "same bytes" : "different bytes");
  return same;
}

TEST_CASE("mp4: a rerun writes the same bytes, bottom-up frames the same file", "[video]") {
  const fs::path dir = work_dir("rerun_mp4");
  check_reruns(VideoFormat::mp4, dir);
  // x264's frame threads change the bytes (so no check that 1 and 2 threads agree), but the
  // first (intra) frame decodes alike.
  std::vector<image::Rgba8> first(2);
  for (int t : {1, 2})
    video::test::decode_video(dir / ("a" + std::to_string(t) + ".mp4"), [&](std::int64_t i, const image::Rgba8& rgba) {
      if (i == 0) first[t - 1] = rgba;
    });
  CHECK(first[0].pixels == first[1].pixels);
}

// What the heap held before must not reach the file. glibc fills each block it hands out with
// the perturbation byte (mallopt M_PERTURB, as MALLOC_PERTURB_ does): with x264's macroblock tree
// on, 641x361 and 64x48 came out different under 1 and 165. A sanitizer's allocator has no
// perturbation (its mallopt returns 0): the test then says so and checks nothing.
TEST_CASE("mp4: the bytes do not depend on what the memory held before", "[video]") {
  struct Unperturb {
    ~Unperturb() { mallopt(M_PERTURB, 0); }
  } unperturb;
  if (mallopt(M_PERTURB, 0) != 1) {
    WARN("this allocator has no M_PERTURB (a sanitizer build?): not checked");
    return;
  }
  const fs::path dir = work_dir("perturb_mp4");
  for (auto [w, h] : {std::pair{641, 361}, std::pair{64, 48}}) {
    std::string first;
    for (int perturb : {1, 165}) {
      const fs::path path = dir / (std::to_string(w) + "x" + std::to_string(h) + "_" + std::to_string(perturb) + ".mp4");
      REQUIRE(mallopt(M_PERTURB, perturb) == 1);
      write_video(path, options(VideoFormat::mp4, w, h));
      mallopt(M_PERTURB, 0);
      INFO(w << "x" << h << ", perturbation " << perturb);
      if (first.empty()) first = bytes(path);
      else CHECK(bytes(path) == first);
    }
    CHECK(!first.empty());
  }
}

TEST_CASE("webm: a rerun writes the same bytes, with any thread count", "[video]") {
  CHECK(check_reruns(VideoFormat::webm, work_dir("rerun_webm")));
}

TEST_CASE("gif: a rerun writes the same bytes, with any thread count", "[video]") {
  CHECK(check_reruns(VideoFormat::gif, work_dir("rerun_gif")));
}

TEST_CASE("tags: title and a long multi-line comment come back from every format, a GIF's pixels do not change", "[video]") {
  const fs::path dir = work_dir("tags");
  // Longer than a GIF sub-block (255 bytes), with newlines, quotes and brackets.
  std::string comment = "cardan: 0.1.0+test\nscene: scenes/a b.toml\n";
  for (int i = 0; i < 40; ++i) comment += "resolved: output[0].title = \"(\\phi_" + std::to_string(i) + ")\"\n";
  for (VideoFormat f : {VideoFormat::mp4, VideoFormat::webm, VideoFormat::gif}) {
    const std::string ext = video::format_name(f);
    INFO(ext);
    VideoOptions o = options(f, 640, 360);
    write_video(dir / ("plain." + ext), o);
    o.tags = {{"title", "swing/top"}, {"comment", comment}};
    const fs::path path = dir / ("tagged." + ext);
    write_video(path, o);
    const auto tags = video::read_video_tags(path);
    CHECK(video::tag_value(tags, "comment") == comment);
    if (f != VideoFormat::gif) CHECK(video::tag_value(tags, "title") == "swing/top");
    CHECK(video::tag_value(tags, "no such key").empty());
    // The comment is all that differs: every frame decodes to the same pixels as without it.
    std::vector<image::Rgba8> plain, tagged;
    const auto plain_info = video::test::decode_video(dir / ("plain." + ext), [&](std::int64_t, const image::Rgba8& im) { plain.push_back(im); });
    const auto tagged_info = video::test::decode_video(path, [&](std::int64_t, const image::Rgba8& im) { tagged.push_back(im); });
    CHECK(tagged_info.frames == kFrames);
    CHECK(tagged_info.pts == plain_info.pts);
    REQUIRE(tagged.size() == plain.size());
    for (std::size_t i = 0; i < plain.size(); ++i) CHECK(tagged[i].pixels == plain[i].pixels);
  }
  CHECK_THROWS_WITH(video::read_video_tags(dir / "missing.mp4"), Catch::Contains("missing.mp4"));
  CHECK(temporaries(dir) == 0);
}

TEST_CASE("mp4: moov before mdat (+faststart), as ffprobe reads it", "[video][ffprobe]") {
  const fs::path dir = work_dir("ffprobe");
  const fs::path path = dir / "swing.mp4";
  write_video(path, options(VideoFormat::mp4, 641, 361, 29.97));
  // Top-level boxes: 32-bit big-endian size, then the type.
  const std::string file = bytes(path);
  std::vector<std::string> boxes;
  for (std::size_t at = 0; at + 8 <= file.size();) {
    const auto b = [&](std::size_t i) { return std::uint64_t(std::uint8_t(file[at + i])); };
    std::uint64_t size = b(0) << 24 | b(1) << 16 | b(2) << 8 | b(3);
    boxes.push_back(file.substr(at + 4, 4));
    if (size == 1) size = b(8) << 56 | b(9) << 48 | b(10) << 40 | b(11) << 32 | b(12) << 24 | b(13) << 16 | b(14) << 8 | b(15);
    REQUIRE(size >= 8);
    at += size;
  }
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov"), mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  REQUIRE(moov != boxes.end());
  REQUIRE(mdat != boxes.end());
  CHECK(moov < mdat);

  const std::string command = "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                              "stream=codec_name,profile,pix_fmt,width,height,r_frame_rate,avg_frame_rate,nb_read_frames,"
                              "color_range,color_space,color_transfer,color_primaries -of default=nw=1 '" + path.string() + "'";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(command.c_str(), "r"), ::pclose);
  REQUIRE(pipe != nullptr);
  std::map<std::string, std::string> probe;
  char line[256];
  std::string all;
  while (std::fgets(line, sizeof line, pipe.get()) != nullptr) {
    std::string s = line;
    if (!s.empty() && s.back() == '\n') s.pop_back();
    all += s + " ";
    const auto eq = s.find('=');
    if (eq != std::string::npos) probe[s.substr(0, eq)] = s.substr(eq + 1);
  }
  std::printf("video: ffprobe %s: %s\n", path.filename().c_str(), all.c_str());
  CHECK(probe["codec_name"] == "h264");
  CHECK(probe["profile"] == "High");
  CHECK(probe["pix_fmt"] == "yuv420p");
  CHECK(probe["width"] == "642");
  CHECK(probe["height"] == "362");
  CHECK(probe["r_frame_rate"] == "2997/100");
  CHECK(probe["avg_frame_rate"] == "2997/100");
  CHECK(probe["nb_read_frames"] == std::to_string(kFrames));
  CHECK(probe["color_range"] == "tv");
  CHECK(probe["color_space"] == "bt709");
  CHECK(probe["color_primaries"] == "bt709");
  CHECK(probe["color_transfer"] == "iec61966-2-1");
}

TEST_CASE("bad options are refused naming the file and the option", "[video]") {
  const fs::path dir = work_dir("options");
  const fs::path path = dir / "x.mp4";
  auto refused = [&](VideoOptions o, const std::string& what) {
    INFO(what);
    CHECK_THROWS_WITH(VideoWriter(path, o), Catch::Contains(path.string()) && Catch::Contains(what));
  };
  VideoOptions o = options(VideoFormat::mp4, 64, 48);
  o.quality = 52;
  refused(o, "0..51");
  o = options(VideoFormat::webm, 64, 48);
  o.quality = 64;
  refused(o, "0..63");
  refused(options(VideoFormat::mp4, 0, 48), "size 0x48");
  refused(options(VideoFormat::mp4, 64, 48, 0), "frame rate");
  refused(options(VideoFormat::gif, 64, 48, 60), "above 50");
  o = options(VideoFormat::mp4, 64, 48);
  o.threads = 0;
  refused(o, "threads");
  CHECK(fs::is_empty(dir));
}

TEST_CASE("unwritable paths fail naming the path and leave nothing", "[video]") {
  const fs::path dir = work_dir("unwritable");
  std::ofstream(dir / "file") << "a file";
  for (const fs::path& path : {dir / "file" / "x.mp4", fs::path("/proc/cardan_no_such_dir/x.webm")}) {
    INFO(path);
    try {
      VideoWriter writer(path, options(video::video_format_from_path(path), 64, 48));
      FAIL("no error for " << path);
    } catch (const video::VideoError& e) {
      std::printf("video: unwritable: %s\n", e.what());
      CHECK_THAT(e.what(), Catch::Contains(path.string()));
    }
  }
  CHECK(temporaries(dir) == 0);
}

TEST_CASE("a writer dropped before finish() or after an error leaves the old file and no temporary", "[video]") {
  const fs::path dir = work_dir("dropped");
  const fs::path path = dir / "x.webm";
  std::ofstream(path) << "old";
  {
    VideoWriter writer(path, options(VideoFormat::webm, 640, 360));
    for (int i = 0; i < 3; ++i) writer.write(source(640, 360)[i]);
    CHECK(temporaries(dir) == 1);
  }
  CHECK(bytes(path) == "old");
  CHECK(temporaries(dir) == 0);
  {
    VideoWriter writer(path, options(VideoFormat::mp4, 640, 360));
    writer.write(source(640, 360)[0]);
    CHECK_THROWS_WITH(writer.write(source(641, 361)[1]), Catch::Contains(path.string()) && Catch::Contains("641x361, expected 640x360"));
    CHECK(temporaries(dir) == 0);
    CHECK_THROWS_WITH(writer.finish(), Catch::Contains("failed"));
  }
  {
    VideoWriter writer(path, options(VideoFormat::gif, 64, 48));
    CHECK_THROWS_WITH(writer.finish(), Catch::Contains("no frame"));
  }
  CHECK(bytes(path) == "old");
  CHECK(temporaries(dir) == 0);
}

TEST_CASE("a full disk (a file size limit) fails naming the file and leaves nothing", "[video]") {
  const fs::path dir = work_dir("full");
  const fs::path path = dir / "x.mp4";
  rlimit old{};
  REQUIRE(::getrlimit(RLIMIT_FSIZE, &old) == 0);
  std::signal(SIGXFSZ, SIG_IGN);                       // a failed write, not a killed process
  rlimit small = old;
  small.rlim_cur = 20 * 1024;
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
  std::string message;
  try {
    write_video(path, options(VideoFormat::mp4, 640, 360));
  } catch (const video::VideoError& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, SIG_DFL);
  std::printf("video: full disk: %s\n", message.c_str());
  CHECK_THAT(message, Catch::Contains(path.string()));
  CHECK(!fs::exists(path));
  CHECK(temporaries(dir) == 0);
}
