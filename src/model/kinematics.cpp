// Forward kinematics of the chain (see chain.hpp for the recursion), walking the joints' axis
// stacks of the registry (joint_kinematics.hpp), and link poses for drawing.
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>

#include "model/chain.hpp"
#include "model/sincos.hpp"

namespace cardan {
namespace detail {

// The axis stack of joint 1 (First) or of joints i >= 2 of registry entry KI.
template <std::size_t KI, bool First>
constexpr const auto& stack_of() {
  if constexpr (First) {
    return kJointKinematics[KI].first;
  } else {
    return kJointKinematics[KI].other;
  }
}

// Calls f(local, coord) for each axis of the stack, outermost first, both as compile-time
// constants: the stack is data, but each axis's column and coordinate reach the code as constants.
template <std::size_t KI, bool First, class F>
inline void for_each_axis(F&& f) {
  [&]<std::size_t... A>(std::index_sequence<A...>) {
    (f(std::integral_constant<int, stack_of<KI, First>()[A].local>{},
       std::integral_constant<JointCoord, stack_of<KI, First>()[A].coord>{}),
     ...);
  }(std::make_index_sequence<stack_of<KI, First>().size()>{});
}

// Chain::forward for registry entry KI.
template <int NL, bool Rates, std::size_t KI>
void forward_as(Chain& chain, const Model& model, const double* q, const double* qd, double t) {
  const int n = NL > 0 ? NL : model.links();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), alpha = Eigen::Vector3d::Zero();
  Eigen::Vector3d P = Eigen::Vector3d::Zero(), vP = Eigen::Vector3d::Zero(), aP = Eigen::Vector3d::Zero();
  const double psi = model.drive_angle(t);

  // Link i: its joint's axes, then its points and rates.
  auto link_step = [&](int i, auto first) {
    LinkKinematics& k = chain.link[i];
    if constexpr (!Rates) k.world_R_parent = R;
    for_each_axis<KI, decltype(first)::value>([&](auto local, auto coord) {
      constexpr int col = decltype(local)::value;
      constexpr JointCoord c = decltype(coord)::value;
      Axis* ax;
      double angle, rate;
      if constexpr (c == JointCoord::psi) {
        ax = &chain.drive;
        angle = psi;
        rate = model.omega;
      } else {
        const int dof = dof_of(c, i);
        ax = &chain.axis[dof];
        angle = q[dof];
        rate = Rates ? qd[dof] : 0.0;
      }
      ax->a = R.col(col);
      if constexpr (c == JointCoord::psi) ax->frame_w = w;
      if constexpr (Rates) {
        alpha += w.cross(ax->a) * rate;
        w += ax->a * rate;
      }
      double sn, cs;
      sin_cos(angle, sn, cs);
      rotate_local(R, col, cs, sn);
    });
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
  };
  link_step(0, std::true_type{});
  for (int i = 1; i < n; ++i) link_step(i, std::false_type{});
}

template <int NL, bool Rates>
void Chain::forward(const Model& model, const double* q, const double* qd, double t) {
  const auto key = static_cast<std::size_t>(model.joint->key);
  [&]<std::size_t... KI>(std::index_sequence<KI...>) {
    ((key == KI ? forward_as<NL, Rates, KI>(*this, model, q, qd, t) : void()), ...);
  }(std::make_index_sequence<kJointKinematics.size()>{});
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
    // The cross arm mounted in the parent's yoke, and the one fixed in the link (for link 1
    // under gimbal, in the shaft before the spin psi).
    const int yoke = dof_of(model.joint->yoke, i), inner = dof_of(model.joint->inner, i);
    out[i] = LinkPose{k.world_R_link, k.p_joint, k.p_com, k.p_end,
                      chain.axis[yoke].a, chain.axis[inner].a, k.world_R_parent};
  }
}

}  // namespace cardan
