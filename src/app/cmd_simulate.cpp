// `cardan simulate`: run a scene and write its trajectory as CSV.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "integrate/integrate.hpp"
#include "integrate/poincare.hpp"
#include "io/atomic_file.hpp"
#include "output/trajectory_csv.hpp"
#include "scene/scene.hpp"

namespace cardan::app {

namespace {

struct SimulateOptions {
  std::string scene;
  std::string csv;
  std::string poincare;
  std::vector<std::string> overrides;
  bool quiet = false;
};

// The scene's Poincare map as CSV: n, t, then the state columns.
void write_poincare(const SceneSpec& spec, const Model& model, const std::string& path, bool quiet) {
  if (!spec.poincare) throw std::runtime_error(spec.file.string() + ": --poincare needs a [poincare] table in the scene");
  io::AtomicFile file(path);
  io::TrajectoryCsv csv(file.stream(), model, "n,t", false);
  std::int64_t points = 0;
  const RunStats stats = poincare_map(model, spec.integrator, *spec.poincare, initial_state(model, spec.initial),
                                      [&](std::int64_t n, double t, std::span<const double> x) {
                                        csv.row(t, x, std::to_string(n) + ",");
                                        ++points;
                                      });
  file.commit();
  if (!quiet) {
    std::fprintf(stderr, "cardan: %s: %lld Poincare points, %lld rhs evaluations, %.3f s -> %s\n", spec.name.c_str(),
                 static_cast<long long>(points), static_cast<long long>(stats.rhs_evals), stats.seconds, path.c_str());
  }
}

void run_simulate(const SimulateOptions& o) {
  const SceneSpec spec = load_scene(o.scene, o.overrides);
  print_warnings(spec, o.quiet);
  const Model model = Model::compile(spec.model);
  const std::filesystem::path path =
      o.csv.empty() ? std::filesystem::path("out") / spec.name / "trajectory.csv" : std::filesystem::path(o.csv);
  const std::vector<double> times = sample_times(spec.simulation.t_end, spec.simulation.sample_dt);
  io::AtomicFile file(path);
  io::TrajectoryCsv csv(file.stream(), model);
  RunStats stats;
  try {
    stats = integrate_at(model, spec.integrator, initial_state(model, spec.initial), 0.0, times,
                         [&](double t, std::span<const double> x) { csv.row(t, x); });
  } catch (const NumericalError& e) {
    // Keep what was computed: the rows before the trouble, under a name that says so.
    const auto partial = std::filesystem::path(path).concat(".partial");
    file.commit(partial);
    throw std::runtime_error(std::string(e.what()) + "\n  the samples before it are in " + partial.string());
  }
  file.commit();
  if (!o.poincare.empty()) write_poincare(spec, model, o.poincare, o.quiet);
  if (!o.quiet) {
    std::fprintf(stderr, "cardan: %s: %zu samples, %lld steps (%lld rejected), %lld rhs evaluations, %.3f s -> %s\n",
                 spec.name.c_str(), times.size(), static_cast<long long>(stats.steps),
                 static_cast<long long>(stats.rejected), static_cast<long long>(stats.rhs_evals), stats.seconds,
                 path.string().c_str());
  }
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Integrate a scene and write its trajectory as CSV");
  cmd->footer(
      "Example:\n"
      "  cardan simulate scenes/double.toml --set 'model.link[*].stiffness=36' \\\n"
      "      --set integrator.method='\"fehlberg78\"' --csv out/double_k36.csv\n"
      "Columns: t, phi1, theta1, ..., dphi1, dtheta1, ..., jacobi, energy, drive_torque, dLdt,\n"
      "with 17 significant digits, one row per t = 0, sample_dt, ..., t_end.");
  cmd->add_option("scene", o->scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--csv", o->csv, "Trajectory CSV path (default out/<scene>/trajectory.csv)");
  cmd->add_option("--poincare", o->poincare, "Also write the [poincare] map as CSV: n, t, state columns");
  cmd->add_option("--set", o->overrides, "Override a scene value: KEY=VALUE, KEY a toml path, VALUE a TOML literal");
  cmd->add_flag("-q,--quiet", o->quiet, "Print nothing but errors");
  cmd->callback([o] { run_simulate(*o); });
}

}  // namespace cardan::app
