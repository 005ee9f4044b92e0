#include "integrate/rosenbrock.hpp"

#include <algorithm>
#include <cmath>

#include <boost/numeric/odeint.hpp>

namespace cardan::detail {

namespace {

namespace odeint = boost::numeric::odeint;
using Vector = boost::numeric::ublas::vector<double>;
using Matrix = boost::numeric::ublas::matrix<double>;

struct Rhs {
  StiffHooks* hooks;
  void operator()(const Vector& x, Vector& dxdt, double t) const { hooks->rhs(&x[0], &dxdt[0], t); }
};

// Forward differences with steps sqrt(eps) max(1, |x_j|).
struct Jacobian {
  StiffHooks* hooks;
  void operator()(const Vector& x, Matrix& J, double t, Vector& dfdt) const {
    const std::size_t n = x.size();
    const double root_eps = 1.4901161193847656e-08;
    Vector f0(n), f1(n), xp(x);
    hooks->rhs(&x[0], &f0[0], t);
    for (std::size_t j = 0; j < n; ++j) {
      const double h = root_eps * std::max(1.0, std::abs(x[j]));
      xp[j] = x[j] + h;
      hooks->rhs(&xp[0], &f1[0], t);
      for (std::size_t i = 0; i < n; ++i) J(i, j) = (f1[i] - f0[i]) / h;
      xp[j] = x[j];
    }
    const double ht = root_eps * std::max(1.0, std::abs(t));
    hooks->rhs(&x[0], &f1[0], t + ht);
    for (std::size_t i = 0; i < n; ++i) dfdt[i] = (f1[i] - f0[i]) / ht;
  }
};

}  // namespace

void run_rosenbrock4(StiffHooks& hooks, const std::vector<double>& x0, double t0, std::int64_t count,
                     double atol, double rtol, double dt0) {
  odeint::rosenbrock4_controller<odeint::rosenbrock4<double>> stepper(atol, rtol);
  Vector x(x0.size());
  std::copy(x0.begin(), x0.end(), x.begin());
  const auto system = std::make_pair(Rhs{&hooks}, Jacobian{&hooks});
  double t = t0, dt = dt0;
  for (std::int64_t i = 0; i < count; ++i) {
    const double target = hooks.target(i);
    while (t < target) {
      double step = std::min(dt, target - t);
      const bool cut = step < dt;
      double t_new = t;
      if (stepper.try_step(system, x, t_new, step) == odeint::success) {
        t = cut ? target : t_new;
        dt = cut ? std::max(dt, step) : step;
        hooks.accepted(&x[0], x.size(), t);
      } else {
        dt = step;
        hooks.rejected(t, dt);
      }
    }
    hooks.observe(&x[0], x.size(), t);
  }
}

}  // namespace cardan::detail
