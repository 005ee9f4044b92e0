// Figure layout.
//
// Scale: px_per_pt = dpi / 72; every size in the Figure is in pt. Text is laid out at
// round(size * px_per_pt) px. Mapping: for an axis with limits [lo, hi] (log: log10 of them),
// px = x0 + (u(v) - u(lo)) / (u(hi) - u(lo)) * (x1 - x0), y flipped, with the plot rectangle on
// integer pixel edges. Margins are measured: left = tick + gap + widest y tick label + gap +
// y-label height; bottom likewise for x; top = title; right = half the widest x tick label. Margins
// are the maxima over each grid column (left/right) and row (top/bottom), and all plot areas get
// the same size, so panels line up.
#include "plot/layout.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cardan::plot {

namespace {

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
    lim = data_limits(all, a.scale, a.pad);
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
};

}  // namespace

double PanelGeometry::px(double x) const {
  double t = (unit(x, x_scale) - unit(this->x.lo, x_scale)) / (unit(this->x.hi, x_scale) - unit(this->x.lo, x_scale));
  return plot.x0 + t * (plot.x1 - plot.x0);
}

double PanelGeometry::py(double y) const {
  double t = (unit(y, y_scale) - unit(this->y.lo, y_scale)) / (unit(this->y.hi, y_scale) - unit(this->y.lo, y_scale));
  return plot.y1 - t * (plot.y1 - plot.y0);
}

