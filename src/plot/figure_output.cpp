// Figure kinds -> Figure. Each kind is a unit of the table at the bottom: what it needs from the
// runs, and how it builds its Figure from the data (its keys were read by the scene loader).
// Angles are wrapped only for drawing: a = remainder(a, 2 pi), moved from -pi to pi so the
// range is (-pi, pi]; a line breaks where a wrapped coordinate jumps by more than pi.
#include "plot/figure_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <set>
#include <stdexcept>

#include "integrate/time_grid.hpp"
#include "io/format.hpp"
#include "scene/scene.hpp"

namespace cardan::plot {

namespace {

const double kPi = std::acos(-1.0);

// What a figure kind needs from the runs.
struct Needs {
  bool trajectory = false;        // the scene's samples
  bool map = false;               // the scene's map
  bool sweep_map = false;         // each sweep value's map
  bool sweep_trajectory = false;  // each sweep value's samples
};

[[noreturn]] void data_error(const OutputSpec& o, const std::string& what) {
  throw std::invalid_argument("output \"" + o.name + "\" (" + o.kind_name + "): " + what);
}

const std::vector<double>& column(const OutputSpec& o, const Columns& c, const std::string& name, const char* which) {
  const std::vector<double>* v = c.find(name);
  if (!v) data_error(o, std::string("the ") + which + " has no column \"" + name + "\"");
  return *v;
}

bool wrapped(const FigureStyle& s, const std::string& col) {
  return is_angle_column(col) && (s.wrap_all || std::find(s.wrap.begin(), s.wrap.end(), col) != s.wrap.end());
}

std::vector<double> maybe_wrap(const FigureStyle& s, const std::string& col, const std::vector<double>& v) {
  if (!wrapped(s, col)) return v;
  std::vector<double> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), wrap_angle);
  return out;
}

// Inserts NaN points where a wrapped coordinate jumps (so lines do not cross the panel).
void break_jumps(Series& s, bool x_wrapped, bool y_wrapped) {
  if (!x_wrapped && !y_wrapped) return;
  std::vector<double> x, y;
  x.reserve(s.x.size());
  y.reserve(s.y.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    if (k > 0 && ((x_wrapped && std::fabs(s.x[k] - s.x[k - 1]) > kPi) || (y_wrapped && std::fabs(s.y[k] - s.y[k - 1]) > kPi))) {
      x.push_back(nan);
      y.push_back(nan);
    }
    x.push_back(s.x[k]);
    y.push_back(s.y[k]);
  }
  s.x = std::move(x);
  s.y = std::move(y);
}

void set_axis(Axis& a, const std::string& col, const FigureStyle& s, std::optional<double> lo, std::optional<double> hi) {
  a.label = column_label(col);
  a.unit = column_unit(col);
  a.min = lo;
  a.max = hi;
  if (wrapped(s, col)) {
    if (!a.min) a.min = -kPi;
    if (!a.max) a.max = kPi;
  }
}

