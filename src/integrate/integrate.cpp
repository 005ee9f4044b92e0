// The stepping loop cardan owns around Boost.Odeint's steppers.
//
// odeint's integrate functions accept a NaN error estimate as a pass (the comparison with the
// tolerance is false) and let step sizes collapse (odeint-v2 #79). Here every accepted state is
// checked, step sizes are bounded below by dt_min, steps are counted against max_steps, and a
// singular mass matrix inside the right-hand side stops the run as the dynamics report it (a
// NumericalError with the stage's time and link).
//
// Samples are taken at exactly the requested times:
//   - adaptive steppers stop on each sample time (the step is cut to land on it);
//   - dopri5 uses its dense output (4th-order continuous extension), which keeps step sizes
//     free of the sample spacing;
//   - fixed-step methods (rk4, adams_bashforth_moulton) keep their grid t0 + k dt and reach a
//     sample between grid points with one partial rk4 step from the last grid point, so the
//     grid, and so the solution on it, does not depend on the sample times.
#include "integrate/integrate.hpp"

#include <chrono>
#include <cmath>

#include <boost/numeric/odeint.hpp>

#include "integrate/dop853.hpp"
#include "integrate/methods.hpp"
#include "integrate/poincare.hpp"
#include "integrate/verner.hpp"
#include "integrate/rosenbrock.hpp"
#include "integrate/run_checks.hpp"
#include "model/dynamics.hpp"
#include "scene/chain_limits.hpp"

namespace cardan {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

namespace {

// The ODE system odeint sees, by reference (the evaluator holds scratch space): counts nothing
// itself. Dyn is Dynamics (x = (q, q')) or a system that extends the state (the variational
// equations of model/variational.hpp): both count their evaluations, and a singular mass matrix
// leaves either as a SingularMassMatrix, a NumericalError with the stage's time and link.
template <class Dyn>
struct System {
  const Dyn* dyn;
  template <class S>
  void operator()(const S& x, S& dxdt, double t) const {
    (*dyn)(x, dxdt, t);
  }
};

template <class Dyn>
class Loop {
 public:
  using Sys = System<Dyn>;
  Loop(const Model& model, const IntegratorSpec& spec, Dyn dyn, std::int64_t count,
       const std::function<double(std::int64_t)>& time, const Observer& observe)
      : spec_(spec), dyn_(std::move(dyn)), count_(count), time_(time), observe_(observe), checks_(model, spec) {}

  void check_state(std::span<const double> x, double t) const { checks_.check_state(x, t); }
  void count_step(double t) { checks_.count_step(t); }
  void check_dt(double t, double dt) const { checks_.check_dt(t, dt); }
  template <class S>
  void observe(double t, const S& x) const {
    observe_(t, std::span<const double>(&x[0], x.size()));
  }

  // Adaptive stepping with steps cut to land on each sample time.
  template <class Stepper, class Sys, class S>
  void controlled(Stepper& stepper, Sys sys, S& x, double t) {
    double dt = spec_.dt;
    for (std::int64_t i = 0; i < count_; ++i) {
      const double target = time_(i);
      while (t < target) {
        double step = std::min(dt, target - t);
        const bool cut = step < dt;
        double t_new = t;
        if (stepper.try_step(sys, x, t_new, step) == odeint::success) {
          check_state(x, t_new);
          t = cut ? target : t_new;
          dt = cut ? std::max(dt, step) : step;
          count_step(t);
        } else {
          ++stats.rejected;
          dt = step;
          check_dt(t, dt);
        }
      }
      observe(t, x);
    }
  }

  // Dense-output stepping: samples from the continuous extension.
  template <class Stepper>
  void dense(Stepper& stepper, State& x, double t) {
    const Sys sys{&dyn_};
    stepper.initialize(x, t, spec_.dt);
    State sample(x.size());
    for (std::int64_t i = 0; i < count_; ++i) {
      const double target = time_(i);
      while (stepper.current_time() < target) {
        try {
          stepper.do_step(sys);
        } catch (const odeint::step_adjustment_error&) {
          check_dt(stepper.current_time(), 0.0);
        }
        check_state(stepper.current_state(), stepper.current_time());
        check_dt(stepper.current_time(), stepper.current_time_step());
        count_step(stepper.current_time());
      }
      if (target == stepper.current_time()) {
        observe(target, stepper.current_state());
      } else {
        stepper.calc_state(target, sample);
        observe(target, sample);
      }
    }
  }

