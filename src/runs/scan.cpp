#include "runs/scan.hpp"

#include <atomic>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>

#include "chaos/megno.hpp"
#include "integrate/poincare.hpp"
#include "model/model.hpp"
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

namespace {

// The MEGNO runs of scene points (each the scene with its parameter values), as
// evaluate_indicator integrates each alone, on ensembles; a point's model is compiled when a
// worker takes it, and failures[i] names point i's error (its compilation's too).
std::vector<chaos::Megno> megno_of_points(const SceneSpec& scene, std::size_t count,
                                          const std::function<SceneSpec(std::size_t)>& point,
                                          const IndicatorSettings& settings, std::vector<std::exception_ptr>& failures,
                                          const chaos::MegnoEnsembleOptions& options) {
  const auto job = [&](std::size_t i) {
    const SceneSpec p = point(i);
    auto model = std::make_shared<const Model>(Model::compile(p.model));
    std::vector<double> x0 = initial_state(*model, p.initial);
    return chaos::MegnoJob{std::move(model), std::move(x0), settings.periods, settings.transient};
  };
  return chaos::megno_ensemble(count, job, scene.integrator, failures, options);
}

}  // namespace

std::vector<ScanCell> run_scan(const SceneSpec& scene, const ScanOptions& options) {
  if (!scene.scan) throw std::invalid_argument(scene.file.string() + ": the scene has no [scan] table");
  const ScanSpec& scan = *scene.scan;
  const std::vector<Parameter> axes{Parameter::resolve(scene, scan.x.key), Parameter::resolve(scene, scan.y.key)};
  const IndicatorSettings settings = scan.settings();
  const double threshold = verdict_threshold(settings);
  const std::vector<std::size_t> cells = scan_shard_cells(scan, options.shard);
  std::vector<ScanCell> out(cells.size());
  for (std::size_t k = 0; k < cells.size(); ++k) out[k] = scan_cell_at(scan, cells[k]);
  std::vector<std::exception_ptr> failures;
  chaos::MegnoEnsembleOptions run;
  run.threads = options.threads;
  run.lanes = options.lanes;
  run.stop_on_failure = true;
  run.progress = options.progress;
  const std::vector<chaos::Megno> m = megno_of_points(
      scene, cells.size(), [&](std::size_t k) { return with_parameters(scene, axes, {out[k].x, out[k].y}); }, settings,
      failures, run);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (failures[k]) {
      try {
        std::rethrow_exception(failures[k]);
      } catch (const std::exception& e) {
        const ScanCell& c = out[k];
        throw std::runtime_error("scan: cell " + std::to_string(cells[k]) + " (ix " + std::to_string(c.ix) + ", iy " +
                                 std::to_string(c.iy) + ": " + scan.x.key + " = " + format_number(c.x) + ", " +
                                 scan.y.key + " = " + format_number(c.y) + "): " + e.what());
      }
    }
    const chaos::IndicatorValue v = chaos::indicator_value(m[k], scan.indicator, threshold);
    out[k].value = v.value;
    out[k].chaotic = v.chaotic;
    out[k].time = v.time;
    out[k].evaluations = v.evaluations;
  }
  return out;
}

std::vector<chaos::IndicatorValue> sweep_indicators(const SceneSpec& scene, const IndicatorSettings& settings, int threads,
                                                    const std::function<void(double)>& progress) {
  if (!scene.sweep) throw std::invalid_argument(scene.file.string() + ": the scene has no [sweep] table");
  const std::vector<Parameter> key{Parameter::resolve(scene, scene.sweep->key)};
  const double threshold = verdict_threshold(settings);
  const std::vector<double>& values = scene.sweep->values;
  std::vector<std::exception_ptr> failures;
  chaos::MegnoEnsembleOptions run;
  run.threads = threads;
  run.periods_progress = progress;
  const std::vector<chaos::Megno> m = megno_of_points(
      scene, values.size(), [&](std::size_t i) { return with_parameters(scene, key, {values[i]}); }, settings, failures, run);
  std::vector<chaos::IndicatorValue> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (failures[i]) {
      try {
        std::rethrow_exception(failures[i]);
      } catch (const std::exception& e) {
        throw std::runtime_error("the indicator of " + scene.sweep->key + " = " + format_number(values[i]) + ": " + e.what());
      }
    }
    out[i] = chaos::indicator_value(m[i], settings.indicator, threshold);
  }
  return out;
}

}  // namespace cardan::runs
