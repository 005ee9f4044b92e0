// Figure outputs of a scene: [[output]] entries of kind timeseries, phase, poincare, sheet,
// orbit, figure and workprecision, read with the scene's TableReader (file:line:key errors),
// turned into a plot::Figure from plain arrays, drawn and written as a PNG with its dpi.
//
// Keys (all optional unless said; sizes in pt, colours "#rrggbb" or a name). Any key of the
// first block may also be given once for all figures in a top-level [figure] table.
//   width = 1800, height = 1200 (px), dpi = 300, title = "..." ({periods}, {transient}, {last} =
//   periods - 1 and {omega} take the scene's values), font = "sans"|"serif"|"mono",
//   font_size = 8 (tick labels), label_size = 9, title_size = 10, line_width = 0.8,
//   point_size = 1.0 (poincare), 0.6 (sheet, orbit), color = "black", grid = false,
//   wrap = false | true | ["theta2", ...]   angles drawn wrapped to (-pi, pi] (true: every angle
//                                           column plotted); lines break where they wrap
// Kind keys:
//   timeseries:  components = ["phi1", "theta1"] (default: every angle), t_min, t_max,
//                y_min, y_max, legend = true
//   phase:       x = "theta1", y = "phi1" (default: the last link's theta and phi),
//                x_min, x_max, y_min, y_max, marker = false (a dot at the last point)
//   poincare:    x, y as phase (strobe or section points of the run), x_min .. y_max
//   sheet:       x, y as poincare; plot = "poincare" | "phase"; columns (grid, default close
//                to square cells); share = "all" | "none" | "row" | "column" (default "all");
//                label = "k = {}" ({} is the sweep value; default: the swept key's symbol)
//   orbit:       y = "phi2" (strobe coordinate), x_label (default: the swept key's symbol), y_min, y_max
//   figure:      [[output.panel]] tables (or panel = [{...}, ...]), each with kind =
//                "timeseries" | "phase" | "poincare" and that kind's keys, plus title;
//                columns (default: all panels in one row). Default panels: the paper's Fig. 2
//                (time history of phi1, theta1; phase phi1(theta1); Poincare map phi1(theta1)).
//   workprecision: x = "both" | "seconds" | "evaluations" (default both: two panels)
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "plot/figure.hpp"
#include "scene/spec.hpp"

namespace cardan::gl {
class Context;
}

namespace cardan::plot {

// Named columns of equal length (a trajectory: "t", "phi1", ...; strobe points likewise).
struct Columns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;   // values[i] is column names[i]
  // The column called `name`, or nullptr.
  const std::vector<double>* find(std::string_view name) const;
  // Adds a column (all columns must end up the same length).
  void add(std::string name, std::vector<double> column);
  std::size_t rows() const { return values.empty() ? 0 : values.front().size(); }
};

// One run: its trajectory samples and its strobe / section points.
struct RunData {
  Columns trajectory;   // "t" then the state columns (scene.hpp state_columns), at sample times
  Columns strobe;       // "t" then the state columns, at each strobe time (after the transient)
};

struct SweepRun {
  double value = 0;     // the swept key's value
  RunData run;
};

// One method's work-precision points (one per tolerance or step).
struct MethodResult {
  std::string method;
  std::vector<double> error, seconds, evaluations;
};

// Everything a figure output may be drawn from, as plain arrays.
struct FigureData {
  RunData run;                        // the scene's own run
  std::vector<SweepRun> sweep;        // one per [sweep] value, in order (sheet, orbit)
  std::vector<MethodResult> methods;  // workprecision
};

inline constexpr std::array<std::string_view, 7> figure_kinds{"timeseries", "phase",  "poincare",     "sheet",
                                                               "orbit",      "figure", "workprecision"};

// Whether `kind` is one of figure_kinds.
bool is_figure_kind(std::string_view kind);

// What an output needs computed.
struct FigureNeeds {
  bool trajectory = false;   // RunData::trajectory of the run
  bool strobe = false;       // RunData::strobe of the run (needs [poincare])
  bool sweep = false;        // FigureData::sweep (needs [sweep])
  bool sweep_strobe = false; // strobe points of each sweep run
  bool sweep_trajectory = false; // trajectory of each sweep run
  bool methods = false;      // FigureData::methods
};

// Reads and validates the output's keys (SceneError naming file:line:key on bad input) and says
// what data it needs. Call before simulating, so a typo fails at once.
FigureNeeds figure_needs(const SceneSpec& scene, const OutputSpec& output);

// The figure of an output from its data; throws SceneError for bad keys, std::invalid_argument
// naming the output for data that do not fit (a missing column, no sweep runs).
Figure build_figure(const SceneSpec& scene, const OutputSpec& output, const FigureData& data);

// build_figure, draw on `context` (or a new one), write `png` with the dpi in pHYs (through a
// temporary name renamed when complete).
void render_figure_output(const SceneSpec& scene, const OutputSpec& output, const FigureData& data,
                          const std::filesystem::path& png, gl::Context* context = nullptr);

class GlPlotter;

// The same with a plotter kept across outputs (its shaders are compiled once; its context must be current).
void render_figure_output(const SceneSpec& scene, const OutputSpec& output, const FigureData& data,
                          const std::filesystem::path& png, GlPlotter& plotter);

// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

}  // namespace cardan::plot
