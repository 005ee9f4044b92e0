// Animation outputs through the real scene parser: the frame at time t shows the state at t
// (against the analytic small swing), frame count and names, stale frames, determinism for any
// thread count, and sizes refused before allocation.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <tuple>

#include "image/png.hpp"
#include "render/animation.hpp"
#include "scene/error.hpp"
#include "scene/scene.hpp"

using namespace cardan;
using namespace cardan::render;
namespace fs = std::filesystem;

namespace {
// One gimbal link, omega = 0, swinging in the x-z plane: J1 theta'' = -k theta - m g e sin(theta).
// With J1 = I1 + m e^2 = 0.26 and K = k + m g e = J1 (2 pi)^2, the linearised period is 1 s, so
// theta(t) = A cos(2 pi t) up to a relative frequency shift of (m g e / K) A^2 / 16 = 0.2 %.
constexpr double kA = 0.25;
const double kJ1 = 0.01 + 0.25;
const double kStiffness = kJ1 * 4 * std::numbers::pi * std::numbers::pi - 9.81 * 0.5;

std::string swing_scene(const std::string& outputs) {
  return R"(
[model]
kinematics = "gimbal"
omega = 0.0
[[model.link]]
mass = 1.0
length = 1.0
com = 0.5
inertia = [0.01, 0.01, 0.001]
stiffness = )" + std::to_string(kStiffness) + R"(
radius = 0.05
[initial]
phi = [0.0]
theta = [)" + std::to_string(kA) + R"(]
dphi = [0.0]
dtheta = [0.0]
[integrator]
method = "dopri5"
rtol = 1e-11
atol = 1e-11
[camera]
position = [0.0, -6.0, -0.5]
target = [0.0, 0.0, -0.5]
fov_deg = 35
)" + outputs;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(CARDAN_TEST_OUT) / name;
  fs::remove_all(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

bool is_link(const image::Rgba8& img, Eigen::Vector2d p) {
  const int x = static_cast<int>(p.x()), y = static_cast<int>(p.y());
  const std::uint8_t* c = &img.pixels[(static_cast<std::size_t>(y) * img.width + x) * 4];
  return c[0] > c[2] + 40;   // link 1 is orange (its tip sphere a darker orange)
}
bool is_background(const image::Rgba8& img, Eigen::Vector2d p) {
  const int x = static_cast<int>(p.x()), y = static_cast<int>(p.y());
  const std::uint8_t* c = &img.pixels[(static_cast<std::size_t>(y) * img.width + x) * 4];
  return std::abs(c[0] - 242) <= 2 && std::abs(c[1] - 243) <= 2 && std::abs(c[2] - 246) <= 2;
}
}  // namespace

TEST_CASE("animation: frame i shows the state at t_start + i / fps", "[gl]") {
  const std::string keys = R"(
kind = "animation"
width = 320
height = 240
floor = false
labels = false
triads = false
trail = 0
)";
  const SceneSpec scene = parse_scene(swing_scene("[[output]]\nname = \"quarters\"\nfps = 4\nt_end = 1.0\n" + keys +
                                                  "[[output]]\nname = \"late\"\nfps = 2\nt_start = 0.5\nt_end = 1.6\n" + keys),
                                      "swing.toml");
  const fs::path root = fresh_dir("exact_times");
  for (const auto& [index, t_start, fps, frames] : {std::tuple{0, 0.0, 4.0, 5}, std::tuple{1, 0.5, 2.0, 3}}) {
    const AnimationPlan plan = plan_animation(scene, scene.outputs[index], root);
    REQUIRE(plan.times.size() == static_cast<std::size_t>(frames));
    const AnimationStats stats = render_animation(plan, RenderOptions{2, false});
    CHECK(stats.frames == frames);
    for (int i = 0; i < frames; ++i) {
      const double t = t_start + i / fps;
      const double theta = kA * std::cos(2 * std::numbers::pi * t);
      // P_2 = -L (cos phi sin theta, -sin phi, cos phi cos theta) with phi = 0 (MODEL.md).
      const Eigen::Vector3d tip(-std::sin(theta), 0, -std::cos(theta));
      const Eigen::Vector3d mirrored(std::sin(theta), 0, -std::cos(theta));
      const image::Rgba8 img = image::read_png(plan.dir / frame_name(i));
      Eigen::Vector2d p, q;
      REQUIRE(plan.camera.project(tip, img.width, img.height, p));
      REQUIRE(plan.camera.project(mirrored, img.width, img.height, q));
      INFO(scene.outputs[index].name << " frame " << i << " t = " << t << " tip at " << p.transpose());
      CHECK(is_link(img, p));
      if (std::abs(theta) > 0.1) CHECK(is_background(img, q));   // not the state at another time
    }
  }
}

