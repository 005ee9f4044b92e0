// Energies and invariants of a state (docs/model.md "Energies", "Checks" 2-3).
//
// T is quadratic in the rates (q', psi'): T = T2 + T1 + T0 with T2 = 1/2 q'^T M q' and
// T0 = 1/2 omega^2 M_psi,psi, so the Jacobi integral h = sum q' dL/dq' - L = T2 - T0 + V + U.
// L depends on t only through psi_1 = omega t + psi0, so dL/dt|explicit = omega dL/dpsi at fixed
// (q, q'). With a_psi the drive axis and da/dt = W x a (W the angular velocity of its frame),
//   dC_i/dpsi = a x C_i  =>  d(v_Ci)/dpsi = d/dt(a x C_i) = (da/dt) x C_i + a x v_Ci,
//   d(1/2 w_i . I_i w_i)/dpsi = (da/dt) . I_i w_i,
//   dV/dpsi = sum m_i g X3 . (a x C_i).
#include "model/energy.hpp"

#include "model/dynamics.hpp"

namespace cardan {

Energies energies(const Model& model, std::span<const double> q, std::span<const double> qd, double t) {
  Dynamics dyn(model);
  MatrixX M;
  VectorX f, drive_row;
  double drive_bias = 0;
  dyn.equations(q.data(), qd.data(), t, M, f, &drive_row, &drive_bias);
  const detail::Chain<double>& chain = dyn.chain();
  const int dofs = model.dofs();
  Eigen::Map<const Eigen::VectorXd> rates(qd.data(), dofs);

  Energies e;
  const detail::Axis<double>& drive = chain.drive;
  const Eigen::Vector3d drive_rate = drive.frame_w.cross(drive.a);
  double dT_dpsi = 0, dV_dpsi = 0, M_psipsi = 0;
  const Eigen::Vector3d up(0, 0, 1);
  for (int i = 0; i < model.links(); ++i) {
    const detail::LinkKinematics<double>& k = chain.link[i];
    const Link& L = model.link[i];
    e.T += 0.5 * L.mass * k.v_com.squaredNorm() + 0.5 * k.w.dot(k.inertia_world * k.w);
    e.V += L.mass * model.gravity * k.p_com.z();
    e.U += 0.5 * L.stiffness * (q[2 * i] * q[2 * i] + q[2 * i + 1] * q[2 * i + 1]);
    e.dissipation += L.damping * (qd[2 * i] * qd[2 * i] + qd[2 * i + 1] * qd[2 * i + 1]);
    const Eigen::Vector3d lever = drive.a.cross(k.p_com);
    dT_dpsi += L.mass * k.v_com.dot(drive_rate.cross(k.p_com) + drive.a.cross(k.v_com)) +
               drive_rate.dot(k.inertia_world * k.w);
    dV_dpsi += L.mass * model.gravity * up.dot(lever);
    M_psipsi += L.mass * lever.squaredNorm() + drive.a.dot(k.inertia_world * drive.a);
  }
  const double T2 = 0.5 * rates.dot(M * rates);
  const double T0 = 0.5 * model.omega * model.omega * M_psipsi;
  e.h = T2 - T0 + e.V + e.U;
  e.dLdt = model.omega * (dT_dpsi - dV_dpsi);

  // Last: this reuses the evaluator's scratch, which `chain` refers to.
  VectorX qdd(dofs);
  dyn.accelerations(q.data(), qd.data(), t, qdd.data());
  e.drive_torque = drive_row.dot(qdd) + drive_bias;
  return e;
}

}  // namespace cardan