  // Dense-output stepping to t_end, handing on the states where x[column] crosses `value`
  // (direction > 0: upwards, < 0: downwards, 0: both), each located on the interpolant by
  // Illinois regula falsi to 1e-12 s.
  template <class Stepper>
  void crossings(Stepper& stepper, State& x, double t, double t_end, int column, double value, int direction,
                 std::int64_t max_points, const PointObserver& observe) {
    const Sys sys{&dyn_};
    stepper.initialize(x, t, spec_.dt);
    State probe(x.size());
    double g_prev = x[column] - value;
    std::int64_t n = 0;
    while (stepper.current_time() < t_end && n < max_points) {
      const double t_prev = stepper.current_time();
      try {
        stepper.do_step(sys);
      } catch (const odeint::step_adjustment_error&) {
        check_dt(stepper.current_time(), 0.0);
      }
      const State& now = stepper.current_state();
      const double t_now = stepper.current_time();
      check_state(now, t_now);
      check_dt(t_now, stepper.current_time_step());
      count_step(t_now);
      const double g_now = now[column] - value;
      const bool up = g_prev < 0 && g_now >= 0, down = g_prev > 0 && g_now <= 0;
      if ((up && direction >= 0) || (down && direction <= 0)) {
        double a = t_prev, b = std::min(t_now, t_end), ga = g_prev, gb = g_now;
        if (b < t_now) {
          stepper.calc_state(b, probe);
          gb = probe[column] - value;
        }
        if ((ga < 0) != (gb < 0) || gb == 0) {
          int side = 0;
          double root = b;
          for (int it = 0; it < 200 && b - a > 1e-12; ++it) {
            root = (a * gb - b * ga) / (gb - ga);
            if (!(root > a && root < b)) root = 0.5 * (a + b);
            stepper.calc_state(root, probe);
            const double gr = probe[column] - value;
            if ((gr < 0) == (ga < 0)) {
              a = root, ga = gr;
              if (side == -1) gb *= 0.5;
              side = -1;
            } else {
              b = root, gb = gr;
              if (side == 1) ga *= 0.5;
              side = 1;
            }
            if (gr == 0) break;
          }
          stepper.calc_state(root, probe);
          observe(n++, root, std::span<const double>(probe.data(), probe.size()));
        }
      }
      g_prev = g_now;
    }
  }

  // Fixed grid t0 + k dt; `advance` moves (x, t) on by whole grid steps and returns how many.
  template <class Advance>
  void fixed(State& x, double t0, Advance advance, std::int64_t steps_per_advance_first) {
    const Sys sys{&dyn_};
    const double dt = spec_.dt;
    odeint::runge_kutta4<State> partial;
    std::int64_t k = 0;
    bool first = true;
    State sample(x.size());
    for (std::int64_t i = 0; i < count_; ++i) {
      const double target = time_(i);
      for (;;) {
        const std::int64_t ahead = first ? steps_per_advance_first : 1;
        const double t_ahead = t0 + static_cast<double>(k + ahead) * dt;
        if (t_ahead > target + 1e-9 * dt) break;
        k += advance(sys, x, t0 + static_cast<double>(k) * dt, dt);
        first = false;
        check_state(x, t0 + static_cast<double>(k) * dt);
        for (std::int64_t s = 0; s < ahead; ++s) count_step(t0 + static_cast<double>(k) * dt);
      }
      const double t_grid = t0 + static_cast<double>(k) * dt;
      if (target - t_grid <= 1e-9 * dt) {
        observe(target, x);
      } else {
        sample = x;
        partial.do_step(sys, sample, t_grid, target - t_grid);
        check_state(sample, target);
        observe(target, sample);
      }
    }
  }

  const IntegratorSpec& spec_;
  Dyn dyn_;
  std::int64_t count_;
  const std::function<double(std::int64_t)>& time_;
  const Observer& observe_;
  detail::RunChecks checks_;
  RunStats& stats = checks_.stats;
};

// The hooks rosenbrock4's loop (rosenbrock.cpp, C++17) calls back into this loop's checks.
template <class Dyn>
class StiffLoop final : public detail::StiffHooks {
 public:
  StiffLoop(Loop<Dyn>& loop, std::size_t n) : loop_(loop), sys_{&loop.dyn_}, n_(n) {}
  void rhs(const double* x, double* dxdt, double t) override {
    const std::size_t n = n_;
    x_.assign(x, x + n);
    dx_.resize(n);
    sys_(x_, dx_, t);
    std::copy(dx_.begin(), dx_.end(), dxdt);
  }
  void accepted(const double* x, std::size_t n, double t) override {
    x_.assign(x, x + n);
    loop_.check_state(x_, t);
    loop_.count_step(t);
  }
  void rejected(double t, double dt) override {
    ++loop_.stats.rejected;
    loop_.check_dt(t, dt);
  }
  void observe(const double* x, std::size_t n, double t) override {
    loop_.observe_(t, std::span<const double>(x, n));
  }
  double target(std::int64_t i) override { return loop_.time_(i); }