// A timeseries, phase or poincare panel from one run.
Panel make_panel(const OutputSpec& o, const PanelSpec& pp, const RunData& run, double default_point) {
  const FigureStyle& st = o.figure.style;
  Panel p;
  p.title = pp.title;
  if (pp.kind == PanelKind::timeseries) {
    const auto& t = column(o, run.trajectory, "t", "trajectory");
    p.x.label = "t";
    p.x.unit = "s";
    p.x.min = pp.x_min;
    p.x.max = pp.x_max;
    p.x.pad = 0;
    std::set<std::string> units;
    for (const auto& c : pp.components) {
      Series s;
      s.kind = SeriesKind::line;
      s.width = st.line_width;
      s.x = t;
      s.y = maybe_wrap(st, c, column(o, run.trajectory, c, "trajectory"));
      break_jumps(s, false, wrapped(st, c));
      if (pp.components.size() > 1) s.name = column_label(c);
      if (st.color && pp.components.size() == 1) {
        s.color = *st.color;
        s.auto_color = false;
      }
      units.insert(column_unit(c));
      p.series.push_back(std::move(s));
    }
    if (pp.components.size() == 1) {
      p.y.label = column_label(pp.components[0]);
    } else {
      const bool angles = std::all_of(pp.components.begin(), pp.components.end(),
                                      [](const std::string& c) { return is_angle_column(c); });
      p.y.label = angles ? "angle" : "";
    }
    if (units.size() == 1) p.y.unit = *units.begin();
    p.y.min = pp.y_min;
    p.y.max = pp.y_max;
    p.legend.show = pp.legend;
    return p;
  }
  const bool strobe = pp.kind == PanelKind::poincare;
  const Columns& src = strobe ? run.strobe : run.trajectory;
  const char* which = strobe ? "strobe points" : "trajectory";
  Series s;
  s.kind = strobe ? SeriesKind::scatter : SeriesKind::line;
  s.width = st.line_width;
  s.point_size = st.point_size.value_or(default_point);
  s.x = maybe_wrap(st, pp.x, column(o, src, pp.x, which));
  s.y = maybe_wrap(st, pp.y, column(o, src, pp.y, which));
  if (!strobe) break_jumps(s, wrapped(st, pp.x), wrapped(st, pp.y));
  if (st.color) {
    s.color = *st.color;
    s.auto_color = false;
  }
  set_axis(p.x, pp.x, st, pp.x_min, pp.x_max);
  set_axis(p.y, pp.y, st, pp.y_min, pp.y_max);
  const bool marker = pp.marker && !s.x.empty();
  const double mx = marker ? s.x.back() : 0, my = marker ? s.y.back() : 0;
  p.series.push_back(std::move(s));
  if (marker) {
    Series m;
    m.kind = SeriesKind::scatter;
    m.x = {mx};
    m.y = {my};
    m.point_size = std::max(3.0, 4 * st.line_width);
    m.color = cycle_color(2);
    m.auto_color = false;
    p.series.push_back(std::move(m));
  }
  return p;
}

Figure base_figure(const FigureStyle& st) {
  Figure f;
  f.width = st.width;
  f.height = st.height;
  f.dpi = st.dpi;
  f.font = st.font == FontName::serif ? FontFace::serif : st.font == FontName::mono ? FontFace::mono : FontFace::sans;
  f.font_size = st.font_size;
  f.label_size = st.label_size;
  f.title_size = st.title_size;
  f.figure_title_size = st.title_size + 1;
  f.grid = st.grid;
  if (st.title) f.title = *st.title;
  return f;
}

Share share_of(ShareLimits s) {
  switch (s) {
    case ShareLimits::all: return Share::all;
    case ShareLimits::none: return Share::none;
    case ShareLimits::row: return Share::row;
    case ShareLimits::column: return Share::column;
  }
  return Share::all;
}

// ---- the kinds ----

Needs panels_needs(const FigureSpec& f) {
  Needs n;
  for (const PanelSpec& p : f.panels) (p.kind == PanelKind::poincare ? n.map : n.trajectory) = true;
  return n;
}

Figure build_panels(const OutputSpec& o, const FigureData& data) {
  Figure f = base_figure(o.figure.style);
  for (const PanelSpec& pp : o.figure.panels) f.panels.push_back(make_panel(o, pp, data.run, 1.0));
  if (o.figure.kind == FigureKind::figure) {
    f.columns = o.figure.columns > 0 ? o.figure.columns : static_cast<int>(f.panels.size());
    f.rows = (static_cast<int>(f.panels.size()) + f.columns - 1) / f.columns;
  }
  return f;
}

Needs sheet_needs(const FigureSpec& f) {
  Needs n;
  (f.panels[0].kind == PanelKind::poincare ? n.sweep_map : n.sweep_trajectory) = true;
  return n;
}

