// `cardan render`: every output of a scene: animations as PNG frame sequences (with their
// [[output.overlay]] panels), figure outputs as PNGs (plot/figure_data.hpp).
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "app/render_outputs.hpp"
#include "render/animation.hpp"
#include "scene/scene.hpp"

namespace cardan::app {

namespace {

struct RenderCommand {
  std::string scene;
  std::string out = "out";
  std::string only;
  int threads = 0;
  bool quiet = false;
  bool bench = false;
  bool resume = false;
  std::vector<std::string> overrides;
  std::string write_hashes, add_hashes;  // hash library to write / to add alternate baselines to
  std::string baseline_dir;              // with either: where the rendered PNGs are copied as baseline images
};

// Peak resident memory of this process so far, in MiB.
double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// The 1-minute load average (other work on the machine slows a benchmark down), or -1.
double load_average() {
  double l[1] = {-1};
  return getloadavg(l, 1) == 1 ? l[0] : -1;
}

// --bench: frames per second and where a frame's time goes.
void print_bench(const SceneSpec& spec, const render::AnimationPlan& plan, const render::AnimationStats& s,
                 int threads) {
  const double n = static_cast<double>(std::max<std::int64_t>(s.frames, 1));
  const double fps = s.seconds > 0 ? static_cast<double>(s.frames) / s.seconds : 0.0;
  std::printf(
      "bench %s/%s: %dx%d, %dx MSAA, %lld frames in %.3f s = %.1f fps end to end (simulate, render, PNG written)\n"
      "  GL thread per frame: simulate %.2f ms, draw+finish %.2f ms, read-back %.2f ms, overlays %.2f ms, wait for a free buffer %.2f ms\n"
      "  PNG encode+write: %.2f ms per frame on one thread (%d encode threads)\n"
      "  CPU (all threads) %.2f ms per frame; load average at the end %.2f\n"
      "  %.1f KiB per frame, peak RSS %.0f MiB, renderer %s\n",
      spec.name.c_str(), plan.spec.name.c_str(), plan.spec.width, plan.spec.height, plan.spec.samples,
      static_cast<long long>(s.frames), s.seconds, fps, 1e3 * s.simulate / n, 1e3 * s.draw / n,
      1e3 * s.readback / n, 1e3 * s.overlay / n, 1e3 * s.wait / n, 1e3 * s.encode / n, threads, 1e3 * s.cpu / n,
      load_average(), static_cast<double>(s.bytes) / n / 1024.0, peak_rss_mib(), s.renderer.c_str());
}

void run_render(const RenderCommand& o) {
  // A file size limit (RLIMIT_FSIZE) then fails the write with EFBIG, reported like a full disk,
  // instead of killing the process half-way through a frame.
  signal(SIGXFSZ, SIG_IGN);
  const SceneSpec spec = load_scene(o.scene, o.overrides);
  print_warnings(spec, o.quiet);
  SceneRenderOptions ro;
  ro.only = o.only;
  const unsigned hw = std::thread::hardware_concurrency();
  ro.threads = o.threads > 0 ? o.threads : static_cast<int>(hw > 0 ? hw : 2);
  ro.sweep_threads = o.threads;  // 0: balanced sweeps
  ro.quiet = o.quiet;
  ro.progress = !o.quiet && isatty(STDERR_FILENO);
  ro.resume = o.resume;
  const bool hashes = !o.write_hashes.empty() || !o.add_hashes.empty();
  if (!o.baseline_dir.empty() && !hashes)
    throw std::runtime_error("render: --baseline-dir needs --write-hashes or --add-hashes (the images go with a library)");
  ro.record_stack = hashes;
  if (o.bench)
    ro.on_animation = [&](const render::AnimationPlan& plan, const render::AnimationStats& s) {
      print_bench(spec, plan, s, ro.threads);
    };
  const SceneRender r = render_scene_outputs(spec, o.out, ro);
  if (!hashes) return;
  // --write-hashes / --add-hashes: every animation and figure PNG rendered, hashed into a library.
  const std::string& path = o.write_hashes.empty() ? o.add_hashes : o.write_hashes;
  hash::Library lib = o.write_hashes.empty() && std::filesystem::exists(path) ? hash::load_library(path) : hash::Library{};
  lib.stack = r.stack;
  for (const hash::RenderedHash& h : hash_rendered(r.files, o.out)) hash::add_baseline(lib, h, r.stack.label());
  hash::save_library(path, lib);
  if (!o.quiet) std::fprintf(stderr, "cardan: %zu file(s) hashed into %s\n", r.files.size(), path.c_str());
  if (o.baseline_dir.empty()) return;
  // --add-hashes keeps the images there: the first machine's renders stay the pixel baselines.
  const std::size_t n = copy_baseline_images(r.files, o.out, o.baseline_dir, !o.add_hashes.empty());
  if (!o.quiet) std::fprintf(stderr, "cardan: %zu baseline image(s) written to %s\n", n, o.baseline_dir.c_str());
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderCommand>();
  CLI::App* cmd = app.add_subcommand("render", "Render every output of a scene: animations to PNG frames, figures to PNGs (off-screen)");
  cmd->footer(
      "Frame i of an output shows the state at exactly t_start + i / fps and goes to\n"
      "<out>/<scene>/<output>/frame_<i, 6 digits>.png; the bytes are the same for any --threads.\n"
      "Example:\n"
      "  cardan render scenes/double.toml --only swing --set 'output[0].fps=60'\n"
      "  cardan render scenes/double.toml --bench --quiet");
  cmd->add_option("scene", o->scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Output root folder (default out)");
  cmd->add_option("--only", o->only, "Render only the output of this name");
  cmd->add_option("--threads", o->threads, "PNG encoding threads (default: the number of cores)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--set", o->overrides, "Override a scene value: KEY=VALUE, KEY a toml path, VALUE a TOML literal");
  cmd->add_flag("-q,--quiet", o->quiet, "Print nothing but errors (and --bench figures)");
  auto* wh = cmd->add_option("--write-hashes", o->write_hashes,
                              "Also draw the figure outputs and write every PNG's SHA-256 and phash to this hash library (for `cardan check`)");
  cmd->add_option("--add-hashes", o->add_hashes, "As --write-hashes, adding alternate baselines to an existing library")
      ->excludes(wh);
  cmd->add_option("--baseline-dir", o->baseline_dir,
                  "With --write-hashes: also copy every PNG to this folder as the baseline images of `cardan check "
                  "--baseline-dir` (with --add-hashes: only those it lacks)");
  cmd->add_flag("--resume", o->resume,
                "Continue an interrupted render: keep the frames already written (each decoded to check it), "
                "remove stale temporaries, render only the missing ones (same bytes as one uninterrupted run)");
  cmd->add_flag("--bench", o->bench, "Print frames per second and the split render / read-back / encode");
  cmd->callback([o] { run_render(*o); });
}

}  // namespace cardan::app
