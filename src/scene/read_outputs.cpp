// [camera], [[output]] (animations and their [[output.overlay]] panels, figures) and the
// [figure] defaults -> OutputSpec. Every key of every kind is read here, with its range; an
// unknown key or value stops the load with a did-you-mean.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "scene/readers.hpp"
#include "text/text.hpp"

namespace cardan {

namespace {

// Column choices of a scene with `links` links: "t" and the state columns.
struct Columns {
  std::vector<std::string> names;
  std::vector<std::string_view> views;
  std::vector<std::string> angle_names;
  std::vector<std::string_view> angle_views;
  explicit Columns(std::size_t links, bool with_t) {
    names = state_columns(links);
    if (with_t) names.insert(names.begin(), "t");
    for (const auto& n : names) views.push_back(n);
    for (const auto& n : names)
      if (is_angle_column(n)) angle_names.push_back(n);
    for (const auto& n : angle_names) angle_views.push_back(n);
  }
  Choices all() const { return Choices(std::span<const std::string_view>(views)); }
  Choices angles() const { return Choices(std::span<const std::string_view>(angle_views)); }
};

// Markup must parse (a title or label with an unknown \name stops here, not when drawn).
std::string read_markup(TableReader& r, std::string_view key, std::string fallback) {
  std::string text = r.string(key, std::move(fallback));
  try {
    text::parse_markup(text);
  } catch (const text::TextError& e) {
    r.fail(key, e.what());
  }
  return text;
}

void check_limits(TableReader& r, std::optional<double> lo, std::optional<double> hi, std::string_view hi_key,
                  std::string_view lo_key) {
  if (lo && hi && !(*lo < *hi))
    r.fail(hi_key, "must be above " + std::string(lo_key) + " (" + format_number(*hi) + " <= " + format_number(*lo) + ")");
}

// A key that names one choice or a list of them (video = "mp4", format = ["pdf", "png"]), each
// at most once, in the order given; nullopt when absent.
template <class E, std::size_t N>
std::optional<std::vector<E>> read_choice_list(TableReader& r, std::string_view key, const std::array<std::string_view, N>& names) {
  std::vector<std::string> given;
  switch (r.type(key)) {
    case ValueType::none: return std::nullopt;
    case ValueType::string: given.push_back(*r.optional_string(key, Choices(names))); break;
    case ValueType::array: given = *r.optional_strings(key, Choices(names)); break;
    default: r.fail(key, "expected a name or a list of names, got " + r.describe(key));
  }
  if (given.empty()) r.fail(key, "names nothing: give one of them or leave the key out");
  std::vector<E> out;
  for (const std::string& g : given) {
    const auto e = static_cast<E>(std::find(names.begin(), names.end(), g) - names.begin());
    if (std::find(out.begin(), out.end(), e) != out.end()) r.fail(key, "names \"" + g + "\" twice");
    out.push_back(e);
  }
  return out;
}

std::array<double, 3> vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// ---- animations ----

OverlaySpec read_overlay(TableReader& r, const SceneSpec& scene, const Columns& cols) {
  OverlaySpec p;
  const std::string L = std::to_string(scene.model.links.size());
  p.kind = r.choice("kind", OverlayKind::phase, overlay_kind_names);
  if (!r.has("kind")) r.fail("kind", "missing: one of `phase`, `poincare`, `timeseries`, `text`");
  p.corner = r.choice("corner", p.kind == OverlayKind::text ? Corner::lower_left : Corner::upper_right, corner_names);
  p.size_given = r.has("size");
  const auto size = r.numbers("size", {0.3, 0.3}, 2, Range::closed(0.02, 1.0));
  p.size = {size[0], size[1]};
  p.margin = r.number("margin", p.margin, Range::closed(0, 0.5));
  if (auto pos = r.optional_numbers("position", 2, Range::closed(0, 1))) p.position = std::array<double, 2>{(*pos)[0], (*pos)[1]};
  p.opacity = r.number("opacity", p.opacity, Range::closed(0, 1));
  p.font_size = r.number("font_size", p.font_size, Range::closed(2, 72));
  p.wrap = r.boolean("wrap", false);
  const bool plot = p.kind != OverlayKind::text;
  if (plot) p.title = read_markup(r, "title", "");
  if (p.kind == OverlayKind::phase || p.kind == OverlayKind::poincare) {
    p.x = r.string("x", "theta" + L, cols.all());
    p.y = r.string("y", "phi" + L, cols.all());
  }
  if (p.kind == OverlayKind::timeseries) {
    p.components = r.optional_strings("components", cols.all()).value_or(std::vector<std::string>{"phi" + L, "theta" + L});
    if (p.components.empty()) r.fail("components", "must name at least one column");
  }
  if (p.kind == OverlayKind::phase || p.kind == OverlayKind::timeseries)
    p.window = r.number("window", p.kind == OverlayKind::phase ? 0.0 : 20.0, Range::non_negative());
  if (plot) {
    p.x_min = r.optional_number("x_min");
    p.x_max = r.optional_number("x_max");
    p.y_min = r.optional_number("y_min");
    p.y_max = r.optional_number("y_max");
    check_limits(r, p.x_min, p.x_max, "x_max", "x_min");
    check_limits(r, p.y_min, p.y_max, "y_max", "y_min");
  }
  if (p.kind != OverlayKind::text) p.dt = r.optional_number("dt", Range::positive());
  if (p.kind == OverlayKind::poincare && scene.model.omega == 0)
    r.fail("kind", "a Poincare overlay needs a driven model (model.omega is 0)");
  r.finish();
  return p;
}

// video, frames and quality, checked against the writer's limits (video/video_writer.hpp), so a
// bad combination stops the load, not the render.
void read_video_keys(TableReader& r, AnimationSpec& a) {
  if (auto v = read_choice_list<VideoType>(r, "video", video_type_names)) a.videos = *v;
  const auto has = [&](VideoType t) { return std::find(a.videos.begin(), a.videos.end(), t) != a.videos.end(); };
  a.png_frames = r.boolean("frames", a.videos.empty());
  if (!a.png_frames && a.videos.empty())
    r.fail("frames", "is false and there is no video: the animation would write nothing (add video = \"mp4\")");
  if (auto q = r.optional_integer("quality", Range::closed(0, 63))) {
    if (a.videos.empty()) r.fail("quality", "is the CRF of a video: it needs video = \"mp4\" or \"webm\"");
    if (!has(VideoType::mp4) && !has(VideoType::webm))
      r.fail("quality", "a GIF has no quality setting (one palette of 255 colours); leave quality out");
    if (has(VideoType::mp4) && *q > 51)
      r.fail("quality", "is " + std::to_string(*q) + ": mp4 (H.264) takes a CRF of 0..51 (webm 0..63; lower is better)");
    a.quality = static_cast<int>(*q);
  }
  const std::string_view rate_key = r.has("fps") ? "fps" : "video";
  if (!a.videos.empty() && a.fps > 1000)
    r.fail(rate_key, "is " + format_number(a.fps) + " fps: a video file plays at most 1000 fps");
  if (has(VideoType::gif) && a.fps > 50)
    r.fail(rate_key, "is " + format_number(a.fps) +
                         " fps: a GIF plays at most 50 fps (its delays are in 1/100 s, and browsers show delays "
                         "under 2/100 s as 1/10 s)");
}

AnimationSpec read_animation(TableReader& r, const SceneSpec& scene) {
  AnimationSpec a;
  a.width = static_cast<int>(r.integer("width", a.width, Range::closed(1, 16384)));
  a.height = static_cast<int>(r.integer("height", a.height, Range::closed(1, 16384)));
  a.fps = r.number("fps", a.fps, Range::closed(1e-3, 1e4));
  a.t_start = r.number("t_start", 0.0, Range::non_negative());
  a.t_end = r.number("t_end", scene.simulation.t_end, Range::non_negative());
  if (a.t_end < a.t_start)
    r.fail(r.has("t_end") ? "t_end" : "t_start",
           "t_end (" + format_number(a.t_end) + ") is before t_start (" + format_number(a.t_start) + ")");
  a.samples = static_cast<int>(r.integer("samples", a.samples, Range::closed(1, 16)));
  a.compression = static_cast<int>(r.integer("compression", a.compression, Range::closed(0, 9)));
  a.trail = r.number("trail", a.trail, Range::non_negative());
  a.triads = r.boolean("triads", a.triads);
  a.cross = r.boolean("cross", a.cross);
  a.floor = r.boolean("floor", a.floor);
  a.shadows = r.boolean("shadows", a.shadows);
  a.labels = r.boolean("labels", a.labels);
  const double frames = std::floor((a.t_end - a.t_start) * a.fps + 1e-9) + 1;
  if (frames > 1e8) r.fail("fps", "asks for " + format_number(frames) + " frames (at most 1e8)");
  a.camera = scene.camera;
  if (auto c = r.table("camera")) a.camera = read_camera(*c);
  read_video_keys(r, a);
  const Columns cols(scene.model.links.size(), false);
  for (auto& o : r.tables("overlay")) a.overlays.push_back(read_overlay(o, scene, cols));
  if (r.type("overlay") != ValueType::none && r.type("overlay") != ValueType::array)
    r.fail("overlay", "must be an array of tables: [[output.overlay]] with kind = \"phase\", ...");
  return a;
}

// ---- figures ----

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

// Reads the style keys present in `r` over `s`.
void read_style(TableReader& r, FigureStyle& s, const Columns& cols, const SceneSpec& scene) {
  s.width = static_cast<int>(r.integer("width", s.width, Range::closed(64, 16384)));
  s.height = static_cast<int>(r.integer("height", s.height, Range::closed(64, 16384)));
  s.dpi = r.number("dpi", s.dpi, Range::closed(10, 2400));
  if (r.has("title")) {
    std::string t = fill_scene_fields(r.required_string("title"), scene);
    try {
      text::parse_markup(t);
    } catch (const text::TextError& e) {
      r.fail("title", e.what());
    }
    s.title = t;
  }
  s.font = r.choice("font", s.font, font_names);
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
  if (auto f = read_choice_list<FigureFormat>(r, "format", figure_format_names)) s.formats = *f;
  switch (r.type("wrap")) {
    case ValueType::none: break;
    case ValueType::boolean:
      s.wrap_all = r.boolean("wrap", false);
      s.wrap.clear();
      break;
    case ValueType::array:
      s.wrap_all = false;
      s.wrap = *r.optional_strings("wrap", cols.angles());
      break;
    default: r.fail("wrap", "expected true, false or a list of angle columns, got " + r.describe("wrap"));
  }
}

std::string last_link_column(const char* stem, std::size_t links) { return stem + std::to_string(links); }

// A panel of kind timeseries/phase/poincare from `r`; defaults show link `link_for_defaults`.
PanelSpec read_panel(TableReader& r, PanelKind kind, const Columns& cols, std::size_t links, std::size_t link_for_defaults) {
  PanelSpec p;
  p.kind = kind;
  const std::size_t l = std::min(links, link_for_defaults);
  if (kind == PanelKind::timeseries) {
    if (auto c = r.optional_strings("components", cols.all())) {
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
    check_limits(r, p.x_min, p.x_max, "t_max", "t_min");
  } else {
    p.x = r.string("x", last_link_column("theta", l), cols.all());
    p.y = r.string("y", last_link_column("phi", l), cols.all());
    p.x_min = r.optional_number("x_min");
    p.x_max = r.optional_number("x_max");
    if (kind == PanelKind::phase) p.marker = r.boolean("marker", false);
    check_limits(r, p.x_min, p.x_max, "x_max", "x_min");
  }
  p.y_min = r.optional_number("y_min");
  p.y_max = r.optional_number("y_max");
  check_limits(r, p.y_min, p.y_max, "y_max", "y_min");
  return p;
}

// The label's fields filled with stand-ins, so that its markup can be checked at load time.
std::string label_with_stand_ins(std::string label) {
  for (const auto& [field, value] : {std::pair{"{}", "0"}, {"{value}", "0"}, {"{verdict}", "regular"}, {"{indicator}", "2"}})
    for (std::size_t at; (at = label.find(field)) != std::string::npos;) label.replace(at, std::string_view(field).size(), value);
  return label;
}

// A sheet's label: {} or {value} (the sweep value) must be in it; {verdict} and {indicator} ask
// for each panel's chaos indicator, with the indicator* keys or else the [scan]'s settings.
void read_sheet_label(TableReader& r, FigureSpec& f, const SceneSpec& scene) {
  const auto has = [&](std::string_view field) { return f.label.find(field) != std::string::npos; };
  if (!has("{}") && !has("{value}")) r.fail("label", "must contain {} or {value} where the sweep value goes");
  try {
    text::parse_markup(label_with_stand_ins(f.label));
  } catch (const text::TextError& e) {
    r.fail("label", e.what());
  }
  static constexpr std::array<std::string_view, 4> keys{"indicator", "indicator_periods", "indicator_transient",
                                                        "indicator_threshold"};
  if (!has("{verdict}") && !has("{indicator}")) {
    for (std::string_view k : keys)
      if (r.has(k)) r.fail(k, "sets the indicator of {verdict} and {indicator}, and the label names neither");
    return;
  }
  if (scene.model.omega == 0) r.fail("label", "names {verdict} or {indicator}: the indicator counts drive periods, and model.omega is 0");
  if (!scene.scan && !r.has("indicator"))
    r.fail("label", "names {verdict} or {indicator}: say which indicator, indicator = \"megno\" or \"lyapunov\" "
                    "(or add a [scan] table, whose settings it then takes)");
  IndicatorSettings is = scene.scan ? scene.scan->settings() : IndicatorSettings{};
  const Indicator chosen = r.choice("indicator", is.indicator, indicator_names);
  if (chosen != is.indicator) is.threshold.reset();   // the [scan]'s threshold is of its own indicator
  is.indicator = chosen;
  is.periods = r.integer("indicator_periods", is.periods, Range::closed(1, 1e9));
  is.transient = r.integer("indicator_transient", is.transient, Range::non_negative());
  if (is.transient >= is.periods)
    r.fail(r.has("indicator_transient") ? "indicator_transient" : "indicator_periods",
           "the transient (" + std::to_string(is.transient) + " periods) must be below the periods (" +
               std::to_string(is.periods) + ")");
  if (auto t = r.optional_number("indicator_threshold", Range::positive())) is.threshold = *t;
  f.panel_indicator = is;
}

// A scanmap: the scene's [scan] drawn (computed, or read `from` a scan CSV), with markers.
void read_scanmap(TableReader& r, FigureSpec& f, const SceneSpec& scene) {
  if (!scene.scan) r.fail("kind", "a scanmap output needs a [scan] table (its axes, indicator and threshold)");
  const ScanSpec& scan = *scene.scan;
  if (r.has("from")) {
    f.from = r.required_string("from");
    if (f.from.empty()) r.fail("from", "names no file: give the scan CSV (`cardan scan` writes one), or leave the key out to compute the scan");
  }
  const auto [x_lo, x_hi] = std::minmax_element(scan.x.values.begin(), scan.x.values.end());
  const auto [y_lo, y_hi] = std::minmax_element(scan.y.values.begin(), scan.y.values.end());
  if (auto rows = r.optional_number_rows("markers", 2)) {
    for (std::size_t i = 0; i < rows->size(); ++i) {
      const double x = (*rows)[i][0], y = (*rows)[i][1];
      if (x < *x_lo || x > *x_hi || y < *y_lo || y > *y_hi)
        r.fail("markers", "marker " + std::to_string(i) + " (" + format_number(x) + ", " + format_number(y) +
                              ") is outside the scan (x " + format_number(*x_lo) + " .. " + format_number(*x_hi) + ", y " +
                              format_number(*y_lo) + " .. " + format_number(*y_hi) +
                              "); markers are in the units of the [scan] values (rad for angles)");
      f.markers.push_back({x, y});
    }
  }
  f.color_min = r.optional_number("color_min");
  f.color_max = r.optional_number("color_max");
  check_limits(r, f.color_min, f.color_max, "color_max", "color_min");
  auto axis_text = [](const KeyLabel& k) { return k.unit.empty() ? k.symbol : k.symbol + " [" + k.unit + "]"; };
  f.x_label = read_markup(r, "x_label", axis_text(key_label(scan.x.key)));
  f.y_label = read_markup(r, "y_label", axis_text(key_label(scan.y.key)));
}

// A basins figure: the [scan] plane of starts (both keys initial.*), the settling keys of `cardan
// attractors`, and optionally a movie over a third key with the video keys of an animation.
void read_basins(TableReader& r, FigureSpec& f, const SceneSpec& scene) {
  if (!scene.scan) r.fail("kind", "a basins output needs a [scan] table: its x and y are the plane of starts");
  for (const ScanAxis* axis : {&scene.scan->x, &scene.scan->y})
    if (!axis->key.starts_with("initial."))
      r.fail("kind", "a basins output needs a plane of starts: scan." + std::string(axis == &scene.scan->x ? "x" : "y") +
                         ".key is " + axis->key + ", not initial.phi[i], theta[i], dphi[i] or dtheta[i]");
  if (scene.model.omega == 0) r.fail("kind", "a basins output needs a driven model: its strobe map's period is 2 pi / |model.omega|");
  BasinFigureSpec& b = f.basins;
  if (r.has("from")) {
    f.from = r.required_string("from");
    if (f.from.empty()) r.fail("from", "names no file: give `cardan attractors`'s JSON (a movie: the folder of its frames'), or leave the key out to compute the basins");
  }
  b.transient = r.optional_integer("transient", Range::non_negative());
  b.periods = r.optional_integer("periods", Range::closed(1, 1e9));
  if (b.transient && b.periods && *b.periods <= *b.transient)
    r.fail("periods", "must be above the transient (" + std::to_string(*b.transient) + " periods)");
  b.window = r.optional_integer("window", Range::closed(4, 1e7));
  b.indicator_periods = r.optional_integer("indicator_periods", Range::closed(1, 1e9));
  b.max_period = r.optional_integer("max_period", Range::closed(1, 64));
  b.cycles = r.optional_integer("cycles", Range::closed(1, 100));
  b.tol = r.optional_number("tol", Range::positive());
  b.match_tol = r.optional_number("match_tol", Range::positive());
  auto m = r.table("movie");
  if (!m) {
    for (const char* key : {"fps", "video", "frames", "quality"})
      if (r.has(key)) r.fail(key, "is a key of a basins movie: add movie = {key = \"model.omega\", from = ..., to = ..., count = ...}");
    return;
  }
  ScanAxis axis;
  axis.key = m->required_string("key");
  try {
    check_parameter_key(scene, axis.key);
  } catch (const std::invalid_argument& e) {
    m->fail("key", e.what());
  }
  if (axis.key == scene.scan->x.key || axis.key == scene.scan->y.key)
    m->fail("key", "is an axis of the [scan] plane already: the movie steps a third key");
  axis.values = read_values(*m);
  if (axis.values.size() > 100000) m->fail("values", "more than 100000 frames");
  m->finish();
  b.movie = std::move(axis);
  AnimationSpec a;
  a.fps = r.number("fps", b.fps, Range::closed(1e-3, 1e4));
  read_video_keys(r, a);
  b.fps = a.fps;
  b.videos = a.videos;
  b.png_frames = a.png_frames;
  b.quality = a.quality;
}

FigureSpec read_figure(TableReader& r, FigureKind kind, const SceneSpec& scene, const FigureStyle& defaults) {
  const std::size_t links = scene.model.links.size();
  const Columns cols(links, true);
  FigureSpec f;
  f.kind = kind;
  f.style = defaults;
  read_style(r, f.style, cols, scene);
  switch (kind) {
    case FigureKind::timeseries:
    case FigureKind::phase:
    case FigureKind::poincare: {
      const PanelKind pk = kind == FigureKind::timeseries ? PanelKind::timeseries
                         : kind == FigureKind::phase      ? PanelKind::phase
                                                          : PanelKind::poincare;
      f.panels.push_back(read_panel(r, pk, cols, links, links));
      if (kind == FigureKind::poincare && !scene.poincare)
        r.fail("kind", "a poincare output needs a [poincare] table (strobe or section)");
      break;
    }
    case FigureKind::sheet: {
      const PanelKind what = r.choice("plot", PanelKind::poincare, panel_kind_names);
      if (what == PanelKind::timeseries) r.fail("plot", "a sheet draws \"poincare\" maps or \"phase\" plots");
      f.panels.push_back(read_panel(r, what, cols, links, links));
      f.columns = static_cast<int>(r.integer("columns", 0, Range::closed(0, 64)));
      f.share = r.choice("share", f.share, share_names);
      if (!scene.sweep) r.fail("kind", "a sheet output needs a [sweep] table (one panel per value)");
      if (what == PanelKind::poincare && !scene.poincare) r.fail("plot", "plot = \"poincare\" needs a [poincare] table");
      f.label = r.string("label", sweep_symbol(scene.sweep->key).symbol + " = {}");
      read_sheet_label(r, f, scene);
      break;
    }
    case FigureKind::orbit: {
      PanelSpec p;
      p.kind = PanelKind::poincare;
      p.y = r.string("y", last_link_column("phi", links), cols.all());
      p.y_min = r.optional_number("y_min");
      p.y_max = r.optional_number("y_max");
      check_limits(r, p.y_min, p.y_max, "y_max", "y_min");
      f.panels.push_back(p);
      if (!scene.sweep) r.fail("kind", "an orbit output needs a [sweep] table (its values go on x)");
      if (!scene.poincare) r.fail("kind", "an orbit output needs a [poincare] table (its points go on y)");
      const SweepSymbol sym = sweep_symbol(scene.sweep->key);
      f.x_label = read_markup(r, "x_label", sym.unit.empty() ? sym.symbol : sym.symbol + " [" + sym.unit + "]");
      break;
    }
    case FigureKind::figure: {
      auto tables = r.tables("panel");
      if (r.type("panel") != ValueType::none && r.type("panel") != ValueType::array)
        r.fail("panel", "must be an array of tables: [[output.panel]] with kind = \"timeseries\", ...");
      if (tables.empty()) {
        // The paper's Fig. 2: time history, phase plot and Poincare map of link 1.
        PanelSpec ts;
        ts.kind = PanelKind::timeseries;
        ts.components = {"phi1", "theta1"};
        f.panels.push_back(ts);
        PanelSpec ph;
        ph.kind = PanelKind::phase;
        ph.x = "theta1";
        ph.y = "phi1";
        f.panels.push_back(ph);
        if (scene.poincare) {
          PanelSpec pc = ph;
          pc.kind = PanelKind::poincare;
          f.panels.push_back(pc);
        }
      }
      for (auto& pr : tables) {
        if (!pr.has("kind")) pr.fail("kind", "missing: one of `timeseries`, `phase`, `poincare`");
        const PanelKind pk = pr.choice("kind", PanelKind::timeseries, panel_kind_names);
        if (pk == PanelKind::poincare && !scene.poincare) pr.fail("kind", "a poincare panel needs a [poincare] table");
        PanelSpec p = read_panel(pr, pk, cols, links, 1);
        p.title = read_markup(pr, "title", "");
        pr.finish();
        f.panels.push_back(p);
      }
      f.columns = static_cast<int>(r.integer("columns", 0, Range::closed(0, 64)));
      break;
    }
    case FigureKind::workprecision:
      f.work_axis = r.choice("x", f.work_axis, work_axis_names);
      break;
    case FigureKind::scanmap:
      read_scanmap(r, f, scene);
      break;
    case FigureKind::basins:
      read_basins(r, f, scene);
      break;
  }
  return f;
}

// The output kinds a scene may name: "animation" and the figure kinds.
std::vector<std::string_view> output_kind_names() {
  std::vector<std::string_view> v{"animation"};
  v.insert(v.end(), figure_kind_names.begin(), figure_kind_names.end());
  return v;
}

}  // namespace

SweepSymbol sweep_symbol(const std::string& key) {
  const std::size_t dot = key.find_last_of('.');
  std::string last = key.substr(dot == std::string::npos ? 0 : dot + 1);
  if (const std::size_t bracket = last.find('['); bracket != std::string::npos) last.resize(bracket);
  if (last == "stiffness") return {"k", "N m/rad"};
  if (last == "damping") return {"c", "N m s/rad"};
  if (last == "omega") return {"\\omega", "rad/s"};
  if (last == "mass") return {"m", "kg"};
  if (last == "length") return {"L", "m"};
  if (last == "com") return {"e", "m"};
  if (last == "gravity") return {"g", "m/s^2"};
  if (last == "psi0") return {"\\psi_0", "rad"};
  if (last == "phi" || last == "theta") return {"\\" + last + "_0", "rad"};
  if (last == "dphi" || last == "dtheta") return {"d\\" + last.substr(1) + "_0/dt", "rad/s"};
  std::string esc;
  for (char c : last) {
    if (c == '_' || c == '^' || c == '\\' || c == '{' || c == '}') esc.push_back('\\');
    esc.push_back(c);
  }
  return {esc, ""};
}

KeyLabel key_label(const std::string& key) {
  constexpr double deg = 180.0 / std::numbers::pi;
  // "name[i]" -> ("name", "i"); no brackets -> ("name", "").
  auto split = [](std::string_view seg) -> std::pair<std::string, std::string> {
    const std::size_t b = seg.find('[');
    if (b == std::string_view::npos || seg.back() != ']') return {std::string(seg), ""};
    return {std::string(seg.substr(0, b)), std::string(seg.substr(b + 1, seg.size() - b - 2))};
  };
  // The 1-based number of a 0-based index ("" for [*]).
  auto number = [](const std::string& index) { return index == "*" || index.empty() ? std::string() : std::to_string(std::stoi(index) + 1); };
  auto sub = [](std::string symbol, const std::string& n) { return n.empty() ? symbol : symbol + "_{" + n + "}"; };
  std::vector<std::string_view> segs;
  for (std::size_t start = 0; start <= key.size();) {
    const std::size_t dot = std::min(key.find('.', start), key.size());
    segs.emplace_back(key.data() + start, dot - start);
    start = dot + 1;
  }
  if (segs.size() == 2 && segs[0] == "model") {
    if (segs[1] == "gravity") return {"g", "m/s^2"};
    if (segs[1] == "omega") return {"\\omega", "rad/s"};
    if (segs[1] == "psi0") return {"\\psi_0", "deg", deg};
  }
  if (segs.size() == 3 && segs[0] == "model" && split(segs[1]).first == "link") {
    const std::string link = number(split(segs[1]).second);
    const auto [field, index] = split(segs[2]);
    if (field == "inertia" && !index.empty()) {
      const std::string symbol = "I_{" + number(index) + "}";
      return {link.empty() ? symbol : symbol + " of link " + link, "kg m^2"};
    }
    static const std::vector<std::array<std::string_view, 3>> fields{
        {"stiffness", "k", "N m/rad"}, {"damping", "c", "N m s/rad"}, {"mass", "m", "kg"},
        {"length", "L", "m"},          {"com", "e", "m"},             {"radius", "r", "m"}};
    for (const auto& [name, symbol, unit] : fields)
      if (field == name) return {sub(std::string(symbol), link), std::string(unit)};
  }
  if (segs.size() == 2 && segs[0] == "initial") {
    const auto [field, index] = split(segs[1]);
    const std::string n = number(index);
    if (field == "phi" || field == "theta") return {sub("\\" + field, n) + "(0)", "deg", deg};
    if (field == "dphi" || field == "dtheta") return {"d" + sub("\\" + field.substr(1), n) + "/dt(0)", "rad/s"};
  }
  std::string esc;
  for (char c : key) {
    if (c == '_' || c == '^' || c == '\\' || c == '{' || c == '}') esc.push_back('\\');
    esc.push_back(c);
  }
  return {esc, ""};
}

CameraSpec read_camera(TableReader& table) {
  CameraSpec c;
  if (auto p = table.optional_numbers("position", 3)) c.position = vec3(*p);
  auto target = table.optional_numbers("target", 3);
  if (target) c.target = vec3(*target);
  c.framing = table.choice("framing", c.position ? Framing::fixed : Framing::run, framing_names);
  if (c.framing == Framing::fixed && !c.position) table.fail("framing", "\"fixed\" needs camera.position");
  if (c.framing != Framing::fixed && target)
    table.fail("target", "is used only with framing = \"fixed\" (\"" + std::string(name_of(c.framing, framing_names)) +
                             "\" aims at the fitted centre)");
  c.azimuth_deg = table.number("azimuth_deg", c.azimuth_deg);
  c.elevation_deg = table.number("elevation_deg", c.elevation_deg, Range::closed(-89, 89));
  if (c.position && (table.has("azimuth_deg") || table.has("elevation_deg")))
    table.fail("position", "give either position or azimuth_deg/elevation_deg, not both");
  c.up = vec3(table.numbers("up", {0, 0, 1}, 3));
  if (norm(c.up) < 1e-12) table.fail("up", "must not be the zero vector");
  c.fov_deg = table.number("fov_deg", c.fov_deg, Range::open(0, 170));
  c.margin = table.number("margin", c.margin, Range::at_least(1));
  if (c.position) {
    const std::array<double, 3> d{(*c.position)[0] - c.target[0], (*c.position)[1] - c.target[1],
                                  (*c.position)[2] - c.target[2]};
    if (norm(d) < 1e-12) table.fail("position", "must differ from camera.target");
    const double n = norm(d), u = norm(c.up);
    const std::array<double, 3> x{d[1] * c.up[2] - d[2] * c.up[1], d[2] * c.up[0] - d[0] * c.up[2],
                                  d[0] * c.up[1] - d[1] * c.up[0]};
    if (norm(x) / (n * u) < 1e-6) table.fail("up", "is parallel to the viewing direction");
  }
  table.finish();
  return c;
}

std::vector<OutputSpec> read_outputs(TableReader& root, const SceneSpec& scene) {
  FigureStyle defaults;
  if (auto fr = root.table("figure")) {
    read_style(*fr, defaults, Columns(scene.model.links.size(), true), scene);
    fr->finish();
  }
  static const std::vector<std::string_view> kinds = output_kind_names();
  std::vector<OutputSpec> outs;
  if (root.type("output") != ValueType::none && root.type("output") != ValueType::array)
    root.fail("output", "must be an array of tables: [[output]] with name and kind");
  for (auto& r : root.tables("output")) {
    OutputSpec o;
    o.name = r.required_string("name");
    if (!is_portable_name(o.name, false))
      r.fail("name", "\"" + o.name + "\" is not a valid output name (letters, digits, _ and - only)");
    for (const auto& other : outs)
      if (other.name == o.name) r.fail("name", "duplicate output name \"" + o.name + "\"");
    o.kind_name = r.required_string("kind", Choices(std::span<const std::string_view>(kinds)));
    o.key = r.prefix();
    o.where = r.where_text();
    if (o.kind_name == "animation") {
      o.kind = OutputKind::animation;
      o.animation = read_animation(r, scene);
    } else {
      o.kind = OutputKind::figure;
      const auto k = std::find(figure_kind_names.begin(), figure_kind_names.end(), o.kind_name) - figure_kind_names.begin();
      o.figure = read_figure(r, static_cast<FigureKind>(k), scene, defaults);
    }
    r.finish();
    outs.push_back(std::move(o));
  }
  return outs;
}

}  // namespace cardan
