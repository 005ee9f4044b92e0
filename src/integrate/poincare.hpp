// Poincare maps of a run, and the worker pool that runs many of them.
//
// Strobe: the state at t_n = (phase + n) T, T = 2 pi / |omega|, exactly (the stepping loop lands
// on those times), for n = transient .. periods - 1.
// Section: the states where column c crosses `value` in the given direction, located on the
// dense-output interpolant of dopri5 by Illinois-regula-falsi to 1e-12 s.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "integrate/integrate.hpp"
#include "scene/spec.hpp"

namespace cardan {

using PointObserver = std::function<void(std::int64_t n, double t, std::span<const double> x)>;

// The drive period 2 pi / |omega| of the model; throws if omega = 0.
double drive_period(const Model& model);

// The strobe times of a map: n = 0 .. periods - 1 (the transient is integrated, then dropped).
std::vector<double> map_strobe_times(const Model& model, const PoincareSpec& poincare);

// Runs the scene's Poincare map from (0, x0) and hands each kept point to `observe`.
RunStats poincare_map(const Model& model, const IntegratorSpec& integrator, const PoincareSpec& poincare,
                      std::vector<double> x0, const PointObserver& observe);

// Section crossings in [t0, t_end], at most max_points of them.
RunStats section_crossings(const Model& model, const IntegratorSpec& integrator, std::vector<double> x0, double t0,
                           double t_end, int column, double value, int direction, std::int64_t max_points,
                           const PointObserver& observe);

// The Poincare points of one run: rows of (n, t, x...), flattened.
struct MapPoints {
  int width = 0;                   // 2 + state size
  std::vector<double> rows;
  RunStats stats;
  std::int64_t count() const { return width ? static_cast<std::int64_t>(rows.size()) / width : 0; }
  std::span<const double> row(std::int64_t i) const { return {rows.data() + i * width, static_cast<std::size_t>(width)}; }
  void add(std::int64_t n, double t, std::span<const double> x);
};

// Workers for `jobs` runs of about equal length on `cores` cores. With jobs % cores != 0 the last
// round would leave cores idle (9 values on 2 cores: 5 rounds for 4.5 rounds of work), so take
// the smallest count t in (cores, 4 cores] that divides jobs, and let the system share the cores
// (9 on 2 cores: 3 workers); `cores` when there is none.
int balanced_workers(int cores, std::size_t jobs);

// Runs job(0) .. job(jobs - 1) on `threads` threads (0: balanced_workers over all cores), each
// job once, on this thread and up to threads - 1 others; `done(finished, jobs)` after each job
// (serialised). Jobs must not throw.
void run_parallel(std::size_t jobs, int threads, const std::function<void(std::size_t)>& job,
                  const std::function<void(std::size_t, std::size_t)>& done = {});

}  // namespace cardan
