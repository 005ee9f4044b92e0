// The GL backends side by side [gl][backends] (built when both EGL and OSMesa are compiled in):
// each says what it is and runs llvmpipe, one backend at a time per process, and both draw the
// same bytes: frames of scenes/swing.toml and the figure of scenes/paper_fig2.toml rendered through
// each, decoded from their PNGs and compared pixel by pixel.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "gl/context.hpp"
#include "gl/gl.hpp"
#include "image/png.hpp"
#include "output/scene_outputs.hpp"
#include "scene/scene.hpp"

using namespace cardan;

namespace {

// Sets the process-wide backend request for a scope, as `--gl` does (nothing else sets it here).
struct RequestScope {
  explicit RequestScope(gl::Backend b) { gl::set_backend_request(b); }
  ~RequestScope() { gl::set_backend_request(std::nullopt); }
};

// Sets an environment variable for a scope.
struct EnvScope {
  std::string name;
  std::string old;
  bool had;
  EnvScope(const char* n, const char* value) : name(n), had(std::getenv(n) != nullptr) {
    if (had) old = std::getenv(n);
    setenv(n, value, 1);
  }
  ~EnvScope() {
    if (had) setenv(name.c_str(), old.c_str(), 1);
    else unsetenv(name.c_str());
  }
};

// Every PNG the production paths write for a small swing clip and the paper's Fig. 2, rendered
// through `backend` under `root`, in output order.
std::vector<std::filesystem::path> render_all(gl::Backend backend, const std::filesystem::path& root) {
  const RequestScope scope(backend);
  std::filesystem::remove_all(root);
  const SceneSpec swing = load_scene(CARDAN_SOURCE_DIR "/scenes/swing.toml",
                                     {"simulation.t_end=3", "output[0].width=320", "output[0].height=180",
                                      "output[0].fps=2", "output[0].t_start=1.0", "output[0].t_end=2.0"});
  output::SceneRenderOptions o;
  o.only = "swing";
  o.quiet = true;
  std::vector<std::filesystem::path> files = output::render_scene(swing, root, o).files;
  REQUIRE(files.size() == 3);
  const SceneSpec fig2 = load_scene(CARDAN_SOURCE_DIR "/scenes/paper_fig2.toml",
                                    {"simulation.t_end=20", "poincare.periods=40", "poincare.transient=5",
                                     "output[0].width=660", "output[0].height=200", "output[0].dpi=60"});
  o.only.clear();
  for (const auto& f : output::render_scene(fig2, root, o).files) files.push_back(f);
  return files;
}

// "" when the two images have the same size and RGBA bytes, else what differs.
std::string difference(const image::Rgba8& a, const image::Rgba8& b) {
  if (a.width != b.width || a.height != b.height)
    return "sizes " + std::to_string(a.width) + "x" + std::to_string(a.height) + " and " + std::to_string(b.width) +
           "x" + std::to_string(b.height);
  std::size_t count = 0, first = a.pixels.size();
  int largest = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    if (a.pixels[i] != b.pixels[i]) {
      ++count;
      first = std::min(first, i);
      largest = std::max(largest, std::abs(int(a.pixels[i]) - int(b.pixels[i])));
    }
  if (count == 0) return "";
  const std::size_t px = first / 4;
  std::ostringstream s;
  s << count << " of " << a.pixels.size() << " bytes differ, by up to " << largest << "; the first at pixel ("
    << px % a.width << ", " << px / a.width << ") channel " << first % 4 << ": " << int(a.pixels[first]) << " against "
    << int(b.pixels[first]);
  return s.str();
}

}  // namespace

TEST_CASE("GL backends: each names itself and runs llvmpipe", "[gl][backends]") {
  {
    const gl::Context egl(gl::Backend::egl);
    CHECK((egl.info().backend == "egl-surfaceless" || egl.info().backend == "egl-device"));
    CHECK(egl.info().renderer.rfind("llvmpipe", 0) == 0);
    CHECK(egl.info().version.rfind("4.5", 0) == 0);
    // auto follows the live context's backend; another backend beside it is refused.
    const gl::Context follower(gl::Backend::automatic);
    CHECK(follower.info().backend == egl.info().backend);
    CHECK_THROWS_WITH(gl::Context(gl::Backend::osmesa), Catch::Contains("one backend at a time"));
  }
  const gl::Context osmesa(gl::Backend::osmesa);
  CHECK(osmesa.info().backend == "osmesa");
  CHECK(osmesa.info().renderer.rfind("llvmpipe", 0) == 0);
  CHECK(osmesa.info().version.rfind("4.5", 0) == 0);
  // The functions were loaded again from OSMesa: they work on its context.
  GLint samples = 0;
  gl::GetIntegerv(GL_MAX_SAMPLES, &samples);
  CHECK(samples == osmesa.info().max_samples);
}

TEST_CASE("GL backends: the request from --gl, CARDAN_GL or auto", "[gl][backends]") {
  CHECK(gl::compiled_backends() == std::vector<std::string>{"egl", "osmesa"});
  CHECK(gl::parse_backend("osmesa", "--gl") == gl::Backend::osmesa);
  CHECK_THROWS_WITH(gl::parse_backend("vulkan", "--gl"),
                    "--gl: unknown GL backend \"vulkan\" (expected auto, egl or osmesa)");
  {
    const EnvScope env("CARDAN_GL", "osmesa");
    CHECK(gl::backend_request() == gl::Backend::osmesa);
    const RequestScope scope(gl::Backend::egl);
    CHECK(gl::backend_request() == gl::Backend::egl);   // the flag wins over the environment
  }
  {
    const EnvScope env("CARDAN_GL", "");
    CHECK(gl::backend_request() == gl::Backend::automatic);
  }
  {
    const EnvScope env("CARDAN_GL", "bogus");
    CHECK_THROWS_WITH(gl::backend_request(), "CARDAN_GL: unknown GL backend \"bogus\" (expected auto, egl or osmesa)");
    CHECK_THROWS_WITH(gl::Context(), Catch::Contains("CARDAN_GL: unknown GL backend"));
  }
}

TEST_CASE("GL backends: EGL and OSMesa draw the same bytes, frames and a figure", "[gl][backends]") {
  const std::filesystem::path root = std::filesystem::temp_directory_path() / "cardan_test_backends";
  const auto egl = render_all(gl::Backend::egl, root / "egl");
  const auto osmesa = render_all(gl::Backend::osmesa, root / "osmesa");
  REQUIRE(egl.size() == 4);
  REQUIRE(osmesa.size() == egl.size());
  for (std::size_t i = 0; i < egl.size(); ++i) {
    INFO(egl[i].string() << " against " << osmesa[i].string());
    CHECK(std::filesystem::relative(egl[i], root / "egl") == std::filesystem::relative(osmesa[i], root / "osmesa"));
    CHECK(difference(image::read_png(egl[i]), image::read_png(osmesa[i])) == "");
  }
  std::filesystem::remove_all(root);
}
