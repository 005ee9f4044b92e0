// The variational system the chaos indicators integrate, as an ExtendedSystem: the state
//
//   s = (x, v_1, ..., v_K, w, u, p),   x' = F(x, t),   v_j' = J(x, t) v_j   (J = dF/dx, exact),
//
// with MEGNO's quadratures w, u, p of v_1 (model/variational.hpp's quadrature_rates; their
// rates are 0 until they start at t0, and p' = 0 at t0 itself). chaos/tangent_flow.hpp says
// what they mean. The ensembles (ensemble.hpp) run it for K = 1 in lanes
// (model/lane_dynamics.hpp, make_lane_tangent_dynamics), bit for bit this rhs.
#pragma once

#include <cstddef>

#include "integrate/integrate.hpp"
#include "model/dynamics.hpp"

namespace cardan {

// The tangent vectors of a run and its quadratures.
struct TangentSpec {
  int vectors = 0;       // K; 0: the plain dynamics, without quadratures
  bool counting = false; // the quadratures run, from t0 on
  double t0 = 0;
};

class TangentSystem final : public ExtendedSystem {
 public:
  // K = spec.vectors >= 1.
  TangentSystem(const Model& model, const TangentSpec& spec);
  const Model& model() const override { return dyn_.model(); }
  std::size_t state_size() const override;
  void rhs(const double* s, double* ds, double t) const override;

  TangentSpec spec;

 private:
  Dynamics dyn_;
};

// The entries of the variational state of `model` with K tangent vectors: 4N (1 + K) + 3.
std::size_t tangent_state_size(const Model& model, int K);

}  // namespace cardan