 private:
  Loop<Dyn>& loop_;
  typename Loop<Dyn>::Sys sys_;
  std::size_t n_;
  State x_, dx_;
};

using Checker = odeint::default_error_checker<double, odeint::range_algebra, odeint::default_operations>;

template <class Stepper>
auto controlled_stepper(const IntegratorSpec& s) {
  // a_x = 1, a_dxdt = 0: the usual mixed test |err_i| <= atol + rtol |x_i|.
  return odeint::controlled_runge_kutta<Stepper>(Checker(s.atol, s.rtol, 1.0, 0.0));
}

// dopri5 with its dense output (4th-order continuous extension), the same for samples and sections.
auto dense_dopri5(const IntegratorSpec& s) {
  using Controlled = odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>>;
  return odeint::dense_output_runge_kutta<Controlled>(Controlled(Checker(s.atol, s.rtol, 1.0, 0.0)));
}

// Runs `method` (resolved, not auto) from (t0, x0) through the loop: the one dispatch over the
// method table (a missing case is a compiler warning, -Wswitch).
template <class Dyn>
void run_method(Method method, Loop<Dyn>& loop, State& x0, double t0, std::int64_t count) {
  const IntegratorSpec& spec = loop.spec_;
  const typename Loop<Dyn>::Sys sys{&loop.dyn_};
  // Every controlled stepper goes through the same loop, which cuts steps to land on samples.
  auto adaptive = [&](auto stepper) { loop.controlled(stepper, sys, x0, t0); };
  using Sys = typename Loop<Dyn>::Sys;
  switch (method) {
    case Method::automatic: throw std::logic_error("run_method: resolve \"auto\" first");
    case Method::rk4: {
      odeint::runge_kutta4<State> rk4;
      loop.fixed(x0, t0, [&](const Sys& s, State& x, double t, double dt) { rk4.do_step(s, x, t, dt); return std::int64_t{1}; }, 1);
      return;
    }
    case Method::adams_bashforth_moulton: {
      odeint::adams_bashforth_moulton<5, State> abm;
      bool started = false;
      loop.fixed(x0, t0, [&](const Sys& s, State& x, double t, double dt) {
        if (!started) {
          started = true;
          abm.initialize(s, x, t, dt);  // runge_kutta4 start-up, 4 steps
          return std::int64_t{4};
        }
        abm.do_step(s, x, t, dt);
        return std::int64_t{1};
      }, 4);
      return;
    }
    case Method::dopri5: {
      auto stepper = dense_dopri5(spec);
      loop.dense(stepper, x0, t0);
      return;
    }
    case Method::cash_karp54: return adaptive(controlled_stepper<odeint::runge_kutta_cash_karp54<State>>(spec));
    case Method::fehlberg78: return adaptive(controlled_stepper<odeint::runge_kutta_fehlberg78<State>>(spec));
    case Method::bulirsch_stoer: return adaptive(odeint::bulirsch_stoer<State>(spec.atol, spec.rtol, 1.0, 0.0));
    case Method::verner65: return adaptive(rk::Verner65(spec.atol, spec.rtol));
    case Method::verner87: return adaptive(rk::Verner87(spec.atol, spec.rtol));
    case Method::verner98: return adaptive(rk::Verner98(spec.atol, spec.rtol));
    case Method::dop853: return adaptive(rk::Dop853(spec.atol, spec.rtol));
    case Method::rosenbrock4: {
      StiffLoop<Dyn> hooks(loop, x0.size());
      detail::run_rosenbrock4(hooks, x0, t0, count, spec.atol, spec.rtol, spec.dt);
      return;
    }
  }
}

// Checks the arguments, runs, fills the stats.
template <class Dyn>
RunStats run(const Model& model, const IntegratorSpec& spec, Dyn dyn, std::vector<double> x0, double t0, std::int64_t count,
             const std::function<double(std::int64_t)>& time, const Observer& observe) {
  if (!(spec.rtol > 0) || !(spec.atol > 0)) throw std::invalid_argument("integrator: rtol and atol must be > 0");
  if (!(spec.dt > 0)) throw std::invalid_argument("integrator.dt: must be > 0");
  const auto start = std::chrono::steady_clock::now();
  Loop<Dyn> loop(model, spec, std::move(dyn), count, time, observe);
  loop.check_state(x0, t0);
  run_method(resolve_method(model, spec.method), loop, x0, t0, count);
  loop.stats.rhs_evals = loop.dyn_.evaluations;
  loop.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return loop.stats;
}

// An ExtendedSystem as the loop's Dyn: names its model, counts its evaluations.
struct Extended {
  const ExtendedSystem* system;
  mutable std::int64_t evaluations = 0;
  const Model& model() const { return system->model(); }
  template <class S>
  void operator()(const S& s, S& ds, double t) const {
    system->rhs(&s[0], &ds[0], t);
    ++evaluations;
  }
};

}  // namespace

Method resolve_method(const Model& model, Method method) {
  if (method != Method::automatic) return method;
  // The loader's rule (scene/chain_limits.hpp), so its step bound counts for the method run.
  for (const Link& l : model.link)
    if (stiff_spring(l.stiffness, l.inertia.x() + l.mass * l.com * l.com)) return Method::rosenbrock4;
  return Method::verner87;
}

std::vector<double> initial_state(const Model& model, const InitialSpec& initial) {
  const std::size_t n = static_cast<std::size_t>(model.links());
  auto get = [&](const std::vector<double>& v, std::size_t i, const char* name) {
    if (v.empty()) return 0.0;
    if (v.size() != n) {
      throw std::invalid_argument(std::string("initial.") + name + ": has " + std::to_string(v.size()) +
                                  " entries but the model has " + std::to_string(n) + " links");
    }
    return v[i];
  };
  std::vector<double> x(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    x[2 * i] = get(initial.phi, i, "phi");
    x[2 * i + 1] = get(initial.theta, i, "theta");
    x[2 * n + 2 * i] = get(initial.dphi, i, "dphi");
    x[2 * n + 2 * i + 1] = get(initial.dtheta, i, "dtheta");
  }
  return x;
}

RunStats integrate_at(const Model& model, const IntegratorSpec& spec, std::vector<double> x0, double t0,
                      std::int64_t count, const std::function<double(std::int64_t)>& time, const Observer& observe) {
  if (x0.size() != static_cast<std::size_t>(model.state_size()))
    throw std::invalid_argument("integrate_at: the state has the wrong size");
  return run(model, spec, Dynamics(model), std::move(x0), t0, count, time, observe);
}

RunStats integrate_extended_at(const ExtendedSystem& system, const IntegratorSpec& spec, std::vector<double> s0,
                               double t0, std::int64_t count, const std::function<double(std::int64_t)>& time,
                               const Observer& observe) {
  if (s0.size() != system.state_size() || system.state_size() < static_cast<std::size_t>(system.model().state_size()))
    throw std::invalid_argument("integrate_extended_at: the state has the wrong size");
  return run(system.model(), spec, Extended{&system}, std::move(s0), t0, count, time, observe);
}

RunStats section_crossings(const Model& model, const IntegratorSpec& spec, std::vector<double> x0, double t0,
                           double t_end, int column, double value, int direction, std::int64_t max_points,
                           const PointObserver& observe) {
  if (method_info(spec.method).kind != MethodKind::dense_output && spec.method != Method::automatic) {
    throw std::invalid_argument("poincare: section maps are located on a dense-output interpolant; use "
                                "integrator.method = \"dopri5\" (got \"" +
                                std::string(name_of(spec.method, method_names)) + "\")");
  }
  if (column < 0 || column >= model.state_size()) throw std::invalid_argument("poincare.section: no such state column");
  const auto start = std::chrono::steady_clock::now();
  const std::function<double(std::int64_t)> none = [](std::int64_t) { return 0.0; };
  const Observer ignore = [](double, std::span<const double>) {};
  Loop<Dynamics> loop(model, spec, Dynamics(model), 0, none, ignore);
  loop.check_state(x0, t0);
  auto stepper = dense_dopri5(spec);
  loop.crossings(stepper, x0, t0, t_end, column, value, direction, max_points, observe);
  loop.stats.rhs_evals = loop.dyn_.evaluations;
  loop.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return loop.stats;
}

RunStats integrate_at(const Model& model, const IntegratorSpec& spec, std::vector<double> x0, double t0,
                      std::span<const double> times, const Observer& observe) {
  const std::function<double(std::int64_t)> time = [&](std::int64_t i) { return times[static_cast<std::size_t>(i)]; };
  return integrate_at(model, spec, std::move(x0), t0, static_cast<std::int64_t>(times.size()), time, observe);
}

}  // namespace cardan
