// The chain's kinematics at (q, q', t), shared by the dynamics, the energies and the poses.
// Internal to src/model.
//
// Each universal joint is a stack of revolute axes meeting at the joint point P_i:
//   gimbal: R_i = R_{i-1} Ry(theta_i) Rx(phi_i) [Rz(psi_1) for i = 1]
//   hooke:  R_i = R_{i-1} [Rz(psi_1) for i = 1] Rx(phi_i) Ry(theta_i)
// Walking down the stack, an axis a (world frame) is fixed in the frame turned so far, whose
// angular velocity is the running w, so da/dt = w x a. That gives, with q'' = 0 and psi'' = 0,
// the velocity-product ("bias") accelerations:
//   alpha += w x (a rate),  w += a rate,
//   a_C = a_P + alpha x r + w x (w x r),   r = C - P.
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/model.hpp"

namespace cardan::detail {

struct Axis {
  Eigen::Vector3d a;       // world direction
  Eigen::Vector3d frame_w; // angular velocity of the frame holding a: da/dt = frame_w x a
  int dof;                 // index into q, or -1 for the drive angle psi_1
  int link;                // 0-based link the axis belongs to (its joint point is P_link)
};

struct LinkKinematics {
  Eigen::Matrix3d world_R_link;
  Eigen::Matrix3d world_R_parent;
  Eigen::Vector3d p_joint, p_com, p_end;
  Eigen::Vector3d w, alpha_bias;      // angular velocity, bias angular acceleration
  Eigen::Vector3d v_com, a_com_bias;  // velocity and bias acceleration of C
  Eigen::Matrix3d inertia_world;      // R diag(I) R^T about C
};

inline constexpr int kMaxLinks = 8;  // Model::compile refuses more

struct Chain {
  std::array<LinkKinematics, kMaxLinks> link;
  std::array<Axis, 2 * kMaxLinks> axis;  // axis[j] for dof j (j < 2N); the drive axis apart
  Axis drive;

  // Fills link[] and axes; with velocities = false, skips rates (poses only). NL > 0 fixes the
  // number of links at compile time (so the loops unroll); NL = 0 takes it from the model.
  template <int NL>
  void forward(const Model& model, const double* q, const double* qd, double t, bool velocities);
};

// R <- R * Rot_axis(angle) about local axis `col` (0 = x, 1 = y, 2 = z), in place.
inline void rotate_local(Eigen::Matrix3d& R, int col, double c, double s) {
  const int i = (col + 1) % 3, k = (col + 2) % 3;
  const Eigen::Vector3d ci = R.col(i), ck = R.col(k);
  R.col(i) = c * ci + s * ck;
  R.col(k) = c * ck - s * ci;
}

}  // namespace cardan::detail
