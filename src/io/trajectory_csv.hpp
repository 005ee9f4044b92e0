// The trajectory CSV: t, the state columns (phi1, theta1, ..., dphi1, dtheta1, ...), then
// jacobi (h), energy (T + V + U), drive_torque and dLdt (explicit), 17 significant digits.
#pragma once

#include <ostream>
#include <span>
#include <string>

#include "model/model.hpp"

namespace cardan::io {

class TrajectoryCsv {
 public:
  // Writes the header.
  // With derived = false, only t and the state (Poincare points).
  TrajectoryCsv(std::ostream& out, const Model& model, const std::string& first_columns = "t", bool derived = true);
  // One row at (t, x); `prefix` is written before t (e.g. "n," for Poincare points).
  void row(double t, std::span<const double> x, const std::string& prefix = "");

 private:
  std::ostream& out_;
  const Model& model_;
  bool derived_;
};

// %.17g, so a double reads back exactly.
std::string format_double(double v);

}  // namespace cardan::io
