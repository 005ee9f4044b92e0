// The GL side: context, embedded shaders, render target and what a drawn chain looks like.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "model/model.hpp"
#include "render/camera.hpp"
#include "render/draw_list.hpp"
#include "gl/context.hpp"
#include "gl/objects.hpp"
#include "render/renderer.hpp"
#include "gl/shaders.hpp"
#include "text/text.hpp"

using namespace cardan;
using namespace cardan::render;

namespace {
struct Image {
  int w, h;
  std::vector<std::uint8_t> px;   // bottom row first, as read back
  // RGB at (x, y) with y counted from the top, as in Camera::project.
  std::array<int, 3> at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(h - 1 - y) * w + x) * 4;
    return {px[i], px[i + 1], px[i + 2]};
  }
};

bool orange(std::array<int, 3> c) { return c[0] > c[2] + 60 && c[0] > c[1]; }
bool blue(std::array<int, 3> c) { return c[2] > c[0] + 60 && c[2] > c[1]; }
bool near(std::array<int, 3> c, std::array<int, 3> ref, int tol) {
  return std::abs(c[0] - ref[0]) <= tol && std::abs(c[1] - ref[1]) <= tol && std::abs(c[2] - ref[2]) <= tol;
}
}  // namespace

TEST_CASE("embedded shaders are found by file name, with or without .glsl") {
  CHECK(shaders::source("mesh.vert") == shaders::source("mesh.vert.glsl"));
  CHECK(shaders::source("mesh.frag").find("#version 450 core") == 0);
  const auto names = shaders::names();
  CHECK(std::is_sorted(names.begin(), names.end()));
  CHECK(std::find(names.begin(), names.end(), "floor.frag") != names.end());
  CHECK_THROWS_WITH(shaders::source("nope.vert"), Catch::Contains("nope.vert") && Catch::Contains("mesh.vert"));
}

TEST_CASE("GL context: a 4.5 core context with 4x multisampling", "[gl]") {
  gl::Context ctx;
  CHECK(!ctx.info().renderer.empty());
  CHECK(ctx.info().version.rfind("4.5", 0) == 0);
  CHECK(ctx.info().max_samples >= 4);
  // ctest runs this once per backend with CARDAN_GL set (cmake/gl_tests.cmake): the one asked for runs.
  const std::string asked = std::getenv("CARDAN_GL") ? std::getenv("CARDAN_GL") : "";
  if (asked == "osmesa") CHECK(ctx.info().backend == "osmesa");
  if (asked == "egl") CHECK(ctx.info().backend.rfind("egl-", 0) == 0);
  CHECK_THROWS_WITH(gl::RenderTarget(ctx.info().max_renderbuffer_size + 1, 16, 4), Catch::Contains("outside"));
  CHECK_THROWS_WITH(gl::RenderTarget(16, 16, ctx.info().max_samples + 1), Catch::Contains("multisampling"));
}

TEST_CASE("render target: a linear clear colour reads back sRGB-encoded", "[gl]") {
  gl::Context ctx;
  Renderer r(64, 48, 4);
  DrawList d;
  d.floor.enabled = false;
  d.background = srgb(242, 128, 16);   // linear light, encoded back on output
  Camera cam;
  cam.eye = {0, -5, 0};
  cam.target = {0, 0, 0};
  cam.up = {0, 0, 1};
  r.draw(d, cam);
  Image img{64, 48, std::vector<std::uint8_t>(64 * 48 * 4)};
  r.read(img.px);
  for (int y : {0, 23, 47})
    for (int x : {0, 31, 63}) CHECK(near(img.at(x, y), {242, 128, 16}, 1));
}

