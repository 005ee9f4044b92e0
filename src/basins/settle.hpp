// Following one start on the stroboscopic map P until it settles (docs/basins.md, "Criterion").
//
// The strobe points x_0 = x(t_0), x_1 = P(x_0), ... are followed for at most `periods` periods.
// After `transient` periods, each new point x_n is compared with the m points before it,
//
//   d_m(n) = |x_n - x_{n-m}|   (StateMetric: angles mod 2 pi where periodic, rates / |omega|),
//
// for m = 1 .. max_period. The start has settled on a period-m orbit at the first n where, for
// the smallest such m, d_m < tol held at `cycles` * m consecutive points (`cycles` whole turns
// of the orbit: a chaotic orbit's close returns do not last that long). Its orbit is then
// x_{n-m+1} .. x_n, the last point representative.
//
// A start that has not settled by `periods` is judged on its last `window` points and on the chaos
// indicator of the orbit from its last point:
//   chaotic         MEGNO <Y> over `indicator_periods` periods above `megno_threshold`;
//   unsettled       else, when some d_m (m <= max_period) is still shrinking: with its medians taken
//                   over consecutive blocks of window / 4 points after the transient, the last
//                   block's below half the first block's (an orbit converging more slowly than the
//                   budget allows, or coming out of a long transient);
//   quasi_periodic  else: a regular orbit that returns to no point within max_period periods.
// The largest finite-time Lyapunov exponent of the same MEGNO run (1/s) comes with it.
#pragma once

#include "chaos/megno.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "basins/state_metric.hpp"
#include "basins/strobe_map.hpp"

namespace cardan::basins {

enum class AttractorKind { fixed_point, periodic, quasi_periodic, chaotic, unsettled };
inline constexpr std::array<std::string_view, 5> attractor_kind_names{"fixed_point", "periodic", "quasi_periodic",
                                                                      "chaotic", "unsettled"};

struct SettleSettings {
  std::int64_t transient = 100;          // periods before any comparison
  std::int64_t periods = 3000;           // the budget: periods followed at most
  int max_period = 8;                    // m_max
  int cycles = 3;                        // turns of the orbit the recurrence must hold for
  double tol = 1e-6;                     // of d_m (rad, and rad per radian of drive for rates)
  std::int64_t window = 200;             // last points kept as a non-settled orbit's sample; window / 4 per shrink-test block
  std::int64_t indicator_periods = 200;  // MEGNO's periods for an orbit that did not settle
  double megno_threshold = 4;            // <Y> above it: chaotic (docs/chaos.md)
  std::int64_t chunk = 50;               // periods per integration (a settled start stops at a chunk's end)
};

// Throws std::invalid_argument naming the setting that is out of range.
void check_settings(const SettleSettings& s);

// Where one start went.
struct Settled {
  AttractorKind kind = AttractorKind::unsettled;  // periodic (fixed points are told apart later), or the window's verdict
  int period = 0;                        // m when periodic
  int width = 0;                         // state size
  std::vector<double> points;            // periodic: the orbit's m points (x_{n-m+1} .. x_n); else the window's
  double residual = 0;                   // periodic: the largest d_m over the last cycles
  std::int64_t periods = 0;              // periods integrated
  double megno = 0;                      // not periodic: <Y>
  double exponent = 0;                   // not periodic: finite-time lambda_1, 1/s
  std::int64_t evaluations = 0;          // right-hand side (with tangents)
  std::span<const double> point(std::size_t i) const {
    return {points.data() + i * static_cast<std::size_t>(width), static_cast<std::size_t>(width)};
  }
  std::size_t count() const { return width ? points.size() / static_cast<std::size_t>(width) : 0; }
  // The representative point: the last one.
  std::span<const double> last() const { return point(count() - 1); }
};

// One start's test, fed its strobe points one chunk at a time: the map iterated next_chunk()
// times from point(), each new point given to visit(), until next_chunk() is 0 (settled, or the
// budget spent); then judge() (the indicator, when it did not settle) and take(). settle() drives
// it with StrobeMap::iterate; settle_starts (basins.hpp) with chunks in vector lanes, the same
// points bit for bit, so the result is the same.
class Settling {
 public:
  Settling(const StateMetric& metric, const std::vector<double>& x0, const SettleSettings& s);

  // Periods of the next chunk, or 0 when there is none.
  std::int64_t next_chunk() const;
  // Where the next chunk starts: the newest point.
  std::vector<double> point() const;
  // The next strobe point of the chunk (ignored once the start has settled).
  void visit(std::span<const double> x);
  // The right-hand-side evaluations of a chunk.
  void add_evaluations(std::int64_t n) { out_.evaluations += n; }
  // After the last chunk: whether it settled on a periodic orbit.
  bool settled() const { return settled_; }
  // After the last chunk, when it did not settle: MEGNO from its last point and the verdict.
  // Throws NumericalError.
  void judge(const StrobeMap& map);
  // The same in two halves, for MEGNO runs in lanes (chaos::megno_ensemble): the run judge makes,
  // and the verdict from its result.
  chaos::MegnoJob verdict_job(const StrobeMap& map) const;
  void judge_with(const chaos::Megno& g);
  // The result (after judge when it did not settle).
  Settled take() { return std::move(out_); }

 private:
  // The last `capacity` points of the map, oldest first.
  class Ring {
   public:
    Ring(std::size_t capacity, int width) : cap_(capacity), w_(static_cast<std::size_t>(width)), data_(capacity * w_) {}
    void push(std::span<const double> x);
    std::size_t size() const { return std::min(head_, cap_); }
    // The point `back` places before the newest (0: the newest).
    std::span<const double> back(std::size_t back) const {
      return {data_.data() + ((head_ - 1 - back) % cap_) * w_, w_};
    }

   private:
    std::size_t cap_, w_, head_ = 0;
    std::vector<double> data_;
  };

  void close();  // the budget is spent: the window and the shrink test, the ring released

  const StateMetric* metric_;
  SettleSettings s_;
  Ring ring_;
  std::vector<std::int64_t> run_;                     // per m: consecutive points with d_m < tol
  std::int64_t block_;                                // points per block of the shrink test
  std::vector<std::vector<double>> blocks_, current_; // per m: block medians of d_m, the block filling
  std::int64_t n_ = 0;
  bool settled_ = false, shrinking_ = false, closed_ = false;
  Settled out_;
};

// Follows x0 (at t_0) under the map. Throws NumericalError on numerical trouble.
Settled settle(const StrobeMap& map, const StateMetric& metric, const std::vector<double>& x0, const SettleSettings& s);

}  // namespace cardan::basins
