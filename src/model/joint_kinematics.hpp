// Joint kinematics as data: one registry entry per Kinematics of scene/spec.hpp (its key).
//
// A universal joint is a stack of revolute axes through the joint point; walking down the stack,
// each axis is the local axis `local` (0 = x, 1 = y, 2 = z) of the frame turned so far, turned by
// one coordinate of the link: phi, theta, or (joint 1 only) the prescribed drive angle psi.
//   gimbal: R_i = R_{i-1} Ry(theta_i) Rx(phi_i) [Rz(psi) for i = 1]
//   hooke:  R_i = R_{i-1} [Rz(psi) for i = 1] Rx(phi_i) Ry(theta_i)
// The forward kinematics (chain.hpp), the link poses, the integrator's watch for a singular
// link and Model::autonomous read the entry; no code outside it tests which kinematics it is.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include "scene/spec.hpp"

namespace cardan {

// A coordinate of joint i: the link's phi_i or theta_i, or the drive angle psi (joint 1 only).
enum class JointCoord : unsigned char { phi, theta, psi };

// One revolute axis of a joint: local axis `local` of the frame turned so far, by `coord`.
struct JointAxis {
  int local;
  JointCoord coord;
};

struct JointKinematics {
  Kinematics key;
  std::string_view name;                // as in scenes: model.kinematics = "gimbal"
  std::array<JointAxis, 3> first;       // joint 1, outermost axis first: phi, theta and psi
  std::array<JointAxis, 2> other;       // joints i >= 2: phi and theta
  // At +-90 deg this coordinate turns the joint's other axis onto the link's own axis, where it
  // no longer moves a link without axial inertia (I3 = 0): gimbal lock of the mass matrix.
  JointCoord locking;
  // L does not depend on psi (the drive turns the chain about the fixed vertical), so the
  // Jacobi integral is conserved without damping for any chain.
  bool drive_is_symmetry;
  // The cross arm mounted in the parent's yoke (the joint's first axis), and the one fixed in
  // the link, for drawing.
  JointCoord yoke, inner;

  // True when psi is the last axis of joint 1 and it is the link's own axis z: it spins link 1
  // about itself, so one axisymmetric link alone does not feel it.
  constexpr bool drive_spins_link() const {
    return first[2].coord == JointCoord::psi && first[2].local == 2;
  }
};

// The dof index of a joint coordinate of link i (0-based) in q; -1 for psi.
constexpr int dof_of(JointCoord c, int link) {
  return c == JointCoord::psi ? -1 : 2 * link + (c == JointCoord::theta ? 1 : 0);
}

// The registry, indexed by the Kinematics value.
inline constexpr std::array<JointKinematics, 2> kJointKinematics{{
    {Kinematics::gimbal, "gimbal",
     {{{1, JointCoord::theta}, {0, JointCoord::phi}, {2, JointCoord::psi}}},
     {{{1, JointCoord::theta}, {0, JointCoord::phi}}},
     JointCoord::phi, false, JointCoord::theta, JointCoord::phi},
    {Kinematics::hooke, "hooke",
     {{{2, JointCoord::psi}, {0, JointCoord::phi}, {1, JointCoord::theta}}},
     {{{0, JointCoord::phi}, {1, JointCoord::theta}}},
     JointCoord::theta, true, JointCoord::phi, JointCoord::theta},
}};

constexpr bool registry_in_key_order() {
  for (std::size_t i = 0; i < kJointKinematics.size(); ++i) {
    if (static_cast<std::size_t>(kJointKinematics[i].key) != i) return false;
  }
  return true;
}
static_assert(registry_in_key_order(), "kJointKinematics must list the kinematics in the order of their enum values");

// The entry of a kinematics.
constexpr const JointKinematics& joint_kinematics(Kinematics k) {
  return kJointKinematics[static_cast<std::size_t>(k)];
}

}  // namespace cardan
