// The cardan subcommands. Each lives in its own cmd_<name>.cpp and registers itself on the app.
#pragma once

#include <CLI/CLI.hpp>

namespace cardan::app {

void add_simulate_command(CLI::App& app);
void add_hash_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_figure_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_slurm_command(CLI::App& app);

}  // namespace cardan::app

namespace cardan::app {

// Thrown by a subcommand to end cardan with this exit status after printing nothing more
// (e.g. `cardan check` with a failed comparison exits 1).
struct Exit {
  int code;
};

}  // namespace cardan::app
