// Animation outputs: the states of a run at the frame times -> poses -> draw list -> GL ->
// read-back -> a frame sink (PNG sequence, video: src/output). The keys are in docs/scenes.md.
//
// Frame i shows the state at exactly t_i = t_start + i / fps (the run stops on each t_i), for
// i = 0 .. n-1 with n = floor((t_end - t_start) fps) + 1, so t_end itself is the last frame when
// it falls on the grid.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "image/png.hpp"
#include "model/model.hpp"
#include "render/camera.hpp"
#include "render/draw_list.hpp"
#include "render/frame_sink.hpp"
#include "scene/spec.hpp"

namespace cardan::render {

// The state of frame i (x = (q, q')).
using FrameStates = std::function<std::span<const double>(std::size_t frame)>;

// Everything decided before the first frame: frame times, style, camera, floor.
struct AnimationPlan {
  std::string scene_name, name;     // out/<scene>/<name>
  const AnimationSpec* spec = nullptr;
  const Model* model = nullptr;
  std::vector<double> times;        // s, one per frame
  Style style;
  Camera camera;
  Bounds box;                       // what the camera frames
  Floor floor;
};

// The frame times of an animation output.
std::vector<double> animation_frame_times(const AnimationSpec& spec);

// Bytes a render of this size holds at once with `slots` frames in the sinks (an estimate that
// errs high: multisampled colour and depth, the saved background samples when the floor is
// drawn, the resolve target, the read-back, the sinks' frames, GL slack).
std::uint64_t animation_memory_bytes(int width, int height, int samples, int slots, bool floor = true);

// The frames an animation's sinks hold at once (PNG writing on `png_threads`, its videos).
int animation_sink_buffers(const AnimationSpec& animation, int png_threads);

// Refuses (std::runtime_error naming the output's position and key, with a size that would fit)
// what the GL or the memory budget (io::memory_budget) cannot hold, before any buffer or folder
// exists; `max_renderbuffer` and `max_samples` are the GL's limits (0: not known).
void check_animation_size(const OutputSpec& output, int max_renderbuffer, int max_samples, int png_threads = 2);

// Styles and frames the camera from the frame states (framing "run" fits what the chain sweeps).
AnimationPlan plan_animation(const SceneSpec& scene, const OutputSpec& output, const Model& model,
                             const FrameStates& states);

// Draws onto frame i (time t) on the GL, after the 3D frame is resolved and before it is read
// back: the bound framebuffer is the resolved frame (plan width x height px, GL's rows bottom up),
// the viewport the whole frame. The plot layer's inset panels (plot/overlay.hpp).
using FrameOverlay = std::function<void(std::int64_t frame, double t)>;

struct RenderOptions {
  bool progress = false;            // a progress line on stderr
  FrameOverlay overlay;             // empty: none
};

struct AnimationStats {
  std::int64_t frames = 0;          // drawn
  std::int64_t kept = 0;            // already in the sink (resume)
  double seconds = 0;               // wall time, end to end
  double draw = 0;                  // s building draw lists and issuing GL commands, to GL finish
  double readback = 0;              // s in glReadPixels
  double wait = 0;                  // s the renderer waited for a free frame buffer
  double overlay = 0;               // s laying out the overlay panels and issuing their GL commands
                                    // (llvmpipe rasterises them with the frame: that is in draw)
  double cpu = 0;                   // s of CPU time of the whole process (every thread, llvmpipe's too)
  std::string renderer;             // GL_RENDERER and the backend: "llvmpipe (...) on egl-surfaceless"
};

// Renders every frame the sink does not have yet into the sink (on the current GL context).
AnimationStats render_animation(const AnimationPlan& plan, const FrameStates& states, FrameSink& sink,
                                const RenderOptions& options);

}  // namespace cardan::render
