// find_attractors and settle_starts (basins.hpp).
//
// Settling in lanes: a start is a chain of chunks (Settling, settle.hpp), and each chunk is an
// ensemble member (integrate/ensemble.hpp): from the start's newest strobe point at t = 0, `chunk`
// stops at StrobeMap::strobe_time, on the map's shifted model, exactly what StrobeMap::iterate
// integrates; the ensemble gives every member integrate_at's points and stats for it alone
// whatever the lane width, so each start's points are those of settle(). The workers share one
// queue: a chunk feeds its points to its start's Settling as they come, and when it ends its
// start's next chunk is queued, or the start is done (settled, or the budget spent); a free lane
// takes a queued chunk first, else the next start in start order. An ensemble takes nothing more
// once its source has said there is nothing, so a worker whose ensemble returned waits for a
// queued chunk (of a start in another worker's lanes) or the end, and runs another ensemble. The
// starts that did not settle get their verdicts afterwards (MEGNO runs with tangent vectors, which
// lanes do not hold), on `threads` workers.
//
// A start that fails stops new starts; those before it run on, so the error reported is that of
// the first failing start in start order, as when the starts ran one after another.
#include "basins/basins.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>

#include "integrate/ensemble.hpp"
#include "integrate/integrate.hpp"
#include "integrate/poincare.hpp"
#include "io/format.hpp"
#include "model/lane_dynamics.hpp"
#include "scene/parameters.hpp"

