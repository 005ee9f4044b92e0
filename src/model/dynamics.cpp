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

Eigen::Matrix3d point_inertia(double m, const Eigen::Vector3d& d) {
  return m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

using detail::Composite;

// Solves M x = b by Cholesky on a plain row-major copy (n <= 16): small fixed loops the compiler
// unrolls well. Throws SingularMassMatrix on a pivot at rounding level.
template <int ND>
void cholesky_solve(const MatrixX& M, VectorX& b) {
  const int n = ND > 0 ? ND : static_cast<int>(M.rows());
  double L[16 * 16], inv[16];
  double scale = 0;
  for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(M(i, i)));
  const double tiny = 1e-10 * scale;  // |phi - 90 deg| ~ 1e-5 rad for a point mass
  for (int j = 0; j < n; ++j) {
    double d = M(j, j);
    for (int k = 0; k < j; ++k) d -= L[j * 16 + k] * L[j * 16 + k];
    if (!(d > tiny)) throw SingularMassMatrix(j, d, scale);
    const double ljj = std::sqrt(d);
    inv[j] = 1.0 / ljj;
    for (int i = j + 1; i < n; ++i) {
      double s = M(i, j);
      for (int k = 0; k < j; ++k) s -= L[i * 16 + k] * L[j * 16 + k];
      L[i * 16 + j] = s * inv[j];
    }
  }
  for (int i = 0; i < n; ++i) {
    double s = b(i);
    for (int k = 0; k < i; ++k) s -= L[i * 16 + k] * b(k);
    b(i) = s * inv[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = b(i);
    for (int k = i + 1; k < n; ++k) s -= L[k * 16 + i] * b(k);
    b(i) = s * inv[i];
  }
}

}  // namespace

SingularMassMatrix::SingularMassMatrix(int dof_, double pivot_, double scale_)
    : std::runtime_error("singular mass matrix at dof " + std::to_string(dof_)),
      dof(dof_), pivot(pivot_), scale(scale_) {}

Dynamics::Dynamics(const Model& model) : model_(&model) {
  M_.resize(model.dofs(), model.dofs());
  f_.resize(model.dofs());
}

void Dynamics::equations(const double* q, const double* qd, double t, MatrixX& M, VectorX& f,
                         VectorX* drive_row, double* drive_bias) const {
  // The usual chains get loops of fixed length; the formulation is the same for all.
  switch (model_->links()) {
    case 1: return equations_n<1>(q, qd, t, M, f, drive_row, drive_bias);
    case 2: return equations_n<2>(q, qd, t, M, f, drive_row, drive_bias);
    case 3: return equations_n<3>(q, qd, t, M, f, drive_row, drive_bias);
    default: return equations_n<0>(q, qd, t, M, f, drive_row, drive_bias);
  }
}

template <int NL>
void Dynamics::equations_n(const double* q, const double* qd, double t, MatrixX& M, VectorX& f,
                           VectorX* drive_row, double* drive_bias) const {
  const Model& model = *model_;
  const int n = NL > 0 ? NL : model.links(), dofs = 2 * n;
  chain_.template forward<NL>(model, q, qd, t, true);
  const Eigen::Vector3d up(0, 0, 1);

  // Backward pass: composites of links l..N about P_l. Kept per link for the mass matrix.
  Composite* c = composites_.data();
  for (int l = n - 1; l >= 0; --l) {
    const detail::LinkKinematics& k = chain_.link[l];
    const Link& L = model.link[l];
    Composite& here = c[l];
    here = Composite{};
    if (l + 1 < n) {
      const Composite& below = c[l + 1];
      const Eigen::Vector3d delta = chain_.link[l + 1].p_joint - k.p_joint;
      const double sd = below.first_moment.dot(delta);
      here.mass = below.mass;
      here.first_moment = below.first_moment + below.mass * delta;
      here.inertia = below.inertia + point_inertia(below.mass, delta) + 2 * sd * Eigen::Matrix3d::Identity() -
                     below.first_moment * delta.transpose() - delta * below.first_moment.transpose();
      here.force = below.force;
      here.moment = below.moment + delta.cross(below.force);
    }
    const Eigen::Vector3d r = k.p_com - k.p_joint;
    const Eigen::Vector3d force = L.mass * (k.a_com_bias + model.gravity * up);
    const Eigen::Vector3d spin = k.inertia_world * k.w;
    here.mass += L.mass;
    here.first_moment += L.mass * r;
    here.inertia += k.inertia_world + point_inertia(L.mass, r);
    here.force += force;
    here.moment += r.cross(force) + k.inertia_world * k.alpha_bias + k.w.cross(spin);
  }

  M.resize(dofs, dofs);
  f.resize(dofs);
  // Column k: the subchain below each link l >= link(k) turns about a_k through P_link(k);
  // its inertial moment about P_l is u, and M_jk = a_j . u for the dofs j of link l.
  auto moment = [&](int l, const detail::Axis& ak) {
    const Composite& C = c[l];
    const Eigen::Vector3d lever = chain_.link[l].p_joint - chain_.link[ak.link].p_joint;
    return Eigen::Vector3d(C.inertia * ak.a + C.first_moment.cross(ak.a.cross(lever)));
  };
  for (int k = 0; k < dofs; ++k) {
    const detail::Axis& ak = chain_.axis[k];
    for (int l = ak.link; l < n; ++l) {
      const Eigen::Vector3d u = moment(l, ak);
      for (int j = std::max(2 * l, k); j < 2 * l + 2; ++j) {
        const double m = chain_.axis[j].a.dot(u);
        M(j, k) = m;
        M(k, j) = m;
      }
    }
    const Link& L = model.link[ak.link];
    f(k) = -ak.a.dot(c[ak.link].moment) - L.stiffness * q[k] - L.damping * qd[k];
  }
  if (drive_row) {
    drive_row->resize(dofs);
    // M_psi,k = a_k . (moment about P_link(k) of the subchain below it turning about a_psi)
    for (int k = 0; k < dofs; ++k) (*drive_row)(k) = chain_.axis[k].a.dot(moment(chain_.axis[k].link, chain_.drive));
    *drive_bias = chain_.drive.a.dot(c[0].moment);
  }
}

template <int NL>
void Dynamics::accelerations_n(const double* q, const double* qd, double t, double* qdd) const {
  equations_n<NL>(q, qd, t, M_, f_, nullptr, nullptr);
  cholesky_solve<2 * NL>(M_, f_);
  const int dofs = NL > 0 ? 2 * NL : model_->dofs();
  for (int i = 0; i < dofs; ++i) qdd[i] = f_(i);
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
