// Runs: between the scene and its outputs. Each point of a scene (the scene itself, or one value
// of its [sweep]) is compiled into a Model once and integrated once, stopping on every time any
// consumer of that point asked for; each consumer then reads its own grid from the record.
//
//   scene spec ──► RunPlan (what the outputs need: grids, maps, sweep) ──► run() ──► Records
//
// A grid that is a subset of another costs nothing: the stops are the merge of all grids of the
// point (times within kSameTime of each other are one stop), so the states a 3D frame, its overlay
// panels and its camera framing read are the same numbers by construction. The stops depend only
// on what the plan holds, never on the thread count, so the bytes do not either.
//
// A section map is located on dopri5's dense output, not at stops: it is a second integration.
//
// Sweep values are integrated as ensembles (integrate/ensemble.hpp): with an explicit embedded
// Runge-Kutta pair, one value per vector lane on each worker thread, and each value's record is
// bit for bit what a run of that value alone records.
#pragma once

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "integrate/integrate.hpp"
#include "integrate/poincare.hpp"
#include "model/model.hpp"
#include "scene/parameters.hpp"
#include "scene/spec.hpp"

namespace cardan::runs {

// A set of times a consumer reads, ascending.
using Grid = std::vector<double>;

// What one point's consumers ask for.
struct PointNeeds {
  std::vector<Grid> grids;   // states at these times
  bool map = false;          // the scene's [poincare] map
};

// What the outputs of a command need, collected before anything is integrated.
struct RunPlan {
  PointNeeds scene;          // the scene itself
  PointNeeds sweep;          // every value of the scene's [sweep]
  // The grid a consumer asks for at a point; returns its index in the point's grids.
  std::size_t want_grid(PointNeeds& point, Grid grid);
};

// The recorded run of one point.
struct Record {
  std::size_t index = 0;            // sweep value index (0 for the scene)
  double value = 0;                 // the sweep value (0 for the scene)
  std::shared_ptr<const Model> model;
  std::vector<double> stops;        // s, ascending
  std::vector<double> states;       // stops.size() * width, row-major
  int width = 0;                    // state size 4N
  MapPoints map;                    // rows (n, t, x...) when asked
  RunStats stats;                   // of every integration of the point
  int integrations = 0;
  std::string error;                // not empty: the run stopped with this error (what it recorded is kept)
  std::exception_ptr failure;       // the error itself

  bool failed() const { return static_cast<bool>(failure); }
  // Throws the run's error, if it had one.
  void rethrow() const;

  std::span<const double> state(std::size_t stop) const {
    return {states.data() + stop * static_cast<std::size_t>(width), static_cast<std::size_t>(width)};
  }
  // The stop indices of `grid` (which must be one of the point's grids, or within them).
  std::vector<std::size_t> rows(const Grid& grid) const;
  // The same for the times of `grid` the run reached before it stopped (all of them when it did not fail).
  std::vector<std::size_t> reached_rows(const Grid& grid) const;
};

struct Shard {
  int index = 1, count = 1;         // part `index` of `count` (1-based): values index-1, index-1+count, ...
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// How far a sweep is: values finished of all, and the share of all values' stops reached.
struct SweepProgress {
  std::size_t done = 0, values = 0;
  double fraction = 0;
};

struct RunOptions {
  int threads = 0;                  // sweep workers (0: plan_ensemble over all cores)
  int lanes = 0;                    // sweep values per worker at once (0: ensemble_lanes(), CARDAN_LANES)
  Shard shard;                      // the sweep values to run
  bool keep_going = false;          // a sweep value that fails is recorded with its error (else rethrown)
  std::function<void(const SweepProgress&)> progress;  // serialised; at each value's end, and each 0.1% of the stops
};

// The results of a plan.
struct Results {
  std::optional<Record> scene;      // when the plan asked for anything of the scene
  std::vector<Record> sweep;        // the shard's sweep values, in value order
  int integrations = 0;             // over every point

  const Record& scene_record() const;
};

// The scene compiled: its Model and start, and the sweep's parameter (if any).
class SceneRuns {
 public:
  explicit SceneRuns(const SceneSpec& scene);

  const SceneSpec& scene() const { return scene_; }
  const Model& model() const { return *model_; }
  std::shared_ptr<const Model> shared_model() const { return model_; }
  const std::vector<double>& x0() const { return x0_; }

  // Integrates what the plan asks for. The scene's own record carries its error (the caller keeps
  // what was recorded, then rethrows); a failing sweep value throws, naming the value, unless
  // options.keep_going.
  Results run(const RunPlan& plan, const RunOptions& options = {}) const;

  // One point with its own model and start (sweep values; scans of chaos/ ask the same).
  Record run_point(std::shared_ptr<const Model> model, const std::vector<double>& x0, const PointNeeds& needs) const;

 private:
  struct PointRun;
  // A point's record before its integrations: its stops, and which maps it cuts; throws when the
  // needs ask for a map the scene has no [poincare] table for.
  PointRun plan_point(std::shared_ptr<const Model> model, const std::vector<double>& x0, const PointNeeds& needs) const;
  // What follows the point's integration on its stops (or the whole point when it has none): the
  // strobe map cut from the stops, the section map's own integration; or the error that stopped it.
  void complete_point(PointRun& p, const RunStats& stats, std::exception_ptr error) const;
  // The sweep values of a shard into out.sweep, as ensembles on the workers.
  void run_sweep(const PointNeeds& needs, const RunOptions& options, Results& out) const;

  const SceneSpec& scene_;
  std::shared_ptr<const Model> model_;
  std::vector<double> x0_;
  std::optional<Parameter> sweep_parameter_;
};

// The sweep value indices of a shard.
std::vector<std::size_t> shard_values(std::size_t values, const Shard& shard);

// Throws std::invalid_argument unless 1 <= index <= count.
Shard parse_shard(const std::string& text);

}  // namespace cardan::runs
