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
#include "render/gl_context.hpp"

namespace cardan::app {

SceneRender render_scene_outputs(const SceneSpec& spec, const std::filesystem::path& out_root,
                                 const SceneRenderOptions& options) {
  std::vector<const OutputSpec*> animations;
  bool figures = false;
  for (const OutputSpec& out : spec.outputs) {
    if (!options.only.empty() && out.name != options.only) continue;
    if (out.kind == "animation") animations.push_back(&out);
    else if (plot::is_figure_kind(out.kind)) figures = true;
  }
  if (animations.empty() && !figures)
    throw std::runtime_error(spec.file.string() + (options.only.empty()
                                                       ? ": no animation or figure [[output]] to render"
                                                       : ": no animation or figure output named \"" + options.only + "\""));
  SceneRender result;
  {
    // The stack is asked of a context of its own, so figure-only scenes record it too.
    gl::Context context;
    result.stack = hash::parse_render_stack(context.info().renderer, context.info().version, "");
    result.stack.cpu = hash::cpu_class_of_this_machine();
  }
  // Plan (validate, size-check) every animation before rendering any.
  std::vector<render::AnimationPlan> plans;
  for (const OutputSpec* out : animations) plans.push_back(render::plan_animation(spec, *out, out_root));
  // Overlay panels as cmd_render.cpp draws them (read and integrated before the first frame).
  std::vector<std::unique_ptr<plot::AnimationOverlay>> overlays;
  for (std::size_t i = 0; i < plans.size(); ++i)
    overlays.push_back(plot::AnimationOverlay::wanted(*animations[i])
                           ? std::make_unique<plot::AnimationOverlay>(spec, *animations[i], plans[i].times,
                                                                      plans[i].spec.width, plans[i].spec.height)
                           : nullptr);
  render::RenderOptions ro;
  ro.threads = options.threads;
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const render::AnimationPlan& plan = plans[k];
    ro.overlay = {};
    if (plot::AnimationOverlay* ov = overlays[k].get())
      ro.overlay = [ov](std::int64_t frame, double, image::Rgba8& pixels) { ov->draw(frame, pixels); };
    const render::AnimationStats s = render::render_animation(plan, ro);
    for (std::size_t i = 0; i < plan.times.size(); ++i) result.files.push_back(plan.dir / render::frame_name(std::int64_t(i)));
    if (!options.quiet)
      std::fprintf(stderr, "cardan: %s/%s: %lld frames -> %s\n", spec.name.c_str(), plan.spec.name.c_str(),
                   static_cast<long long>(s.frames), plan.dir.string().c_str());
  }
  if (figures) {
    const auto files = plot::render_figure_outputs(spec, out_root, options.sweep_threads, options.only);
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
