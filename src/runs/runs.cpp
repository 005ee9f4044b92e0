#include "runs/runs.hpp"

#include <atomic>
#include <exception>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "integrate/ensemble.hpp"
#include "integrate/time_grid.hpp"
#include "io/format.hpp"
#include "model/lane_dynamics.hpp"

namespace cardan::runs {

std::size_t RunPlan::want_grid(PointNeeds& point, Grid grid) {
  for (std::size_t i = 0; i < point.grids.size(); ++i)
    if (point.grids[i] == grid) return i;
  point.grids.push_back(std::move(grid));
  return point.grids.size() - 1;
}

std::vector<std::size_t> Record::rows(const Grid& grid) const { return locate_times(stops, grid); }

std::vector<std::size_t> Record::reached_rows(const Grid& grid) const {
  std::size_t n = 0;
  while (n < grid.size() && !stops.empty() && (grid[n] <= stops.back() || same_time(grid[n], stops.back()))) ++n;
  return locate_times(stops, Grid(grid.begin(), grid.begin() + static_cast<std::ptrdiff_t>(n)));
}

void Record::rethrow() const {
  if (failure) std::rethrow_exception(failure);
}

const Record& Results::scene_record() const {
  if (!scene) throw std::logic_error("runs: the plan asked nothing of the scene itself");
  return *scene;
}

std::vector<std::size_t> shard_values(std::size_t values, const Shard& shard) {
  std::vector<std::size_t> out;
  for (std::size_t i = static_cast<std::size_t>(shard.index - 1); i < values; i += static_cast<std::size_t>(shard.count))
    out.push_back(i);
  return out;
}

Shard parse_shard(const std::string& text) {
  Shard s;
  if (text.empty()) return s;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> s.index >> slash >> s.count) || slash != '/' || s.count < 1 || s.index < 1 || s.index > s.count ||
      !in.eof())
    throw std::invalid_argument("--shard " + text + ": expected I/N with 1 <= I <= N, e.g. --shard 2/4");
  return s;
}

SceneRuns::SceneRuns(const SceneSpec& scene)
    : scene_(scene), model_(std::make_shared<const Model>(Model::compile(scene.model))) {
  x0_ = initial_state(*model_, scene.initial);
  if (scene.sweep) sweep_parameter_ = Parameter::resolve(scene, scene.sweep->key);
}

struct SceneRuns::PointRun {
  Record r;
  std::vector<double> x0;
  std::vector<double> strobe_grid;
  bool strobe = false, section = false;
  std::size_t reached = 0;  // stops observed
};

SceneRuns::PointRun SceneRuns::plan_point(std::shared_ptr<const Model> model, const std::vector<double>& x0,
                                          const PointNeeds& needs) const {
  PointRun p;
  Record& r = p.r;
  r.model = model;
  r.width = model->state_size();
  p.x0 = x0;
  const std::optional<PoincareSpec>& map = scene_.poincare;
  if (needs.map && !map) throw std::invalid_argument(scene_.file.string() + ": the output needs a [poincare] table");
  p.strobe = needs.map && map->kind == MapKind::strobe;
  p.section = needs.map && map->kind == MapKind::section;

  // The stops: every grid, and the strobe times of the map (the transient too: the map is the
  // same whatever else the run stops on, it only drops those points).
  for (const Grid& g : needs.grids) r.stops = merge_times(r.stops, g);
  if (p.strobe) {
    p.strobe_grid = map_strobe_times(*model, *map);
    r.stops = merge_times(r.stops, p.strobe_grid);
  }
  if (p.section) r.map.width = 2 + r.width;
  r.states.reserve(r.stops.size() * static_cast<std::size_t>(r.width));
  if (!r.stops.empty()) ++r.integrations;
  return p;
}

void SceneRuns::complete_point(PointRun& p, const RunStats& stats, std::exception_ptr error) const {
  Record& r = p.r;
  const std::optional<PoincareSpec>& map = scene_.poincare;
  try {
    if (!r.stops.empty()) {
      // The strobe times' rows, located while every stop is there.
      const std::vector<std::size_t> at = p.strobe ? r.rows(p.strobe_grid) : std::vector<std::size_t>{};
      if (error) {
        r.stops.resize(p.reached);  // what was recorded before the trouble stays
      } else {
        r.stats = stats;
      }
      if (p.strobe) {
        // The map's points up to the trouble, if any: a sweep that stopped early keeps them.
        r.map.width = 2 + r.width;
        r.map.rows.reserve(static_cast<std::size_t>((map->periods - map->transient) * r.map.width));
        for (std::int64_t n = map->transient; n < map->periods; ++n) {
          const std::size_t i = at[static_cast<std::size_t>(n)];
          if (i >= p.reached) break;
          r.map.add(n, p.strobe_grid[static_cast<std::size_t>(n)], r.state(i));
        }
        r.map.stats = r.stats;
      }
      if (error) std::rethrow_exception(error);
    }
    if (p.section) {
      ++r.integrations;
      const RunStats st = poincare_map(*r.model, scene_.integrator, *map, p.x0,
                                       [&](std::int64_t n, double t, std::span<const double> x) { r.map.add(n, t, x); });
      r.map.stats = st;
      r.stats.steps += st.steps;
      r.stats.rejected += st.rejected;
      r.stats.rhs_evals += st.rhs_evals;
      r.stats.seconds += st.seconds;
    }
  } catch (const std::exception& e) {
    r.error = e.what();
    r.failure = std::current_exception();
  }
}

