// The lane evaluators of width 2 (plain and variational) in the build's baseline instruction set
// (SSE2 on x86-64).
#include "model/lane_tangent_model.hpp"

namespace cardan::detail {

namespace {
struct Baseline {};
}  // namespace

LaneDynamics* new_lane_dynamics_sse2(const LaneShape& shape) { return new LaneDynamicsFor<2, Baseline>(shape); }

LaneDynamics* new_lane_tangent_sse2(const LaneShape& shape) { return new LaneTangentFor<2, Baseline>(shape); }

}  // namespace cardan::detail
