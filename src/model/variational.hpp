// The variational system of the chain: the state x (4N) and K tangent vectors V = (v_1 .. v_K)
// (4N each) move together,
//   x' = F(x, t),   V' = J(x, t) V,   J = dF/dx,
// so V(t) = dx(t)/dx(0) V(0): the linearised flow that Lyapunov exponents and MEGNO need.
// An odeint-style system on a flat state s = (x, v_1, ..., v_K) of size 4N (1 + K).
#pragma once

#include <cstdint>

#include "model/dynamics.hpp"
#include "model/model.hpp"

namespace cardan {

class Variational {
 public:
  // K >= 0 tangent vectors of a Model (which it references, and which must outlive it).
  Variational(const Model& model, int K) : dyn_(model), K_(K) {}

  int tangents() const { return K_; }
  int state_size() const { return dyn_.model().state_size() * (1 + K_); }
  const Model& model() const { return dyn_.model(); }
  const Dynamics& dynamics() const { return dyn_; }

  // ds/dt at (s, t): F(x, t) (bit for bit Dynamics's) and J(x, t) v_j, exactly (Dynamics::tangent).
  // One call is one evaluation. Throws SingularMassMatrix.
  template <class State>
  void operator()(const State& s, State& ds, double t) const {
    const int n = dyn_.model().state_size();
    dyn_.tangent(&s[0], t, &s[0] + n, K_, &ds[0], &ds[0] + n);
    ++evaluations;
  }

  mutable std::int64_t evaluations = 0;

 private:
  Dynamics dyn_;
  int K_;
};

}  // namespace cardan
