// `cardan attractors`: the attractors of a damped, driven scene on its stroboscopic map, over the
// plane of starts of its [scan] (basins/basins.hpp), with the fraction of the plane each attracts.
// A JSON file (the same bytes for any --threads and lane width: no timings in it) and a table on stdout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/commands.hpp"
#include "basins/basins.hpp"
#if CARDAN_WITH_GL
#include "output/figure_file.hpp"
#include "plot/figure.hpp"
#include "scene/scene.hpp"
#endif
#include "io/atomic_file.hpp"
#include "io/format.hpp"
#include "io/json.hpp"
#include "scene/canonical.hpp"

namespace cardan::app {

namespace {

struct AttractorsOptions {
  SceneArgs scene;
  basins::BasinSettings settings;
  std::string json, plot;
};

#if CARDAN_WITH_GL
// How the legend names a kind.
std::string kind_text(basins::AttractorKind k) {
  switch (k) {
    case basins::AttractorKind::fixed_point: return "rest";
    case basins::AttractorKind::periodic: return "periodic";
    case basins::AttractorKind::quasi_periodic: return "quasi-periodic";
    case basins::AttractorKind::chaotic: return "chaotic";
    case basins::AttractorKind::unsettled: return "unsettled";
  }
  return "";
}

// Cell edges midway between ascending centres, the outer ones half a step out.
std::vector<double> edges_of(const std::vector<double>& c) {
  std::vector<double> e;
  if (c.size() == 1) return {c[0] - 0.5, c[0] + 0.5};
  e.push_back(c[0] - 0.5 * (c[1] - c[0]));
  for (std::size_t i = 0; i + 1 < c.size(); ++i) e.push_back(0.5 * (c[i] + c[i + 1]));
  e.push_back(c.back() + 0.5 * (c.back() - c[c.size() - 2]));
  return e;
}

// The state column a start key sets (initial.phi[i] -> phi_{i+1}, ...), or -1.
int column_of_key(const std::string& key, std::size_t links) {
  for (const char* name : {"phi", "theta", "dphi", "dtheta"}) {
    const std::string prefix = std::string("initial.") + name + "[";
    if (!key.starts_with(prefix) || key.size() <= prefix.size() + 1 || key.back() != ']') continue;
    const std::string index = key.substr(prefix.size(), key.size() - prefix.size() - 1);
    if (index == "*") return -1;
    return state_column_index(name + std::to_string(std::stoi(index) + 1), links);
  }
  return -1;
}

// The basins: each cell of the plane coloured by the attractor its start reached (grey: unsettled),
// a legend entry per attractor with its fraction, and the strobe points of the periodic ones
// marked where the axes are the same state coordinates (a start at rest on the plane).
plot::Figure basins_figure(const SceneSpec& spec, const basins::BasinResult& r) {
  const ScanSpec& scan = *spec.scan;
  const KeyLabel kx = key_label(scan.x.key), ky = key_label(scan.y.key);
  std::vector<std::size_t> ox(r.nx), oy(r.ny);
  for (std::size_t i = 0; i < r.nx; ++i) ox[i] = i;
  for (std::size_t i = 0; i < r.ny; ++i) oy[i] = i;
  std::sort(ox.begin(), ox.end(), [&](auto a, auto b) { return scan.x.values[a] < scan.x.values[b]; });
  std::sort(oy.begin(), oy.end(), [&](auto a, auto b) { return scan.y.values[a] < scan.y.values[b]; });
  std::vector<double> cx, cy;
  for (std::size_t i : ox) cx.push_back(kx.scale * scan.x.values[i]);
  for (std::size_t i : oy) cy.push_back(ky.scale * scan.y.values[i]);
  auto color_of = [&](int id) {
    const basins::Attractor& a = r.attractors[static_cast<std::size_t>(id)];
    // The cycle without its first colour, black, which would hide the markers.
    return a.kind == basins::AttractorKind::unsettled ? Color{0.75f, 0.75f, 0.75f, 1}
                                                      : plot::cycle_color(1 + static_cast<std::size_t>(id) % 7);
  };
  plot::Panel p;
  plot::HeatMap heat;
  heat.x_edges = edges_of(cx);
  heat.y_edges = edges_of(cy);
  for (std::size_t sy = 0; sy < r.ny; ++sy)
    for (std::size_t sx = 0; sx < r.nx; ++sx) heat.colors.push_back(color_of(r.cells[oy[sy] * r.nx + ox[sx]].label));
  p.x.label = kx.symbol;
  p.x.unit = kx.unit;
  p.y.label = ky.symbol;
  p.y.unit = ky.unit;
  p.x.min = heat.x_edges.front();
  p.x.max = heat.x_edges.back();
  p.y.min = heat.y_edges.front();
  p.y.max = heat.y_edges.back();
  p.heat = std::move(heat);
  const std::size_t links = spec.model.links.size();
  const int jx = column_of_key(scan.x.key, links), jy = column_of_key(scan.y.key, links);
  for (const basins::Attractor& a : r.attractors) {
    const auto [S, err] = basins::fraction_of(r.cell_counts[static_cast<std::size_t>(a.id)], r.cells.size());
    char text[160];
    std::snprintf(text, sizeof text, "%d %s%s: %.1f%% \xC2\xB1 %.1f%%", a.id, kind_text(a.kind).c_str(),
                  a.period > 1 ? (", m = " + std::to_string(a.period)).c_str() : "", 100 * S, 100 * err);
    plot::Series key;
    key.kind = plot::SeriesKind::scatter;
    key.name = text;
    key.auto_color = false;
    key.color = color_of(a.id);
    key.point_size = 5;
    p.series.push_back(std::move(key));
  }
  if (jx >= 0 && jy >= 0) {
    plot::Series ring, dot;
    ring.kind = dot.kind = plot::SeriesKind::scatter;
    ring.auto_color = dot.auto_color = false;
    ring.color = {1, 1, 1, 1};
    dot.color = {0, 0, 0, 1};
    ring.point_size = 4;
    dot.point_size = 2.2;
    for (const basins::Attractor& a : r.attractors) {
      if (a.period == 0) continue;
      for (std::size_t k = 0; k < a.orbit_points(); ++k) {
        ring.x.push_back(kx.scale * a.orbit_point(k)[static_cast<std::size_t>(jx)]);
        ring.y.push_back(ky.scale * a.orbit_point(k)[static_cast<std::size_t>(jy)]);
      }
    }
    dot.x = ring.x;
    dot.y = ring.y;
    p.series.push_back(std::move(ring));
    p.series.push_back(std::move(dot));
  }
  p.legend.automatic = false;
  p.legend.corner = Corner::upper_right;
  plot::Figure f;
  f.width = 2000;
  f.height = 1800;
  f.dpi = 300;
  f.font_size = 7;
  f.label_size = 8;
  f.title_size = 8;
  f.figure_title_size = 9;
  // "at rest" only when no rate is set, by the scene or by a scan axis.
  const auto zero = [](const std::vector<double>& v) { return std::all_of(v.begin(), v.end(), [](double x) { return x == 0; }); };
  const auto rate = [](const std::string& key) { return key.rfind("initial.d", 0) == 0; };
  const bool at_rest = zero(spec.initial.dphi) && zero(spec.initial.dtheta) && !rate(spec.scan->x.key) && !rate(spec.scan->y.key);
  f.title = "Basins: " + std::to_string(r.cells.size()) + " starts" + (at_rest ? " at rest" : "") + ", \\omega = " +
            format_number(spec.model.omega) + " rad/s";
  f.panels.push_back(std::move(p));
  return f;
}

#endif

io::Json point_json(const std::vector<std::string>& names, std::span<const double> x) {
  io::Json p = io::Json::object();
  for (std::size_t j = 0; j < names.size(); ++j) p[names[j]] = io::json_number(x[j]);
  return p;
}

io::Json fraction_json(std::size_t count, std::size_t total) {
  const auto [S, err] = basins::fraction_of(count, total);
  io::Json j;
  j["fraction"] = io::json_number(S);
  j["fraction_error"] = io::json_number(err);
  return j;
}

// The document: the attractors, the grid's labels, the settings and the provenance.
io::Json attractors_json(const SceneSpec& spec, const basins::BasinSettings& st, const basins::BasinResult& r,
                         const io::Provenance& provenance) {
  const std::vector<std::string> names = state_columns(spec.model.links.size());
  io::Json list = io::Json::array();
  for (const basins::Attractor& a : r.attractors) {
    const std::size_t id = static_cast<std::size_t>(a.id);
    io::Json j;
    j["id"] = a.id;
    j["kind"] = std::string(name_of(a.kind, basins::attractor_kind_names));
    j["period"] = a.period > 0 ? io::Json(a.period) : io::Json(nullptr);
    j["point"] = point_json(names, a.point);
    const io::Json f = fraction_json(r.cell_counts[id], r.cells.size());
    j["fraction"] = f["fraction"];
    j["fraction_error"] = f["fraction_error"];
    j["cells"] = r.cell_counts[id];
    j["exponent"] = a.kind == basins::AttractorKind::unsettled ? io::Json(nullptr) : io::json_number(a.exponent);
    if (a.orbit) {
      j["stable"] = a.stable;
      j["largest_multiplier"] = io::json_number(a.orbit->largest_multiplier);
      j["residual"] = io::json_number(a.orbit->residual);
      if (a.period == 1) j["motion_in_period"] = io::json_number(a.motion);
      if (a.period > 1) {
        io::Json orbit = io::Json::array();
        for (std::size_t k = 0; k < a.orbit_points(); ++k) orbit.push_back(point_json(names, a.orbit_point(k)));
        j["orbit"] = std::move(orbit);
      }
    } else if (a.kind != basins::AttractorKind::unsettled) {
      j["megno"] = io::json_number(a.megno);
      j["sample_radius"] = io::json_number(a.radius);
    }
    j["first_cell"] = a.first;
    if (!r.samples.empty()) {
      io::Json mc = fraction_json(r.sample_counts[id], r.samples.size());
      mc["samples"] = r.sample_counts[id];
      j["monte_carlo"] = std::move(mc);
    }
    if (!r.confirmations.empty() && a.kind != basins::AttractorKind::unsettled) {
      const basins::Confirmation& c = r.confirmations[id];
      io::Json cj;
      cj["periods"] = c.periods;
      if (a.period > 0) cj["distance"] = io::json_number(c.distance);
      else cj["fraction"] = io::json_number(c.fraction);
      cj["confirmed"] = c.confirmed;
      j["confirmation"] = std::move(cj);
    }
    list.push_back(std::move(j));
  }
  io::Json doc;
  doc["attractors"] = std::move(list);
  doc["cells"] = r.cells.size();
  if (!r.samples.empty()) doc["monte_carlo_samples"] = r.samples.size();
  io::Json grid;
  auto axis = [](const ScanAxis& a) {
    io::Json j;
    j["key"] = a.key;
    io::Json v = io::Json::array();
    for (double x : a.values) v.push_back(io::json_number(x));
    j["values"] = std::move(v);
    return j;
  };
  grid["x"] = axis(spec.scan->x);
  grid["y"] = axis(spec.scan->y);
  io::Json labels = io::Json::array(), periods = io::Json::array();
  for (const basins::Start& s : r.cells) labels.push_back(s.label), periods.push_back(s.periods);
  grid["labels"] = std::move(labels);
  grid["periods"] = std::move(periods);
  doc["grid"] = std::move(grid);
  io::Json settings;
  settings["transient"] = st.settle.transient;
  settings["periods"] = st.settle.periods;
  settings["max_period"] = st.settle.max_period;
  settings["cycles"] = st.settle.cycles;
  settings["tol"] = io::json_number(st.settle.tol);
  settings["window"] = st.settle.window;
  settings["indicator_periods"] = st.settle.indicator_periods;
  settings["megno_threshold"] = io::json_number(st.settle.megno_threshold);
  settings["match_tol"] = io::json_number(st.match_tol);
  doc["settings"] = std::move(settings);
  doc["provenance"] = io::to_json(provenance);
  return doc;
}

void run_attractors(const AttractorsOptions& o) {
  const SceneSpec spec = load(o.scene);
  try {
    basins::check_basin_scene(spec);
    basins::check_settings(o.settings.settle);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const std::filesystem::path json_path =
      o.json.empty() ? std::filesystem::path("out") / spec.name / "attractors.json" : std::filesystem::path(o.json);
  check_plot_path(o.plot);
  io::AtomicFile json(json_path);   // first: a folder that cannot be written stops the run before it starts

  const bool show = show_progress(o.scene.quiet);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  basins::BasinOptions bo;
  bo.threads = o.scene.threads;
  bo.progress = [&](std::size_t done, std::size_t total) {
    if (show) std::fprintf(stderr, "\rcardan: attractors: %zu/%zu starts, %.0f s   ", done, total, elapsed());
  };
  basins::BasinResult r;
  try {
    r = basins::find_attractors(spec, o.settings, bo);
  } catch (...) {
    if (show) std::fputc('\n', stderr);
    throw;
  }
  if (show) std::fputc('\n', stderr);

  const basins::SettleSettings& st = o.settings.settle;
  io::Provenance provenance = scene_provenance(spec);
  provenance.set("command", "attractors");
  provenance.set("attractors.settings", "transient " + std::to_string(st.transient) + ", periods " + std::to_string(st.periods) +
                                            ", max_period " + std::to_string(st.max_period) + ", cycles " +
                                            std::to_string(st.cycles) + ", tol " + format_number(st.tol) + ", window " +
                                            std::to_string(st.window) + ", indicator_periods " +
                                            std::to_string(st.indicator_periods) + ", match_tol " +
                                            format_number(o.settings.match_tol));
  if (o.settings.monte_carlo > 0)
    provenance.set("attractors.monte_carlo", std::to_string(o.settings.monte_carlo) + " samples, seed " + std::to_string(o.settings.seed));
  if (o.settings.confirm_periods > 0) provenance.set("attractors.confirm", std::to_string(o.settings.confirm_periods) + " periods");
  json.stream() << io::json_text(attractors_json(spec, o.settings, r, provenance));
  json.commit();
#if CARDAN_WITH_GL
  if (!o.plot.empty()) output::write_figure_file(o.plot, basins_figure(spec, r), provenance, spec.name + "/basins");
#endif
  if (o.scene.quiet) return;

  const std::vector<std::string> names = state_columns(spec.model.links.size());
  std::printf("%s: %zu attractor(s) over %zu starts (%s x %s)%s\n", spec.name.c_str(), r.attractors.size(), r.cells.size(),
              spec.scan->x.key.c_str(), spec.scan->y.key.c_str(),
              r.samples.empty() ? "" : (", and " + std::to_string(r.samples.size()) + " random starts").c_str());
  for (const basins::Attractor& a : r.attractors) {
    const std::size_t id = static_cast<std::size_t>(a.id);
    const auto [S, err] = basins::fraction_of(r.cell_counts[id], r.cells.size());
    std::printf("  %d  %-14s", a.id, std::string(name_of(a.kind, basins::attractor_kind_names)).c_str());
    if (a.period > 0) std::printf(" m = %-3d", a.period);
    else std::printf("        ");
    std::printf(" fraction %.4f +- %.4f", S, err);
    if (!r.samples.empty()) {
      const auto [Sm, em] = basins::fraction_of(r.sample_counts[id], r.samples.size());
      std::printf(" (random %.4f +- %.4f)", Sm, em);
    }
    if (a.kind != basins::AttractorKind::unsettled) std::printf("  exponent %.3g 1/s", a.exponent);
    if (!a.stable) std::printf("  UNSTABLE (max |mu| = %.4g)", a.orbit->largest_multiplier);
    if (!r.confirmations.empty() && a.kind != basins::AttractorKind::unsettled)
      std::printf("  %s", r.confirmations[id].confirmed ? "confirmed" : "NOT confirmed");
    std::printf("\n     ");
    for (std::size_t j = 0; j < names.size(); ++j) std::printf(" %s %.6g", names[j].c_str(), a.point[j]);
    std::printf("\n");
  }
  std::fprintf(stderr, "cardan: %s: %lld rhs evaluations, %.1f s -> %s\n", spec.name.c_str(),
               static_cast<long long>(r.evaluations), elapsed(), json_path.string().c_str());
}

}  // namespace

void add_attractors_command(CLI::App& app) {
  auto o = std::make_shared<AttractorsOptions>();
  basins::SettleSettings& st = o->settings.settle;
  CLI::App* cmd = app.add_subcommand("attractors", "Attractors on the strobe map over the [scan] plane of starts, with their basins' fractions");
  cmd->footer(
      "Each start of the [scan] plane (both keys initial.*) is followed on the strobe map t_n = (phase + n) 2 pi/|omega|\n"
      "until, after the transient, |x_n - x_{n-m}| < tol holds for cycles * m points in a row for the smallest\n"
      "m <= max-period (angles of springless joints mod 2 pi, rates / |omega|); a start that does not settle within\n"
      "--periods is chaotic (MEGNO > 4), unsettled (still converging) or quasi_periodic. Starts on the same attractor\n"
      "are matched (docs/basins.md). JSON: attractors [{id, kind, period, point, fraction, fraction_error, ...}],\n"
      "cells, grid (labels per cell, y major), settings, provenance. The bytes are the same for any --threads\n"
      "and lane width (CARDAN_LANES=1, 2 or 4; default 4 with AVX2, else 2).\n"
      "Examples:\n"
      "  cardan attractors scenes/basins.toml --threads 2\n"
      "  cardan attractors scenes/basins.toml --monte-carlo 400 --confirm 2000 --json out/basins/check.json");
  add_scene_args(cmd, o->scene);
  add_threads(cmd, o->scene.threads, "Worker threads, each several starts at once in vector lanes (default: all cores)");
  cmd->add_option("--json", o->json, "JSON output (default out/<scene>/attractors.json)");
  cmd->add_option("--transient", st.transient, "Periods before any recurrence is looked for (default 100)");
  cmd->add_option("--periods", st.periods, "Periods a start is followed at most (default 3000)");
  cmd->add_option("--max-period", st.max_period, "Largest period m looked for, in drive periods (default 8)");
  cmd->add_option("--cycles", st.cycles, "Turns of the orbit the recurrence must hold for (default 3)");
  cmd->add_option("--tol", st.tol, "Recurrence tolerance, rad (rates: rad per radian of drive) (default 1e-6)");
  cmd->add_option("--window", st.window, "Last points judged when a start does not settle (default 200)");
  cmd->add_option("--indicator-periods", st.indicator_periods, "MEGNO's periods for a start that does not settle (default 200)");
  cmd->add_option("--match-tol", o->settings.match_tol, "Periodic orbits closer than this are one (default 1e-3)");
  cmd->add_option("--monte-carlo", o->settings.monte_carlo, "Also N random starts, uniform over the scan's rectangle");
  cmd->add_option("--seed", o->settings.seed, "Seed of the random starts (default 1)");
  cmd->add_option("--confirm", o->settings.confirm_periods, "Follow each attractor again for N periods from its point");
  cmd->add_option("--plot", o->plot, "Draw the basins (each cell coloured by its attractor): PATH.png, .pdf or .svg");
  cmd->callback([o] { run_attractors(*o); });
}

}  // namespace cardan::app
