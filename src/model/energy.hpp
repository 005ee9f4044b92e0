// Energies, the Jacobi integral and the drive torque of a state (docs/model.md, "Energies").
#pragma once

#include <span>

#include "model/model.hpp"

namespace cardan {

struct Energies {
  double T = 0;              // kinetic energy, J
  double V = 0;              // gravity potential sum m g x3(C_i), J
  double U = 0;              // joint springs sum k/2 (phi^2 + theta^2), J
  double h = 0;              // Jacobi integral sum q' dL/dq' - L = T2 - T0 + V + U, J
  double dLdt = 0;           // explicit partial dL/dt at fixed (q, q'), W
  double dissipation = 0;    // sum c q'^2, W
  double drive_torque = 0;   // torque the drive supplies to hold psi_1' = omega, N m
  double energy() const { return T + V + U; }
};

// All of the above at (q, q', t); the drive torque needs q'', which is computed here.
Energies energies(const Model& model, std::span<const double> q, std::span<const double> qd, double t);

}  // namespace cardan