FigureLayout layout_figure(const Figure& fig, FontCache& fonts) {
  if (fig.width < 16 || fig.height < 16) throw std::invalid_argument("figure must be at least 16x16 px");
  if (!(fig.dpi > 0)) throw std::invalid_argument("figure dpi must be > 0");
  const int rows = std::max(1, fig.rows), cols = std::max(1, fig.columns);
  const std::size_t n = fig.panels.size();
  if (n == 0) throw std::invalid_argument("figure has no panels");
  if (n > static_cast<std::size_t>(rows * cols))
    throw std::invalid_argument(std::to_string(n) + " panels do not fit a " + std::to_string(rows) + "x" +
                                std::to_string(cols) + " grid");
  for (const Panel& p : fig.panels)
    for (const Series& s : p.series)
      if (s.x.size() != s.y.size()) throw std::invalid_argument("series \"" + s.name + "\": x and y differ in length");

  FigureLayout out;
  const double s = fig.dpi / 72.0;
  out.px_per_pt = s;
  auto px_of = [&](double pt) { return std::max(1, static_cast<int>(std::lround(pt * s))); };
  const int tick_px = px_of(fig.font_size), label_px = px_of(fig.label_size), title_px = px_of(fig.title_size),
            ftitle_px = px_of(fig.figure_title_size);
  const double tick_len = fig.tick_length * s, gap = 3.0 * s, margin = fig.margin * s;
  const auto frame_w = static_cast<float>(std::max(1.0, fig.frame_width * s));
  const Color fg = fig.foreground;
  // Height of a digit above the baseline: aligns tick labels on their digits.
  const double digit_h = -fonts.layout("0", fig.font, tick_px).ink_top;

  DrawList& d = out.draw;
  d.width = fig.width;
  d.height = fig.height;
  d.background = fig.background;

  // Limits, with sharing.
  std::vector<Limits> xl(n), yl(n);
  for (std::size_t i = 0; i < n; ++i) {
    xl[i] = axis_limits(fig.panels[i], true);
    yl[i] = axis_limits(fig.panels[i], false);
  }
  std::vector<Limits> xs = xl, ys = yl;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (same_group(fig, fig.share_x, i, j) && fig.panels[i].x.scale == fig.panels[j].x.scale) xs[i] = merge(xs[i], xl[j]);
      if (same_group(fig, fig.share_y, i, j) && fig.panels[i].y.scale == fig.panels[j].y.scale) ys[i] = merge(ys[i], yl[j]);
    }

  out.panels.resize(n);
  std::vector<PanelText> text(n);
  double ftitle_h = 0;
  std::optional<TextLayout> ftitle;
  if (!fig.title.empty()) {
    ftitle = fonts.layout(fig.title, fig.font, ftitle_px);
    ftitle_h = ftitle->ascent + ftitle->descent + gap;
  }
  const double cell_w = (fig.width - 2 * margin) / cols, cell_h = (fig.height - 2 * margin - ftitle_h) / rows;

  auto measure_x_ticks = [&](std::size_t i) {
    PanelText& t = text[i];
    t.x_ticks.clear();
    t.x_tick_height = 0;
    t.x_tick_max_width = 0;
    if (!out.panels[i].x_labels) return;
    for (const Tick& tk : out.panels[i].x_ticks) {
      TextLayout l = tk.label.empty() ? TextLayout{} : fonts.layout(tk.label, fig.font, tick_px);
      t.x_tick_height = std::max(t.x_tick_height, digit_h + l.ink_bottom);
      t.x_tick_max_width = std::max(t.x_tick_max_width, l.advance);
      t.x_ticks.push_back(std::move(l));
    }
  };

  for (std::size_t i = 0; i < n; ++i) {
    const Panel& p = fig.panels[i];
    PanelGeometry& g = out.panels[i];
    g.x = xs[i];
    g.y = ys[i];
    g.x_scale = p.x.scale;
    g.y_scale = p.y.scale;
    // Outer panels only carry labels of shared axes.
    bool shared_x = fig.share_x == Share::all || fig.share_x == Share::column;
    bool shared_y = fig.share_y == Share::all || fig.share_y == Share::row;
    bool bottom = i + cols >= n;
    bool left = panel_column(fig, i) == 0;
    g.x_labels = p.x.ticks && (!fig.outer_labels_only || !shared_x || bottom);
    g.y_labels = p.y.ticks && (!fig.outer_labels_only || !shared_y || left);
    int x_target = std::clamp(static_cast<int>(cell_w / (7.0 * tick_px)), 2, 8);
    int y_target = std::clamp(static_cast<int>(cell_h / (5.0 * tick_px)), 2, 7);
    if (p.x.ticks) g.x_ticks = make_ticks(g.x.lo, g.x.hi, g.x_scale, x_target);
    if (p.y.ticks) g.y_ticks = make_ticks(g.y.lo, g.y.hi, g.y_scale, y_target);
    PanelText& t = text[i];
    measure_x_ticks(i);
    if (g.y_labels)
      for (const Tick& tk : g.y_ticks) {
        TextLayout l = tk.label.empty() ? TextLayout{} : fonts.layout(tk.label, fig.font, tick_px);
        t.y_tick_max_width = std::max(t.y_tick_max_width, static_cast<double>(l.ink_right));
        t.y_ticks.push_back(std::move(l));
      }
    bool show_x_label = (!fig.outer_labels_only || !shared_x || bottom) && !axis_text(p.x).empty();
    bool show_y_label = (!fig.outer_labels_only || !shared_y || left) && !axis_text(p.y).empty();
    if (show_x_label) t.x_label = fonts.layout(axis_text(p.x), fig.font, label_px);
    if (show_y_label) t.y_label = fonts.layout(axis_text(p.y), fig.font, label_px);
    if (!p.title.empty()) t.title = fonts.layout(p.title, fig.font, title_px);
  }

  // Margins per grid column and row.
  std::vector<double> left_m(cols, 0), right_m(cols, 0), top_m(rows, 0), bottom_m(rows, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const PanelText& t = text[i];
    const PanelGeometry& g = out.panels[i];
    int r = panel_row(fig, i), c = panel_column(fig, i);
    double l = tick_len + gap;
    if (g.y_labels) l += t.y_tick_max_width + gap;
    if (t.y_label) l += t.y_label->ascent + t.y_label->descent + gap;
    double b = tick_len + gap;
    if (g.x_labels) b += t.x_tick_height + gap;
    if (t.x_label) b += t.x_label->ascent + t.x_label->descent + gap;
    double top = t.title ? t.title->ascent + t.title->descent + gap : (g.y_labels ? digit_h : 0);
    double rt = g.x_labels ? t.x_tick_max_width / 2 : 0;
    left_m[c] = std::max(left_m[c], l);
    right_m[c] = std::max(right_m[c], rt);
    top_m[r] = std::max(top_m[r], top);
    bottom_m[r] = std::max(bottom_m[r], b);
  }
  double sum_w = 0, sum_h = 0;
  for (int c = 0; c < cols; ++c) sum_w += left_m[c] + right_m[c];
  for (int r = 0; r < rows; ++r) sum_h += top_m[r] + bottom_m[r];
  const double between = margin;
  const double plot_w = std::floor((fig.width - 2 * margin - sum_w - (cols - 1) * between) / cols);
  const double plot_h = std::floor((fig.height - 2 * margin - ftitle_h - sum_h - (rows - 1) * between) / rows);
  if (plot_w < 8 || plot_h < 8)
    throw std::invalid_argument("figure of " + std::to_string(fig.width) + "x" + std::to_string(fig.height) +
                                " px is too small for its panels and text at " + std::to_string(fig.dpi) + " dpi");
  // Centre the grid in what the margins leave.
  const double used_w = sum_w + cols * plot_w + (cols - 1) * between;
  const double used_h = sum_h + rows * plot_h + (rows - 1) * between;
  const double origin_x = std::floor((fig.width - used_w) / 2);
  const double origin_y = std::floor(margin + ftitle_h + (fig.height - 2 * margin - ftitle_h - used_h) / 2);

  if (ftitle) add_text(d, *ftitle, fig.width / 2.0 - ftitle->advance / 2, margin + ftitle->ascent, fg);

  for (std::size_t i = 0; i < n; ++i) {
    const Panel& p = fig.panels[i];
    PanelGeometry& g = out.panels[i];
    PanelText& t = text[i];
    int r = panel_row(fig, i), c = panel_column(fig, i);
    double x0 = origin_x, y0 = origin_y;
    for (int k = 0; k < c; ++k) x0 += left_m[k] + plot_w + right_m[k] + between;
    for (int k = 0; k < r; ++k) y0 += top_m[k] + plot_h + bottom_m[k] + between;
    x0 += left_m[c];
    y0 += top_m[r];
    g.plot = {static_cast<float>(std::round(x0)), static_cast<float>(std::round(y0)),
              static_cast<float>(std::round(x0) + plot_w), static_cast<float>(std::round(y0) + plot_h)};
    const Rect& pr = g.plot;

    // Fewer x ticks while their labels would touch.
    if (g.x_labels && g.x_scale == Scale::linear) {
      int target = static_cast<int>(g.x_ticks.size());
      while (target > 2) {
        bool overlap = false;
        for (std::size_t k = 1; k < g.x_ticks.size(); ++k) {
          double a = g.px(g.x_ticks[k - 1].value) + t.x_ticks[k - 1].advance / 2;
          double b = g.px(g.x_ticks[k].value) - t.x_ticks[k].advance / 2;
          if (b - a < 1.5 * gap) overlap = true;
        }
        if (!overlap) break;
        --target;
        g.x_ticks = make_ticks(g.x.lo, g.x.hi, g.x_scale, target);
        measure_x_ticks(i);
      }
    }

    if (fig.grid) {
      Color gc{0.85f, 0.85f, 0.85f, 1};
      float gw = std::max(1.0f, static_cast<float>(0.5 * s));
      for (const Tick& tk : g.x_ticks)
        if (tk.major) add_segment(d, g.px(tk.value), pr.y0, g.px(tk.value), pr.y1, gw, gc);
      for (const Tick& tk : g.y_ticks)
        if (tk.major) add_segment(d, pr.x0, g.py(tk.value), pr.x1, g.py(tk.value), gw, gc);
    }

    // Series, clipped to the plot area.
    std::size_t auto_index = 0;
    for (const Series& se : p.series) {
      Color col = se.auto_color ? cycle_color(auto_index++) : se.color;
      auto ok = [&](double x, double y) {
        return std::isfinite(x) && std::isfinite(y) && (g.x_scale != Scale::log || x > 0) &&
               (g.y_scale != Scale::log || y > 0);
      };
      if (se.kind == SeriesKind::line) {
        StrokeCmd cmd;
        cmd.width = static_cast<float>(std::max(0.25, se.width * s));
        cmd.color = col;
        for (double dl : se.dash) cmd.dash.push_back(static_cast<float>(dl * s));
        cmd.clip = pr;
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
        d.commands.emplace_back(std::move(cmd));
      } else {
        MarkersCmd cmd;
        cmd.diameter = static_cast<float>(std::max(0.5, se.point_size * s));
        cmd.color = col;
        cmd.clip = pr;
        cmd.xy.reserve(se.x.size() * 2);
        for (std::size_t k = 0; k < se.x.size(); ++k) {
          if (!ok(se.x[k], se.y[k])) continue;
          cmd.xy.push_back(static_cast<float>(g.px(se.x[k])));
          cmd.xy.push_back(static_cast<float>(g.py(se.y[k])));
        }
        d.commands.emplace_back(std::move(cmd));
      }
    }

    // Frame and ticks (outward).
    {
      StrokeCmd frame;
      frame.xy = {pr.x0, pr.y0, pr.x1, pr.y0, pr.x1, pr.y1, pr.x0, pr.y1, pr.x0, pr.y0};
      frame.width = frame_w;
      frame.color = fg;
      d.commands.emplace_back(std::move(frame));
    }
    for (std::size_t k = 0; k < g.x_ticks.size(); ++k) {
      const Tick& tk = g.x_ticks[k];
      double x = g.px(tk.value);
      double len = tk.major ? tick_len : tick_len * 0.55;
      add_segment(d, x, pr.y1, x, pr.y1 + len, frame_w, fg);
      if (g.x_labels && !tk.label.empty())
        add_text(d, t.x_ticks[k], x - t.x_ticks[k].advance / 2, pr.y1 + tick_len + gap + digit_h, fg);
    }
    for (std::size_t k = 0; k < g.y_ticks.size(); ++k) {
      const Tick& tk = g.y_ticks[k];
      double y = g.py(tk.value);
      double len = tk.major ? tick_len : tick_len * 0.55;
      add_segment(d, pr.x0 - len, y, pr.x0, y, frame_w, fg);
      if (g.y_labels && !tk.label.empty())
        add_text(d, t.y_ticks[k], pr.x0 - tick_len - gap - t.y_ticks[k].ink_right, y + digit_h / 2, fg);
    }
    if (t.x_label) {
      double top = pr.y1 + tick_len + gap + (g.x_labels ? t.x_tick_height + gap : 0);
      add_text(d, *t.x_label, (pr.x0 + pr.x1) / 2 - t.x_label->advance / 2, top + t.x_label->ascent, fg);
    }
    if (t.y_label) {
      // Rotated: the text's top (ascent side) faces left, at the left edge of the margin.
      double right = pr.x0 - tick_len - gap - (g.y_labels ? t.y_tick_max_width + gap : 0);
      double lx = right - t.y_label->ascent - t.y_label->descent;
      add_text(d, *t.y_label, lx + t.y_label->ascent, (pr.y0 + pr.y1) / 2 + t.y_label->advance / 2, fg, true);
    }
    if (t.title) add_text(d, *t.title, (pr.x0 + pr.x1) / 2 - t.title->advance / 2, pr.y0 - gap - t.title->descent, fg);

    // Corner label on a translucent box so it reads over dense points.
    const double inset = 4 * s;
    auto boxed_corner = [&](double w, double h, Corner corner) {
      double bx = (corner == Corner::upper_left || corner == Corner::lower_left) ? pr.x0 + inset : pr.x1 - inset - w;
      double by = (corner == Corner::upper_left || corner == Corner::upper_right) ? pr.y0 + inset : pr.y1 - inset - h;
      return std::pair<double, double>{bx, by};
    };
    if (!p.corner_label.empty()) {
      TextLayout l = fonts.layout(p.corner_label, fig.font, label_px);
      double padx = 2 * s, pady = 1 * s;
      double w = l.advance + 2 * padx, h = l.ascent + l.descent + 2 * pady;
      auto [bx, by] = boxed_corner(w, h, p.corner);
      Color bg = fig.background;
      bg.a = 0.8f;
      d.commands.emplace_back(FillCmd{{static_cast<float>(bx), static_cast<float>(by), static_cast<float>(bx + w),
                                       static_cast<float>(by + h)},
                                      bg});
      const double baseline = by + pady + l.ascent;
      add_text(d, std::move(l), bx + padx, baseline, fg);
    }

    // Legend: a line or a dot per named series, then its name.
    std::vector<std::pair<std::size_t, TextLayout>> entries;
    for (std::size_t k = 0; k < p.series.size(); ++k)
      if (!p.series[k].name.empty()) entries.emplace_back(k, fonts.layout(p.series[k].name, fig.font, label_px));
    if (p.legend.show && !entries.empty()) {
      double sample = 16 * s, pad = 3 * s, row_h = 0, text_w = 0;
      for (auto& [k, l] : entries) {
        row_h = std::max(row_h, l.ascent + l.descent);
        text_w = std::max(text_w, l.advance);
      }
      double w = pad + sample + pad + text_w + pad, h = pad + row_h * entries.size() + pad;
      Corner corner = p.legend.corner;
      if (p.legend.automatic) {
        // The corner whose box covers the fewest data points (first in order on ties).
        std::size_t best = SIZE_MAX;
        for (Corner c : {Corner::upper_right, Corner::upper_left, Corner::lower_right, Corner::lower_left}) {
          if (!p.corner_label.empty() && c == p.corner) continue;
          auto [cx, cy] = boxed_corner(w, h, c);
          std::size_t n = 0;
          for (const Series& se : p.series)
            for (std::size_t k = 0; k < se.x.size(); ++k) {
              double x = g.px(se.x[k]), y = g.py(se.y[k]);
              n += x >= cx && x <= cx + w && y >= cy && y <= cy + h;
            }
          if (n < best) {
            best = n;
            corner = c;
          }
        }
      }
      auto [bx, by] = boxed_corner(w, h, corner);
      Color bg = fig.background;
      bg.a = 0.85f;
      Rect box{static_cast<float>(bx), static_cast<float>(by), static_cast<float>(bx + w), static_cast<float>(by + h)};
      d.commands.emplace_back(FillCmd{box, bg});
      StrokeCmd bf;
      bf.xy = {box.x0, box.y0, box.x1, box.y0, box.x1, box.y1, box.x0, box.y1, box.x0, box.y0};
      bf.width = std::max(1.0f, static_cast<float>(0.5 * s));
      bf.color = {0.6f, 0.6f, 0.6f, 1};
      d.commands.emplace_back(std::move(bf));
      std::size_t auto_count = 0;
      std::vector<Color> colors;
      for (const Series& se : p.series) colors.push_back(se.auto_color ? cycle_color(auto_count++) : se.color);
      double yrow = by + pad;
      for (auto& [k, l] : entries) {
        const Series& se = p.series[k];
        double cy = yrow + row_h / 2;
        if (se.kind == SeriesKind::line) {
          StrokeCmd sc;
          sc.xy = {static_cast<float>(bx + pad), static_cast<float>(cy), static_cast<float>(bx + pad + sample),
                   static_cast<float>(cy)};
          sc.width = static_cast<float>(std::max(0.25, se.width * s));
          sc.color = colors[k];
          for (double dl : se.dash) sc.dash.push_back(static_cast<float>(dl * s));
          d.commands.emplace_back(std::move(sc));
        } else {
          MarkersCmd mc;
          mc.xy = {static_cast<float>(bx + pad + sample / 2), static_cast<float>(cy)};
          mc.diameter = static_cast<float>(std::max(3.0, se.point_size * s * 2));
          mc.color = colors[k];
          d.commands.emplace_back(std::move(mc));
        }
        add_text(d, l, bx + pad + sample + pad, yrow + l.ascent, fg);
        yrow += row_h;
      }
    }
  }
  return out;
}

}  // namespace cardan::plot
