// `cardan attractors`: the attractors of a damped, driven scene on its stroboscopic map, over the
// plane of starts of its [scan] (basins/basins.hpp), with the fraction of the plane each attracts,
// and on request the uncertainty exponent of the basin boundaries (basins/uncertainty.hpp).
// A JSON file (the same bytes for any --threads and lane width: no timings in it) and a table on stdout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "basins/basins.hpp"
#if CARDAN_WITH_GL
#include "output/basin_data.hpp"
#include "output/figure_file.hpp"
#include "plot/figure_output.hpp"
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
  bool uncertainty = false;
  std::vector<double> epsilons;          // empty: basins::default_epsilons()
  std::int64_t uncertainty_starts = 400; // pairs per epsilon
  std::string json, plot;
};

#if CARDAN_WITH_GL
// The basins figure as `--plot` draws it: the figure kind of scenes, at this command's size.
plot::Figure basins_figure(const SceneSpec& spec, const basins::BasinResult& r) {
  OutputSpec o;
  o.name = "basins";
  o.kind = OutputKind::figure;
  o.figure.kind = FigureKind::basins;
  o.figure.style.width = 2000;
  o.figure.style.height = 1800;
  o.figure.style.font_size = 7;
  o.figure.style.label_size = 8;
  o.figure.style.title_size = 8;
  plot::FigureData data;
  data.basins = output::basin_data(spec, r);
  return plot::build_figure(spec, o, data);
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

// The uncertainty block: per epsilon the pairs and their counts, and the fitted exponent.
io::Json uncertainty_json(const basins::UncertaintyResult& u) {
  io::Json j;
  auto numbers = [](const std::vector<double>& v) {
    io::Json a = io::Json::array();
    for (double x : v) a.push_back(io::json_number(x));
    return a;
  };
  auto counts = [](const std::vector<std::size_t>& v) {
    io::Json a = io::Json::array();
    for (std::size_t x : v) a.push_back(x);
    return a;
  };
  auto maybe = [](const std::optional<double>& x) { return x ? io::json_number(*x) : io::Json(nullptr); };
  j["epsilons"] = numbers(u.epsilons);
  j["pairs"] = counts(u.pairs);
  j["uncertain"] = counts(u.uncertain);
  j["excluded"] = counts(u.excluded);
  j["fraction"] = numbers(u.fraction);
  j["fraction_error"] = numbers(u.fraction_error);
  j["fitted"] = u.fitted;
  j["alpha"] = maybe(u.alpha);
  j["alpha_error"] = maybe(u.alpha_error);
  j["dimension"] = maybe(u.dimension());
  if (!u.message.empty()) j["message"] = u.message;
  j["direction"] = std::string(basins::uncertainty_direction);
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
  if (r.uncertainty) doc["uncertainty"] = uncertainty_json(*r.uncertainty);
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

// The uncertainty measurement's table: f per epsilon, then alpha and D or why they are undefined.
void print_uncertainty(const basins::UncertaintyResult& u) {
  std::printf("  uncertainty: %zu pairs per epsilon (pairs with an unsettled start excluded)\n",
              u.pairs.empty() ? std::size_t{0} : u.pairs[0]);
  std::printf("     epsilon  uncertain  excluded  fraction\n");
  for (std::size_t i = 0; i < u.epsilons.size(); ++i)
    std::printf("    %8.3g  %9zu  %8zu  %.4g +- %.2g\n", u.epsilons[i], u.uncertain[i], u.excluded[i], u.fraction[i],
                u.fraction_error[i]);
  if (u.alpha && u.alpha_error)
    std::printf("  alpha = %.3f +- %.3f over %zu epsilons: boundary dimension D = %.3f\n", *u.alpha, *u.alpha_error,
                u.fitted, *u.dimension());
  else if (u.alpha)
    std::printf("  alpha = %.3f over %zu epsilons: boundary dimension D = %.3f\n", *u.alpha, u.fitted, *u.dimension());
  if (!u.message.empty()) std::printf("  %s\n", u.message.c_str());
}

void run_attractors(const AttractorsOptions& given) {
  AttractorsOptions o = given;
  if (o.uncertainty)
    o.settings.uncertainty = basins::UncertaintySettings{o.epsilons.empty() ? basins::default_epsilons() : o.epsilons,
                                                         o.uncertainty_starts};
  const SceneSpec spec = load(o.scene);
  try {
    basins::check_basin_scene(spec);
    basins::check_settings(o.settings.settle);
    if (o.settings.uncertainty) {
      basins::check_uncertainty(*o.settings.uncertainty);
      basins::check_uncertainty_scan(spec);
    }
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
  if (o.settings.uncertainty)
    provenance.set("attractors.uncertainty", std::to_string(o.settings.uncertainty->pairs) + " pairs per epsilon, seed " +
                                                 std::to_string(o.settings.seed));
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
  if (r.uncertainty) print_uncertainty(*r.uncertainty);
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
      "--uncertainty: N random starts x per epsilon and their twins x + epsilon e (e a random unit direction, each axis\n"
      "scaled to its range); f(epsilon), the fraction whose two reach different attractors, ~ epsilon^alpha, and the\n"
      "boundary's dimension is D = 2 - alpha (1: smooth). JSON: uncertainty {epsilons, pairs, uncertain, excluded,\n"
      "fraction, fraction_error, alpha, alpha_error, dimension, direction}.\n"
      "Examples:\n"
      "  cardan attractors scenes/basins.toml --threads 2\n"
      "  cardan attractors scenes/basins.toml --monte-carlo 400 --confirm 2000 --json out/basins/check.json\n"
      "  cardan attractors scenes/basins.toml --uncertainty --epsilons 0.1,0.03,0.01 --uncertainty-starts 200");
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
  cmd->add_option("--seed", o->settings.seed, "Seed of the random starts and of the uncertainty pairs (default 1)");
  cmd->add_option("--confirm", o->settings.confirm_periods, "Follow each attractor again for N periods from its point");
  CLI::Option* uncertainty =
      cmd->add_flag("--uncertainty", o->uncertainty, "Also the uncertainty exponent alpha of the basin boundaries (D = 2 - alpha)");
  cmd->add_option("--epsilons", o->epsilons, "--uncertainty: the distances, fractions of each axis's range in (0, 1) (default 1e-1 .. 1e-4, 6 values)")
      ->delimiter(',')
      ->needs(uncertainty);
  cmd->add_option("--uncertainty-starts", o->uncertainty_starts, "--uncertainty: pairs of starts per epsilon (default 400)")
      ->needs(uncertainty);
  cmd->add_option("--plot", o->plot, "Draw the basins (each cell coloured by its attractor): PATH.png, .pdf or .svg");
  cmd->callback([o] { run_attractors(*o); });
}

}  // namespace cardan::app
