// Inset panels drawn over the frames of an animation output, from [[output.overlay]] tables:
//
//   [[output.overlay]]
//   kind = "phase"          # "phase" | "poincare" | "timeseries" | "text"
//   x = "theta2"            # phase, poincare (default: the last link's theta, phi)
//   y = "phi2"
//   components = ["phi2"]   # timeseries (default: the last link's phi and theta)
//   corner = "upper_right"  # upper_left | upper_right | lower_left | lower_right
//   position = [0.6, 0.05]  # the panel's top-left corner as fractions of the frame (overrides corner)
//   size = [0.3, 0.3]       # fractions of the frame's width, height (text: height from the font)
//   margin = 0.015          # from the frame's edge, a fraction of its height
//   window = 20.0           # s of history shown (phase, timeseries); default: all since t = 0
//                           # for phase, 20 s for timeseries
//   dt = 0.02               # s between trace samples (default simulation.sample_dt; the frame
//                           # times are samples too; the smallest dt of the panels is used)
//   x_min, x_max, y_min, y_max   # fixed limits (default: the data over the whole animation)
//   wrap = false            # angles wrapped to (-pi, pi]
//   title = "..."           # markup above the plot (not for text)
//   opacity = 0.85          # of the panel's white background
//   font_size = 7           # pt; the panel's dpi is 96 at 720 rows and scales with the frame
//
// phase: the trace (t - window, t] with the current point marked; poincare: the strobe points
// t_n = (phase + n) T <= t (n >= the [poincare] transient, phase and transient from [poincare] when
// the scene has one) with the latest marked; timeseries: the components over the window with the
// current values marked; text: t, k, omega and the Jacobi integral h of the current state.
//
// The data come from the animation's own run (src/runs): it stops on the frame times, on the
// trace grid before the first frame and on the strobe times, so the marker and h are the state
// the 3D frame shows, by construction. The panels are drawn by GlPlotter::draw_onto straight
// onto the frame's resolved framebuffer, before it is read back, on the renderer's context:
// the GL blends each stroke, point and glyph over the frame (llvmpipe's fixed-point arithmetic:
// the same bytes on every run and for any number of encoding threads). A panel whose series only
// grows (a phase trace with no window, the strobe points) keeps its background and the final
// part of the series in a layer on the GL and draws only what is new over it, so its cost does
// not grow with the run; the layer is rebuilt when an earlier frame is asked for, and a frame's
// bytes do not depend on which frames came before. CARDAN_OVERLAY_PROFILE=1 prints each frame's
// times per panel (waiting for the GL around each, so slower).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>

#include "image/png.hpp"
#include "runs/runs.hpp"
#include "scene/spec.hpp"

namespace cardan::plot {

class AnimationOverlay {
 public:
  // The times the panels read besides the frames: the trace grid before the first frame (phase,
  // timeseries) and the strobe times up to the last frame (poincare).
  static std::vector<runs::Grid> grids(const SceneSpec& scene, const OutputSpec& output);

  // Takes the panels' data from the animation's record (which stopped on the frame times and
  // on grids()). Its GL objects live on the context current now (the renderer's), which must be
  // current whenever it draws or is destroyed.
  AnimationOverlay(const SceneSpec& scene, const OutputSpec& output, const runs::Record& record);
  ~AnimationOverlay();
  AnimationOverlay(const AnimationOverlay&) = delete;
  AnimationOverlay& operator=(const AnimationOverlay&) = delete;

  // Draws every panel for frame i (at frame_times[i]) onto the bound framebuffer, the animation's
  // width x height (render::FrameOverlay). Leaves blending off and the viewport on the last panel.
  void draw(std::int64_t frame);

  // The same onto an image (width x height, bottom row first as frames are read back): uploaded,
  // drawn on and read back through a framebuffer of the overlay's own.
  void draw(std::int64_t frame, image::Rgba8& pixels);

  // Where panel k lands in the frame, px: x0, y0 (top-left), width, height.
  std::array<int, 4> panel_rect(std::size_t k) const;
  std::size_t panels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cardan::plot
