// The N-link dynamics on doubles: the equations of equations.hpp, solved for q'' by the
// factors of mass_solve.hpp, or the closed form (closed_form.hpp) where the model takes it.
#include "model/dynamics.hpp"

#include <string>

#include "model/equations.hpp"
#include "model/mass_solve.hpp"

namespace cardan {

SingularMassMatrix::SingularMassMatrix(int dof_, double pivot_, double scale_)
    : std::runtime_error("singular mass matrix at dof " + std::to_string(dof_)),
      dof(dof_), pivot(pivot_), scale(scale_) {}

Dynamics::Dynamics(const Model& model) : model_(&model) {}

void Dynamics::equations(const double* q, const double* qd, double t, MatrixX& M, VectorX& f,
                         VectorX* drive_row, double* drive_bias) const {
  const int dofs = model_->dofs();
  double m[16 * 16], fv[16], row[16];
  double* r = drive_row ? row : nullptr;
  // The usual chains get loops of fixed length; the formulation is the same for all.
  const Model& model = *model_;
  detail::Composite<double>* c = composites_.data();
  switch (model.links()) {
    case 1: detail::equations_n<double, 1>(model, chain_, c, q, qd, t, m, fv, r, drive_bias); break;
    case 2: detail::equations_n<double, 2>(model, chain_, c, q, qd, t, m, fv, r, drive_bias); break;
    case 3: detail::equations_n<double, 3>(model, chain_, c, q, qd, t, m, fv, r, drive_bias); break;
    default: detail::equations_n<double, 0>(model, chain_, c, q, qd, t, m, fv, r, drive_bias); break;
  }
  M.resize(dofs, dofs);
  f.resize(dofs);
  for (int i = 0; i < dofs; ++i) {
    f(i) = fv[i];
    for (int j = 0; j < dofs; ++j) M(i, j) = m[i * dofs + j];
  }
  if (drive_row) {
    drive_row->resize(dofs);
    for (int i = 0; i < dofs; ++i) (*drive_row)(i) = row[i];
  }
}

template <int NL>
void Dynamics::accelerations_n(const double* q, const double* qd, double t, double* qdd) const {
  double M[16 * 16];
  // f lands in qdd, then is solved in place.
  detail::equations_n<double, NL>(*model_, chain_, composites_.data(), q, qd, t, M, qdd, nullptr, nullptr);
  detail::MassFactor<2 * NL> factor;
  factor.factor(model_->dofs(), M);
  factor.solve(model_->dofs(), qdd);
}

void Dynamics::accelerations_general(const double* q, const double* qd, double t, double* qdd) const {
  switch (model_->links()) {
    case 1: return accelerations_n<1>(q, qd, t, qdd);
    case 2: return accelerations_n<2>(q, qd, t, qdd);
    case 3: return accelerations_n<3>(q, qd, t, qdd);
    default: return accelerations_n<0>(q, qd, t, qdd);
  }
}

void Dynamics::accelerations(const double* q, const double* qd, double t, double* qdd) const {
  if (model_->closed_form()) {
    closed_form_accelerations(*model_, q, qd, qdd);
    return;
  }
  accelerations_general(q, qd, t, qdd);
}

}  // namespace cardan
