// Figure layout.
//
// Scale: px_per_pt = dpi / 72; every size in the Figure is in pt. Text is laid out at
// round(size * px_per_pt) px. Mapping: for an axis with limits [lo, hi] (log: log10 of them),
// px = x0 + (u(v) - u(lo)) / (u(hi) - u(lo)) * (x1 - x0), y flipped, with the plot rectangle on
// integer pixel edges. Margins are measured: left = tick + gap + widest y tick label + gap +
// y-label height; bottom likewise for x; top = title; right = half the widest x tick label. Margins
// are the maxima over each grid column (left/right) and row (top/bottom), and all plot areas get
// the same size, so panels line up. A colour bar adds to its column's right margin: gap, bar,
// ticks, tick labels and its label.
//
// A heat map is one image of the plot area's pixels: pixel (i, j) takes the colour of the cell
// holding the data point under its centre (edges compared in axis units, so a log axis works
// too), none outside every cell. Cell borders thus fall on pixel borders, without seams, in the
// PNG and in the PDF/SVG alike. When the cells are of one size on each linear axis (a scan of
// from/to/count) and span the plot area, the image is the cells themselves instead, one texel a
// cell, stretched over the plot area and sampled nearest: texel floor((k + 0.5) / W * nx) is the
// cell under pixel k's centre, the same rule (pixels whose centre lies on an edge, to within
// rounding, may take either side), and a PDF holds every cell of a million-cell scan, sharp at
// any zoom, in an image of the scan's size rather than the figure's. A colour bar is an image
// too, one colour per row: the bin of the value at the row's centre.
#include "plot/layout.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cardan::plot {

namespace {

// Cells per axis drawn as texels at most (GL's texture limit is at least this much everywhere
// Mesa runs; cairo's image surfaces go to 32767): a finer scan is drawn pixel by pixel.
constexpr std::size_t kMaxCellTexels = 8192;

double unit(double v, Scale s) { return s == Scale::log ? std::log10(v) : v; }

std::string axis_text(const Axis& a) {
  if (a.unit.empty()) return a.label;
  if (a.label.empty()) return "[" + a.unit + "]";
  return a.label + " [" + a.unit + "]";
}

// Limits of one axis of a panel from its series and fixed values.
Limits axis_limits(const Panel& p, bool is_x) {
  const Axis& a = is_x ? p.x : p.y;
  Limits lim;
  if (a.min && a.max) {
    lim = {*a.min, *a.max};
  } else {
    std::vector<double> all;
    for (const Series& s : p.series) {
      const auto& v = is_x ? s.x : s.y;
      all.insert(all.end(), v.begin(), v.end());
    }
    if (p.heat) {
      const auto& e = is_x ? p.heat->x_edges : p.heat->y_edges;
      all.insert(all.end(), e.begin(), e.end());
    }
    lim = data_limits(all, a.scale, p.heat ? 0.0 : a.pad);
    if (a.min) lim.lo = *a.min;
    if (a.max) lim.hi = *a.max;
  }
  if (!(lim.hi > lim.lo) || !std::isfinite(lim.lo) || !std::isfinite(lim.hi))
    throw std::invalid_argument("axis \"" + a.label + "\": min must be below max");
  if (a.scale == Scale::log && !(lim.lo > 0))
    throw std::invalid_argument("log axis \"" + a.label + "\": limits must be > 0");
  return lim;
}

// Whether panels i and j share limits under `share`.
bool same_group(const Figure& f, Share share, std::size_t i, std::size_t j) {
  switch (share) {
    case Share::none: return i == j;
    case Share::all: return true;
    case Share::row: return panel_row(f, i) == panel_row(f, j);
    case Share::column: return panel_column(f, i) == panel_column(f, j);
  }
  return i == j;
}

// Appends text whose horizontal layout starts at (x, y) baseline.
void add_text(DrawList& d, TextLayout layout, double x, double y, Color c, bool vertical = false) {
  TextCmd t;
  t.layout = std::move(layout);
  t.x = static_cast<int>(std::lround(x));
  t.y = static_cast<int>(std::lround(y));
  t.vertical = vertical;
  t.color = c;
  d.commands.emplace_back(std::move(t));
}

void add_segment(DrawList& d, double x0, double y0, double x1, double y1, float width, Color c) {
  StrokeCmd s;
  s.xy = {static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1), static_cast<float>(y1)};
  s.width = width;
  s.color = c;
  d.commands.emplace_back(std::move(s));
}

struct PanelText {
  std::vector<TextLayout> x_ticks, y_ticks;
  double x_tick_height = 0, x_tick_max_width = 0, y_tick_max_width = 0;
  std::optional<TextLayout> x_label, y_label, title;
  std::vector<Tick> bar_ticks;               // the colour bar's
  std::vector<TextLayout> bar_tick_text;
  double bar_tick_max_width = 0;
  std::optional<TextLayout> bar_label;
};

