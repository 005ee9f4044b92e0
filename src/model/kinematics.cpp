// Forward kinematics of the chain (see chain.hpp for the recursion) and link poses for drawing.
#include <cmath>

#include "model/chain.hpp"
#include "model/sincos.hpp"

namespace cardan {
namespace detail {

template <int NL, bool Rates>
void Chain::forward(const Model& model, const double* q, const double* qd, double t) {
  const int n = NL > 0 ? NL : model.links();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), alpha = Eigen::Vector3d::Zero();
  Eigen::Vector3d P = Eigen::Vector3d::Zero(), vP = Eigen::Vector3d::Zero(), aP = Eigen::Vector3d::Zero();
  const double psi = model.drive_angle(t);

  for (int i = 0; i < n; ++i) {
    LinkKinematics& k = link[i];
    if constexpr (!Rates) k.world_R_parent = R;
    auto push = [&](int col, double angle, double rate, int dof) {
      Axis& ax = dof >= 0 ? axis[dof] : drive;
      ax.a = R.col(col);
      if (dof < 0) ax.frame_w = w;
      if constexpr (Rates) {
        alpha += w.cross(ax.a) * rate;
        w += ax.a * rate;
      }
      double sn, cs;
      sin_cos(angle, sn, cs);
      rotate_local(R, col, cs, sn);
    };
    const double phi = q[2 * i], theta = q[2 * i + 1];
    const double dphi = Rates ? qd[2 * i] : 0.0, dtheta = Rates ? qd[2 * i + 1] : 0.0;
    if (model.kinematics == Kinematics::gimbal) {
      push(1, theta, dtheta, 2 * i + 1);
      push(0, phi, dphi, 2 * i);
      if (i == 0) push(2, psi, model.omega, -1);
    } else {
      if (i == 0) push(2, psi, model.omega, -1);
      push(0, phi, dphi, 2 * i);
      push(1, theta, dtheta, 2 * i + 1);
    }
    const Link& L = model.link[i];
    const Eigen::Vector3d z = R.col(2);
    k.p_joint = P;
    k.p_com = P - L.com * z;
    k.p_end = P - L.length * z;
    if constexpr (!Rates) k.world_R_link = R;
    if constexpr (Rates) {
      k.inertia_world = rotated_inertia(R, L.inertia);
      const Eigen::Vector3d u = w.cross(z), tz = alpha.cross(z) + w.cross(u);
      k.w = w;
      k.alpha_bias = alpha;
      k.v_com = vP - L.com * u;
      k.a_com_bias = aP - L.com * tz;
      vP -= L.length * u;
      aP -= L.length * tz;
    }
    P = k.p_end;
  }
}

template void Chain::forward<0, true>(const Model&, const double*, const double*, double);
template void Chain::forward<0, false>(const Model&, const double*, const double*, double);
template void Chain::forward<1, true>(const Model&, const double*, const double*, double);
template void Chain::forward<2, true>(const Model&, const double*, const double*, double);
template void Chain::forward<3, true>(const Model&, const double*, const double*, double);

}  // namespace detail

void link_poses(const Model& model, std::span<const double> q, double t, std::vector<LinkPose>& out) {
  detail::Chain chain;
  chain.forward<0, false>(model, q.data(), nullptr, t);
  out.resize(model.links());
  for (int i = 0; i < model.links(); ++i) {
    const detail::LinkKinematics& k = chain.link[i];
    // The cross arm mounted in the parent's yoke is the first axis of the joint; the other arm
    // is fixed in the link (for link 1 under gimbal, in the shaft before the spin psi).
    const int first = model.kinematics == Kinematics::gimbal ? 2 * i + 1 : 2 * i;
    const int second = model.kinematics == Kinematics::gimbal ? 2 * i : 2 * i + 1;
    out[i] = LinkPose{k.world_R_link, k.p_joint, k.p_com, k.p_end,
                      chain.axis[first].a, chain.axis[second].a, k.world_R_parent};
  }
}

}  // namespace cardan