namespace cardan::basins {

std::array<double, 2> fraction_of(std::size_t count, std::size_t total) {
  if (total == 0) return {0, 0};
  const double S = static_cast<double>(count) / static_cast<double>(total);
  return {S, std::sqrt(S * (1 - S) / static_cast<double>(total))};
}

void check_basin_scene(const SceneSpec& scene) {
  if (!scene.scan) throw std::invalid_argument(scene.file.string() + ": the scene has no [scan] table (the plane of starts)");
  for (const ScanAxis* axis : {&scene.scan->x, &scene.scan->y})
    if (!axis->key.starts_with("initial."))
      throw std::invalid_argument(scene.file.string() + ": scan." + (axis == &scene.scan->x ? "x" : "y") + ".key = " +
                                  axis->key +
                                  ": attractors need a plane of starts, both keys initial.phi[i], theta[i], dphi[i] or "
                                  "dtheta[i] (the model must be the same in every cell)");
  if (scene.model.omega == 0.0)
    throw std::invalid_argument(scene.file.string() + ": model.omega is 0: the strobe map needs a drive period 2 pi / |omega|");
}

std::vector<Settled> settle_starts(const SceneSpec& scene, const StrobeMap& map, const StateMetric& metric,
                                   const std::vector<std::array<double, 2>>& starts, const SettleSettings& settings,
                                   const BasinOptions& options, std::size_t progress_offset, std::size_t progress_total) {
  const std::vector<Parameter> axes{Parameter::resolve(scene, scene.scan->x.key), Parameter::resolve(scene, scene.scan->y.key)};
  const Model start_model = Model::compile(scene.model);
  const std::size_t N = starts.size();
  const std::size_t total = progress_total ? progress_total : N;
  std::vector<Settled> out(N);
  std::vector<std::optional<Settling>> state(N);
  std::vector<std::exception_ptr> failures(N);
  // The chunks' model: the map's own (the map outlives the ensembles, so it is not owned).
  const std::shared_ptr<const Model> model(std::shared_ptr<const Model>(), &map.model());

  std::mutex mutex;                  // guards what follows, and the progress calls
  std::condition_variable changed;
  std::deque<std::size_t> ready;     // starts whose next chunk is due
  std::size_t next_start = 0;        // the first start not taken yet
  std::size_t active = 0;            // starts taken whose chunks have not all ended
  std::size_t limit = N;             // the first start that failed so far (N: none)
  std::size_t finished = 0;
  std::vector<std::size_t> unsettled;  // starts whose chunks ended unsettled, waiting for their verdicts
  auto fail = [&](std::size_t k, std::exception_ptr error) {  // under the lock
    failures[k] = std::move(error);
    limit = std::min(limit, k);
  };
  auto report = [&] {  // under the lock
    ++finished;
    if (options.progress) options.progress(progress_offset + finished, total);
  };
  auto can_start = [&] { return next_start < N && limit == N; };

  // When start k's chunk ends: its next chunk queued, or the start settled or waiting for its verdict.
  auto ended = [&](std::size_t k, const RunStats& stats, std::exception_ptr error) {
    Settling& s = *state[k];
    if (!error) s.add_evaluations(stats.rhs_evals);
    std::lock_guard lock(mutex);
    if (error) fail(k, std::move(error));
    // Past the first failed start (itself included), what a start reaches is not reported.
    if (k < limit && s.next_chunk() > 0) {
      ready.push_back(k);
      changed.notify_one();
      return;
    }
    if (k < limit && !s.settled()) {
      unsettled.push_back(k);
    } else {
      if (k < limit) {
        out[k] = s.take();
        report();
      }
      state[k].reset();
    }
    --active;
    changed.notify_all();
  };
  // Start k's next chunk as a member: what StrobeMap::iterate integrates.
  auto chunk = [&](std::size_t k, EnsembleMember& m) {
    Settling& s = *state[k];
    m.model = model;
    m.x0 = s.point();
    m.t0 = 0.0;
    m.count = s.next_chunk();
    m.time = [&map](std::int64_t i) { return map.strobe_time(i); };
    m.observe = [&s](double, std::span<const double> x) { s.visit(x); };
    m.finish = [&ended, k](const RunStats& stats, std::exception_ptr error) { ended(k, stats, std::move(error)); };
  };
  // A due chunk first, else a new start, in start order.
  const MemberSource source = [&](EnsembleMember& m) {
    std::unique_lock lock(mutex);
    for (;;) {
      if (!ready.empty()) {
        const std::size_t k = ready.front();
        ready.pop_front();
        if (k > limit) {
          state[k].reset();
          --active;
          changed.notify_all();
          continue;
        }
        lock.unlock();
        chunk(k, m);
        return true;
      }
      if (!can_start()) return false;
      const std::size_t k = next_start++;
      ++active;
      lock.unlock();
      try {
        ModelSpec spec = scene.model;
        InitialSpec init = scene.initial;
        axes[0].apply(spec, init, starts[k][0]);
        axes[1].apply(spec, init, starts[k][1]);
        state[k].emplace(metric, map.first_point(initial_state(start_model, init)), settings);
        chunk(k, m);
        return true;
      } catch (const std::exception&) {
        lock.lock();
        fail(k, std::current_exception());
        --active;
        changed.notify_all();
      }
    }
  };
  // An ensemble takes no member after its source said there was none, so a worker whose
  // ensemble returned waits for a due chunk (another worker's start) or the end, and runs another.
  auto worker = [&](int width) {
    for (;;) {
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return !ready.empty() || can_start() || active == 0; });
        if (ready.empty() && !can_start()) return;
      }
      integrate_ensemble(map.integrator(), source, width);
    }
  };
  const int lanes = options.lanes > 0 ? options.lanes : ensemble_lanes();
  if (lanes > 1 && !lanes_available(lanes))
    throw std::invalid_argument("attractors: " + std::to_string(lanes) + " lanes do not run on this CPU");
  const int width = runs_in_lanes(resolve_method(map.model(), map.integrator().method)) ? lanes : 1;
  const std::vector<int> widths =
      options.threads > 0 ? std::vector<int>(static_cast<std::size_t>(options.threads), width)
                          : ensemble_workers(static_cast<int>(std::thread::hardware_concurrency()), N, width);
  run_parallel(widths.size(), static_cast<int>(widths.size()), [&](std::size_t w) { worker(widths[w]); });

  // The verdicts of the starts that did not settle, before the first failed start: their MEGNO
  // runs in lanes, each bit for bit judge()'s alone.
  std::sort(unsettled.begin(), unsettled.end());
  while (!unsettled.empty() && unsettled.back() > limit) unsettled.pop_back();
  std::vector<chaos::MegnoJob> jobs;
  for (std::size_t k : unsettled) jobs.push_back(state[k]->verdict_job(map));
  chaos::MegnoEnsembleOptions verdicts;
  verdicts.threads = options.threads;
  verdicts.lanes = lanes;
  verdicts.stop_on_failure = true;  // past the first failed start nothing is reported
  verdicts.progress = [&](std::size_t, std::size_t) {
    std::lock_guard lock(mutex);
    report();
  };
  std::vector<std::exception_ptr> verdict_failures;
  const std::vector<chaos::Megno> megnos = chaos::megno_ensemble(jobs, map.integrator(), verdict_failures, verdicts);
  for (std::size_t i = 0; i < unsettled.size(); ++i) {
    const std::size_t k = unsettled[i];
    if (k > limit) break;
    if (verdict_failures[i]) {
      fail(k, verdict_failures[i]);
      continue;
    }
    state[k]->judge_with(megnos[i]);
    out[k] = state[k]->take();
    state[k].reset();
  }

  for (std::size_t k = 0; k < N; ++k) {
    if (!failures[k]) continue;
    try {
      std::rethrow_exception(failures[k]);
    } catch (const std::exception& e) {
      throw std::runtime_error("attractors: start " + std::to_string(k) + " (" + scene.scan->x.key + " = " +
                               format_number(starts[k][0]) + ", " + scene.scan->y.key + " = " + format_number(starts[k][1]) +
                               "): " + e.what());
    }
  }
  return out;
}

