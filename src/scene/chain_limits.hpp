// What a scene's numbers allow before anything runs: whether double precision can factor the
// chain's mass matrix at all, and how many steps a run takes at least. The loader refuses scenes
// on both (scene.cpp); the dynamics quote the first when a factorisation fails (src/model).
#pragma once

#include <string>
#include <vector>

#include "scene/spec.hpp"

namespace cardan {

// The dynamics take a pivot of the mass matrix below this fraction of its largest diagonal entry
// for a lost rank (model/mass_solve.hpp).
inline constexpr double mass_pivot_floor = 1e-10;

// Bounds on the mass matrix's diagonal of link k's two joint coordinates that hold in every
// configuration: their mean is at least low, each is at most high (kg m^2).
struct MassBounds {
  double low = 0, high = 0;
};
std::vector<MassBounds> mass_bounds(const ModelSpec& model);

// The extremes of those over the chain: link `large` turns
// about its joint with at least `low` (the mean of its two entries), every entry of link `small`
// is at most `high`. A pivot never exceeds its diagonal entry, so when high < 1e-10 low every
// factorisation fails: the chain's inertias span more than double precision resolves.
struct MassSpan {
  int large = 0, small = 0;      // 0-based links
  double low = 0, high = 0;      // kg m^2
  bool singular() const { return !(high >= mass_pivot_floor * low); }
};
MassSpan mass_span(const ModelSpec& model);

// A joint's spring is stiff when its frequency alone, sqrt(k / (I1 + m e^2)), passes 300 rad/s:
// method "auto" then takes rosenbrock4 (src/integrate resolve_method).
bool stiff_spring(double stiffness, double inertia_about_joint);
// The method "auto" stands for with this model.
Method resolved_method(const ModelSpec& model, Method method);

// The fastest motion a run must follow, rad/s: the drive |omega|, or a joint's swing at rest
// sqrt(K_jj / M_jj) (its spring and gravity against links j..N turning about it as one body: a
// Rayleigh quotient, so never above the chain's fastest small oscillation). Springs an implicit
// method steps over (`skip_stiff`) count only their gravity.
struct TimeScale {
  double omega = 0;              // rad/s; 0: nothing moves
  int link = -1;                 // 0-based link of the joint, -1: the drive
};
TimeScale fastest_motion(const ModelSpec& model, bool skip_stiff);

// A lower bound on the steps the integrator takes over `seconds` landing on `stops` times:
// seconds / dt for a fixed step. An adaptive method of order p keeps its error on a motion of
// amplitude A and frequency w near the tolerance with A (w h)^(p+1) ~ atol + rtol A, so its step
// h resolves the fastest motion with w h <= min(2 pi, 10 tol^(1/(p+1))), tol = rtol + atol / A
// and A the largest initial angle or rate / w (no motion, no bound). The cardan runs of the
// shipped scenes, every method at 1e-2 .. 1e-12, take steps 1.7 times shorter or more. Every
// stop but of a dense-output method ends a step.
struct StepBound {
  double steps = 0;
  bool by_stops = false;         // set by the stops, not by the motion
  std::string why;               // "verner87 at rtol 1e-08, atol 1e-08 on a motion of 0.3 rad takes at
                                 // least 4.11 steps per 5.45 s swing of the joint above link 2"
};
StepBound minimum_steps(const ModelSpec& model, const InitialSpec& initial, const IntegratorSpec& integrator,
                        double seconds, double stops);

// x to 3 significant digits, for the estimates messages quote ("5.45", "2.1e+08").
std::string approx(double x);

}  // namespace cardan
