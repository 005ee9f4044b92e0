// Numerical trouble that stops a run: where (the time, the link), what, and what to do. The
// integrator raises it (integrate/integrate.hpp), and so do the dynamics wherever they are
// evaluated (a singular mass matrix: model/dynamics.hpp).
#pragma once

#include <stdexcept>
#include <string>

namespace cardan {

// what() reads "numerical trouble at t = T s, link L: CAUSE\n  hint: HINT".
class NumericalError : public std::runtime_error {
 public:
  NumericalError(double t, int link, std::string cause, std::string hint);
  double t;            // s, time the run stopped at
  int link;            // 1-based link the trouble is in, 0 when it is not one link's
  std::string cause;
  std::string hint;
};

}  // namespace cardan
