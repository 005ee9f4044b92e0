// The GL backend of the 2D plots: the only plot code that touches OpenGL. It draws a DrawList
// (layout.hpp) on the current context (gl/context.hpp) into an RGBA8 image:
// segments and points as instanced quads with analytic smooth edges, glyphs texel for texel
// from per-size atlases (gl/text.hpp, shared with the 3D labels). Drawing does not multisample:
// every edge is antialiased in its shader. Set CARDAN_PLOT_PROFILE=1 to print the time of each
// stage (with glFinish between them) to stderr.
#pragma once

#include <memory>

#include "image/png.hpp"
#include "plot/figure.hpp"
#include "plot/layout.hpp"

namespace cardan::gl {
class Context;
}

namespace cardan::plot {

class GlPlotter {
 public:
  // Compiles the plot_* shaders; a GL context must be current (throws gl::GlError otherwise).
  GlPlotter();
  ~GlPlotter();
  GlPlotter(const GlPlotter&) = delete;
  GlPlotter& operator=(const GlPlotter&) = delete;

  // Draws the list and reads it back, top row first. The FontCache that laid it out must be alive.
  image::Rgba8 draw(const DrawList& list);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Lays out and draws a figure. Uses `context` if given, else creates one for the call.
image::Rgba8 render_figure(const Figure& figure, gl::Context* context = nullptr);

// Same, and returns the layout (panel geometry) too, for tests and overlays.
image::Rgba8 render_figure(const Figure& figure, FigureLayout& layout, FontCache& fonts, gl::Context* context = nullptr);

}  // namespace cardan::plot