// A sheet panel's label: {} and {value} the sweep value, {verdict} "regular" or "chaotic", and
// {indicator} the indicator's value to 3 significant digits.
std::string sheet_label(std::string label, const SweepRun& run) {
  auto put = [&](std::string_view field, const std::string& value) {
    for (std::size_t at = 0; (at = label.find(field, at)) != std::string::npos; at += value.size())
      label.replace(at, field.size(), value);
  };
  put("{}", format_number(run.value));
  put("{value}", format_number(run.value));
  if (run.indicator) {
    char v[32];
    std::snprintf(v, sizeof v, "%.3g", run.indicator->value);
    put("{verdict}", run.indicator->chaotic ? "chaotic" : "regular");
    put("{indicator}", v);
  }
  return label;
}

Figure build_sheet(const OutputSpec& o, const FigureData& data) {
  const FigureStyle& st = o.figure.style;
  Figure f = base_figure(st);
  if (data.sweep.empty()) data_error(o, "no sweep runs to draw");
  const PanelSpec& pp = o.figure.panels[0];
  for (const SweepRun& run : data.sweep) {
    Panel p = make_panel(o, pp, run.run, 0.6);
    if (o.figure.panel_indicator && !run.indicator)
      data_error(o, "its label names {verdict} or {indicator}, and the panel of " + format_number(run.value) + " has no indicator");
    p.corner_label = sheet_label(o.figure.label, run);
    f.panels.push_back(std::move(p));
  }
  if (o.figure.columns > 0) {
    f.columns = o.figure.columns;
    f.rows = (static_cast<int>(f.panels.size()) + f.columns - 1) / f.columns;
  } else {
    grid_for(static_cast<int>(f.panels.size()), static_cast<double>(st.width) / st.height, f.rows, f.columns);
  }
  f.share_x = f.share_y = share_of(o.figure.share);
  if (!st.title) {
    const std::string what = pp.kind == PanelKind::poincare ? "Poincar\xC3\xA9 maps " : "Phase plots ";
    f.title = what + column_label(pp.y) + "(" + column_label(pp.x) + ")";
  }
  return f;
}

Needs orbit_needs(const FigureSpec&) {
  Needs n;
  n.sweep_map = true;
  return n;
}

Figure build_orbit(const OutputSpec& o, const FigureData& data) {
  const FigureStyle& st = o.figure.style;
  Figure f = base_figure(st);
  if (data.sweep.empty()) data_error(o, "no sweep runs to draw");
  const PanelSpec& pp = o.figure.panels[0];
  Panel p;
  Series s;
  s.kind = SeriesKind::scatter;
  s.point_size = st.point_size.value_or(0.6);
  if (st.color) {
    s.color = *st.color;
    s.auto_color = false;
  }
  for (const SweepRun& run : data.sweep) {
    const std::vector<double> y = maybe_wrap(st, pp.y, column(o, run.run.strobe, pp.y, "strobe points"));
    s.y.insert(s.y.end(), y.begin(), y.end());
    s.x.insert(s.x.end(), y.size(), run.value);
  }
  p.series.push_back(std::move(s));
  p.x.label = o.figure.x_label;
  set_axis(p.y, pp.y, st, pp.y_min, pp.y_max);
  f.panels.push_back(std::move(p));
  if (!st.title) f.title = "Orbit diagram of " + column_label(pp.y);
  return f;
}

Needs workprecision_needs(const FigureSpec&) { return {}; }

