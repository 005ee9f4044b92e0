// The scenes the basin tests run, as scene text: one damped link on a [scan] plane of its two
// initial angles, with the kinematics, drive, inertia and damping each test needs.
#pragma once

#include <string>

#include "io/format.hpp"
#include "scene/scene.hpp"

namespace cardan::test {

struct LinkCase {
  std::string kinematics = "gimbal";
  double omega = 0.5;
  std::string inertia = "[0.005, 0.005, 33.0]";   // the paper's
  double stiffness = 35.005;
  double damping = 20.0;
  double half_width = 1.0;                         // starts in [-w, w]^2 of (phi_1(0), theta_1(0))
  int count = 4;                                   // per axis
  double tol = 1e-10;                              // rtol = atol
};

inline std::string link_scene(const LinkCase& c) {
  const std::string w = format_number(c.half_width), n = std::to_string(c.count);
  return "[model]\nkinematics = \"" + c.kinematics + "\"\nomega = " + format_number(c.omega) +
         "\n[[model.link]]\nmass = 1.0\nlength = 20.0\ncom = 10.0\ninertia = " + c.inertia +
         "\nstiffness = " + format_number(c.stiffness) + "\ndamping = " + format_number(c.damping) +
         "\n[initial]\nphi = [0.0]\ntheta = [0.0]\n[integrator]\nrtol = " + format_number(c.tol) +
         "\natol = " + format_number(c.tol) + "\n[scan]\nx = {key = \"initial.phi[0]\", from = -" + w + ", to = " + w +
         ", count = " + n + "}\ny = {key = \"initial.theta[0]\", from = -" + w + ", to = " + w + ", count = " + n + "}\n";
}

inline SceneSpec link_spec(const LinkCase& c) { return parse_scene(link_scene(c), "basins_test.toml"); }

}  // namespace cardan::test
