// What every subcommand shares: the scene argument with --set, -q/-v, --threads checked the same
// way, loading the scene with its warnings printed once, and usage errors.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scene/spec.hpp"

namespace cardan::app {

// Thrown by a subcommand to end cardan with this exit status after printing nothing more
// (e.g. `cardan check` with a failed comparison exits 1).
struct Exit {
  int code;
};

// A mistake in the command line: printed as "cardan: <command>: <message>", exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SceneArgs {
  std::string scene;
  std::vector<std::string> overrides;
  bool quiet = false;
  bool verbose = false;
  int threads = 0;            // 0: the command's default
};

// Adds SCENE, --set and -q/--quiet, -v/--verbose to `cmd`.
void add_scene_args(CLI::App* cmd, SceneArgs& args);

// Adds --threads N (1 .. 256) with `what` saying what the threads do.
void add_threads(CLI::App* cmd, int& threads, const std::string& what);

// Loads the scene of `args` (SceneError on bad input) and prints its warnings unless quiet.
SceneSpec load(const SceneArgs& args);

// The number of cores (at least 1).
int cores();

// Whether progress goes to stderr: it is a terminal and not quiet.
bool show_progress(bool quiet);

// A --plot PATH (empty: none) names a .png, .pdf or .svg (else UsageError) and needs GL (else
// std::runtime_error); checked before anything runs.
void check_plot_path(const std::string& path);

}  // namespace cardan::app
