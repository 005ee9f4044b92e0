// Figure outputs of a scene ([[output]] of kind timeseries, phase, poincare, sheet, orbit, figure,
// workprecision, scanmap; keys in docs/scenes.md): what each kind needs from the runs, the data it gets,
// and the plot::Figure it becomes. One unit per kind, in a table (figure_kinds.cpp); drawing and
// writing the Figure is the figure sink's (src/output).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "plot/figure.hpp"
#include "runs/runs.hpp"
#include "scene/spec.hpp"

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
  Columns trajectory;   // "t" then the state columns, at the sample times
  Columns strobe;       // "t" then the state columns, at each map point (after the transient)
};

// A chaos indicator's value and verdict (chaos/indicator.hpp), as labels show them.
struct Verdict {
  double value = 0;
  bool chaotic = false;
};

struct SweepRun {
  double value = 0;     // the swept key's value
  RunData run;
  std::optional<Verdict> indicator;   // when the sheet's label names {verdict} or {indicator}
};

// A scan's cells, as a scanmap draws them.
struct ScanData {
  std::string x_key, y_key;                 // the [scan] axes' keys
  std::vector<double> x_values, y_values;   // their values, in the scene's units
  std::vector<double> values;               // the indicator of cell (ix, iy) at iy * nx + ix
  std::vector<bool> chaotic;                // its verdict
  Indicator indicator = Indicator::megno;
  double threshold = 0;                     // of the verdicts
  std::int64_t periods = 0;
};

// The basins of a plane of starts, as a basins figure draws them (output/basin_data.hpp fills it
// from the attractors found).
struct BasinData {
  struct Entry {
    std::string text;                       // the legend's: id, kind, period, fraction
    std::size_t slot = 0;                   // colour: cycle_color(1 + slot % 7)
    bool unsettled = false;                 // grey instead
  };
  std::string x_key, y_key;                 // the [scan] axes' keys (initial.*)
  std::vector<double> x_values, y_values;   // their values, in the scene's units
  std::vector<int> labels;                  // the entry of cell (ix, iy) at iy * nx + ix
  std::vector<Entry> entries;               // one per attractor, by id
  std::vector<double> orbit_x, orbit_y;     // strobe points of periodic attractors on the plane (scene units)
  std::string title;                        // the default title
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
  std::vector<MethodResult> methods;  // workprecision (measured by `cardan bench`)
  ScanData scan;                      // scanmap (computed, or read from a scan file, by output::render_scene)
  BasinData basins;                   // basins (computed by output::render_scene)
};

// Adds what the figure needs (the sample grid, the map, the sweep's maps or samples) to the plan.
// Throws std::invalid_argument for workprecision, which `cardan bench` draws.
void declare_figure(const SceneSpec& scene, const OutputSpec& output, runs::RunPlan& plan);

// The figure's data from the results of a plan it declared into.
FigureData figure_data(const SceneSpec& scene, const OutputSpec& output, const runs::Results& results);

// The figure of an output from its data; std::invalid_argument naming the output for data that
// do not fit (no sweep runs, no methods).
Figure build_figure(const SceneSpec& scene, const OutputSpec& output, const FigureData& data);

// The colour of an indicator value in a scanmap: regular cells (values up to the threshold) in
// blues from dark at `lo` to light at the threshold, chaotic ones in oranges to dark red from the
// threshold to `hi`; the family is the verdict's, the shade the value's (clamped to the range).
Color scan_color(double value, bool chaotic, double lo, double threshold, double hi);

// Columns "t" and the state columns of map rows (n, t, x...).
Columns map_columns(const MapPoints& points, std::size_t links);

// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

}  // namespace cardan::plot
