// The lane steppers of width 2 in the build's baseline instruction set (SSE2 on x86-64).
#include "integrate/lane_stepper.hpp"

namespace cardan::detail {

namespace {
struct Baseline {};
}  // namespace

LaneStepper* new_lane_stepper_sse2(Method method, LaneDynamics& dynamics, int n, double atol, double rtol) {
  return new_lane_stepper<2, Baseline>(method, dynamics, n, atol, rtol);
}

}  // namespace cardan::detail
