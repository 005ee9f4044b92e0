// The lane steppers of width 4, compiled with -mavx2 (no FMA, -ffp-contract=off kept) and run only
// on CPUs with AVX2 (ensemble.cpp). As model/lanes_avx2.cpp: everything instantiated here is on a
// type of this file's anonymous namespace, so no code compiled with AVX has external linkage but
// the factory (tests/sim/lanes_symbols_test.sh).
#include "integrate/lane_stepper.hpp"

namespace cardan::detail {

namespace {
struct Avx2 {};
}  // namespace

LaneStepper* new_lane_stepper_avx2(Method method, LaneDynamics& dynamics, int n, double atol, double rtol) {
  return new_lane_stepper<4, Avx2>(method, dynamics, n, atol, rtol);
}

}  // namespace cardan::detail