Figure build_workprecision(const OutputSpec& o, const FigureData& data) {
  const FigureStyle& st = o.figure.style;
  Figure f = base_figure(st);
  if (data.methods.empty()) data_error(o, "no methods to draw");
  std::vector<std::string> modes;
  if (o.figure.work_axis != WorkAxis::evaluations) modes.push_back("seconds");
  if (o.figure.work_axis != WorkAxis::seconds) modes.push_back("evaluations");
  for (const std::string& mode : modes) {
    Panel p;
    p.x.scale = p.y.scale = Scale::log;
    p.x.label = mode == "seconds" ? "time" : "right-hand-side evaluations";
    p.x.unit = mode == "seconds" ? "s" : "";
    p.y.label = "error";
    p.legend.corner = Corner::upper_right;
    for (std::size_t k = 0; k < data.methods.size(); ++k) {
      const MethodResult& m = data.methods[k];
      const auto& xs = mode == "seconds" ? m.seconds : m.evaluations;
      if (xs.size() != m.error.size()) data_error(o, "method " + m.method + ": error and " + mode + " differ in length");
      std::vector<std::size_t> order(xs.size());
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return xs[a] < xs[b]; });
      Series line, dots;
      line.kind = SeriesKind::line;
      line.width = st.line_width;
      line.name = m.method;
      dots.kind = SeriesKind::scatter;
      dots.point_size = st.point_size.value_or(3.0);
      for (std::size_t i : order) {
        line.x.push_back(xs[i]);
        line.y.push_back(m.error[i]);
      }
      dots.x = line.x;
      dots.y = line.y;
      line.color = dots.color = cycle_color(k);
      line.auto_color = dots.auto_color = false;
      p.series.push_back(std::move(line));
      p.series.push_back(std::move(dots));
    }
    f.panels.push_back(std::move(p));
  }
  f.columns = static_cast<int>(f.panels.size());
  if (!st.title) f.title = "Work-precision";
  return f;
}

Needs scanmap_needs(const FigureSpec&) { return {}; }

// The cell edges of centres `c` (ascending): midway between neighbours, the ends as far out as
// their neighbour's midpoint (one centre: +-0.5).
std::vector<double> cell_edges(const std::vector<double>& c) {
  std::vector<double> e(c.size() + 1);
  if (c.size() == 1) return {c[0] - 0.5, c[0] + 0.5};
  for (std::size_t i = 1; i < c.size(); ++i) e[i] = 0.5 * (c[i - 1] + c[i]);
  e.front() = c.front() - (e[1] - c.front());
  e.back() = c.back() + (c.back() - e[c.size() - 1]);
  return e;
}

// The order that sorts `v` ascending; throws naming the output when a value repeats.
std::vector<std::size_t> ascending_order(const OutputSpec& o, const std::vector<double>& v, const std::string& key) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (v[order[k]] == v[order[k - 1]]) data_error(o, "the scan's " + key + " holds " + format_number(v[order[k]]) + " twice");
  return order;
}

