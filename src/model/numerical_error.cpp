// The one text of a NumericalError.
#include "model/numerical_error.hpp"

#include <cstdio>

namespace cardan {

namespace {

std::string describe(double t, int link, const std::string& cause, const std::string& hint) {
  char when[64];
  std::snprintf(when, sizeof when, "at t = %.9g s", t);
  std::string s = std::string("numerical trouble ") + when;
  if (link > 0) s += ", link " + std::to_string(link);
  s += ": " + cause;
  if (!hint.empty()) s += "\n  hint: " + hint;
  return s;
}

}  // namespace

NumericalError::NumericalError(double t_, int link_, std::string cause_, std::string hint_)
    : std::runtime_error(describe(t_, link_, cause_, hint_)),
      t(t_), link(link_), cause(std::move(cause_)), hint(std::move(hint_)) {}

}  // namespace cardan
