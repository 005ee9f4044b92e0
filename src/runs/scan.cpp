#include "runs/scan.hpp"

#include <atomic>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>

#include "integrate/poincare.hpp"
#include "io/format.hpp"
#include "scene/parameters.hpp"

namespace cardan::runs {

std::vector<std::size_t> scan_shard_cells(const ScanSpec& scan, const Shard& shard) {
  return shard_values(scan.cells(), shard);
}

ScanCell scan_cell_at(const ScanSpec& scan, std::size_t c) {
  ScanCell cell;
  const std::size_t nx = scan.x.values.size();
  cell.ix = c % nx;
  cell.iy = c / nx;
  cell.x = scan.x.values[cell.ix];
  cell.y = scan.y.values[cell.iy];
  return cell;
}

double verdict_threshold(const IndicatorSettings& settings) {
  return settings.threshold.value_or(chaos::default_threshold(settings.indicator));
}

std::vector<ScanCell> run_scan(const SceneSpec& scene, const ScanOptions& options) {
  if (!scene.scan) throw std::invalid_argument(scene.file.string() + ": the scene has no [scan] table");
  const ScanSpec& scan = *scene.scan;
  const std::vector<Parameter> axes{Parameter::resolve(scene, scan.x.key), Parameter::resolve(scene, scan.y.key)};
  const double threshold = verdict_threshold(scan.settings());
  const std::vector<std::size_t> cells = scan_shard_cells(scan, options.shard);
  std::vector<ScanCell> out(cells.size());
  std::vector<std::exception_ptr> failures(cells.size());
  std::atomic<bool> stop{false};
  run_parallel(
      cells.size(), options.threads,
      [&](std::size_t k) {
        if (stop.load()) return;
        ScanCell& cell = out[k];
        cell = scan_cell_at(scan, cells[k]);
        try {
          const SceneSpec point = with_parameters(scene, axes, {cell.x, cell.y});
          const chaos::IndicatorValue v = chaos::evaluate_indicator(point, scan.indicator, scan.periods, scan.transient, threshold);
          cell.value = v.value;
          cell.chaotic = v.chaotic;
          cell.time = v.time;
          cell.evaluations = v.evaluations;
        } catch (const std::exception&) {
          failures[k] = std::current_exception();
          stop = true;
        }
      },
      options.progress);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (!failures[k]) continue;
    try {
      std::rethrow_exception(failures[k]);
    } catch (const std::exception& e) {
      const ScanCell& c = out[k];
      throw std::runtime_error("scan: cell " + std::to_string(cells[k]) + " (ix " + std::to_string(c.ix) + ", iy " +
                               std::to_string(c.iy) + ": " + scan.x.key + " = " + format_number(c.x) + ", " + scan.y.key +
                               " = " + format_number(c.y) + "): " + e.what());
    }
  }
  return out;
}

std::vector<chaos::IndicatorValue> sweep_indicators(const SceneSpec& scene, const IndicatorSettings& settings, int threads) {
  if (!scene.sweep) throw std::invalid_argument(scene.file.string() + ": the scene has no [sweep] table");
  const std::vector<Parameter> key{Parameter::resolve(scene, scene.sweep->key)};
  const double threshold = verdict_threshold(settings);
  const std::vector<double>& values = scene.sweep->values;
  std::vector<chaos::IndicatorValue> out(values.size());
  std::vector<std::exception_ptr> failures(values.size());
  run_parallel(values.size(), threads, [&](std::size_t i) {
    try {
      out[i] = chaos::evaluate_indicator(with_parameters(scene, key, {values[i]}), settings.indicator, settings.periods,
                                         settings.transient, threshold);
    } catch (const std::exception&) {
      failures[i] = std::current_exception();
    }
  });
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!failures[i]) continue;
    try {
      std::rethrow_exception(failures[i]);
    } catch (const std::exception& e) {
      throw std::runtime_error("the indicator of " + scene.sweep->key + " = " + format_number(values[i]) + ": " + e.what());
    }
  }
  return out;
}

}  // namespace cardan::runs
