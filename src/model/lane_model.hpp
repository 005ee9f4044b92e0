// The lane evaluator of lane_dynamics.hpp for one width and instruction set, written once: the
// translation units lanes_sse2.cpp and lanes_avx2.cpp instantiate it with a Tag of their own
// (lanes.hpp says why). Internal to src/model.
//
// A LaneModel holds the lanes' models as lanes (lane l of every parameter is model l's), with the
// shape they share, and answers what the dynamics templates ask of a Model (links(), link[i],
// gravity, omega, drive_angle(t), joint). The evaluation is Dynamics::accelerations, step for
// step: the closed form, or equations_n and the factor of mass_solve.hpp for the same number of
// links; a failed pivot is recorded per lane (LaneFailures) where the scalar code throws.
//
// The drive's sin and cos are taken once per evaluation, before the vector code (prepare_drive):
// sin_cos of sincos.hpp on the lanes' drive angles, the same function of the angle the scalar
// code calls.
#pragma once

#include <array>
#include <cstdint>

#include "model/closed_form.hpp"
#include "model/dynamics.hpp"
#include "model/equations.hpp"
#include "model/forward.hpp"
#include "model/lane_dynamics.hpp"
#include "model/lanes.hpp"
#include "model/mass_solve.hpp"

namespace cardan::detail {

template <class V>
struct LaneLink {
  V mass, length, com;
  Vec3<V> inertia;
  V stiffness, damping;
  bool axisymmetric;  // the same in every lane (LaneShape)
};

template <class V>
inline bool axisymmetric(const LaneLink<V>& link) {
  return link.axisymmetric;
}

template <class V>
struct LaneModel;
// The drive's sin and cos, as LaneModel::prepare_drive left them for this evaluation.
template <class V>
inline void drive_sin_cos(const LaneModel<V>& model, const V&, V& s, V& c) {
  s = model.drive_sin;
  c = model.drive_cos;
}

template <class V>
struct LaneModel {
  int n = 0;
  const JointKinematics* joint = nullptr;
  bool use_closed_form = false;
  V gravity, omega, psi0;
  std::array<LaneLink<V>, kMaxLinks> link;
  V drive_sin = 0.0, drive_cos = 1.0;  // of the drive angle of the lanes' times

  explicit LaneModel(const LaneShape& shape)
      : n(shape.links), joint(&joint_kinematics(shape.kinematics)), use_closed_form(shape.closed_form) {
    for (int i = 0; i < n; ++i) link[i].axisymmetric = shape.axisymmetric[i];
  }
  int links() const { return n; }
  int dofs() const { return 2 * n; }
  // Model::drive_angle, lane by lane.
  V drive_angle(const V& t) const { return omega * t + psi0; }

  // drive_sin and drive_cos for the drive angles at times t.
  void prepare_drive(const V& t) { sin_cos(drive_angle(t), drive_sin, drive_cos); }

  // Lane l takes the numbers of `m` (of this shape).
  void set(int l, const Model& m) {
    gravity.set(l, m.gravity);
    omega.set(l, m.omega);
    psi0.set(l, m.psi0);
    for (int i = 0; i < n; ++i) {
      const Link& s = m.link[i];
      LaneLink<V>& d = link[i];
      d.mass.set(l, s.mass);
      d.length.set(l, s.length);
      d.com.set(l, s.com);
      for (int c = 0; c < 3; ++c) d.inertia[c].set(l, s.inertia[c]);
      d.stiffness.set(l, s.stiffness);
      d.damping.set(l, s.damping);
    }
  }
};

// The pivot checks of the lanes: the first failure of each lane, in the order the scalar code
// checks (and would throw at).
template <class V>
struct LaneFailures {
  unsigned failed = 0;
  LanePivot* pivots;

  void operator()(const typename V::Mask& ok, int dof, const V& pivot, const V& diagonal, const V& scale) {
    const unsigned bad = ~lane_bits<V::width>(ok) & ((1u << V::width) - 1);
    if (!bad) return;
    for (int l = 0; l < V::width; ++l) {
      if (!(bad >> l & 1u) || (failed >> l & 1u)) continue;
      failed |= 1u << l;
      pivots[l] = {dof, pivot[l], diagonal[l], scale[l]};
    }
  }
};

template <int W, class Tag>
class LaneDynamicsFor final : public LaneDynamics {
 public:
  using V = Lanes<W, Tag>;

  explicit LaneDynamicsFor(const LaneShape& shape) : model_(shape) {}

  void set_model(int lane, const Model& model) override { model_.set(lane, model); }

  unsigned evaluate(const double* x, const double* t, double* dxdt, LanePivot* pivots) override {
    const V time = V::load(t);
    if (model_.use_closed_form) return evaluate_n<1, true>(x, time, dxdt, pivots);
    model_.prepare_drive(time);
    switch (model_.links()) {
      case 1: return evaluate_n<1, false>(x, time, dxdt, pivots);
      case 2: return evaluate_n<2, false>(x, time, dxdt, pivots);
      case 3: return evaluate_n<3, false>(x, time, dxdt, pivots);
      default: return evaluate_n<0, false>(x, time, dxdt, pivots);
    }
  }

 private:
  // Dynamics::operator() and accelerations on lanes: dxdt = (q', q''), q'' by the closed form or by
  // equations_n and the factor of mass_solve.hpp. NL > 0 fixes the number of links. Flattened:
  // every call inside is inlined, so the lanes stay in registers (GCC's heuristics leave the
  // kinematics' helpers out of line on lanes).
  template <int NL, bool ClosedForm>
  [[gnu::flatten]] unsigned evaluate_n(const double* x, const V& t, double* dxdt, LanePivot* pivots) {
    const int dofs = NL > 0 ? 2 * NL : model_.dofs();
    V state[4 * kMaxLinks], qdd[2 * kMaxLinks];
    for (int i = 0; i < 2 * dofs; ++i) state[i] = V::load(x + i * W);
    for (int i = 0; i < dofs; ++i) state[dofs + i].store(dxdt + i * W);
    LaneFailures<V> fail{0, pivots};
    if constexpr (ClosedForm) {
      closed_form(model_, state, state + 2, qdd, fail);
    } else {
      V M[16 * 16];
      equations_n<V, NL>(model_, chain_, composites_.data(), state, state + dofs, t, M, qdd, nullptr, nullptr);
      MassFactor<2 * NL, V> factor;
      factor.factor(dofs, M, fail);
      factor.solve(dofs, qdd);
    }
    for (int i = 0; i < dofs; ++i) qdd[i].store(dxdt + (dofs + i) * W);
    return fail.failed;
  }

  LaneModel<V> model_;
  Chain<V> chain_;
  std::array<Composite<V>, kMaxLinks> composites_;
};

// The evaluators of the two instruction sets (lanes_sse2.cpp, lanes_avx2.cpp); the caller owns
// the result.
LaneDynamics* new_lane_dynamics_sse2(const LaneShape& shape);
LaneDynamics* new_lane_dynamics_avx2(const LaneShape& shape);
// The variational system's (lane_tangent_model.hpp), in the same units.
LaneDynamics* new_lane_tangent_sse2(const LaneShape& shape);
LaneDynamics* new_lane_tangent_avx2(const LaneShape& shape);

}  // namespace cardan::detail
