// Animation outputs: (at each frame time) poses -> draw list -> GL -> overlays (on the GL) ->
// read-back -> the frame sink, which writes on threads of its own while the next frames render.
#include "render/animation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "integrate/time_grid.hpp"
#include "io/format.hpp"
#include "io/system.hpp"
#include "render/renderer.hpp"

namespace cardan::render {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

std::vector<double> animation_frame_times(const AnimationSpec& a) { return frame_times(a.t_start, a.fps, a.frames()); }

std::uint64_t animation_memory_bytes(int width, int height, int samples, int slots, bool floor) {
  const std::uint64_t px = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
  const auto n = static_cast<std::uint64_t>(samples);
  // 4 bytes a pixel for: colour and depth per sample, the saved background samples (floor), the
  // resolve target, the read-back, the sinks' buffers; and room for llvmpipe's own state.
  return 4 * px * (2 * n + (floor ? n : 0) + 2 + static_cast<std::uint64_t>(slots)) + (64ull << 20);
}

int animation_sink_buffers(const AnimationSpec& a, int png_threads) {
  // A PNG sequence keeps a frame per encoding thread and two queued; a video three.
  return (a.png_frames ? std::max(1, png_threads) + 2 : 0) + 3 * static_cast<int>(a.videos.size());
}

void check_animation_size(const OutputSpec& output, int max_renderbuffer, int max_samples, int png_threads) {
  const AnimationSpec& a = output.animation;
  const std::string at = output.where + ": " + output.key;
  const std::string size = std::to_string(a.width) + " x " + std::to_string(a.height);
  if (max_renderbuffer > 0 && std::max(a.width, a.height) > max_renderbuffer)
    throw std::runtime_error(at + "." + (a.width >= a.height ? "width" : "height") + ": " + size +
                             " is beyond this GL's largest render target (" + std::to_string(max_renderbuffer) +
                             " px per side, GL_MAX_RENDERBUFFER_SIZE)");
  if (max_samples > 0 && a.samples > max_samples)
    throw std::runtime_error(at + ".samples: " + std::to_string(a.samples) + " is more multisampling than this GL offers (" +
                             std::to_string(max_samples) + ", GL_MAX_SAMPLES)");
  const int slots = animation_sink_buffers(a, png_threads);
  const std::uint64_t need = animation_memory_bytes(a.width, a.height, a.samples, slots, a.floor);
  const io::MemoryBudget budget = io::memory_budget();
  if (budget.bytes == 0 || need <= budget.bytes) return;
  // Fewer samples, or a smaller frame of the same shape at one sample, that would fit.
  const std::uint64_t one = animation_memory_bytes(a.width, a.height, 1, slots, a.floor);
  const std::uint64_t fixed = animation_memory_bytes(0, 0, 1, slots, a.floor);
  const double shrink = std::sqrt(static_cast<double>(budget.bytes > fixed ? budget.bytes - fixed : 0) /
                                  static_cast<double>(one - fixed));
  const std::string fits =
      a.samples > 1 && one <= budget.bytes
          ? "lower samples (samples = 1 needs about " + io::mib_text(one) + ")"
          : "lower width and height (about " + std::to_string(static_cast<int>(a.width * shrink)) + " x " +
                std::to_string(static_cast<int>(a.height * shrink)) + " fits" + (a.samples > 1 ? " with samples = 1" : "") + ")";
  throw std::runtime_error(at + "." + (a.samples > 1 && one <= budget.bytes ? "samples" : "width, height") + ": " +
                           size + " px with samples = " + std::to_string(a.samples) + " needs about " +
                           io::mib_text(need) + " of frame buffers (4 bytes a pixel for each colour and depth sample" +
                           (a.floor ? ", the saved background" : "") + ", the resolve target, the read-back and " +
                           std::to_string(slots) + " frames the sinks hold), more than " + budget.why + ": " + fits);
}

AnimationPlan plan_animation(const SceneSpec& scene, const OutputSpec& output, const Model& model,
                             const FrameStates& states) {
  const AnimationSpec& a = output.animation;
  AnimationPlan plan;
  plan.scene_name = scene.name;
  plan.name = output.name;
  plan.spec = &a;
  plan.model = &model;
  plan.times = animation_frame_times(a);
  Style& style = plan.style;
  style.trail_seconds = a.trail;
  style.triads = a.triads;
  style.cross = a.cross;
  style.floor = a.floor;
  style.shadows = a.shadows;
  style.labels = a.labels;
  style.title = scene.name;
  resolve_style(model, style);

  const double r_max = *std::max_element(style.link_radius.begin(), style.link_radius.end());
  if (a.camera.framing == Framing::run) {
    // Frame what the chain actually sweeps over the frames.
    std::vector<LinkPose> poses;
    Bounds& b = plan.box;
    for (std::size_t i = 0; i < plan.times.size(); ++i) {
      link_poses(model, states(i).first(static_cast<std::size_t>(model.dofs())), plan.times[i], poses);
      for (const LinkPose& p : poses) {
        b.add(p.world_p_joint, 2.5 * r_max);
        b.add(p.world_p_end, 2.5 * r_max);
      }
    }
    // The shaft and its mount above the top joint.
    b.add(Eigen::Vector3d(0, 0, 0.10 * style.reach + 0.7 * style.link_radius[0]), 3.5 * style.link_radius[0]);
  } else {
    plan.box = reach_bounds(style);
  }
  plan.floor = floor_under(plan.box, style.reach);
  // Frame the floor under the chain too, so the shadows show (not for a fixed camera).
  if (style.floor) plan.box.add(Eigen::Vector3d(plan.floor.center.x(), plan.floor.center.y(), plan.floor.z));
  plan.camera = frame_camera(a.camera, plan.box, static_cast<double>(a.width) / a.height);
  return plan;
}

AnimationStats render_animation(const AnimationPlan& plan, const FrameStates& states, FrameSink& sink,
                                const RenderOptions& options) {
  const AnimationSpec& a = *plan.spec;
  const Model& model = *plan.model;
  AnimationStats stats;
  const auto t_begin = Clock::now();
  const double cpu_begin = io::process_cpu_seconds();

  Renderer renderer(a.width, a.height, a.samples);
  const int trail_points = static_cast<int>(std::lround(a.trail * a.fps)) + 1;
  Trails trails(model.links(), trail_points);
  std::vector<LinkPose> poses;
  DrawList list;
  const auto count = static_cast<std::int64_t>(plan.times.size());
  auto last_print = Clock::now();
  for (std::int64_t frame = 0; frame < count; ++frame) {
    const double t = plan.times[static_cast<std::size_t>(frame)];
    const auto t0 = Clock::now();
    link_poses(model, states(static_cast<std::size_t>(frame)).first(static_cast<std::size_t>(model.dofs())), t, poses);
    trails.push(poses);
    if (sink.has(frame)) {  // resume: the trail still needs every pose
      ++stats.kept;
      continue;
    }
    build_draw_list(model, poses, t, plan.style, plan.floor, a.trail > 0 ? &trails : nullptr, list);
    renderer.draw(list, plan.camera);
    // The panels go onto the resolved frame in the same GL pass: llvmpipe rasterises the 3D
    // frame while they are laid out, and they are read back with it.
    double overlay = 0;
    if (options.overlay) {
      const auto to = Clock::now();
      renderer.bind_resolved();
      options.overlay(frame, t);
      overlay = seconds_since(to);
    }
    renderer.finish();
    const auto t1 = Clock::now();
    image::Rgba8* buffer = sink.acquire();
    const auto t2 = Clock::now();
    renderer.read(buffer->pixels);
    const auto t3 = Clock::now();
    sink.submit(frame, buffer);
    ++stats.frames;
    stats.overlay += overlay;
    stats.draw += std::chrono::duration<double>(t1 - t0).count() - overlay;
    stats.wait += std::chrono::duration<double>(t2 - t1).count();
    stats.readback += std::chrono::duration<double>(t3 - t2).count();
    if (options.progress && (std::chrono::duration<double>(t3 - last_print).count() > 0.25 || frame + 1 == count)) {
      last_print = t3;
      const double el = seconds_since(t_begin);
      std::fprintf(stderr, "\r%s: frame %lld/%lld  %.1f fps ", plan.name.c_str(), static_cast<long long>(frame + 1),
                   static_cast<long long>(count), el > 0 ? static_cast<double>(stats.frames) / el : 0.0);
      std::fflush(stderr);
    }
  }
  sink.finish();
  if (options.progress) std::fputc('\n', stderr);
  stats.seconds = seconds_since(t_begin);
  stats.cpu = io::process_cpu_seconds() - cpu_begin;
  return stats;
}

}  // namespace cardan::render
