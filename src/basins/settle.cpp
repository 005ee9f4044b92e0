// Settling (settle.hpp): the strobe points go through a ring of the last window + max_period
// points; each new point updates, for every m, the count of consecutive points with d_m < tol, and
// the smallest m whose count reaches cycles * m settles the start. The map is integrated `chunk`
// periods at a time, so a settled start stops at the end of its chunk, and the chunks are the same
// whatever thread or lane runs the start (the bytes of a scan do not depend on either).
#include "basins/settle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "chaos/megno.hpp"

namespace cardan::basins {

namespace {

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

void Settling::Ring::push(std::span<const double> x) {
  std::copy(x.begin(), x.end(), data_.begin() + static_cast<std::ptrdiff_t>((head_ % cap_) * w_));
  ++head_;
}

Settling::Settling(const StateMetric& metric, const std::vector<double>& x0, const SettleSettings& s)
    : metric_(&metric),
      s_(s),
      ring_(static_cast<std::size_t>(s.window + s.max_period), metric.size()),
      run_(static_cast<std::size_t>(s.max_period + 1), 0),
      // Per m, the medians of d_m over consecutive blocks of `block` points after the transient.
      block_(std::max<std::int64_t>(8, s.window / 4)),
      blocks_(static_cast<std::size_t>(s.max_period + 1)),
      current_(static_cast<std::size_t>(s.max_period + 1)) {
  out_.width = metric.size();
  ring_.push(x0);
}

std::int64_t Settling::next_chunk() const {
  return settled_ || closed_ ? 0 : std::min(s_.chunk, s_.periods - n_);
}

std::vector<double> Settling::point() const {
  const auto x = ring_.back(0);
  return {x.begin(), x.end()};
}

void Settling::visit(std::span<const double> x) {
  if (settled_ || closed_) return;
  const int M = s_.max_period;
  ++n_;
  ring_.push(x);
  for (int m = 1; m <= M; ++m) {
    if (n_ < m) break;
    const double d = metric_->distance(ring_.back(static_cast<std::size_t>(m)), x);
    auto& r = run_[static_cast<std::size_t>(m)];
    r = n_ > s_.transient && d < s_.tol ? r + 1 : 0;
    if (n_ > s_.transient) {
      auto& c = current_[static_cast<std::size_t>(m)];
      c.push_back(d);
      if (static_cast<std::int64_t>(c.size()) == block_) {
        blocks_[static_cast<std::size_t>(m)].push_back(median(c));
        c.clear();
      }
    }
  }
  for (int m = 1; m <= M; ++m) {
    const std::int64_t need = static_cast<std::int64_t>(s_.cycles) * m;
    if (run_[static_cast<std::size_t>(m)] < need) continue;
    out_.kind = AttractorKind::periodic;
    out_.period = m;
    out_.periods = n_;
    for (int k = m - 1; k >= 0; --k) {
      const auto p = ring_.back(static_cast<std::size_t>(k));
      out_.points.insert(out_.points.end(), p.begin(), p.end());
    }
    for (std::int64_t k = 0; k < need; ++k)
      out_.residual = std::max(out_.residual, metric_->distance(ring_.back(static_cast<std::size_t>(k + m)),
                                                                ring_.back(static_cast<std::size_t>(k))));
    settled_ = true;
    return;
  }
  if (n_ == s_.periods) close();
}

void Settling::close() {
  // Not settled: the window's points, oldest first.
  out_.periods = n_;
  const std::size_t W = std::min<std::size_t>(static_cast<std::size_t>(s_.window), ring_.size());
  for (std::size_t k = W; k-- > 0;) {
    const auto p = ring_.back(k);
    out_.points.insert(out_.points.end(), p.begin(), p.end());
  }
  // Still converging: some d_m's median over the last block below half its median over the first
  // block after the transient.
  for (std::size_t m = 1; m < blocks_.size() && !shrinking_; ++m) {
    const auto& b = blocks_[m];
    if (b.size() >= 2) shrinking_ = b.back() < 0.5 * b.front();
  }
  closed_ = true;
  // A start waiting for its verdict keeps only the window.
  ring_ = Ring(1, out_.width);
  run_ = {};
  blocks_ = {};
  current_ = {};
}

void Settling::judge(const StrobeMap& map) {
  if (settled_) return;
  const chaos::MegnoJob job = verdict_job(map);
  judge_with(chaos::megno(*job.model, map.integrator(), job.x0, job.periods, job.transient));
}

chaos::MegnoJob Settling::verdict_job(const StrobeMap& map) const {
  if (!closed_) throw std::logic_error("Settling::judge: the start still has chunks to run");
  const auto last = out_.last();
  // The map's own model (the map outlives the run, so it is not owned).
  return {std::shared_ptr<const Model>(std::shared_ptr<const Model>(), &map.model()),
          std::vector<double>(last.begin(), last.end()), s_.indicator_periods, 0};
}

void Settling::judge_with(const chaos::Megno& g) {
  out_.megno = g.mean;
  out_.exponent = g.largest;
  out_.evaluations += g.evaluations;
  out_.kind = g.mean > s_.megno_threshold ? AttractorKind::chaotic
              : shrinking_                ? AttractorKind::unsettled
                                          : AttractorKind::quasi_periodic;
}

Settled settle(const StrobeMap& map, const StateMetric& metric, const std::vector<double>& x0, const SettleSettings& s) {
  Settling start(metric, x0, s);
  for (std::int64_t count; (count = start.next_chunk()) > 0;) {
    std::vector<double> x = start.point();
    start.add_evaluations(map.iterate(x, count, [&](std::span<const double> p) { start.visit(p); }));
  }
  start.judge(map);
  return start.take();
}

}  // namespace cardan::basins
