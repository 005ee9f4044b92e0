// Dynamics of N links on universal joints, for any N, by projecting Newton-Euler onto the joint
// axes (Kane's form of Lagrange's equations, docs/model.md Eq. 4):
//
//   sum_i J_i^T [ m_i (a_Ci + g X3) ] + J_wi^T [ I_i alpha_i + w_i x I_i w_i ] = -k q - c q'
//
// Joint dof j is a revolute axis a_j through the joint point P_l of its link l, so its
// Jacobian columns are (a_j x (C_i - P_l), a_j) for every link i >= l, and its generalized
// force is a_j . (moment about P_l of the wrenches of links l..N). Splitting the accelerations
// into q''-terms and the bias of chain.hpp gives M q'' = f with
//
//   M_jk = a_j . [ K_l a_k + s_l x (a_k x (P_l - P_m)) ]      (l = link of j >= m = link of k)
//   f_j  = -a_j . B_l - k q_j - c q'_j
//
// where, for the subchain l..N about P_l: s_l = sum m (C - P_l) is its first moment,
// K_l = sum I_i + m (|d|^2 1 - d d^T), d = C_i - P_l, its inertia, and B_l the moment of the
// bias wrenches m (a_C,bias + g X3), I alpha_bias + w x I w. All come from one backward pass
// (composite-rigid-body style), so the cost is O(N) for f and O(N^2) for M.
// The drive torque is the same projection on the drive axis psi_1 (docs/model.md).
//
// Written once for a scalar S: double (dynamics.cpp), or a dual number for exact tangents
// (tangent.cpp), or lanes of several trajectories with a model each (lane_model.hpp). Internal
// to src/model.
#pragma once

#include <algorithm>

#include "model/dynamics.hpp"

namespace cardan::detail {

// M (row-major, 2N x 2N) and f at (q, q', t) into plain arrays, from the chain's kinematics at
// that state (filled here) and the composites c[0..N-1] (scratch); the drive row too when
// drive_row is given. NL > 0 fixes the number of links at compile time. The model and t as for
// Chain::forward: a Model and a double, or lanes' models and times.
template <class S, int NL, class ModelT, class Time>
void equations_n(const ModelT& model, Chain<S>& chain, Composite<S>* c, const S* q, const S* qd, Time t, S* M,
                 S* f, S* drive_row, S* drive_bias) {
  const int n = NL > 0 ? NL : model.links(), dofs = 2 * n;
  chain.template forward<NL, true>(model, q, qd, t);

  // Backward pass: composites of links l..N about P_l. Kept per link for the mass matrix.
  for (int l = n - 1; l >= 0; --l) {
    const LinkKinematics<S>& k = chain.link[l];
    const auto& L = model.link[l];
    Composite<S>& here = c[l];
    const Vec3<S> r = k.p_com - k.p_joint;
    Vec3<S> acc = k.a_com_bias;
    acc.z() += model.gravity;
    const Vec3<S> force = L.mass * acc;
    const Vec3<S> spin = k.inertia_world * k.w;
    const Vec3<S> moment = cross<S>(r, force) + k.inertia_world * k.alpha_bias + cross<S>(k.w, spin);
    if (l + 1 < n) {
      // The subchain below, moved from P_{l+1} to P_l = P_{l+1} - delta.
      const Composite<S>& below = c[l + 1];
      const Vec3<S> delta = chain.link[l + 1].p_joint - k.p_joint;
      here.inertia = below.inertia;
      here.inertia.add_point(below.mass, delta);
      here.inertia.add_shift(below.first_moment, delta);
      here.mass = below.mass + L.mass;
      here.first_moment = below.first_moment + below.mass * delta + L.mass * r;
      here.force = below.force + force;
      here.moment = below.moment + cross<S>(delta, below.force) + moment;
    } else {
      here.inertia = Sym3<S>{};
      here.mass = L.mass;
      here.first_moment = L.mass * r;
      here.force = force;
      here.moment = moment;
    }
    here.inertia += k.inertia_world;
    here.inertia.add_point(L.mass, r);
  }

  // Inertial moment about P_l of the subchain below link l turning about axis a through
  // P_link(a); M_jk = a_j . u for the dofs j of link l. The lever is zero on link(a) itself.
  auto moment = [&](int l, const Axis<S>& ax, int axis_link) {
    const Composite<S>& C = c[l];
    Vec3<S> u = C.inertia * ax.a;
    if (l != axis_link) u += cross<S>(C.first_moment, cross<S>(ax.a, chain.link[l].p_joint - chain.link[axis_link].p_joint));
    return u;
  };
#pragma GCC unroll 16
  for (int k = 0; k < dofs; ++k) {
    const Axis<S>& ak = chain.axis[k];
#pragma GCC unroll 8
    for (int l = k / 2; l < n; ++l) {  // ak.link == k / 2; this form lets fixed NL unroll
      const Vec3<S> u = moment(l, ak, k / 2);
#pragma GCC unroll 2
      for (int j = std::max(2 * l, k); j < 2 * l + 2; ++j) {
        const S m = dot(chain.axis[j].a, u);
        M[j * dofs + k] = m;
        M[k * dofs + j] = m;
      }
    }
    const auto& L = model.link[k / 2];
    f[k] = -dot(ak.a, c[k / 2].moment) - L.stiffness * q[k] - L.damping * qd[k];
  }
  if (drive_row) {
    // M_psi,k = a_k . (moment about P_link(k) of the subchain below it turning about a_psi)
    for (int k = 0; k < dofs; ++k) drive_row[k] = dot(chain.axis[k].a, moment(k / 2, chain.drive, 0));
    *drive_bias = dot(chain.drive.a, c[0].moment);
  }
}

}  // namespace cardan::detail
