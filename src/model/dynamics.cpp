// Dynamics of N links on universal joints, for any N, by projecting Newton-Euler onto the joint
// axes (Kane's form of Lagrange's equations, MODEL.md Eq. 4):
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
// The drive torque is the same projection on the drive axis psi_1 (MODEL.md).
#include "model/dynamics.hpp"

#include <cmath>
#include <string>

namespace cardan {

namespace {

using detail::Composite;
using detail::Sym3;

// Two links (4 x 4): block elimination on the links' 2 x 2 blocks, M = [A B; B^T C]:
//   y = A^-1 b1,  S = C - B^T A^-1 B,  x2 = S^-1 (b2 - B^T y),  x1 = y - A^-1 B x2,
// with the 2 x 2 inverses in closed form: two divisions where LDL^T needs four in sequence.
// The pivots are those of LDL^T: A00, det A / A00, S00, det S / S00.
void block_solve_4(const double* M, double* b) {
  const double a00 = M[0], a01 = M[1], a11 = M[5];
  const double b00 = M[2], b01 = M[3], b10 = M[6], b11 = M[7];
  const double c00 = M[10], c01 = M[11], c11 = M[15];
  const double scale = std::max(std::max(std::abs(a00), std::abs(a11)), std::max(std::abs(c00), std::abs(c11)));
  const double tiny = 1e-10 * scale;
  const double det_a = a00 * a11 - a01 * a01;
  if (!(a00 > tiny)) throw SingularMassMatrix(0, a00, scale);
  if (!(det_a > tiny * a00)) throw SingularMassMatrix(1, det_a / a00, scale);
  const double ia = 1.0 / det_a;
  // X = A^-1 B
  const double x00 = (a11 * b00 - a01 * b10) * ia, x01 = (a11 * b01 - a01 * b11) * ia;
  const double x10 = (a00 * b10 - a01 * b00) * ia, x11 = (a00 * b11 - a01 * b01) * ia;
  const double s00 = c00 - (b00 * x00 + b10 * x10), s01 = c01 - (b00 * x01 + b10 * x11),
               s11 = c11 - (b01 * x01 + b11 * x11);
  const double det_s = s00 * s11 - s01 * s01;
  if (!(s00 > tiny)) throw SingularMassMatrix(2, s00, scale);
  if (!(det_s > tiny * s00)) throw SingularMassMatrix(3, det_s / s00, scale);
  const double is = 1.0 / det_s;
  const double y0 = (a11 * b[0] - a01 * b[1]) * ia, y1 = (a00 * b[1] - a01 * b[0]) * ia;
  const double r0 = b[2] - (b00 * y0 + b10 * y1), r1 = b[3] - (b01 * y0 + b11 * y1);
  const double z0 = (s11 * r0 - s01 * r1) * is, z1 = (s00 * r1 - s01 * r0) * is;
  b[0] = y0 - (x00 * z0 + x01 * z1);
  b[1] = y1 - (x10 * z0 + x11 * z1);
  b[2] = z0;
  b[3] = z1;
}

// Solves M x = b in place by LDL^T (M symmetric positive definite, row-major n x n, n <= 16).
// Its pivots D_j are Cholesky's squared diagonal, without the square roots. Throws
// SingularMassMatrix on a pivot at rounding level.
template <int ND>
void ldlt_solve(int n_runtime, const double* M, double* b) {
  if constexpr (ND == 4) return block_solve_4(M, b);
  const int n = ND > 0 ? ND : n_runtime;
  double L[16 * 16], D[16], D_inv[16], v[16];
  double scale = 0;
  for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(M[i * n + i]));
  const double tiny = 1e-10 * scale;  // |phi - 90 deg| ~ 1e-5 rad for a point mass
  for (int j = 0; j < n; ++j) {
    double d = M[j * n + j];
    for (int k = 0; k < j; ++k) {
      v[k] = L[j * 16 + k] * D[k];
      d -= L[j * 16 + k] * v[k];
    }
    if (!(d > tiny)) throw SingularMassMatrix(j, d, scale);
    D[j] = d;
    D_inv[j] = 1.0 / d;
    for (int i = j + 1; i < n; ++i) {
      double s = M[i * n + j];
      for (int k = 0; k < j; ++k) s -= L[i * 16 + k] * v[k];
      L[i * 16 + j] = s * D_inv[j];
    }
  }
  for (int i = 0; i < n; ++i) {
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= L[i * 16 + k] * b[k];
    b[i] = s;
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = b[i] * D_inv[i];
    for (int k = i + 1; k < n; ++k) s -= L[k * 16 + i] * b[k];
    b[i] = s;
  }
}

}  // namespace

SingularMassMatrix::SingularMassMatrix(int dof_, double pivot_, double scale_)
    : std::runtime_error("singular mass matrix at dof " + std::to_string(dof_)),
      dof(dof_), pivot(pivot_), scale(scale_) {}

Dynamics::Dynamics(const Model& model) : model_(&model) {}

