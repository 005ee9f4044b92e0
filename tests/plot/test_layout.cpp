// Figure layout into a pixel draw list (no GL): placement, margins, sharing, text positions.
#include <catch2/catch.hpp>

#include <cmath>

#include "plot/layout.hpp"

using namespace cardan::plot;

namespace {

Figure grid_figure(int rows, int cols, Share share) {
  Figure f;
  f.width = 1800;
  f.height = 1200;
  f.dpi = 150;
  f.rows = rows;
  f.columns = cols;
  f.share_x = f.share_y = share;
  for (int i = 0; i < rows * cols; ++i) {
    Panel p;
    p.x.label = "\\theta_2";
    p.x.unit = "rad";
    p.y.label = "\\phi_2";
    p.y.unit = "rad";
    Series s;
    s.kind = SeriesKind::scatter;
    for (int k = 0; k < 50; ++k) {
      s.x.push_back(std::sin(k * 0.1 * (i + 1)) * (i + 1));
      s.y.push_back(std::cos(k * 0.13) * 0.5 * (i + 1));
    }
    p.series.push_back(s);
    p.corner_label = "k = " + std::to_string(33 + i);
    f.panels.push_back(p);
  }
  return f;
}

std::vector<const TextCmd*> texts(const DrawList& d) {
  std::vector<const TextCmd*> out;
  for (const DrawCmd& c : d.commands)
    if (auto* t = std::get_if<TextCmd>(&c)) out.push_back(t);
  return out;
}

// The ink box of a text command in figure pixels.
Rect ink(const TextCmd& t) {
  if (!t.vertical)
    return {static_cast<float>(t.x + t.layout.ink_left), static_cast<float>(t.y + t.layout.ink_top),
            static_cast<float>(t.x + t.layout.ink_right), static_cast<float>(t.y + t.layout.ink_bottom)};
  return {static_cast<float>(t.x + t.layout.ink_top), static_cast<float>(t.y - t.layout.ink_right),
          static_cast<float>(t.x + t.layout.ink_bottom), static_cast<float>(t.y - t.layout.ink_left)};
}

bool inside(const Rect& r, int w, int h) { return r.x0 >= 0 && r.y0 >= 0 && r.x1 <= w && r.y1 <= h; }

bool overlaps(const Rect& a, const Rect& b) { return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1; }

}  // namespace

TEST_CASE("panels of a grid line up, do not overlap and keep all text inside the figure", "[plot][layout]") {
  FontCache fonts;
  Figure f = grid_figure(3, 3, Share::none);
  f.title = "Poincar\xC3\xA9 maps, \\omega = 0.5";
  FigureLayout l = layout_figure(f, fonts);
  REQUIRE(l.panels.size() == 9);
  for (std::size_t i = 0; i < 9; ++i) {
    const Rect& a = l.panels[i].plot;
    CHECK(inside(a, f.width, f.height));
    CHECK(a.x1 - a.x0 == l.panels[0].plot.x1 - l.panels[0].plot.x0);   // same size
    CHECK(a.y1 - a.y0 == l.panels[0].plot.y1 - l.panels[0].plot.y0);
    CHECK(a.x0 == l.panels[i % 3].plot.x0);                            // columns aligned
    CHECK(a.y0 == l.panels[(i / 3) * 3].plot.y0);                      // rows aligned
    for (std::size_t j = 0; j < i; ++j) CHECK_FALSE(overlaps(a, l.panels[j].plot));
  }
  for (const TextCmd* t : texts(l.draw)) CHECK(inside(ink(*t), f.width, f.height));
}

TEST_CASE("data map to pixels linearly, y up", "[plot][layout]") {
  FontCache fonts;
  Figure f = grid_figure(1, 1, Share::none);
  f.panels[0].x.min = -2;
  f.panels[0].x.max = 2;
  f.panels[0].y.min = 0;
  f.panels[0].y.max = 10;
  FigureLayout l = layout_figure(f, fonts);
  const PanelGeometry& g = l.panels[0];
  CHECK(g.px(-2) == Approx(g.plot.x0));
  CHECK(g.px(2) == Approx(g.plot.x1));
  CHECK(g.px(0) == Approx((g.plot.x0 + g.plot.x1) / 2));
  CHECK(g.py(0) == Approx(g.plot.y1));
  CHECK(g.py(10) == Approx(g.plot.y0));
  // Log axis: decades equally spaced.
  f.panels[0].x.scale = Scale::log;
  f.panels[0].x.min = 1e-3;
  f.panels[0].x.max = 1e1;
  FigureLayout ll = layout_figure(f, fonts);
  const PanelGeometry& lg = ll.panels[0];
  CHECK(lg.px(1e-1) - lg.px(1e-2) == Approx(lg.px(1e1) - lg.px(1e0)));
  CHECK(lg.px(1e-1) == Approx((lg.plot.x0 + lg.plot.x1) / 2));
}

