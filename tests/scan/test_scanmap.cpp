// The scanmap figure kind: cells coloured by family (regular blues, chaotic reds) split at the
// threshold, where the axes say (angles in degrees), markers, a colour bar; drawn by GL [gl]
// and written as PDF and rasterised back by pdftoppm [vector]. The cells here are made up, so
// which family each belongs to is known; tests/scan/scan_cli_test.sh does the same on a scan
// computed by `cardan render`.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>

#include <unistd.h>

#include "gl/context.hpp"
#include "image/png.hpp"
#include "plot/figure_output.hpp"
#include "plot/gl_plot.hpp"
#include "plot/layout.hpp"
#include "plot/vector_plot.hpp"
#include "scene/scene.hpp"
#include "scan_scene.hpp"

using namespace cardan;
using namespace cardan::plot;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

gl::Context& context() {
  static gl::Context ctx;
  return ctx;
}

const char* kOutputs = R"(
[[output]]
name = "map"
kind = "scanmap"
width = 640
height = 420
dpi = 100
markers = [[34.5, 0.1]]
)";

// 4 x 3 cells: chaotic where ix >= 2 and iy >= 1 (MEGNO values far above 2), regular elsewhere
// (about 2, one stable periodic cell near 0); threshold 2.5.
ScanData made_up_scan(const SceneSpec& spec) {
  ScanData d;
  d.x_key = spec.scan->x.key;
  d.y_key = spec.scan->y.key;
  d.x_values = spec.scan->x.values;
  d.y_values = spec.scan->y.values;
  for (std::size_t iy = 0; iy < 3; ++iy)
    for (std::size_t ix = 0; ix < 4; ++ix) {
      const bool chaotic = ix >= 2 && iy >= 1;
      d.values.push_back(chaotic ? 6.0 + 4.0 * static_cast<double>(ix + iy) : ix == 0 && iy == 0 ? 0.3 : 2.0 + 0.01 * static_cast<double>(ix));
      d.chaotic.push_back(chaotic);
    }
  d.indicator = Indicator::megno;
  d.threshold = 2.5;
  d.periods = spec.scan->periods;
  return d;
}

const std::uint8_t* pixel(const image::Rgba8& im, int x, int y) {
  return &im.pixels[(static_cast<std::size_t>(y) * im.width + x) * 4];
}

// The families by hue, independent of the colour ramps: blue well above red, or the reverse.
bool bluish(const std::uint8_t* p) { return p[2] > p[0] + 40; }
bool reddish(const std::uint8_t* p) { return p[0] > p[2] + 40; }

// The scene, its scanmap of the made-up cells, laid out.
struct Drawn {
  SceneSpec spec = parse_scene(test::scan_scene_text(kOutputs), "scan_test.toml");
  Figure figure;
  FontCache fonts;
  FigureLayout layout;
  Drawn() {
    FigureData data;
    data.scan = made_up_scan(spec);
    figure = build_figure(spec, *spec.output("map"), data);
    layout = layout_figure(figure, fonts);
  }
};

// Checks every cell's pixel at its centre (x in the scene's units, y drawn in degrees), the
// marker's, and the two ends of the colour bar, in an image of the figure.
void check_families(const image::Rgba8& im, const Drawn& d) {
  const PanelGeometry& g = d.layout.panels[0];
  const ScanSpec& scan = *d.spec.scan;
  for (std::size_t iy = 0; iy < 3; ++iy)
    for (std::size_t ix = 0; ix < 4; ++ix) {
      // Off the marker at (34.5, 0.1): a quarter cell from the centre.
      const int px = static_cast<int>(std::floor(g.px(scan.x.values[ix] + 0.3)));
      const int py = static_cast<int>(std::floor(g.py(kDeg * scan.y.values[iy])));
      const std::uint8_t* p = pixel(im, px, py);
      INFO("cell ix " << ix << ", iy " << iy << " at pixel " << px << ", " << py << ": rgb " << int(p[0]) << " "
                      << int(p[1]) << " " << int(p[2]));
      if (ix >= 2 && iy >= 1) CHECK(reddish(p));
      else CHECK(bluish(p));
    }
  const std::uint8_t* m = pixel(im, static_cast<int>(std::floor(g.px(34.5))), static_cast<int>(std::floor(g.py(kDeg * 0.1))));
  CHECK(m[0] + m[1] + m[2] < 120);   // the marker's black dot
  // The colour bar: the first coloured column right of the plot area, near its top and bottom.
  auto bar_pixel = [&](int y) -> const std::uint8_t* {
    for (int x = static_cast<int>(g.plot.x1) + 2; x < im.width; ++x) {
      const std::uint8_t* p = pixel(im, x, y);
      if (bluish(p) || reddish(p)) return p;
    }
    return nullptr;
  };
  const std::uint8_t* top = bar_pixel(static_cast<int>(g.plot.y0) + 3);
  const std::uint8_t* bottom = bar_pixel(static_cast<int>(g.plot.y1) - 4);
  REQUIRE(top);
  REQUIRE(bottom);
  CHECK(reddish(top));
  CHECK(bluish(bottom));
}

}  // namespace

