// The tangent dynamics, exact. For x = (q, q') and a tangent vector v = (v_q, v_q'), the
// Jacobian of x' = F(x, t) = (q', q'') applied to v is
//
//   J v = (v_q', dq''[v]),   M dq''[v] = df[v] - dM[v] q''
//
// (M q'' = f differentiated along v). Seeding q + eps v_q, q' + eps v_q' as dual numbers
// (dual.hpp), the same equations as the plain path (equations.hpp) give M + eps dM[v] and
// f + eps df[v] for K directions at once, at O(K) times the arithmetic of M and f. The values of
// M are factored once (mass_solve.hpp), and that factor solves for q'' (so it is bit for bit the
// plain q'') and then for dq'' of every direction: 1 + K solves, one factorisation.
//
// The dual width is a compile-time constant. A dual packs its value and derivatives in pairs
// (dual.hpp), so odd widths fill them: K <= 9 directions take one pass of the smallest width 1,
// 3, 5, 7 or 9 that holds them (the spare directions are zero); more take passes of 9 and a last
// narrower one, each recomputing the values. One axisymmetric gimbal link in closed form
// is differentiated through its own closed form (closed_form.hpp) on duals.
#include <algorithm>
#include <cstddef>

#include "model/closed_form.hpp"
#include "model/dual.hpp"
#include "model/dynamics.hpp"
#include "model/equations.hpp"
#include "model/forward.hpp"
#include "model/mass_solve.hpp"

namespace cardan {

namespace {

constexpr int kWidest = 9;

// The duals of x seeded with `used` directions, the columns of V (leading dimension n4), and zeros
// for the spare ones.
template <int KB>
void seed(int n4, const double* x, const double* V, int used, Dual<KB>* xd) {
  for (int i = 0; i < n4; ++i) {
    xd[i] = Dual<KB>(x[i]);
    for (int k = 0; k < used; ++k) xd[i].set_deriv(k, V[k * n4 + i]);
  }
}

// dxdt (if not null) and dV for `used` <= KB columns of V by the general equations.
template <int KB, int NL>
void general_block(const Model& model, const double* x, double t, const double* V, int used, double* dxdt,
                   double* dV) {
  using D = Dual<KB>;
  const int dofs = model.dofs(), n4 = 2 * dofs;
  D xd[4 * detail::kMaxLinks];
  seed(n4, x, V, used, xd);
  detail::Chain<D> chain;
  detail::Composite<D> composites[detail::kMaxLinks];
  D M[16 * 16], f[16];
  detail::equations_n<D, NL>(model, chain, composites, xd, xd + dofs, t, M, f, nullptr, nullptr);

  double M0[16 * 16], qdd[16];
  for (int i = 0; i < dofs * dofs; ++i) M0[i] = M[i].value();
  for (int i = 0; i < dofs; ++i) qdd[i] = f[i].value();
  detail::MassFactor<2 * NL> factor;
  factor.factor(dofs, M0);
  factor.solve(dofs, qdd);

  for (int k = 0; k < used; ++k) {
    double r[16];
    for (int i = 0; i < dofs; ++i) {
      double s = f[i].deriv(k);
      for (int j = 0; j < dofs; ++j) s -= M[i * dofs + j].deriv(k) * qdd[j];
      r[i] = s;
    }
    factor.solve(dofs, r);
    const double* v = V + k * n4;
    double* out = dV + k * n4;
    for (int i = 0; i < dofs; ++i) {
      out[i] = v[dofs + i];
      out[dofs + i] = r[i];
    }
  }
  if (dxdt) {
    for (int i = 0; i < dofs; ++i) {
      dxdt[i] = x[dofs + i];
      dxdt[dofs + i] = qdd[i];
    }
  }
}

// The same through the closed form of one axisymmetric gimbal link.
template <int KB>
void closed_form_block(const Model& model, const double* x, const double* V, int used, double* dxdt, double* dV) {
  using D = Dual<KB>;
  D xd[4], qdd[2];
  seed(4, x, V, used, xd);
  detail::closed_form<D>(model, xd, xd + 2, qdd);
  for (int k = 0; k < used; ++k) {
    const double* v = V + 4 * k;
    double* out = dV + 4 * k;
    out[0] = v[2];
    out[1] = v[3];
    out[2] = qdd[0].deriv(k);
    out[3] = qdd[1].deriv(k);
  }
  if (dxdt) {
    dxdt[0] = x[2];
    dxdt[1] = x[3];
    dxdt[2] = qdd[0].value();
    dxdt[3] = qdd[1].value();
  }
}

template <int KB>
void block(const Model& model, const double* x, double t, const double* V, int used, double* dxdt, double* dV) {
  if (model.closed_form()) return closed_form_block<KB>(model, x, V, used, dxdt, dV);
  switch (model.links()) {
    case 1: return general_block<KB, 1>(model, x, t, V, used, dxdt, dV);
    case 2: return general_block<KB, 2>(model, x, t, V, used, dxdt, dV);
    case 3: return general_block<KB, 3>(model, x, t, V, used, dxdt, dV);
    default: return general_block<KB, 0>(model, x, t, V, used, dxdt, dV);
  }
}

}  // namespace

void Dynamics::tangent(const double* x, double t, const double* V, int K, double* dxdt, double* dV) const {
  const int dofs = model_->dofs(), n4 = model_->state_size();
  if (K <= 0) {
    if (!dxdt) return;
    for (int i = 0; i < dofs; ++i) dxdt[i] = x[dofs + i];
    accelerations(x, x + dofs, t, dxdt + dofs);
    return;
  }
  try {
    for (int j = 0; j < K;) {
      const int used = std::min(K - j, kWidest);
      const double* v = V + static_cast<std::ptrdiff_t>(j) * n4;
      double* out = dV + static_cast<std::ptrdiff_t>(j) * n4;
      if (used == 1) {
        block<1>(*model_, x, t, v, used, dxdt, out);
      } else if (used <= 3) {
        block<3>(*model_, x, t, v, used, dxdt, out);
      } else if (used <= 5) {
        block<5>(*model_, x, t, v, used, dxdt, out);
      } else if (used <= 7) {
        block<7>(*model_, x, t, v, used, dxdt, out);
      } else {
        block<kWidest>(*model_, x, t, v, used, dxdt, out);
      }
      dxdt = nullptr;  // the first pass gave it
      j += used;
    }
  } catch (const detail::LostPivot& e) {
    throw SingularMassMatrix(*model_, e, x, t);
  }
}

void Dynamics::jacobian(const double* x, double t, double* J, double* dxdt) const {
  const int n4 = model_->state_size();
  static_assert(4 * detail::kMaxLinks == 32);
  double identity[32 * 32];
  for (int j = 0; j < n4; ++j) {
    for (int i = 0; i < n4; ++i) identity[j * n4 + i] = i == j ? 1.0 : 0.0;
  }
  tangent(x, t, identity, n4, dxdt, J);
}

}  // namespace cardan
