// `cardan bench --ensemble [SCENE]`: the throughput of a sweep on one thread, one value at a time
// (lane width 1) against 2 and 4 values at once in vector lanes (integrate/ensemble.hpp). Each
// repeat runs every width in turn, through the runs layer as `cardan sweep` does; the table has
// medians of the repeats' thread CPU and wall times, the right-hand-side evaluations per CPU
// second, and the median of the per-repeat ratios of the scalar CPU time to each width's. It also
// checks that every width gave the same map points, bit for bit.
//
// Without SCENE: the paper's double link of scenes/kseries.toml (verner87, rtol = atol = 1e-8),
// 8 stiffnesses from 33 to 37 (a multiple of 4, so that no lane idles) and 600 drive periods.
#include <chrono>
#include <cstdio>
#include <cstring>

#include "app/bench.hpp"
#include "integrate/ensemble.hpp"
#include "io/json.hpp"
#include "io/provenance.hpp"
#include "io/system.hpp"
#include "io/version.hpp"
#include "model/lane_dynamics.hpp"
#include "runs/runs.hpp"
#include "scene/scene.hpp"

namespace cardan::app {

namespace {

constexpr const char* kDefaultScene = R"(
[scene]
name = "ensemble_bench"
[model]
kinematics = "gimbal"
omega = 0.5
[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005
[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005
[initial]
phi = [0.2, -0.1]
theta = [0.1, 0.3]
[integrator]
method = "auto"
rtol = 1e-8
atol = 1e-8
[poincare]
kind = "strobe"
periods = 600
transient = 100
[sweep]
key = "model.link[*].stiffness"
values = [33.0, 33.5, 34.0, 34.5, 35.005, 36.0, 36.5, 37.0]
)";

struct WidthRun {
  double cpu = 0, wall = 0;
  std::int64_t evaluations = 0;
  std::vector<std::vector<double>> maps;
};

WidthRun run_width(const runs::SceneRuns& scene_runs, int width) {
  runs::RunPlan plan;
  plan.sweep.map = true;
  runs::RunOptions ro;
  ro.threads = 1;
  ro.lanes = width;
  const double cpu0 = io::thread_cpu_seconds();
  const auto wall0 = std::chrono::steady_clock::now();
  const runs::Results results = scene_runs.run(plan, ro);
  WidthRun w;
  w.cpu = io::thread_cpu_seconds() - cpu0;
  w.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  for (const runs::Record& r : results.sweep) {
    w.evaluations += r.stats.rhs_evals;
    w.maps.push_back(r.map.rows);
  }
  return w;
}

bool same_bits(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].size() != b[i].size() || std::memcmp(a[i].data(), b[i].data(), a[i].size() * sizeof(double)) != 0)
      return false;
  return true;
}

}  // namespace

void run_ensemble_bench(const BenchOptions& o) {
  const SceneSpec spec = o.scene.scene.empty() ? parse_scene(kDefaultScene, "ensemble_bench.toml", o.scene.overrides)
                                               : load(o.scene);
  if (!spec.sweep || !spec.poincare)
    throw UsageError("--ensemble needs a scene with [sweep] and [poincare] tables (or none: the built-in k-series)");
  const runs::SceneRuns scene_runs(spec);
  const Method method = resolve_method(scene_runs.model(), spec.integrator.method);
  std::vector<int> widths{1};
  for (int w : {2, 4})
    if (lanes_available(w)) widths.push_back(w);

  const double load0 = io::load_average();
  std::vector<std::vector<double>> cpu(widths.size()), wall(widths.size()), ratio(widths.size());
  std::vector<std::int64_t> evaluations(widths.size());
  bool identical = true;
  for (int r = 0; r < o.repeats + 1; ++r) {
    std::vector<WidthRun> runs;
    for (int w : widths) runs.push_back(run_width(scene_runs, w));
    for (std::size_t k = 0; k < widths.size(); ++k) {
      identical = identical && same_bits(runs[k].maps, runs[0].maps) && runs[k].evaluations == runs[0].evaluations;
      evaluations[k] = runs[k].evaluations;
      if (r == 0) continue;  // the first repeat warms caches and clocks
      cpu[k].push_back(runs[k].cpu);
      wall[k].push_back(runs[k].wall);
      ratio[k].push_back(runs[0].cpu / runs[k].cpu);
    }
  }
  const double load1 = io::load_average();

  std::printf("sweep of %zu values of %s, %s on one thread: every value's map one at a time (width 1) and in\n"
              "vector lanes; medians of %d repeats (thread CPU and wall time), each width in turn per repeat\n",
              spec.sweep->values.size(), spec.sweep->key.c_str(), std::string(name_of(method, method_names)).c_str(),
              o.repeats);
  if (!runs_in_lanes(method)) std::printf("(%s does not run in lanes: every width integrates one value at a time)\n",
                                          std::string(name_of(method, method_names)).c_str());
  std::printf("%6s %10s %10s %14s %12s %9s\n", "width", "CPU s", "wall s", "evaluations", "Mevals/CPU s", "speedup");
  for (std::size_t k = 0; k < widths.size(); ++k) {
    const double c = median(cpu[k]);
    std::printf("%6d %10.3f %10.3f %14lld %12.3f %9.2f\n", widths[k], c, median(wall[k]),
                static_cast<long long>(evaluations[k]), 1e-6 * static_cast<double>(evaluations[k]) / c, median(ratio[k]));
  }
  if (!lanes_available(4)) std::printf("(width 4 needs AVX2, which this CPU lacks)\n");
  std::printf("maps and evaluations identical at every width: %s\nload average %.2f before, %.2f after\n",
              identical ? "yes" : "NO", load0, load1);
  if (!o.json.empty()) {
    io::Json doc;
    io::Provenance p;
    p.version = io::version();
    p.set("benchmark", "ensemble");
    p.set("scene", spec.name);
    doc["provenance"] = io::to_json(p);
    doc["method"] = std::string(name_of(method, method_names));
    doc["values"] = static_cast<std::int64_t>(spec.sweep->values.size());
    doc["identical"] = identical;
    doc["load_average"] = {load0, load1};
    doc["results"] = io::Json::array();
    for (std::size_t k = 0; k < widths.size(); ++k)
      doc["results"].push_back({{"width", widths[k]},
                                {"cpu_seconds", median(cpu[k])},
                                {"wall_seconds", median(wall[k])},
                                {"evaluations", evaluations[k]},
                                {"evaluations_per_cpu_second", static_cast<double>(evaluations[k]) / median(cpu[k])},
                                {"speedup", median(ratio[k])}});
    io::write_json(o.json, doc);
  }
  if (!identical) throw std::runtime_error("bench --ensemble: the lane widths gave different maps");
}

}  // namespace cardan::app
