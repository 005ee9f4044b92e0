// `cardan bench SCENE`: work-precision of every integrator on the scene's run: the largest angle
// error over the sample times against a far tighter reference, evaluations, steps, time, and the
// drift of the invariant (the Jacobi integral where it is conserved, else the power balance).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/bench.hpp"
#if CARDAN_WITH_GL
#include "gl/context.hpp"
#include "output/figure_file.hpp"
#include "plot/figure_output.hpp"
#endif
#include "integrate/integrate.hpp"
#include "integrate/methods.hpp"
#include "integrate/time_grid.hpp"
#include "io/atomic_file.hpp"
#include "io/json.hpp"
#include "model/energy.hpp"
#include "scene/canonical.hpp"

namespace cardan::app {

namespace {

struct Point {
  Method method = Method::automatic;
  double rtol = 0, dt = 0;   // rtol for adaptive methods, dt for fixed-step ones
  double error = 0;          // largest |angle - reference| over the sample times, rad
  std::int64_t rhs_evals = 0, steps = 0;
  double seconds = 0;        // minimum over repeats
  double invariant_drift = 0;
  bool pareto = false;
};

bool fixed_step(Method m) { return method_info(m).kind == MethodKind::fixed_step; }
std::string method_name(Method m) { return std::string(name_of(m, method_names)); }

std::vector<std::vector<double>> trajectory(const Model& model, const IntegratorSpec& s, const std::vector<double>& x0,
                                            const std::vector<double>& times, RunStats* stats) {
  std::vector<std::vector<double>> out;
  out.reserve(times.size());
  const RunStats st = integrate_at(model, s, x0, 0.0, times, [&](double, std::span<const double> x) {
    out.emplace_back(x.begin(), x.end());
  });
  if (stats) *stats = st;
  return out;
}

// The work done on the chain up to each sample time, W(t_i) = int_0^t_i (dL/dt + sum c q'^2) dt,
// from a reference run sampled finely (Simpson's rule), so that h(t) - h(0) + W(t) = 0.
std::vector<double> reference_work(const Model& model, const IntegratorSpec& s, const std::vector<double>& x0,
                                   const std::vector<double>& times) {
  const double sample_dt = times.size() > 1 ? times[1] - times[0] : 1.0;
  const int sub = 2 * static_cast<int>(std::ceil(sample_dt / 0.002 / 2));  // even, spacing <= 2 ms
  const double dt = sample_dt / sub;
  const int d = model.dofs();
  std::vector<double> p;
  const auto fine = sample_times(times.back(), dt);
  integrate_at(model, s, x0, 0.0, fine, [&](double t, std::span<const double> x) {
    const Energies e = energies(model, x.subspan(0, d), x.subspan(d, d), t);
    p.push_back(e.dLdt + e.dissipation);
  });
  std::vector<double> work(times.size(), 0.0);
  double w = 0;
  for (std::size_t i = 2, k = 1; i < p.size(); i += 2) {
    w += dt / 3 * (p[i - 2] + 4 * p[i - 1] + p[i]);
    if (i % static_cast<std::size_t>(sub) == 0 && k < work.size()) work[k++] = w;
  }
  return work;
}

// The invariant's drift along a run's samples: max |h - h0| where h is conserved, else the
// power-balance residual max |h - h0 + W| with W from reference_work.
double invariant_drift(const Model& model, const std::vector<std::vector<double>>& states,
                       const std::vector<double>& times, const std::vector<double>& work) {
  const int d = model.dofs();
  const bool conserved = model.autonomous() && std::all_of(model.link.begin(), model.link.end(),
                                                           [](const Link& l) { return l.damping == 0; });
  double h0 = 0, worst = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    std::span<const double> x(states[i]);
    const double h = energies(model, x.subspan(0, d), x.subspan(d, d), times[i]).h;
    if (i == 0) h0 = h;
    worst = std::max(worst, std::abs(h - h0 + (conserved ? 0.0 : work[i])));
  }
  return worst;
}

#if CARDAN_WITH_GL
// The work-precision plot: to `path` when given, and for each workprecision [[output]] of the
// scene to out/<scene>/<name>.png.
void write_plots(const SceneSpec& spec, const std::vector<Point>& points, const std::string& path) {
  plot::FigureData data;
  for (const auto& p : points) {
    // Method names are labels in the plot's markup, where _ starts a subscript.
    std::string label;
    for (char c : method_name(p.method)) (c == '_' ? label += "\\_" : label += c);
    auto it = std::find_if(data.methods.begin(), data.methods.end(), [&](const auto& m) { return m.method == label; });
    if (it == data.methods.end()) it = data.methods.insert(data.methods.end(), plot::MethodResult{label, {}, {}, {}});
    it->error.push_back(p.error);
    it->seconds.push_back(p.seconds);
    it->evaluations.push_back(static_cast<double>(p.rhs_evals));
  }
  std::vector<std::pair<OutputSpec, std::filesystem::path>> plots;
  if (!path.empty()) {
    OutputSpec out;
    out.name = "workprecision";
    out.kind_name = "workprecision";
    out.kind = OutputKind::figure;
    out.figure.kind = FigureKind::workprecision;
    out.figure.style.title = "Work-precision: " + spec.name;
    plots.emplace_back(out, path);
  }
  for (const auto& out : spec.outputs)
    if (out.kind == OutputKind::figure && out.figure.kind == FigureKind::workprecision)
      plots.emplace_back(out, std::filesystem::path("out") / spec.name / (out.name + ".png"));
  if (plots.empty()) return;
  gl::Context context;
  plot::GlPlotter plotter;
  io::Provenance p = scene_provenance(spec);
  p.set("benchmark", "workprecision");
  for (const auto& [out, file] : plots) output::write_figure_png(plot::build_figure(spec, out, data), file, plotter, p);
}

#else
// Built without GL: no plot can be drawn.
void write_plots(const SceneSpec& spec, const std::vector<Point>&, const std::string& path) {
  bool asked = !path.empty();
  for (const auto& out : spec.outputs) asked |= out.kind == OutputKind::figure && out.figure.kind == FigureKind::workprecision;
  if (asked) throw std::runtime_error("this cardan is built without GL (CARDAN_WITH_GL=OFF): it draws no work-precision plot");
}
#endif

}  // namespace

