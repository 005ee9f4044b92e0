#include "output/scene_outputs.hpp"

#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>

#include "output/figure_file.hpp"
#include "output/png_sequence.hpp"
#include "plot/figure_output.hpp"
#include "plot/gl_plot.hpp"
#include "plot/overlay.hpp"
#include "runs/runs.hpp"
#include "scene/canonical.hpp"

namespace cardan::output {

namespace {

bool selected(const OutputSpec& o, const SceneRenderOptions& options) {
  if (!options.only.empty() && o.name != options.only) return false;
  if (options.figures_only && o.kind != OutputKind::figure) return false;
  // workprecision figures are drawn by `cardan bench`, which measures the methods.
  return !(o.kind == OutputKind::figure && o.figure.kind == FigureKind::workprecision && options.only.empty());
}

// The grids an animation reads: its frames and its overlay panels' samples.
void declare_animation(const SceneSpec& scene, const OutputSpec& o, runs::RunPlan& plan) {
  plan.want_grid(plan.scene, render::animation_frame_times(o.animation));
  for (runs::Grid& g : plot::AnimationOverlay::grids(scene, o))
    if (!g.empty()) plan.want_grid(plan.scene, std::move(g));
}

}  // namespace

runs::RunPlan scene_run_plan(const SceneSpec& spec) {
  runs::RunPlan plan;
  for (const OutputSpec& o : spec.outputs) {
    if (o.kind == OutputKind::animation) declare_animation(spec, o, plan);
    else if (o.figure.kind != FigureKind::workprecision) plot::declare_figure(spec, o, plan);
  }
  return plan;
}

SceneRender render_scene(const SceneSpec& spec, const std::filesystem::path& out_root, const SceneRenderOptions& options) {
  std::vector<const OutputSpec*> chosen;
  for (const OutputSpec& o : spec.outputs)
    if (selected(o, options)) chosen.push_back(&o);
  if (chosen.empty()) {
    if (!options.only.empty()) {
      const OutputSpec* o = spec.output(options.only);
      if (o && options.figures_only)
        throw std::runtime_error(spec.file.string() + ": output \"" + options.only + "\" is an animation, not a figure");
      std::string names;
      for (const OutputSpec& out : spec.outputs) names += (names.empty() ? "" : ", ") + out.name;
      throw std::runtime_error(spec.file.string() + ": no output named \"" + options.only + "\" (outputs: " +
                               (names.empty() ? "none" : names) + ")");
    }
    throw std::runtime_error(spec.file.string() + (options.figures_only ? ": no figure [[output]] to draw"
                                                                        : ": no [[output]] to render"));
  }

  // One plan from every output of the scene (not only the chosen), so --only changes no bytes.
  runs::RunPlan plan = scene_run_plan(spec);
  for (const OutputSpec* o : chosen)
    if (o->kind == OutputKind::figure && o->figure.kind == FigureKind::workprecision) plot::declare_figure(spec, *o, plan);

  // The GL context first: its limits decide whether the animations can be drawn at all.
  gl::Context context;
  SceneRender result;
  result.gl = context.info();
  for (const OutputSpec* o : chosen)
    if (o->kind == OutputKind::animation)
      render::check_animation_size(*o, context.info().max_renderbuffer_size, context.info().max_samples);

  const runs::SceneRuns scene_runs(spec);
  runs::RunOptions ro;
  ro.threads = options.sweep_threads;
  const runs::Results results = scene_runs.run(plan, ro);
  result.integrations = results.integrations;
  if (options.verbose) std::fprintf(stderr, "cardan: debug: %s: integrations: %d\n", spec.name.c_str(), results.integrations);
  if (results.scene) results.scene->rethrow();

  const io::Provenance provenance = scene_provenance(spec);
  std::optional<plot::GlPlotter> plotter;
  for (const OutputSpec* o : chosen) {
    io::Provenance p = provenance;
    p.set("output", o->name);
    if (o->kind == OutputKind::figure) {
      context.make_current();
      if (!plotter) plotter.emplace();
      const plot::Figure f = plot::build_figure(spec, *o, plot::figure_data(spec, *o, results));
      const std::filesystem::path png = out_root / spec.name / (o->name + ".png");
      write_figure_png(f, png, *plotter, p);
      result.files.push_back(png);
      if (!options.quiet) std::fprintf(stderr, "cardan: %s\n", png.string().c_str());
      continue;
    }
    const runs::Record& record = results.scene_record();
    const std::vector<double> times = render::animation_frame_times(o->animation);
    const std::vector<std::size_t> rows = record.rows(times);
    const render::FrameStates states = [&](std::size_t i) { return record.state(rows[i]); };
    context.make_current();
    const render::AnimationPlan aplan = render::plan_animation(spec, *o, *record.model, states);
    std::unique_ptr<plot::AnimationOverlay> overlay;
    if (!o->animation.overlays.empty()) overlay = std::make_unique<plot::AnimationOverlay>(spec, *o, record);
    context.make_current();
    PngSequenceOptions so;
    so.threads = options.threads;
    so.compression = o->animation.compression;
    so.resume = options.resume;
    so.force = options.force;
    const std::filesystem::path dir = out_root / spec.name / o->name;
    PngSequence sink(dir, o->animation.width, o->animation.height, static_cast<std::int64_t>(times.size()), p, times, so);
    render::RenderOptions rop;
    rop.progress = options.progress;
    if (overlay) rop.overlay = [&](std::int64_t frame, double) { overlay->draw(frame); };
    render::AnimationStats s = render::render_animation(aplan, states, sink, rop);
    s.renderer = context.info().renderer;
    const auto files = sink.files();
    result.files.insert(result.files.end(), files.begin(), files.end());
    if (!options.quiet) {
      if (options.resume)
        std::fprintf(stderr, "cardan: %s/%s: resumed, %lld complete frame(s) kept\n", spec.name.c_str(), o->name.c_str(),
                     static_cast<long long>(sink.kept()));
      const double fps = s.seconds > 0 ? static_cast<double>(s.frames) / s.seconds : 0.0;
      std::fprintf(stderr, "cardan: %s/%s: %lld frames %dx%d -> %s (%.2f s, %.1f fps)\n", spec.name.c_str(),
                   o->name.c_str(), static_cast<long long>(s.frames), o->animation.width, o->animation.height,
                   dir.string().c_str(), s.seconds, fps);
    }
    if (options.on_animation) options.on_animation(aplan, s, sink.encode_seconds(), sink.bytes());
  }
  return result;
}

}  // namespace cardan::output
