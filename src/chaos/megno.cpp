// MEGNO (megno.hpp) on the tangent flow of tangent_flow.hpp with one vector. Y needs the log
// growth rate of v at every instant, not only at the period ends where v is renormalised, so its
// quadratures (w = ln|v|, u = int w, p = int u / tau: tangent_flow.hpp) are integrated with the
// orbit, in the same state and under the same error control, and
// <Y>(t) = 2 (u - p) / tau. The renormalisations' ln|v| sum gives the largest exponent on the way.
#include "chaos/megno.hpp"

#include <stdexcept>
#include <string>

namespace cardan::chaos {

Megno megno(const Model& model, const IntegratorSpec& integrator, const std::vector<double>& x0, std::int64_t periods,
            std::int64_t transient, const Progress& progress) {
  if (periods < 1) throw std::invalid_argument("MEGNO: periods must be >= 1 (got " + std::to_string(periods) + ")");
  if (transient < 0) throw std::invalid_argument("MEGNO: transient must be >= 0 (got " + std::to_string(transient) + ")");
  detail::TangentFlow flow(model, integrator, x0, 1);
  const std::int64_t total = transient + periods;
  Megno out;
  double log_growth = 0;
  for (std::int64_t n = 0; n < total; ++n) {
    if (n == transient) flow.start_megno();
    flow.advance();
    const double log_r = flow.renormalise()[0];
    if (n >= transient) {
      log_growth += log_r;
      out.running.push_back(flow.megno());
    }
    if (progress) progress(n + 1, total);
  }
  out.mean = flow.megno();
  out.time = static_cast<double>(periods) * flow.period();
  out.largest = log_growth / out.time;
  out.periods = periods;
  out.evaluations = flow.evaluations();
  return out;
}

}  // namespace cardan::chaos