// Colour to RGBA8.
std::array<std::uint8_t, 4> rgba8(const Color& c) {
  auto b = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return {b(c.r), b(c.g), b(c.b), b(c.a)};
}

}  // namespace

double PanelGeometry::px(double x) const {
  double t = (unit(x, x_scale) - unit(this->x.lo, x_scale)) / (unit(this->x.hi, x_scale) - unit(this->x.lo, x_scale));
  return plot.x0 + t * (plot.x1 - plot.x0);
}

double PanelGeometry::py(double y) const {
  double t = (unit(y, y_scale) - unit(this->y.lo, y_scale)) / (unit(this->y.hi, y_scale) - unit(this->y.lo, y_scale));
  return plot.y1 - t * (plot.y1 - plot.y0);
}

namespace {

// One figure's layout, in the order the function below calls its steps; the steps share the
// sizes in px and what the earlier ones measured.
class Layouter {
 public:
  Layouter(const Figure& fig, FontCache& fonts)
      : fig_(fig), fonts_(fonts), n_(fig.panels.size()), rows_(std::max(1, fig.rows)), cols_(std::max(1, fig.columns)),
        s_(fig.dpi / 72.0) {}

  FigureLayout run() {
    check();
    sizes();
    shared_limits();
    measure();
    margins();
    if (ftitle_) add_text(d(), *ftitle_, fig_.width / 2.0 - ftitle_->advance / 2, margin_ + ftitle_->ascent, fig_.foreground);
    for (std::size_t i = 0; i < n_; ++i) draw_panel(i);
    return std::move(out_);
  }

 private:
  DrawList& d() { return out_.draw; }
  int px_of(double pt) const { return std::max(1, static_cast<int>(std::lround(pt * s_))); }

  // The figure must be drawable at all.
  void check() const {
    if (fig_.width < 16 || fig_.height < 16) throw std::invalid_argument("figure must be at least 16x16 px");
    if (!(fig_.dpi > 0)) throw std::invalid_argument("figure dpi must be > 0");
    if (n_ == 0) throw std::invalid_argument("figure has no panels");
    if (n_ > static_cast<std::size_t>(rows_ * cols_))
      throw std::invalid_argument(std::to_string(n_) + " panels do not fit a " + std::to_string(rows_) + "x" +
                                  std::to_string(cols_) + " grid");
    for (const Panel& p : fig_.panels) {
      for (const Series& se : p.series)
        if (se.x.size() != se.y.size()) throw std::invalid_argument("series \"" + se.name + "\": x and y differ in length");
      if (const auto& h = p.heat) {
        const auto ascending = [](const std::vector<double>& e) {
          return e.size() >= 2 && std::adjacent_find(e.begin(), e.end(), std::greater_equal<>()) == e.end();
        };
        if (!ascending(h->x_edges) || !ascending(h->y_edges))
          throw std::invalid_argument("heat map: its cell edges must ascend, at least two on each axis");
        if (h->colors.size() != (h->x_edges.size() - 1) * (h->y_edges.size() - 1))
          throw std::invalid_argument("heat map: " + std::to_string(h->colors.size()) + " colours for " +
                                      std::to_string((h->x_edges.size() - 1) * (h->y_edges.size() - 1)) + " cells");
      }
      if (const auto& b = p.colorbar)
        if (b->colors.empty() || !(b->hi > b->lo) || !std::isfinite(b->lo) || !std::isfinite(b->hi))
          throw std::invalid_argument("colour bar \"" + b->label + "\": needs colours and a range lo < hi");
    }
  }

  // Sizes in px from the figure's pt.
  void sizes() {
    out_.px_per_pt = s_;
    tick_px_ = px_of(fig_.font_size);
    label_px_ = px_of(fig_.label_size);
    title_px_ = px_of(fig_.title_size);
    ftitle_px_ = px_of(fig_.figure_title_size);
    tick_len_ = fig_.tick_length * s_;
    gap_ = 3.0 * s_;
    bar_gap_ = std::round(6.0 * s_);
    bar_width_ = std::max(4.0, std::round(8.0 * s_));
    margin_ = fig_.margin * s_;
    frame_w_ = static_cast<float>(std::max(1.0, fig_.frame_width * s_));
    // Height of a digit above the baseline: aligns tick labels on their digits.
    digit_h_ = -fonts_.layout("0", fig_.font, tick_px_).ink_top;
    d().width = fig_.width;
    d().height = fig_.height;
    d().background = fig_.background;
  }

  // Each panel's limits, merged over the panels that share them.
  void shared_limits() {
    std::vector<Limits> xl(n_), yl(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      xl[i] = axis_limits(fig_.panels[i], true);
      yl[i] = axis_limits(fig_.panels[i], false);
    }
    xs_ = xl;
    ys_ = yl;
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t j = 0; j < n_; ++j) {
        if (same_group(fig_, fig_.share_x, i, j) && fig_.panels[i].x.scale == fig_.panels[j].x.scale) xs_[i] = merge(xs_[i], xl[j]);
        if (same_group(fig_, fig_.share_y, i, j) && fig_.panels[i].y.scale == fig_.panels[j].y.scale) ys_[i] = merge(ys_[i], yl[j]);
      }
  }

