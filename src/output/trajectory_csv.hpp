// CSV files of runs: a header row, the provenance comment lines (io/provenance.hpp), then rows
// with 17 significant digits.
//   trajectory: t, the state columns (phi1, theta1, ..., dphi1, dtheta1, ...), then jacobi (h),
//               energy (T + V + U), drive_torque and dLdt (explicit)
//   map:        n, t, the state columns
#pragma once

#include <ostream>
#include <span>
#include <string>

#include "io/provenance.hpp"
#include "model/model.hpp"

namespace cardan::io {

class TrajectoryCsv {
 public:
  // Writes the header and the provenance lines. With derived = false, only the first columns
  // and the state (Poincare points).
  TrajectoryCsv(std::ostream& out, const Model& model, const Provenance& provenance, const std::string& first_columns = "t",
                bool derived = true);
  // One row at (t, x); `prefix` is written before t (e.g. "n," for Poincare points).
  void row(double t, std::span<const double> x, const std::string& prefix = "");

 private:
  std::ostream& out_;
  const Model& model_;
  bool derived_;
};

}  // namespace cardan::io
