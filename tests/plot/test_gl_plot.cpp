// Drawn figures [gl]: pixels where the layout says, tick labels at their ticks.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "plot/gl_plot.hpp"
#include "gl/context.hpp"

using namespace cardan;
using namespace cardan::plot;

namespace {

gl::Context& context() {
  static gl::Context ctx;
  return ctx;
}

// Luma darkness 0 (white) .. 255 (black) of pixel (x, y).
int dark(const image::Rgba8& im, int x, int y) {
  const std::uint8_t* p = &im.pixels[(static_cast<std::size_t>(y) * im.width + x) * 4];
  return 255 - (p[0] * 299 + p[1] * 587 + p[2] * 114) / 1000;
}

Figure bare_figure(int w, int h) {
  Figure f;
  f.width = w;
  f.height = h;
  f.dpi = 100;
  Panel p;
  p.x.min = 0;
  p.x.max = 10;
  p.y.min = 0;
  p.y.max = 10;
  f.panels.push_back(p);
  return f;
}

}  // namespace

TEST_CASE("a scatter point lands on the pixel its coordinates map to", "[plot][gl]") {
  Figure f = bare_figure(640, 480);
  Series s;
  s.kind = SeriesKind::scatter;
  s.x = {2.5, 7.25};
  s.y = {3.0, 8.5};
  s.point_size = 3;   // pt: 4.2 px at 100 dpi
  s.auto_color = false;
  s.color = {1, 0, 0, 1};
  f.panels[0].series.push_back(s);
  FontCache fonts;
  FigureLayout l;
  image::Rgba8 im = render_figure(f, l, fonts, &context());
  REQUIRE(im.width == 640);
  REQUIRE(im.height == 480);
  const PanelGeometry& g = l.panels[0];
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    int px = static_cast<int>(std::floor(g.px(s.x[k])));
    int py = static_cast<int>(std::floor(g.py(s.y[k])));
    const std::uint8_t* c = &im.pixels[(static_cast<std::size_t>(py) * im.width + px) * 4];
    CHECK(int(c[0]) > 240);   // red
    CHECK(int(c[1]) < 20);
    CHECK(int(c[2]) < 20);
    // 4 px away: background.
    const std::uint8_t* o = &im.pixels[(static_cast<std::size_t>(py) * im.width + px + 5) * 4];
    CHECK(int(o[1]) > 240);
  }
  // The same point with y flipped would be white: the image is top row first.
  int px = static_cast<int>(std::floor(g.px(2.5)));
  int py_wrong = static_cast<int>(std::floor(g.plot.y0 + g.plot.y1 - g.py(3.0)));
  CHECK(dark(im, px, py_wrong) < 10);
}

TEST_CASE("a line of width w darkens w pixels across", "[plot][gl]") {
  Figure f = bare_figure(400, 300);
  Series s;
  s.x = {0, 10};
  s.y = {5, 5};
  s.width = 3 * 72.0 / 100;   // 3 px
  f.panels[0].series.push_back(s);
  FontCache fonts;
  FigureLayout l;
  image::Rgba8 im = render_figure(f, l, fonts, &context());
  const PanelGeometry& g = l.panels[0];
  int x = static_cast<int>((g.plot.x0 + g.plot.x1) / 2);
  double sum = 0;
  for (int y = static_cast<int>(g.plot.y0) + 2; y < static_cast<int>(g.plot.y1) - 2; ++y) {
    sum += dark(im, x, y) / 255.0;
  }
  CHECK(sum == Approx(3.0).margin(0.35));
  double yc = g.py(5);
  CHECK(dark(im, x, static_cast<int>(std::floor(yc))) > 240);
}

TEST_CASE("tick labels are drawn where the axis puts them", "[plot][gl]") {
  Figure f = bare_figure(800, 600);
  f.panels[0].x.min = 0;
  f.panels[0].x.max = 1;
  f.font_size = 12;
  FontCache fonts;
  FigureLayout l;
  image::Rgba8 im = render_figure(f, l, fonts, &context());
  const PanelGeometry& g = l.panels[0];
  REQUIRE(g.x_ticks.size() >= 3);
  // Below the frame and ticks, the dark pixels form one blob per label, centred on its tick.
  int y0 = static_cast<int>(g.plot.y1) + 8, y1 = std::min(im.height, y0 + 40);
  std::vector<int> column(im.width, 0);
  for (int x = std::max(0, static_cast<int>(g.plot.x0) - 30); x < std::min(im.width, static_cast<int>(g.plot.x1) + 30); ++x)
    for (int y = y0; y < y1; ++y) column[x] += dark(im, x, y) > 100;
  std::vector<double> centres;
  for (int x = 0; x < im.width;) {
    if (!column[x]) {
      ++x;
      continue;
    }
    int a = x;
    // A label's glyphs are less than 8 px apart; labels are far more.
    auto ink_ahead = [&](int from) {
      for (int k = from; k < std::min(im.width, from + 8); ++k)
        if (column[k]) return true;
      return false;
    };
    while (x < im.width && (column[x] || ink_ahead(x + 1))) ++x;
    centres.push_back((a + x) / 2.0);
  }
  REQUIRE(centres.size() == g.x_ticks.size());
  for (std::size_t k = 0; k < centres.size(); ++k) CHECK(std::fabs(centres[k] - g.px(g.x_ticks[k].value)) < 3.0);
  // And y labels: left of the frame, one blob per label centred on its tick's row.
  int x1 = static_cast<int>(g.plot.x0) - 8;
  std::vector<int> row(im.height, 0);
  for (int y = 0; y < static_cast<int>(g.plot.y1) + 8; ++y)
    for (int x = std::max(0, x1 - 60); x < x1; ++x) row[y] += dark(im, x, y) > 100;
  std::vector<double> rows;
  for (int y = 0; y < im.height;) {
    if (!row[y]) {
      ++y;
      continue;
    }
    int a = y;
    while (y < im.height && row[y]) ++y;
    rows.push_back((a + y) / 2.0);
  }
  REQUIRE(rows.size() == g.y_ticks.size());
  for (std::size_t k = 0; k < rows.size(); ++k)
    CHECK(std::fabs(rows[rows.size() - 1 - k] - g.py(g.y_ticks[k].value)) < 2.0);
}

