// Compiling a ModelSpec into a Model: checks once, decides once what the scene needs.
#include "model/model.hpp"

#include <cmath>
#include <stdexcept>

namespace cardan {

namespace {

void require(bool ok, int link, const char* field, const std::string& why) {
  if (!ok) {
    throw std::invalid_argument("model.link[" + std::to_string(link) + "]." + field + ": " + why);
  }
}

}  // namespace

Model Model::compile(const ModelSpec& spec) {
  if (spec.links.empty()) throw std::invalid_argument("model.link: the chain needs at least one link");
  if (spec.links.size() > max_links) {
    // The dynamics keep their matrices on the stack (16 x 16 at most) for speed.
    throw std::invalid_argument("model.link: at most 8 links (16 degrees of freedom) are supported, got " +
                                std::to_string(spec.links.size()));
  }
  if (!(spec.gravity >= 0) || !std::isfinite(spec.gravity)) throw std::invalid_argument("model.gravity: must be a finite number >= 0");
  if (!std::isfinite(spec.omega)) throw std::invalid_argument("model.omega: must be finite");
  if (!std::isfinite(spec.psi0)) throw std::invalid_argument("model.psi0: must be finite");
  Model m;
  m.kinematics = spec.kinematics;
  m.joint = &joint_kinematics(spec.kinematics);
  m.gravity = spec.gravity;
  m.omega = spec.omega;
  m.psi0 = spec.psi0;
  for (std::size_t i = 0; i < spec.links.size(); ++i) {
    const LinkSpec& s = spec.links[i];
    const int n = static_cast<int>(i);
    require(s.mass > 0 && std::isfinite(s.mass), n, "mass", "must be > 0");
    require(s.length > 0 && std::isfinite(s.length), n, "length", "must be > 0");
    require(s.com >= 0 && std::isfinite(s.com), n, "com", "must be >= 0");
    require(s.radius > 0 && std::isfinite(s.radius), n, "radius", "must be > 0");
    require(s.stiffness >= 0 && std::isfinite(s.stiffness), n, "stiffness", "must be >= 0");
    require(s.damping >= 0 && std::isfinite(s.damping), n, "damping", "must be >= 0");
    // A "cylinder" inertia is computed by the loader (and again by sweeps that change its shape).
    const Eigen::Vector3d inertia(s.inertia[0], s.inertia[1], s.inertia[2]);
    require(inertia.allFinite() && inertia.minCoeff() >= 0, n, "inertia", "components must be >= 0");
    m.link.push_back(Link{s.mass, s.length, s.com, inertia, s.stiffness, s.damping, s.radius});
  }
  const bool one_axisymmetric_gimbal = m.links() == 1 && m.kinematics == Kinematics::gimbal &&
                                       m.link[0].inertia.x() == m.link[0].inertia.y();
  if (spec.dynamics == DynamicsForm::closed_form) {
    if (!one_axisymmetric_gimbal) {
      throw std::invalid_argument(
          "model.dynamics: \"closed_form\" (the corrected Eq. 5) needs one gimbal link with I1 = I2");
    }
    m.use_closed_form = true;
  } else {
    m.use_closed_form = spec.dynamics == DynamicsForm::automatic && one_axisymmetric_gimbal;
  }
  return m;
}

bool Model::autonomous() const {
  // L depends on t only through psi. A drive about the fixed vertical (hooke) is a symmetry; a
  // drive that spins link 1 about its own axis (gimbal) is one only for a single axisymmetric link.
  if (joint->drive_is_symmetry || omega == 0.0) return true;
  return joint->drive_spins_link() && links() == 1 && link[0].inertia.x() == link[0].inertia.y();
}

std::vector<std::string> Model::state_names() const { return state_columns(static_cast<std::size_t>(links())); }

}  // namespace cardan
