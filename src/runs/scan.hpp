// Scans: the chaos indicator of every cell of a scene's [scan], a plane of two scene keys.
//
// Cell (ix, iy) is the scene with x.values[ix] and y.values[iy] set (scene/parameters.hpp),
// integrated from its initial state. Cells are numbered row by row, y major:
//   c = iy * nx + ix,   nx = x.values.size(),
// which is the order of a scan file's rows (output/scan_csv.hpp). A shard I/N holds the cells
// with c % N == I - 1, as runs::shard_values deals sweep values: neighbouring cells, which tend
// to cost alike (a chaotic region, a regular one), go to different shards.
//
// Each cell is MEGNO's run (chaos::megno_ensemble) of its own copy of the scene, the cells in
// the lanes of ensembles on worker threads; a cell's numbers depend on nothing but its scene, so
// they are the same (bit for bit chaos::evaluate_indicator's) for any lane width, thread count or
// sharding. The first cell (in cell order) that meets numerical trouble stops the scan: the
// workers start no later cell and stop the later ones running, the earlier ones run on, and the
// error names that cell, its values, the time, the link and the cause, whatever the lanes or
// threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "chaos/indicator.hpp"
#include "runs/runs.hpp"
#include "scene/spec.hpp"

namespace cardan::runs {

// One cell's indicator (chaos/indicator.hpp IndicatorValue) with where it lies.
struct ScanCell {
  std::size_t ix = 0, iy = 0;
  double x = 0, y = 0;              // x.values[ix], y.values[iy]
  double value = 0;                 // the indicator
  bool chaotic = false;             // its verdict
  double time = 0;                  // s of motion it averages over
  std::int64_t evaluations = 0;     // right-hand-side evaluations (with tangents)
};

// The cell numbers of a shard of the scan, ascending.
std::vector<std::size_t> scan_shard_cells(const ScanSpec& scan, const Shard& shard);

// Cell c's (ix, iy) and values.
ScanCell scan_cell_at(const ScanSpec& scan, std::size_t c);

// The verdicts' threshold: the one given, else the indicator's default.
double verdict_threshold(const IndicatorSettings& settings);

struct ScanOptions {
  int threads = 0;                  // workers (0: plan_ensemble over all cores)
  int lanes = 0;                    // lane width of the ensembles (0: ensemble_lanes())
  Shard shard;                      // the cells to compute
  std::function<void(std::size_t done, std::size_t total)> progress;  // serialised
};

// The cells of the shard of scene.scan, in cell order. Throws std::runtime_error naming the
// first failing cell ("scan: cell 17 (ix 1, iy 4: k = ..., ...): numerical trouble at t = ...").
std::vector<ScanCell> run_scan(const SceneSpec& scene, const ScanOptions& options = {});

// The indicator of each value of the scene's [sweep] (a sheet's {verdict} labels), in value
// order, on `threads` workers; throws naming the value that failed.
// progress, when set, is told the share of the values' periods done (chaos::MegnoEnsembleOptions).
std::vector<chaos::IndicatorValue> sweep_indicators(const SceneSpec& scene, const IndicatorSettings& settings, int threads = 0,
                                                    const std::function<void(double)>& progress = {});

}  // namespace cardan::runs