Figure build_scanmap(const OutputSpec& o, const FigureData& data) {
  const FigureStyle& st = o.figure.style;
  const ScanData& scan = data.scan;
  const std::size_t nx = scan.x_values.size(), ny = scan.y_values.size();
  if (nx == 0 || ny == 0 || scan.values.size() != nx * ny || scan.chaotic.size() != nx * ny)
    data_error(o, "no scan cells to draw");
  const KeyLabel kx = key_label(scan.x_key), ky = key_label(scan.y_key);
  const std::vector<std::size_t> ox = ascending_order(o, scan.x_values, "x values");
  const std::vector<std::size_t> oy = ascending_order(o, scan.y_values, "y values");
  std::vector<double> cx, cy;
  for (std::size_t i : ox) cx.push_back(kx.scale * scan.x_values[i]);
  for (std::size_t i : oy) cy.push_back(ky.scale * scan.y_values[i]);

  // The colour range: the cells' values and the threshold, unless fixed; the threshold inside it.
  const double thr = scan.threshold;
  double lo = std::min(thr, *std::min_element(scan.values.begin(), scan.values.end()));
  double hi = std::max(thr, *std::max_element(scan.values.begin(), scan.values.end()));
  const double span = std::max({hi - lo, std::fabs(thr), 1e-12});
  if (hi == thr) hi = thr + 0.5 * span;   // no chaotic cell: still show where the family starts
  if (lo == thr) lo = thr - 0.5 * span;
  lo = o.figure.color_min.value_or(lo);
  hi = o.figure.color_max.value_or(hi);

  Panel p;
  HeatMap heat;
  heat.x_edges = cell_edges(cx);
  heat.y_edges = cell_edges(cy);
  heat.colors.reserve(nx * ny);
  for (std::size_t sy = 0; sy < ny; ++sy)
    for (std::size_t sx = 0; sx < nx; ++sx) {
      const std::size_t cell = oy[sy] * nx + ox[sx];
      heat.colors.push_back(scan_color(scan.values[cell], scan.chaotic[cell], lo, thr, hi));
    }
  p.x.label = o.figure.x_label;
  p.y.label = o.figure.y_label;
  p.x.min = heat.x_edges.front();
  p.x.max = heat.x_edges.back();
  p.y.min = heat.y_edges.front();
  p.y.max = heat.y_edges.back();
  p.heat = std::move(heat);

  ColorBar bar;
  const bool megno = scan.indicator == Indicator::megno;
  bar.label = megno ? "MEGNO \xE2\x9F\xA8Y\xE2\x9F\xA9" : "\\lambda_{max}";
  bar.unit = megno ? "" : "1/s";
  bar.lo = lo;
  bar.hi = hi;
  constexpr int bins = 256;
  for (int k = 0; k < bins; ++k) {
    const double v = lo + (k + 0.5) / bins * (hi - lo);
    bar.colors.push_back(scan_color(v, v > thr, lo, thr, hi));
  }
  bar.marks = {thr};
  p.colorbar = std::move(bar);

  // Markers: a black dot in a white ring, seen on either family.
  if (!o.figure.markers.empty()) {
    const double size = st.point_size.value_or(4.0);
    Series ring, dot;
    ring.kind = dot.kind = SeriesKind::scatter;
    ring.point_size = size;
    dot.point_size = 0.55 * size;
    ring.color = {1, 1, 1, 1};
    dot.color = st.color.value_or(Color{0, 0, 0, 1});
    ring.auto_color = dot.auto_color = false;
    for (const auto& [x, y] : o.figure.markers) {
      ring.x.push_back(kx.scale * x);
      ring.y.push_back(ky.scale * y);
    }
    dot.x = ring.x;
    dot.y = ring.y;
    p.series.push_back(std::move(ring));
    p.series.push_back(std::move(dot));
  }
  p.legend.show = false;
  Figure f = base_figure(st);
  f.panels.push_back(std::move(p));
  if (!st.title) {
    const std::string name = megno ? "MEGNO" : "Largest Lyapunov exponent";
    f.title = name + " over " + kx.symbol + " and " + ky.symbol + ", " + std::to_string(scan.periods) +
              " drive periods; chaotic above " + format_number(thr);
  }
  return f;
}

Needs basins_needs(const FigureSpec&) { return {}; }

