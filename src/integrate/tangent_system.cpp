#include "integrate/tangent_system.hpp"

#include <stdexcept>

#include "model/variational.hpp"

namespace cardan {

std::size_t tangent_state_size(const Model& model, int K) {
  return static_cast<std::size_t>(model.state_size()) * (1 + static_cast<std::size_t>(K)) + 3;
}

TangentSystem::TangentSystem(const Model& model, const TangentSpec& spec_) : spec(spec_), dyn_(model) {
  if (spec.vectors < 1) throw std::invalid_argument("tangent system: K must be >= 1");
}

std::size_t TangentSystem::state_size() const { return tangent_state_size(dyn_.model(), spec.vectors); }

void TangentSystem::rhs(const double* s, double* ds, double t) const {
  const int n = dyn_.model().state_size();
  dyn_.tangent(s, t, s + n, spec.vectors, ds, ds + n);
  const std::size_t m = static_cast<std::size_t>(n) * (1 + static_cast<std::size_t>(spec.vectors));
  if (!spec.counting) {
    ds[m] = ds[m + 1] = ds[m + 2] = 0.0;
    return;
  }
  const double tau = t - spec.t0;
  quadrature_rates(n, s + n, ds + n, s + m, tau, ds + m);
  if (!(tau > 0)) ds[m + 2] = 0.0;
}

}  // namespace cardan
