// cardan: simulate, draw and check 3D pendulums on universal joints.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "app/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "cardan: 3D physical pendulums on universal (Cardan-Hooke) joints, simulated and drawn off-screen.\n"
      "Example:\n"
      "  cardan simulate scenes/double.toml --set 'model.link[*].stiffness=36' --csv out/double.csv"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show the help of every subcommand");
  cardan::app::add_simulate_command(app);
  cardan::app::add_hash_command(app);
  cardan::app::add_bench_command(app);
  cardan::app::add_sweep_command(app);
  cardan::app::add_render_command(app);
  cardan::app::add_figure_command(app);
  cardan::app::add_check_command(app);
  cardan::app::add_slurm_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const cardan::app::Exit& e) {
    return e.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cardan: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
