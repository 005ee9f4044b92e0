#include "runs/runs.hpp"

#include <exception>
#include <sstream>
#include <stdexcept>

#include "integrate/time_grid.hpp"
#include "io/format.hpp"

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

Record SceneRuns::run_point(std::shared_ptr<const Model> model, const std::vector<double>& x0,
                            const PointNeeds& needs) const {
  Record r;
  r.model = model;
  r.width = model->state_size();
  const std::optional<PoincareSpec>& map = scene_.poincare;
  if (needs.map && !map) throw std::invalid_argument(scene_.file.string() + ": the output needs a [poincare] table");
  const bool strobe = needs.map && map->kind == MapKind::strobe;
  const bool section = needs.map && map->kind == MapKind::section;

  // The stops: every grid, and the strobe times of the map (the transient too: the map is the
  // same whatever else the run stops on, it only drops those points).
  std::vector<double> stops;
  for (const Grid& g : needs.grids) stops = merge_times(stops, g);
  std::vector<double> strobe_grid;
  if (strobe) {
    strobe_grid = map_strobe_times(*model, *map);
    stops = merge_times(stops, strobe_grid);
  }
  if (section) r.map.width = 2 + r.width;
  try {
    if (!stops.empty()) {
      r.stops = stops;
      r.states.reserve(stops.size() * static_cast<std::size_t>(r.width));
      std::size_t reached = 0;
      // The strobe times' rows, located while every stop is there.
      const std::vector<std::size_t> at = strobe ? r.rows(strobe_grid) : std::vector<std::size_t>{};
      ++r.integrations;
      std::exception_ptr trouble;
      try {
        const RunStats st = integrate_at(*model, scene_.integrator, x0, 0.0, stops, [&](double, std::span<const double> x) {
          r.states.insert(r.states.end(), x.begin(), x.end());
          ++reached;
        });
        r.stats = st;
      } catch (...) {
        r.stops.resize(reached);   // what was recorded before the trouble stays
        trouble = std::current_exception();
      }
      if (strobe) {
        // The map's points up to the trouble, if any: a sweep that stopped early keeps them.
        r.map.width = 2 + r.width;
        r.map.rows.reserve(static_cast<std::size_t>((map->periods - map->transient) * r.map.width));
        for (std::int64_t n = map->transient; n < map->periods; ++n) {
          const std::size_t i = at[static_cast<std::size_t>(n)];
          if (i >= reached) break;
          r.map.add(n, strobe_grid[static_cast<std::size_t>(n)], r.state(i));
        }
        r.map.stats = r.stats;
      }
      if (trouble) std::rethrow_exception(trouble);
    }
    if (section) {
      ++r.integrations;
      const RunStats st = poincare_map(*model, scene_.integrator, *map, x0,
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
  return r;
}

Results SceneRuns::run(const RunPlan& plan, const RunOptions& options) const {
  Results out;
  const bool scene_wanted = plan.scene.map || !plan.scene.grids.empty();
  const bool sweep_wanted = plan.sweep.map || !plan.sweep.grids.empty();
  if (sweep_wanted && !scene_.sweep) throw std::invalid_argument(scene_.file.string() + ": the output needs a [sweep] table");
  if (sweep_wanted) {
    const std::vector<std::size_t> values = shard_values(scene_.sweep->values.size(), options.shard);
    out.sweep.resize(values.size());
    run_parallel(
        values.size(), options.threads,
        [&](std::size_t k) {
          const std::size_t i = values[k];
          const double v = scene_.sweep->values[i];
          Record& r = out.sweep[k];
          try {
            ModelSpec m = scene_.model;
            InitialSpec init = scene_.initial;
            sweep_parameter_->apply(m, init, v);
            auto model = std::make_shared<const Model>(Model::compile(m));
            r = run_point(model, initial_state(*model, init), plan.sweep);
          } catch (const std::exception& e) {
            r.error = e.what();
            r.failure = std::current_exception();
          }
          r.index = i;
          r.value = v;
        },
        options.progress);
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