TEST_CASE("a y-axis label is drawn rotated, reading upwards", "[plot][gl]") {
  Figure f = bare_figure(600, 600);
  f.panels[0].y.label = "phi_2 long label";
  FontCache fonts;
  FigureLayout l;
  image::Rgba8 im = render_figure(f, l, fonts, &context());
  const PanelGeometry& g = l.panels[0];
  // Left of the tick labels, the ink is tall and narrow.
  int xmin = im.width, xmax = 0, ymin = im.height, ymax = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < static_cast<int>(g.plot.x0) - 30; ++x)
      if (dark(im, x, y) > 100) {
        xmin = std::min(xmin, x);
        xmax = std::max(xmax, x);
        ymin = std::min(ymin, y);
        ymax = std::max(ymax, y);
      }
  REQUIRE(xmax > xmin);
  CHECK(ymax - ymin > 4 * (xmax - xmin));
  CHECK(std::fabs((ymin + ymax) / 2.0 - (g.plot.y0 + g.plot.y1) / 2) < 3);
}

TEST_CASE("dashed lines have gaps of the pattern's length", "[plot][gl]") {
  Figure f = bare_figure(500, 300);
  Series s;
  s.x = {0, 10};
  s.y = {5, 5};
  s.width = 2 * 72.0 / 100;               // 2 px
  s.dash = {10 * 72.0 / 100, 5 * 72.0 / 100};   // 10 px on, 5 px off
  f.panels[0].series.push_back(s);
  FontCache fonts;
  FigureLayout l;
  image::Rgba8 im = render_figure(f, l, fonts, &context());
  const PanelGeometry& g = l.panels[0];
  int y = static_cast<int>(std::floor(g.py(5)));
  int on = 0, off = 0;
  for (int x = static_cast<int>(g.plot.x0) + 2; x < static_cast<int>(g.plot.x1) - 2; ++x) (dark(im, x, y) > 128 ? on : off)++;
  CHECK(static_cast<double>(on) / (on + off) == Approx(10.0 / 15.0).margin(0.05));
}

TEST_CASE("the same figure gives the same bytes", "[plot][gl]") {
  Figure f = bare_figure(400, 300);
  Series s;
  s.kind = SeriesKind::scatter;
  for (int k = 0; k < 5000; ++k) {
    s.x.push_back(5 + 4 * std::sin(k * 0.37));
    s.y.push_back(5 + 4 * std::cos(k * 0.51));
  }
  f.panels[0].series.push_back(s);
  f.panels[0].corner_label = "k = 35.005";
  image::Rgba8 a = render_figure(f, &context());
  image::Rgba8 b = render_figure(f, &context());
  CHECK(a.pixels == b.pixels);
}

namespace {
// 255 x what shows through black text laid out at `origin` (horizontal, or vertical when asked)
// over white: each glyph's coverage from its atlas, in its layout's place.
std::vector<double> expected_text(const TextLayout& l, int x0, int y0, bool vertical, int w, int h) {
  std::vector<double> through(static_cast<std::size_t>(w) * h, 1.0);
  for (const PlacedGlyph& g : l.glyphs)
    for (int j = 0; j < g.glyph->height; ++j)
      for (int i = 0; i < g.glyph->width; ++i) {
        // Vertical: the bitmap's rows run up the image, its columns to the right.
        const int x = vertical ? x0 + g.y + j : x0 + g.x + i;
        const int y = vertical ? y0 - g.x - i - 1 : y0 + g.y + j;
        if (x < 0 || x >= w || y < 0 || y >= h) continue;
        const int c = g.atlas->coverage[static_cast<std::size_t>(g.glyph->atlas_y + j) * g.atlas->width + g.glyph->atlas_x + i];
        through[static_cast<std::size_t>(y) * w + x] *= 1.0 - c / 255.0;
      }
  for (double& v : through) v *= 255.0;
  return through;
}

// The largest difference of the red channel from `want`.
int worst_difference(const image::Rgba8& im, const std::vector<double>& want) {
  int worst = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const double v = im.pixels[(static_cast<std::size_t>(y) * im.width + x) * 4];
      worst = std::max(worst, static_cast<int>(std::ceil(std::fabs(v - want[static_cast<std::size_t>(y) * im.width + x]))));
    }
  return worst;
}
}  // namespace