TEST_CASE("a link's projected centre is link-coloured, the background elsewhere", "[gl]") {
  gl::Context ctx;
  ModelSpec s;
  s.kinematics = Kinematics::gimbal;
  s.links = {LinkSpec{}, LinkSpec{}};
  const Model m = Model::compile(s);
  Style style;
  style.floor = style.labels = style.triads = false;
  resolve_style(m, style);
  const int W = 640, H = 480;
  Renderer r(W, H, 4);
  for (const auto& q : std::vector<std::array<double, 4>>{{0.3, 0.5, -0.4, 0.2}, {-0.6, 0.1, 0.9, -0.5}, {0, 0, 0, 0}}) {
    std::vector<LinkPose> poses;
    link_poses(m, q, 0.0, poses);
    Bounds box;
    for (const LinkPose& p : poses) {
      box.add(p.world_p_joint, 0.1);
      box.add(p.world_p_end, 0.1);
    }
    CameraSpec cs;
    const Camera cam = frame_camera(cs, box, double(W) / H);
    DrawList d;
    build_draw_list(m, poses, 0.0, style, Floor{}, nullptr, d);
    r.draw(d, cam);
    Image img{W, H, std::vector<std::uint8_t>(std::size_t(W) * H * 4)};
    r.read(img.px);
    for (int i = 0; i < 2; ++i) {
      Eigen::Vector2d c;
      // Midway between joint and end, away from the hub spheres.
      REQUIRE(cam.project(0.5 * (poses[i].world_p_joint + poses[i].world_p_end), W, H, c));
      int hits = 0, total = 0;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const auto px = img.at(static_cast<int>(c.x()) + dx, static_cast<int>(c.y()) + dy);
          hits += i == 0 ? orange(px) : blue(px);
          ++total;
        }
      INFO("link " << i << " at pixel " << c.transpose());
      CHECK(hits * 2 > total);
    }
    const std::array<int, 3> bg{242, 243, 246};
    for (auto [x, y] : std::vector<std::pair<int, int>>{{0, 0}, {W - 1, 0}, {0, H - 1}, {W - 1, H - 1}, {5, H / 2}})
      CHECK(near(img.at(x, y), bg, 1));
    // Every link-coloured pixel lies close to the projected link segments.
    int stray = 0;
    Eigen::Vector2d a0, a1, b0, b1;
    cam.project(poses[0].world_p_joint, W, H, a0);
    cam.project(poses[0].world_p_end, W, H, a1);
    cam.project(poses[1].world_p_joint, W, H, b0);
    cam.project(poses[1].world_p_end, W, H, b1);
    auto dist = [](Eigen::Vector2d p, Eigen::Vector2d a, Eigen::Vector2d b) {
      const double h = std::clamp((p - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-12), 0.0, 1.0);
      return (p - a - h * (b - a)).norm();
    };
    for (int y = 0; y < H; y += 2)
      for (int x = 0; x < W; x += 2) {
        const auto px = img.at(x, y);
        const Eigen::Vector2d p(x + 0.5, y + 0.5);
        if (orange(px) && dist(p, a0, a1) > 20) ++stray;
        if (blue(px) && dist(p, b0, b1) > 20) ++stray;
      }
    CHECK(stray == 0);
  }
}

TEST_CASE("the saved floor gives the bytes a fresh drawing gives", "[gl]") {
  gl::Context ctx;
  ModelSpec s;
  s.kinematics = Kinematics::hooke;
  s.omega = 2;
  s.links = {LinkSpec{}, LinkSpec{}};
  const Model m = Model::compile(s);
  Style style;
  style.labels = false;
  resolve_style(m, style);
  const Bounds box = reach_bounds(style);
  const Camera cam = frame_camera(CameraSpec{}, box, 4.0 / 3.0);
  const Floor floor = floor_under(box, style.reach);
  std::vector<LinkPose> a, b;
  const double qa[4] = {0.4, -0.2, 0.3, 0.6}, qb[4] = {-0.5, 0.1, 0.9, -0.3};
  link_poses(m, qa, 0.1, a);
  link_poses(m, qb, 0.7, b);
  DrawList da, db;
  build_draw_list(m, a, 0.1, style, floor, nullptr, da);
  build_draw_list(m, b, 0.7, style, floor, nullptr, db);
  auto frame = [](Renderer& r, const DrawList& d, const Camera& c) {
    std::vector<std::uint8_t> px(std::size_t(r.width()) * r.height() * 4);
    r.draw(d, c);
    r.read(px);
    return px;
  };
  Renderer warm(320, 240, 4), fresh(320, 240, 4);
  frame(warm, da, cam);                          // draws and saves the floor
  const auto restored = frame(warm, db, cam);    // restores it
  const auto drawn = frame(fresh, db, cam);      // draws it
  CHECK(restored == drawn);
  // A camera change is noticed: the floor is drawn anew, not restored from the old view.
  Camera moved = cam;
  moved.eye += Eigen::Vector3d(0.3, 0.0, 0.2);
  Renderer fresh2(320, 240, 4);
  CHECK(frame(warm, db, moved) == frame(fresh2, db, moved));
}

