#include "app/cli.hpp"

#include <charconv>
#include <filesystem>
#include <stdexcept>
#include <cstdio>
#include <thread>

#include <unistd.h>

#include "scene/scene.hpp"

namespace cardan::app {

void add_scene_args(CLI::App* cmd, SceneArgs& args) {
  cmd->add_option("scene", args.scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--set", args.overrides,
                  "Override a scene value: KEY=VALUE, KEY a path such as model.link[*].stiffness, VALUE a TOML literal");
  cmd->add_flag("-q,--quiet", args.quiet, "Print nothing but errors");
  cmd->add_flag("-v,--verbose", args.verbose, "Also print debug lines (how many integrations ran, ...)");
}

void add_threads(CLI::App* cmd, int& threads, const std::string& what) {
  const CLI::Validator count(
      [](std::string& text) -> std::string {
        int v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || end != text.data() + text.size()) return "`" + text + "` is not a whole number of threads";
        if (v < 1 || v > 256) return "`" + text + "` threads: give 1 to 256";
        return "";
      },
      "1..256");
  cmd->add_option("--threads", threads, what)->check(count);
}

SceneSpec load(const SceneArgs& args) {
  SceneSpec spec = load_scene(args.scene, args.overrides);
  if (!args.quiet)
    for (const auto& w : spec.warnings) std::fprintf(stderr, "cardan: warning: %s\n", w.c_str());
  return spec;
}

int cores() {
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

bool show_progress(bool quiet) { return !quiet && ::isatty(2) != 0; }

void check_plot_path(const std::string& path) {
  if (path.empty()) return;
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".pdf" && ext != ".svg")
    throw UsageError("--plot " + path + ": the file must end in .png, .pdf or .svg");
#if !CARDAN_WITH_GL
  throw std::runtime_error("--plot: this cardan is built without GL (CARDAN_WITH_GL=OFF): it draws no figures");
#endif
}

}  // namespace cardan::app