  // The x tick labels of panel i, laid out, with their height and widest width.
  void measure_x_ticks(std::size_t i) {
    PanelText& t = text_[i];
    t.x_ticks.clear();
    t.x_tick_height = 0;
    t.x_tick_max_width = 0;
    if (!out_.panels[i].x_labels) return;
    for (const Tick& tk : out_.panels[i].x_ticks) {
      TextLayout l = tk.label.empty() ? TextLayout{} : fonts_.layout(tk.label, fig_.font, tick_px_);
      t.x_tick_height = std::max(t.x_tick_height, digit_h_ + l.ink_bottom);
      t.x_tick_max_width = std::max(t.x_tick_max_width, l.advance);
      t.x_ticks.push_back(std::move(l));
    }
  }

  // Ticks and every text of every panel, laid out (their sizes decide the margins).
  void measure() {
    out_.panels.resize(n_);
    text_.resize(n_);
    if (!fig_.title.empty()) {
      ftitle_ = fonts_.layout(fig_.title, fig_.font, ftitle_px_);
      ftitle_h_ = ftitle_->ascent + ftitle_->descent + gap_;
    }
    const double cell_w = (fig_.width - 2 * margin_) / cols_, cell_h = (fig_.height - 2 * margin_ - ftitle_h_) / rows_;
    for (std::size_t i = 0; i < n_; ++i) {
      const Panel& p = fig_.panels[i];
      PanelGeometry& g = out_.panels[i];
      g.x = xs_[i];
      g.y = ys_[i];
      g.x_scale = p.x.scale;
      g.y_scale = p.y.scale;
      // Outer panels only carry labels of shared axes.
      const bool shared_x = fig_.share_x == Share::all || fig_.share_x == Share::column;
      const bool shared_y = fig_.share_y == Share::all || fig_.share_y == Share::row;
      const bool bottom = i + cols_ >= n_;
      const bool left = panel_column(fig_, i) == 0;
      g.x_labels = p.x.ticks && (!fig_.outer_labels_only || !shared_x || bottom);
      g.y_labels = p.y.ticks && (!fig_.outer_labels_only || !shared_y || left);
      const int x_target = std::clamp(static_cast<int>(cell_w / (7.0 * tick_px_)), 2, 8);
      const int y_target = std::clamp(static_cast<int>(cell_h / (5.0 * tick_px_)), 2, 7);
      if (p.x.ticks) g.x_ticks = make_ticks(g.x.lo, g.x.hi, g.x_scale, x_target);
      if (p.y.ticks) g.y_ticks = make_ticks(g.y.lo, g.y.hi, g.y_scale, y_target);
      PanelText& t = text_[i];
      measure_x_ticks(i);
      if (g.y_labels)
        for (const Tick& tk : g.y_ticks) {
          TextLayout l = tk.label.empty() ? TextLayout{} : fonts_.layout(tk.label, fig_.font, tick_px_);
          t.y_tick_max_width = std::max(t.y_tick_max_width, static_cast<double>(l.ink_right));
          t.y_ticks.push_back(std::move(l));
        }
      const bool show_x_label = (!fig_.outer_labels_only || !shared_x || bottom) && !axis_text(p.x).empty();
      const bool show_y_label = (!fig_.outer_labels_only || !shared_y || left) && !axis_text(p.y).empty();
      if (show_x_label) t.x_label = fonts_.layout(axis_text(p.x), fig_.font, label_px_);
      if (show_y_label) t.y_label = fonts_.layout(axis_text(p.y), fig_.font, label_px_);
      if (!p.title.empty()) t.title = fonts_.layout(p.title, fig_.font, title_px_);
      if (const auto& b = p.colorbar) {
        t.bar_ticks = make_ticks(b->lo, b->hi, Scale::linear, y_target);
        for (const Tick& tk : t.bar_ticks) {
          TextLayout l = tk.label.empty() ? TextLayout{} : fonts_.layout(tk.label, fig_.font, tick_px_);
          t.bar_tick_max_width = std::max(t.bar_tick_max_width, static_cast<double>(l.ink_right));
          t.bar_tick_text.push_back(std::move(l));
        }
        Axis a;
        a.label = b->label;
        a.unit = b->unit;
        if (!axis_text(a).empty()) t.bar_label = fonts_.layout(axis_text(a), fig_.font, label_px_);
      }
    }
  }