void Dynamics::equations(const double* q, const double* qd, double t, MatrixX& M, VectorX& f,
                         VectorX* drive_row, double* drive_bias) const {
  const int dofs = model_->dofs();
  double m[16 * 16], fv[16], row[16];
  double* r = drive_row ? row : nullptr;
  // The usual chains get loops of fixed length; the formulation is the same for all.
  switch (model_->links()) {
    case 1: equations_n<1>(q, qd, t, m, fv, r, drive_bias); break;
    case 2: equations_n<2>(q, qd, t, m, fv, r, drive_bias); break;
    case 3: equations_n<3>(q, qd, t, m, fv, r, drive_bias); break;
    default: equations_n<0>(q, qd, t, m, fv, r, drive_bias); break;
  }
  M.resize(dofs, dofs);
  f.resize(dofs);
  for (int i = 0; i < dofs; ++i) {
    f(i) = fv[i];
    for (int j = 0; j < dofs; ++j) M(i, j) = m[i * dofs + j];
  }
  if (drive_row) {
    drive_row->resize(dofs);
    for (int i = 0; i < dofs; ++i) (*drive_row)(i) = row[i];
  }
}

template <int NL>
void Dynamics::equations_n(const double* q, const double* qd, double t, double* M, double* f, double* drive_row,
                           double* drive_bias) const {
  const Model& model = *model_;
  const int n = NL > 0 ? NL : model.links(), dofs = 2 * n;
  chain_.template forward<NL, true>(model, q, qd, t);

  // Backward pass: composites of links l..N about P_l. Kept per link for the mass matrix.
  Composite* c = composites_.data();
  for (int l = n - 1; l >= 0; --l) {
    const detail::LinkKinematics& k = chain_.link[l];
    const Link& L = model.link[l];
    Composite& here = c[l];
    const Eigen::Vector3d r = k.p_com - k.p_joint;
    Eigen::Vector3d acc = k.a_com_bias;
    acc.z() += model.gravity;
    const Eigen::Vector3d force = L.mass * acc;
    const Eigen::Vector3d spin = k.inertia_world * k.w;
    const Eigen::Vector3d moment = r.cross(force) + k.inertia_world * k.alpha_bias + k.w.cross(spin);
    if (l + 1 < n) {
      // The subchain below, moved from P_{l+1} to P_l = P_{l+1} - delta.
      const Composite& below = c[l + 1];
      const Eigen::Vector3d delta = chain_.link[l + 1].p_joint - k.p_joint;
      here.inertia = below.inertia;
      here.inertia.add_point(below.mass, delta);
      here.inertia.add_shift(below.first_moment, delta);
      here.mass = below.mass + L.mass;
      here.first_moment = below.first_moment + below.mass * delta + L.mass * r;
      here.force = below.force + force;
      here.moment = below.moment + delta.cross(below.force) + moment;
    } else {
      here.inertia = Sym3{};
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
  auto moment = [&](int l, const detail::Axis& ax, int axis_link) {
    const Composite& C = c[l];
    Eigen::Vector3d u = C.inertia * ax.a;
    if (l != axis_link) u += C.first_moment.cross(ax.a.cross(chain_.link[l].p_joint - chain_.link[axis_link].p_joint));
    return u;
  };
#pragma GCC unroll 16
  for (int k = 0; k < dofs; ++k) {
    const detail::Axis& ak = chain_.axis[k];
#pragma GCC unroll 8
    for (int l = k / 2; l < n; ++l) {  // ak.link == k / 2; this form lets fixed NL unroll
      const Eigen::Vector3d u = moment(l, ak, k / 2);
#pragma GCC unroll 2
      for (int j = std::max(2 * l, k); j < 2 * l + 2; ++j) {
        const double m = chain_.axis[j].a.dot(u);
        M[j * dofs + k] = m;
        M[k * dofs + j] = m;
      }
    }
    const Link& L = model.link[k / 2];
    f[k] = -ak.a.dot(c[k / 2].moment) - L.stiffness * q[k] - L.damping * qd[k];
  }
  if (drive_row) {
    // M_psi,k = a_k . (moment about P_link(k) of the subchain below it turning about a_psi)
    for (int k = 0; k < dofs; ++k) drive_row[k] = chain_.axis[k].a.dot(moment(k / 2, chain_.drive, 0));
    *drive_bias = chain_.drive.a.dot(c[0].moment);
  }
}

template <int NL>
void Dynamics::accelerations_n(const double* q, const double* qd, double t, double* qdd) const {
  double M[16 * 16];
  equations_n<NL>(q, qd, t, M, qdd, nullptr, nullptr);  // f lands in qdd, then is solved in place
  ldlt_solve<2 * NL>(model_->dofs(), M, qdd);
}

void Dynamics::accelerations_general(const double* q, const double* qd, double t, double* qdd) const {
  switch (model_->links()) {
    case 1: return accelerations_n<1>(q, qd, t, qdd);
    case 2: return accelerations_n<2>(q, qd, t, qdd);
    case 3: return accelerations_n<3>(q, qd, t, qdd);
    default: return accelerations_n<0>(q, qd, t, qdd);
  }
}

void Dynamics::accelerations(const double* q, const double* qd, double t, double* qdd) const {
  if (model_->closed_form()) {
    closed_form_accelerations(*model_, q, qd, qdd);
    return;
  }
  accelerations_general(q, qd, t, qdd);
}

}  // namespace cardan
