// Scan files: the chaos indicator of every cell of a scene's [scan] (runs/scan.hpp), and their
// shards.
//
//   ix,iy,x,y,indicator,verdict,time,evaluations      header
//   # cardan: ... / # scene: ... / # fingerprint: ...   provenance (io/provenance.hpp)
//   # scan.indicator: megno
//   # scan.periods: 200
//   # scan.transient: 0
//   # scan.threshold: 2.5                  the verdicts' (the scene's, or the indicator's default)
//   # scan.x.key: model.link[*].stiffness
//   # scan.x.values: 33,33.5,...           every value of each axis, in order
//   # scan.y.key: initial.phi[1]
//   # scan.y.values: 0.05,0.1,...
//   # scan.fingerprint: 5d1c...            of the lines that decide the cells (scene/canonical.hpp)
//   # shard: 2/4                           shards only: the cells c with c % 4 == 1
//   # resolved: model.omega = 0.5 ...
//   1,0,33.5,0.05,2.0003,regular,2513.27,912345   one row per cell, c = iy * nx + ix ascending
//
// x and y are the cell's values in the scene's units (rad for angles); indicator, time and the
// values are %.17g, so they read back exactly. `cardan merge` joins shards (output/merge.hpp).
// The same cells as a NumPy archive: output/scan_npz.hpp.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "io/provenance.hpp"
#include "runs/runs.hpp"
#include "runs/scan.hpp"
#include "scene/spec.hpp"

namespace cardan::output {

// The provenance of a scan file of `scene` whose verdicts split at `threshold` (the shard's
// line when shard.count > 1).
io::Provenance scan_provenance(const SceneSpec& scene, double threshold, const runs::Shard& shard);

// One row of a cell, with its line end, appended to `line`.
void append_scan_row(std::string& line, const runs::ScanCell& cell);

// Writes the header, the provenance and one row per cell (in the order given).
void write_scan_csv(std::ostream& out, const io::Provenance& provenance, const std::vector<runs::ScanCell>& cells);

// A whole scan file read back.
struct ScanFile {
  io::Provenance provenance;
  std::vector<runs::ScanCell> cells;   // every cell, in cell order
  double threshold = 0;
};

// Reads a whole scan file (not a shard), CSV or .npz (output/scan_npz.hpp), with merge's
// checks, and every cell present; throws std::runtime_error naming the file, the line and the
// reason.
ScanFile read_scan_csv(const std::filesystem::path& path);

// The scan file of `scene`'s [scan]: read_scan_csv, and refused unless its scan.fingerprint is
// the scene's (the model, the start, the integrator and the [scan] alike), naming the lines that differ.
ScanFile read_scene_scan(const SceneSpec& scene, const std::filesystem::path& path);

}  // namespace cardan::output
