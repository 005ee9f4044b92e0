// Shard files and `cardan merge`: the parts a run with --shard I/N writes, of either kind, told
// apart by their header:
//   sweep  index,value,n,t,...            one run per [sweep] value (output/sweep_csv.hpp)
//   scan   ix,iy,x,y,indicator,...        one row per [scan] cell (output/scan_csv.hpp), as CSV
//          or as a NumPy archive (.npz, output/scan_npz.hpp), told apart by their first bytes
// A part holds some units of the run (sweep values, scan cells), each with all of its rows, in
// unit order (as cardan writes them). merge joins the parts into the bytes an unsharded run
// writes (the header, the first part's provenance without its shard lines, every unit's rows in
// unit order; a scan as CSV, or as .npz when the output's name ends in .npz), and refuses
// (file, line, reason, nothing written) anything that would make that file wrong:
//   - a row with the wrong number of fields, a field that is not a number (or, for a word
//     column, not one of its words), a row of a unit its shard does not hold, a row of a unit
//     after a later unit's (not the order cardan writes), a last line cut short (no newline at
//     the end); in an .npz, a cut or damaged archive, another dtype, a record of the wrong cell;
//   - parts of different kinds, scenes (fingerprint), cardan builds, value lists or axes;
//   - a unit with more or fewer rows than the run writes, a unit in two parts or in none (naming
//     the shards to run).
//
// Streaming: merge holds the parts' headers and records and one row of each, never the rows of
// a part: it reads the parts side by side (part I holds the units u with u % N == I - 1, in
// order, so the next unit's rows are at the head of one part) and writes each row as it comes,
// to a temporary renamed when complete. Its memory is O(parts + one row), whatever the cells.
// When a part turns out wrong on the way, merge reads the parts again, one after the other, to
// report the problem a reader of whole parts meets first (every part's own rows, then the parts
// against each other, then the units' row counts), and writes nothing.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/provenance.hpp"
#include "runs/runs.hpp"
#include "runs/scan.hpp"

namespace cardan::output {

struct PartKind;
struct Shape;

// One part read row by row, each row checked as it is read.
class PartReader {
 public:
  // Opens a part (CSV, or a scan's .npz) and reads its header and record, up to its first row:
  // a shard with its `shard` line; with sharded = false, a whole file, which must have none.
  // Throws std::runtime_error "merge: NAME:LINE: reason".
  static std::unique_ptr<PartReader> open(const std::filesystem::path& path, bool sharded = true);
  // The same from a seekable stream, which must outlive the reader; `name` names it in errors.
  static std::unique_ptr<PartReader> open(std::istream& in, const std::filesystem::path& name, bool sharded = true);
  ~PartReader();

  const std::filesystem::path& path() const { return path_; }
  const PartKind& kind() const { return *kind_; }
  bool is_scan() const;
  const std::string& header() const { return header_; }      // the CSV header (an .npz: the scan's)
  const io::Provenance& provenance() const { return provenance_; }
  const runs::Shard& shard() const { return shard_; }
  std::size_t total() const { return total_; }                // units of the whole run
  bool is_npz() const { return npz_; }

  // Reads the next row and checks it; false at the end of the part, after the checks of its end.
  bool next();
  std::size_t unit() const { return unit_; }                  // the row's
  // The row as CSV text with its line end: a CSV part's as it is, an .npz cell as write_scan_csv
  // writes it.
  void append_csv(std::string& out) const;
  // Scan parts: the row's cell, and its record in cells.npy's layout.
  runs::ScanCell cell() const;
  void append_record(std::string& out) const;

  // The units the part holds, ascending unless its shard.values line lists them otherwise.
  std::vector<std::size_t> units() const;
  // Whether the part holds a unit: listed, or dealt to its shard (unit % N == I - 1).
  bool holds(std::size_t unit) const;

 private:
  friend struct PartChecks;
  PartReader() = default;
  void start(std::size_t lineno);
  bool next_csv();
  bool next_npz();
  void tally(std::size_t unit);
  void close_unit();
  void finish();
  [[noreturn]] void fail_row(const std::string& why) const;
  std::size_t unit_of_cell(const runs::ScanCell& c) const;

  std::filesystem::path path_;
  std::unique_ptr<std::ifstream> own_;
  std::istream* in_ = nullptr;
  const PartKind* kind_ = nullptr;
  bool sharded_ = true, npz_ = false;
  std::string header_;
  std::size_t fields_ = 0;
  io::Provenance provenance_;
  runs::Shard shard_;
  std::unique_ptr<Shape> shape_;
  std::size_t total_ = 0;
  bool listed_ = false;                      // the units are in a shard.values line
  std::vector<std::size_t> listed_units_, sorted_units_;

  // The row: a CSV line, its fields and their numbers; or an .npz record.
  std::string line_;
  std::vector<std::string_view> f_;
  std::vector<double> numbers_;
  bool pending_ = false, ended_ = true;       // a first row read by open(); the line had its '\n'
  std::size_t lineno_ = 0;
  std::string chunk_;                        // .npz records read ahead
  std::size_t chunk_at_ = 0, record_at_ = 0;   // the next record's offset in it, the row's
  std::uint64_t records_ = 0, record_ = 0, record_bytes_left_ = 0;
  std::uint32_t crc_ = 0, want_crc_ = 0;
  std::size_t unit_ = 0;
  bool done_ = false;

  // Rows per unit as they come: the unit being read and its rows, the first unit the part holds
  // without rows, the first whose row count is not the run's, and (listed parts) every count.
  std::optional<std::size_t> current_;
  std::int64_t current_rows_ = 0;
  std::optional<std::size_t> first_empty_;
  std::optional<std::pair<std::size_t, std::int64_t>> first_miscount_;
  std::map<std::size_t, std::int64_t> counts_;
};

// One file as merge reads it whole: its header, record and units (its rows checked and dropped).
struct Part {
  std::filesystem::path path;
  const PartKind* kind = nullptr;
  std::string header;
  io::Provenance provenance;
  runs::Shard shard;                         // 1/1 for a whole file
  std::size_t total = 0;                     // units of the whole run
  std::vector<std::size_t> units;            // the units this part holds, ascending
};

// Reads a part (a shard with its `shard` line; with sharded = false, a whole file, which must
// have none). Throws std::runtime_error "merge: NAME:LINE: reason".
Part read_part(std::istream& in, const std::filesystem::path& name, bool sharded = true);

// Reads one part as merge does and drops it (the fuzz target reads parts from memory with it).
void check_part(std::istream& in, const std::filesystem::path& name);

// Checks the parts and writes their merge to `out` (through a temporary name; an .npz when its
// name ends in .npz, else CSV); throws std::runtime_error "merge: FILE:LINE: reason" on the first
// problem, writing nothing.
void merge_parts(const std::filesystem::path& out, const std::vector<std::filesystem::path>& parts);

// The checks of a whole file, read to its end (next() false): every unit present with its rows;
// throws as merge_parts does.
void check_complete(const PartReader& part);

}  // namespace cardan::output
