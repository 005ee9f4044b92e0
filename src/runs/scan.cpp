#include "runs/scan.hpp"

namespace cardan::runs {

std::vector<std::size_t> scan_shard_cells(const ScanSpec& scan, const Shard& shard) {
  return shard_values(scan.cells(), shard);
}

ScanCell scan_cell_at(const ScanSpec& scan, std::size_t c) {
  ScanCell cell;
  const std::size_t nx = scan.x.values.size();
  cell.ix = c % nx;
  cell.iy = c / nx;
  cell.x = scan.x.values[cell.ix];
  cell.y = scan.y.values[cell.iy];
  return cell;
}

}  // namespace cardan::runs
