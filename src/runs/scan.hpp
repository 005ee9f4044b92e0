// Scans: the chaos indicator of every cell of a scene's [scan], a plane of two scene keys.
//
// Cell (ix, iy) is the scene with x.values[ix] and y.values[iy] set (scene/parameters.hpp),
// integrated from its initial state. Cells are numbered row by row, y major:
//   c = iy * nx + ix,   nx = x.values.size(),
// which is the order of a scan file's rows (output/scan_csv.hpp). A shard I/N holds the cells
// with c % N == I - 1, as runs::shard_values deals sweep values: neighbouring cells, which tend
// to cost alike (a chaotic region, a regular one), go to different shards.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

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

}  // namespace cardan::runs
