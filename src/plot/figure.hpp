// A figure as plain data: size, dpi, a grid of panels, each with axes, series, legend and a
// corner label. Nothing here draws; layout.hpp turns a Figure into a DrawList of pixels.
// Sizes of text, lines and points are in typographic points (1/72 inch) and scale with dpi,
// so a figure imports into a paper at its physical size with the fonts at the sizes given.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scene/color.hpp"
#include "scene/spec.hpp"
#include "text/text.hpp"
#include "plot/ticks.hpp"

namespace cardan::plot {

// The text layer's names the figures use (src/text).
using text::column_label;
using text::column_unit;
using text::FontCache;
using text::FontFace;
using text::GlyphAtlas;
using text::PlacedGlyph;
using text::Glyph;
using text::parse_markup;
using text::TextError;
using text::TextLayout;

using cardan::Color;
using cardan::parse_color;

// The default series cycle (colour-blind safe, Okabe-Ito).
Color cycle_color(std::size_t index);

struct Axis {
  std::string label;                 // markup, e.g. "\\theta_2"
  std::string unit;                  // markup, shown as "label [unit]" when not empty
  Scale scale = Scale::linear;
  std::optional<double> min, max;    // fixed limits; unset: from the data
  double pad = 0.04;                 // auto limits widen the data range by this fraction per side
  bool ticks = true;                 // draw ticks and tick labels
};

enum class SeriesKind { line, scatter };

// One data series. Points with a non-finite coordinate break a line (and are not drawn).
struct Series {
  SeriesKind kind = SeriesKind::line;
  std::string name;                  // legend entry (markup); empty: not in the legend
  std::vector<double> x, y;          // data coordinates, same length
  Color color{0, 0, 0, 1};
  bool auto_color = true;            // take the panel's next cycle colour instead of `color`
  double width = 1.0;                // line width, pt
  std::vector<double> dash;          // on/off lengths in pt; empty: solid
  double point_size = 1.5;           // scatter point diameter, pt
};

using cardan::Corner;   // scene/spec.hpp

struct Legend {
  bool show = true;                  // shown when some series has a name
  bool automatic = true;             // the corner covering the fewest points, else `corner`
  Corner corner = Corner::upper_right;
};

// Cells over a panel's plane, each of one colour (a scan's indicator), drawn under the series.
struct HeatMap {
  std::vector<double> x_edges, y_edges;   // cell edges in data coordinates, ascending: nx + 1 and ny + 1
  std::vector<Color> colors;              // nx * ny, cell (ix, iy) at iy * nx + ix
};

// A colour scale beside a panel's plot area (right of it), values lo at the bottom to hi at the top.
struct ColorBar {
  std::string label, unit;           // markup, as an axis ("label [unit]"), read bottom to top
  double lo = 0, hi = 1;
  std::vector<Color> colors;         // bins of equal width over [lo, hi], the first at lo
  std::vector<double> marks;         // values marked by a line across the bar (a threshold)
};

struct Panel {
  std::string title;                 // markup, above the plot area
  Axis x, y;
  std::optional<HeatMap> heat;
  std::optional<ColorBar> colorbar;
  std::vector<Series> series;
  Legend legend;
  std::string corner_label;          // markup, inside the plot area, e.g. "k = 35.005"
  Corner corner = Corner::upper_left;
};

// Limits shared across panels: none, all panels of the figure, or per row / column of the grid.
enum class Share { none, all, row, column };

struct Figure {
  int width = 1600, height = 1200;   // px
  double dpi = 200;                  // written into the PNG; sets the pt -> px scale
  std::string title;                 // markup, centred above the grid
  int rows = 1, columns = 1;         // panel grid; panels fill it row by row
  std::vector<Panel> panels;
  Share share_x = Share::none, share_y = Share::none;
  bool outer_labels_only = true;     // with shared limits, tick labels and axis labels only on outer panels
  Color background{1, 1, 1, 1};
  Color foreground{0, 0, 0, 1};      // axes, ticks, text
  FontFace font = FontFace::sans;
  double font_size = 9;              // tick labels, pt
  double label_size = 10;            // axis labels, legend, corner labels, pt
  double title_size = 11;            // panel titles, pt
  double figure_title_size = 12;     // figure title, pt
  double frame_width = 0.8;          // axis frame and ticks, pt
  double tick_length = 3.5;          // pt
  double margin = 6;                 // around the figure and between panels, pt
  bool grid = false;                 // light grid lines at major ticks
};

// Panel i's (row, column) in the figure grid.
inline int panel_row(const Figure& f, std::size_t i) { return static_cast<int>(i) / std::max(1, f.columns); }
inline int panel_column(const Figure& f, std::size_t i) { return static_cast<int>(i) % std::max(1, f.columns); }

// Rows x columns close to the figure's aspect for n panels (e.g. 9 -> 3x3, 10 -> 4x3 at 4:3).
void grid_for(int n, double aspect, int& rows, int& columns);

}  // namespace cardan::plot