  // The width a colour bar takes right of the plot area: gap, bar, ticks, labels, its label.
  double colorbar_width(const PanelText& t) const {
    double w = bar_gap_ + bar_width_ + tick_len_ + gap_ + t.bar_tick_max_width + gap_;
    if (t.bar_label) w += t.bar_label->ascent + t.bar_label->descent + gap_;
    return w;
  }

  // Margins per grid column and row, the plot areas' common size, and the grid's origin.
  void margins() {
    left_m_.assign(cols_, 0);
    right_m_.assign(cols_, 0);
    top_m_.assign(rows_, 0);
    bottom_m_.assign(rows_, 0);
    for (std::size_t i = 0; i < n_; ++i) {
      const PanelText& t = text_[i];
      const PanelGeometry& g = out_.panels[i];
      const int r = panel_row(fig_, i), c = panel_column(fig_, i);
      double l = tick_len_ + gap_;
      if (g.y_labels) l += t.y_tick_max_width + gap_;
      if (t.y_label) l += t.y_label->ascent + t.y_label->descent + gap_;
      double b = tick_len_ + gap_;
      if (g.x_labels) b += t.x_tick_height + gap_;
      if (t.x_label) b += t.x_label->ascent + t.x_label->descent + gap_;
      const double top = t.title ? t.title->ascent + t.title->descent + gap_ : (g.y_labels ? digit_h_ : 0);
      double rt = g.x_labels ? t.x_tick_max_width / 2 : 0;
      if (fig_.panels[i].colorbar) rt = std::max(rt, colorbar_width(t));
      left_m_[c] = std::max(left_m_[c], l);
      right_m_[c] = std::max(right_m_[c], rt);
      top_m_[r] = std::max(top_m_[r], top);
      bottom_m_[r] = std::max(bottom_m_[r], b);
    }
    double sum_w = 0, sum_h = 0;
    for (int c = 0; c < cols_; ++c) sum_w += left_m_[c] + right_m_[c];
    for (int r = 0; r < rows_; ++r) sum_h += top_m_[r] + bottom_m_[r];
    between_ = margin_;
    plot_w_ = std::floor((fig_.width - 2 * margin_ - sum_w - (cols_ - 1) * between_) / cols_);
    plot_h_ = std::floor((fig_.height - 2 * margin_ - ftitle_h_ - sum_h - (rows_ - 1) * between_) / rows_);
    if (plot_w_ < 8 || plot_h_ < 8)
      throw std::invalid_argument("figure of " + std::to_string(fig_.width) + "x" + std::to_string(fig_.height) +
                                  " px is too small for its panels and text at " + std::to_string(fig_.dpi) + " dpi");
    // Centre the grid in what the margins leave.
    const double used_w = sum_w + cols_ * plot_w_ + (cols_ - 1) * between_;
    const double used_h = sum_h + rows_ * plot_h_ + (rows_ - 1) * between_;
    origin_x_ = std::floor((fig_.width - used_w) / 2);
    origin_y_ = std::floor(margin_ + ftitle_h_ + (fig_.height - 2 * margin_ - ftitle_h_ - used_h) / 2);
  }

  // Panel i: its place, then what it draws, back to front.
  void draw_panel(std::size_t i) {
    place(i);
    thin_x_ticks(i);
    draw_heat(i);
    if (fig_.grid) draw_grid(i);
    draw_series(i);
    draw_frame_and_ticks(i);
    draw_colorbar(i);
    draw_labels(i);
    draw_corner_label(i);
    draw_legend(i);
  }

  void place(std::size_t i) {
    PanelGeometry& g = out_.panels[i];
    const int r = panel_row(fig_, i), c = panel_column(fig_, i);
    double x0 = origin_x_, y0 = origin_y_;
    for (int k = 0; k < c; ++k) x0 += left_m_[k] + plot_w_ + right_m_[k] + between_;
    for (int k = 0; k < r; ++k) y0 += top_m_[k] + plot_h_ + bottom_m_[k] + between_;
    x0 += left_m_[c];
    y0 += top_m_[r];
    g.plot = {static_cast<float>(std::round(x0)), static_cast<float>(std::round(y0)),
              static_cast<float>(std::round(x0) + plot_w_), static_cast<float>(std::round(y0) + plot_h_)};
  }

  // Fewer x ticks while their labels would touch.
  void thin_x_ticks(std::size_t i) {
    PanelGeometry& g = out_.panels[i];
    const PanelText& t = text_[i];
    if (!g.x_labels || g.x_scale != Scale::linear) return;
    int target = static_cast<int>(g.x_ticks.size());
    while (target > 2) {
      bool overlap = false;
      for (std::size_t k = 1; k < g.x_ticks.size(); ++k) {
        const double a = g.px(g.x_ticks[k - 1].value) + t.x_ticks[k - 1].advance / 2;
        const double b = g.px(g.x_ticks[k].value) - t.x_ticks[k].advance / 2;
        if (b - a < 1.5 * gap_) overlap = true;
      }
      if (!overlap) break;
      --target;
      g.x_ticks = make_ticks(g.x.lo, g.x.hi, g.x_scale, target);
      measure_x_ticks(i);
    }
  }

