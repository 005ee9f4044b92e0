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

struct StepControl {
  double safety = 0.9;   // factor on the optimal step ratio
  double fac_min = 0.2;  // smallest ratio h_new / h
  double fac_max = 10.0; // largest ratio h_new / h
  double beta = 0.0;     // Lund (PI) stabilisation; 0 is the standard controller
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
  static constexpr int stages = Tableau::stages;
  // x of 8 links (32) with 32 tangent vectors and three quadratures (src/chaos): the scratch of a
  // step lives on the stack, sized by this.
  static constexpr std::size_t kMaxState = 32 * 33 + 3;

  EmbeddedRungeKutta(double atol, double rtol, StepControl control = {})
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
    const double expo = -(1.0 / (Tableau::embedded_order + 1) - 0.75 * control_.beta);
    if (err <= 1.0) {
      double factor = control_.fac_max;
      if (err > 0.0) {
        factor = control_.safety * std::pow(err, expo);
        if (control_.beta != 0.0) factor *= std::pow(err_old_, control_.beta);
        factor = std::min(control_.fac_max, std::max(control_.fac_min, factor));
      }
      if (rejected_) factor = std::min(1.0, factor);
      rejected_ = false;
      err_old_ = std::max(err, 1e-4);
      accept(x, t, h);
      dt = h * factor;
      return boost::numeric::odeint::success;
    }
    const double factor = std::isfinite(err) ? std::max(control_.fac_min, control_.safety * std::pow(err, expo))
                                             : control_.fac_min;
    rejected_ = true;
    dt = h * factor;
    return boost::numeric::odeint::fail;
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
    rejected_ = false;
    err_old_ = 1e-4;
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
    // The stage loop is unrolled so that every tableau weight is a compile-time constant: the
    // zero weights vanish and each stage is a few short loops over the state.
    [&]<int... I>(std::integer_sequence<int, I...>) {
      (stage<I + 1>(sys, x, t, h), ...);
    }(std::make_integer_sequence<int, stages - 1>{});
    if constexpr (!Tableau::fsal) combine<kRowB>(1.0, x, h, x_new_);
  }

  template <int I, class System>
  void stage(System& sys, const state_type& x, double t, double h) {
    // The FSAL stage is evaluated at x_new itself.
    state_type& arg = (Tableau::fsal && I == stages - 1) ? x_new_ : tmp_;
    combine<I>(Tableau::c[I], x, h, arg);
    sys(static_cast<const state_type&>(arg), k_[I], t + Tableau::c[I] * h);
  }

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
  void combine(double wsum, const state_type& x, double h, state_type& out) const {
    const std::size_t n = x.size();
    double s[kMaxState];
    differences<R>(n, s);
    const double* k1 = k_[0].data();
    for (std::size_t m = 0; m < n; ++m) out[m] = x[m] + h * (wsum * k1[m] + s[m]);
  }

  // s[m] = sum_{0 < j < count(R)} w_j (k_j[m] - k_1[m]) with w = row<R>(), j ascending, zero
  // weights skipped: the rounding is that of a plain loop over j for each m.
  template <int R>
  void differences(std::size_t n, double* s) const {
    constexpr const std::array<double, stages>& w = row<R>();
    constexpr int count = R < stages ? R : stages;
    for (std::size_t m = 0; m < n; ++m) s[m] = 0.0;
    const double* k1 = k_[0].data();
    [&]<int... J>(std::integer_sequence<int, J...>) {
      (
          [&] {
            if constexpr (J + 1 < count && w[J + 1] != 0.0) {
              const double* kj = k_[J + 1].data();
              for (std::size_t m = 0; m < n; ++m) s[m] += w[J + 1] * (kj[m] - k1[m]);
            }
          }(),
          ...);
    }(std::make_integer_sequence<int, stages - 1>{});
  }

  // The error norm E of the step just computed (see the top of the file). The 0 * k_1 term keeps
  // a non-finite first stage in E (a NaN E is a rejection).
  double error_norm(const state_type& x, double h) const {
    const std::size_t n = x.size();
    if constexpr (requires { Tableau::e5; Tableau::e3; }) {
      double d5[kMaxState], d3[kMaxState];
      differences<kRowE5>(n, d5);
      differences<kRowE3>(n, d3);
      double s5 = 0.0, s3 = 0.0;
      for (std::size_t m = 0; m < n; ++m) {
        const double sc = atol_ + rtol_ * std::max(std::abs(x[m]), std::abs(x_new_[m]));
        const double e5 = (0.0 * k_[0][m] + d5[m]) / sc;
        const double e3 = (0.0 * k_[0][m] + d3[m]) / sc;
        s5 += e5 * e5;
        s3 += e3 * e3;
      }
      if (s5 == 0.0 && s3 == 0.0) return 0.0;
      return std::abs(h) * s5 / std::sqrt((s5 + 0.01 * s3) * static_cast<double>(n));
    } else {
      double d[kMaxState];
      differences<kRowE>(n, d);
      double s = 0.0;
      for (std::size_t m = 0; m < n; ++m) {
        const double sc = atol_ + rtol_ * std::max(std::abs(x[m]), std::abs(x_new_[m]));
        const double em = h * (0.0 * k_[0][m] + d[m]) / sc;
        s += em * em;
      }
      return std::sqrt(s / static_cast<double>(n));
    }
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
  std::array<state_type, stages> k_;
  state_type x_new_, tmp_, x0_;
  double t0_ = 0.0;
  bool have_k0_ = false;
  bool rejected_ = false;
  double last_error_ = 0.0;
  double err_old_ = 1e-4;
};

}  // namespace cardan::rk
