// The lane evaluator of the variational system (lane_dynamics.hpp, make_lane_tangent_dynamics):
// per lane the state s = (x, v, w, u, p) of one trajectory, one tangent vector and MEGNO's
// quadratures, and its rate as integrate/tangent_system.hpp computes it for one trajectory:
// Dynamics::tangent with K = 1 (tangent.cpp) step for step on LaneDual numbers, then
// quadrature_rates (variational.hpp). Instantiated with the plain evaluator in lanes_sse2.cpp
// and lanes_avx2.cpp. Internal to src/model.
#pragma once

#include "model/lane_dual.hpp"
#include "model/lane_model.hpp"
#include "model/variational.hpp"

namespace cardan::detail {

template <int W, class Tag>
class LaneTangentFor final : public LaneDynamics {
 public:
  using V = Lanes<W, Tag>;
  using D = LaneDual<V>;

  explicit LaneTangentFor(const LaneShape& shape) : model_(shape) {}

  void set_model(int lane, const Model& model) override { model_.set(lane, model); }
  void set_quadratures(int lane, bool counting, double t0) override {
    counting_[lane] = counting ? -1 : 0;
    t0_.set(lane, t0);
  }

  unsigned evaluate(const double* s, const double* t, double* ds, LanePivot* pivots) override {
    const V time = V::load(t);
    unsigned bad;
    if (model_.use_closed_form) {
      bad = block_n<1, true>(s, time, ds, pivots);
    } else {
      model_.prepare_drive(time);
      switch (model_.links()) {
        case 1: bad = block_n<1, false>(s, time, ds, pivots); break;
        case 2: bad = block_n<2, false>(s, time, ds, pivots); break;
        case 3: bad = block_n<3, false>(s, time, ds, pivots); break;
        default: bad = block_n<0, false>(s, time, ds, pivots); break;
      }
    }
    quadratures(s, time, ds);
    return bad;
  }

 private:
  // tangent.cpp's general_block (or closed_form_block) with one direction, on lanes: x seeded
  // with v, the equations on duals, the values' factor solving for q'' and then for dq''[v].
  template <int NL, bool ClosedForm>
  [[gnu::flatten]] unsigned block_n(const double* s, const V& t, double* ds, LanePivot* pivots) {
    const int dofs = NL > 0 ? 2 * NL : model_.dofs(), n4 = 2 * dofs;
    D xd[4 * kMaxLinks];
    for (int i = 0; i < n4; ++i) xd[i] = D(V::load(s + i * W), V::load(s + (n4 + i) * W));
    LaneFailures<V> fail{0, pivots};
    V qdd[2 * kMaxLinks], dqdd[2 * kMaxLinks];
    if constexpr (ClosedForm) {
      D a[2];
      closed_form(model_, xd, xd + 2, a, fail);
      for (int i = 0; i < 2; ++i) qdd[i] = a[i].v, dqdd[i] = a[i].d;
    } else {
      D M[16 * 16], f[16];
      equations_n<D, NL>(model_, chain_, composites_.data(), xd, xd + dofs, t, M, f, nullptr, nullptr);
      V M0[16 * 16];
      for (int i = 0; i < dofs * dofs; ++i) M0[i] = M[i].v;
      for (int i = 0; i < dofs; ++i) qdd[i] = f[i].v;
      MassFactor<2 * NL, V> factor;
      factor.factor(dofs, M0, fail);
      factor.solve(dofs, qdd);
      for (int i = 0; i < dofs; ++i) {
        V r = f[i].d;
        for (int j = 0; j < dofs; ++j) r -= M[i * dofs + j].d * qdd[j];
        dqdd[i] = r;
      }
      factor.solve(dofs, dqdd);
    }
    for (int i = 0; i < dofs; ++i) {
      xd[dofs + i].v.store(ds + i * W);
      qdd[i].store(ds + (dofs + i) * W);
      xd[dofs + i].d.store(ds + (n4 + i) * W);
      dqdd[i].store(ds + (n4 + dofs + i) * W);
    }
    return fail.failed;
  }

  // TangentSystem::rhs's quadratures: their rates where a lane counts and tau > 0, else 0.
  void quadratures(const double* s, const V& t, double* ds) const {
    const int n4 = 2 * model_.dofs();
    V v[4 * kMaxLinks], dv[4 * kMaxLinks], q[3], dq[3];
    for (int i = 0; i < n4; ++i) v[i] = V::load(s + (n4 + i) * W), dv[i] = V::load(ds + (n4 + i) * W);
    for (int i = 0; i < 3; ++i) q[i] = V::load(s + (2 * n4 + i) * W);
    const V tau = t - t0_;
    quadrature_rates(n4, v, dv, q, tau, dq);
    const typename V::Mask positive = tau > V(0.0);
    dq[2] = select(positive, dq[2], V(0.0));
    for (int i = 0; i < 3; ++i) select(counting_, dq[i], V(0.0)).store(ds + (2 * n4 + i) * W);
  }

  LaneModel<V> model_;
  Chain<D> chain_;
  std::array<Composite<D>, kMaxLinks> composites_;
  typename V::Mask counting_{};
  V t0_ = 0.0;
};

}  // namespace cardan::detail
