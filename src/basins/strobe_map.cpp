#include "basins/strobe_map.hpp"

#include <cmath>
#include <numbers>

#include "integrate/poincare.hpp"

namespace cardan::basins {

namespace {

ModelSpec shifted_spec(ModelSpec m, double phase) {
  // psi at t_0 = phase T: omega phase T = 2 pi phase sign(omega).
  m.psi0 += std::copysign(2 * std::numbers::pi * phase, m.omega);
  return m;
}

double scene_phase(const SceneSpec& scene) {
  return scene.poincare && scene.poincare->kind == MapKind::strobe ? scene.poincare->phase : 0.0;
}

}  // namespace

StrobeMap::StrobeMap(const SceneSpec& scene) : StrobeMap(scene.model, scene.integrator, scene_phase(scene)) {}

StrobeMap::StrobeMap(const ModelSpec& model, const IntegratorSpec& integrator, double phase)
    : scene_model_(Model::compile(model)),
      shifted_(Model::compile(shifted_spec(model, phase))),
      integrator_(integrator),
      T_(drive_period(model.omega)),
      phase_(phase) {}

std::vector<double> StrobeMap::first_point(const std::vector<double>& x0) const {
  if (phase_ == 0.0) return x0;
  std::vector<double> x = x0;
  const double t0 = phase_ * T_;
  integrate_at(scene_model_, integrator_, x0, 0.0, std::span<const double>(&t0, 1),
               [&](double, std::span<const double> s) { x.assign(s.begin(), s.end()); });
  return x;
}

std::int64_t StrobeMap::iterate(std::vector<double>& x, std::int64_t count,
                                const std::function<void(std::span<const double>)>& observe) const {
  if (count <= 0) return 0;
  const RunStats st = integrate_at(
      shifted_, integrator_, x, 0.0, count, [this](std::int64_t i) { return strobe_time(i); },
      [&](double, std::span<const double> s) {
        x.assign(s.begin(), s.end());
        if (observe) observe(s);
      });
  return st.rhs_evals;
}

std::vector<std::vector<double>> StrobeMap::within_period(const std::vector<double>& x, int per) const {
  std::vector<double> times;
  for (int k = 0; k <= per; ++k) times.push_back(T_ * k / per);
  std::vector<std::vector<double>> out;
  integrate_at(shifted_, integrator_, x, 0.0, times,
               [&](double, std::span<const double> s) { out.emplace_back(s.begin(), s.end()); });
  return out;
}

}  // namespace cardan::basins
