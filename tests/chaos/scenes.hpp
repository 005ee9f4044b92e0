// The scenes the chaos tests run: the paper's links (m = 1, L = 20, e = 10, I = (0.005, 0.005, 33),
// k = 35.005, omega = 0.5) from a few starts, as scene text.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace cardan::test {

// One paper link (closed form): regular, quasi-periodic from (phi, theta) = (0.3, 0.2).
inline std::string paper_single(double damping = 0.0) {
  return R"(
[model]
omega = 0.5
[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005
damping = )" + std::to_string(damping) + R"(
[initial]
phi = [0.3]
theta = [0.2]
[integrator]
rtol = 1e-10
atol = 1e-10
)";
}

// The paper's double link from a start that is chaotic at every k of the k-series (the sheet's
// start before issue 12; scenes/kseries.toml now starts where the regimes coexist).
inline std::string paper_double(double damping = 0.0, const std::string& kinematics = "gimbal") {
  std::string link = R"(
[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005
damping = )" + std::to_string(damping) + "\n";
  return "[model]\nomega = 0.5\nkinematics = \"" + kinematics + "\"\n" + link + link + R"(
[initial]
phi = [0.2, -0.1]
theta = [0.1, 0.3]
[integrator]
rtol = 1e-10
atol = 1e-10
)";
}

// The paper's double link with link 2 without inertia, reaching phi_2 = 90 deg within 0.01 s
// (scenes/hard/zero_inertia_link2.toml in verner87): a singular mass matrix.
inline std::string zero_inertia_double() {
  std::string s = paper_double();
  const std::string inertia = "inertia = [0.005, 0.005, 33.0]", start = "phi = [0.2, -0.1]\ntheta = [0.1, 0.3]";
  s.replace(s.rfind(inertia), inertia.size(), "inertia = [0.0, 0.0, 0.0]");
  s.replace(s.find(start), start.size(), "phi = [0.0, 1.5697963]\ntheta = [0.0, 0.0]\ndphi = [0.0, 1.0]");
  return s;
}

inline SceneSpec scene_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return parse_scene(text, "test.toml", overrides);
}

}  // namespace cardan::test