void run_workprecision_bench(const BenchOptions& o) {
  const SceneSpec spec = load(o.scene);
  const bool quiet = o.scene.quiet;
  const Model model = Model::compile(spec.model);
  const auto x0 = initial_state(model, spec.initial);
  const auto times = sample_times(spec.simulation.t_end, spec.simulation.sample_dt);
  std::vector<Method> methods;
  for (const std::string& name : o.methods) {
    const auto it = std::find(method_names.begin(), method_names.end(), name);
    if (it == method_names.end() || name == "auto") throw UsageError("--methods: unknown method \"" + name + "\"");
    methods.push_back(static_cast<Method>(it - method_names.begin()));
  }
  if (methods.empty())
    for (std::size_t i = 1; i < method_names.size(); ++i) methods.push_back(static_cast<Method>(i));

  // Reference: the highest-order method at rtol = atol = 1e-14, checked against a second one.
  IntegratorSpec ref_spec = spec.integrator;
  ref_spec.rtol = ref_spec.atol = 1e-14;
  ref_spec.max_steps = 2'000'000'000;
  ref_spec.method = Method::verner98;
  const auto reference = trajectory(model, ref_spec, x0, times, nullptr);
  IntegratorSpec check_spec = ref_spec;
  check_spec.method = Method::fehlberg78;
  const auto check = trajectory(model, check_spec, x0, times, nullptr);
  auto max_error = [&](const std::vector<std::vector<double>>& a) {
    double e = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      for (int k = 0; k < model.dofs(); ++k) e = std::max(e, std::abs(a[i][k] - reference[i][k]));
    return e;
  };
  const double ref_uncertainty = max_error(check);
  const std::vector<double> work = reference_work(model, ref_spec, x0, times);
  // Sensitivity of the dynamics: the reference again from phi_1 + 1e-10.
  std::vector<double> nudged_x0 = x0;
  nudged_x0[0] += 1e-10;
  const double growth = max_error(trajectory(model, ref_spec, nudged_x0, times, nullptr)) / 1e-10;

  std::vector<Point> points;
  for (const auto& m : methods) {
    const std::vector<double>& knobs = fixed_step(m) ? o.dts : o.tolerances;
    for (double knob : knobs) {
      IntegratorSpec s = spec.integrator;
      s.method = m;
      if (fixed_step(m)) s.dt = knob; else s.rtol = s.atol = knob;
      Point p;
      p.method = m;
      (fixed_step(m) ? p.dt : p.rtol) = knob;
      p.seconds = 1e300;
      try {
        for (int r = 0; r < o.repeats; ++r) {
          RunStats st;
          const auto traj = trajectory(model, s, x0, times, &st);
          p.seconds = std::min(p.seconds, st.seconds);
          p.error = max_error(traj);
          p.rhs_evals = st.rhs_evals;
          p.steps = st.steps;
          if (r == 0) p.invariant_drift = invariant_drift(model, traj, times, work);
        }
      } catch (const NumericalError& e) {
        if (!quiet) std::fprintf(stderr, "cardan: bench: %s at %g: %s\n", method_name(m).c_str(), knob, e.what());
        continue;
      }
      points.push_back(p);
      if (show_progress(quiet)) std::fprintf(stderr, "\r%s %g      ", method_name(m).c_str(), knob);
    }
  }
  if (show_progress(quiet)) std::fprintf(stderr, "\r%40s\r", "");
  for (auto& p : points) {
    p.pareto = std::none_of(points.begin(), points.end(), [&](const Point& q) {
      // By evaluations, which repeat exactly; wall times on a shared machine do not.
      return (q.error < p.error && q.rhs_evals <= p.rhs_evals) || (q.error <= p.error && q.rhs_evals < p.rhs_evals);
    });
  }
  std::sort(points.begin(), points.end(), [](const Point& a, const Point& b) { return a.error > b.error; });

  std::printf("work-precision: %s, %zu samples to t = %g s\n", spec.name.c_str(), times.size(), spec.simulation.t_end);
  std::printf("error: largest |angle - reference| over the sample times; reference: %s at rtol = atol = 1e-14,\n"
              "  which differs from %s at the same tolerance by %.2g rad (its own uncertainty)\n",
              method_name(ref_spec.method).c_str(), method_name(check_spec.method).c_str(), ref_uncertainty);
  std::printf("invariant: %s; time: minimum of %d runs; * = Pareto front (no point with both fewer evaluations and a smaller error)\n",
              model.autonomous() ? "Jacobi integral drift max |h - h0| at the samples"
                                 : "power-balance residual max |h - h0 + W| at the samples, W = int(dL/dt + sum c q'^2) dt "
                                   "from the reference (L depends on t)",
              o.repeats);
  std::printf("  %-24s %10s %10s %11s %9s %11s %11s\n", "method", "rtol/dt", "error", "rhs evals", "steps", "seconds",
              "invariant");
  for (const auto& p : points) {
    std::printf("%c %-24s %10.0e %10.2e %11lld %9lld %11.5f %11.2e\n", p.pareto ? '*' : ' ', method_name(p.method).c_str(),
                fixed_step(p.method) ? p.dt : p.rtol, p.error, static_cast<long long>(p.rhs_evals),
                static_cast<long long>(p.steps), p.seconds, p.invariant_drift);
  }
  std::printf("sensitivity: a change of 1e-10 rad in phi_1 at t = 0 changes the samples by up to %.3g times that\n",
              growth);
  if (growth > 1e3) {
    std::printf("  the motion amplifies small errors %.2g-fold over the run (chaos, or close to it): an error much\n"
                "  larger than the tolerance is the dynamics' amplification of the method's local errors, not a fault\n"
                "  of the method; compare methods at equal cost.\n",
                growth);
  }
  auto number = [](double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  if (!o.json.empty()) {
    io::Json doc;
    io::Provenance prov = scene_provenance(spec);
    prov.set("benchmark", "workprecision");
    doc["provenance"] = io::to_json(prov);
    doc["reference"] = {{"method", method_name(ref_spec.method)}, {"uncertainty", io::json_number(ref_uncertainty)},
                        {"sensitivity", io::json_number(growth)}};
    doc["results"] = io::Json::array();
    for (const auto& p : points)
      doc["results"].push_back({{"method", method_name(p.method)},
                                {"rtol", fixed_step(p.method) ? io::Json(nullptr) : io::json_number(p.rtol)},
                                {"dt", fixed_step(p.method) ? io::json_number(p.dt) : io::Json(nullptr)},
                                {"error", io::json_number(p.error)},
                                {"rhs_evals", p.rhs_evals},
                                {"steps", p.steps},
                                {"seconds", io::json_number(p.seconds)},
                                {"invariant_drift", io::json_number(p.invariant_drift)},
                                {"pareto", p.pareto}});
    io::write_json(o.json, doc);
  }
  write_plots(spec, points, o.plot);
  if (!o.csv.empty()) {
    io::AtomicFile f(o.csv);
    f.stream() << "method,rtol,dt,error,rhs_evals,steps,seconds,invariant_drift,pareto\n"
               << io::csv_comment_lines(scene_provenance(spec));
    for (const auto& p : points) {
      f.stream() << method_name(p.method) << ',' << (fixed_step(p.method) ? "" : number(p.rtol)) << ','
                 << (fixed_step(p.method) ? number(p.dt) : "") << ',' << number(p.error) << ',' << p.rhs_evals << ','
                 << p.steps << ',' << number(p.seconds) << ',' << number(p.invariant_drift) << ',' << (p.pareto ? 1 : 0)
                 << '\n';
    }
    f.commit();
  }
}

}  // namespace cardan::app
