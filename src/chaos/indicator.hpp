// The chaos indicator of one scene point, as a scan cell (and a sheet panel's label) asks for it:
// the scene's dynamics from its initial state, `periods` drive periods after `transient` ones,
// reduced to one number and a verdict. The methods are in chaos/lyapunov.hpp and chaos/megno.hpp;
// docs/chaos.md gives the definitions, the thresholds and how they were checked.
#pragma once

#include <cstdint>

#include "scene/spec.hpp"

namespace cardan::chaos {

struct IndicatorValue {
  double value = 0;                 // <Y> for MEGNO (-> 2 regular, grows ~ lambda t / 2 chaotic); 1/s for lyapunov
  bool chaotic = false;             // value above the threshold
  double time = 0;                  // seconds of motion the value averages over
  std::int64_t evaluations = 0;     // of the right-hand side (with its tangents)
};

// The scene's default verdict threshold for an indicator (the scan's `threshold` key overrides it).
double default_threshold(Indicator indicator);

// A MEGNO run's indicator and verdict.
struct Megno;
IndicatorValue indicator_value(const Megno& m, Indicator indicator, double threshold);

// Integrates `scene` (already carrying the cell's values) and returns its indicator. Throws
// runs-style errors (time, link, cause) on numerical trouble, like a simulation would.
IndicatorValue evaluate_indicator(const SceneSpec& scene, Indicator indicator, std::int64_t periods,
                                  std::int64_t transient, double threshold);

}  // namespace cardan::chaos
