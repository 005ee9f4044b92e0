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

// MEGNO's quadratures q = (w, u, p) beside the first tangent vector v (chaos/tangent_flow.hpp
// defines them): their rates at tau = t - t0 > 0 from v and its rate dv (n entries each),
//   w' = sigma (v . v') / (v . v),   u' = w,   p' = u / tau,
// with sigma = 2^-7 scaling them in the error norm. For doubles and for lanes (the same
// operations in the same order); where tau <= 0, or the quadratures do not run yet, the caller
// sets the rates to 0.
inline constexpr double kQuadratureScale = 0x1p-7;

template <class T>
inline void quadrature_rates(int n, const T* v, const T* dv, const T* q, const T& tau, T* dq) {
  T vdv = 0.0, vv = 0.0;
  for (int i = 0; i < n; ++i) {
    vdv += v[i] * dv[i];
    vv += v[i] * v[i];
  }
  dq[0] = kQuadratureScale * vdv / vv;
  dq[1] = q[0];
  dq[2] = q[1] / tau;
}

}  // namespace cardan
