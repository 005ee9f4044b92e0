// The compiled model of an N-link chain on universal joints (docs/model.md).
//
// A Model is built once from a ModelSpec and never changes while stepping. State is passed
// explicitly as x = (q, q'), q = (phi_1, theta_1, ..., phi_N, theta_N), so x has 4N entries.
// Scratch space for the dynamics lives in a Workspace, one per thread.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/joint_kinematics.hpp"
#include "scene/spec.hpp"

namespace cardan {

struct Link {
  double mass;                 // kg
  double length;               // L: joint to next joint, m
  double com;                  // e: joint to centre of mass, m
  Eigen::Vector3d inertia;     // I1, I2, I3 about the centre of mass in the link frame, kg m^2
  double stiffness;            // N m/rad
  double damping;              // N m s/rad
  double radius;               // m (drawing)
};

class Model {
 public:
  // Validates and compiles; throws std::invalid_argument naming the link and field.
  static Model compile(const ModelSpec& spec);

  int links() const { return static_cast<int>(link.size()); }
  int dofs() const { return 2 * links(); }
  int state_size() const { return 4 * links(); }
  double drive_angle(double t) const { return omega * t + psi0; }
  // True when the closed form of the corrected Eq. (5) is used for q''.
  bool closed_form() const { return use_closed_form; }
  // True when L has no explicit t: the Jacobi integral is conserved without damping.
  bool autonomous() const;
  // Names of the state columns: phi1, theta1, ..., dphi1, dtheta1, ...
  std::vector<std::string> state_names() const;

  Kinematics kinematics = Kinematics::gimbal;
  const JointKinematics* joint = &joint_kinematics(Kinematics::gimbal);  // the registry entry of `kinematics`
  double gravity = 9.81;
  double omega = 0.0;
  double psi0 = 0.0;
  std::vector<Link> link;
  bool use_closed_form = false;
};

// Where each link is at (q, t), for drawing and for tests. Frames in names: world_R_link maps
// link-frame vectors to the fixed frame; the link lies along its local -z axis.
struct LinkPose {
  Eigen::Matrix3d world_R_link;
  Eigen::Vector3d world_p_joint;   // P_i, the universal joint above the link
  Eigen::Vector3d world_p_com;     // C_i
  Eigen::Vector3d world_p_end;     // P_{i+1}
  Eigen::Vector3d cross_axis_outer;// world direction of the cross arm fixed in the parent (yoke side)
  Eigen::Vector3d cross_axis_inner;// world direction of the cross arm fixed in the link
  Eigen::Matrix3d world_R_parent;  // frame the joint is mounted in (identity for link 1)
};
void link_poses(const Model& model, std::span<const double> q, double t, std::vector<LinkPose>& out);

}  // namespace cardan