  // Whether a heat map's edges on one axis are evenly spaced (to a millionth of a cell) and
  // span the axis from lo to hi, so that one texel a cell, stretched, draws it.
  static bool even_cells(const std::vector<double>& e, Scale scale, const Limits& lim) {
    const std::size_t n = e.size() - 1;
    if (scale != Scale::linear || e.front() != lim.lo || e.back() != lim.hi || n > kMaxCellTexels) return false;
    const double w = (e.back() - e.front()) / static_cast<double>(n);
    for (std::size_t k = 1; k < n; ++k)
      if (std::fabs(e[k] - (e.front() + static_cast<double>(k) * w)) > 1e-6 * w) return false;
    return true;
  }

  // The heat map: the cells as an image of one texel each, stretched over the plot area, when
  // they are even; else the plot area's pixels, each the colour of the cell under its centre.
  void draw_heat(std::size_t i) {
    const Panel& p = fig_.panels[i];
    if (!p.heat) return;
    const PanelGeometry& g = out_.panels[i];
    const HeatMap& h = *p.heat;
    ImageCmd img;
    if (even_cells(h.x_edges, g.x_scale, g.x) && even_cells(h.y_edges, g.y_scale, g.y)) {
      const std::size_t nx = h.x_edges.size() - 1, ny = h.y_edges.size() - 1;
      img.x = static_cast<int>(g.plot.x0);
      img.y = static_cast<int>(g.plot.y0);
      img.width = static_cast<int>(nx);
      img.height = static_cast<int>(ny);
      img.draw_width = static_cast<int>(g.plot.x1 - g.plot.x0);
      img.draw_height = static_cast<int>(g.plot.y1 - g.plot.y0);
      img.rgba.resize(nx * ny * 4);
      for (std::size_t row = 0; row < ny; ++row)   // the top row is the last cell row
        for (std::size_t col = 0; col < nx; ++col) {
          const auto c = rgba8(h.colors[(ny - 1 - row) * nx + col]);
          std::copy(c.begin(), c.end(), img.rgba.begin() + static_cast<std::ptrdiff_t>((row * nx + col) * 4));
        }
      d().commands.emplace_back(std::move(img));
      return;
    }
    img.x = static_cast<int>(g.plot.x0);
    img.y = static_cast<int>(g.plot.y0);
    img.width = static_cast<int>(g.plot.x1 - g.plot.x0);
    img.height = static_cast<int>(g.plot.y1 - g.plot.y0);
    img.rgba.assign(static_cast<std::size_t>(img.width) * img.height * 4, 0);
    // The cell index of each pixel column and row (-1: outside every cell), from the pixel's
    // centre in axis units.
    auto cells = [](const std::vector<double>& edges, Scale scale, double lo, double hi, int n, bool flip) {
      std::vector<double> u;
      for (double e : edges) u.push_back(unit(e, scale));
      std::vector<int> out(static_cast<std::size_t>(n), -1);
      for (int k = 0; k < n; ++k) {
        const double t = (k + 0.5) / n;
        const double v = unit(lo, scale) + (flip ? 1 - t : t) * (unit(hi, scale) - unit(lo, scale));
        const auto at = std::upper_bound(u.begin(), u.end(), v) - u.begin();
        if (at > 0 && at < static_cast<std::ptrdiff_t>(u.size())) out[static_cast<std::size_t>(k)] = static_cast<int>(at - 1);
      }
      return out;
    };
    const std::vector<int> col = cells(h.x_edges, g.x_scale, g.x.lo, g.x.hi, img.width, false);
    const std::vector<int> row = cells(h.y_edges, g.y_scale, g.y.lo, g.y.hi, img.height, true);
    const std::size_t nx = h.x_edges.size() - 1;
    for (int j = 0; j < img.height; ++j) {
      if (row[static_cast<std::size_t>(j)] < 0) continue;
      for (int k = 0; k < img.width; ++k) {
        if (col[static_cast<std::size_t>(k)] < 0) continue;
        const auto c = rgba8(h.colors[static_cast<std::size_t>(row[static_cast<std::size_t>(j)]) * nx +
                                      static_cast<std::size_t>(col[static_cast<std::size_t>(k)])]);
        std::copy(c.begin(), c.end(), img.rgba.begin() + (static_cast<std::ptrdiff_t>(j) * img.width + k) * 4);
      }
    }
    d().commands.emplace_back(std::move(img));
  }

