// A small scan scene for the tests: the paper's double link (scenes/kseries.toml's model), a
// 4 x 3 plane of the joint stiffness k against link 2's initial angle phi_2(0), few periods.
#pragma once

#include <string>

namespace cardan::test {

inline std::string scan_scene_text(const std::string& outputs = "") {
  return R"(
[scene]
name = "scan_test"

[model]
kinematics = "gimbal"
omega = 0.5

[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005
radius = 0.1

[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005
radius = 0.1

[initial]
phi = [0.2, -0.1]
theta = [0.1, 0.3]

[integrator]
rtol = 1e-8
atol = 1e-8

[scan]
indicator = "megno"
periods = 20
x = {key = "model.link[*].stiffness", from = 33.0, to = 37.5, count = 4}
y = {key = "initial.phi[1]", values = [0.001, 0.1, 0.3]}
)" + outputs;
}

}  // namespace cardan::test
