// Equations of motion M(q, t) q'' = f(q, q', t) of the chain, and the ODE system x' = F(x, t)
// for odeint, x = (q, q').
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "model/chain.hpp"
#include "model/model.hpp"

namespace cardan {

// The mass matrix lost rank: the pivot of `dof` (0-based) fell to rounding level.
class SingularMassMatrix : public std::runtime_error {
 public:
  SingularMassMatrix(int dof, double pivot, double scale);
  int dof;
  double pivot, scale;
};

using MatrixX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 16, 16>;
using VectorX = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 16, 1>;

// One thread's evaluator of the dynamics of a Model (which it references, and which must
// outlive it). Holds scratch space, so it is not shared between threads.
namespace detail {
// Links l..N as one body about the joint point P_l, and their bias wrenches (dynamics.cpp).
struct Composite {
  double mass = 0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();  // sum m (C - P_l)
  Sym3 inertia;                                            // about P_l
  Eigen::Vector3d force = Eigen::Vector3d::Zero();         // bias force sum
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();        // bias moment about P_l
};
}  // namespace detail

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

  const Model& model() const { return *model_; }
  const detail::Chain& chain() const { return chain_; }
  mutable std::int64_t evaluations = 0;

 private:
  const Model* model_;
  mutable detail::Chain chain_;
  template <int NL>
  void accelerations_n(const double* q, const double* qd, double t, double* qdd) const;
  // M (row-major, 2N x 2N) and f into plain arrays; the drive row too when drive_row is given.
  template <int NL>
  void equations_n(const double* q, const double* qd, double t, double* M, double* f, double* drive_row,
                   double* drive_bias) const;

  mutable std::array<detail::Composite, detail::kMaxLinks> composites_;
};

// The corrected Eq. (5) of MODEL.md for one axisymmetric gimbal link, with joint damping.
void closed_form_accelerations(const Model& model, const double* q, const double* qd, double* qdd);

}  // namespace cardan
