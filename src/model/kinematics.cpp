// Link poses for drawing; and the double instances of the forward kinematics (forward.hpp).
#include "model/forward.hpp"

namespace cardan {
namespace detail {

template void Chain<double>::forward<0, true>(const Model&, const double*, const double*, double);
template void Chain<double>::forward<0, false>(const Model&, const double*, const double*, double);
template void Chain<double>::forward<1, true>(const Model&, const double*, const double*, double);
template void Chain<double>::forward<2, true>(const Model&, const double*, const double*, double);
template void Chain<double>::forward<3, true>(const Model&, const double*, const double*, double);

}  // namespace detail

void link_poses(const Model& model, std::span<const double> q, double t, std::vector<LinkPose>& out) {
  detail::Chain<double> chain;
  chain.forward<0, false>(model, q.data(), nullptr, t);
  out.resize(model.links());
  for (int i = 0; i < model.links(); ++i) {
    const detail::LinkKinematics<double>& k = chain.link[i];
    // The cross arm mounted in the parent's yoke, and the one fixed in the link (for link 1
    // under gimbal, in the shaft before the spin psi).
    const int yoke = dof_of(model.joint->yoke, i), inner = dof_of(model.joint->inner, i);
    out[i] = LinkPose{k.world_R_link, k.p_joint, k.p_com, k.p_end,
                      chain.axis[yoke].a, chain.axis[inner].a, k.world_R_parent};
  }
}

}  // namespace cardan