TEST_CASE("figure text lands texel for texel where its layout says", "[plot][gl]") {
  context().make_current();
  GlPlotter plotter;
  constexpr int W = 200, H = 120;
  // Two font caches in turn on one plotter, as figures are written.
  for (const char* label : {"abc x_1", "xyz \\theta_2"}) {
    FontCache fonts;
    DrawList d;
    d.width = W;
    d.height = H;
    d.background = {1, 1, 1, 1};
    TextCmd t;
    t.layout = fonts.layout(label, FontFace::sans, 20);
    t.x = 20;
    t.y = 40;
    t.color = {0, 0, 0, 1};
    TextCmd v = t;
    v.vertical = true;
    v.x = 150;
    v.y = 110;
    d.commands.push_back(t);
    d.commands.push_back(v);
    const image::Rgba8 im = plotter.draw(d);
    std::vector<double> want = expected_text(t.layout, t.x, t.y, false, W, H);
    const std::vector<double> turned = expected_text(v.layout, v.x, v.y, true, W, H);
    for (std::size_t k = 0; k < want.size(); ++k) want[k] *= turned[k] / 255.0;
    INFO(label);
    CHECK(worst_difference(im, want) <= 2);
    int ink = 0;
    for (double x : want) ink += x < 128;
    CHECK(ink > 80);
  }
}

TEST_CASE("a glyph texture follows its atlas, not the atlas's address", "[plot][gl]") {
  context().make_current();
  GlPlotter plotter;
  constexpr int W = 120, H = 60;
  // Figures are written one font cache after another on one plotter: a new cache's atlas may sit
  // where an old one was, with the same size and revision. Here it does, by construction.
  GlyphAtlas slot;
  for (const char* label : {"abc", "xyz"}) {
    FontCache fonts;
    DrawList d;
    d.width = W;
    d.height = H;
    d.background = {1, 1, 1, 1};
    TextCmd t;
    t.layout = fonts.layout(label, FontFace::sans, 20);
    slot = *t.layout.glyphs[0].atlas;
    for (PlacedGlyph& g : t.layout.glyphs) {
      g.atlas = &slot;
      g.glyph = &slot.glyphs.at(g.glyph->code);
    }
    t.x = 10;
    t.y = 30;
    t.color = {0, 0, 0, 1};
    d.commands.push_back(t);
    INFO(label << ", atlas revision " << slot.revision);
    CHECK(worst_difference(plotter.draw(d), expected_text(t.layout, t.x, t.y, false, W, H)) <= 2);
  }
}

TEST_CASE("batched draws give a panel's pixels exactly, in a fraction of the draws", "[plot][gl]") {
  context().make_current();
  // A panel like the animations' insets: a title with a subscript, axis labels on both axes, a
  // dense trace, a marker, and a legend with two named lines over the data.
  Figure f = bare_figure(420, 300);
  f.dpi = 96;
  Panel& p = f.panels[0];
  p.title = "\\varphi_2(\\theta_2), last 60 s";
  p.x.label = "\\theta_2";
  p.x.unit = "rad";
  p.y.label = "\\varphi_2";
  p.y.unit = "rad";
  p.legend.show = true;
  p.legend.automatic = false;
  p.legend.corner = Corner::upper_left;
  for (int c = 0; c < 2; ++c) {
    Series s;
    s.name = c ? "\\varphi_2" : "\\varphi_1";
    for (int k = 0; k <= 400; ++k) {
      s.x.push_back(5 + 4.5 * std::sin(0.05 * k + c));
      s.y.push_back(5 + 4.5 * std::cos(0.071 * k));
    }
    p.series.push_back(s);
  }
  Series marker;
  marker.kind = SeriesKind::scatter;
  marker.x = {5};
  marker.y = {5};
  p.series.push_back(marker);
  FontCache fonts;
  DrawList list = layout_figure(f, fonts).draw;
  // A second rotated label, in the right margin, to be merged with the y-axis label.
  for (const DrawCmd& c : list.commands)
    if (const auto* t = std::get_if<TextCmd>(&c); t && t->vertical) {
      TextCmd right = *t;
      right.x = list.width - 4;
      right.y = t->y - 20;
      list.commands.push_back(right);
      break;
    }
  const DrawList batched = batch_draws(list);
  CHECK(batched.commands.size() * 2 < list.commands.size());
  GlPlotter plotter;
  const image::Rgba8 a = plotter.draw(list), b = plotter.draw(batched);
  CHECK(a.pixels == b.pixels);
}