Record SceneRuns::run_point(std::shared_ptr<const Model> model, const std::vector<double>& x0,
                            const PointNeeds& needs) const {
  PointRun p = plan_point(std::move(model), x0, needs);
  if (p.r.stops.empty()) {
    complete_point(p, {}, nullptr);
    return std::move(p.r);
  }
  RunStats stats;
  std::exception_ptr error;
  try {
    stats = integrate_at(*p.r.model, scene_.integrator, x0, 0.0, p.r.stops, [&](double, std::span<const double> x) {
      p.r.states.insert(p.r.states.end(), x.begin(), x.end());
      ++p.reached;
    });
  } catch (...) {
    error = std::current_exception();
  }
  complete_point(p, stats, error);
  return std::move(p.r);
}

void SceneRuns::run_sweep(const PointNeeds& needs, const RunOptions& options, Results& out) const {
  const std::vector<std::size_t> values = shard_values(scene_.sweep->values.size(), options.shard);
  std::vector<PointRun> points(values.size());
  // Progress: the values finished, and the share of all values' stops reached (values that take
  // turns in lanes all end near the end), told when it grows by a thousandth.
  std::mutex progress_mutex;
  std::size_t finished = 0;
  SharedProgress stops_reached(values.size());
  auto tell = [&] { options.progress(SweepProgress{finished, values.size(), stops_reached.fraction()}); };
  auto done = [&](std::size_t k) {
    if (!options.progress) return;
    std::lock_guard lock(progress_mutex);
    ++finished;
    stops_reached.set(k, 1000);
    tell();
  };
  auto reached = [&](std::size_t k, std::size_t reached, std::size_t stops) {
    if (!options.progress) return;
    // Value k's part is set only by the thread that runs it (or, at its end, finishes it).
    const std::int64_t m = SharedProgress::thousandths(static_cast<std::int64_t>(reached), static_cast<std::int64_t>(stops));
    if (m == stops_reached.part(k)) return;
    std::lock_guard lock(progress_mutex);
    if (stops_reached.set(k, m)) tell();
  };
  // Each value's point is planned by the worker that takes it; a value whose model or plan fails
  // records its error and is done at once, one without stops (a section map alone) runs at once.
  std::atomic<std::size_t> next{0};
  const MemberSource source = [&](EnsembleMember& m) {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= values.size()) return false;
      PointRun& p = points[k];
      try {
        ModelSpec spec = scene_.model;
        InitialSpec init = scene_.initial;
        sweep_parameter_->apply(spec, init, scene_.sweep->values[values[k]]);
        auto model = std::make_shared<const Model>(Model::compile(spec));
        p = plan_point(model, initial_state(*model, init), needs);
      } catch (const std::exception& e) {
        p.r.error = e.what();
        p.r.failure = std::current_exception();
        done(k);
        continue;
      }
      if (p.r.stops.empty()) {
        complete_point(p, {}, nullptr);
        done(k);
        continue;
      }
      m.model = p.r.model;
      m.x0 = p.x0;
      m.t0 = 0.0;
      m.count = static_cast<std::int64_t>(p.r.stops.size());
      m.time = [&p](std::int64_t i) { return p.r.stops[static_cast<std::size_t>(i)]; };
      m.observe = [&p, &reached, k](double, std::span<const double> x) {
        p.r.states.insert(p.r.states.end(), x.begin(), x.end());
        ++p.reached;
        reached(k, static_cast<std::size_t>(p.reached), p.r.stops.size());
      };
      m.finish = [&, k](const RunStats& stats, std::exception_ptr error) {
        complete_point(points[k], stats, error);
        done(k);
      };
      return true;
    }
  };
  const int lanes = options.lanes > 0 ? options.lanes : ensemble_lanes();
  if (lanes > 1 && !lanes_available(lanes))
    throw std::invalid_argument("runs: " + std::to_string(lanes) + " lanes do not run on this CPU");
  const bool laneable = runs_in_lanes(resolve_method(*model_, scene_.integrator.method));
  integrate_ensembles(scene_.integrator, source,
                      plan_ensemble(static_cast<int>(std::thread::hardware_concurrency()), values.size(),
                                    laneable ? lanes : 1, options.threads));
  out.sweep.resize(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    Record& r = out.sweep[k];
    r = std::move(points[k].r);
    r.index = values[k];
    r.value = scene_.sweep->values[values[k]];
  }
}

Results SceneRuns::run(const RunPlan& plan, const RunOptions& options) const {
  Results out;
  const bool scene_wanted = plan.scene.map || !plan.scene.grids.empty();
  const bool sweep_wanted = plan.sweep.map || !plan.sweep.grids.empty();
  if (sweep_wanted && !scene_.sweep) throw std::invalid_argument(scene_.file.string() + ": the output needs a [sweep] table");
  if (sweep_wanted) {
    run_sweep(plan.sweep, options, out);
    for (const Record& r : out.sweep) {
      out.integrations += r.integrations;
      if (!options.keep_going && r.failure) {
        try {
          std::rethrow_exception(r.failure);
        } catch (const std::exception& e) {
          throw std::runtime_error(scene_.sweep->key + " = " + format_number(r.value) + ": " + e.what());
        }
      }
    }
  }
  if (scene_wanted) {
    out.scene = run_point(model_, x0_, plan.scene);
    out.integrations += out.scene->integrations;
  }
  return out;
}

}  // namespace cardan::runs
