// `cardan figure`: the figure outputs of a scene (timeseries, phase, poincare, sheet, orbit,
// figure), drawn to <out>/<scene>/<output>.png with the dpi in the file, and .pdf / .svg as the
// output's format asks.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "app/commands.hpp"
#include "output/scene_outputs.hpp"

namespace cardan::app {

namespace {

struct FigureCommand {
  SceneArgs scene;
  std::string out = "out";
  std::string only;
};

void run_figure(const FigureCommand& o) {
  const SceneSpec spec = load(o.scene);
  output::SceneRenderOptions ro;
  ro.only = o.only;
  ro.figures_only = true;
  ro.sweep_threads = o.scene.threads;  // 0: balanced over all cores
  ro.quiet = true;
  ro.verbose = o.scene.verbose;
  const auto t0 = std::chrono::steady_clock::now();
  const output::SceneRender r = output::render_scene(spec, o.out, ro);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.scene.quiet) {
    std::vector<std::filesystem::path> files = r.files;
    files.insert(files.end(), r.others.begin(), r.others.end());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) std::printf("%s\n", f.string().c_str());
    std::fprintf(stderr, "cardan: %zu figure file(s) in %.2f s\n", files.size(), s);
  }
}

}  // namespace

void add_figure_command(CLI::App& app) {
  auto o = std::make_shared<FigureCommand>();
  CLI::App* cmd = app.add_subcommand("figure", "Draw the figure outputs of a scene (time histories, phase plots, Poincare maps, sheets, orbit diagrams)");
  cmd->footer(
      "Output i of kind timeseries, phase, poincare, sheet, orbit or figure goes to\n"
      "<out>/<scene>/<name>.png, with its dpi in the PNG, and to .pdf and .svg with format = [\"png\",\n"
      "\"pdf\", \"svg\"] (in the output or in [figure]). The scene is simulated once for all.\n"
      "Example:\n"
      "  cardan figure scenes/kseries.toml --only sheet --threads 2");
  add_scene_args(cmd, o->scene);
  cmd->add_option("--out", o->out, "Output root folder (default out)");
  cmd->add_option("--only", o->only, "Draw only the output of this name");
  add_threads(cmd, o->scene.threads, "Threads for sweeps (default: all cores, balanced as in cardan sweep)");
  cmd->callback([o] { run_figure(*o); });
}

}  // namespace cardan::app
