// The indicator of one scene point (indicator.hpp). Both indicators come from one run of
// chaos::megno: one tangent vector along the orbit, renormalised every drive period, MEGNO's
// quadratures integrated with it. The largest Lyapunov exponent is that vector's mean log growth
// rate (Benettin's method with K = 1), so `lyapunov` costs what `megno` does.
//
// Thresholds (docs/chaos.md, "Thresholds"), for the scan's default of 200 drive periods:
//   megno     <Y> > 4. A quasi-periodic orbit's <Y> tends to 2 from below (1.79 after 200 periods
//             of the paper's single link from (0.3, 0.2), 1.97 after 800), a periodic or damped one's
//             to 0 or below; a chaotic one's grows like lambda t / 2 (12 to 28 after 200 periods on
//             the paper's double link, k = 33 .. 37.5). 4 leaves regular orbits a margin of 2 for a
//             slow approach without calling weakly chaotic ones (lambda > 8 / t, 0.0032 1/s) regular.
//   lyapunov  lambda_1 > 0.005 1/s. A regular orbit's finite-time exponent falls like ln(t) / t,
//             0.0031 1/s at t = 2513 s (200 periods of T = 4 pi s; 0.0013 and 0.0005 measured on
//             the paper's links), while the double link's chaotic orbits have 0.010 to 0.024 1/s there.
#include "chaos/indicator.hpp"

#include <stdexcept>
#include <string>

#include "chaos/megno.hpp"
#include "integrate/integrate.hpp"
#include "model/model.hpp"

namespace cardan::chaos {

double default_threshold(Indicator indicator) {
  switch (indicator) {
    case Indicator::megno: return 4.0;
    case Indicator::lyapunov: return 0.005;
  }
  throw std::logic_error("default_threshold: unknown indicator");
}

IndicatorValue evaluate_indicator(const SceneSpec& scene, Indicator indicator, std::int64_t periods,
                                  std::int64_t transient, double threshold) {
  const Model model = Model::compile(scene.model);
  return indicator_value(megno(model, scene.integrator, initial_state(model, scene.initial), periods, transient), indicator,
                         threshold);
}

IndicatorValue indicator_value(const Megno& m, Indicator indicator, double threshold) {
  IndicatorValue out;
  out.value = indicator == Indicator::megno ? m.mean : m.largest;
  out.chaotic = out.value > threshold;
  out.time = m.time;
  out.evaluations = m.evaluations;
  return out;
}

}  // namespace cardan::chaos
