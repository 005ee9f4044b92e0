// The chain's kinematics at (q, q', t), shared by the dynamics, the energies and the poses.
// Internal to src/model.
//
// Each universal joint is a stack of revolute axes meeting at the joint point P_i, given per
// kinematics by the registry of joint_kinematics.hpp:
//   gimbal: R_i = R_{i-1} Ry(theta_i) Rx(phi_i) [Rz(psi_1) for i = 1]
//   hooke:  R_i = R_{i-1} [Rz(psi_1) for i = 1] Rx(phi_i) Ry(theta_i)
// Walking down the stack, an axis a (world frame) is fixed in the frame turned so far, whose
// angular velocity is the running w, so da/dt = w x a. That gives, with q'' = 0 and psi'' = 0,
// the velocity-product ("bias") accelerations:
//   alpha += w x (a rate),  w += a rate.
// Link i lies along -z_i (z_i = R_i e3), so with u = w x z_i and t = alpha x z_i + w x u,
//   v_C = v_P - e u,  a_C = a_P - e t,  and  v_P, a_P of the next joint lose L u, L t.
#pragma once

#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/model.hpp"

namespace cardan::detail {

// The scalar S is double, or a dual number (dual.hpp) to carry derivatives through the same code,
// or lanes (lanes.hpp) to carry several trajectories through it at once.
template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;

// a x b with the operations of Eigen's cross, in its order, so every scalar gets the same numbers;
// inlined, which Eigen's is not for duals (a call per product in the tangent dynamics).
template <class S>
[[gnu::always_inline]] inline Vec3<S> cross(const Vec3<S>& a, const Vec3<S>& b) {
  return Vec3<S>(a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(), a.x() * b.y() - a.y() * b.x());
}

// The type of the model's parameters next to a scalar S: double for doubles and for duals (the
// parameters are constants, without derivatives); lanes carry one model per lane (lanes.hpp).
template <class S>
struct ParamOf {
  using type = double;
};
template <class S>
using Param = typename ParamOf<S>::type;

// a . b = (a0 b0 + a1 b1) + a2 b2, written out so that the association does not depend on how
// Eigen packs a dot for the instruction set (lanes.hpp associates the same way); for duals, the
// value is that same double dot of the values, so the value parts stay bit for bit those of the
// double code.
inline double dot(const Vec3<double>& a, const Vec3<double>& b) {
  return a.x() * b.x() + a.y() * b.y() + a.z() * b.z();
}
template <class S>
S dot(const Vec3<S>& a, const Vec3<S>& b) {
  S r = a.x() * b.x() + a.y() * b.y() + a.z() * b.z();
  r.set_value(dot(Vec3<double>(a.x().value(), a.y().value(), a.z().value()),
                  Vec3<double>(b.x().value(), b.y().value(), b.z().value())));
  return r;
}

// A symmetric 3x3 matrix (inertia tensors) by its six entries; Sym3<S>{} is zero. Left
// uninitialised otherwise, so scratch arrays of dual ones cost nothing to set up.
template <class S>
struct Sym3 {
  S xx, yy, zz, xy, xz, yz;

