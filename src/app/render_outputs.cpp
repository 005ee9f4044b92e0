// render_outputs.hpp: animations through render::plan_animation / render_animation, figures
// through plot::render_figure_outputs, then the hashes of every file written.
#include "app/render_outputs.hpp"

#include <cstdio>
#include <memory>
#include <stdexcept>

#include "hash/hash_file.hpp"
#include "plot/figure_data.hpp"
#include "plot/figure_output.hpp"
#include "plot/overlay.hpp"
#include "render/animation.hpp"
#include "gl/context.hpp"

namespace cardan::app {

SceneRender render_scene_outputs(const SceneSpec& spec, const std::filesystem::path& out_root,
                                 const SceneRenderOptions& options) {
  const std::string& only = options.only;
  std::vector<const OutputSpec*> animations;
  bool figures = false;
  for (const OutputSpec& out : spec.outputs) {
    if (!only.empty() && out.name != only) continue;
    if (out.kind == "animation") animations.push_back(&out);
    else if (plot::is_figure_kind(out.kind)) figures = true;
    else if (!only.empty())
      throw std::runtime_error(spec.file.string() + ": output \"" + only + "\" is of kind \"" + out.kind +
                               "\", neither \"animation\" nor a figure kind");
  }
  if (animations.empty() && !figures) {
    if (!only.empty()) {
      std::string names;
      for (const OutputSpec& out : spec.outputs) names += (names.empty() ? "" : ", ") + out.name;
      throw std::runtime_error(spec.file.string() + ": no output named \"" + only + "\" (outputs: " +
                               (names.empty() ? "none" : names) + ")");
    }
    throw std::runtime_error(spec.file.string() + ": no [[output]] of kind \"animation\" or a figure kind to render");
  }
  // Figure keys are checked before anything is rendered, too.
  for (const OutputSpec& out : spec.outputs)
    if ((only.empty() || out.name == only) && plot::is_figure_kind(out.kind)) plot::figure_needs(spec, out);
  SceneRender result;
  if (options.record_stack) {
    // The stack is asked of a context of its own, so figure-only scenes record it too.
    gl::Context context;
    result.stack = hash::parse_render_stack(context.info().renderer, context.info().version, "");
    result.stack.cpu = hash::cpu_class_of_this_machine();
    result.stack.backend = context.info().backend;
  }
  // Plan (validate, size-check, frame) every animation before rendering any.
  std::vector<render::AnimationPlan> plans;
  for (const OutputSpec* out : animations) plans.push_back(render::plan_animation(spec, *out, out_root));
  // Overlay panels: their keys read and their data integrated before the first frame.
  std::vector<std::unique_ptr<plot::AnimationOverlay>> overlays;
  for (std::size_t i = 0; i < plans.size(); ++i)
    overlays.push_back(plot::AnimationOverlay::wanted(*animations[i])
                           ? std::make_unique<plot::AnimationOverlay>(spec, *animations[i], plans[i].times,
                                                                      plans[i].spec.width, plans[i].spec.height)
                           : nullptr);
  render::RenderOptions ro;
  ro.threads = options.threads;
  ro.progress = options.progress;
  ro.resume = options.resume;
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const render::AnimationPlan& plan = plans[k];
    ro.overlay = {};
    if (plot::AnimationOverlay* ov = overlays[k].get())
      ro.overlay = [ov](std::int64_t frame, double, image::Rgba8& pixels) { ov->draw(frame, pixels); };
    const render::AnimationStats s = render::render_animation(plan, ro);
    for (std::size_t i = 0; i < plan.times.size(); ++i) result.files.push_back(plan.dir / render::frame_name(std::int64_t(i)));
    if (!options.quiet) {
      if (options.resume)
        std::fprintf(stderr, "cardan: %s/%s: resumed, %lld complete frame(s) kept\n", spec.name.c_str(),
                     plan.spec.name.c_str(), static_cast<long long>(s.kept));
      const double fps = s.seconds > 0 ? static_cast<double>(s.frames) / s.seconds : 0.0;
      std::fprintf(stderr, "cardan: %s/%s: %lld frames %dx%d -> %s (%.2f s, %.1f fps)\n", spec.name.c_str(),
                   plan.spec.name.c_str(), static_cast<long long>(s.frames), plan.spec.width, plan.spec.height,
                   plan.dir.string().c_str(), s.seconds, fps);
    }
    if (options.on_animation) options.on_animation(plan, s);
  }
  if (figures) {
    const auto files = plot::render_figure_outputs(spec, out_root, options.sweep_threads, only);
    if (!options.quiet)
      for (const auto& f : files) std::fprintf(stderr, "cardan: %s\n", f.string().c_str());
    result.files.insert(result.files.end(), files.begin(), files.end());
  }
  return result;
}

std::vector<hash::RenderedHash> hash_rendered(const std::vector<std::filesystem::path>& files,
                                              const std::filesystem::path& out_root) {
  std::vector<hash::RenderedHash> out;
  for (const auto& f : files) {
    const hash::FileHashes h = hash::hash_png_file(f, 16);
    out.push_back({std::filesystem::relative(f, out_root).generic_string(), h.sha256, h.phash});
  }
  return out;
}

}  // namespace cardan::app