BasinResult find_attractors(const SceneSpec& scene, const BasinSettings& settings, const BasinOptions& options) {
  check_basin_scene(scene);
  check_settings(settings.settle);
  if (!(settings.match_tol > 0)) throw std::invalid_argument("--match-tol: must be > 0");
  if (settings.monte_carlo < 0) throw std::invalid_argument("--monte-carlo: must be >= 0");
  if (settings.uncertainty) {
    check_uncertainty(*settings.uncertainty);
    check_uncertainty_scan(scene);
  }
  const ScanSpec& scan = *scene.scan;
  const StrobeMap map(scene);
  const StateMetric metric(map.model());
  BasinResult out;
  out.nx = scan.x.values.size();
  out.ny = scan.y.values.size();

  std::vector<std::array<double, 2>> cells;
  for (std::size_t iy = 0; iy < out.ny; ++iy)
    for (std::size_t ix = 0; ix < out.nx; ++ix) cells.push_back({scan.x.values[ix], scan.y.values[iy]});
  std::vector<std::array<double, 2>> samples;
  if (settings.monte_carlo > 0) {
    // Uniform in the scan's rectangle, from the top 53 bits of mt19937_64 (the same on every machine).
    std::mt19937_64 bits(settings.seed);
    auto range = [](const std::vector<double>& v) { return std::array<double, 2>{*std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end())}; };
    const auto rx = range(scan.x.values), ry = range(scan.y.values);
    for (std::int64_t i = 0; i < settings.monte_carlo; ++i) {
      const double u = static_cast<double>(bits() >> 11) * 0x1p-53, v = static_cast<double>(bits() >> 11) * 0x1p-53;
      samples.push_back({rx[0] + u * (rx[1] - rx[0]), ry[0] + v * (ry[1] - ry[0])});
    }
  }
  const std::vector<std::array<double, 2>> pairs =
      settings.uncertainty ? uncertainty_starts(scan, *settings.uncertainty, settings.seed) : std::vector<std::array<double, 2>>{};
  const std::size_t total = cells.size() + samples.size() + pairs.size();
  if (options.settled_cells && options.settled_cells->size() != cells.size())
    throw std::invalid_argument("attractors: " + std::to_string(options.settled_cells->size()) +
                                " settled cells given for a plane of " + std::to_string(cells.size()));
  const std::vector<Settled> settled_cells = options.settled_cells
                                                 ? *options.settled_cells
                                                 : settle_starts(scene, map, metric, cells, settings.settle, options, 0, total);
  const std::vector<Settled> settled_samples =
      samples.empty() ? std::vector<Settled>{}
                      : settle_starts(scene, map, metric, samples, settings.settle, options, cells.size(), total);
  const std::vector<Settled> settled_pairs =
      pairs.empty() ? std::vector<Settled>{}
                    : settle_starts(scene, map, metric, pairs, settings.settle, options, cells.size() + samples.size(), total);

  Catalogue catalogue(map, metric, settings.match_tol);
  auto identify = [&](const std::vector<std::array<double, 2>>& starts, const std::vector<Settled>& settled,
                      std::vector<Start>& into, std::size_t first) {
    for (std::size_t k = 0; k < starts.size(); ++k) {
      Start s;
      s.x = starts[k][0];
      s.y = starts[k][1];
      s.periods = settled[k].periods;
      s.label = catalogue.identify(settled[k], first + k);
      out.evaluations += settled[k].evaluations;
      into.push_back(s);
    }
  };
  identify(cells, settled_cells, out.cells, 0);
  identify(samples, settled_samples, out.samples, cells.size());
  std::vector<Start> paired;
  identify(pairs, settled_pairs, paired, cells.size() + samples.size());
  out.attractors = catalogue.attractors();
  if (settings.uncertainty) {
    std::vector<int> labels;
    for (const Start& s : paired) labels.push_back(s.label);
    std::vector<bool> unsettled;
    for (const Attractor& a : out.attractors) unsettled.push_back(a.kind == AttractorKind::unsettled);
    out.uncertainty = measure_uncertainty(*settings.uncertainty, labels, unsettled);
  }
  for (const Attractor& a : out.attractors)
    if (a.orbit) out.evaluations += a.orbit->evaluations;
  out.cell_counts.assign(out.attractors.size(), 0);
  out.sample_counts.assign(out.attractors.size(), 0);
  for (const Start& s : out.cells) ++out.cell_counts[static_cast<std::size_t>(s.label)];
  for (const Start& s : out.samples) ++out.sample_counts[static_cast<std::size_t>(s.label)];
  if (settings.confirm_periods > 0) {
    out.confirmations.resize(out.attractors.size());
    std::vector<std::exception_ptr> failures(out.attractors.size());
    run_parallel(out.attractors.size(), options.threads, [&](std::size_t i) {
      try {
        out.confirmations[i] = confirm(map, metric, out.attractors[i], settings.confirm_periods, settings.match_tol);
      } catch (const std::exception&) {
        failures[i] = std::current_exception();
      }
    });
    for (std::size_t i = 0; i < failures.size(); ++i) {
      if (!failures[i]) continue;
      try {
        std::rethrow_exception(failures[i]);
      } catch (const std::exception& e) {
        throw std::runtime_error("attractors: confirming attractor " + std::to_string(i) + ": " + e.what());
      }
    }
  }
  return out;
}

}  // namespace cardan::basins
