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

// A list-sized image kept on the GL between draws (a texture): what is drawn into it adds up,
// its colours premultiplied by their alpha as over a transparent background, and composited
// onto a framebuffer it gives what drawing the same commands there gives, to rounding. A GL
// context must be current, also when it is destroyed.
class PlotLayer {
 public:
  PlotLayer(int width, int height);   // transparent
  ~PlotLayer();
  PlotLayer(const PlotLayer&) = delete;
  PlotLayer& operator=(const PlotLayer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  // Transparent again.
  void clear();

 private:
  friend class GlPlotter;
  int width_, height_;
  unsigned fbo_ = 0, texture_ = 0;   // GL names
};

class GlPlotter {
 public:
  // Compiles the plot_* shaders; a GL context must be current (throws gl::GlError otherwise).
  GlPlotter();
  ~GlPlotter();
  GlPlotter(const GlPlotter&) = delete;
  GlPlotter& operator=(const GlPlotter&) = delete;

  // Draws the list and reads it back, top row first. The FontCache that laid it out must be alive.
  image::Rgba8 draw(const DrawList& list);

  // Draws the list onto the bound framebuffer, frame_height rows high, with the list's top-left
  // corner at (x0, y0) px from the frame's top-left: its background, then its commands, each
  // blended over what is there. Nothing outside the list's width x height changes. Leaves the
  // viewport on the list and blending off.
  void draw_onto(const DrawList& list, int x0, int y0, int frame_height);

  // Draws the list (its background if not transparent, then its commands) into `layer`, over
  // what it holds; the list is the layer's size. The bound framebuffer stays bound.
  void draw_into(PlotLayer& layer, const DrawList& list);

  // Composites `layer` onto the bound framebuffer, frame_height rows high, with its top-left
  // corner at (x0, y0) px from the frame's top-left (source over). Leaves blending off.
  void draw_layer_onto(const PlotLayer& layer, int x0, int y0, int frame_height);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The same list in fewer GL draws: each run of consecutive solid strokes drawn alike (width,
// colour, clip) becomes one stroke of NaN-separated pieces (one instanced draw, its segments in
// the same order), and every text moves to the end, those of one colour and direction merged
// into one layout (one draw per glyph atlas instead of one per label and atlas). The pixels are
// the same wherever no text overlaps a command drawn after it, as in a layout_figure panel: tick
// labels, axis labels and titles lie outside the plot area, legend names on their box. On
// llvmpipe every draw with new uniforms copies the whole fragment state (tens of KiB).
DrawList batch_draws(DrawList list);

// Lays out and draws a figure. Uses `context` if given, else creates one for the call.
image::Rgba8 render_figure(const Figure& figure, gl::Context* context = nullptr);

// Same, and returns the layout (panel geometry) too, for tests and overlays.
image::Rgba8 render_figure(const Figure& figure, FigureLayout& layout, FontCache& fonts, gl::Context* context = nullptr);

}  // namespace cardan::plot
