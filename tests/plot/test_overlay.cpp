// Animation overlays (plot/overlay.hpp): keys, placement in the frame, the moving marker, bytes.
// Frames here are plain grey images, bottom row first as the renderer reads them back.
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gl/context.hpp"
#include "image/png.hpp"
#include "output/png_sequence.hpp"
#include "output/scene_outputs.hpp"
#include "plot/overlay.hpp"
#include "render/animation.hpp"
#include "scene/error.hpp"
#include "scene/scene.hpp"
#include "paper_chain.hpp"

using namespace cardan;
using namespace cardan::plot;

namespace {

const std::string scene_text = test::paper_double_link + R"([simulation]
t_end = 60
sample_dt = 0.1
[[output]]
name = "clip"
kind = "animation"
width = 320
height = 240
fps = 2
t_start = 0
t_end = 40
)";

constexpr int W = 320, H = 240;
constexpr std::uint8_t grey[3] = {90, 120, 150};

image::Rgba8 grey_frame() {
  image::Rgba8 f;
  f.width = W;
  f.height = H;
  f.pixels.resize(static_cast<std::size_t>(W) * H * 4);
  for (std::size_t i = 0; i < f.pixels.size(); i += 4) f.pixels[i] = grey[0], f.pixels[i + 1] = grey[1], f.pixels[i + 2] = grey[2], f.pixels[i + 3] = 255;
  return f;
}

// Pixel (x, y) counted from the top of a bottom-up frame.
const std::uint8_t* at(const image::Rgba8& f, int x, int y) {
  return &f.pixels[(static_cast<std::size_t>(H - 1 - y) * W + x) * 4];
}

bool is_grey(const std::uint8_t* p) { return p[0] == grey[0] && p[1] == grey[1] && p[2] == grey[2]; }

// The overlay of the scene's first output, on the run `cardan render` makes of the scene, on a
// GL context of its own.
struct Overlay {
  gl::Context context;
  runs::Results results;
  std::unique_ptr<AnimationOverlay> o;
  explicit Overlay(const SceneSpec& spec) : results(runs::SceneRuns(spec).run(output::scene_run_plan(spec))) {
    o = std::make_unique<AnimationOverlay>(spec, spec.outputs[0], *results.scene);
  }
  AnimationOverlay* operator->() { return o.get(); }
};

// The centroid (from the top) of the marker's red pixels, or (-1, -1).
std::pair<double, double> red_centroid(const image::Rgba8& f) {
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::uint8_t* p = at(f, x, y);
      if (p[0] > 170 && p[1] < 90 && p[2] < 90) sx += x, sy += y, ++n;
    }
  return n > 0 ? std::pair{sx / n, sy / n} : std::pair{-1.0, -1.0};
}

}  // namespace

TEST_CASE("overlay keys are checked with file, line and key", "[overlay]") {
  try {
    parse_scene(scene_text + "[[output.overlay]]\nkind = \"phase\"\ncorner = \"top\"\n", "inline.toml");
    FAIL("no error");
  } catch (const SceneError& e) {
    const std::string what = e.what();
    CHECK(what.find("inline.toml") != std::string::npos);
    CHECK(what.find("output[0].overlay[0].corner") != std::string::npos);
  }
  CHECK_THROWS_WITH(parse_scene(scene_text + "[[output.overlay]]\nkind = \"phase\"\nsizes = [0.2, 0.2]\n", "inline.toml"),
                    Catch::Contains("sizes") && Catch::Contains("did you mean `size`?"));
  CHECK_THROWS_AS(parse_scene(scene_text + "[[output.overlay]]\nkind = \"poincare\"\nx = \"theta3\"\n", "inline.toml"),
                  SceneError);
  CHECK_THROWS_WITH(parse_scene(scene_text + "[[output.overlay]]\nkind = \"phsae\"\n", "inline.toml"),
                    Catch::Contains("did you mean \"phase\"?"));
}

TEST_CASE("an overlay panel lands where it is placed and leaves the rest of the frame alone", "[gl][overlay]") {
  const SceneSpec spec = parse_scene(scene_text +
                                         "[[output.overlay]]\nkind = \"phase\"\ncorner = \"upper_right\"\nsize = [0.4, 0.5]\n"
                                         "opacity = 1.0\nmargin = 0.0\n",
                                     "inline.toml");
  Overlay o(spec);
  REQUIRE(o->panels() == 1);
  const auto r = o->panel_rect(0);
  CHECK(r[0] == W - 128);
  CHECK(r[1] == 0);
  CHECK(r[2] == 128);
  CHECK(r[3] == 120);
  image::Rgba8 f = grey_frame();
  o->draw(10, f);
  // Outside the panel: untouched, exactly.
  int changed_outside = 0, changed_inside = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const bool inside = x >= r[0] && x < r[0] + r[2] && y >= r[1] && y < r[1] + r[3];
      (inside ? changed_inside : changed_outside) += !is_grey(at(f, x, y));
    }
  CHECK(changed_outside == 0);
  // Inside: the opaque white background at the panel's top-left corner (the frame's top right,
  // so the image is not upside down), and the trace, axes and labels in it.
  const std::uint8_t* corner = at(f, r[0] + 1, r[1] + 1);
  CHECK(int(corner[0]) == 255);
  CHECK(int(corner[1]) == 255);
  CHECK(int(corner[2]) == 255);
  CHECK(changed_inside > r[2] * r[3] * 9 / 10);
  CHECK(is_grey(at(f, r[0] + 1, r[1] + r[3] + 1)));
}