  // The colour bar right of the plot area: the colours as an image, a frame, ticks and labels on
  // its right, a line across it at each mark, and its label beyond.
  void draw_colorbar(std::size_t i) {
    const Panel& p = fig_.panels[i];
    if (!p.colorbar) return;
    const ColorBar& b = *p.colorbar;
    const PanelText& t = text_[i];
    const Rect& pr = out_.panels[i].plot;
    const Color fg = fig_.foreground;
    const float x0 = pr.x1 + static_cast<float>(bar_gap_), x1 = x0 + static_cast<float>(bar_width_);
    ImageCmd img;
    img.x = static_cast<int>(x0);
    img.y = static_cast<int>(pr.y0);
    img.width = static_cast<int>(x1 - x0);
    img.height = static_cast<int>(pr.y1 - pr.y0);
    img.rgba.resize(static_cast<std::size_t>(img.width) * img.height * 4);
    const std::size_t n = b.colors.size();
    for (int j = 0; j < img.height; ++j) {
      const double frac = 1 - (j + 0.5) / img.height;   // of the range, from lo at the bottom
      const auto c = rgba8(b.colors[std::min(n - 1, static_cast<std::size_t>(frac * static_cast<double>(n)))]);
      for (int k = 0; k < img.width; ++k)
        std::copy(c.begin(), c.end(), img.rgba.begin() + (static_cast<std::ptrdiff_t>(j) * img.width + k) * 4);
    }
    d().commands.emplace_back(std::move(img));
    auto y_of = [&](double v) { return pr.y1 - (v - b.lo) / (b.hi - b.lo) * (pr.y1 - pr.y0); };
    for (double m : b.marks)
      if (m >= b.lo && m <= b.hi) add_segment(d(), x0, y_of(m), x1, y_of(m), frame_w_, fg);
    StrokeCmd frame;
    frame.xy = {x0, pr.y0, x1, pr.y0, x1, pr.y1, x0, pr.y1, x0, pr.y0};
    frame.width = frame_w_;
    frame.color = fg;
    d().commands.emplace_back(std::move(frame));
    for (std::size_t k = 0; k < t.bar_ticks.size(); ++k) {
      const Tick& tk = t.bar_ticks[k];
      const double y = y_of(tk.value);
      add_segment(d(), x1, y, x1 + (tk.major ? tick_len_ : tick_len_ * 0.55), y, frame_w_, fg);
      if (!tk.label.empty()) add_text(d(), t.bar_tick_text[k], x1 + tick_len_ + gap_, y + digit_h_ / 2, fg);
    }
    if (t.bar_label) {
      const double lx = x1 + tick_len_ + gap_ + t.bar_tick_max_width + gap_;
      add_text(d(), *t.bar_label, lx + t.bar_label->ascent, (pr.y0 + pr.y1) / 2 + t.bar_label->advance / 2, fg, true);
    }
  }

  void draw_grid(std::size_t i) {
    const PanelGeometry& g = out_.panels[i];
    const Rect& pr = g.plot;
    const Color gc{0.85f, 0.85f, 0.85f, 1};
    const float gw = std::max(1.0f, static_cast<float>(0.5 * s_));
    for (const Tick& tk : g.x_ticks)
      if (tk.major) add_segment(d(), g.px(tk.value), pr.y0, g.px(tk.value), pr.y1, gw, gc);
    for (const Tick& tk : g.y_ticks)
      if (tk.major) add_segment(d(), pr.x0, g.py(tk.value), pr.x1, g.py(tk.value), gw, gc);
  }

  // Series, clipped to the plot area: lines break at non-finite points, scatter drops them.
  void draw_series(std::size_t i) {
    const Panel& p = fig_.panels[i];
    const PanelGeometry& g = out_.panels[i];
    std::size_t auto_index = 0;
    for (const Series& se : p.series) {
      const Color col = se.auto_color ? cycle_color(auto_index++) : se.color;
      auto ok = [&](double x, double y) {
        return std::isfinite(x) && std::isfinite(y) && (g.x_scale != Scale::log || x > 0) &&
               (g.y_scale != Scale::log || y > 0);
      };
      if (se.kind == SeriesKind::line) {
        StrokeCmd cmd;
        cmd.width = static_cast<float>(std::max(0.25, se.width * s_));
        cmd.color = col;
        for (double dl : se.dash) cmd.dash.push_back(static_cast<float>(dl * s_));
        cmd.clip = g.plot;
        cmd.xy.reserve(se.x.size() * 2);
        for (std::size_t k = 0; k < se.x.size(); ++k) {
          if (ok(se.x[k], se.y[k])) {
            cmd.xy.push_back(static_cast<float>(g.px(se.x[k])));
            cmd.xy.push_back(static_cast<float>(g.py(se.y[k])));
          } else if (!cmd.xy.empty() && !std::isnan(cmd.xy[cmd.xy.size() - 2])) {
            cmd.xy.push_back(std::numeric_limits<float>::quiet_NaN());
            cmd.xy.push_back(std::numeric_limits<float>::quiet_NaN());
          }
        }
        d().commands.emplace_back(std::move(cmd));
      } else {
        MarkersCmd cmd;
        cmd.diameter = static_cast<float>(std::max(0.5, se.point_size * s_));
        cmd.color = col;
        cmd.clip = g.plot;
        cmd.xy.reserve(se.x.size() * 2);
        for (std::size_t k = 0; k < se.x.size(); ++k) {
          if (!ok(se.x[k], se.y[k])) continue;
          cmd.xy.push_back(static_cast<float>(g.px(se.x[k])));
          cmd.xy.push_back(static_cast<float>(g.py(se.y[k])));
        }
        d().commands.emplace_back(std::move(cmd));
      }
    }
  }

