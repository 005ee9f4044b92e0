// An embedded explicit Runge-Kutta pair as an odeint controlled stepper.
//
// One step of size h from (t, x) with stages k_i = f(x + h sum_{j<i} a_ij k_j, t + c_i h) gives
//   x_new = x + h sum_i b_i k_i   and the error estimate   err_i = h sum_j e_j k_j   (e = b - bhat),
// measured in the RMS norm of Hairer and scipy,
//   E = sqrt( (1/n) sum_i (err_i / sc_i)^2 ),   sc_i = atol + rtol max(|x_i|, |x_new_i|).
// A tableau with members e5 and e3 (DOP853) uses Hairer's combined estimate instead,
//   E = |h| S5 / sqrt(n (S5 + 0.01 S3)),   S5 = sum_i (e5.k / sc_i)^2,  S3 = sum_i (e3.k / sc_i)^2,
// which behaves as h^8 (5th- and 3rd-order differences, dop853.f and scipy's DOP853).
//
// Step control (Hairer, Norsett, Wanner, Solving ODEs I, II.4): with q the order of E and
// alpha = 1/(q+1) - 0.75 beta (beta = 0 unless Lund stabilisation is asked for, as in dopri5.f),
//   accept when E <= 1, h_new = h min(fac_max, safety E^(-alpha) E_old^beta), E_old the last accepted
//   E (at least 1e-4), with no growth right after a rejection; reject otherwise,
//   h_new = h max(fac_min, safety E^(-alpha)). A NaN or infinite E is a rejection with the smallest
//   ratio, never a pass.
//
// First stage: k_1 = f(x, t) is kept with the (x, t) it belongs to and reused when the next call
// starts from the same point: after a rejection, and after an accepted step of an FSAL tableau
// (whose last stage is f(x_new, t + h)). So a rejected step costs one evaluation less, and an FSAL
// pair with s stages costs s - 1 per step. A stepper holds scratch and that cache, so use one per
// system and per thread, and call reset() before reusing it on another system.
//
// The arithmetic of a step (StageArithmetic) is written once for T = double or lane vectors
// (model/lanes.hpp), and the controller (control) once for one trajectory, so that the ensemble's
// lanes (ensemble.hpp) step exactly as this stepper does, each lane as its own trajectory.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

#include <boost/numeric/odeint/stepper/controlled_step_result.hpp>
#include <boost/numeric/odeint/stepper/stepper_categories.hpp>

namespace cardan::rk {

// The most entries a scalar step takes: x of 8 links (32) with 32 tangent vectors and three
// quadratures (src/chaos). The scratch of a step lives on the stack, sized by this.
inline constexpr std::size_t kMaxState = 32 * 33 + 3;
// The most entries a step on lanes takes: x of 8 links (ensembles step trajectories, not
// extended systems), so that lane scratch stays small.
inline constexpr std::size_t kMaxLaneState = 32;

struct StepControl {
  double safety = 0.9;   // factor on the optimal step ratio
  double fac_min = 0.2;  // smallest ratio h_new / h
  double fac_max = 10.0; // largest ratio h_new / h
  double beta = 0.0;     // Lund (PI) stabilisation; 0 is the standard controller
};

// The controller of a tableau's stepper: its `control` member when it has one (DOP853's), else
// the standard one.
template <class Tableau>
constexpr StepControl default_control() {
  if constexpr (requires { Tableau::control; }) {
    return Tableau::control;
  } else {
    return {};
  }
}

// What the controller remembers between the steps of one trajectory.
struct ControllerState {
  bool rejected = false;  // the last step tried was rejected
  double err_old = 1e-4;  // E of the last accepted step (at least 1e-4)
};

// The controller's verdict on a step of size h whose error norm is err: accepted or not, and the
// next step size (see the top of the file).
struct Verdict {
  bool accepted;
  double dt;
};
inline Verdict control(const StepControl& c, int embedded_order, double err, double h, ControllerState& state) {
  const double expo = -(1.0 / (embedded_order + 1) - 0.75 * c.beta);
  if (err <= 1.0) {
    double factor = c.fac_max;
    if (err > 0.0) {
      factor = c.safety * std::pow(err, expo);
      if (c.beta != 0.0) factor *= std::pow(state.err_old, c.beta);
      factor = std::min(c.fac_max, std::max(c.fac_min, factor));
    }
    if (state.rejected) factor = std::min(1.0, factor);
    state.rejected = false;
    state.err_old = std::max(err, 1e-4);
    return {true, h * factor};
  }
  const double factor = std::isfinite(err) ? std::max(c.fac_min, c.safety * std::pow(err, expo)) : c.fac_min;
  state.rejected = true;
  return {false, h * factor};
}

// 0 where `zero` holds, else v (lanes.hpp has it for lanes and their mask).
inline double zero_where(bool zero, double v) { return zero ? 0.0 : v; }

// The arithmetic of one step of a tableau on n <= MaxN entries of T: the stage arguments, the
// solution and the error norm, from the stages k[0..s-1] (arrays of n). Every entry is computed
// alone, the same operations for T = double and for lanes.
template <class Tableau, class T, std::size_t MaxN = kMaxState>
struct StageArithmetic {
  static constexpr int stages = Tableau::stages;

