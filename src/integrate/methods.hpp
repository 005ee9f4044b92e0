// The integrators, one table: what each is (its kind and order), indexed by the scene's Method.
// Their names are scene/spec.hpp's method_names (what the loader accepts); integrate.cpp's
// run_method is the one dispatch over the same enum.
#pragma once

#include <array>
#include <string_view>

#include "scene/spec.hpp"

namespace cardan {

enum class MethodKind {
  automatic,     // "auto": resolved per model (resolve_method)
  fixed_step,    // a grid t0 + k dt
  adaptive,      // embedded error estimate, steps cut to land on the stop times
  dense_output,  // adaptive, samples and section crossings from its continuous extension
  implicit,      // adaptive, for stiff joints
};

struct MethodInfo {
  Method method;
  MethodKind kind;
  std::string_view what;   // one line for help texts and reports
};

inline constexpr std::array<MethodInfo, 12> method_table{{
    {Method::automatic, MethodKind::automatic, "verner87, or rosenbrock4 when a joint is stiff"},
    {Method::rk4, MethodKind::fixed_step, "classic Runge-Kutta, order 4 (odeint)"},
    {Method::adams_bashforth_moulton, MethodKind::fixed_step, "5-step Adams-Bashforth-Moulton (odeint)"},
    {Method::dopri5, MethodKind::dense_output, "Dormand-Prince 5(4) with dense output (odeint)"},
    {Method::cash_karp54, MethodKind::adaptive, "Cash-Karp 5(4) (odeint)"},
    {Method::fehlberg78, MethodKind::adaptive, "Runge-Kutta-Fehlberg 7(8) (odeint)"},
    {Method::bulirsch_stoer, MethodKind::adaptive, "Bulirsch-Stoer extrapolation (odeint)"},
    {Method::rosenbrock4, MethodKind::implicit, "Rosenbrock 4(3), L-stable (odeint)"},
    {Method::verner65, MethodKind::adaptive, "Verner's most efficient 6(5)"},
    {Method::verner87, MethodKind::adaptive, "Verner's most efficient 8(7)"},
    {Method::verner98, MethodKind::adaptive, "Verner's most efficient 9(8)"},
    {Method::dop853, MethodKind::adaptive, "Hairer's DOP853, 8(5,3)"},
}};
static_assert(method_table.size() == method_names.size(), "one row per method name");

// The row of a method (the table is in enum order; checked once by the tests).
inline const MethodInfo& method_info(Method m) { return method_table[static_cast<std::size_t>(m)]; }

}  // namespace cardan