// The basins: each cell of the plane coloured by the attractor its start reached (grey:
// unsettled), a legend entry per attractor, and the strobe points of the periodic ones marked.
Figure build_basins(const OutputSpec& o, const FigureData& data) {
  const FigureStyle& st = o.figure.style;
  const BasinData& b = data.basins;
  const std::size_t nx = b.x_values.size(), ny = b.y_values.size();
  if (nx == 0 || ny == 0 || b.labels.size() != nx * ny) data_error(o, "no basin cells to draw");
  const KeyLabel kx = key_label(b.x_key), ky = key_label(b.y_key);
  const std::vector<std::size_t> ox = ascending_order(o, b.x_values, "x values");
  const std::vector<std::size_t> oy = ascending_order(o, b.y_values, "y values");
  std::vector<double> cx, cy;
  for (std::size_t i : ox) cx.push_back(kx.scale * b.x_values[i]);
  for (std::size_t i : oy) cy.push_back(ky.scale * b.y_values[i]);
  auto color_of = [&](const BasinData::Entry& e) {
    // The cycle without its first colour, black, which would hide the markers.
    return e.unsettled ? Color{0.75f, 0.75f, 0.75f, 1} : cycle_color(1 + e.slot % 7);
  };
  Panel p;
  HeatMap heat;
  heat.x_edges = cell_edges(cx);
  heat.y_edges = cell_edges(cy);
  heat.colors.reserve(nx * ny);
  for (std::size_t sy = 0; sy < ny; ++sy)
    for (std::size_t sx = 0; sx < nx; ++sx) {
      const int label = b.labels[oy[sy] * nx + ox[sx]];
      if (label < 0 || static_cast<std::size_t>(label) >= b.entries.size()) data_error(o, "a cell names no attractor");
      heat.colors.push_back(color_of(b.entries[static_cast<std::size_t>(label)]));
    }
  p.x.label = kx.symbol;
  p.x.unit = kx.unit;
  p.y.label = ky.symbol;
  p.y.unit = ky.unit;
  p.x.min = heat.x_edges.front();
  p.x.max = heat.x_edges.back();
  p.y.min = heat.y_edges.front();
  p.y.max = heat.y_edges.back();
  p.heat = std::move(heat);
  for (const BasinData::Entry& e : b.entries) {
    Series key;
    key.kind = SeriesKind::scatter;
    key.name = e.text;
    key.auto_color = false;
    key.color = color_of(e);
    key.point_size = 5;
    p.series.push_back(std::move(key));
  }
  if (!b.orbit_x.empty()) {
    Series ring, dot;
    ring.kind = dot.kind = SeriesKind::scatter;
    ring.auto_color = dot.auto_color = false;
    ring.color = {1, 1, 1, 1};
    dot.color = {0, 0, 0, 1};
    ring.point_size = 4;
    dot.point_size = 2.2;
    for (std::size_t k = 0; k < b.orbit_x.size(); ++k) {
      ring.x.push_back(kx.scale * b.orbit_x[k]);
      ring.y.push_back(ky.scale * b.orbit_y[k]);
    }
    dot.x = ring.x;
    dot.y = ring.y;
    p.series.push_back(std::move(ring));
    p.series.push_back(std::move(dot));
  }
  p.legend.automatic = false;
  p.legend.corner = Corner::upper_right;
  Figure f = base_figure(st);
  if (!st.title) f.title = b.title;
  f.panels.push_back(std::move(p));
  return f;
}

// The units of the figure kinds, indexed by FigureKind.
struct KindUnit {
  FigureKind kind;
  Needs (*needs)(const FigureSpec&);
  Figure (*build)(const OutputSpec&, const FigureData&);
};
constexpr KindUnit kKinds[] = {
    {FigureKind::timeseries, panels_needs, build_panels},
    {FigureKind::phase, panels_needs, build_panels},
    {FigureKind::poincare, panels_needs, build_panels},
    {FigureKind::sheet, sheet_needs, build_sheet},
    {FigureKind::orbit, orbit_needs, build_orbit},
    {FigureKind::figure, panels_needs, build_panels},
    {FigureKind::workprecision, workprecision_needs, build_workprecision},
    {FigureKind::scanmap, scanmap_needs, build_scanmap},
    {FigureKind::basins, basins_needs, build_basins},
};
static_assert(std::size(kKinds) == figure_kind_names.size(), "one unit per figure kind");

const KindUnit& unit(FigureKind k) {
  const KindUnit& u = kKinds[static_cast<std::size_t>(k)];
  if (u.kind != k) throw std::logic_error("figure kinds table out of order");
  return u;
}

runs::Grid sample_grid(const SceneSpec& scene) { return sample_times(scene.simulation.t_end, scene.simulation.sample_dt); }

// Columns "t" and the state columns at the grid's stops of a record.
Columns grid_columns(const runs::Record& r, const runs::Grid& grid, std::size_t links) {
  const std::vector<std::string> names = state_columns(links);
  const std::vector<std::size_t> rows = r.rows(grid);
  std::vector<std::vector<double>> cols(names.size());
  for (std::size_t i : rows) {
    const auto x = r.state(i);
    for (std::size_t k = 0; k < names.size(); ++k) cols[k].push_back(x[k]);
  }
  Columns c;
  std::vector<double> t;
  for (std::size_t i : rows) t.push_back(r.stops[i]);
  c.add("t", std::move(t));
  for (std::size_t k = 0; k < names.size(); ++k) c.add(names[k], std::move(cols[k]));
  return c;
}

}  // namespace

