// Animation outputs: `kind = "animation"` entries of a scene rendered to PNG frame sequences.
//
//   [[output]]
//   name = "swing"
//   kind = "animation"
//   width = 1280          # pixels (1 .. 16384)
//   height = 720
//   fps = 30              # frames per second of scene time
//   t_start = 0.0         # s, >= 0 (the initial state is at t = 0)
//   t_end = 20.0          # s, default simulation.t_end
//   samples = 4           # multisampling (1, 2 or 4 on llvmpipe)
//   trail = 1.5           # s of fading trail behind each link end; 0: none
//   triads = true         # each link's frame at its joint
//   cross = true          # the Cardan cross at each joint
//   floor = true          # the floor grid (and its soft shadows)
//   shadows = true
//   labels = true         # the time and the scene name in the top-left corner
//   compression = 1       # zlib level of the PNG files, 0..9
//
// Frame i shows the state at exactly t_i = t_start + i / fps (the integrator stops on each t_i),
// for i = 0 .. n-1 with n = floor((t_end - t_start) fps) + 1, so t_end itself is the last frame
// when it falls on the grid. Frame i is written to <out>/<scene>/<name>/frame_<i, 6 digits>.png.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "image/png.hpp"
#include "model/model.hpp"
#include "render/camera.hpp"
#include "render/draw_list.hpp"
#include "scene/spec.hpp"

namespace cardan::render {

struct AnimationSpec {
  std::string name;
  int width = 1280, height = 720;   // pixels
  double fps = 30;                  // frames per second of scene time
  double t_start = 0, t_end = 10;   // s
  int samples = 4;
  int compression = 1;              // zlib level
  Style style;                      // triads, cross, floor, shadows, labels, trail
};

// Reads an animation [[output]] (and the scene's [camera]); SceneError names file, line, key.
AnimationSpec read_animation(const SceneSpec& scene, const OutputSpec& output);

// Everything decided before the first frame: frame times, camera, floor, where files go.
struct AnimationPlan {
  AnimationSpec spec;
  Model model;
  IntegratorSpec integrator;
  std::vector<double> x0;           // state at t = 0
  std::vector<double> times;        // s, one per frame
  CameraSpec camera_spec;
  Camera camera;
  Bounds box;                       // what the camera frames
  Floor floor;
  std::filesystem::path dir;        // <out>/<scene>/<name>
};

// Checks the image size against the machine (throws before anything large is allocated),
// builds the frame times and frames the camera (framing "run" integrates the scene once).
AnimationPlan plan_animation(const SceneSpec& scene, const OutputSpec& output, const std::filesystem::path& out_root);

// Bytes a render of this size holds at once with `slots` frames in flight (an estimate that
// errs high: multisampled colour and depth, the resolve target, the frame buffers, GL slack).
std::uint64_t animation_memory_bytes(int width, int height, int samples, int slots);

// Drawn onto frame i (time t; pixels bottom row first, as read back) after read-back, on the GL thread: the
// plot layer's inset panels (plot/overlay.hpp, [[output.overlay]]). It may make a GL context of
// its own current; the renderer's is made current again afterwards.
using FrameOverlay = std::function<void(std::int64_t frame, double t, image::Rgba8& pixels)>;

struct RenderOptions {
  int threads = 2;                  // PNG encoding threads (>= 1)
  bool progress = false;            // a progress line on stderr
  FrameOverlay overlay;             // empty: none
  bool resume = false;              // keep complete frames already there (each decoded), drop *.tmp-*, render the rest
};

struct AnimationStats {
  std::int64_t frames = 0;
  double seconds = 0;               // wall time, end to end
  double simulate = 0;              // s in the integrator between frames
  double draw = 0;                  // s building draw lists and issuing GL commands, to GL finish
  double readback = 0;              // s in glReadPixels
  double encode = 0;                // s of PNG encoding and writing, summed over the workers
  double wait = 0;                  // s the renderer waited for a free frame buffer
  double overlay = 0;               // s drawing and blending the overlay panels
  double cpu = 0;                   // s of CPU time of the whole process (every thread, llvmpipe's too)
  std::uint64_t bytes = 0;          // PNG bytes written
  std::string renderer;             // GL_RENDERER
  std::int64_t kept = 0;            // frames kept from an earlier run (resume)
};

// Renders every frame of the plan; frames from an earlier, longer run beyond the last one are
// removed. Byte-identical output for any `threads`.
AnimationStats render_animation(const AnimationPlan& plan, const RenderOptions& options);

// The file name of frame i: frame_000000.png.
std::string frame_name(std::int64_t i);

}  // namespace cardan::render