  // Whether stage i is evaluated at x_new (the FSAL stage) instead of the scratch argument.
  static constexpr bool at_x_new(int i) { return Tableau::fsal && i == stages - 1; }

  // Stages 1 .. s-1 of a step from (x, t) of size h, k[0] = f(x, t) given: each argument into
  // x_new (at_x_new) or tmp, then eval(i, t + c_i h) fills k[i]; a tableau without FSAL ends with
  // x_new = x + h sum b_j k_j. The stage loop is unrolled so that every tableau weight is a
  // compile-time constant: the zero weights vanish and each stage is a few short loops.
  template <class Eval>
  static void rest_of_step(T* const* k, std::size_t n, const T* x, const T& t, const T& h, T* x_new, T* tmp,
                           Eval&& eval) {
    [&]<int... I>(std::integer_sequence<int, I...>) {
      (
          [&] {
            constexpr int i = I + 1;
            combine<i>(k, n, Tableau::c[i], x, h, at_x_new(i) ? x_new : tmp);
            eval(i, t + Tableau::c[i] * h);
          }(),
          ...);
    }(std::make_integer_sequence<int, stages - 1>{});
    if constexpr (!Tableau::fsal) combine<kRowB>(k, n, 1.0, x, h, x_new);
  }

  // The error norm E of the step from x to x_new of size h (see the top of the file). The
  // 0 * k_1 term keeps a non-finite first stage in E (a NaN E is a rejection).
  static T error_norm(const T* const* k, std::size_t n, const T* x, const T* x_new, const T& h, double atol,
                      double rtol) {
    using std::abs;
    using std::max;
    using std::sqrt;
    if constexpr (requires { Tableau::e5; Tableau::e3; }) {
      T d5[MaxN], d3[MaxN];
      differences<kRowE5>(k, n, d5);
      differences<kRowE3>(k, n, d3);
      T s5 = 0.0, s3 = 0.0;
      for (std::size_t m = 0; m < n; ++m) {
        const T sc = atol + rtol * max(abs(x[m]), abs(x_new[m]));
        const T e5 = (0.0 * k[0][m] + d5[m]) / sc;
        const T e3 = (0.0 * k[0][m] + d3[m]) / sc;
        s5 += e5 * e5;
        s3 += e3 * e3;
      }
      return zero_where((s5 == 0.0) & (s3 == 0.0), abs(h) * s5 / sqrt((s5 + 0.01 * s3) * static_cast<double>(n)));
    } else {
      T d[MaxN];
      differences<kRowE>(k, n, d);
      T s = 0.0;
      for (std::size_t m = 0; m < n; ++m) {
        const T sc = atol + rtol * max(abs(x[m]), abs(x_new[m]));
        const T em = h * (0.0 * k[0][m] + d[m]) / sc;
        s += em * em;
      }
      return sqrt(s / static_cast<double>(n));
    }
  }

 private:
  // Weight rows by number: a[i] for i < stages, then b and the error rows.
  static constexpr int kRowB = stages, kRowE = stages + 1, kRowE5 = stages + 2, kRowE3 = stages + 3;
  template <int R>
  static constexpr const std::array<double, stages>& row() {
    if constexpr (R < stages) return Tableau::a[R];
    else if constexpr (R == kRowB) return Tableau::b;
    else if constexpr (R == kRowE) return Tableau::e;
    else if constexpr (R == kRowE5) return Tableau::e5;
    else return Tableau::e3;
  }

  // out = x + h sum_{j < count} w_j k_j, written as x + h (wsum k_1 + sum_{j>1} w_j (k_j - k_1)) with
  // wsum = sum_j w_j exactly (c_i, 1 or 0): the rounding of large coefficients (Vern6's reach 176)
  // then multiplies k_j - k_1 = O(h) and not k_j, so it does not leave an O(h) consistency defect.
  // The weights are row<R>().
  template <int R>
  static void combine(const T* const* k, std::size_t n, double wsum, const T* x, const T& h, T* out) {
    T s[MaxN];
    differences<R>(k, n, s);
    const T* k1 = k[0];
    for (std::size_t m = 0; m < n; ++m) out[m] = x[m] + h * (wsum * k1[m] + s[m]);
  }

