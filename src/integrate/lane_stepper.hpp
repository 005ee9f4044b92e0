// The arithmetic of one trial step on W lanes of an embedded Runge-Kutta pair: each lane's first
// stage (kept, and reused when its next step starts from the same point, as EmbeddedRungeKutta
// does), the other stages through a LaneDynamics of the same width, the lane's solution and
// its error norm, all by StageArithmetic (explicit_rk.hpp) on lanes; and moving the lanes whose
// step was accepted. What to accept, the step sizes, the stops and the checks are the ensemble
// driver's (ensemble.cpp), one trajectory per lane. Internal to src/integrate.
//
// Lane-minor layout: entry m of lane l at [m W + l]. The template is instantiated per width and
// instruction set with a Tag of its unit (lane_steppers_sse2.cpp, lane_steppers_avx2.cpp), as the
// lane evaluators are (model/lanes.hpp says why).
#pragma once

#include <cstddef>

#include "integrate/dop853.hpp"
#include "integrate/explicit_rk.hpp"
#include "integrate/verner.hpp"
#include "model/lane_dynamics.hpp"
#include "model/lanes.hpp"
#include "scene/spec.hpp"

namespace cardan::detail {

// Every lane holds a model's x = (q, q'), 4 entries a link.
static_assert(rk::kMaxLaneState >= static_cast<std::size_t>(4 * kMaxLinks), "lane scratch smaller than a chain's state");

// Where a lane's mass matrix was singular within a step: the stage's time and state, the pivot.
struct LaneSingular {
  double t = 0;
  LanePivot pivot;
  double x[rk::kMaxLaneState] = {};
};

// A lane's cached first stage, carried with its trajectory to another lane (a member's turns,
// ensemble.hpp): f at (x, t), when the lane has one.
struct FirstStage {
  bool have = false;
  double t = 0;
  double x[rk::kMaxLaneState] = {}, f[rk::kMaxLaneState] = {};
};

class LaneStepper {
 public:
  // Defined in ensemble.cpp, so that the class's code is compiled there and not in the AVX2 unit.
  virtual ~LaneStepper();
  // Stages per step (a step evaluates all but the first, which it may reuse).
  int stages() const { return stages_; }

  // Lane l starts at x (n entries) and forgets its first stage.
  virtual void load(int lane, const double* x) = 0;
  // Lane l's state (n entries) into x.
  virtual void read(int lane, double* x) const = 0;
  // Lane l's cached first stage (saved after an accepted step: an FSAL tableau's last stage), and
  // that stage given back to a lane just loaded with the same state.
  virtual void save_first_stage(int lane, FirstStage& out) const = 0;
  virtual void restore_first_stage(int lane, const FirstStage& in) = 0;
  // One trial step of size h[l] from (x, t[l]) in every lane, its error norm into err[l]. Returns
  // the lanes (bit l) that evaluated their first stage: the others reused it, as after a rejected
  // step or an FSAL stage. Bit l of `singular` is set when lane l's mass matrix was singular at
  // a stage of this step, which where[l] names (its first).
  virtual unsigned step(const double* t, const double* h, double* err, unsigned& singular, LaneSingular* where) = 0;
  // The lanes of `accepted` (bits) move to the solution of their last step, at t + h; an FSAL
  // tableau's last stage becomes their next first stage.
  virtual void accept(unsigned accepted) = 0;

 protected:
  explicit LaneStepper(int stages) : stages_(stages) {}

 private:
  int stages_;
};

template <int W, class Tag, class Tableau>
class LaneStepperFor final : public LaneStepper {
 public:
  using V = Lanes<W, Tag>;
  using Arithmetic = rk::StageArithmetic<Tableau, V, rk::kMaxLaneState>;
  static constexpr int kStages = Tableau::stages;

  LaneStepperFor(LaneDynamics& dynamics, int n, double atol, double rtol)
      : LaneStepper(kStages), dynamics_(dynamics), n_(n), atol_(atol), rtol_(rtol) {
    for (int m = 0; m < n; ++m) x_[m] = x0_[m] = x_new_[m] = tmp_[m] = 0.0;
    for (auto& k : k_)
      for (int m = 0; m < n; ++m) k[m] = 0.0;
  }

  void load(int lane, const double* x) override {
    for (int m = 0; m < n_; ++m) x_[m].set(lane, x[m]);
    have_k0_ &= ~(1u << lane);
  }

  void read(int lane, double* x) const override {
    for (int m = 0; m < n_; ++m) x[m] = x_[m][lane];
  }

  void save_first_stage(int lane, FirstStage& out) const override {
    out.have = have_k0_ >> lane & 1u;
    if (!out.have) return;
    out.t = t0_[lane];
    for (int m = 0; m < n_; ++m) {
      out.x[m] = x0_[m][lane];
      out.f[m] = k_[0][m][lane];
    }
  }

