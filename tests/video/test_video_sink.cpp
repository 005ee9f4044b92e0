// Animations into videos end to end (tagged [gl]): a real scene (scenes/swing.toml, made small)
// rendered by output::render_scene to mp4, webm, gif and PNG frames in one run, the videos
// decoded back (decode.hpp) and compared with the PNG frames of the same run; the provenance in
// the tags against the PNGs' text chunks; resume with a video; and the fan-out (no GL).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "decode.hpp"
#include "image/png.hpp"
#include "io/provenance.hpp"
#include "output/frame_fan_out.hpp"
#include "output/png_sequence.hpp"
#include "output/scene_outputs.hpp"
#include "output/video_sink.hpp"
#include "scene/scene.hpp"
#include "video/video_tags.hpp"

#include "work_dir.hpp"

namespace fs = std::filesystem;
using namespace cardan;

namespace {

fs::path work_dir(const std::string& name) { return cardan::testing::work_dir("cardan_video_sink_test", name); }

// scenes/swing.toml's first animation at width x height for `seconds`, with extra overrides.
SceneSpec swing(int width, int height, double seconds, std::vector<std::string> more) {
  std::vector<std::string> set{"simulation.t_end=" + std::to_string(seconds), "output[0].width=" + std::to_string(width),
                               "output[0].height=" + std::to_string(height),
                               "output[0].t_end=" + std::to_string(seconds)};
  set.insert(set.end(), more.begin(), more.end());
  return load_scene(fs::path(CARDAN_SOURCE_DIR) / "scenes/swing.toml", set);
}

output::SceneRender render_swing(const SceneSpec& spec, const fs::path& out, bool resume = false) {
  output::SceneRenderOptions o;
  o.only = "swing";
  o.quiet = true;
  o.threads = 2;
  o.resume = resume;
  return output::render_scene(spec, out, o);
}

std::string bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The PNG frames of a render, top row first, as decode_video gives frames.
std::vector<image::Rgba8> png_frames(const fs::path& dir, std::size_t count) {
  std::vector<image::Rgba8> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(image::read_png(dir / output::frame_name(static_cast<std::int64_t>(i))));
  return out;
}

struct Decoded {
  video::test::DecodedVideo info;
  std::vector<double> psnr;   // per frame, against the PNG frame
};

Decoded decode_against(const fs::path& video, const std::vector<image::Rgba8>& frames) {
  Decoded d;
  d.info = video::test::decode_video(video, [&](std::int64_t i, const image::Rgba8& rgba) {
    REQUIRE(static_cast<std::size_t>(i) < frames.size());
    d.psnr.push_back(video::test::psnr(frames[static_cast<std::size_t>(i)], rgba));
  });
  return d;
}

}  // namespace

