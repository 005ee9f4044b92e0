// `cardan sweep`: the Poincare map of every value of a scene's [sweep], in parallel, shardable;
// `cardan merge`: join shard files (of a sweep or a scan) into the file an unsharded run writes,
// byte for byte, after checking that every part belongs (output/merge.hpp).
#include <cstdio>

#include "app/commands.hpp"
#include "io/atomic_file.hpp"
#include "io/format.hpp"
#include "output/merge.hpp"
#include "output/sweep_csv.hpp"
#include "runs/runs.hpp"

namespace cardan::app {

namespace {

struct SweepOptions {
  SceneArgs scene;
  std::string out, shard;
};

void run_sweep_command(const SweepOptions& o) {
  const SceneSpec spec = load(o.scene);
  if (!spec.sweep) throw std::runtime_error(o.scene.scene + ": the scene has no [sweep] table");
  if (!spec.poincare) throw std::runtime_error(o.scene.scene + ": a sweep computes Poincare maps: add a [poincare] table");
  runs::Shard shard;
  try {
    shard = runs::parse_shard(o.shard);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  std::filesystem::path path = o.out;
  if (path.empty())
    path = std::filesystem::path("out") / spec.name /
           (shard.count == 1 ? std::string("sweep.csv")
                             : "sweep.shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".csv");
  // The file is opened first: a folder that cannot be written stops the sweep before it runs.
  io::AtomicFile file(path);
  runs::RunPlan plan;
  plan.sweep.map = true;
  runs::RunOptions ro;
  ro.threads = o.scene.threads;
  ro.shard = shard;
  ro.keep_going = true;
  const bool show = show_progress(o.scene.quiet);
  ro.progress = [&](const runs::SweepProgress& p) {
    if (show) std::fprintf(stderr, "\rcardan: sweep %5.1f%%, %zu/%zu values done", 100 * p.fraction, p.done, p.values);
  };
  const runs::SceneRuns scene_runs(spec);
  const runs::Results results = scene_runs.run(plan, ro);
  if (show) std::fprintf(stderr, "\n");
  if (o.scene.verbose) std::fprintf(stderr, "cardan: debug: %s: integrations: %d\n", spec.name.c_str(), results.integrations);

  std::vector<std::size_t> indices;
  std::string stopped;
  for (const auto& r : results.sweep) {
    indices.push_back(r.index);
    if (r.failed()) {
      std::fprintf(stderr, "cardan: sweep: %s = %s: %s\n", spec.sweep->key.c_str(), format_number(r.value).c_str(),
                   r.error.c_str());
      stopped += (stopped.empty() ? "" : ",") + std::to_string(r.index);
    }
  }
  io::Provenance provenance = output::sweep_provenance(spec, shard, indices);
  // A sweep with values that stopped early is kept for a look, under "<path>.partial", and says so
  // in its record: merge refuses it by that line, not by guessing from its row counts.
  if (!stopped.empty()) provenance.set("incomplete", "values " + stopped + " stopped early");
  output::write_sweep_csv(file.stream(), spec, provenance, results.sweep);
  const std::filesystem::path written = stopped.empty() ? path : std::filesystem::path(path.string() + ".partial");
  file.commit(written);
  if (!o.scene.quiet) {
    std::int64_t points = 0, evals = 0;
    for (const auto& r : results.sweep) points += r.map.count(), evals += r.stats.rhs_evals;
    std::fprintf(stderr, "cardan: %s: %zu values, %lld points, %lld rhs evaluations -> %s\n", spec.name.c_str(),
                 results.sweep.size(), static_cast<long long>(points), static_cast<long long>(evals),
                 written.string().c_str());
  }
  if (!stopped.empty())
    throw std::runtime_error("sweep values " + stopped + " stopped early (above); every value's points up to its stop are in " +
                             written.string() + ", marked incomplete; " + path.string() + " is not written");
}

struct MergeOptions {
  std::string out;
  std::vector<std::string> parts;
};

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Poincare maps for every value of the scene's [sweep], in parallel");
  cmd->footer(
      "Examples:\n"
      "  cardan sweep scenes/kseries.toml --threads 2\n"
      "  cardan sweep scenes/kseries.toml --shard 1/2 && cardan sweep scenes/kseries.toml --shard 2/2\n"
      "  cardan merge out/kseries/sweep.csv out/kseries/sweep.shard-*-of-2.csv\n"
      "Each value's points are those of a run of that value alone, for any --threads, sharding and\n"
      "CARDAN_LANES (docs/ensembles.md).");
  add_scene_args(cmd, o->scene);
  cmd->add_option("--out", o->out, "Output CSV (default out/<scene>/sweep.csv, or sweep.shard-I-of-N.csv)");
  add_threads(cmd, o->scene.threads,
              "Worker threads, each integrating values in vector lanes (4 with AVX2, 2 with SSE2, CARDAN_LANES=1|2|4 "
              "forces it) (default: a worker a core; values that outnumber the lanes take turns in them: 9 values on "
              "2 cores in 2 workers of 4 lanes)");
  cmd->add_option("--shard", o->shard, "Run only part I of N (values I-1, I-1+N, ...), for job arrays");
  cmd->callback([o] { run_sweep_command(*o); });

  auto m = std::make_shared<MergeOptions>();
  CLI::App* merge = app.add_subcommand("merge", "Join sweep or scan shard files into the file an unsharded run writes");
  merge->footer(
      "The parts' header says which kind they are (a sweep's or a scan's). Every part must come from\n"
      "the same scene (fingerprint), cardan build and value list (a scan: the same axes), every\n"
      "value (cell) must be in exactly one part with all of its rows, and every row whole; else merge\n"
      "names the file, the line and the reason, exits 1 and writes nothing. Scan parts may be CSV or\n"
      ".npz (cardan scan --npz); an output name ending in .npz writes a NumPy archive, else CSV.\n"
      "The parts are read side by side, row by row: memory does not grow with the cells.\n"
      "Examples:\n  cardan merge out/kseries/sweep.csv out/kseries/sweep.shard-1-of-2.csv out/kseries/sweep.shard-2-of-2.csv\n"
      "  cardan merge out/kseries_scan/scan.csv out/kseries_scan/scan.shard-*-of-4.csv\n"
      "  cardan merge out/kseries_scan/scan.npz out/kseries_scan/scan.shard-*-of-4.npz");
  merge->add_option("out", m->out, "Merged file to write (CSV; a scan's .npz when the name ends in .npz)")->required();
  merge->add_option("parts", m->parts, "Shard files")->required()->check(CLI::ExistingFile);
  merge->callback([m] {
    std::vector<std::filesystem::path> parts(m->parts.begin(), m->parts.end());
    output::merge_parts(m->out, parts);
  });
}

}  // namespace cardan::app
