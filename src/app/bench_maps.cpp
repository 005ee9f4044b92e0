// `cardan bench SCENE --maps`: is a Poincare map honest at its tolerance? Each map (each [sweep]
// value) at the scene's tolerance against the same map --tighten times tighter (and replicas of
// the tight one), point by point, by region and by density (integrate/map_compare.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "app/bench.hpp"
#include "integrate/map_compare.hpp"
#include "io/format.hpp"
#include "io/json.hpp"
#include "runs/runs.hpp"
#include "scene/canonical.hpp"

namespace cardan::app {

namespace {

// The angle columns (the first dofs state columns) of a run's Poincare points.
AngleMap angle_map(const MapPoints& p, int dofs) {
  AngleMap m;
  m.dims = dofs;
  for (std::int64_t i = 0; i < p.count(); ++i) {
    const auto row = p.row(i);
    m.n.push_back(static_cast<std::int64_t>(row[0]));
    m.angles.insert(m.angles.end(), row.begin() + 2, row.begin() + 2 + dofs);
  }
  return m;
}

// Index of an angle column by name, or -1.
int angle_column(const Model& model, const std::string& name) {
  const auto names = model.state_names();
  for (int c = 0; c < model.dofs(); ++c) if (names[static_cast<std::size_t>(c)] == name) return c;
  return -1;
}

// The plane of the density histogram: --plane X,Y; else the x, y of the scene's first sheet or
// poincare plot when they are angles; else the last link's (theta, phi).
std::pair<int, int> density_plane(const SceneSpec& spec, const Model& model, const std::string& plane) {
  if (!plane.empty()) {
    const auto comma = plane.find(',');
    const int x = comma == std::string::npos ? -1 : angle_column(model, plane.substr(0, comma));
    const int y = comma == std::string::npos ? -1 : angle_column(model, plane.substr(comma + 1));
    if (x < 0 || y < 0) {
      std::string names;
      for (int c = 0; c < model.dofs(); ++c) names += (c ? ", " : "") + model.state_names()[static_cast<std::size_t>(c)];
      throw std::runtime_error("--plane " + plane + ": expected two angle columns X,Y out of " + names);
    }
    return {x, y};
  }
  for (const auto& out : spec.outputs) {
    if (out.kind != OutputKind::figure || out.figure.panels.empty()) continue;
    const PanelSpec& panel = out.figure.panels[0];
    if (out.figure.kind != FigureKind::sheet && out.figure.kind != FigureKind::poincare) continue;
    if (panel.kind != PanelKind::poincare) continue;
    const int x = angle_column(model, panel.x);
    const int y = angle_column(model, panel.y);
    if (x >= 0 && y >= 0) return {x, y};
  }
  return {model.dofs() - 1, model.dofs() - 2};
}

}  // namespace

// The scene's Poincare map(s) at its tolerance against rtol/F, atol/F with the same method.
void run_maps_bench(const BenchOptions& o) {
  if (!(o.tighten > 1)) throw UsageError("--tighten must be greater than 1");
  const SceneSpec spec = load(o.scene);
  if (!spec.poincare) throw std::runtime_error(o.scene.scene + ": --maps compares Poincare maps: add a [poincare] table");
  const Model model = Model::compile(spec.model);
  // The tight scene is the same scene at the tighter tolerance, so that sweep values apply to it
  // too; replica j is the tight one with the tolerance j x 0.1% tighter still: another run of it.
  const double tight_rtol = spec.integrator.rtol / o.tighten, tight_atol = spec.integrator.atol / o.tighten;
  auto with_tolerance = [&](double rtol, double atol) {
    SceneSpec s = spec;
    s.integrator.rtol = rtol;
    s.integrator.atol = atol;
    return s;
  };
  std::vector<SceneSpec> scenes{spec, with_tolerance(tight_rtol, tight_atol)};
  for (int j = 1; j <= o.replicas; ++j) scenes.push_back(with_tolerance(tight_rtol * (1 - 1e-3 * j), tight_atol * (1 - 1e-3 * j)));
  const std::string method(name_of(resolve_method(model, spec.integrator.method), method_names));
  MapCompareOptions opt;
  std::tie(opt.plane_x, opt.plane_y) = density_plane(spec, model, o.plane);
  opt.bins = o.bins;

  // runs[s][v]: scene s (loose, tight, replicas) at sweep value v.
  const bool show = show_progress(o.scene.quiet);
  std::vector<std::vector<runs::Record>> runs(scenes.size());
  const char* labels[] = {"loose", "tight", "replica"};
  runs::RunPlan plan;
  (spec.sweep ? plan.sweep : plan.scene).map = true;
  if (spec.sweep) {
    for (std::size_t k = 0; k < scenes.size(); ++k) {
      runs::RunOptions ro;
      ro.threads = o.scene.threads;
      ro.keep_going = true;
      ro.progress = [&](const runs::SweepProgress& p) {
        if (show)
          std::fprintf(stderr, "\rcardan: maps %s %5.1f%%, %zu/%zu values done", labels[std::min<std::size_t>(k, 2)],
                       100 * p.fraction, p.done, p.values);
      };
      runs[k] = runs::SceneRuns(scenes[k]).run(plan, ro).sweep;
      if (show) std::fprintf(stderr, "\n");
    }
  } else {
    for (auto& r : runs) r.resize(1);
    run_parallel(scenes.size(), o.scene.threads, [&](std::size_t k) {
      try {
        runs[k][0] = *runs::SceneRuns(scenes[k]).run(plan).scene;
      } catch (const std::exception& e) {
        runs[k][0].error = e.what();
      }
    });
  }
  std::vector<runs::Record>& loose_runs = runs[0];
  std::vector<runs::Record>& tight_runs = runs[1];

  struct Row {
    runs::Record* loose;
    runs::Record* tight;
    MapComparison c;
  };
  std::vector<Row> rows;
  int disagree = 0, inconclusive = 0;
  for (std::size_t i = 0; i < loose_runs.size(); ++i) {
    Row r{&loose_runs[i], &tight_runs[i], {}};
    if (!r.loose->error.empty() || !r.tight->error.empty()) {
      r.c.verdict = MapVerdict::disagree;
      r.c.reason = "run stopped: " + (r.loose->error.empty() ? "tight: " + r.tight->error : r.loose->error);
    } else {
      const AngleMap tight_map = angle_map(r.tight->map, model.dofs());
      r.c = compare_maps(angle_map(r.loose->map, model.dofs()), tight_map, opt);
      std::vector<MapComparison> replicas;
      for (std::size_t k = 2; k < runs.size(); ++k) {
        if (runs[k][i].error.empty()) replicas.push_back(compare_maps(angle_map(runs[k][i].map, model.dofs()), tight_map, opt));
      }
      if (!replicas.empty()) judge_with_replicas(r.c, replicas, opt);
    }
    disagree += r.c.verdict == MapVerdict::disagree;
    inconclusive += r.c.verdict == MapVerdict::inconclusive;
    rows.push_back(std::move(r));
  }

  const auto names = model.state_names();
  std::string angles;
  for (int c = 0; c < model.dofs(); ++c) angles += (c ? ", " : "") + names[static_cast<std::size_t>(c)];
  std::printf("maps of %s (%s %s, points n = %lld .. %lld), %s at rtol %.3g atol %.3g against %g times tighter "
              "(rtol %.3g atol %.3g)\n",
              spec.name.c_str(), std::string(name_of(spec.poincare->kind, map_kind_names)).c_str(),
              spec.poincare->kind == MapKind::strobe ? "every period" : "crossings",
              static_cast<long long>(spec.poincare->transient), static_cast<long long>(spec.poincare->periods - 1),
              method.c_str(), spec.integrator.rtol, spec.integrator.atol, o.tighten, tight_rtol, tight_atol);
  std::printf("  point by point: largest angle difference over the points both maps have; first n where it exceeds %.0e rad;\n"
              "    growth: decorr if the largest difference exceeds a tenth of the region (chaos, or a phase drift that\n"
              "    large), else p in D(n) ~ n^p, D(n) the\n"
              "    largest difference up to n, from the middle point to the last (regular orbit: slow phase drift)\n"
              "  region: bounding boxes in %s; largest bound difference, rad and %% of the union extent (floor: the\n"
              "    tight map's first half against its second half)\n"
              "  density: total-variation distance of %dx%d histograms in (%s, %s) over the union box; floor: the same\n"
              "    statistic for the tight map's even/odd points and its first/second halves, the larger one used\n"
              "  verdict: regular-agree if every point agrees to %.0e rad; else chaotic-agree if box %% <= %.0f (or\n"
              "    <= %.1f x its floor, when larger) and TV <= %.1f x its floor; else inconclusive if a replica (the\n"
              "    tight run again at its tolerance less j x 0.1%%) differs from the tight map as much (TV rep, box rep:\n"
              "    the largest over the replicas);\n"
              "    else DISAGREE\n",
              opt.point_tolerance, angles.c_str(), opt.bins, opt.bins, names[static_cast<std::size_t>(opt.plane_x)].c_str(),
              names[static_cast<std::size_t>(opt.plane_y)].c_str(), opt.point_tolerance, 100 * opt.box_tolerance,
              opt.noise_factor, opt.noise_factor);
  if (spec.sweep) std::printf("  value: %s\n", spec.sweep->key.c_str());
  std::printf("%8s %7s %10s %9s %7s %10s %6s %6s %6s %7s %7s %7s %7s %11s %11s  %s\n", "value", "points", "max diff",
              "first n", "growth", "box diff", "box %", "floor", "rep", "TV", "evenodd", "halves", "TV rep", "rhs loose", "rhs tight",
              "verdict");
  for (const auto& r : rows) {
    const auto& c = r.c;
    const std::string value = spec.sweep ? format_number(r.loose->value) : std::string("-");
    const std::string first = c.first_exceed < 0 ? std::string("never") : std::to_string(c.first_exceed);
    char rep_box[16] = "-", rep_tv[16] = "-";
    if (c.replicas > 0) {
      std::snprintf(rep_box, sizeof rep_box, "%.2f", 100 * c.replica_box_rel);
      std::snprintf(rep_tv, sizeof rep_tv, "%.4f", c.replica_tv);
    }
    char growth[16];
    if (c.decorrelated) std::snprintf(growth, sizeof growth, "decorr");
    else std::snprintf(growth, sizeof growth, "n^%.1f", c.growth_exponent);
    std::printf("%8s %7lld %10.2e %9s %7s %10.2e %6.2f %6.2f %6s %7.4f %7.4f %7.4f %7s %11lld %11lld  %s\n", value.c_str(),
                static_cast<long long>(c.points), c.max_point_diff, first.c_str(), growth, c.box_diff, 100 * c.box_rel,
                100 * c.box_noise_rel, rep_box, c.tv, c.tv_noise_parity, c.tv_noise_halves, rep_tv,
                static_cast<long long>(r.loose->map.stats.rhs_evals),
                static_cast<long long>(r.tight->map.stats.rhs_evals), std::string(verdict_name(c.verdict)).c_str());
  }
  for (const auto& r : rows) {
    std::printf("  %s: %s\n", spec.sweep ? format_number(r.loose->value).c_str() : spec.name.c_str(), r.c.reason.c_str());
  }
  std::printf("%zu map(s): %zu agree, %d disagree, %d inconclusive\n", rows.size(),
              rows.size() - static_cast<std::size_t>(disagree + inconclusive), disagree, inconclusive);

  if (!o.json.empty()) {
    io::Json doc;
    io::Provenance prov = scene_provenance(spec);
    prov.set("benchmark", "maps");
    doc["provenance"] = io::to_json(prov);
    doc["results"] = io::Json::array();
    for (const auto& r : rows) {
      const auto& c = r.c;
      doc["results"].push_back({
          {"key", spec.sweep ? io::Json(spec.sweep->key) : io::Json(nullptr)},
          {"value", spec.sweep ? io::json_number(r.loose->value) : io::Json(nullptr)},
          {"method", method},
          {"rtol", spec.integrator.rtol},
          {"atol", spec.integrator.atol},
          {"tight_rtol", tight_rtol},
          {"tight_atol", tight_atol},
          {"points", c.points},
          {"points_tight", c.points_b},
          {"max_point_diff", io::json_number(c.max_point_diff)},
          {"first_exceed", c.first_exceed < 0 ? io::Json(nullptr) : io::Json(c.first_exceed)},
          {"decorrelated", c.decorrelated},
          {"growth_exponent", io::json_number(c.growth_exponent)},
          {"box_diff", io::json_number(c.box_diff)},
          {"box_rel", io::json_number(c.box_rel)},
          {"box_noise_rel", io::json_number(c.box_noise_rel)},
          {"tv", io::json_number(c.tv)},
          {"tv_noise", io::json_number(c.tv_noise)},
          {"tv_noise_parity", io::json_number(c.tv_noise_parity)},
          {"tv_noise_halves", io::json_number(c.tv_noise_halves)},
          {"replicas", c.replicas},
          {"replica_tv", c.replicas ? io::json_number(c.replica_tv) : io::Json(nullptr)},
          {"replica_box_rel", c.replicas ? io::json_number(c.replica_box_rel) : io::Json(nullptr)},
          {"rhs_evals", r.loose->map.stats.rhs_evals},
          {"rhs_evals_tight", r.tight->map.stats.rhs_evals},
          {"verdict", std::string(verdict_name(c.verdict))},
          {"reason", c.reason}});
    }
    io::write_json(o.json, doc);
  }
  if (disagree) throw Exit{1};
  if (inconclusive) throw Exit{2};
}

}  // namespace cardan::app
