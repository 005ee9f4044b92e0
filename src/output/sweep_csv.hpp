// Sweep files: the Poincare points of every value of a scene's [sweep], and their shards.
//
//   index,value,n,t,phi1,...            header
//   # cardan: ... / # scene: ... / # fingerprint: ...     provenance (io/provenance.hpp)
//   # sweep.key: model.link[*].stiffness
//   # sweep.values: 33,33.5,...          every value of the sweep, in order
//   # sweep.points: 35000                points per value (strobe maps; absent for section maps)
//   # shard: 2/4                         shards only: which part,
//   # shard.values: 1,5                  and the value indices it holds
//   # resolved: model.omega = 0.5 ...
//   1,33.5,5000,62831.8,...              rows by index, then n, 17 significant digits
//
// `cardan merge` joins shards into the bytes an unsharded run writes (output/merge.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "io/provenance.hpp"
#include "runs/runs.hpp"
#include "scene/spec.hpp"

namespace cardan::output {

// The provenance of a sweep file of `scene` (the shard's fields when shard.count > 1).
io::Provenance sweep_provenance(const SceneSpec& scene, const runs::Shard& shard, const std::vector<std::size_t>& indices);

// Writes the header, the provenance and the rows of `records` (in their order).
void write_sweep_csv(std::ostream& out, const SceneSpec& scene, const io::Provenance& provenance,
                     const std::vector<runs::Record>& records);

}  // namespace cardan::output
