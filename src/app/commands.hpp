// The cardan subcommands. Each lives in its own cmd_<name>.cpp and registers itself on the app.
#pragma once

#include <CLI/CLI.hpp>

#include "app/cli.hpp"

namespace cardan::app {

void add_simulate_command(CLI::App& app);
void add_sweep_command(CLI::App& app);     // and merge
void add_scan_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_figure_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_hash_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_slurm_command(CLI::App& app);
void add_lyapunov_command(CLI::App& app);
void add_attractors_command(CLI::App& app);

// --gl (on the app and on every subcommand added before) and --version.
void add_global_options(CLI::App& app);

}  // namespace cardan::app