  void restore_first_stage(int lane, const FirstStage& in) override {
    if (!in.have) return;
    t0_.set(lane, in.t);
    for (int m = 0; m < n_; ++m) {
      x0_[m].set(lane, in.x[m]);
      k_[0][m].set(lane, in.f[m]);
    }
    have_k0_ |= 1u << lane;
  }

  unsigned step(const double* t, const double* h, double* err, unsigned& singular, LaneSingular* where) override {
    const V tv = V::load(t), hv = V::load(h);
    singular = 0;
    // EmbeddedRungeKutta's test, lane by lane: the cached first stage is f(x, t) itself.
    auto same = t0_ == tv;
    for (int m = 0; m < n_; ++m) same &= x_[m] == x0_[m];
    unsigned fresh = 0;
    for (int l = 0; l < W; ++l)
      if (!(have_k0_ >> l & 1u) || !same[l]) fresh |= 1u << l;
    // f is a function of the lane's (x, t) alone, so the lanes that had it get the same bits again.
    if (fresh) {
      evaluate(x_, tv, k_[0], singular, where);
      for (int m = 0; m < n_; ++m) x0_[m] = x_[m];
      t0_ = tv;
      have_k0_ = kAll;
    }
    V* k[kStages];
    for (int i = 0; i < kStages; ++i) k[i] = k_[i];
    Arithmetic::rest_of_step(k, static_cast<std::size_t>(n_), x_, tv, hv, x_new_, tmp_, [&](int i, const V& ti) {
      evaluate(Arithmetic::at_x_new(i) ? x_new_ : tmp_, ti, k_[i], singular, where);
    });
    Arithmetic::error_norm(k, static_cast<std::size_t>(n_), x_, x_new_, hv, atol_, rtol_).store(err);
    t_end_ = tv + hv;
    return fresh;
  }

  void accept(unsigned accepted) override {
    typename V::Mask take;
    for (int l = 0; l < W; ++l) take[l] = accepted >> l & 1u ? -1 : 0;
    for (int m = 0; m < n_; ++m) x_[m] = select(take, x_new_[m], x_[m]);
    if constexpr (Tableau::fsal) {
      for (int m = 0; m < n_; ++m) {
        k_[0][m] = select(take, k_[kStages - 1][m], k_[0][m]);
        x0_[m] = select(take, x_new_[m], x0_[m]);
      }
      t0_ = select(take, t_end_, t0_);
      have_k0_ |= accepted;
    } else {
      have_k0_ &= ~accepted;
    }
  }

 private:
  static constexpr unsigned kAll = (1u << W) - 1;

  // out = f(in, t) in every lane; the lanes whose mass matrix is singular are recorded once.
  void evaluate(const V* in, const V& t, V* out, unsigned& singular, LaneSingular* where) {
    double times[W];
    LanePivot pivots[W];
    t.store(times);
    const unsigned bad = dynamics_.evaluate(reinterpret_cast<const double*>(in), times,
                                            reinterpret_cast<double*>(out), pivots);
    const unsigned first = bad & ~singular;
    if (!first) return;
    for (int l = 0; l < W; ++l) {
      if (!(first >> l & 1u)) continue;
      where[l].t = times[l];
      where[l].pivot = pivots[l];
      for (int m = 0; m < n_; ++m) where[l].x[m] = in[m][l];
    }
    singular |= first;
  }

  LaneDynamics& dynamics_;
  int n_;
  double atol_, rtol_;
  V x_[rk::kMaxLaneState], x0_[rk::kMaxLaneState], x_new_[rk::kMaxLaneState], tmp_[rk::kMaxLaneState];
  V k_[kStages][rk::kMaxLaneState];
  V t0_ = 0.0, t_end_ = 0.0;
  unsigned have_k0_ = 0;
};

// The steppers of the two instruction sets for a method that runs in lanes (integrate/ensemble.hpp,
// runs_in_lanes): lane_steppers_sse2.cpp (width 2) and lane_steppers_avx2.cpp (width 4). The
// caller owns the result; `dynamics` must be of the same width and outlive it.
LaneStepper* new_lane_stepper_sse2(Method method, LaneDynamics& dynamics, int n, double atol, double rtol);
LaneStepper* new_lane_stepper_avx2(Method method, LaneDynamics& dynamics, int n, double atol, double rtol);

// The stepper of `method` on lanes, for the units above; null for a method that does not run in lanes.
template <int W, class Tag>
LaneStepper* new_lane_stepper(Method method, LaneDynamics& dynamics, int n, double atol, double rtol) {
  switch (method) {
    case Method::verner65: return new LaneStepperFor<W, Tag, rk::Vern6Tableau>(dynamics, n, atol, rtol);
    case Method::verner87: return new LaneStepperFor<W, Tag, rk::Vern8Tableau>(dynamics, n, atol, rtol);
    case Method::verner98: return new LaneStepperFor<W, Tag, rk::Vern9Tableau>(dynamics, n, atol, rtol);
    case Method::dop853: return new LaneStepperFor<W, Tag, rk::Dop853Tableau>(dynamics, n, atol, rtol);
    default: return nullptr;
  }
}

}  // namespace cardan::detail
