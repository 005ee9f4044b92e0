// settle (settle.hpp): the strobe points go through a ring of the last window + max_period points;
// each new point updates, for every m, the count of consecutive points with d_m < tol, and the
// smallest m whose count reaches cycles * m settles the start. The map is integrated `chunk`
// periods at a time, so a settled start stops at the end of its chunk, and the chunks are the same
// whatever thread runs the start (the bytes of a scan do not depend on the thread count).
#include "basins/settle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "chaos/megno.hpp"

namespace cardan::basins {

namespace {

// The last `capacity` points of the map, oldest first.
class Ring {
 public:
  Ring(std::size_t capacity, int width) : cap_(capacity), w_(static_cast<std::size_t>(width)), data_(capacity * w_) {}
  void push(std::span<const double> x) {
    std::copy(x.begin(), x.end(), data_.begin() + static_cast<std::ptrdiff_t>((head_ % cap_) * w_));
    ++head_;
  }
  std::size_t size() const { return std::min(head_, cap_); }
  // The point `back` places before the newest (0: the newest).
  std::span<const double> back(std::size_t back) const {
    return {data_.data() + ((head_ - 1 - back) % cap_) * w_, w_};
  }

 private:
  std::size_t cap_, w_, head_ = 0;
  std::vector<double> data_;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

void check_settings(const SettleSettings& s) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  need(s.transient >= 0, "--transient " + std::to_string(s.transient) + ": must be >= 0");
  need(s.max_period >= 1 && s.max_period <= 64, "--max-period " + std::to_string(s.max_period) + ": must be 1 .. 64");
  need(s.cycles >= 1, "--cycles " + std::to_string(s.cycles) + ": must be >= 1");
  need(s.tol > 0 && std::isfinite(s.tol), "--tol: must be > 0");
  need(s.window >= 8, "--window " + std::to_string(s.window) + ": must be >= 8 points");
  // The residual of a settled orbit looks back cycles * m points past the newest m.
  need(s.window >= static_cast<std::int64_t>(s.cycles) * s.max_period,
       "--window " + std::to_string(s.window) + ": must be >= cycles * max-period (" +
           std::to_string(s.cycles * s.max_period) + ")");
  need(s.periods > s.transient + static_cast<std::int64_t>(s.cycles + 1) * s.max_period,
       "--periods " + std::to_string(s.periods) + ": must exceed the transient (" + std::to_string(s.transient) +
           ") by more than (cycles + 1) * max-period (" + std::to_string((s.cycles + 1) * s.max_period) + ")");
  need(s.indicator_periods >= 1, "--indicator-periods " + std::to_string(s.indicator_periods) + ": must be >= 1");
  need(s.chunk >= 1, "chunk: must be >= 1");
}

Settled settle(const StrobeMap& map, const StateMetric& metric, const std::vector<double>& x0, const SettleSettings& s) {
  const int M = s.max_period, width = metric.size();
  Ring ring(static_cast<std::size_t>(s.window + M), width);
  std::vector<std::int64_t> run(static_cast<std::size_t>(M + 1), 0);
  // Per m, the medians of d_m over consecutive blocks of `block` points after the transient.
  const std::int64_t block = std::max<std::int64_t>(8, s.window / 4);
  std::vector<std::vector<double>> blocks(static_cast<std::size_t>(M + 1)), current(static_cast<std::size_t>(M + 1));
  Settled out;
  out.width = width;
  std::int64_t n = 0;
  ring.push(x0);
  bool done = false;
  auto visit = [&](std::span<const double> x) {
    if (done) return;
    ++n;
    ring.push(x);
    for (int m = 1; m <= M; ++m) {
      if (n < m) break;
      const double d = metric.distance(ring.back(static_cast<std::size_t>(m)), x);
      auto& r = run[static_cast<std::size_t>(m)];
      r = n > s.transient && d < s.tol ? r + 1 : 0;
      if (n > s.transient) {
        auto& c = current[static_cast<std::size_t>(m)];
        c.push_back(d);
        if (static_cast<std::int64_t>(c.size()) == block) {
          blocks[static_cast<std::size_t>(m)].push_back(median(c));
          c.clear();
        }
      }
    }
    for (int m = 1; m <= M; ++m) {
      const std::int64_t need = static_cast<std::int64_t>(s.cycles) * m;
      if (run[static_cast<std::size_t>(m)] < need) continue;
      out.kind = AttractorKind::periodic;
      out.period = m;
      out.periods = n;
      for (int k = m - 1; k >= 0; --k) {
        const auto p = ring.back(static_cast<std::size_t>(k));
        out.points.insert(out.points.end(), p.begin(), p.end());
      }
      for (std::int64_t k = 0; k < need; ++k)
        out.residual = std::max(out.residual, metric.distance(ring.back(static_cast<std::size_t>(k + m)),
                                                              ring.back(static_cast<std::size_t>(k))));
      done = true;
      return;
    }
  };
  std::vector<double> x = x0;
  while (!done && n < s.periods) out.evaluations += map.iterate(x, std::min(s.chunk, s.periods - n), visit);
  if (done) return out;

  // Not settled: the window's points, oldest first, and its verdict.
  out.periods = n;
  const std::size_t W = std::min<std::size_t>(static_cast<std::size_t>(s.window), ring.size());
  for (std::size_t k = W; k-- > 0;) {
    const auto p = ring.back(k);
    out.points.insert(out.points.end(), p.begin(), p.end());
  }
  // Still converging: some d_m's median over the last block below half its median over the first
  // block after the transient.
  bool shrinking = false;
  for (int m = 1; m <= M && !shrinking; ++m) {
    const auto& b = blocks[static_cast<std::size_t>(m)];
    if (b.size() >= 2) shrinking = b.back() < 0.5 * b.front();
  }
  const chaos::Megno g = chaos::megno(map.model(), map.integrator(), x, s.indicator_periods, 0);
  out.megno = g.mean;
  out.exponent = g.largest;
  out.evaluations += g.evaluations;
  out.kind = g.mean > s.megno_threshold ? AttractorKind::chaotic
             : shrinking                ? AttractorKind::unsettled
                                        : AttractorKind::quasi_periodic;
  return out;
}

}  // namespace cardan::basins