TEST_CASE("scan colours: regular in blues, chaotic in reds, shaded by value", "[scan][scanmap]") {
  const Color deep = scan_color(0.0, false, 0, 2.5, 20), pale = scan_color(2.4, false, 0, 2.5, 20);
  const Color light = scan_color(2.6, true, 0, 2.5, 20), dark = scan_color(20, true, 0, 2.5, 20);
  for (const Color& c : {deep, pale}) CHECK(c.b > c.r + 0.15f);
  for (const Color& c : {light, dark}) CHECK(c.r > c.b + 0.15f);
  // Lighter towards the threshold from both sides.
  CHECK(deep.r + deep.g + deep.b < pale.r + pale.g + pale.b);
  CHECK(dark.r + dark.g + dark.b < light.r + light.g + light.b);
  // The family is the verdict's, whatever the value; values beyond the range are clamped.
  const Color odd = scan_color(1.0, true, 0, 2.5, 20);
  CHECK(odd.r > odd.b);
  CHECK(scan_color(100, true, 0, 2.5, 20).r == dark.r);
}

TEST_CASE("axis labels of scan keys carry the link and the unit, angles in degrees", "[scan][scanmap]") {
  CHECK(key_label("model.link[*].stiffness").symbol == "k");
  CHECK(key_label("model.link[*].stiffness").unit == "N m/rad");
  CHECK(key_label("model.link[1].stiffness").symbol == "k_{2}");
  const KeyLabel phi = key_label("initial.phi[1]");
  CHECK(phi.symbol == "\\phi_{2}(0)");
  CHECK(phi.unit == "deg");
  CHECK(phi.scale == Approx(kDeg));
  CHECK(key_label("initial.dtheta[0]").symbol == "d\\theta_{1}/dt(0)");
  CHECK(key_label("initial.dtheta[0]").scale == 1);
  CHECK(key_label("model.link[0].inertia[2]").symbol == "I_{3} of link 1");
  CHECK(key_label("model.omega").unit == "rad/s");
}

TEST_CASE("a scanmap's heat map is the cells' colours on the pixels their cells cover", "[scan][scanmap]") {
  const Drawn d;
  const ImageCmd* heat = nullptr;
  for (const DrawCmd& c : d.layout.draw.commands)
    if (const auto* i = std::get_if<ImageCmd>(&c); i && !heat) heat = i;
  REQUIRE(heat);
  const PanelGeometry& g = d.layout.panels[0];
  CHECK(heat->x == static_cast<int>(g.plot.x0));
  CHECK(heat->width == static_cast<int>(g.plot.x1 - g.plot.x0));
  const Panel& p = d.figure.panels[0];
  REQUIRE(p.heat);
  // Cell edges midway between the scan values: 33 .. 37.5 in steps of 1.5 -> edges at 32.25 .. 38.25.
  CHECK(p.heat->x_edges.front() == Approx(32.25));
  CHECK(p.heat->x_edges.back() == Approx(38.25));
  CHECK(p.heat->y_edges[1] == Approx(kDeg * 0.0505));
  auto at = [&](double x, double y) {
    const int px = static_cast<int>(std::floor(g.px(x))) - heat->x, py = static_cast<int>(std::floor(g.py(y))) - heat->y;
    return &heat->rgba[(static_cast<std::size_t>(py) * heat->width + px) * 4];
  };
  // Either side of the edge between ix 1 (34.5) and ix 2 (36) at iy 2: regular, then chaotic.
  const double y2 = kDeg * 0.3;
  CHECK(bluish(at(35.25 - 0.05, y2)));
  CHECK(reddish(at(35.25 + 0.05, y2)));
}

TEST_CASE("a scanmap drawn by GL: each cell's pixel in its family, the marker, the colour bar", "[scan][scanmap][gl]") {
  Drawn d;
  context().make_current();
  GlPlotter plotter;
  const image::Rgba8 im = plotter.draw(d.layout.draw);
  REQUIRE(im.width == 640);
  check_families(im, d);
}

TEST_CASE("a scanmap as PDF: the same families where pdftoppm draws them, the labels as text", "[scan][scanmap][vector]") {
  Drawn d;
  const fs::path dir = fs::temp_directory_path() / ("cardan_scanmap_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path pdf = dir / "map.pdf";
  write_vector_figure(d.layout.draw, d.figure.dpi, VectorFormat::pdf, pdf);
  const std::string png_stem = (dir / "map").string();
  REQUIRE(std::system(("pdftoppm -png -r 100 -singlefile '" + pdf.string() + "' '" + png_stem + "'").c_str()) == 0);
  const image::Rgba8 im = image::read_png(png_stem + ".png");
  REQUIRE(im.width == 640);
  check_families(im, d);
  REQUIRE(std::system(("pdftotext '" + pdf.string() + "' '" + (dir / "map.txt").string() + "'").c_str()) == 0);
  std::ifstream in(dir / "map.txt");
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  CHECK(text.find("k [N m/rad]") != std::string::npos);
  CHECK(text.find("(0) [deg]") != std::string::npos);
  CHECK(text.find("MEGNO") != std::string::npos);
  fs::remove_all(dir);
}
