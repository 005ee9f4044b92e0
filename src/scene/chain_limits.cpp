// Bounds from a chain's numbers alone, for the loader's up-front refusals.
//
// The mass matrix. For joint k's two axes a, b (perpendicular, through the joint point P_k) and
// r_l = C_l - P_k, the diagonal entries of links l >= k turning about the joint are
//   M_aa = sum_l m_l |a x r_l|^2 + a . I_l a,   M_aa + M_bb = sum_l m_l (|r_l|^2 + (c . r_l)^2) + a . I_l a + b . I_l b
// with c = a x b. Every configuration has |r_k| = e_k and, for l > k,
// L_k - (L_k+1 + .. + L_l-1 + e_l) <= |r_l| <= L_k + .. + L_l-1 + e_l, and a . I a + b . I b is at
// least the sum of the two smallest principal moments. So (M_aa + M_bb) / 2 >= low_k and
// M_aa <= high_k with
//   low_k  = (m_k e_k^2 + I_k,min + I_k,mid + sum_l>k m_l max(0, L_k - d'_lk)^2) / 2
//   high_k = sum_l>=k m_l d_lk^2 + I_l,max,   d_lk = L_k + .. + L_l-1 + e_l.
//
// The steps. A method of order p makes an error of about A (w h)^(p+1) C per step on a motion
// A sin(w t); its control holds that near atol + rtol A. C is below 1 for every method here:
// 10 tol^(1/(p+1)) with tol = rtol + atol / A is an upper bound on w h that the calibration of
// chain_limits.hpp found 1.7 times generous at least; one step per period caps it.
#include "scene/chain_limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "io/format.hpp"

namespace cardan {

namespace {

// The order of each method's solution, by Method (bulirsch_stoer: its highest extrapolation).
constexpr std::array<int, 12> method_order{0, 4, 5, 5, 5, 8, 16, 4, 6, 8, 9, 8};
static_assert(method_order.size() == method_names.size(), "one order per method");

double inertia_about_joint(const LinkSpec& l) { return l.inertia[0] + l.mass * l.com * l.com; }

std::string link_text(int link) { return "link " + std::to_string(link + 1); }

}  // namespace

std::vector<MassBounds> mass_bounds(const ModelSpec& model) {
  const std::size_t n = model.links.size();
  std::vector<MassBounds> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const LinkSpec& own = model.links[k];
    std::array<double, 3> I = own.inertia;
    std::sort(I.begin(), I.end());
    double low = own.mass * own.com * own.com + I[0] + I[1], high = 0, between = 0;
    for (std::size_t l = k; l < n; ++l) {
      const LinkSpec& b = model.links[l];
      const double d = between + b.com;
      high += b.mass * d * d + std::max({b.inertia[0], b.inertia[1], b.inertia[2]});
      if (l > k) {
        const double near = std::max(0.0, own.length - (between - own.length) - b.com);
        low += b.mass * near * near;
      }
      between += b.length;
    }
    out[k] = {low / 2, high};
  }
  return out;
}

MassSpan mass_span(const ModelSpec& model) {
  const std::vector<MassBounds> bounds = mass_bounds(model);
  MassSpan s;
  for (std::size_t k = 0; k < bounds.size(); ++k) {
    if (k == 0 || bounds[k].low > s.low) s.low = bounds[k].low, s.large = static_cast<int>(k);
    if (k == 0 || bounds[k].high < s.high) s.high = bounds[k].high, s.small = static_cast<int>(k);
  }
  return s;
}

bool stiff_spring(double stiffness, double inertia) { return inertia > 0 && std::sqrt(stiffness / inertia) > 300.0; }

Method resolved_method(const ModelSpec& model, Method method) {
  if (method != Method::automatic) return method;
  for (const LinkSpec& l : model.links)
    if (stiff_spring(l.stiffness, inertia_about_joint(l))) return Method::rosenbrock4;
  return Method::verner87;
}

TimeScale fastest_motion(const ModelSpec& model, bool skip_stiff) {
  TimeScale s;
  s.omega = std::abs(model.omega);
  const std::size_t n = model.links.size();
  for (std::size_t j = 0; j < n; ++j) {
    const LinkSpec& own = model.links[j];
    // e_j moves links j..N as one body about joint j: M_jj with the larger transverse moment
    // (so no more than the true entry at rest), K_jj = k_j + g sum m_l d_lj.
    double M = 0, K = 0, between = 0;
    for (std::size_t l = j; l < n; ++l) {
      const LinkSpec& b = model.links[l];
      const double d = between + b.com;
      M += std::max(b.inertia[0], b.inertia[1]) + b.mass * d * d;
      K += model.gravity * b.mass * d;
      between += b.length;
    }
    if (!(skip_stiff && stiff_spring(own.stiffness, inertia_about_joint(own)))) K += own.stiffness;
    if (M > 0 && K > 0 && std::sqrt(K / M) > s.omega) s.omega = std::sqrt(K / M), s.link = static_cast<int>(j);
  }
  return s;
}

StepBound minimum_steps(const ModelSpec& model, const InitialSpec& initial, const IntegratorSpec& integrator,
                        double seconds, double stops) {
  StepBound b;
  const Method method = resolved_method(model, integrator.method);
  const std::string name(name_of(method, method_names));
  if (method == Method::rk4 || method == Method::adams_bashforth_moulton) {
    b.steps = seconds / integrator.dt;
    b.why = name + " steps by integrator.dt = " + format_number(integrator.dt) + " s";
    return b;
  }
  const TimeScale fast = fastest_motion(model, method == Method::rosenbrock4);
  double amplitude = 0;
  for (const auto* angles : {&initial.phi, &initial.theta})
    for (double q : *angles) amplitude = std::max(amplitude, std::abs(q));
  for (const auto* rates : {&initial.dphi, &initial.dtheta})
    for (double v : *rates) amplitude = std::max(amplitude, fast.omega > 0 ? std::abs(v) / fast.omega : 0.0);
  if (fast.omega > 0 && amplitude > 0) {
    const double tol = integrator.rtol + integrator.atol / amplitude;
    const int p = method_order[static_cast<std::size_t>(method)];
    const double wh = std::min(2 * std::numbers::pi, 10 * std::pow(tol, 1.0 / (p + 1)));
    const double per_period = 2 * std::numbers::pi / wh;
    b.steps = seconds * fast.omega / wh;
    b.why = name + " at rtol " + format_number(integrator.rtol) + ", atol " + format_number(integrator.atol) +
            " on a motion of " + approx(amplitude) + " rad takes at least " + approx(per_period) + " step" +
            (per_period < 1.5 ? "" : "s") + " per " + approx(2 * std::numbers::pi / fast.omega) + " s " +
            (fast.link < 0 ? "period of the drive (model.omega)" : "swing of the joint above " + link_text(fast.link));
  }
  // Every stop ends a step, but for dense output, which samples between steps.
  if (method != Method::dopri5 && stops > b.steps) {
    b.steps = stops;
    b.by_stops = true;
    b.why = name + " ends a step on each of the " + approx(stops) + " times the run stops at";
  }
  return b;
}

std::string approx(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3g", x);
  return s;
}

}  // namespace cardan
