// `cardan render`: every output of a scene: animations as PNG frame sequences (with their
// [[output.overlay]] panels), figure outputs as PNGs (plot/figure_data.hpp).
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "app/render_outputs.hpp"
#include "plot/figure_data.hpp"
#include "plot/figure_output.hpp"
#include "plot/overlay.hpp"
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
};

// --write-hashes / --add-hashes: every animation and figure PNG rendered, hashed into a library.
void render_with_hashes(const RenderCommand& o, const SceneSpec& spec) {
  SceneRenderOptions ro{o.only, o.threads > 0 ? o.threads : static_cast<int>(std::max(2u, std::thread::hardware_concurrency())),
                        o.threads, o.quiet};
  const SceneRender r = render_scene_outputs(spec, o.out, ro);
  const std::string& path = o.write_hashes.empty() ? o.add_hashes : o.write_hashes;
  hash::Library lib = o.write_hashes.empty() && std::filesystem::exists(path) ? hash::load_library(path) : hash::Library{};
  lib.stack = r.stack;
  for (const hash::RenderedHash& h : hash_rendered(r.files, o.out)) hash::add_baseline(lib, h, r.stack.label());
  hash::save_library(path, lib);
  if (!o.quiet) std::fprintf(stderr, "cardan: %zu file(s) hashed into %s\n", r.files.size(), path.c_str());
}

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

void run_render(const RenderCommand& o) {
  // A file size limit (RLIMIT_FSIZE) then fails the write with EFBIG, reported like a full disk,
  // instead of killing the process half-way through a frame.
  signal(SIGXFSZ, SIG_IGN);
  const SceneSpec spec = load_scene(o.scene, o.overrides);
  print_warnings(spec, o.quiet);
  if (!o.write_hashes.empty() || !o.add_hashes.empty()) return render_with_hashes(o, spec);
  std::vector<const OutputSpec*> chosen;
  bool figures = false;
  for (const OutputSpec& out : spec.outputs) {
    if (!o.only.empty() && out.name != o.only) continue;
    if (out.kind == "animation") chosen.push_back(&out);
    else if (plot::is_figure_kind(out.kind)) figures = true;
    else if (!o.only.empty())
      throw std::runtime_error(spec.file.string() + ": output \"" + o.only + "\" is of kind \"" + out.kind +
                               "\", neither \"animation\" nor a figure kind");
  }
  if (chosen.empty() && !figures) {
    if (!o.only.empty()) {
      std::string names;
      for (const OutputSpec& out : spec.outputs) names += (names.empty() ? "" : ", ") + out.name;
      throw std::runtime_error(spec.file.string() + ": no output named \"" + o.only + "\" (outputs: " +
                               (names.empty() ? "none" : names) + ")");
    }
    throw std::runtime_error(spec.file.string() + ": no [[output]] of kind \"animation\" or a figure kind to render");
  }
  // Figure keys are checked before anything is rendered, too.
  for (const OutputSpec& out : spec.outputs)
    if ((o.only.empty() || out.name == o.only) && plot::is_figure_kind(out.kind)) plot::figure_needs(spec, out);
  // Plan (validate, size-check, frame) every output before rendering any.
  std::vector<render::AnimationPlan> plans;
  for (const OutputSpec* out : chosen) plans.push_back(render::plan_animation(spec, *out, o.out));
  // Overlay panels: their keys read and their data integrated before the first frame.
  std::vector<std::unique_ptr<plot::AnimationOverlay>> overlays;
  for (std::size_t i = 0; i < plans.size(); ++i)
    overlays.push_back(plot::AnimationOverlay::wanted(*chosen[i])
                           ? std::make_unique<plot::AnimationOverlay>(spec, *chosen[i], plans[i].times,
                                                                      plans[i].spec.width, plans[i].spec.height)
                           : nullptr);

  render::RenderOptions options;
  const unsigned hw = std::thread::hardware_concurrency();
  options.threads = o.threads > 0 ? o.threads : static_cast<int>(hw > 0 ? hw : 2);
  options.progress = !o.quiet && isatty(STDERR_FILENO);
  options.resume = o.resume;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const render::AnimationPlan& plan = plans[i];
    options.overlay = {};
    if (plot::AnimationOverlay* ov = overlays[i].get())
      options.overlay = [ov](std::int64_t frame, double, image::Rgba8& pixels) { ov->draw(frame, pixels); };
    const render::AnimationStats s = render::render_animation(plan, options);
    if (o.resume && !o.quiet)
      std::fprintf(stderr, "cardan: %s/%s: resumed, %lld complete frame(s) kept\n", spec.name.c_str(),
                   plan.spec.name.c_str(), static_cast<long long>(s.kept));
    const double fps = s.seconds > 0 ? static_cast<double>(s.frames) / s.seconds : 0.0;
    if (!o.quiet)
      std::fprintf(stderr, "cardan: %s/%s: %lld frames %dx%d -> %s (%.2f s, %.1f fps)\n", spec.name.c_str(),
                   plan.spec.name.c_str(), static_cast<long long>(s.frames), plan.spec.width, plan.spec.height,
                   plan.dir.string().c_str(), s.seconds, fps);
    if (o.bench) {
      const double n = static_cast<double>(std::max<std::int64_t>(s.frames, 1));
      std::printf(
          "bench %s/%s: %dx%d, %dx MSAA, %lld frames in %.3f s = %.1f fps end to end (simulate, render, PNG written)\n"
          "  GL thread per frame: simulate %.2f ms, draw+finish %.2f ms, read-back %.2f ms, overlays %.2f ms, wait for a free buffer %.2f ms\n"
          "  PNG encode+write: %.2f ms per frame on one thread (%d encode threads)\n"
          "  CPU (all threads) %.2f ms per frame; load average at the end %.2f\n"
          "  %.1f KiB per frame, peak RSS %.0f MiB, renderer %s\n",
          spec.name.c_str(), plan.spec.name.c_str(), plan.spec.width, plan.spec.height, plan.spec.samples,
          static_cast<long long>(s.frames), s.seconds, fps, 1e3 * s.simulate / n, 1e3 * s.draw / n,
          1e3 * s.readback / n, 1e3 * s.overlay / n, 1e3 * s.wait / n, 1e3 * s.encode / n, options.threads, 1e3 * s.cpu / n, load_average(),
          static_cast<double>(s.bytes) / n / 1024.0, peak_rss_mib(), s.renderer.c_str());
    }
  }
  if (figures) {
    const auto files = plot::render_figure_outputs(spec, o.out, o.threads, o.only);  // 0: balanced sweeps
    if (!o.quiet)
      for (const auto& f : files) std::fprintf(stderr, "cardan: %s\n", f.string().c_str());
  }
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
  cmd->add_flag("--resume", o->resume,
                "Continue an interrupted render: keep the frames already written (each decoded to check it), "
                "remove stale temporaries, render only the missing ones (same bytes as one uninterrupted run)");
  cmd->add_flag("--bench", o->bench, "Print frames per second and the split render / read-back / encode");
  cmd->callback([o] { run_render(*o); });
}

}  // namespace cardan::app