TEST_CASE("tick labels sit at their ticks", "[plot][layout]") {
  FontCache fonts;
  Figure f = grid_figure(1, 1, Share::none);
  f.panels[0].corner_label.clear();
  f.panels[0].x.label.clear();
  f.panels[0].x.unit.clear();
  f.panels[0].y.label.clear();
  f.panels[0].y.unit.clear();
  FigureLayout l = layout_figure(f, fonts);
  const PanelGeometry& g = l.panels[0];
  auto all = texts(l.draw);
  std::size_t major_x = 0, major_y = 0;
  for (const Tick& t : g.x_ticks) major_x += !t.label.empty();
  for (const Tick& t : g.y_ticks) major_y += !t.label.empty();
  REQUIRE(all.size() == major_x + major_y);
  // x labels: centred under their tick, below the frame.
  std::size_t k = 0;
  for (const Tick& t : g.x_ticks) {
    if (t.label.empty()) continue;
    Rect r = ink(*all[k++]);
    CHECK(std::fabs((r.x0 + r.x1) / 2 - g.px(t.value)) <= 3.0);
    CHECK(r.y0 > g.plot.y1);
  }
  for (const Tick& t : g.y_ticks) {
    if (t.label.empty()) continue;
    Rect r = ink(*all[k++]);
    CHECK(std::fabs((r.y0 + r.y1) / 2 - g.py(t.value)) <= 1.5);
    CHECK(r.x1 < g.plot.x0);
  }
}

TEST_CASE("bigger fonts give bigger margins", "[plot][layout]") {
  FontCache fonts;
  Figure f = grid_figure(1, 1, Share::none);
  double w_small = 0, w_big = 0;
  {
    FigureLayout l = layout_figure(f, fonts);
    w_small = l.panels[0].plot.x1 - l.panels[0].plot.x0;
  }
  f.font_size = 16;
  f.label_size = 18;
  FigureLayout l = layout_figure(f, fonts);
  w_big = l.panels[0].plot.x1 - l.panels[0].plot.x0;
  CHECK(w_big < w_small - 20);
}

TEST_CASE("shared limits are one range, labelled on outer panels only", "[plot][layout]") {
  FontCache fonts;
  Figure f = grid_figure(2, 3, Share::all);
  FigureLayout l = layout_figure(f, fonts);
  for (const PanelGeometry& g : l.panels) {
    CHECK(g.x.lo == l.panels[0].x.lo);
    CHECK(g.x.hi == l.panels[0].x.hi);
    CHECK(g.y.lo == l.panels[0].y.lo);
    CHECK(g.y.hi == l.panels[0].y.hi);
  }
  // Panel 5 (last) spans the widest data: the shared range covers it.
  CHECK(l.panels[0].x.hi >= 6 * 0.99);
  CHECK(l.panels[0].x_labels == false);   // top row
  CHECK(l.panels[3].x_labels == true);
  CHECK(l.panels[1].y_labels == false);   // not the first column
  CHECK(l.panels[3].y_labels == true);
  // Own limits when not shared.
  Figure g = grid_figure(2, 3, Share::none);
  FigureLayout lg = layout_figure(g, fonts);
  CHECK(lg.panels[0].x.hi < lg.panels[5].x.hi);
}

TEST_CASE("line series break at non-finite points; scatter drops them", "[plot][layout]") {
  FontCache fonts;
  Figure f;
  f.width = 400;
  f.height = 300;
  f.dpi = 72;
  Panel p;
  Series line;
  line.x = {0, 1, 2, 3, 4};
  line.y = {0, 1, NAN, 3, 4};
  Series dots = line;
  dots.kind = SeriesKind::scatter;
  p.series = {line, dots};
  f.panels = {p};
  FigureLayout l = layout_figure(f, fonts);
  const StrokeCmd* s = nullptr;
  const MarkersCmd* m = nullptr;
  for (const DrawCmd& c : l.draw.commands) {
    if (!s) s = std::get_if<StrokeCmd>(&c);
    if (!m) m = std::get_if<MarkersCmd>(&c);
  }
  REQUIRE(s);
  REQUIRE(m);
  REQUIRE(s->xy.size() == 10);
  CHECK(std::isnan(s->xy[4]));
  CHECK(m->xy.size() == 8);
}

TEST_CASE("bad figures are refused", "[plot][layout]") {
  FontCache fonts;
  Figure f = grid_figure(1, 2, Share::none);
  f.rows = 1;
  f.columns = 1;
  CHECK_THROWS_WITH(layout_figure(f, fonts), Catch::Contains("do not fit"));
  Figure g = grid_figure(1, 1, Share::none);
  g.panels[0].x.min = 3;
  g.panels[0].x.max = 1;
  CHECK_THROWS_WITH(layout_figure(g, fonts), Catch::Contains("min must be below max"));
  Figure tiny = grid_figure(3, 3, Share::none);
  tiny.width = 200;
  tiny.height = 150;
  tiny.dpi = 300;
  CHECK_THROWS_WITH(layout_figure(tiny, fonts), Catch::Contains("too small"));
}

TEST_CASE("grids close to square cells", "[plot][layout]") {
  int r = 0, c = 0;
  grid_for(9, 1.5, r, c);
  CHECK(r * c >= 9);
  CHECK(r == 3);
  CHECK(c == 3);
  grid_for(1, 1.5, r, c);
  CHECK((r == 1 && c == 1));
  grid_for(10, 4.0 / 3.0, r, c);
  CHECK(r * c >= 10);
  CHECK(r * c <= 12);
}