TEST_CASE("frames drawn only where the chain moves are the bytes of frames drawn whole", "[gl]") {
  gl::Context ctx;
  ModelSpec s;
  s.kinematics = Kinematics::hooke;
  s.omega = 2;
  s.links = {LinkSpec{}, LinkSpec{}};
  const Model m = Model::compile(s);
  Style style;   // floor, shadows, triads, crosses, labels
  style.title = "partial_frames";
  resolve_style(m, style);
  const Bounds box = reach_bounds(style);
  const Camera cam = frame_camera(CameraSpec{}, box, 16.0 / 9.0);
  const Floor floor = floor_under(box, style.reach);
  constexpr int W = 480, H = 270;
  Renderer partial(W, H, 4), whole(W, H, 4);
  whole.set_full_frames(true);
  Trails trails(2, 8);
  std::vector<LinkPose> poses;
  DrawList d;
  std::vector<std::uint8_t> a(std::size_t(W) * H * 4), b(a.size());
  std::size_t smallest = std::size_t(W) * H;
  // Large swings: the chain, its shadows and trails sweep over the frame, so each frame restores
  // pixels the one before drew over.
  for (int k = 0; k < 16; ++k) {
    const double t = 0.2 * k, q[4] = {1.1 * std::sin(1.3 * t), 0.8 * std::cos(0.9 * t), -1.2 * std::sin(t), 0.5 * t};
    link_poses(m, q, t, poses);
    trails.push(poses);
    build_draw_list(m, poses, t, style, floor, &trails, d);
    partial.draw(d, cam);
    whole.draw(d, cam);
    partial.read(a);
    whole.read(b);
    INFO("frame " << k);
    REQUIRE(a == b);
    const gl::PixelRect r = partial.drawn().front();
    smallest = std::min(smallest, std::size_t(r.x1 - r.x0) * std::size_t(r.y1 - r.y0));
  }
  CHECK(smallest < std::size_t(W) * H / 2);   // the test drew parts of frames, not whole ones
}

TEST_CASE("a frame label is drawn by the figures' text engine: markup, where its layout says", "[gl]") {
  gl::Context ctx;
  constexpr int W = 320, H = 180;
  Renderer r(W, H, 4);
  DrawList d;
  d.floor.enabled = false;
  d.background = srgb(240, 240, 240);
  Label label{"\\omega_1 = 0.5 rad/s", 0.1, 0.2, 96, srgb(0, 0, 0)};   // 96 px at 720 rows: 24 px here
  d.labels.push_back(label);
  Camera cam;
  cam.eye = {0, -5, 0};
  cam.target = {0, 0, 0};
  cam.up = {0, 0, 1};
  r.draw(d, cam);
  Image img{W, H, std::vector<std::uint8_t>(W * H * 4)};
  r.read(img.px);

  // The label's contract: 24 px text, pen at (round(0.1 W), round(0.2 H) + 24) on the baseline.
  text::FontCache fonts;
  const text::TextLayout l = fonts.layout(label.text, text::FontFace::sans, 24);
  const int ox = 32, oy = 36 + 24;
  bool omega = false, subscript = false;
  std::vector<double> through(W * H, 1.0);   // how much background shows through, glyph over glyph
  for (const text::PlacedGlyph& g : l.glyphs) {
    omega |= g.glyph->code == U'\u03C9';
    subscript |= g.atlas->pixel_size == text::script_pixel_size(24, 1);
    for (int j = 0; j < g.glyph->height; ++j)
      for (int i = 0; i < g.glyph->width; ++i) {
        const int x = ox + g.x + i, y = oy + g.y + j;
        REQUIRE((x >= 0 && x < W && y >= 0 && y < H));
        const int c = g.atlas->coverage[std::size_t(g.glyph->atlas_y + j) * g.atlas->width + g.glyph->atlas_x + i];
        through[std::size_t(y) * W + x] *= 1.0 - c / 255.0;
      }
  }
  CHECK(omega);       // \omega is the Greek letter, not the word
  CHECK(subscript);   // _1 a smaller size
  // Black text over 240: every pixel of the frame is 240 x what shows through, to rounding.
  int worst = 0, ink = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double want = 240.0 * through[std::size_t(y) * W + x];
      const auto c = img.at(x, y);
      worst = std::max(worst, static_cast<int>(std::ceil(std::fabs(c[0] - want))));
      ink += c[0] < 120;
    }
  CHECK(worst <= 2);
  CHECK(ink > 100);
}

TEST_CASE("a label that is not markup keeps its underscores") {
  text::FontCache fonts;
  const text::TextLayout plain = fonts.layout_plain("paper_fig2", text::FontFace::sans, 20);
  const text::TextLayout markup = fonts.layout("paper_fig2", text::FontFace::sans, 20);
  std::u32string drawn;
  for (const text::PlacedGlyph& g : plain.glyphs) drawn.push_back(g.glyph->code);
  CHECK(drawn == U"paper_fig2");
  CHECK(markup.glyphs.size() == 9);   // the subscript swallowed the underscore
  // The scene name under the time is drawn as is.
  Style style;
  style.title = "paper_fig2";
  ModelSpec s;
  s.links = {LinkSpec{}};
  const Model m = Model::compile(s);
  resolve_style(m, style);
  std::vector<LinkPose> poses;
  const double q[2] = {0.1, 0.2};
  link_poses(m, q, 0.0, poses);
  DrawList d;
  build_draw_list(m, poses, 0.0, style, Floor{}, nullptr, d);
  REQUIRE(d.labels.size() == 2);
  CHECK(d.labels[0].markup);
  CHECK(!d.labels[1].markup);
  CHECK(d.labels[1].text == "paper_fig2");
}
