// `cardan render`: every output of a scene: animations as PNG frame sequences and videos (with
// their [[output.overlay]] panels), figure outputs as PNG, PDF and SVG (output/scene_outputs.hpp).
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/render_hashes.hpp"
#include "io/system.hpp"
#include "output/scene_outputs.hpp"
#include "scene/canonical.hpp"

namespace cardan::app {

namespace {

struct RenderCommand {
  SceneArgs scene;
  std::string out = "out";
  std::string only;
  bool bench = false;
  bool resume = false, force = false;
  std::string write_hashes, add_hashes;  // hash library to write / to add alternate baselines to
  std::string baseline_dir;              // with either: where the rendered PNGs are copied as baseline images
};

struct BenchLine {
  std::string name;
  std::string sinks;          // "PNG", "mp4", "PNG + mp4", ...
  int width = 0, height = 0, samples = 0;
  render::AnimationStats s;
  double encode = 0;
  std::uint64_t bytes = 0;
};

// --bench: frames per second end to end (load, integrate, render, PNG written) and where a frame's time goes.
// A scene of several animations renders them one after another: end to end counts all their
// frames (`all`) over the scene's wall time, and "this animation" the output's own.
void print_bench(const SceneSpec& spec, const BenchLine& b, std::int64_t all, double wall, double cpu, int integrations,
                 int threads) {
  const auto& s = b.s;
  const double n = static_cast<double>(std::max<std::int64_t>(s.frames, 1));
  const std::string of_all = all == s.frames ? "" : " (" + std::to_string(all) + " frames of every animation)";
  std::printf(
      "bench %s/%s: %dx%d, %dx MSAA, %lld frames, %d integration(s); %.3f s = %.1f fps end to end%s (load, simulate, render, %s written)\n"
      "  GL thread per frame: draw+finish %.2f ms, read-back %.2f ms, overlays %.2f ms, wait for a free buffer %.2f ms\n"
      "  this animation: %.3f s = %.1f fps (render to files complete)\n"
      "  %s encode+write: %.2f ms per frame, summed over the sinks' workers (PNG on %d threads, a video on one)\n"
      "  CPU (all threads) %.2f ms per frame end to end%s; load average at the end %.2f\n"
      "  %.1f KiB per frame, peak RSS %.0f MiB, renderer %s\n",
      spec.name.c_str(), b.name.c_str(), b.width, b.height, b.samples, static_cast<long long>(s.frames), integrations,
      wall, wall > 0 ? static_cast<double>(all) / wall : 0.0, of_all.c_str(), b.sinks.c_str(), 1e3 * s.draw / n,
      1e3 * s.readback / n, 1e3 * s.overlay / n, 1e3 * s.wait / n, s.seconds,
      s.seconds > 0 ? static_cast<double>(s.frames) / s.seconds : 0.0, b.sinks.c_str(), 1e3 * b.encode / n, threads,
      1e3 * cpu / static_cast<double>(std::max<std::int64_t>(all, 1)), all == s.frames ? "" : " (every animation's)", io::load_average(),
      static_cast<double>(b.bytes) / n / 1024.0, io::peak_rss_mib(), s.renderer.c_str());
}

void run_render(const RenderCommand& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = io::process_cpu_seconds();
  // A file size limit (RLIMIT_FSIZE) then fails the write with EFBIG, reported like a full disk,
  // instead of killing the process half-way through a frame.
  signal(SIGXFSZ, SIG_IGN);
  const bool hashes = !o.write_hashes.empty() || !o.add_hashes.empty();
  if (!o.baseline_dir.empty() && !hashes)
    throw UsageError("--baseline-dir needs --write-hashes or --add-hashes (the images go with a library)");
  if (o.force && !o.resume) throw UsageError("--force only means something with --resume");
  const SceneSpec spec = load(o.scene);
  output::SceneRenderOptions ro;
  ro.only = o.only;
  ro.threads = o.scene.threads > 0 ? o.scene.threads : cores();
  ro.sweep_threads = o.scene.threads;  // 0: balanced sweeps
  ro.quiet = o.scene.quiet || o.bench;
  ro.verbose = o.scene.verbose;
  ro.progress = show_progress(o.scene.quiet || o.bench);
  ro.resume = o.resume;
  ro.force = o.force;
  std::vector<BenchLine> benches;
  if (o.bench)
    ro.on_animation = [&](const render::AnimationPlan& plan, const render::AnimationStats& s, double encode,
                          std::uint64_t bytes) {
      std::string sinks = plan.spec->png_frames ? "PNG" : "";
      for (VideoType v : plan.spec->videos) sinks += (sinks.empty() ? "" : " + ") + std::string(name_of(v, video_type_names));
      benches.push_back({plan.name, sinks, plan.spec->width, plan.spec->height, plan.spec->samples, s, encode, bytes});
    };
  std::vector<std::pair<std::filesystem::path, double>> figure_files;
  if (o.bench) ro.on_figure_file = [&](const std::filesystem::path& file, double s) { figure_files.emplace_back(file, s); };
  const output::SceneRender r = output::render_scene(spec, o.out, ro);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::int64_t all = 0;
  for (const BenchLine& b : benches) all += b.s.frames;
  for (const BenchLine& b : benches)
    print_bench(spec, b, all, wall, io::process_cpu_seconds() - cpu0, r.integrations, ro.threads);
  for (const auto& [file, s] : figure_files) {
    std::error_code ec;
    std::printf("bench figure %s: %.2f MiB written in %.3f s (the layout, shared by its formats, not counted)\n",
                file.string().c_str(), static_cast<double>(std::filesystem::file_size(file, ec)) / (1024.0 * 1024.0), s);
  }
  if (!hashes) return;
  // --write-hashes / --add-hashes: every animation and figure PNG rendered, hashed into a library
  // (videos, PDFs and SVGs are not: check compares PNGs).
  const std::string& path = o.write_hashes.empty() ? o.add_hashes : o.write_hashes;
  hash::Library lib = o.write_hashes.empty() && std::filesystem::exists(path) ? hash::load_library(path) : hash::Library{};
  lib.stack = render_stack(r.gl);
  lib.provenance = scene_provenance(spec);
  for (const hash::RenderedHash& h : hash_rendered(r.files, o.out)) hash::add_baseline(lib, h, lib.stack.label());
  hash::save_library(path, lib);
  if (!o.scene.quiet) {
    std::fprintf(stderr, "cardan: %zu file(s) hashed into %s\n", r.files.size(), path.c_str());
    if (!r.others.empty())
      std::fprintf(stderr, "cardan: note: %zu video, PDF or SVG file(s) not hashed (hash libraries hold PNGs only), e.g. %s\n",
                   r.others.size(), r.others.front().string().c_str());
  }
  if (o.baseline_dir.empty()) return;
  // --add-hashes keeps the images there: the first machine's renders stay the pixel baselines.
  const std::size_t n = copy_baseline_images(r.files, o.out, o.baseline_dir, !o.add_hashes.empty());
  if (!o.scene.quiet) std::fprintf(stderr, "cardan: %zu baseline image(s) written to %s\n", n, o.baseline_dir.c_str());
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderCommand>();
  CLI::App* cmd = app.add_subcommand("render", "Render every output of a scene: animations to PNG frames and videos, figures to PNG, PDF, SVG (off-screen)");
  cmd->footer(
      "Frame i of an output shows the state at exactly t_start + i / fps and goes to\n"
      "<out>/<scene>/<output>/frame_<i, 6 digits>.png; the bytes are the same for any --threads.\n"
      "An animation with video = \"mp4\" (\"webm\", \"gif\", or a list) also writes <out>/<scene>/<output>.mp4\n"
      "(frames = false: the video only); a figure with format = \"pdf\" (\"svg\", \"png\", or a list) writes\n"
      "<out>/<scene>/<output>.pdf. --resume keeps PNG frames; a video is always written again, whole.\n"
      "Example:\n"
      "  cardan render scenes/double.toml --only swing --set 'output[0].fps=60'\n"
      "  cardan render scenes/double.toml --bench --quiet");
  add_scene_args(cmd, o->scene);
  cmd->add_option("--out", o->out, "Output root folder (default out)");
  cmd->add_option("--only", o->only, "Render only the output of this name");
  add_threads(cmd, o->scene.threads, "PNG encoding threads (default: the number of cores), and sweep workers "
                                     "(a video encodes on one thread of its own and 2 encoder threads, whatever this says)");
  auto* wh = cmd->add_option("--write-hashes", o->write_hashes,
                             "Also write every PNG's SHA-256 and phash to this hash library (for `cardan check`; videos, "
                             "PDFs and SVGs are not hashed)");
  cmd->add_option("--add-hashes", o->add_hashes, "As --write-hashes, adding alternate baselines to an existing library")
      ->excludes(wh);
  cmd->add_option("--baseline-dir", o->baseline_dir,
                  "With --write-hashes: also copy every PNG to this folder as the baseline images of `cardan check "
                  "--baseline-dir` (with --add-hashes: only those it lacks)");
  cmd->add_flag("--resume", o->resume,
                "Continue an interrupted render: keep the complete frames of the same scene and cardan build, "
                "render only the missing ones (same bytes as one uninterrupted run); frames of another scene stop it. "
                "A video is always rendered and written again, whole");
  cmd->add_flag("--force", o->force, "With --resume: render frames of another scene or build again instead of stopping");
  cmd->add_flag("--bench", o->bench, "Print frames per second end to end and the split render / read-back / encode");
  cmd->callback([o] { run_render(*o); });
}

}  // namespace cardan::app