TEST_CASE("swing to mp4 and PNG frames in one run: 61 frames at 30/1, frame 0 within 35 dB, the same fingerprint", "[video][gl]") {
  const fs::path out = work_dir("mp4");
  const SceneSpec spec = swing(640, 360, 2.0, {"output[0].video=\"mp4\"", "output[0].frames=true"});
  const output::SceneRender r = render_swing(spec, out);
  const fs::path mp4 = out / "swing" / "swing.mp4", frames_dir = out / "swing" / "swing";
  REQUIRE(r.others == std::vector<fs::path>{mp4});
  REQUIRE(r.files.size() == 61);
  const std::vector<image::Rgba8> frames = png_frames(frames_dir, 61);
  const Decoded d = decode_against(mp4, frames);
  std::printf("video sink: swing mp4 %dx%d %s, %lld frames, rate %d/%d, %ju bytes, PSNR frame 0 %.2f dB, worst %.2f dB\n",
              d.info.width, d.info.height, d.info.codec.c_str(), static_cast<long long>(d.info.frames), d.info.rate_num,
              d.info.rate_den, static_cast<std::uintmax_t>(fs::file_size(mp4)), d.psnr.front(),
              *std::min_element(d.psnr.begin(), d.psnr.end()));
  CHECK(d.info.codec == "h264");
  CHECK(d.info.frames == 61);
  CHECK(d.info.rate_num == 30);
  CHECK(d.info.rate_den == 1);
  CHECK(d.info.width == 640);
  CHECK(d.info.height == 360);
  CHECK(d.psnr.front() >= 35);
  CHECK(*std::min_element(d.psnr.begin(), d.psnr.end()) >= 33);
  // 35 dB tells frames apart: a second later the chain has moved far below it.
  CHECK(video::test::psnr(frames[0], frames[30]) < 30);
  // The tags record what the PNG frames record (minus a frame's number and time).
  const io::Provenance png = output::frame_independent(io::from_png_text_chunks(image::read_png_text(frames_dir / "frame_000000.png")));
  const std::optional<io::Provenance> tagged = output::video_provenance(mp4);
  REQUIRE(tagged);
  CHECK(tagged->fingerprint == png.fingerprint);
  CHECK(tagged->fingerprint.size() == 64);
  CHECK(tagged->version == png.version);
  CHECK(tagged->scene == png.scene);
  CHECK(tagged->get("output") == std::optional<std::string>("swing"));
  CHECK(tagged->resolved == png.resolved);
  CHECK(video::tag_value(video::read_video_tags(mp4), "title") == "swing/swing");
}

TEST_CASE("odd sizes: mp4 is padded to even, webm and gif keep the size, every frame is the PNG frame", "[video][gl]") {
  const fs::path out = work_dir("odd");
  const SceneSpec spec = swing(321, 181, 1.0, {"output[0].video=[\"mp4\", \"webm\", \"gif\"]", "output[0].frames=true"});
  const output::SceneRender r = render_swing(spec, out);
  REQUIRE(r.others.size() == 3);
  const std::vector<image::Rgba8> frames = png_frames(out / "swing" / "swing", 31);
  const std::map<std::string, std::tuple<int, int, double>> expected{
      {"mp4", {322, 182, 35}}, {"webm", {321, 181, 35}}, {"gif", {321, 181, 33}}};
  for (const auto& [ext, want] : expected) {
    const Decoded d = decode_against(out / "swing" / ("swing." + ext), frames);
    INFO(ext);
    std::printf("video sink: odd %s %dx%d, %lld frames, PSNR frame 0 %.2f dB, worst %.2f dB\n", ext.c_str(), d.info.width,
                d.info.height, static_cast<long long>(d.info.frames), d.psnr.front(), *std::min_element(d.psnr.begin(), d.psnr.end()));
    CHECK(d.info.width == std::get<0>(want));
    CHECK(d.info.height == std::get<1>(want));
    CHECK(d.info.frames == 31);
    CHECK(*std::min_element(d.psnr.begin(), d.psnr.end()) >= std::get<2>(want));
    const auto png = io::from_png_text_chunks(image::read_png_text(out / "swing" / "swing" / "frame_000000.png"));
    CHECK(output::video_provenance(out / "swing" / ("swing." + ext))->fingerprint == png.fingerprint);
  }
}

TEST_CASE("frames = false: the video alone, no PNG folder, nothing for a hash library", "[video][gl]") {
  const fs::path out = work_dir("video_only");
  const output::SceneRender r = render_swing(swing(320, 180, 1.0, {"output[0].video=\"webm\""}), out);
  CHECK(r.files.empty());
  CHECK(r.others == std::vector<fs::path>{out / "swing" / "swing.webm"});
  CHECK_FALSE(fs::exists(out / "swing" / "swing"));
  CHECK(video::test::decode_video(out / "swing" / "swing.webm").frames == 31);
  // check's mode: nothing is rendered for it, and it says why.
  output::SceneRenderOptions o;
  o.only = "swing";
  o.quiet = true;
  o.png_only = true;
  const output::SceneRender c = output::render_scene(swing(320, 180, 1.0, {"output[0].video=\"webm\""}), work_dir("video_only_check"), o);
  CHECK(c.files.empty());
  CHECK(c.others.empty());
  REQUIRE(c.skipped.size() == 1);
  CHECK_THAT(c.skipped[0], Catch::Contains("swing") && Catch::Contains("frames = false"));
}

