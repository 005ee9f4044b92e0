// Equations of motion M(q, t) q'' = f(q, q', t) of the chain, and the ODE system x' = F(x, t)
// for odeint, x = (q, q').
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "model/chain.hpp"
#include "model/model.hpp"
#include "model/numerical_error.hpp"

namespace cardan {

namespace detail {
// A pivot of the mass matrix fell below mass_pivot_floor of its largest diagonal entry `scale`
// (scene/chain_limits.hpp): what the factors throw. The entry points of Dynamics turn it into a
// SingularMassMatrix with the time and the state.
struct LostPivot : std::runtime_error {
  LostPivot(int dof, double pivot, double diagonal, double scale);
  int dof;                 // 0-based
  double pivot, diagonal, scale;  // the pivot, its own diagonal entry, the largest one
};
}  // namespace detail

// The mass matrix lost rank at (q, t): what() names the time, the link (1-based), which
// coordinate no longer moves the chain and why (a link without axial inertia at its locking
// angle, gimbal lock, or inertias that span more than double precision resolves), and a hint.
class SingularMassMatrix : public NumericalError {
 public:
  SingularMassMatrix(const Model& model, const detail::LostPivot& lost, const double* q, double t);
  int dof;                 // 0-based
  double pivot, scale;

 private:
  SingularMassMatrix(const detail::LostPivot& lost, double t, std::pair<std::string, std::string> cause_hint);
};

using MatrixX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 16, 16>;
using VectorX = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 16, 1>;

namespace detail {
// How the factorisations and the closed form report a pivot below mass_pivot_floor for one state
// (doubles, and duals by their values): a LostPivot, thrown at once (the entry points of Dynamics
// make it a SingularMassMatrix). Lanes record it per lane instead (lane_model.hpp), and their
// other lanes go on.
struct ThrowSingular {
  void operator()(bool ok, int dof, double pivot, double diagonal, double scale) const {
    if (!ok) throw LostPivot(dof, pivot, diagonal, scale);
  }
};

// Links l..N as one body about the joint point P_l, and their bias wrenches (equations.hpp).
// Scratch: the backward pass sets every field before it is read.
template <class S>
struct Composite {
  Param<S> mass;         // a constant of the model, not of the state
  Vec3<S> first_moment;  // sum m (C - P_l)
  Sym3<S> inertia;       // about P_l
  Vec3<S> force;         // bias force sum
  Vec3<S> moment;        // bias moment about P_l
};
}  // namespace detail

// One thread's evaluator of the dynamics of a Model (which it references, and which must
// outlive it). Holds scratch space, so it is not shared between threads.
class Dynamics {
 public:
  explicit Dynamics(const Model& model);

  // q'' at (q, q', t). Throws SingularMassMatrix.
  void accelerations(const double* q, const double* qd, double t, double* qdd) const;
  // The general formulation regardless of the model's choice (tests compare it to the closed form).
  void accelerations_general(const double* q, const double* qd, double t, double* qdd) const;
  // The mass matrix (2N x 2N) and right-hand side f at (q, q', t); with the drive torque's
  // row when drive_row is given: tau = drive_row . q'' + drive_bias.
  void equations(const double* q, const double* qd, double t, MatrixX& M, VectorX& f,
                 VectorX* drive_row = nullptr, double* drive_bias = nullptr) const;

  // odeint system: x = (q, q'), dxdt = (q', q'').
  template <class State>
  void operator()(const State& x, State& dxdt, double t) const {
    const int n = 2 * model_->links();
    for (int i = 0; i < n; ++i) dxdt[i] = x[n + i];
    accelerations(&x[0], &x[n], t, &dxdt[n]);
    ++evaluations;
  }

  // The tangent dynamics, exact (forward-mode derivatives through the same equations, not
  // differences): x' = F(x, t) into dxdt (4N), bit for bit what operator() gives, and
  // dV = J(x, t) V for the K tangent vectors that are the columns of V (4N x K, column-major:
  // vector j at V + 4N j) into dV (same layout), J = dF/dx. K >= 0. Throws SingularMassMatrix.
  void tangent(const double* x, double t, const double* V, int K, double* dxdt, double* dV) const;
  // J = dF/dx at (x, t) into J (4N x 4N, column-major), and F into dxdt when it is given.
  void jacobian(const double* x, double t, double* J, double* dxdt = nullptr) const;

  const Model& model() const { return *model_; }
  const detail::Chain<double>& chain() const { return chain_; }
  mutable std::int64_t evaluations = 0;

 private:
  const Model* model_;
  mutable detail::Chain<double> chain_;
  template <int NL>
  void accelerations_n(const double* q, const double* qd, double t, double* qdd) const;

  mutable std::array<detail::Composite<double>, detail::kMaxLinks> composites_;
};

// The corrected Eq. (5) of docs/model.md for one axisymmetric gimbal link, with joint damping.
// Throws detail::LostPivot (Dynamics::accelerations turns it into a SingularMassMatrix).
void closed_form_accelerations(const Model& model, const double* q, const double* qd, double* qdd);

}  // namespace cardan
