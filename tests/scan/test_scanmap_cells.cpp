// A scanmap of evenly spaced cells (a [scan] of from/to/count on both axes) is one image of a
// texel per cell, stretched over the plot area: the texels are the cells' colours (top row the
// last cell row); GL draws every pixel of the plot area in the colour of the cell under its
// centre, as computed here from the cell edges; the PDF holds one image of nx x ny (pdfimages),
// and pdftoppm draws each cell's centre in its family. Made-up cells: 7 x 5, chaotic on the
// anti-diagonal band, so a mix-up of rows or columns shows.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>

#include "gl/context.hpp"
#include "image/png.hpp"
#include "plot/figure_output.hpp"
#include "plot/gl_plot.hpp"
#include "plot/layout.hpp"
#include "plot/vector_plot.hpp"
#include "scan_scene.hpp"
#include "scene/scene.hpp"
#include "work_dir.hpp"

using namespace cardan;
using namespace cardan::plot;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kNx = 7, kNy = 5;

const char* kOutputs = R"(
[[output]]
name = "map"
kind = "scanmap"
width = 640
height = 420
dpi = 100
)";

bool chaotic_cell(std::size_t ix, std::size_t iy) { return ix + iy >= 5 && ix + iy <= 6; }

struct Drawn {
  SceneSpec spec = parse_scene(test::scan_scene_text(kOutputs), "scan_test.toml",
                               {"scan.x={key=\"model.link[*].stiffness\", from=33.0, to=37.5, count=7}",
                                "scan.y={key=\"initial.phi[1]\", from=0.0, to=0.3, count=5}"});
  ScanData scan;
  Figure figure;
  FontCache fonts;
  FigureLayout layout;
  Drawn() {
    scan.x_key = spec.scan->x.key;
    scan.y_key = spec.scan->y.key;
    scan.x_values = spec.scan->x.values;
    scan.y_values = spec.scan->y.values;
    for (std::size_t iy = 0; iy < kNy; ++iy)
      for (std::size_t ix = 0; ix < kNx; ++ix) {
        scan.values.push_back(chaotic_cell(ix, iy) ? 8.0 + static_cast<double>(ix) : 1.0 + 0.2 * static_cast<double>(iy));
        scan.chaotic.push_back(chaotic_cell(ix, iy));
      }
    scan.indicator = Indicator::megno;
    scan.threshold = 2.5;
    FigureData data;
    data.scan = scan;
    figure = build_figure(spec, *spec.output("map"), data);
    layout = layout_figure(figure, fonts);
  }
  const ImageCmd& heat() const {
    for (const DrawCmd& c : layout.draw.commands)
      if (const auto* i = std::get_if<ImageCmd>(&c)) return *i;
    throw std::runtime_error("no image");
  }
  // The cell under the centre of figure pixel (px, py), from the heat map's edges; -1 outside.
  std::pair<int, int> cell_at(int px, int py) const {
    const PanelGeometry& g = layout.panels[0];
    const HeatMap& h = *figure.panels[0].heat;
    const double x = g.x.lo + (px + 0.5 - g.plot.x0) / (g.plot.x1 - g.plot.x0) * (g.x.hi - g.x.lo);
    const double y = g.y.hi - (py + 0.5 - g.plot.y0) / (g.plot.y1 - g.plot.y0) * (g.y.hi - g.y.lo);
    const auto ix = std::upper_bound(h.x_edges.begin(), h.x_edges.end(), x) - h.x_edges.begin() - 1;
    const auto iy = std::upper_bound(h.y_edges.begin(), h.y_edges.end(), y) - h.y_edges.begin() - 1;
    return {static_cast<int>(ix), static_cast<int>(iy)};
  }
  // Whether pixel centre (px + 0.5) lies within `eps` px of a cell edge along x or y.
  bool near_edge(int px, int py, double eps) const {
    const PanelGeometry& g = layout.panels[0];
    const double fx = (px + 0.5 - g.plot.x0) / (g.plot.x1 - g.plot.x0) * kNx;
    const double fy = (py + 0.5 - g.plot.y0) / (g.plot.y1 - g.plot.y0) * kNy;
    return std::fabs(fx - std::round(fx)) * (g.plot.x1 - g.plot.x0) / kNx < eps ||
           std::fabs(fy - std::round(fy)) * (g.plot.y1 - g.plot.y0) / kNy < eps;
  }
};

