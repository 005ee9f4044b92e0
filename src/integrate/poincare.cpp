#include "integrate/poincare.hpp"

#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "integrate/time_grid.hpp"

namespace cardan {

double drive_period(const Model& model) { return cardan::drive_period(model.omega); }

std::vector<double> map_strobe_times(const Model& model, const PoincareSpec& p) {
  return strobe_times(drive_period(model), p.phase, 0, p.periods);
}

void MapPoints::add(std::int64_t n, double t, std::span<const double> x) {
  rows.push_back(static_cast<double>(n));
  rows.push_back(t);
  rows.insert(rows.end(), x.begin(), x.end());
}

RunStats poincare_map(const Model& model, const IntegratorSpec& integrator, const PoincareSpec& p,
                      std::vector<double> x0, const PointObserver& observe) {
  const double T = drive_period(model);
  if (p.kind == MapKind::section) {
    const int column = state_column_index(p.section, static_cast<std::size_t>(model.links()));
    if (column < 0) throw std::invalid_argument("poincare.section: no state column \"" + p.section + "\"");
    const int direction = p.direction == Direction::up ? 1 : p.direction == Direction::down ? -1 : 0;
    // Keep crossings after the transient; the run lasts `periods` drive periods.
    return section_crossings(model, integrator, std::move(x0), 0.0, static_cast<double>(p.periods) * T, column, p.value,
                             direction, p.periods * 1000, [&](std::int64_t n, double t, std::span<const double> x) {
                               if (t >= static_cast<double>(p.transient) * T) observe(n, t, x);
                             });
  }
  const std::vector<double> times = map_strobe_times(model, p);
  std::int64_t n = 0;
  return integrate_at(model, integrator, std::move(x0), 0.0, times, [&](double t, std::span<const double> x) {
    if (n >= p.transient) observe(n, t, x);
    ++n;
  });
}

int balanced_workers(int cores, std::size_t jobs) {
  cores = std::max(1, cores);
  const auto n = static_cast<int>(std::min<std::size_t>(jobs, 1u << 20));
  if (n <= cores || n % cores == 0) return cores;
  for (int t = cores + 1; t <= std::min(n, 4 * cores); ++t)
    if (n % t == 0) return t;
  return cores;
}

void run_parallel(std::size_t jobs, int threads, const std::function<void(std::size_t)>& job,
                  const std::function<void(std::size_t, std::size_t)>& done) {
  if (threads <= 0) threads = balanced_workers(static_cast<int>(std::thread::hardware_concurrency()), jobs);
  std::atomic<std::size_t> next{0};
  std::mutex done_mutex;
  std::size_t finished = 0;
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < jobs;) {
      job(k);
      if (done) {
        std::lock_guard lock(done_mutex);
        done(++finished, jobs);
      }
    }
  };
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(jobs)));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

}  // namespace cardan
