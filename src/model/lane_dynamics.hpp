// The dynamics of W trajectories at once, one per lane of a vector register: x' = F(x, t) for W
// states, each with its own Model and its own time, lane l bit for bit what Dynamics gives for
// lane l alone (docs/ensembles.md says why). The integrator's ensembles (integrate/ensemble.hpp)
// step their lanes with it.
//
// Widths: 2 (SSE2 pairs, in every x86-64 build; GCC's generic vectors elsewhere) and 4 (AVX2,
// compiled in one unit with -mavx2 and picked only when the CPU has AVX2). The lanes of one
// evaluator share the branches of the dynamics (LaneShape), not the numbers.
#pragma once

#include <array>
#include <memory>

#include "model/chain.hpp"
#include "model/model.hpp"

namespace cardan {

inline constexpr int kMaxLanes = 4;

// The AVX2 units see Eigen with AVX's 32-byte alignment, the others with SSE2's 16, so what they
// share must not hold an Eigen type whose alignment that changes (a Vector3d has none).
static_assert(alignof(Link) == alignof(double) && alignof(Model) == alignof(void*),
              "Model and Link must keep the same layout in the AVX2 units and the others");

// What the models of one evaluator's lanes share: the branches the dynamics take (the number of
// links, the kinematics, the closed form, which links have I1 = I2). Masses, lengths, inertias,
// stiffnesses, damping, gravity, omega and psi0 may differ from lane to lane.
struct LaneShape {
  int links = 0;
  Kinematics kinematics = Kinematics::gimbal;
  bool closed_form = false;
  std::array<bool, detail::kMaxLinks> axisymmetric{};

  static LaneShape of(const Model& model);
  bool operator==(const LaneShape&) const = default;
};

// The first pivot check a lane failed, as detail::LostPivot carries it.
struct LanePivot {
  int dof = 0;
  double pivot = 0, diagonal = 0, scale = 0;
};

// W lanes' dynamics; one per thread (it holds scratch).
class LaneDynamics {
 public:
  // Defined in lane_dynamics.cpp, so that the class's code is compiled there and not in the AVX2 unit.
  virtual ~LaneDynamics();

  // Lane l's model from now on; it must be of this evaluator's shape (LaneShape::of).
  virtual void set_model(int lane, const Model& model) = 0;
  // dxdt = F(x, t) in every lane: entry m of lane l at x[m W + l] (4N entries per lane, the layout
  // of dxdt too), lane l's time t[l]. Bit l of the result is set when lane l's mass matrix is
  // singular, with its first failed pivot in pivots[l] (where Dynamics would have thrown); every
  // other lane is exact.
  virtual unsigned evaluate(const double* x, const double* t, double* dxdt, LanePivot* pivots) = 0;
  // The variational system's evaluators (make_lane_tangent_dynamics): lane l's quadratures run
  // from time t0 on, or not at all. The plain evaluator has none (std::logic_error).
  virtual void set_quadratures(int lane, bool counting, double t0);
};

// Whether this machine runs `width` lanes: 2 always, 4 on a CPU with AVX2 (in an x86-64 build).
bool lanes_available(int width);

// An evaluator of `width` (2 or 4, available) lanes for models of `shape`.
std::unique_ptr<LaneDynamics> make_lane_dynamics(int width, const LaneShape& shape);

// The same for the variational system with one tangent vector and MEGNO's quadratures
// (integrate/tangent_system.hpp): a lane's state is s = (x, v, w, u, p), 8N + 3 entries, laid out
// as evaluate's x, and evaluate gives ds/dt, lane l bit for bit TangentSystem::rhs of lane l alone.
std::unique_ptr<LaneDynamics> make_lane_tangent_dynamics(int width, const LaneShape& shape);

}  // namespace cardan
