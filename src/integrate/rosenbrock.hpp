// odeint's rosenbrock4 (implicit, L-stable, order 4 with an embedded order-3 estimate) behind a
// narrow interface. Boost 1.74's uBLAS, which rosenbrock4 is built on, does not compile as
// C++20 (it calls std::allocator::construct), so rosenbrock.cpp alone is compiled as C++17 and
// this header uses nothing newer.
#pragma once

#include <cstdint>
#include <vector>

namespace cardan::detail {

// What the stepping loop needs from its caller; every hook may throw to stop the run.
class StiffHooks {
 public:
  virtual ~StiffHooks() = default;
  virtual void rhs(const double* x, double* dxdt, double t) = 0;
  virtual void accepted(const double* x, std::size_t n, double t) = 0;   // check and count
  virtual void rejected(double t, double dt) = 0;                        // count, check dt
  virtual void observe(const double* x, std::size_t n, double t) = 0;
  virtual double target(std::int64_t i) = 0;
};

// Integrates from (t0, x0) with rosenbrock4, stopping on target(0 .. count-1) exactly.
// The Jacobian is taken by forward differences of rhs.
void run_rosenbrock4(StiffHooks& hooks, const std::vector<double>& x0, double t0, std::int64_t count,
                     double atol, double rtol, double dt0);

}  // namespace cardan::detail
