// `cardan figure`: the figure outputs of a scene (timeseries, phase, poincare, sheet, orbit,
// figure) simulated once and drawn to <out>/<scene>/<output>.png with the dpi in the file.
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "plot/figure_data.hpp"
#include "scene/scene.hpp"

namespace cardan::app {

namespace {

struct FigureCommand {
  std::string scene;
  std::string out = "out";
  std::string only;
  int threads = 0;
  bool quiet = false;
  std::vector<std::string> overrides;
};

void run_figure(const FigureCommand& o) {
  const SceneSpec spec = load_scene(o.scene, o.overrides);
  print_warnings(spec, o.quiet);
  bool any = false;
  for (const OutputSpec& out : spec.outputs) {
    if (!o.only.empty() && out.name == o.only && !plot::is_figure_kind(out.kind))
      throw std::runtime_error(spec.file.string() + ": output \"" + o.only + "\" is of kind \"" + out.kind +
                               "\", not a figure");
    any |= plot::is_figure_kind(out.kind) && (o.only.empty() || out.name == o.only);
  }
  if (!any)
    throw std::runtime_error(spec.file.string() + (o.only.empty() ? ": no figure [[output]] to draw"
                                                                   : ": no output named \"" + o.only + "\""));
  const int threads = o.threads;  // 0: balanced over all cores (run_sweep)
  auto t0 = std::chrono::steady_clock::now();
  auto files = plot::render_figure_outputs(spec, o.out, threads, o.only);
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.quiet) {
    for (const auto& f : files) std::printf("%s\n", f.string().c_str());
    std::fprintf(stderr, "cardan: %zu figure(s) in %.2f s\n", files.size(), s);
  }
}

}  // namespace

void add_figure_command(CLI::App& app) {
  auto o = std::make_shared<FigureCommand>();
  CLI::App* cmd = app.add_subcommand("figure", "Draw the figure outputs of a scene (time histories, phase plots, Poincare maps, sheets, orbit diagrams)");
  cmd->footer(
      "Output i of kind timeseries, phase, poincare, sheet, orbit or figure goes to\n"
      "<out>/<scene>/<name>.png, with its dpi in the PNG. The scene is simulated once for all.\n"
      "Example:\n"
      "  cardan figure scenes/paper_kseries.toml --only sheet --threads 2");
  cmd->add_option("scene", o->scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Output root folder (default out)");
  cmd->add_option("--only", o->only, "Draw only the output of this name");
  cmd->add_option("--threads", o->threads, "Threads for sweeps (default: all cores, balanced as in cardan sweep)")->check(CLI::Range(1, 256));
  cmd->add_option("--set", o->overrides, "Override a scene value: KEY=VALUE, KEY a toml path, VALUE a TOML literal");
  cmd->add_flag("-q,--quiet", o->quiet, "Print nothing but errors");
  cmd->callback([o] { run_figure(*o); });
}

}  // namespace cardan::app