  // The frame, ticks outward, and the tick labels.
  void draw_frame_and_ticks(std::size_t i) {
    const PanelGeometry& g = out_.panels[i];
    const PanelText& t = text_[i];
    const Rect& pr = g.plot;
    const Color fg = fig_.foreground;
    StrokeCmd frame;
    frame.xy = {pr.x0, pr.y0, pr.x1, pr.y0, pr.x1, pr.y1, pr.x0, pr.y1, pr.x0, pr.y0};
    frame.width = frame_w_;
    frame.color = fg;
    d().commands.emplace_back(std::move(frame));
    for (std::size_t k = 0; k < g.x_ticks.size(); ++k) {
      const Tick& tk = g.x_ticks[k];
      const double x = g.px(tk.value);
      const double len = tk.major ? tick_len_ : tick_len_ * 0.55;
      add_segment(d(), x, pr.y1, x, pr.y1 + len, frame_w_, fg);
      if (g.x_labels && !tk.label.empty())
        add_text(d(), t.x_ticks[k], x - t.x_ticks[k].advance / 2, pr.y1 + tick_len_ + gap_ + digit_h_, fg);
    }
    for (std::size_t k = 0; k < g.y_ticks.size(); ++k) {
      const Tick& tk = g.y_ticks[k];
      const double y = g.py(tk.value);
      const double len = tk.major ? tick_len_ : tick_len_ * 0.55;
      add_segment(d(), pr.x0 - len, y, pr.x0, y, frame_w_, fg);
      if (g.y_labels && !tk.label.empty())
        add_text(d(), t.y_ticks[k], pr.x0 - tick_len_ - gap_ - t.y_ticks[k].ink_right, y + digit_h_ / 2, fg);
    }
  }

  // The axis labels and the panel's title.
  void draw_labels(std::size_t i) {
    const PanelGeometry& g = out_.panels[i];
    const PanelText& t = text_[i];
    const Rect& pr = g.plot;
    const Color fg = fig_.foreground;
    if (t.x_label) {
      const double top = pr.y1 + tick_len_ + gap_ + (g.x_labels ? t.x_tick_height + gap_ : 0);
      add_text(d(), *t.x_label, (pr.x0 + pr.x1) / 2 - t.x_label->advance / 2, top + t.x_label->ascent, fg);
    }
    if (t.y_label) {
      // Rotated: the text's top (ascent side) faces left, at the left edge of the margin.
      const double right = pr.x0 - tick_len_ - gap_ - (g.y_labels ? t.y_tick_max_width + gap_ : 0);
      const double lx = right - t.y_label->ascent - t.y_label->descent;
      add_text(d(), *t.y_label, lx + t.y_label->ascent, (pr.y0 + pr.y1) / 2 + t.y_label->advance / 2, fg, true);
    }
    if (t.title) add_text(d(), *t.title, (pr.x0 + pr.x1) / 2 - t.title->advance / 2, pr.y0 - gap_ - t.title->descent, fg);
  }

  // Where a w x h box goes in a corner of panel i's plot area.
  std::pair<double, double> boxed_corner(std::size_t i, double w, double h, Corner corner) const {
    const Rect& pr = out_.panels[i].plot;
    const double inset = 4 * s_;
    const double bx = (corner == Corner::upper_left || corner == Corner::lower_left) ? pr.x0 + inset : pr.x1 - inset - w;
    const double by = (corner == Corner::upper_left || corner == Corner::upper_right) ? pr.y0 + inset : pr.y1 - inset - h;
    return {bx, by};
  }

  // The corner label on a translucent box so it reads over dense points.
  void draw_corner_label(std::size_t i) {
    const Panel& p = fig_.panels[i];
    if (p.corner_label.empty()) return;
    TextLayout l = fonts_.layout(p.corner_label, fig_.font, label_px_);
    const double padx = 2 * s_, pady = 1 * s_;
    const double w = l.advance + 2 * padx, h = l.ascent + l.descent + 2 * pady;
    const auto [bx, by] = boxed_corner(i, w, h, p.corner);
    Color bg = fig_.background;
    bg.a = 0.8f;
    d().commands.emplace_back(FillCmd{{static_cast<float>(bx), static_cast<float>(by), static_cast<float>(bx + w),
                                       static_cast<float>(by + h)},
                                      bg});
    const double baseline = by + pady + l.ascent;
    add_text(d(), std::move(l), bx + padx, baseline, fig_.foreground);
  }

