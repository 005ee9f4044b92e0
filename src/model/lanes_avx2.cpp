// The lane evaluator of width 4, compiled with -mavx2 (without FMA, and with the project's
// -ffp-contract=off: the same roundings as every other unit). Only called on CPUs with AVX2
// (lane_dynamics.cpp). Everything instantiated here is on a type of this file's anonymous
// namespace, so no function compiled with AVX instructions has external linkage but the factory
// (tests/sim/lanes_symbols_test.sh checks the object file).
#include "model/lane_tangent_model.hpp"

namespace cardan::detail {

namespace {
struct Avx2 {};
}  // namespace

LaneDynamics* new_lane_dynamics_avx2(const LaneShape& shape) { return new LaneDynamicsFor<4, Avx2>(shape); }

LaneDynamics* new_lane_tangent_avx2(const LaneShape& shape) { return new LaneTangentFor<4, Avx2>(shape); }

}  // namespace cardan::detail
