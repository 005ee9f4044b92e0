// Scene -> FigureData: trajectory samples at k * sample_dt (exact times, integrate_at), Poincare
// points from poincare_points / run_sweep (rows n, t, x...), converted to named columns.
#include "plot/figure_data.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "integrate/integrate.hpp"
#include "integrate/poincare.hpp"
#include "model/model.hpp"
#include "plot/gl_plot.hpp"
#include "gl/context.hpp"
#include "scene/scene.hpp"
#include "scene/table_reader.hpp"

namespace cardan::plot {

namespace {

// Columns "t" and the state columns of the points (rows of n, t, x...).
Columns strobe_columns(const MapPoints& points, std::size_t links) {
  Columns c;
  std::vector<std::string> names = state_columns(links);
  std::vector<std::vector<double>> cols(names.size() + 1);
  for (std::int64_t i = 0; i < points.count(); ++i) {
    auto row = points.row(i);
    cols[0].push_back(row[1]);
    for (std::size_t k = 0; k < names.size() && 2 + k < row.size(); ++k) cols[k + 1].push_back(row[2 + k]);
  }
  c.add("t", std::move(cols[0]));
  for (std::size_t k = 0; k < names.size(); ++k) c.add(names[k], std::move(cols[k + 1]));
  return c;
}

// The trajectory of a scene at 0, dt, 2 dt, ... <= t_end.
Columns trajectory(const SceneSpec& scene) {
  Model model = Model::compile(scene.model);
  std::vector<double> x0 = initial_state(model, scene.initial);
  const double dt = scene.simulation.sample_dt, t_end = scene.simulation.t_end;
  const auto n = static_cast<std::int64_t>(std::floor(t_end / dt * (1 + 1e-12))) + 1;
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) times.push_back(static_cast<double>(i) * dt);
  std::vector<std::string> names = state_columns(scene.model.links.size());
  std::vector<std::vector<double>> cols(names.size());
  std::vector<double> t;
  integrate_at(model, scene.integrator, x0, 0.0, times, [&](double ti, std::span<const double> x) {
    t.push_back(ti);
    for (std::size_t k = 0; k < names.size(); ++k) cols[k].push_back(x[k]);
  });
  Columns c;
  c.add("t", std::move(t));
  for (std::size_t k = 0; k < names.size(); ++k) c.add(names[k], std::move(cols[k]));
  return c;
}

}  // namespace

FigureData compute_figure_data(const SceneSpec& scene, const FigureNeeds& needs, int threads) {
  FigureData d;
  const std::size_t links = scene.model.links.size();
  if (needs.trajectory) d.run.trajectory = trajectory(scene);
  if (needs.strobe) d.run.strobe = strobe_columns(poincare_points(scene), links);
  if (needs.sweep) {
    if (!scene.sweep) throw std::invalid_argument(scene.file.string() + ": the figure needs a [sweep]");
    const auto& values = scene.sweep->values;
    for (double v : values) d.sweep.push_back({v, {}});
    if (needs.sweep_strobe) {
      for (SweepResult& r : run_sweep(scene, threads)) {
        if (!r.error.empty())
          throw std::runtime_error(scene.sweep->key + " = " + format_number(r.value) + ": " + r.error);
        d.sweep.at(r.index).run.strobe = strobe_columns(r.points, links);
      }
    }
    if (needs.sweep_trajectory) {
      for (std::size_t i = 0; i < values.size(); ++i) {
        try {
          d.sweep[i].run.trajectory = trajectory(sweep_point(scene, i));
        } catch (const std::exception& e) {
          throw std::runtime_error(scene.sweep->key + " = " + format_number(values[i]) + ": " + e.what());
        }
      }
    }
  }
  return d;
}

std::vector<std::filesystem::path> render_figure_outputs(const SceneSpec& scene, const std::filesystem::path& out_root,
                                                         int threads, const std::string& only, gl::Context* context) {
  std::vector<const OutputSpec*> chosen;
  FigureNeeds all;
  for (const OutputSpec& o : scene.outputs) {
    if (!is_figure_kind(o.kind) || (!only.empty() && o.name != only)) continue;
    FigureNeeds n = figure_needs(scene, o);   // validates before any simulation
    if (n.methods)
      throw std::invalid_argument(scene.file.string() + ": output \"" + o.name +
                                  "\" (workprecision) is drawn by `cardan bench`, which measures the methods");
    all.trajectory |= n.trajectory;
    all.strobe |= n.strobe;
    all.sweep |= n.sweep;
    all.sweep_strobe |= n.sweep_strobe;
    all.sweep_trajectory |= n.sweep_trajectory;
    chosen.push_back(&o);
  }
  if (chosen.empty()) return {};
  FigureData data = compute_figure_data(scene, all, threads);
  std::optional<gl::Context> own;
  if (!context) context = &own.emplace();
  context->make_current();
  GlPlotter plotter;
  std::vector<std::filesystem::path> written;
  std::filesystem::path dir = out_root / scene.name;
  std::filesystem::create_directories(dir);
  for (const OutputSpec* o : chosen) {
    std::filesystem::path png = dir / (o->name + ".png");
    render_figure_output(scene, *o, data, png, plotter);
    written.push_back(png);
  }
  return written;
}

}  // namespace cardan::plot
