// The paper's double link as scene text, for tests that add their own tables to it.
#pragma once

#include <string>

namespace cardan::test {

inline const std::string paper_double_link = R"([model]
omega = 0.5
[[model.link]]
mass = 1
length = 20
com = 10
inertia = [0.005, 0.005, 33]
stiffness = 35.005
[[model.link]]
mass = 1
length = 20
com = 10
inertia = [0.005, 0.005, 33]
stiffness = 35.005
[initial]
phi = [0.3, 0.1]
theta = [0.2, 0.1]
)";

}  // namespace cardan::test