  // The legend: a line or a dot per named series, then its name; in the corner that covers the
  // fewest data points when automatic.
  void draw_legend(std::size_t i) {
    const Panel& p = fig_.panels[i];
    const PanelGeometry& g = out_.panels[i];
    std::vector<std::pair<std::size_t, TextLayout>> entries;
    for (std::size_t k = 0; k < p.series.size(); ++k)
      if (!p.series[k].name.empty()) entries.emplace_back(k, fonts_.layout(p.series[k].name, fig_.font, label_px_));
    if (!p.legend.show || entries.empty()) return;
    const double sample = 16 * s_, pad = 3 * s_;
    double row_h = 0, text_w = 0;
    for (auto& [k, l] : entries) {
      row_h = std::max(row_h, l.ascent + l.descent);
      text_w = std::max(text_w, l.advance);
    }
    const double w = pad + sample + pad + text_w + pad, h = pad + row_h * entries.size() + pad;
    Corner corner = p.legend.corner;
    if (p.legend.automatic) {
      // The corner whose box covers the fewest data points (first in order on ties).
      std::size_t best = SIZE_MAX;
      for (Corner c : {Corner::upper_right, Corner::upper_left, Corner::lower_right, Corner::lower_left}) {
        if (!p.corner_label.empty() && c == p.corner) continue;
        const auto [cx, cy] = boxed_corner(i, w, h, c);
        std::size_t covered = 0;
        for (const Series& se : p.series)
          for (std::size_t k = 0; k < se.x.size(); ++k) {
            const double x = g.px(se.x[k]), y = g.py(se.y[k]);
            covered += x >= cx && x <= cx + w && y >= cy && y <= cy + h;
          }
        if (covered < best) {
          best = covered;
          corner = c;
        }
      }
    }
    const auto [bx, by] = boxed_corner(i, w, h, corner);
    Color bg = fig_.background;
    bg.a = 0.85f;
    const Rect box{static_cast<float>(bx), static_cast<float>(by), static_cast<float>(bx + w), static_cast<float>(by + h)};
    d().commands.emplace_back(FillCmd{box, bg});
    StrokeCmd bf;
    bf.xy = {box.x0, box.y0, box.x1, box.y0, box.x1, box.y1, box.x0, box.y1, box.x0, box.y0};
    bf.width = std::max(1.0f, static_cast<float>(0.5 * s_));
    bf.color = {0.6f, 0.6f, 0.6f, 1};
    d().commands.emplace_back(std::move(bf));
    std::size_t auto_count = 0;
    std::vector<Color> colors;
    for (const Series& se : p.series) colors.push_back(se.auto_color ? cycle_color(auto_count++) : se.color);
    double yrow = by + pad;
    for (auto& [k, l] : entries) {
      const Series& se = p.series[k];
      const double cy = yrow + row_h / 2;
      if (se.kind == SeriesKind::line) {
        StrokeCmd sc;
        sc.xy = {static_cast<float>(bx + pad), static_cast<float>(cy), static_cast<float>(bx + pad + sample),
                 static_cast<float>(cy)};
        sc.width = static_cast<float>(std::max(0.25, se.width * s_));
        sc.color = colors[k];
        for (double dl : se.dash) sc.dash.push_back(static_cast<float>(dl * s_));
        d().commands.emplace_back(std::move(sc));
      } else {
        MarkersCmd mc;
        mc.xy = {static_cast<float>(bx + pad + sample / 2), static_cast<float>(cy)};
        mc.diameter = static_cast<float>(std::max(3.0, se.point_size * s_ * 2));
        mc.color = colors[k];
        d().commands.emplace_back(std::move(mc));
      }
      add_text(d(), l, bx + pad + sample + pad, yrow + l.ascent, fig_.foreground);
      yrow += row_h;
    }
  }

  const Figure& fig_;
  FontCache& fonts_;
  const std::size_t n_;
  const int rows_, cols_;
  const double s_;   // px per pt
  FigureLayout out_;
  int tick_px_ = 0, label_px_ = 0, title_px_ = 0, ftitle_px_ = 0;
  double tick_len_ = 0, gap_ = 0, margin_ = 0, digit_h_ = 0, bar_gap_ = 0, bar_width_ = 0;
  float frame_w_ = 1;
  std::vector<Limits> xs_, ys_;
  std::vector<PanelText> text_;
  std::optional<TextLayout> ftitle_;
  double ftitle_h_ = 0;
  std::vector<double> left_m_, right_m_, top_m_, bottom_m_;
  double between_ = 0, plot_w_ = 0, plot_h_ = 0, origin_x_ = 0, origin_y_ = 0;
};

}  // namespace

FigureLayout layout_figure(const Figure& fig, FontCache& fonts) { return Layouter(fig, fonts).run(); }

}  // namespace cardan::plot