  Vec3<S> operator*(const Vec3<S>& v) const {
    return {xx * v.x() + xy * v.y() + xz * v.z(), xy * v.x() + yy * v.y() + yz * v.z(),
            xz * v.x() + yz * v.y() + zz * v.z()};
  }
  Sym3& operator+=(const Sym3& o) {
    xx += o.xx, yy += o.yy, zz += o.zz, xy += o.xy, xz += o.xz, yz += o.yz;
    return *this;
  }
  // this += m (|d|^2 1 - d d^T): a point mass m at offset d (parallel axes).
  void add_point(const Param<S>& m, const Vec3<S>& d) {
    const S mx = m * d.x(), my = m * d.y(), mz = m * d.z();
    xx += my * d.y() + mz * d.z();
    yy += mx * d.x() + mz * d.z();
    zz += mx * d.x() + my * d.y();
    xy -= mx * d.y();
    xz -= mx * d.z();
    yz -= my * d.z();
  }
  // this += 2 (s.d) 1 - s d^T - d s^T: the cross terms of moving a body with first moment s
  // (about its old point) by d.
  void add_shift(const Vec3<S>& s, const Vec3<S>& d) {
    xx += 2 * (s.y() * d.y() + s.z() * d.z());
    yy += 2 * (s.x() * d.x() + s.z() * d.z());
    zz += 2 * (s.x() * d.x() + s.y() * d.y());
    xy -= s.x() * d.y() + d.x() * s.y();
    xz -= s.x() * d.z() + d.x() * s.z();
    yz -= s.y() * d.z() + d.y() * s.z();
  }
};

// Whether a link is axisymmetric (I1 = I2): a branch of the dynamics, so part of what the lanes
// of one ensemble must share (lane_model.hpp).
inline bool axisymmetric(const Link& link) { return link.inertia.x() == link.inertia.y(); }

// R diag(I) R^T for the inertia I of `link` (a Link, or the lanes' links of lane_model.hpp); for
// I1 = I2 it is I1 1 + (I3 - I1) z z^T with z = R e3.
template <class S, class L>
inline Sym3<S> rotated_inertia(const Mat3<S>& R, const L& link) {
  const auto& I = link.inertia;
  Sym3<S> s{};
  if (axisymmetric(link)) {
    const Vec3<S> z = R.col(2), dz = (I.z() - I.x()) * z;
    s.xx = I.x() + dz.x() * z.x(), s.yy = I.x() + dz.y() * z.y(), s.zz = I.x() + dz.z() * z.z();
    s.xy = dz.x() * z.y(), s.xz = dz.x() * z.z(), s.yz = dz.y() * z.z();
    return s;
  }
  for (int c = 0; c < 3; ++c) {
    const Vec3<S> v = R.col(c), Iv = I[c] * v;
    s.xx += Iv.x() * v.x(), s.yy += Iv.y() * v.y(), s.zz += Iv.z() * v.z();
    s.xy += Iv.x() * v.y(), s.xz += Iv.x() * v.z(), s.yz += Iv.y() * v.z();
  }
  return s;
}

template <class S>
struct Axis {
  Vec3<S> a;       // world direction
  Vec3<S> frame_w; // drive axis only: angular velocity of the frame holding a (da/dt = frame_w x a)
};

template <class S>
struct LinkKinematics {
  Vec3<S> p_joint, p_com, p_end;
  // Poses only (Rates = false):
  Mat3<S> world_R_link;
  Mat3<S> world_R_parent;
  // With rates only (Rates = true):
  Vec3<S> w, alpha_bias;      // angular velocity, bias angular acceleration
  Vec3<S> v_com, a_com_bias;  // velocity and bias acceleration of C
  Sym3<S> inertia_world;      // R diag(I) R^T about C
};

inline constexpr int kMaxLinks = 8;  // Model::compile refuses more

template <class S>
struct Chain {
  std::array<LinkKinematics<S>, kMaxLinks> link;
  std::array<Axis<S>, 2 * kMaxLinks> axis;  // axis[j] for dof j (j < 2N), on link j / 2; the drive axis apart, on link 1
  Axis<S> drive;

  // Fills link[] and axes at (q, q', t). Rates = true (dynamics, energies) gives the rates and
  // inertias but not the poses' rotations (world_R_link, world_R_parent); Rates = false gives
  // poses only, with qd unused. NL > 0 fixes the number of links at compile time (so the loops
  // unroll); NL = 0 takes it from the model. The model is a Model with t a double, or for lanes
  // a LaneModel with a time per lane (lane_model.hpp). Defined in forward.hpp; kinematics.cpp
  // holds the double instances, tangent.cpp instantiates the dual ones, the lane kernels theirs.
  template <int NL, bool Rates, class ModelT, class Time>
  void forward(const ModelT& model, const S* q, const S* qd, Time t);
};

// R <- R * Rot_axis(angle) about local axis `col` (0 = x, 1 = y, 2 = z), in place; c, s are
// cos and sin of the angle (double for the prescribed drive angle).
template <class S, class T>
inline void rotate_local(Mat3<S>& R, int col, T c, T s) {
  const int i = (col + 1) % 3, k = (col + 2) % 3;
  const Vec3<S> ci = R.col(i), ck = R.col(k);
  R.col(i) = c * ci + s * ck;
  R.col(k) = c * ck - s * ci;
}

}  // namespace cardan::detail
