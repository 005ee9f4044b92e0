// Figure -> DrawList: limits, ticks, margins from measured text, data mapped to pixels.
// The DrawList is plain data in pixels (origin top-left, y down, pixel i spans [i, i+1));
// gl_plot.hpp is the only code that turns it into GL calls.
#pragma once

#include <cstdint>
#include <optional>
#include <variant>
#include <vector>

#include "plot/figure.hpp"
#include "text/text.hpp"

namespace cardan::plot {

struct Rect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;   // px, x0 < x1, y0 < y1 (top < bottom)
};

struct FillCmd {
  Rect rect;
  Color color;
};

// A polyline; a NaN x starts a new piece. Round joins and caps.
struct StrokeCmd {
  std::vector<float> xy;              // px, interleaved x, y
  float width = 1;                    // px
  Color color;
  std::vector<float> dash;            // px, on/off; empty: solid
  std::optional<Rect> clip;
};

// Filled round points.
struct MarkersCmd {
  std::vector<float> xy;              // px centres, interleaved
  float diameter = 2;                 // px
  Color color;
  std::optional<Rect> clip;
};

// Laid-out text. Horizontal: glyph (gx, gy) of the layout is at (x + gx, y + gy). Vertical (read
// bottom to top, as a y-axis label): at (x + gy, y - gx).
struct TextCmd {
  TextLayout layout;
  int x = 0, y = 0;                   // origin (pen start on the baseline), px
  bool vertical = false;
  Color color;
};

// Pixels placed one for one at (x, y), the top-left corner: width * height RGBA8, top row first,
// sRGB with straight alpha (blended over what is below), e.g. a heat map at the figure's pixels;
// or, with a draw size, stretched over draw_width x draw_height px, each pixel the texel under
// its centre (nearest, no smoothing), e.g. a heat map of one texel per cell.
struct ImageCmd {
  int x = 0, y = 0;
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  int draw_width = 0, draw_height = 0;   // px covered; 0: width, height (one for one)
  int shown_width() const { return draw_width > 0 ? draw_width : width; }
  int shown_height() const { return draw_height > 0 ? draw_height : height; }
};

using DrawCmd = std::variant<FillCmd, StrokeCmd, MarkersCmd, TextCmd, ImageCmd>;

struct DrawList {
  int width = 0, height = 0;
  Color background{1, 1, 1, 1};
  std::vector<DrawCmd> commands;      // drawn in order
};

// Where a panel ended up: its plot rectangle, limits and ticks, for mapping data to pixels.
struct PanelGeometry {
  Rect plot;                          // plot area, px (the frame is drawn on its border)
  Limits x, y;
  Scale x_scale = Scale::linear, y_scale = Scale::linear;
  std::vector<Tick> x_ticks, y_ticks;
  bool x_labels = true, y_labels = true;   // tick labels drawn
  // Data -> pixel (pixel centre coordinates: a value mapping to 10.5 lies in pixel 10).
  double px(double x) const;
  double py(double y) const;
};

struct FigureLayout {
  DrawList draw;
  std::vector<PanelGeometry> panels;
  double px_per_pt = 1;
};

// Lays out a figure. Glyphs are rasterised into `fonts`, which must outlive the DrawList.
// Throws std::invalid_argument for an inconsistent figure (more panels than grid cells, x/y of
// different lengths, fixed min >= max, a log axis with fixed limits <= 0, a heat map whose
// edges are not ascending or whose colours are not one per cell, a colour bar without colours).
FigureLayout layout_figure(const Figure& figure, FontCache& fonts);

}  // namespace cardan::plot