std::array<std::uint8_t, 4> color_bytes(const Color& c) {
  auto b = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return {b(c.r), b(c.g), b(c.b), b(c.a)};
}

bool bluish(const std::uint8_t* p) { return p[2] > p[0] + 40; }
bool reddish(const std::uint8_t* p) { return p[0] > p[2] + 40; }

}  // namespace

TEST_CASE("an even scanmap is one texel a cell, stretched over the plot area", "[scan][scanmap]") {
  const Drawn d;
  const ImageCmd& img = d.heat();
  const PanelGeometry& g = d.layout.panels[0];
  CHECK(img.width == static_cast<int>(kNx));
  CHECK(img.height == static_cast<int>(kNy));
  CHECK(img.x == static_cast<int>(g.plot.x0));
  CHECK(img.y == static_cast<int>(g.plot.y0));
  CHECK(img.shown_width() == static_cast<int>(g.plot.x1 - g.plot.x0));
  CHECK(img.shown_height() == static_cast<int>(g.plot.y1 - g.plot.y0));
  const HeatMap& h = *d.figure.panels[0].heat;
  for (std::size_t row = 0; row < kNy; ++row)
    for (std::size_t ix = 0; ix < kNx; ++ix) {
      const std::size_t iy = kNy - 1 - row;   // the top row is the highest y
      const auto want = color_bytes(h.colors[iy * kNx + ix]);
      const std::uint8_t* t = &img.rgba[(row * kNx + ix) * 4];
      INFO("texel " << ix << ", " << row);
      CHECK(std::equal(want.begin(), want.end(), t));
      CHECK((chaotic_cell(ix, iy) ? reddish(t) : bluish(t)));
    }
}

TEST_CASE("a scan with uneven cells keeps the pixel-by-pixel image", "[scan][scanmap]") {
  // The test scene's own y values, 0.001, 0.1, 0.3, are not evenly spaced.
  const SceneSpec spec = parse_scene(test::scan_scene_text(kOutputs), "scan_test.toml");
  ScanData scan;
  scan.x_key = spec.scan->x.key;
  scan.y_key = spec.scan->y.key;
  scan.x_values = spec.scan->x.values;
  scan.y_values = spec.scan->y.values;
  scan.values.assign(12, 1.0);
  scan.chaotic.assign(12, false);
  scan.threshold = 2.5;
  FigureData data;
  data.scan = scan;
  const Figure f = build_figure(spec, *spec.output("map"), data);
  FontCache fonts;
  const FigureLayout layout = layout_figure(f, fonts);
  const ImageCmd* img = nullptr;
  for (const DrawCmd& c : layout.draw.commands)
    if (const auto* i = std::get_if<ImageCmd>(&c); i && !img) img = i;
  REQUIRE(img);
  CHECK(img->width == static_cast<int>(layout.panels[0].plot.x1 - layout.panels[0].plot.x0));
  CHECK(img->draw_width == 0);
}

