// One axisymmetric gimbal link: the corrected Eq. (5) of docs/model.md, from the Lagrangian
//   T = 1/2 J1 (phi'^2 + cos^2(phi) theta'^2) + 1/2 I3 (omega - theta' sin(phi))^2,  J1 = I1 + m e^2,
//   V = m g e (-cos phi cos theta),  U = k/2 (phi^2 + theta^2),
// with joint damping -c phi', -c theta':
//   J1 phi''                              = -k phi   - m g e sin(phi) cos(theta)
//                                           - theta' cos(phi) [I3 omega + (J1 - I3) theta' sin(phi)] - c phi'
//   (J1 cos^2 phi + I3 sin^2 phi) theta'' = -k theta - m g e cos(phi) sin(theta)
//                                           + phi' [(J1 - I3) theta' sin(2 phi) + I3 omega cos(phi)] - c theta'
// Written for a scalar S: double (closed_form.cpp), or a dual number, whose derivatives make
// it its own exact tangent (tangent.cpp), or lanes with a model per lane (lane_model.hpp), which
// report a singular lane to `fail` instead of throwing. Internal to src/model.
#pragma once

#include <cmath>

#include "model/dual.hpp"
#include "model/dynamics.hpp"
#include "scene/chain_limits.hpp"

namespace cardan::detail {

// Inlined, so closed_form_accelerations is the same code as before it was a template.
template <class S, class ModelT, class Fail = ThrowSingular>
[[gnu::always_inline]] inline void closed_form(const ModelT& model, const S* q, const S* qd, S* qdd, Fail&& fail = {}) {
  using std::cos;
  using std::sin;
  const auto& L = model.link[0];
  const S phi = q[0], theta = q[1], dphi = qd[0], dtheta = qd[1];
  const Param<S> J1 = L.inertia.x() + L.mass * L.com * L.com, I3 = L.inertia.z();
  const Param<S> mge = L.mass * model.gravity * L.com, w = model.omega;
  const S sp = sin(phi), cp = cos(phi), st = sin(theta), ct = cos(theta);
  const S m22 = J1 * cp * cp + I3 * sp * sp;
  fail(value_of(m22) > mass_pivot_floor * J1, 1, value_of(m22), value_of(m22), J1);
  qdd[0] = (-L.stiffness * phi - mge * sp * ct - dtheta * cp * (I3 * w + (J1 - I3) * dtheta * sp) -
            L.damping * dphi) / J1;
  qdd[1] = (-L.stiffness * theta - mge * cp * st + dphi * ((J1 - I3) * dtheta * 2 * sp * cp + I3 * w * cp) -
            L.damping * dtheta) / m22;
}

}  // namespace cardan::detail