TEST_CASE("the current-point marker moves with the frame's time, the same bytes on a rerun", "[gl][overlay]") {
  const SceneSpec spec = parse_scene(scene_text + "[[output.overlay]]\nkind = \"phase\"\nx = \"theta2\"\ny = \"phi2\"\ncorner = \"lower_left\"\nsize = [0.5, 0.6]\n",
                                     "inline.toml");
  Overlay o(spec);
  const auto r = o->panel_rect(0);
  image::Rgba8 a = grey_frame(), b = grey_frame(), a2 = grey_frame();
  o->draw(3, a);
  o->draw(40, b);
  o->draw(3, a2);
  CHECK(a.pixels == a2.pixels);
  const auto ca = red_centroid(a), cb = red_centroid(b);
  REQUIRE(ca.first >= 0);
  REQUIRE(cb.first >= 0);
  for (auto c : {ca, cb}) {
    CHECK(c.first > r[0]);
    CHECK(c.first < r[0] + r[2]);
    CHECK(c.second > r[1]);
    CHECK(c.second < r[1] + r[3]);
  }
  CHECK(std::hypot(ca.first - cb.first, ca.second - cb.second) > 2.0);
}

TEST_CASE("the Poincare overlay gathers the strobe points up to the frame's time", "[gl][overlay]") {
  // T = 4 pi = 12.57 s: no strobe point but t = 0 before frame 24 (t = 12 s), three by t = 40 s.
  const SceneSpec spec = parse_scene(scene_text + "[[output.overlay]]\nkind = \"poincare\"\nopacity = 1.0\nsize = [1.0, 1.0]\nmargin = 0.0\n", "inline.toml");
  Overlay o(spec);
  const auto dark = [](const image::Rgba8& f) {
    int n = 0;
    for (std::size_t i = 0; i < f.pixels.size(); i += 4) n += f.pixels[i] < 100 && f.pixels[i + 1] < 100 && f.pixels[i + 2] < 100;
    return n;
  };
  image::Rgba8 early = grey_frame(), late = grey_frame();
  o->draw(20, early);
  o->draw(80, late);
  CHECK(dark(late) > dark(early) + 6);   // three more points of at least 2.5 px
}

namespace {
// Keeps copies of the frames it is given (bottom row first, as read back).
struct KeepFrames : render::FrameSink {
  image::Rgba8 buffer;
  std::vector<image::Rgba8> frames;
  KeepFrames(int w, int h) {
    buffer.width = w;
    buffer.height = h;
    buffer.pixels.resize(static_cast<std::size_t>(w) * h * 4);
  }
  image::Rgba8* acquire() override { return &buffer; }
  void submit(std::int64_t, image::Rgba8* p) override { frames.push_back(*p); }
  void finish() override {}
  std::string summary() const override { return ""; }
};

const std::string four_panels = R"(
[[output.overlay]]
kind = "phase"
x = "theta2"
y = "phi2"
corner = "upper_right"
size = [0.3, 0.4]
window = 10.0
[[output.overlay]]
kind = "poincare"
corner = "lower_right"
size = [0.3, 0.4]
[[output.overlay]]
kind = "timeseries"
corner = "lower_left"
size = [0.4, 0.3]
window = 10.0
[[output.overlay]]
kind = "text"
corner = "upper_left"
size = [0.6, 0.06]
)";
}  // namespace

TEST_CASE("the panels drawn in the frame's own GL pass are the frame read back with the panels drawn over it",
          "[gl][overlay]") {
  SceneSpec spec = parse_scene(scene_text + four_panels, "inline.toml");
  spec.outputs[0].animation.t_end = 6;   // 13 frames
  Overlay o(spec);
  const runs::Record& record = *o.results.scene;
  const OutputSpec& out = spec.outputs[0];
  const std::vector<std::size_t> rows = record.rows(render::animation_frame_times(out.animation));
  const render::FrameStates states = [&](std::size_t i) { return record.state(rows[i]); };
  const render::AnimationPlan plan = render::plan_animation(spec, out, *record.model, states);
  KeepFrames with(W, H), without(W, H);
  render::RenderOptions rop;
  rop.overlay = [&](std::int64_t frame, double) { o->draw(frame); };
  render::render_animation(plan, states, with, rop);
  render::render_animation(plan, states, without, render::RenderOptions{});
  REQUIRE(with.frames.size() == 13);
  REQUIRE(without.frames.size() == 13);
  for (std::size_t i = 0; i < 13; ++i) {
    image::Rgba8 drawn = without.frames[i];
    o->draw(static_cast<std::int64_t>(i), drawn);
    CHECK(drawn.pixels == with.frames[i].pixels);
    CHECK(drawn.pixels != without.frames[i].pixels);
  }
}

