// `cardan bench`: what the numerics cost.
//   cardan bench --rhs                 ns per right-hand-side evaluation, 1, 2 and 5 links
//   cardan bench SCENE [--methods ...] work-precision: error, evaluations, steps, time per method
//                                      and tolerance against a far tighter reference
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <time.h>
#include <sstream>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "integrate/integrate.hpp"
#include "io/atomic_file.hpp"
#include "model/dynamics.hpp"
#include "model/energy.hpp"
#include "plot/figure_output.hpp"
#include "scene/scene.hpp"

namespace cardan::app {

namespace {

using Clock = std::chrono::steady_clock;

struct BenchOptions {
  bool rhs = false;
  std::string scene;
  std::vector<std::string> methods;
  std::vector<double> tolerances{1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
  std::vector<double> dts{0.04, 0.02, 0.01, 0.005};
  std::string json, csv, plot;
  std::vector<std::string> overrides;
  int repeats = 5;
  bool quiet = false;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// --- rhs ------------------------------------------------------------------------------------

ModelSpec paper_chain(int links, Kinematics kin) {
  ModelSpec spec;
  spec.kinematics = kin;
  spec.omega = 0.5;
  for (int i = 0; i < links; ++i) spec.links.push_back(LinkSpec{1.0, 20.0, 10.0, {0.005, 0.005, 33.0}, false, 35.005, 0.0, 0.1});
  return spec;
}

// CPU time of this thread, s: on a shared machine it leaves out the time others ran.
double thread_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Median over repeats of the thread CPU time per evaluation, cycling through 64 random states.
double ns_per_eval(const Model& model, int repeats) {
  Dynamics dyn(model);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = model.state_size();
  std::vector<std::vector<double>> states(64, std::vector<double>(n));
  for (auto& s : states) for (auto& v : s) v = u(rng);
  std::vector<double> dx(n);
  double sink = 0;
  std::vector<double> samples;
  const int evals = 200000;
  for (int r = 0; r < repeats + 1; ++r) {
    const double t0 = thread_seconds();
    for (int i = 0; i < evals; ++i) {
      const auto& x = states[i & 63];
      dyn(x, dx, 0.001 * i);
      sink += dx[n - 1];
    }
    const double ns = (thread_seconds() - t0) * 1e9 / evals;
    if (r > 0) samples.push_back(ns);  // the first pass warms caches and clocks
  }
  if (sink == 42.0) std::fprintf(stderr, " ");  // keeps the loop from being optimised away
  return median(samples);
}

void run_rhs(const BenchOptions& o) {
  struct Row {
    int links;
    const char* kinematics;
    bool closed_form;
    double ns;
  };
  std::vector<Row> rows;
  for (int links : {1, 2, 5}) {
    for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
      const Model model = Model::compile(paper_chain(links, kin));
      rows.push_back({links, kin == Kinematics::gimbal ? "gimbal" : "hooke", model.closed_form(),
                      ns_per_eval(model, o.repeats)});
      if (links == 1 && kin == Kinematics::gimbal) {
        ModelSpec general = paper_chain(1, kin);
        general.dynamics = "general";
        rows.push_back({1, "gimbal", false, ns_per_eval(Model::compile(general), o.repeats)});
      }
    }
  }
  std::printf("right-hand side q, q' -> q'' (thread CPU time, median of %d runs of 200000 evaluations)\n", o.repeats);
  std::printf("%6s  %-9s %-12s %12s\n", "links", "kinematics", "formulation", "ns/eval");
  for (const auto& r : rows) {
    std::printf("%6d  %-9s %-12s %12.1f\n", r.links, r.kinematics, r.closed_form ? "closed form" : "general", r.ns);
  }
  if (!o.json.empty()) {
    io::AtomicFile f(o.json);
    f.stream() << "[\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      char buf[200];
      std::snprintf(buf, sizeof buf, "  {\"links\": %d, \"kinematics\": \"%s\", \"formulation\": \"%s\", \"ns_per_eval\": %.2f}%s\n",
                    r.links, r.kinematics, r.closed_form ? "closed_form" : "general", r.ns, i + 1 < rows.size() ? "," : "");
      f.stream() << buf;
    }
    f.stream() << "]\n";
    f.commit();
  }
}

// --- work-precision -------------------------------------------------------------------------

struct Point {
  std::string method;
  double rtol = 0, dt = 0;   // rtol for adaptive methods, dt for fixed-step ones
  double error = 0;          // largest |angle - reference| over the sample times, rad
  std::int64_t rhs_evals = 0, steps = 0;
  double seconds = 0;        // minimum over repeats
  double invariant_drift = 0;
  bool pareto = false;
};

bool fixed_step(const std::string& m) { return m == "rk4" || m == "adams_bashforth_moulton"; }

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

// The work-precision plot: to `path` when given, and for each workprecision [[output]] of the
// scene to out/<scene>/<name>.png.
void write_plots(const SceneSpec& spec, const std::vector<Point>& points, const std::string& path) {
  plot::FigureData data;
  for (const auto& p : points) {
    // Method names are labels in the plot's markup, where _ starts a subscript.
    std::string label;
    for (char c : p.method) (c == '_' ? label += "\\_" : label += c);
    auto it = std::find_if(data.methods.begin(), data.methods.end(), [&](const auto& m) { return m.method == label; });
    if (it == data.methods.end()) it = data.methods.insert(data.methods.end(), plot::MethodResult{label, {}, {}, {}});
    it->error.push_back(p.error);
    it->seconds.push_back(p.seconds);
    it->evaluations.push_back(static_cast<double>(p.rhs_evals));
  }
  if (!path.empty()) {
    OutputSpec out;
    out.name = "workprecision";
    out.kind = "workprecision";
    out.table = toml::parse("name = \"workprecision\"\nkind = \"workprecision\"\ntitle = \"Work-precision: " +
                            spec.name + "\"\n");
    plot::render_figure_output(spec, out, data, path);
  }
  for (const auto& out : spec.outputs) {
    if (out.kind == "workprecision") {
      plot::render_figure_output(spec, out, data, std::filesystem::path("out") / spec.name / (out.name + ".png"));
    }
  }
}

void run_workprecision(const BenchOptions& o) {
  const SceneSpec spec = load_scene(o.scene, o.overrides);
  print_warnings(spec, o.quiet);
  const Model model = Model::compile(spec.model);
  const auto x0 = initial_state(model, spec.initial);
  const auto times = sample_times(spec.simulation.t_end, spec.simulation.sample_dt);
  std::vector<std::string> methods = o.methods.empty() ? method_names() : o.methods;

  // Reference: the highest-order method at rtol = atol = 1e-14, checked against a second one.
  IntegratorSpec ref_spec = spec.integrator;
  ref_spec.rtol = ref_spec.atol = 1e-14;
  ref_spec.max_steps = 2'000'000'000;
  const auto all = method_names();
  auto have = [&](const char* m) { return std::find(all.begin(), all.end(), m) != all.end(); };
  ref_spec.method = have("verner98") ? "verner98" : "fehlberg78";
  const auto reference = trajectory(model, ref_spec, x0, times, nullptr);
  IntegratorSpec check_spec = ref_spec;
  check_spec.method = ref_spec.method == "verner98" ? "fehlberg78" : "bulirsch_stoer";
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
        if (!o.quiet) std::fprintf(stderr, "cardan: bench: %s at %g: %s\n", m.c_str(), knob, e.what());
        continue;
      }
      points.push_back(p);
      if (!o.quiet && isatty_stderr()) std::fprintf(stderr, "\r%s %g      ", m.c_str(), knob);
    }
  }
  if (!o.quiet && isatty_stderr()) std::fprintf(stderr, "\r%40s\r", "");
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
              ref_spec.method.c_str(), check_spec.method.c_str(), ref_uncertainty);
  std::printf("invariant: %s; time: minimum of %d runs; * = Pareto front (no point with both fewer evaluations and a smaller error)\n",
              model.autonomous() ? "Jacobi integral drift max |h - h0| at the samples"
                                 : "power-balance residual max |h - h0 + W| at the samples, W = int(dL/dt + sum c q'^2) dt "
                                   "from the reference (L depends on t)",
              o.repeats);
  std::printf("  %-24s %10s %10s %11s %9s %11s %11s\n", "method", "rtol/dt", "error", "rhs evals", "steps", "seconds",
              "invariant");
  for (const auto& p : points) {
    std::printf("%c %-24s %10.0e %10.2e %11lld %9lld %11.5f %11.2e\n", p.pareto ? '*' : ' ', p.method.c_str(),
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
    io::AtomicFile f(o.json);
    f.stream() << "[\n";
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      f.stream() << "  {\"method\": \"" << p.method << "\", \"rtol\": " << (fixed_step(p.method) ? "null" : number(p.rtol))
                 << ", \"dt\": " << (fixed_step(p.method) ? number(p.dt) : "null") << ", \"error\": " << number(p.error)
                 << ", \"rhs_evals\": " << p.rhs_evals << ", \"steps\": " << p.steps << ", \"seconds\": " << number(p.seconds)
                 << ", \"invariant_drift\": " << number(p.invariant_drift) << ", \"pareto\": " << (p.pareto ? "true" : "false")
                 << "}" << (i + 1 < points.size() ? "," : "") << "\n";
    }
    f.stream() << "]\n";
    f.commit();
  }
  write_plots(spec, points, o.plot);
  if (!o.csv.empty()) {
    io::AtomicFile f(o.csv);
    f.stream() << "method,rtol,dt,error,rhs_evals,steps,seconds,invariant_drift,pareto\n";
    for (const auto& p : points) {
      f.stream() << p.method << ',' << (fixed_step(p.method) ? "" : number(p.rtol)) << ','
                 << (fixed_step(p.method) ? number(p.dt) : "") << ',' << number(p.error) << ',' << p.rhs_evals << ','
                 << p.steps << ',' << number(p.seconds) << ',' << number(p.invariant_drift) << ',' << (p.pareto ? 1 : 0)
                 << '\n';
    }
    f.commit();
  }
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure the cost of the dynamics, or speed against error of the integrators");
  cmd->footer(
      "Examples:\n"
      "  cardan bench --rhs --json out/rhs.json\n"
      "  cardan bench scenes/double.toml --methods dopri5,fehlberg78 --tolerances 1e-8,1e-10 --json out/wp.json\n"
      "  cardan bench scenes/double.toml --plot out/double/workprecision.png");
  cmd->add_option("scene", o->scene, "Scene to run (work-precision mode)")->check(CLI::ExistingFile);
  cmd->add_flag("--rhs", o->rhs, "Time one right-hand-side evaluation for 1, 2 and 5 links");
  cmd->add_option("--methods", o->methods, "Methods to compare (default: all)")->delimiter(',');
  cmd->add_option("--tolerances", o->tolerances, "rtol = atol values for adaptive methods")->delimiter(',');
  cmd->add_option("--dts", o->dts, "Step sizes for fixed-step methods, s")->delimiter(',');
  cmd->add_option("--repeats", o->repeats, "Runs per point; the minimum time is kept")->check(CLI::PositiveNumber);
  cmd->add_option("--json", o->json, "Write the results as JSON");
  cmd->add_option("--csv", o->csv, "Write the results as CSV");
  cmd->add_option("--plot", o->plot, "Draw the work-precision plot (error against time and evaluations) as PNG");
  cmd->add_option("--set", o->overrides, "Override a scene value: KEY=VALUE");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress or warnings");
  cmd->callback([o] {
    if (o->rhs) return run_rhs(*o);
    if (o->scene.empty()) throw std::runtime_error("bench: give a SCENE for work-precision, or --rhs");
    run_workprecision(*o);
  });
}

}  // namespace cardan::app
