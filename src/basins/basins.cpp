#include "basins/basins.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <random>
#include <stdexcept>
#include <string>

#include "integrate/integrate.hpp"
#include "integrate/poincare.hpp"
#include "io/format.hpp"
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
  std::vector<Settled> out(starts.size());
  std::vector<std::exception_ptr> failures(starts.size());
  std::atomic<bool> stop{false};
  const std::size_t total = progress_total ? progress_total : starts.size();
  run_parallel(
      starts.size(), options.threads,
      [&](std::size_t k) {
        if (stop.load()) return;
        try {
          ModelSpec m = scene.model;
          InitialSpec init = scene.initial;
          axes[0].apply(m, init, starts[k][0]);
          axes[1].apply(m, init, starts[k][1]);
          out[k] = settle(map, metric, map.first_point(initial_state(start_model, init)), settings);
        } catch (const std::exception&) {
          failures[k] = std::current_exception();
          stop = true;
        }
      },
      [&](std::size_t done, std::size_t) {
        if (options.progress) options.progress(progress_offset + done, total);
      });
  for (std::size_t k = 0; k < starts.size(); ++k) {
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
  const std::vector<Settled> settled_cells = settle_starts(scene, map, metric, cells, settings.settle, options, 0, total);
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