TEST_CASE("animation: frame count, names, and stale frames of a longer run removed", "[gl]") {
  const std::string outputs = R"(
[[output]]
name = "clip"
kind = "animation"
width = 96
height = 64
fps = 4
t_start = 0.3
t_end = 1.0
)";
  const fs::path root = fresh_dir("names");
  SceneSpec scene = parse_scene(swing_scene(outputs), "names.toml");
  AnimationPlan plan = plan_animation(scene, scene.outputs[0], root);
  CHECK(plan.dir == root / "names" / "clip");
  REQUIRE(plan.times.size() == 3);   // 0.3, 0.55, 0.8
  CHECK(plan.times[2] == Approx(0.8).epsilon(1e-15));
  render_animation(plan, RenderOptions{1, false});
  CHECK(listing(plan.dir) == std::vector<std::string>{"frame_000000.png", "frame_000001.png", "frame_000002.png"});
  const image::Rgba8 img = image::read_png(plan.dir / "frame_000001.png");
  CHECK(img.width == 96);
  CHECK(img.height == 64);

  scene = parse_scene(swing_scene(outputs), "names.toml", {"output[0].t_end=0.4"});
  plan = plan_animation(scene, scene.outputs[0], root);
  render_animation(plan, RenderOptions{1, false});
  CHECK(listing(plan.dir) == std::vector<std::string>{"frame_000000.png"});
}

TEST_CASE("animation: byte-identical frames for any thread count and on rerun", "[gl]") {
  const std::string text = R"(
[model]
kinematics = "hooke"
omega = 3.0
[[model.link]]
mass = 1.0
length = 1.0
com = 0.5
inertia = [0.02, 0.02, 0.01]
[[model.link]]
mass = 0.7
length = 0.8
com = 0.4
inertia = [0.02, 0.02, 0.01]
[initial]
phi = [0.6, -0.3]
theta = [0.2, 0.5]
dphi = [0.0, 1.0]
dtheta = [0.5, 0.0]
[[output]]
name = "det"
kind = "animation"
width = 160
height = 90
fps = 12
t_end = 0.5
trail = 0.3
)";
  const SceneSpec scene = parse_scene(text, "det.toml");
  const fs::path a = fresh_dir("det_a"), b = fresh_dir("det_b");
  const AnimationPlan pa = plan_animation(scene, scene.outputs[0], a);
  const AnimationPlan pb = plan_animation(scene, scene.outputs[0], b);
  render_animation(pa, RenderOptions{1, false});
  render_animation(pb, RenderOptions{3, false});
  REQUIRE(pa.times.size() == 7);
  std::vector<std::string> first;
  for (std::size_t i = 0; i < pa.times.size(); ++i) {
    const std::string fa = slurp(pa.dir / frame_name(static_cast<std::int64_t>(i)));
    CHECK(!fa.empty());
    CHECK(fa == slurp(pb.dir / frame_name(static_cast<std::int64_t>(i))));
    first.push_back(fa);
  }
  // The frames differ from each other (the chain moves), and a rerun gives the same bytes.
  CHECK(first[0] != first[6]);
  render_animation(pa, RenderOptions{2, false});
  for (std::size_t i = 0; i < pa.times.size(); ++i) CHECK(first[i] == slurp(pa.dir / frame_name(static_cast<std::int64_t>(i))));
}

TEST_CASE("animation: bad keys and impossible sizes are refused with their location") {
  auto scene_with = [](const std::string& keys) {
    return swing_scene("[[output]]\nname = \"x\"\nkind = \"animation\"\n" + keys);
  };
  const fs::path root = fresh_dir("refused");
  {
    const SceneSpec s = parse_scene(scene_with("width = 20000\n"), "big.toml");
    CHECK_THROWS_WITH(plan_animation(s, s.outputs[0], root), Catch::Contains("big.toml:") && Catch::Contains("output[0].width"));
  }
  {
    const SceneSpec s = parse_scene(scene_with("fps = 30\nt_start = 2.0\nt_end = 1.0\n"), "order.toml");
    CHECK_THROWS_WITH(plan_animation(s, s.outputs[0], root), Catch::Contains("before t_start"));
  }
  {
    const SceneSpec s = parse_scene(scene_with("widht = 100\n"), "typo.toml");
    CHECK_THROWS_WITH(plan_animation(s, s.outputs[0], root), Catch::Contains("widht"));
  }
  {
    // 16384 x 16384 with 16 samples needs about 40 GB: refused before any allocation, unless
    // this machine really has that much to spare.
    const SceneSpec s = parse_scene(scene_with("width = 16384\nheight = 16384\nsamples = 16\n"), "huge.toml");
    const std::uint64_t need = animation_memory_bytes(16384, 16384, 16, 4);
    CHECK(need > (36ull << 30));
    std::ifstream meminfo("/proc/meminfo");
    std::string key, unit;
    std::uint64_t kb = 0, available = 0;
    while (meminfo >> key >> kb >> unit)
      if (key == "MemAvailable:") available = kb * 1024;
    if (available > 0 && need > available / 10 * 8)
      CHECK_THROWS_WITH(plan_animation(s, s.outputs[0], root), Catch::Contains("needs about") && Catch::Contains("huge.toml"));
    CHECK(!fs::exists(root / "huge.toml"));
  }
}
