// Shard files and `cardan merge`: the parts a run with --shard I/N writes, of either kind, told
// apart by their header:
//   sweep  index,value,n,t,...            one run per [sweep] value (output/sweep_csv.hpp)
//   scan   ix,iy,x,y,indicator,...        one row per [scan] cell (output/scan_csv.hpp)
// A part holds some units of the run (sweep values, scan cells), each with all of its rows.
// merge joins the parts into the bytes an unsharded run writes (the header, the first part's
// provenance without its shard lines, every unit's rows in unit order), and refuses (file, line,
// reason, nothing written) anything that would make that file wrong:
//   - a row with the wrong number of fields, a field that is not a number (or, for a word
//     column, not one of its words), a row of a unit its shard does not hold, a last line cut
//     short (no newline at the end);
//   - parts of different kinds, scenes (fingerprint), cardan builds, value lists or axes;
//   - a unit with more or fewer rows than the run writes, a unit in two parts or in none (naming
//     the shards to run).
#pragma once

#include <cstdint>
#include <filesystem>
#include <istream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/provenance.hpp"
#include "runs/runs.hpp"

namespace cardan::output {

struct PartKind;
struct Shape;

// One file as merge reads it: rows checked, the shard's units known.
struct Part {
  std::filesystem::path path;
  const PartKind* kind = nullptr;
  std::string header;
  io::Provenance provenance;
  runs::Shard shard;                         // 1/1 for a whole file
  std::shared_ptr<const Shape> shape;        // what the provenance says of the whole run
  std::size_t total = 0;                     // units of the whole run
  std::vector<std::size_t> units;            // the units this part holds, ascending
  std::map<std::size_t, std::string> rows;   // unit -> its rows, each ending in '\n'
  std::map<std::size_t, std::int64_t> counts;
};

// Reads a part (a shard with its `shard` line; with sharded = false, a whole file, which must
// have none). Throws std::runtime_error "merge: NAME:LINE: reason".
Part read_part(std::istream& in, const std::filesystem::path& name, bool sharded = true);

// Reads one part as merge does and drops it (the fuzz target reads parts from memory with it).
void check_part(std::istream& in, const std::filesystem::path& name);

// Checks the parts and writes their merge to `out` (through a temporary name); throws
// std::runtime_error "merge: FILE:LINE: reason" on the first problem, writing nothing.
void merge_parts(const std::filesystem::path& out, const std::vector<std::filesystem::path>& parts);

// The checks of a whole file of one part's kind: every unit present with its rows; throws as
// merge_parts does.
void check_complete(const Part& part);

}  // namespace cardan::output
