// `cardan bench`: the command line of the five benchmarks (bench.hpp).
#include "app/bench.hpp"
#include "app/commands.hpp"

namespace cardan::app {

void add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure the cost of the dynamics, or speed against error of the integrators");
  cmd->footer(
      "Examples:\n"
      "  cardan bench --rhs --json out/rhs.json\n"
      "  cardan bench --ensemble\n"
      "  cardan bench scenes/kseries.toml --ensemble --set poincare.periods=2000\n"
      "  cardan bench scenes/double.toml --methods dopri5,fehlberg78 --tolerances 1e-8,1e-10 --json out/wp.json\n"
      "  cardan bench scenes/double.toml --plot out/double/workprecision.png\n"
      "  cardan bench scenes/kseries.toml --maps --set poincare.periods=4000 --json out/kseries/maps.json\n"
      "  cardan bench --lyapunov --repeats 3 --json out/lyapunov/bench.json\n"
      "--maps exits with status 1 if any map disagrees with its tighter twin, 2 if none does but some are\n"
      "inconclusive (a rerun at the tight tolerance differs as much: run longer).");
  cmd->add_option("scene", o->scene.scene, "Scene to run (work-precision, --maps, --ensemble, --lyapunov)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--rhs", o->rhs, "Time one right-hand-side evaluation for 1, 2 and 5 links, and per lane");
  cmd->add_flag("--ensemble", o->ensemble,
                "A sweep's throughput on one thread at lane widths 1, 2 and 4 (SCENE, or the built-in k-series)");
  cmd->add_option("--methods", o->methods, "Methods to compare (default: all)")->delimiter(',');
  cmd->add_option("--tolerances", o->tolerances, "rtol = atol values for adaptive methods")->delimiter(',');
  cmd->add_option("--dts", o->dts, "Step sizes for fixed-step methods, s")->delimiter(',');
  cmd->add_option("--repeats", o->repeats, "Runs per point; the minimum time is kept")->check(CLI::PositiveNumber);
  cmd->add_option("--json", o->json, "Write the results as JSON");
  cmd->add_option("--csv", o->csv, "Write the results as CSV");
  cmd->add_option("--plot", o->plot, "Draw the work-precision plot (error against time and evaluations) as PNG");
  cmd->add_option("--set", o->scene.overrides, "Override a scene value: KEY=VALUE");
  cmd->add_flag("--maps", o->maps, "Check the scene's Poincare map(s) against maps at a tighter tolerance");
  cmd->add_option("--tighten", o->tighten, "--maps: divide rtol and atol by this (default 100)");
  cmd->add_option("--replicas", o->replicas,
                  "--maps: reruns at the tight tolerance (nudged by 0.1% each) that tell run-to-run scatter from "
                  "tolerance error (default 1; 0 skips)")
      ->check(CLI::NonNegativeNumber);
  add_threads(cmd, o->scene.threads, "--maps: worker threads for a sweep (default: all cores)");
  cmd->add_option("--bins", o->bins, "--maps: histogram bins per axis (default 16)")->check(CLI::PositiveNumber);
  cmd->add_option("--plane", o->plane, "--maps: the two angle columns X,Y of the density histogram (default: the sheet's)");
  cmd->add_flag("--lyapunov", o->lyapunov,
                "Time the largest Lyapunov exponent and a MEGNO scan cell against the plain orbit (SCENE optional: "
                "the paper's double link)");
  cmd->add_option("--periods", o->periods, "--lyapunov: drive periods of the exponent runs (default 1000)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--cell-periods", o->cell_periods, "--lyapunov: drive periods of the MEGNO cell (default 200)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("-q,--quiet", o->scene.quiet, "No progress or warnings");
  cmd->callback([o] {
    if (o->rhs) return run_rhs_bench(*o);
    if (o->ensemble) return run_ensemble_bench(*o);
    if (o->lyapunov) return run_lyapunov_bench(*o);
    if (o->scene.scene.empty()) throw UsageError(o->maps ? "--maps needs a SCENE with a [poincare] table" : "give a SCENE for work-precision, or --rhs");
    if (o->maps) return run_maps_bench(*o);
    run_workprecision_bench(*o);
  });
}

}  // namespace cardan::app
