// `cardan attractors`: the attractors of a damped, driven scene on its stroboscopic map, over the
// plane of starts of its [scan] (basins/basins.hpp), with the fraction of the plane each attracts,
// and on request the uncertainty exponent of the basin boundaries (basins/uncertainty.hpp).
// A JSON file (the same bytes for any --threads and lane width: no timings in it) and a table on stdout.
// --shard I/N settles part of the plane into a shard file and --merge identifies the shards' cells
// together, the same bytes as one run (basins/shard_file.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "basins/basins.hpp"
#include "basins/shard_file.hpp"
#if CARDAN_WITH_GL
#include "output/basin_data.hpp"
#include "output/figure_file.hpp"
#include "plot/figure_output.hpp"
#endif
#include "io/atomic_file.hpp"
#include "io/format.hpp"
#include "io/json.hpp"
#include "io/provenance.hpp"
#include "runs/runs.hpp"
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
  std::string shard;                 // --shard I/N: settle only those cells, write a shard
  std::vector<std::string> merge;    // --merge PART...: identify the shards' cells together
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

// --shard I/N: the shard's cells settled (nothing identified) into a shard file.
void run_shard(const AttractorsOptions& o, const SceneSpec& spec, const basins::BasinOptions& bo, bool show) {
  runs::Shard shard;
  try {
    shard = runs::parse_shard(o.shard);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const ScanSpec& scan = *spec.scan;
  const std::size_t total = scan.cells();
  const std::vector<std::size_t> cells = runs::shard_values(total, shard);
  if (cells.empty())
    throw UsageError("--shard " + shard.text() + ": the plane has only " + std::to_string(total) + " cells, so this shard would hold none");
  const std::filesystem::path path =
      o.json.empty() ? std::filesystem::path("out") / spec.name /
                           ("attractors.shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".json")
                     : std::filesystem::path(o.json);
  io::AtomicFile file(path);
  std::vector<std::array<double, 2>> starts;
  for (std::size_t c : cells) starts.push_back({scan.x.values[c % scan.x.values.size()], scan.y.values[c / scan.x.values.size()]});
  const basins::StrobeMap map(spec);
  const basins::StateMetric metric(map.model());
  std::vector<basins::Settled> settled;
  try {
    settled = basins::settle_starts(spec, map, metric, starts, o.settings.settle, bo);
  } catch (...) {
    if (show) std::fputc('\n', stderr);
    throw;
  }
  if (show) std::fputc('\n', stderr);
  io::Json doc = basins::shard_document(shard.text(), total, cells, settled);
  io::Provenance provenance = basins::attractors_provenance(spec, o.settings);
  provenance.set("shard", shard.text());
  doc["provenance"] = io::to_json(provenance);
  file.stream() << doc.dump() << '\n';   // compact: a shard is read by --merge, not by people
  file.commit();
  if (!o.scene.quiet)
    std::fprintf(stderr, "cardan: %s: shard %s, %zu of %zu starts settled -> %s\n", spec.name.c_str(), shard.text().c_str(),
                 cells.size(), total, path.string().c_str());
}

// --merge: the parts read back, each refused unless it is a shard of this very run.
std::vector<basins::Settled> merged_cells(const AttractorsOptions& o, const SceneSpec& spec) {
  const basins::BasinSettings settings{o.settings.settle, o.settings.match_tol};
  std::vector<basins::ShardPart> parts;
  for (const std::string& name : o.merge) {
    const std::filesystem::path path(name);
    if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("--merge: " + name + ": no such file");
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) throw std::runtime_error("--merge: " + name + ": cannot be read");
    io::Json doc;
    try {
      doc = io::Json::parse(text);
    } catch (const io::Json::exception& e) {
      throw std::runtime_error(name + ": not JSON: " + e.what());
    }
    if (!doc.is_object() || !doc.contains("provenance"))
      throw std::runtime_error(name + ": has no provenance: not a shard of `cardan attractors --shard`");
    io::Provenance theirs;
    try {
      theirs = io::from_json(doc["provenance"]);
    } catch (const std::exception& e) {
      throw std::runtime_error(name + ": provenance: " + e.what());
    }
    if (theirs.get("command") != "attractors" || !theirs.get("shard"))
      throw std::runtime_error(name + ": not a shard of `cardan attractors --shard` (its record names no shard)");
    basins::check_same_plane(name, theirs, spec, settings, true);
    parts.push_back(basins::read_shard(path, doc, static_cast<int>(4 * spec.model.links.size())));
    if (parts.back().shard != *theirs.get("shard"))
      throw std::runtime_error(name + ": its \"shard\" is " + parts.back().shard + ", its record's " + *theirs.get("shard"));
  }
  std::vector<basins::Settled> cells = basins::merge_shards(parts);
  if (cells.size() != spec.scan->cells())
    throw std::runtime_error("--merge: the parts hold " + std::to_string(cells.size()) + " cells, the scene's plane " +
                             std::to_string(spec.scan->cells()));
  return cells;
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
  if (!o.shard.empty() && !o.merge.empty()) throw UsageError("--shard and --merge: give one (shards first, then one merge)");
  if (!o.shard.empty())
    for (const auto& [given_option, name] : {std::pair{o.settings.monte_carlo > 0, "--monte-carlo"},
                                             std::pair{o.settings.uncertainty.has_value(), "--uncertainty"},
                                             std::pair{o.settings.confirm_periods > 0, "--confirm"},
                                             std::pair{!o.plot.empty(), "--plot"}})
      if (given_option) throw UsageError(std::string(name) + " with --shard: a shard settles its cells only; give " + name + " to the --merge");
  const bool show = show_progress(o.scene.quiet);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  basins::BasinOptions bo;
  bo.threads = o.scene.threads;
  bo.progress = [&](std::size_t done, std::size_t total) {
    if (show) std::fprintf(stderr, "\rcardan: attractors: %zu/%zu starts, %.0f s   ", done, total, elapsed());
  };
  if (!o.shard.empty()) return run_shard(o, spec, bo, show);
  const std::filesystem::path json_path =
      o.json.empty() ? std::filesystem::path("out") / spec.name / "attractors.json" : std::filesystem::path(o.json);
  check_plot_path(o.plot);
  std::vector<basins::Settled> merged;
  if (!o.merge.empty()) {
    merged = merged_cells(o, spec);
    bo.settled_cells = &merged;
  }
  io::AtomicFile json(json_path);   // first: a folder that cannot be written stops the run before it starts
  basins::BasinResult r;
  try {
    r = basins::find_attractors(spec, o.settings, bo);
  } catch (...) {
    if (show) std::fputc('\n', stderr);
    throw;
  }
  if (show) std::fputc('\n', stderr);

  const io::Provenance provenance = basins::attractors_provenance(spec, o.settings);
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
      "  cardan attractors scenes/basins.toml --uncertainty --epsilons 0.1,0.03,0.01 --uncertainty-starts 200\n"
      "  cardan attractors scenes/basins.toml --shard 1/2 && cardan attractors scenes/basins.toml --shard 2/2\n"
      "  cardan attractors scenes/basins.toml --merge out/basins/attractors.shard-*-of-2.json\n"
      "--shard I/N settles the cells c with c % N == I - 1 into out/<scene>/attractors.shard-I-of-N.json (or --json);\n"
      "--merge identifies the cells of every shard in cell order, as one run does: the same JSON bytes.");
  add_scene_args(cmd, o->scene);
  add_threads(cmd, o->scene.threads, "Worker threads, each several starts at once in vector lanes (default: all cores)");
  cmd->add_option("--json", o->json, "JSON output (default out/<scene>/attractors.json; with --shard, attractors.shard-I-of-N.json)");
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
  cmd->add_option("--shard", o->shard, "Settle only part I of N of the plane (the cells c with c % N == I - 1) into a shard file, for job arrays");
  cmd->add_option("--merge", o->merge, "Identify the cells of these shard files together: the same result as one run")->expected(1, -1);
  cmd->callback([o] { run_attractors(*o); });
}

}  // namespace cardan::app
