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
#include "output/png_sequence.hpp"
#include "output/scene_outputs.hpp"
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

// Renders output `index` as `cardan render --only` does (`threads` encoding threads).
void render_output(const SceneSpec& scene, std::size_t index, const fs::path& root, int threads) {
  output::SceneRenderOptions o;
  o.only = scene.outputs[index].name;
  o.threads = threads;
  o.quiet = true;
  output::render_scene(scene, root, o);
}

// The plan (camera, frame times) of output `index`, from the same run the render makes.
struct Planned {
  runs::Results results;
  AnimationPlan plan;
  fs::path dir;
};
Planned planned(const SceneSpec& scene, std::size_t index, const fs::path& root) {
  Planned p;
  p.results = runs::SceneRuns(scene).run(output::scene_run_plan(scene));
  const runs::Record& r = *p.results.scene;
  const auto rows = r.rows(animation_frame_times(scene.outputs[index].animation));
  p.plan = plan_animation(scene, scene.outputs[index], *r.model, [&](std::size_t i) { return r.state(rows[i]); });
  p.dir = root / scene.name / scene.outputs[index].name;
  return p;
}
using output::frame_name;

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
    const Planned pl = planned(scene, static_cast<std::size_t>(index), root);
    const AnimationPlan& plan = pl.plan;
    REQUIRE(plan.times.size() == static_cast<std::size_t>(frames));
    render_output(scene, static_cast<std::size_t>(index), root, 2);
    CHECK(listing(pl.dir).size() == static_cast<std::size_t>(frames));
    for (int i = 0; i < frames; ++i) {
      const double t = t_start + i / fps;
      const double theta = kA * std::cos(2 * std::numbers::pi * t);
      // P_2 = -L (cos phi sin theta, -sin phi, cos phi cos theta) with phi = 0 (docs/model.md).
      const Eigen::Vector3d tip(-std::sin(theta), 0, -std::cos(theta));
      const Eigen::Vector3d mirrored(std::sin(theta), 0, -std::cos(theta));
      const image::Rgba8 img = image::read_png(pl.dir / frame_name(i));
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
  const std::vector<double> times = animation_frame_times(scene.outputs[0].animation);
  REQUIRE(times.size() == 3);   // 0.3, 0.55, 0.8
  CHECK(times[2] == Approx(0.8).epsilon(1e-15));
  render_output(scene, 0, root, 1);
  const fs::path dir = root / "names" / "clip";
  CHECK(listing(dir) == std::vector<std::string>{"frame_000000.png", "frame_000001.png", "frame_000002.png"});
  const image::Rgba8 img = image::read_png(dir / "frame_000001.png");
  CHECK(img.width == 96);
  CHECK(img.height == 64);
  // Opaque: every alpha 255 (the frame is what the renderer showed over its background).
  for (std::size_t k = 3; k < img.pixels.size(); k += 4) REQUIRE(img.pixels[k] == 255);

  scene = parse_scene(swing_scene(outputs), "names.toml", {"output[0].t_end=0.4"});
  render_output(scene, 0, root, 1);
  CHECK(listing(dir) == std::vector<std::string>{"frame_000000.png"});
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
  render_output(scene, 0, a, 1);
  render_output(scene, 0, b, 3);
  const fs::path da = a / "det" / "det", db = b / "det" / "det";
  REQUIRE(listing(da).size() == 7);
  std::vector<std::string> first;
  for (std::int64_t i = 0; i < 7; ++i) {
    const std::string fa = slurp(da / frame_name(i));
    CHECK(!fa.empty());
    CHECK(fa == slurp(db / frame_name(i)));
    first.push_back(fa);
  }
  // The frames differ from each other (the chain moves), and a rerun gives the same bytes.
  CHECK(first[0] != first[6]);
  render_output(scene, 0, a, 2);
  for (std::int64_t i = 0; i < 7; ++i) CHECK(first[static_cast<std::size_t>(i)] == slurp(da / frame_name(i)));
}

TEST_CASE("animation: bad keys and impossible sizes are refused with their location") {
  auto scene_with = [](const std::string& keys) {
    return swing_scene("[[output]]\nname = \"x\"\nkind = \"animation\"\n" + keys);
  };
  const fs::path root = fresh_dir("refused");
  CHECK_THROWS_WITH(parse_scene(scene_with("width = 20000\n"), "big.toml"),
                    Catch::Contains("big.toml:") && Catch::Contains("output[0].width"));
  CHECK_THROWS_WITH(parse_scene(scene_with("fps = 30\nt_start = 2.0\nt_end = 1.0\n"), "order.toml"),
                    Catch::Contains("before t_start"));
  CHECK_THROWS_WITH(parse_scene(scene_with("widht = 100\n"), "typo.toml"), Catch::Contains("widht"));
  {
    // 16384 x 16384 with 16 samples needs about 40 GB, and is beyond llvmpipe's 16 samples or its
    // largest render target: refused before any allocation, naming the scene position.
    const SceneSpec s = parse_scene(scene_with("width = 16384\nheight = 16384\nsamples = 16\n"), "huge.toml");
    const std::uint64_t need = animation_memory_bytes(16384, 16384, 16, 4);
    CHECK(need > (36ull << 30));
    output::SceneRenderOptions o;
    o.quiet = true;
    CHECK_THROWS_WITH(output::render_scene(s, root, o), Catch::Contains("huge.toml:") && Catch::Contains("output[0]"));
    CHECK(!fs::exists(root / "huge"));
  }
}
