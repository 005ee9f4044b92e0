// One axisymmetric gimbal link: the corrected Eq. (5) of MODEL.md, from the Lagrangian
//   T = 1/2 J1 (phi'^2 + cos^2(phi) theta'^2) + 1/2 I3 (omega - theta' sin(phi))^2,  J1 = I1 + m e^2,
//   V = m g e (-cos phi cos theta),  U = k/2 (phi^2 + theta^2),
// with joint damping -c phi', -c theta':
//   J1 phi''                              = -k phi   - m g e sin(phi) cos(theta)
//                                           - theta' cos(phi) [I3 omega + (J1 - I3) theta' sin(phi)] - c phi'
//   (J1 cos^2 phi + I3 sin^2 phi) theta'' = -k theta - m g e cos(phi) sin(theta)
//                                           + phi' [(J1 - I3) theta' sin(2 phi) + I3 omega cos(phi)] - c theta'
#include <cmath>

#include "model/dynamics.hpp"

namespace cardan {

void closed_form_accelerations(const Model& model, const double* q, const double* qd, double* qdd) {
  const Link& L = model.link[0];
  const double phi = q[0], theta = q[1], dphi = qd[0], dtheta = qd[1];
  const double J1 = L.inertia.x() + L.mass * L.com * L.com, I3 = L.inertia.z();
  const double mge = L.mass * model.gravity * L.com, w = model.omega;
  const double sp = std::sin(phi), cp = std::cos(phi), st = std::sin(theta), ct = std::cos(theta);
  const double m22 = J1 * cp * cp + I3 * sp * sp;
  if (!(m22 > 1e-10 * J1)) throw SingularMassMatrix(1, m22, J1);
  qdd[0] = (-L.stiffness * phi - mge * sp * ct - dtheta * cp * (I3 * w + (J1 - I3) * dtheta * sp) -
            L.damping * dphi) / J1;
  qdd[1] = (-L.stiffness * theta - mge * cp * st + dphi * ((J1 - I3) * dtheta * 2 * sp * cp + I3 * w * cp) -
            L.damping * dtheta) / m22;
}

}  // namespace cardan
