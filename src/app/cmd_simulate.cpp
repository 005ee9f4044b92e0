// `cardan simulate`: run a scene and write its trajectory (and with --poincare its map) as CSV.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "app/commands.hpp"
#include "integrate/time_grid.hpp"
#include "io/atomic_file.hpp"
#include "output/trajectory_csv.hpp"
#include "runs/runs.hpp"
#include "scene/canonical.hpp"

namespace cardan::app {

namespace {

struct SimulateOptions {
  SceneArgs scene;
  std::string csv;
  std::string poincare;
};

// A CSV to `path`, or to standard output for "-".
class CsvTarget {
 public:
  explicit CsvTarget(const std::string& path) {
    if (path != "-") file_.emplace(path);
  }
  std::ostream& stream() { return file_ ? file_->stream() : std::cout; }
  void commit() {
    if (file_) file_->commit();
    else std::cout.flush();
  }
  // The rows so far under "<path>.partial" (nothing for standard output, which has them already).
  std::string commit_partial(const std::string& path) {
    if (!file_) return "";
    const std::string partial = path + ".partial";
    file_->commit(partial);
    return partial;
  }

 private:
  std::optional<io::AtomicFile> file_;
};

void run_simulate(const SimulateOptions& o) {
  const SceneSpec spec = load(o.scene);
  const std::string path = o.csv.empty() ? (std::filesystem::path("out") / spec.name / "trajectory.csv").string() : o.csv;
  if (!o.poincare.empty() && !spec.poincare)
    throw std::runtime_error(spec.file.string() + ": --poincare needs a [poincare] table in the scene");
  if (path == "-" && o.poincare == "-") throw UsageError("--csv - and --poincare - cannot both go to standard output");

  CsvTarget csv(path);   // first: a folder that cannot be written stops the run before it starts
  std::optional<CsvTarget> map;
  if (!o.poincare.empty()) map.emplace(o.poincare);
  runs::RunPlan plan;
  const runs::Grid samples = sample_times(spec.simulation.t_end, spec.simulation.sample_dt);
  plan.want_grid(plan.scene, samples);
  plan.scene.map = !o.poincare.empty();
  const runs::SceneRuns scene_runs(spec);
  const runs::Results results = scene_runs.run(plan);
  const runs::Record& r = results.scene_record();
  if (o.scene.verbose) std::fprintf(stderr, "cardan: debug: %s: integrations: %d\n", spec.name.c_str(), results.integrations);
  const io::Provenance provenance = scene_provenance(spec);

  io::TrajectoryCsv rows(csv.stream(), *r.model, provenance);
  const std::vector<std::size_t> at = r.reached_rows(samples);
  for (std::size_t i = 0; i < at.size(); ++i) rows.row(samples[i], r.state(at[i]));
  const auto write_map = [&] {
    io::TrajectoryCsv points(map->stream(), *r.model, provenance, "n,t", false);
    for (std::int64_t i = 0; i < r.map.count(); ++i) {
      const auto row = r.map.row(i);
      points.row(row[1], row.subspan(2), std::to_string(static_cast<std::int64_t>(row[0])) + ",");
    }
  };
  if (r.failed()) {
    // Keep what was computed, under names that say what is complete. The map's strobe times go
    // far beyond t_end, so the trouble may come after the last sample: the trajectory is then
    // whole, and only the map stopped early.
    const bool samples_whole = at.size() == samples.size();
    std::string where;
    if (samples_whole) {
      csv.commit();
      if (path != "-") where = "\n  the trajectory is complete in " + path;
    } else if (const std::string partial = csv.commit_partial(path); !partial.empty()) {
      where = "\n  the samples before it are in " + partial;
    }
    if (map) {
      write_map();
      const std::string partial = map->commit_partial(o.poincare);
      where += (samples_whole ? "\n  the Poincare map's run stopped early: its " : "\n  the Poincare map's ") +
               std::to_string(r.map.count()) + " points before it are" + (partial.empty() ? " above" : " in " + partial);
    }
    try {
      r.rethrow();
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string(e.what()) + where);
    }
  }
  csv.commit();
  if (map) {
    write_map();
    map->commit();
    if (!o.scene.quiet)
      std::fprintf(stderr, "cardan: %s: %lld Poincare points -> %s\n", spec.name.c_str(),
                   static_cast<long long>(r.map.count()), o.poincare.c_str());
  }
  if (!o.scene.quiet)
    std::fprintf(stderr, "cardan: %s: %zu samples, %lld steps (%lld rejected), %lld rhs evaluations, %.3f s -> %s\n",
                 spec.name.c_str(), samples.size(), static_cast<long long>(r.stats.steps),
                 static_cast<long long>(r.stats.rejected), static_cast<long long>(r.stats.rhs_evals), r.stats.seconds,
                 path.c_str());
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Integrate a scene and write its trajectory as CSV");
  cmd->footer(
      "Columns: t, phi1, theta1, ..., dphi1, dtheta1, ..., jacobi, energy, drive_torque, dLdt, with\n"
      "17 significant digits, one row per t = 0, sample_dt, ..., t_end; after the header, comment lines\n"
      "(#) say which cardan and which resolved scene made the file (cardan info FILE prints them).\n"
      "Example:\n"
      "  cardan simulate scenes/double.toml --set 'model.link[*].stiffness=36' --csv out/double_k36.csv\n"
      "  cardan simulate scenes/kseries.toml --csv - --poincare out/strobe.csv | head");
  add_scene_args(cmd, o->scene);
  cmd->add_option("--csv", o->csv, "Trajectory CSV path, - for standard output (default out/<scene>/trajectory.csv)");
  cmd->add_option("--poincare", o->poincare, "Also write the [poincare] map as CSV (n, t, state columns); - for standard output");
  cmd->callback([o] { run_simulate(*o); });
}

}  // namespace cardan::app