TEST_CASE("frames with panels are the same bytes for any number of encoding threads", "[gl][overlay]") {
  SceneSpec spec = parse_scene(scene_text + four_panels, "inline.toml");
  spec.outputs[0].animation.t_end = 3;   // 7 frames
  const std::filesystem::path root = std::filesystem::temp_directory_path() / "cardan_test_overlay_threads";
  std::vector<std::vector<std::uint8_t>> first;
  for (int threads : {1, 3}) {
    std::filesystem::remove_all(root);
    output::SceneRenderOptions options;
    options.threads = threads;
    options.quiet = true;
    output::render_scene(spec, root, options);
    for (std::int64_t i = 0; i < 7; ++i) {
      const image::Rgba8 f = image::read_png(root / spec.name / "clip" / output::frame_name(i));
      if (threads == 1) first.push_back(f.pixels);
      else CHECK(f.pixels == first[static_cast<std::size_t>(i)]);
    }
  }
  std::filesystem::remove_all(root);
}

TEST_CASE("a trace kept in a layer gives the bytes of its frame whatever frames came before", "[gl][overlay]") {
  // window unset: the trace since t = 0 only grows, and its final part is kept between frames.
  const std::string panel = "[[output.overlay]]\nkind = \"phase\"\nx = \"theta2\"\ny = \"phi2\"\nsize = [0.6, 0.6]\n"
                            "[[output.overlay]]\nkind = \"poincare\"\ncorner = \"lower_right\"\nsize = [0.4, 0.4]\n";
  const SceneSpec spec = parse_scene(scene_text + panel, "inline.toml");
  Overlay stepped(spec), direct(spec);
  image::Rgba8 f = grey_frame();
  for (std::int64_t i = 0; i <= 60; ++i) {
    f = grey_frame();
    stepped->draw(i, f);
  }
  image::Rgba8 g = grey_frame();
  direct->draw(60, g);
  CHECK(f.pixels == g.pixels);
}

TEST_CASE("a trace kept in a layer looks as the trace drawn whole, to rounding", "[gl][overlay]") {
  const std::string layered = "[[output.overlay]]\nkind = \"phase\"\nx = \"theta2\"\ny = \"phi2\"\nsize = [0.6, 0.6]\n";
  // A window longer than the run: the same trace, drawn whole every frame.
  const SceneSpec a = parse_scene(scene_text + layered, "inline.toml");
  const SceneSpec b = parse_scene(scene_text + layered + "window = 1e6\n", "inline.toml");
  Overlay oa(a), ob(b);
  for (std::int64_t i : {5, 25, 80}) {
    image::Rgba8 fa = grey_frame(), fb = grey_frame();
    for (std::int64_t k = 0; k <= i; ++k) {   // the layer grows frame by frame, as in a render
      fa = grey_frame();
      oa->draw(k, fa);
    }
    ob->draw(i, fb);
    int worst = 0, ink = 0;
    for (std::size_t k = 0; k < fa.pixels.size(); ++k) worst = std::max(worst, std::abs(int(fa.pixels[k]) - int(fb.pixels[k])));
    const auto r = oa->panel_rect(0);
    for (int y = r[1]; y < r[1] + r[3]; ++y)
      for (int x = r[0]; x < r[0] + r[2]; ++x) ink += at(fb, x, y)[2] > at(fb, x, y)[0] + 40;   // the trace's blue
    INFO("frame " << i);
    CHECK(worst <= 2);
    CHECK(ink > 20);
  }
}

TEST_CASE("a Poincare overlay with a negative drive speed takes the period from |omega|", "[overlay]") {
  // Before the one drive_period, the overlay used the sign of omega, and its strobe loop never ended.
  const std::string overlay = "[[output.overlay]]\nkind = \"poincare\"\n";
  const SceneSpec ahead = parse_scene(scene_text + overlay, "inline.toml");
  const SceneSpec back = parse_scene(scene_text + overlay, "inline.toml", {"model.omega=-0.5"});
  const auto a = AnimationOverlay::grids(ahead, ahead.outputs[0]), b = AnimationOverlay::grids(back, back.outputs[0]);
  REQUIRE(b.size() == 2);
  CHECK(b[1] == a[1]);   // the strobe times: n 4 pi <= 40 s, n = 0 .. 3
  CHECK(b[1].size() == 4);
}