TEST_CASE("resume with a video: kept PNG frames stay as they are, the video is written whole", "[video][gl]") {
  const fs::path a = work_dir("resume_a"), b = work_dir("resume_b");
  const SceneSpec spec = swing(640, 360, 1.0, {"output[0].video=\"mp4\"", "output[0].frames=true"});
  render_swing(spec, a);
  render_swing(spec, b);
  const fs::path dir = b / "swing" / "swing";
  for (int i : {3, 4, 10, 30}) fs::remove(dir / output::frame_name(i));
  const auto kept_time = fs::last_write_time(dir / output::frame_name(0));
  fs::remove(b / "swing" / "swing.mp4");
  render_swing(spec, b, true);
  CHECK(fs::last_write_time(dir / output::frame_name(0)) == kept_time);   // not written again
  for (int i = 0; i < 31; ++i) CHECK(bytes(dir / output::frame_name(i)) == bytes(a / "swing" / "swing" / output::frame_name(i)));
  CHECK(video::test::decode_video(b / "swing" / "swing.mp4").frames == 31);
  CHECK(bytes(b / "swing" / "swing.mp4") == bytes(a / "swing" / "swing.mp4"));
}

namespace {

// A sink that records what it was given; `kept` frames it already has.
struct Recorder final : render::FrameSink {
  std::vector<image::Rgba8> buffers = std::vector<image::Rgba8>(2, image::Rgba8{2, 1, std::vector<std::uint8_t>(8)});
  std::vector<std::int64_t> kept;
  std::vector<std::pair<std::int64_t, std::vector<std::uint8_t>>> got;
  int next = 0;
  bool finished = false, fail_finish = false;
  bool has(std::int64_t f) const override { return std::find(kept.begin(), kept.end(), f) != kept.end(); }
  image::Rgba8* acquire() override { return &buffers[static_cast<std::size_t>(next++ % 2)]; }
  void submit(std::int64_t f, image::Rgba8* p) override { got.emplace_back(f, p->pixels); }
  void finish() override {
    finished = true;
    if (fail_finish) throw std::runtime_error("disk full");
  }
  std::string summary() const override { return "recorder"; }
};

}  // namespace

TEST_CASE("fan-out: the first sink's buffer is filled, every other sink that lacks the frame gets a copy", "[video][fanout]") {
  Recorder video, frames;
  frames.kept = {1};
  output::FrameFanOut fan({&video, &frames});
  CHECK_FALSE(fan.has(0));
  CHECK_FALSE(fan.has(1));   // the video still needs frame 1
  for (std::int64_t f = 0; f < 3; ++f) {
    image::Rgba8* b = fan.acquire();
    CHECK(b == &video.buffers[static_cast<std::size_t>(f % 2)]);
    std::fill(b->pixels.begin(), b->pixels.end(), static_cast<std::uint8_t>(10 + f));
    fan.submit(f, b);
  }
  REQUIRE(video.got.size() == 3);
  REQUIRE(frames.got.size() == 2);   // not frame 1, which it keeps
  CHECK(frames.got[0].first == 0);
  CHECK(frames.got[1].first == 2);
  CHECK(frames.got[1].second == std::vector<std::uint8_t>(8, 12));
  CHECK(video.got[1].second == std::vector<std::uint8_t>(8, 11));
  // Every sink is finished even when one fails, and the failure comes out.
  video.fail_finish = true;
  CHECK_THROWS_WITH(fan.finish(), "disk full");
  CHECK(frames.finished);
  CHECK(fan.summary() == "recorder; recorder");
  // A first sink that has a frame cannot lead.
  Recorder kept;
  kept.kept = {0};
  output::FrameFanOut bad({&kept, &frames});
  CHECK_THROWS_AS(bad.submit(0, bad.acquire()), std::logic_error);
}
