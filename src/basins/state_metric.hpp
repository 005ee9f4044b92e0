// How the attractor search compares two states of the stroboscopic map.
//
// The state is x = (q, q'), q = (phi_1, theta_1, ..., phi_N, theta_N) (docs/model.md). Which of
// its coordinates are periodic? Every rotation of the chain enters the dynamics through sin and
// cos of the joint angles, so a joint angle shifted by 2 pi gives the same configuration, and the
// same motion, except for the joint's spring U_i = 1/2 k_i (phi_i^2 + theta_i^2): a spring wound
// once more stores more energy and pulls back harder. So
//
//   - phi_i and theta_i are compared modulo 2 pi exactly when k_i = 0 (then theta_i, the swing
//     about the drive-side cross arm, can wind for ever and a whirling orbit comes back to itself
//     only modulo 2 pi); with k_i != 0 a wound state is a different state and is compared as is;
//   - the rates phi_i', theta_i' are never periodic;
//   - the drive angle psi_1 = omega t + psi0 is not part of the state: the strobe times
//     t_n = (phase + n) T take it modulo 2 pi (T = 2 pi / |omega|).
//
// Distance: the largest difference over the coordinates, angles in rad (wrapped to (-pi, pi]
// where periodic), rates divided by |omega| (rad per radian of drive, so one tolerance fits both).
#pragma once

#include <span>
#include <vector>

#include "model/model.hpp"

namespace cardan::basins {

class StateMetric {
 public:
  explicit StateMetric(const Model& model);

  int size() const { return static_cast<int>(periodic_.size()); }
  // Whether coordinate j is an angle compared modulo 2 pi.
  bool periodic(int j) const { return periodic_[static_cast<std::size_t>(j)]; }
  // b - a, coordinate by coordinate, wrapped to (-pi, pi] where periodic (unscaled).
  std::vector<double> difference(std::span<const double> a, std::span<const double> b) const;
  // The distance of a and b: max_j |b_j - a_j| s_j (wrapped where periodic), s_j = 1 for angles, 1/|omega| for rates.
  double distance(std::span<const double> a, std::span<const double> b) const;
  // x with its periodic coordinates wrapped to (-pi, pi].
  std::vector<double> wrapped(std::span<const double> x) const;

 private:
  std::vector<bool> periodic_;
  std::vector<double> scale_;
};

// x wrapped to (-pi, pi].
double wrap_angle(double x);

}  // namespace cardan::basins