  // s[m] = sum_{0 < j < count(R)} w_j (k_j[m] - k_1[m]) with w = row<R>(), j ascending, zero
  // weights skipped: the rounding is that of a plain loop over j for each m.
  template <int R>
  static void differences(const T* const* k, std::size_t n, T* s) {
    constexpr const std::array<double, stages>& w = row<R>();
    constexpr int count = R < stages ? R : stages;
    for (std::size_t m = 0; m < n; ++m) s[m] = 0.0;
    const T* k1 = k[0];
    [&]<int... J>(std::integer_sequence<int, J...>) {
      (
          [&] {
            if constexpr (J + 1 < count && w[J + 1] != 0.0) {
              const T* kj = k[J + 1];
              for (std::size_t m = 0; m < n; ++m) s[m] += w[J + 1] * (kj[m] - k1[m]);
            }
          }(),
          ...);
    }(std::make_integer_sequence<int, stages - 1>{});
  }
};

template <class Tableau>
class EmbeddedRungeKutta {
 public:
  using state_type = std::vector<double>;
  using deriv_type = std::vector<double>;
  using value_type = double;
  using time_type = double;
  using order_type = unsigned short;
  using stepper_category = boost::numeric::odeint::controlled_stepper_tag;
  using Arithmetic = StageArithmetic<Tableau, double>;
  static constexpr int stages = Tableau::stages;

  EmbeddedRungeKutta(double atol, double rtol, StepControl control = default_control<Tableau>())
      : atol_(atol), rtol_(rtol), control_(control) {}

  static constexpr order_type order() { return Tableau::order; }
  static constexpr order_type error_order() { return Tableau::embedded_order; }

  // One controlled step: on success x, t advance and dt becomes the next step; on failure dt shrinks.
  template <class System>
  boost::numeric::odeint::controlled_step_result try_step(System sys, state_type& x, double& t, double& dt) {
    const double h = dt;
    stages_from(sys, x, t, h);
    const double err = error_norm(x, h);
    last_error_ = err;
    const Verdict v = control(control_, Tableau::embedded_order, err, h, controller_);
    dt = v.dt;
    if (!v.accepted) return boost::numeric::odeint::fail;
    accept(x, t, h);
    return boost::numeric::odeint::success;
  }

  // One step of fixed size h without control (convergence tests); x and t advance.
  template <class System>
  void do_step(System sys, state_type& x, double& t, double h) {
    stages_from(sys, x, t, h);
    last_error_ = error_norm(x, h);
    accept(x, t, h);
  }

  // Forgets the cached first stage (before using the stepper on another system).
  void reset() {
    have_k0_ = false;
    controller_ = {};
  }

  // The error norm E of the last step tried.
  double last_error() const { return last_error_; }

 private:
  // All stages of a step from (x, t) with size h; x_new_ gets the propagated solution.
  template <class System>
  void stages_from(System& sys, const state_type& x, double t, double h) {
    const std::size_t n = x.size();
    if (x_new_.size() != n) {
      if (n > kMaxState) throw std::length_error("EmbeddedRungeKutta: state larger than kMaxState");
      for (auto& k : k_) k.assign(n, 0.0);
      x_new_.assign(n, 0.0);
      tmp_.assign(n, 0.0);
      have_k0_ = false;
    }
    if (!(have_k0_ && t == t0_ && x == x0_)) {
      sys(x, k_[0], t);
      x0_ = x;
      t0_ = t;
      have_k0_ = true;
    }
    double* k[stages];
    for (int i = 0; i < stages; ++i) k[i] = k_[i].data();
    Arithmetic::rest_of_step(k, n, x.data(), t, h, x_new_.data(), tmp_.data(), [&](int i, double ti) {
      sys(static_cast<const state_type&>(Arithmetic::at_x_new(i) ? x_new_ : tmp_), k_[i], ti);
    });
  }

  double error_norm(const state_type& x, double h) const {
    const double* k[stages];
    for (int i = 0; i < stages; ++i) k[i] = k_[i].data();
    return Arithmetic::error_norm(k, x.size(), x.data(), x_new_.data(), h, atol_, rtol_);
  }

  // Moves (x, t) to the step's end and keeps f(x_new) as the next first stage for FSAL tableaus.
  void accept(state_type& x, double& t, double h) {
    if constexpr (Tableau::fsal) {
      std::swap(k_[0], k_[stages - 1]);
      x0_ = x_new_;
      t0_ = t + h;
      have_k0_ = true;
    } else {
      have_k0_ = false;
    }
    x.swap(x_new_);
    t += h;
  }

  double atol_, rtol_;
  StepControl control_;
  ControllerState controller_;
  std::array<state_type, stages> k_;
  state_type x_new_, tmp_, x0_;
  double t0_ = 0.0;
  bool have_k0_ = false;
  double last_error_ = 0.0;
};

}  // namespace cardan::rk