const std::vector<double>* Columns::find(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return &values[i];
  return nullptr;
}

void Columns::add(std::string name, std::vector<double> column) {
  names.push_back(std::move(name));
  values.push_back(std::move(column));
}

Color scan_color(double value, bool chaotic, double lo, double threshold, double hi) {
  // Three stops per family, interpolated in sRGB: regular dark to light blue, chaotic light
  // orange to dark red (ColorBrewer Blues and OrRd), so the families meet light at the threshold.
  static constexpr unsigned blues[] = {0x08306B, 0x2171B5, 0x9ECAE1};
  static constexpr unsigned reds[] = {0xFDAE6B, 0xE6550D, 0x7F0000};
  const double t = chaotic ? (hi > threshold ? (value - threshold) / (hi - threshold) : 0.0)
                           : (threshold > lo ? (value - lo) / (threshold - lo) : 1.0);
  const double u = 2 * std::clamp(std::isfinite(t) ? t : 1.0, 0.0, 1.0);
  const unsigned* stops = chaotic ? reds : blues;
  const std::size_t k = u >= 1 ? 1 : 0;
  const Color a = color_from_rgb(stops[k]), b = color_from_rgb(stops[k + 1]);
  const float w = static_cast<float>(u - static_cast<double>(k));
  return {a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b), 1};
}

double wrap_angle(double a) {
  const double w = std::remainder(a, 2 * kPi);   // [-pi, pi]
  return w <= -kPi ? w + 2 * kPi : w;
}

Columns map_columns(const MapPoints& points, std::size_t links) {
  Columns c;
  const std::vector<std::string> names = state_columns(links);
  std::vector<std::vector<double>> cols(names.size() + 1);
  for (std::int64_t i = 0; i < points.count(); ++i) {
    const auto row = points.row(i);
    cols[0].push_back(row[1]);
    for (std::size_t k = 0; k < names.size() && 2 + k < row.size(); ++k) cols[k + 1].push_back(row[2 + k]);
  }
  c.add("t", std::move(cols[0]));
  for (std::size_t k = 0; k < names.size(); ++k) c.add(names[k], std::move(cols[k + 1]));
  return c;
}

void declare_figure(const SceneSpec& scene, const OutputSpec& output, runs::RunPlan& plan) {
  if (output.figure.kind == FigureKind::workprecision)
    throw std::invalid_argument(output.where + ": output \"" + output.name +
                                "\" (workprecision) is drawn by `cardan bench`, which measures the methods");
  const Needs n = unit(output.figure.kind).needs(output.figure);
  if (n.trajectory) plan.want_grid(plan.scene, sample_grid(scene));
  if (n.map) plan.scene.map = true;
  if (n.sweep_map) plan.sweep.map = true;
  if (n.sweep_trajectory) plan.want_grid(plan.sweep, sample_grid(scene));
}

FigureData figure_data(const SceneSpec& scene, const OutputSpec& output, const runs::Results& results) {
  const Needs n = unit(output.figure.kind).needs(output.figure);
  const std::size_t links = scene.model.links.size();
  FigureData d;
  if (n.trajectory) d.run.trajectory = grid_columns(results.scene_record(), sample_grid(scene), links);
  if (n.map) d.run.strobe = map_columns(results.scene_record().map, links);
  if (n.sweep_map || n.sweep_trajectory) {
    for (const runs::Record& r : results.sweep) {
      SweepRun s;
      s.value = r.value;
      if (n.sweep_map) s.run.strobe = map_columns(r.map, links);
      if (n.sweep_trajectory) s.run.trajectory = grid_columns(r, sample_grid(scene), links);
      d.sweep.push_back(std::move(s));
    }
  }
  return d;
}

Figure build_figure(const SceneSpec&, const OutputSpec& output, const FigureData& data) {
  return unit(output.figure.kind).build(output, data);
}

}  // namespace cardan::plot