TEST_CASE("GL draws an even scanmap's pixels in the colour of the cell under each centre", "[scan][scanmap][gl]") {
  const Drawn d;
  static gl::Context ctx;
  ctx.make_current();
  GlPlotter plotter;
  const image::Rgba8 im = plotter.draw(d.layout.draw);
  const PanelGeometry& g = d.layout.panels[0];
  const HeatMap& h = *d.figure.panels[0].heat;
  // Inside the frame (drawn on the plot area's border) every pixel is its cell's colour; a pixel
  // whose centre lies on an edge (to 1e-3 px) may take either side.
  std::size_t checked = 0, wrong = 0;
  for (int py = static_cast<int>(g.plot.y0) + 2; py < static_cast<int>(g.plot.y1) - 2; ++py)
    for (int px = static_cast<int>(g.plot.x0) + 2; px < static_cast<int>(g.plot.x1) - 2; ++px) {
      if (d.near_edge(px, py, 1e-3)) continue;
      const auto [ix, iy] = d.cell_at(px, py);
      const auto want = color_bytes(h.colors[static_cast<std::size_t>(iy) * kNx + static_cast<std::size_t>(ix)]);
      const std::uint8_t* p = &im.pixels[(static_cast<std::size_t>(py) * im.width + px) * 4];
      ++checked;
      if (!std::equal(want.begin(), want.begin() + 3, p)) {
        if (wrong++ < 5) UNSCOPED_INFO("pixel " << px << ", " << py << " (cell " << ix << ", " << iy << "): " << int(p[0]) << " "
                                                << int(p[1]) << " " << int(p[2]) << ", not " << int(want[0]) << " "
                                                << int(want[1]) << " " << int(want[2]));
      }
    }
  CHECK(checked > 100000);
  CHECK(wrong == 0);
}

TEST_CASE("an even scanmap's PDF holds one image of the cells' size", "[scan][scanmap][vector]") {
  const Drawn d;
  const fs::path dir = testing::work_dir("cardan_scanmap_cells_test", "pdf");
  const fs::path pdf = dir / "map.pdf";
  write_vector_figure(d.layout.draw, d.figure.dpi, VectorFormat::pdf, pdf);
  const fs::path list = dir / "images.txt";
  REQUIRE(std::system(("pdfimages -list '" + pdf.string() + "' > '" + list.string() + "'").c_str()) == 0);
  std::ifstream in(list);
  std::string line;
  std::vector<std::pair<int, int>> sizes;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    int page = 0, num = 0, w = 0, h = 0;
    std::string type;
    if (row >> page >> num >> type >> w >> h && type == "image") sizes.emplace_back(w, h);
  }
  INFO("pdfimages -list: " << sizes.size() << " images");
  CHECK(std::find(sizes.begin(), sizes.end(), std::make_pair(static_cast<int>(kNx), static_cast<int>(kNy))) != sizes.end());
  // Rasterised back: each cell's centre in its family.
  const std::string stem = (dir / "map").string();
  REQUIRE(std::system(("pdftoppm -png -r 100 -singlefile '" + pdf.string() + "' '" + stem + "'").c_str()) == 0);
  const image::Rgba8 im = image::read_png(stem + ".png");
  const PanelGeometry& g = d.layout.panels[0];
  for (std::size_t iy = 0; iy < kNy; ++iy)
    for (std::size_t ix = 0; ix < kNx; ++ix) {
      const int px = static_cast<int>(g.plot.x0 + (ix + 0.5) / kNx * (g.plot.x1 - g.plot.x0));
      const int py = static_cast<int>(g.plot.y1 - (iy + 0.5) / kNy * (g.plot.y1 - g.plot.y0));
      const std::uint8_t* p = &im.pixels[(static_cast<std::size_t>(py) * im.width + px) * 4];
      INFO("cell " << ix << ", " << iy << ": " << int(p[0]) << " " << int(p[1]) << " " << int(p[2]));
      CHECK((chaotic_cell(ix, iy) ? reddish(p) : bluish(p)));
    }
}

TEST_CASE("an even scanmap's SVG holds the cells at the figure's pixels (SVG names no filter)", "[scan][scanmap][vector]") {
  const Drawn d;
  const fs::path dir = testing::work_dir("cardan_scanmap_cells_test", "svg");
  const fs::path svg = dir / "map.svg";
  write_vector_figure(d.layout.draw, d.figure.dpi, VectorFormat::svg, svg);
  std::ifstream in(svg);
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  const PanelGeometry& g = d.layout.panels[0];
  const std::string plot_size = "width=\"" + std::to_string(static_cast<int>(g.plot.x1 - g.plot.x0)) + "\" height=\"" +
                                std::to_string(static_cast<int>(g.plot.y1 - g.plot.y0)) + "\"";
  CHECK(text.find("<image id=\"image") != std::string::npos);
  CHECK(text.find(plot_size) != std::string::npos);
  CHECK(text.find("width=\"7\" height=\"5\"") == std::string::npos);
}
