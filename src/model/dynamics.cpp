// The N-link dynamics on doubles: the equations of equations.hpp, solved for q'' by the
// factors of mass_solve.hpp, or the closed form (closed_form.hpp) where the model takes it.
//
// A lost pivot becomes a SingularMassMatrix at the entry points (accelerations, tangent), which
// know the time and the state: it says which coordinate no longer moves the chain and why.
#include "model/dynamics.hpp"

#include <cstdio>
#include <numbers>
#include <string>
#include <utility>

#include "model/equations.hpp"
#include "model/mass_solve.hpp"
#include "scene/chain_limits.hpp"

namespace cardan {

namespace {

std::string dof_name(int dof) { return std::string(dof % 2 == 0 ? "phi_" : "theta_") + std::to_string(dof / 2 + 1); }

// "link 1 (mass 1 kg, length 4e+04 m, com 0.5 m, inertia (1.33e+08, 1.33e+08, 0.00045) kg m^2)".
std::string link_text(const Model& model, int i) {
  const Link& l = model.link[static_cast<std::size_t>(i)];
  return "link " + std::to_string(i + 1) + " (mass " + approx(l.mass) + " kg, length " + approx(l.length) + " m, com " +
         approx(l.com) + " m, inertia (" + approx(l.inertia.x()) + ", " + approx(l.inertia.y()) + ", " +
         approx(l.inertia.z()) + ") kg m^2)";
}

// The cause and the hint of a lost pivot at q.
std::pair<std::string, std::string> singular_text(const Model& model, const detail::LostPivot& e, const double* q) {
  const int link = e.dof / 2;
  ModelSpec spec;
  for (const Link& l : model.link) {
    LinkSpec s;
    s.mass = l.mass, s.length = l.length, s.com = l.com, s.inertia = {l.inertia.x(), l.inertia.y(), l.inertia.z()};
    spec.links.push_back(s);
  }
  const std::vector<MassBounds> bounds = mass_bounds(spec);
  // A pivot as large as its link's coordinate ever carries is lost only against the largest
  // entry: no configuration is to blame, the chain's inertias span too much.
  if (e.pivot >= 1e-3 * bounds[static_cast<std::size_t>(link)].high) {
    int large = 0;
    for (std::size_t k = 1; k < bounds.size(); ++k)
      if (bounds[k].low > bounds[static_cast<std::size_t>(large)].low) large = static_cast<int>(k);
    return {"singular mass matrix: the pivot of " + dof_name(e.dof) + " (" + approx(e.pivot) +
                " kg m^2) is below 1e-10 of the largest diagonal entry (" + approx(e.scale) +
                " kg m^2), where double precision no longer tells it apart",
            "the chain's inertias span more than double precision resolves: " + link_text(model, large) +
                " against " + link_text(model, link) + ". Bring the links' sizes closer"};
  }
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "singular mass matrix: %s no longer moves the chain (pivot %.3g of scale %.3g, phi_%d = %.6f deg)",
                dof_name(e.dof).c_str(), e.pivot, e.scale, link + 1, q[2 * link] * 180 / std::numbers::pi);
  if (model.link[static_cast<std::size_t>(link)].inertia.z() == 0)
    return {buf, "link " + std::to_string(link + 1) +
                     " has zero inertia, so at phi = +-90 deg theta turns it about its own axis without moving any "
                     "mass: a true singularity of the model. Give the link its inertia (e.g. inertia = \"cylinder\")"};
  return {buf, "the joint is at gimbal lock (phi = +-90 deg); use kinematics = \"hooke\" or start away from it"};
}

}  // namespace

detail::LostPivot::LostPivot(int dof_, double pivot_, double diagonal_, double scale_)
    : std::runtime_error("mass matrix pivot " + std::to_string(dof_) + " lost"),
      dof(dof_), pivot(pivot_), diagonal(diagonal_), scale(scale_) {}

SingularMassMatrix::SingularMassMatrix(const Model& model, const detail::LostPivot& e, const double* q, double t)
    : SingularMassMatrix(e, t, singular_text(model, e, q)) {}

SingularMassMatrix::SingularMassMatrix(const detail::LostPivot& e, double t, std::pair<std::string, std::string> text)
    : NumericalError(t, e.dof / 2 + 1, std::move(text.first), std::move(text.second)),
      dof(e.dof), pivot(e.pivot), scale(e.scale) {}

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
  try {
    switch (model_->links()) {
      case 1: return accelerations_n<1>(q, qd, t, qdd);
      case 2: return accelerations_n<2>(q, qd, t, qdd);
      case 3: return accelerations_n<3>(q, qd, t, qdd);
      default: return accelerations_n<0>(q, qd, t, qdd);
    }
  } catch (const detail::LostPivot& e) {
    throw SingularMassMatrix(*model_, e, q, t);
  }
}

void Dynamics::accelerations(const double* q, const double* qd, double t, double* qdd) const {
  if (!model_->closed_form()) return accelerations_general(q, qd, t, qdd);
  try {
    closed_form_accelerations(*model_, q, qd, qdd);
  } catch (const detail::LostPivot& e) {
    throw SingularMassMatrix(*model_, e, q, t);
  }
}

}  // namespace cardan
