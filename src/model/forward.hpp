// The definition of Chain<S>::forward (chain.hpp): the forward kinematics, walking the joints'
// axis stacks of the registry (joint_kinematics.hpp). Internal to src/model: kinematics.cpp
// instantiates it for double, tangent.cpp for dual numbers, the lane evaluators for lanes
// (lane_model.hpp).
#pragma once

#include <cstddef>
#include <type_traits>
#include <utility>

#include "model/chain.hpp"
#include "model/dual.hpp"
#include "model/sincos.hpp"

namespace cardan::detail {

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

// sin and cos of the drive angle psi: sin_cos for a Model; lanes' models have them ready for the
// lanes' times (lane_model.hpp).
inline void drive_sin_cos(const Model&, double psi, double& s, double& c) { sin_cos(psi, s, c); }

// Chain::forward for registry entry KI.
template <class S, int NL, bool Rates, std::size_t KI, class ModelT, class Time>
void forward_as(Chain<S>& chain, const ModelT& model, const S* q, const S* qd, Time t) {
  const int n = NL > 0 ? NL : model.links();
  Mat3<S> R = Mat3<S>::Identity();
  Vec3<S> w = Vec3<S>::Zero(), alpha = Vec3<S>::Zero();
  Vec3<S> P = Vec3<S>::Zero(), vP = Vec3<S>::Zero(), aP = Vec3<S>::Zero();
  const auto psi = model.drive_angle(t);

  // Link i: its joint's axes, then its points and rates.
  auto link_step = [&](int i, auto first) {
    LinkKinematics<S>& k = chain.link[i];
    if constexpr (!Rates) k.world_R_parent = R;
    for_each_axis<KI, decltype(first)::value>([&](auto local, auto coord) {
      constexpr int col = decltype(local)::value;
      constexpr JointCoord c = decltype(coord)::value;
      // The axis turns the frame by `angle` at `rate` (psi, omega: plain doubles for the drive).
      auto turn = [&](Axis<S>& ax, const auto& angle, const auto& rate) {
        ax.a = R.col(col);
        if constexpr (c == JointCoord::psi) ax.frame_w = w;
        if constexpr (Rates) {
          alpha += cross<S>(w, ax.a) * rate;
          w += ax.a * rate;
        }
        std::remove_cvref_t<decltype(angle)> sn, cs;
        if constexpr (c == JointCoord::psi) {
          drive_sin_cos(model, angle, sn, cs);
        } else {
          sin_cos(angle, sn, cs);
        }
        rotate_local(R, col, cs, sn);
      };
      if constexpr (c == JointCoord::psi) {
        turn(chain.drive, psi, model.omega);
      } else {
        const int dof = dof_of(c, i);
        if constexpr (Rates) {
          turn(chain.axis[dof], q[dof], qd[dof]);
        } else {
          turn(chain.axis[dof], q[dof], 0.0);
        }
      }
    });
    const auto& L = model.link[i];
    const Vec3<S> z = R.col(2);
    k.p_joint = P;
    k.p_com = P - L.com * z;
    k.p_end = P - L.length * z;
    if constexpr (!Rates) k.world_R_link = R;
    if constexpr (Rates) {
      k.inertia_world = rotated_inertia(R, L);
      const Vec3<S> u = cross<S>(w, z), tz = cross<S>(alpha, z) + cross<S>(w, u);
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

template <class S>
template <int NL, bool Rates, class ModelT, class Time>
void Chain<S>::forward(const ModelT& model, const S* q, const S* qd, Time t) {
  const auto key = static_cast<std::size_t>(model.joint->key);
  [&]<std::size_t... KI>(std::index_sequence<KI...>) {
    ((key == KI ? forward_as<S, NL, Rates, KI>(*this, model, q, qd, t) : void()), ...);
  }(std::make_index_sequence<kJointKinematics.size()>{});
}

}  // namespace cardan::detail
