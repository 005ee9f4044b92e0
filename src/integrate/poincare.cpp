#include "integrate/poincare.hpp"

#include <atomic>
#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "scene/scene.hpp"

namespace cardan {

double drive_period(const Model& model) {
  if (model.omega == 0.0) throw std::invalid_argument("poincare: a stroboscopic map needs model.omega != 0");
  return 2 * std::numbers::pi / std::abs(model.omega);
}

RunStats poincare_map(const Model& model, const IntegratorSpec& integrator, const PoincareSpec& p,
                      std::vector<double> x0, const PointObserver& observe) {
  const double T = drive_period(model);
  if (p.kind == "section") {
    const auto names = model.state_names();
    int column = -1;
    for (std::size_t i = 0; i < names.size(); ++i) if (names[i] == p.section) column = static_cast<int>(i);
    if (column < 0) throw std::invalid_argument("poincare.section: no state column \"" + p.section + "\"");
    const int direction = p.direction == "up" ? 1 : p.direction == "down" ? -1 : 0;
    // Keep crossings after the transient; the run lasts `periods` drive periods.
    return section_crossings(model, integrator, std::move(x0), 0.0, static_cast<double>(p.periods) * T, column, p.value,
                             direction, p.periods * 1000, [&](std::int64_t n, double t, std::span<const double> x) {
                               if (t >= static_cast<double>(p.transient) * T) observe(n, t, x);
                             });
  }
  const std::function<double(std::int64_t)> time = [&](std::int64_t n) { return (p.phase + static_cast<double>(n)) * T; };
  std::int64_t n = 0;
  return integrate_at(model, integrator, std::move(x0), 0.0, p.periods, time, [&](double t, std::span<const double> x) {
    if (n >= p.transient) observe(n, t, x);
    ++n;
  });
}

MapPoints poincare_points(const SceneSpec& scene) {
  if (!scene.poincare) throw std::invalid_argument(scene.file.string() + ": the scene has no [poincare] table");
  const Model model = Model::compile(scene.model);
  MapPoints out;
  out.width = 2 + model.state_size();
  const auto& p = *scene.poincare;
  if (p.kind == "strobe") out.rows.reserve(static_cast<std::size_t>((p.periods - p.transient) * out.width));
  out.stats = poincare_map(model, scene.integrator, p, initial_state(model, scene.initial),
               [&](std::int64_t n, double t, std::span<const double> x) {
                 out.rows.push_back(static_cast<double>(n));
                 out.rows.push_back(t);
                 out.rows.insert(out.rows.end(), x.begin(), x.end());
               });
  return out;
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

std::vector<SweepResult> run_sweep(const SceneSpec& scene, int threads, Shard shard,
                                   const std::function<void(std::size_t, std::size_t)>& progress) {
  if (!scene.sweep) throw std::invalid_argument(scene.file.string() + ": the scene has no [sweep] table");
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw std::invalid_argument("--shard: expected i/n with 1 <= i <= n");
  }
  std::vector<SweepResult> results;
  for (std::size_t i = static_cast<std::size_t>(shard.index - 1); i < scene.sweep->values.size();
       i += static_cast<std::size_t>(shard.count)) {
    SweepResult r;
    r.index = i;
    r.value = scene.sweep->values[i];
    results.push_back(std::move(r));
  }
  // Scenes are made on this thread: the loader is not meant to run concurrently.
  std::vector<SceneSpec> scenes;
  for (const auto& r : results) scenes.push_back(sweep_point(scene, r.index));
  run_parallel(
      results.size(), threads,
      [&](std::size_t k) {
        try {
          results[k].points = poincare_points(scenes[k]);
        } catch (const std::exception& e) {
          results[k].error = e.what();
        }
      },
      progress);
  return results;
}

}  // namespace cardan
