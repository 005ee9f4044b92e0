// Scan files as NumPy archives (.npz, output/npz.hpp), beside the CSV (output/scan_csv.hpp): the
// same cells and the same record, for np.load:
//
//   z = numpy.load("out/kseries_scan/scan.npz")
//   cells = z["cells"]                       # one record per cell, in cell order (c = iy * nx + ix)
//   grid = cells["indicator"].reshape(ny, nx)   # a whole scan: row iy, column ix
//   print(z["provenance"].item().decode())   # cardan, scene, fingerprint, scan.*, shard, resolved
//
//   cells.npy       a structured array of the CSV's columns, packed (49 bytes a cell):
//                   ix <i4, iy <i4, x <f8, y <f8, indicator <f8, chaotic |b1, time <f8, evaluations <i8
//                   (the CSV's verdict word is the boolean `chaotic`: a mask as it is)
//   provenance.npy  a 0-d bytes array (|S<n>): the record as "key: value" lines (io::record_text),
//                   the CSV's # lines without their "# ": what merge and a scanmap check
//
// The doubles are the computed ones, bit for bit (the CSV's 17 digits read back to the same).
// A shard holds its cells only (c % N == I - 1), in cell order; `cardan merge` joins shards of
// either format into either.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "io/provenance.hpp"
#include "output/npz.hpp"
#include "runs/scan.hpp"

namespace cardan::output {

inline constexpr std::size_t kScanRecordBytes = 49;

// The dtype of cells.npy, as its header writes it.
std::string_view scan_cells_descr();

// A cell as its 49 bytes of cells.npy, and back.
void append_scan_record(std::string& out, const runs::ScanCell& cell);
runs::ScanCell decode_scan_record(std::string_view record);

// Whether a file's first bytes are a zip's (an .npz).
bool looks_like_npz(std::string_view first_bytes);

// Writes a scan archive of `cells` records (given to add, in cell order) to a seekable stream.
class ScanNpzWriter {
 public:
  ScanNpzWriter(std::ostream& out, const io::Provenance& provenance, std::size_t cells);
  void add(const runs::ScanCell& cell) { append_scan_record(buffer_, cell), flush_if_full(); }
  // Records already in cells.npy's layout (merge copies an .npz part's as they are).
  void add_record(std::string_view record) { buffer_.append(record), flush_if_full(); }
  // Completes the archive; throws std::logic_error unless exactly `cells` records were added.
  void finish();

 private:
  void flush_if_full() {
    if (buffer_.size() >= 1 << 16) flush();
  }
  void flush();
  NpzWriter zip_;
  std::string buffer_;
  std::size_t cells_ = 0, added_ = 0;
};

// Writes the archive of a scan: the provenance and the cells, in the order given.
void write_scan_npz(std::ostream& out, const io::Provenance& provenance, const std::vector<runs::ScanCell>& cells);

// A scan archive opened for reading: its record, and where its cells are.
struct ScanNpz {
  io::Provenance provenance;
  std::uint64_t cells = 0;        // records in cells.npy
  std::uint64_t data = 0;         // offset of the first
  std::uint32_t crc = 0;          // of cells.npy, header and records
  std::string npy_header;         // cells.npy's header bytes (the CRC covers them)
};

// Opens the scan archive `in` (seekable, `size` bytes). Throws std::runtime_error with the
// reason (the caller names the file) when it is not one cardan wrote: not a stored zip, no
// cells.npy or provenance.npy, another dtype or shape, a size that is not the records'.
ScanNpz open_scan_npz(std::istream& in, std::uint64_t size);

// The record of a scan archive at `path` (cardan info); throws naming the file.
io::Provenance scan_npz_provenance(const std::string& path);

}  // namespace cardan::output
