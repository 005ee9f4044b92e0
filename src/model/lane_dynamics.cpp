// Which lane evaluator runs: width 2 in the baseline instruction set, width 4 only where the
// build has the AVX2 unit and the CPU running it has AVX2.
#include "model/lane_dynamics.hpp"

#include <stdexcept>
#include <string>

#include "model/lane_tangent_model.hpp"

namespace cardan {

LaneDynamics::~LaneDynamics() = default;

void LaneDynamics::set_quadratures(int, bool, double) {
  throw std::logic_error("lanes: the plain dynamics have no quadratures");
}

LaneShape LaneShape::of(const Model& model) {
  LaneShape s;
  s.links = model.links();
  s.kinematics = model.kinematics;
  s.closed_form = model.closed_form();
  for (int i = 0; i < s.links; ++i) s.axisymmetric[i] = detail::axisymmetric(model.link[i]);
  return s;
}

bool lanes_available(int width) {
  if (width == 2) return true;
#if defined(CARDAN_HAVE_AVX2_LANES)
  if (width == 4) return __builtin_cpu_supports("avx2");
#endif
  return false;
}

std::unique_ptr<LaneDynamics> make_lane_dynamics(int width, const LaneShape& shape) {
  if (!lanes_available(width)) throw std::invalid_argument("lanes: width " + std::to_string(width) + " does not run here");
#if defined(CARDAN_HAVE_AVX2_LANES)
  if (width == 4) return std::unique_ptr<LaneDynamics>(detail::new_lane_dynamics_avx2(shape));
#endif
  return std::unique_ptr<LaneDynamics>(detail::new_lane_dynamics_sse2(shape));
}

std::unique_ptr<LaneDynamics> make_lane_tangent_dynamics(int width, const LaneShape& shape) {
  if (!lanes_available(width)) throw std::invalid_argument("lanes: width " + std::to_string(width) + " does not run here");
#if defined(CARDAN_HAVE_AVX2_LANES)
  if (width == 4) return std::unique_ptr<LaneDynamics>(detail::new_lane_tangent_avx2(shape));
#endif
  return std::unique_ptr<LaneDynamics>(detail::new_lane_tangent_sse2(shape));
}

}  // namespace cardan
