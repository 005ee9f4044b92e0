// [[output]] figure kinds -> Figure. Reading is separate from data: parse_output() validates the
// table (and the [figure] defaults) into a plan; build_figure() fills the plan with arrays.
// Angles are wrapped only for drawing: a = remainder(a, 2 pi), moved from -pi to pi so the
// range is (-pi, pi]; a line breaks where a wrapped coordinate jumps by more than pi.
#include "plot/figure_output.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>

#include "image/png.hpp"
#include "plot/gl_plot.hpp"
#include "scene/scene.hpp"
#include "scene/table_reader.hpp"

namespace cardan::plot {

namespace {

const double kPi = std::acos(-1.0);

struct Style {
  int width = 1800, height = 1200;
  double dpi = 300;
  std::optional<std::string> title;
  FontFace font = FontFace::sans;
  double font_size = 8, label_size = 9, title_size = 10;
  double line_width = 0.8;
  std::optional<double> point_size;
  std::optional<Color> color;
  bool grid = false;
  bool wrap_all = false;
  std::set<std::string> wrap;   // columns wrapped when plotted
};

struct PanelPlan {
  std::string kind;                       // timeseries, phase, poincare
  std::vector<std::string> components;    // timeseries
  std::string x, y;                       // phase, poincare
  std::optional<double> x_min, x_max, y_min, y_max;
  std::string title;
  bool legend = true;
  bool marker = false;
};

struct Plan {
  std::string name, kind;
  Style style;
  std::vector<PanelPlan> panels;          // timeseries/phase/poincare: one; figure: several; sheet: the template
  int columns = 0;                        // sheet, figure: grid columns (0: automatic)
  Share share = Share::all;               // sheet
  std::string label;                      // sheet: corner label with {} for the value
  std::string x_label;                    // orbit
  std::string x_mode = "both";            // workprecision
};

constexpr std::array<std::string_view, 3> kFonts{"sans", "serif", "mono"};
constexpr std::array<std::string_view, 3> kPanelKinds{"timeseries", "phase", "poincare"};
constexpr std::array<std::string_view, 2> kSheetPlots{"poincare", "phase"};
constexpr std::array<std::string_view, 4> kShares{"all", "none", "row", "column"};
constexpr std::array<std::string_view, 3> kWorkModes{"both", "seconds", "evaluations"};

bool is_angle(std::string_view c) { return c.starts_with("phi") || c.starts_with("theta") || c.starts_with("psi"); }

// Column names a scene's outputs may plot.
struct ColumnChoices {
  std::vector<std::string> names;
  std::vector<std::string_view> views;
  explicit ColumnChoices(std::size_t links) {
    names = state_columns(links);
    names.insert(names.begin(), "t");
    for (const auto& n : names) views.push_back(n);
  }
  Choices choices() const {
    Choices c;
    c.names = views;
    return c;
  }
  std::vector<std::string> angles() const {
    std::vector<std::string> out;
    for (const auto& n : names)
      if (is_angle(n)) out.push_back(n);
    return out;
  }
};

// A title's scene fields: {periods}, {transient}, {last} (periods - 1, the last map point) from
// [poincare], {omega} from [model], so that a title follows --set overrides instead of going stale.
std::string fill_scene_fields(std::string text, const SceneSpec& scene) {
  auto put = [&](std::string_view field, const std::string& value) {
    for (std::size_t at; (at = text.find(field)) != std::string::npos;) text.replace(at, field.size(), value);
  };
  if (scene.poincare) {
    put("{periods}", std::to_string(scene.poincare->periods));
    put("{transient}", std::to_string(scene.poincare->transient));
    put("{last}", std::to_string(scene.poincare->periods - 1));
  }
  put("{omega}", format_number(scene.model.omega));
  return text;
}

// Reads the style keys present in `r` over `s`; a title gets the scene's fields.
void read_style(TableReader& r, Style& s, const ColumnChoices& cols, const SceneSpec& scene) {
  s.width = static_cast<int>(r.integer("width", s.width, Range::closed(64, 16384)));
  s.height = static_cast<int>(r.integer("height", s.height, Range::closed(64, 16384)));
  s.dpi = r.number("dpi", s.dpi, Range::closed(10, 2400));
  if (auto t = r.optional_string("title")) {
    *t = fill_scene_fields(*t, scene);
    try {
      parse_markup(*t);
    } catch (const TextError& e) {
      r.fail("title", e.what());
    }
    s.title = *t;
  }
  if (auto f = r.optional_string("font", kFonts)) s.font = *f == "serif" ? FontFace::serif : *f == "mono" ? FontFace::mono : FontFace::sans;
  s.font_size = r.number("font_size", s.font_size, Range::closed(2, 72));
  s.label_size = r.number("label_size", s.label_size, Range::closed(2, 72));
  s.title_size = r.number("title_size", s.title_size, Range::closed(2, 96));
  s.line_width = r.number("line_width", s.line_width, Range::closed(0.05, 20));
  if (auto p = r.optional_number("point_size", Range::closed(0.05, 30))) s.point_size = *p;
  if (auto c = r.optional_string("color")) {
    try {
      s.color = parse_color(*c);
    } catch (const std::invalid_argument& e) {
      r.fail("color", e.what());
    }
  }
  s.grid = r.boolean("grid", s.grid);
  if (const toml::node* w = r.node("wrap")) {
    if (w->is_boolean()) {
      s.wrap_all = w->as_boolean()->get();
      s.wrap.clear();
    } else {
      std::vector<std::string_view> angle_views;
      auto angles = cols.angles();
      for (const auto& a : angles) angle_views.push_back(a);
      Choices c;
      c.names = angle_views;
      auto list = r.optional_strings("wrap", c);
      s.wrap_all = false;
      s.wrap = std::set<std::string>(list->begin(), list->end());
    }
  }
}

std::string last_link_column(const char* stem, std::size_t links) { return stem + std::to_string(links); }

// Reads a panel of kind timeseries/phase/poincare from `r`.
PanelPlan read_panel(TableReader& r, const std::string& kind, const ColumnChoices& cols, std::size_t links,
                     std::size_t link_for_defaults) {
  PanelPlan p;
  p.kind = kind;
  std::size_t l = std::min(links, link_for_defaults);
  if (kind == "timeseries") {
    if (auto c = r.optional_strings("components", cols.choices())) {
      if (c->empty()) r.fail("components", "must name at least one column");
      p.components = *c;
    } else {
      for (std::size_t i = 1; i <= links; ++i) {
        p.components.push_back("phi" + std::to_string(i));
        p.components.push_back("theta" + std::to_string(i));
      }
    }
    p.x_min = r.optional_number("t_min");
    p.x_max = r.optional_number("t_max");
    p.legend = r.boolean("legend", true);
  } else {
    p.x = r.string("x", last_link_column("theta", l), cols.choices());
    p.y = r.string("y", last_link_column("phi", l), cols.choices());
    p.x_min = r.optional_number("x_min");
    p.x_max = r.optional_number("x_max");
    if (kind == "phase") p.marker = r.boolean("marker", false);
  }
  p.y_min = r.optional_number("y_min");
  p.y_max = r.optional_number("y_max");
  if (p.x_min && p.x_max && !(*p.x_min < *p.x_max)) r.fail(kind == "timeseries" ? "t_max" : "x_max", "must be above the minimum");
  if (p.y_min && p.y_max && !(*p.y_min < *p.y_max)) r.fail("y_max", "must be above y_min");
  return p;
}

// The symbol and unit of a swept key, from its last segment: stiffness -> k [N m/rad].
std::pair<std::string, std::string> sweep_symbol(const std::string& key) {
  std::string last = key.substr(key.find_last_of('.') == std::string::npos ? 0 : key.find_last_of('.') + 1);
  if (last == "stiffness") return {"k", "N m/rad"};
  if (last == "damping") return {"c", "N m s/rad"};
  if (last == "omega") return {"\\omega", "rad/s"};
  if (last == "mass") return {"m", "kg"};
  if (last == "length") return {"L", "m"};
  if (last == "com") return {"e", "m"};
  if (last == "gravity") return {"g", "m/s^2"};
  if (last == "psi0") return {"\\psi_0", "rad"};
  std::string esc;
  for (char c : last) {
    if (c == '_' || c == '^' || c == '\\' || c == '{' || c == '}') esc.push_back('\\');
    esc.push_back(c);
  }
  return {esc, ""};
}

// The index of `output` in the scene (for the key prefix output[i]).
std::size_t output_index(const SceneSpec& scene, const OutputSpec& output) {
  for (std::size_t i = 0; i < scene.outputs.size(); ++i)
    if (&scene.outputs[i] == &output || scene.outputs[i].name == output.name) return i;
  return 0;
}

Plan parse_output(const SceneSpec& scene, const OutputSpec& output) {
  const std::string file = scene.file.string();
  const std::size_t links = std::max<std::size_t>(1, scene.model.links.size());
  ColumnChoices cols(links);
  Plan plan;
  plan.name = output.name;
  plan.kind = output.kind;
  if (const toml::table* defaults = scene.source["figure"].as_table()) {
    TableReader fr(*defaults, "figure", file);
    read_style(fr, plan.style, cols, scene);
    fr.finish();
  }
  TableReader r(output.table, "output[" + std::to_string(output_index(scene, output)) + "]", file);
  r.allow({"name"});
  std::string kind = r.required_string("kind", figure_kinds);
  read_style(r, plan.style, cols, scene);
  if (kind == "timeseries" || kind == "phase" || kind == "poincare") {
    plan.panels.push_back(read_panel(r, kind, cols, links, links));
    if (kind == "poincare" && !scene.poincare)
      r.fail("kind", "a poincare output needs a [poincare] table (strobe or section)");
  } else if (kind == "sheet") {
    std::string what = r.string("plot", "poincare", kSheetPlots);
    plan.panels.push_back(read_panel(r, what, cols, links, links));
    plan.columns = static_cast<int>(r.integer("columns", 0, Range::closed(0, 64)));
    std::string share = r.string("share", "all", kShares);
    plan.share = share == "all" ? Share::all : share == "none" ? Share::none : share == "row" ? Share::row : Share::column;
    if (!scene.sweep) r.fail("kind", "a sheet output needs a [sweep] table (one panel per value)");
    if (what == "poincare" && !scene.poincare) r.fail("plot", "plot = \"poincare\" needs a [poincare] table");
    std::string def = sweep_symbol(scene.sweep->key).first + " = {}";
    plan.label = r.string("label", def);
    if (plan.label.find("{}") == std::string::npos) r.fail("label", "must contain {} where the sweep value goes");
  } else if (kind == "orbit") {
    PanelPlan p;
    p.kind = "orbit";
    p.y = r.string("y", last_link_column("phi", links), cols.choices());
    p.y_min = r.optional_number("y_min");
    p.y_max = r.optional_number("y_max");
    plan.panels.push_back(p);
    if (!scene.sweep) r.fail("kind", "an orbit output needs a [sweep] table (its values go on x)");
    if (!scene.poincare) r.fail("kind", "an orbit output needs a [poincare] table (its points go on y)");
    auto [sym, unit] = sweep_symbol(scene.sweep->key);
    plan.x_label = r.string("x_label", unit.empty() ? sym : sym + " [" + unit + "]");
  } else if (kind == "figure") {
    auto tables = r.tables("panel");
    if (tables.empty()) {
      // The paper's Fig. 2: time history, phase plot and Poincare map of link 1.
      PanelPlan ts;
      ts.kind = "timeseries";
      ts.components = {"phi1", "theta1"};
      plan.panels.push_back(ts);
      PanelPlan ph;
      ph.kind = "phase";
      ph.x = "theta1";
      ph.y = "phi1";
      plan.panels.push_back(ph);
      if (scene.poincare) {
        PanelPlan pc = ph;
        pc.kind = "poincare";
        plan.panels.push_back(pc);
      }
    }
    for (auto& pr : tables) {
      std::string pk = pr.required_string("kind", kPanelKinds);
      if (pk == "poincare" && !scene.poincare) pr.fail("kind", "a poincare panel needs a [poincare] table");
      PanelPlan p = read_panel(pr, pk, cols, links, 1);
      p.title = pr.string("title", "");
      pr.finish();
      plan.panels.push_back(p);
    }
    plan.columns = static_cast<int>(r.integer("columns", 0, Range::closed(0, 64)));
  } else if (kind == "workprecision") {
    plan.x_mode = r.string("x", "both", kWorkModes);
  }
  r.finish();
  return plan;
}

[[noreturn]] void data_error(const Plan& plan, const std::string& what) {
  throw std::invalid_argument("output \"" + plan.name + "\" (" + plan.kind + "): " + what);
}

const std::vector<double>& column(const Plan& plan, const Columns& c, const std::string& name, const char* which) {
  const std::vector<double>* v = c.find(name);
  if (!v) data_error(plan, std::string("the ") + which + " has no column \"" + name + "\"");
  return *v;
}

bool wrapped(const Style& s, const std::string& col) { return is_angle(col) && (s.wrap_all || s.wrap.count(col)); }

std::vector<double> maybe_wrap(const Style& s, const std::string& col, const std::vector<double>& v) {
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

void set_axis(Axis& a, const std::string& col, const Style& s, std::optional<double> lo, std::optional<double> hi) {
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
Panel make_panel(const Plan& plan, const PanelPlan& pp, const RunData& run, double default_point) {
  const Style& st = plan.style;
  Panel p;
  p.title = pp.title;
  if (pp.kind == "timeseries") {
    const auto& t = column(plan, run.trajectory, "t", "trajectory");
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
      s.y = maybe_wrap(st, c, column(plan, run.trajectory, c, "trajectory"));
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
      bool angles = std::all_of(pp.components.begin(), pp.components.end(), [](const std::string& c) { return is_angle(c); });
      p.y.label = angles ? "angle" : "";
    }
    if (units.size() == 1) p.y.unit = *units.begin();
    p.y.min = pp.y_min;
    p.y.max = pp.y_max;
    p.legend.show = pp.legend;
    return p;
  }
  const bool strobe = pp.kind == "poincare";
  const Columns& src = strobe ? run.strobe : run.trajectory;
  const char* which = strobe ? "strobe points" : "trajectory";
  Series s;
  s.kind = strobe ? SeriesKind::scatter : SeriesKind::line;
  s.width = st.line_width;
  s.point_size = st.point_size.value_or(default_point);
  s.x = maybe_wrap(st, pp.x, column(plan, src, pp.x, which));
  s.y = maybe_wrap(st, pp.y, column(plan, src, pp.y, which));
  if (!strobe) break_jumps(s, wrapped(st, pp.x), wrapped(st, pp.y));
  if (st.color) {
    s.color = *st.color;
    s.auto_color = false;
  }
  set_axis(p.x, pp.x, st, pp.x_min, pp.x_max);
  set_axis(p.y, pp.y, st, pp.y_min, pp.y_max);
  bool marker = pp.marker && !s.x.empty();
  double mx = marker ? s.x.back() : 0, my = marker ? s.y.back() : 0;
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

Figure base_figure(const Style& st) {
  Figure f;
  f.width = st.width;
  f.height = st.height;
  f.dpi = st.dpi;
  f.font = st.font;
  f.font_size = st.font_size;
  f.label_size = st.label_size;
  f.title_size = st.title_size;
  f.figure_title_size = st.title_size + 1;
  f.grid = st.grid;
  if (st.title) f.title = *st.title;
  return f;
}

std::string format_value(double v) { return format_number(v); }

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

bool is_figure_kind(std::string_view kind) {
  return std::find(figure_kinds.begin(), figure_kinds.end(), kind) != figure_kinds.end();
}

double wrap_angle(double a) {
  double w = std::remainder(a, 2 * kPi);   // [-pi, pi]
  return w <= -kPi ? w + 2 * kPi : w;
}

FigureNeeds figure_needs(const SceneSpec& scene, const OutputSpec& output) {
  Plan plan = parse_output(scene, output);
  FigureNeeds n;
  auto panel_needs = [&](const PanelPlan& p) {
    if (p.kind == "poincare") n.strobe = true;
    else n.trajectory = true;
  };
  if (plan.kind == "sheet") {
    n.sweep = true;
    n.sweep_strobe = plan.panels[0].kind == "poincare";
    n.sweep_trajectory = !n.sweep_strobe;
  } else if (plan.kind == "orbit") {
    n.sweep = true;
    n.sweep_strobe = true;
  } else if (plan.kind == "workprecision") {
    n.methods = true;
  } else {
    for (const auto& p : plan.panels) panel_needs(p);
  }
  return n;
}

Figure build_figure(const SceneSpec& scene, const OutputSpec& output, const FigureData& data) {
  Plan plan = parse_output(scene, output);
  const Style& st = plan.style;
  Figure f = base_figure(st);
  if (plan.kind == "timeseries" || plan.kind == "phase" || plan.kind == "poincare") {
    f.panels.push_back(make_panel(plan, plan.panels[0], data.run, 1.0));
  } else if (plan.kind == "figure") {
    for (const auto& pp : plan.panels) f.panels.push_back(make_panel(plan, pp, data.run, 1.0));
    f.columns = plan.columns > 0 ? plan.columns : static_cast<int>(f.panels.size());
    f.rows = (static_cast<int>(f.panels.size()) + f.columns - 1) / f.columns;
  } else if (plan.kind == "sheet") {
    if (data.sweep.empty()) data_error(plan, "no sweep runs to draw");
    const PanelPlan& pp = plan.panels[0];
    for (const SweepRun& run : data.sweep) {
      Panel p = make_panel(plan, pp, run.run, 0.6);
      std::string label = plan.label;
      label.replace(label.find("{}"), 2, format_value(run.value));
      p.corner_label = label;
      f.panels.push_back(std::move(p));
    }
    if (plan.columns > 0) {
      f.columns = plan.columns;
      f.rows = (static_cast<int>(f.panels.size()) + f.columns - 1) / f.columns;
    } else {
      grid_for(static_cast<int>(f.panels.size()), static_cast<double>(st.width) / st.height, f.rows, f.columns);
    }
    f.share_x = f.share_y = plan.share;
    if (!st.title) {
      std::string what = pp.kind == "poincare" ? "Poincar\xC3\xA9 maps " : "Phase plots ";
      f.title = what + column_label(pp.y) + "(" + column_label(pp.x) + ")";
    }
  } else if (plan.kind == "orbit") {
    if (data.sweep.empty()) data_error(plan, "no sweep runs to draw");
    const PanelPlan& pp = plan.panels[0];
    Panel p;
    Series s;
    s.kind = SeriesKind::scatter;
    s.point_size = st.point_size.value_or(0.6);
    if (st.color) {
      s.color = *st.color;
      s.auto_color = false;
    }
    for (const SweepRun& run : data.sweep) {
      std::vector<double> y = maybe_wrap(st, pp.y, column(plan, run.run.strobe, pp.y, "strobe points"));
      s.y.insert(s.y.end(), y.begin(), y.end());
      s.x.insert(s.x.end(), y.size(), run.value);
    }
    p.series.push_back(std::move(s));
    p.x.label = plan.x_label;
    set_axis(p.y, pp.y, st, pp.y_min, pp.y_max);
    f.panels.push_back(std::move(p));
    if (!st.title) f.title = "Orbit diagram of " + column_label(pp.y);
  } else if (plan.kind == "workprecision") {
    if (data.methods.empty()) data_error(plan, "no methods to draw");
    std::vector<std::string> modes =
        plan.x_mode == "both" ? std::vector<std::string>{"seconds", "evaluations"} : std::vector<std::string>{plan.x_mode};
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
        if (xs.size() != m.error.size()) data_error(plan, "method " + m.method + ": error and " + mode + " differ in length");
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
  }
  return f;
}

void render_figure_output(const SceneSpec& scene, const OutputSpec& output, const FigureData& data,
                          const std::filesystem::path& png, gl::Context* context) {
  Figure f = build_figure(scene, output, data);
  image::Rgba8 im = render_figure(f, context);
  image::PngOptions o;
  o.dpi = f.dpi;
  image::write_png(png, im, o);
}

void render_figure_output(const SceneSpec& scene, const OutputSpec& output, const FigureData& data,
                          const std::filesystem::path& png, GlPlotter& plotter) {
  Figure f = build_figure(scene, output, data);
  FontCache fonts;
  FigureLayout layout = layout_figure(f, fonts);
  image::Rgba8 im = plotter.draw(layout.draw);
  image::PngOptions o;
  o.dpi = f.dpi;
  image::write_png(png, im, o);
}

}  // namespace cardan::plot
