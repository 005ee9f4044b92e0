// `cardan bench`: what the numerics cost.
//   cardan bench --rhs                 ns per right-hand-side evaluation, 1, 2 and 5 links, and per
//                                      tangent evaluation (F, J V) for 1, 2, 4N vectors and the Jacobian
//   cardan bench SCENE [--methods ...] work-precision: error, evaluations, steps, time per method
//                                      and tolerance against a far tighter reference
//   cardan bench SCENE --maps          the scene's Poincare maps at its tolerance against maps at a
//                                      --tighten times tighter one: point by point, region, density
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <tuple>

#include <time.h>
#include <sstream>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "integrate/integrate.hpp"
#include "integrate/map_compare.hpp"
#include "integrate/poincare.hpp"
#include "io/atomic_file.hpp"
#include "model/dynamics.hpp"
#include "model/energy.hpp"
#include "plot/figure_output.hpp"
#include "scene/scene.hpp"
#include "scene/table_reader.hpp"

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
  bool maps = false;             // --maps: the Poincare maps against a tighter tolerance
  double tighten = 100;
  int replicas = 1;
  int threads = 0;
  int bins = 16;
  std::string plane;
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

// Median over repeats of the thread CPU time per call of eval(i), i = 0 .. evals - 1; eval
// returns a number that is summed, so the work is not optimised away.
template <class Eval>
double ns_per_call(int repeats, int evals, Eval&& eval) {
  double sink = 0;
  std::vector<double> samples;
  for (int r = 0; r < repeats + 1; ++r) {
    const double t0 = thread_seconds();
    for (int i = 0; i < evals; ++i) sink += eval(i);
    const double ns = (thread_seconds() - t0) * 1e9 / evals;
    if (r > 0) samples.push_back(ns);  // the first pass warms caches and clocks
  }
  if (sink == 42.0) std::fprintf(stderr, " ");
  return median(samples);
}

// `count` vectors of n entries uniform in [-1, 1].
std::vector<std::vector<double>> random_vectors(int n, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::vector<double>> out(count, std::vector<double>(n));
  for (auto& s : out) for (auto& v : s) v = u(rng);
  return out;
}

// ns per x' = F(x, t), cycling through 64 random states.
double ns_per_eval(const Model& model, int repeats) {
  Dynamics dyn(model);
  const int n = model.state_size();
  const auto states = random_vectors(n, 64, 7);
  std::vector<double> dx(n);
  return ns_per_call(repeats, 200000, [&](int i) {
    dyn(states[i & 63], dx, 0.001 * i);
    return dx[n - 1];
  });
}

// Medians over repeats of the thread CPU time per call of a(i) and of b(i), i = 0 .. evals - 1,
// timed in turn within each repeat, and the median of the per-repeat ratios b / a: robust to
// the load of a shared machine changing between repeats.
struct PairTiming {
  double a_ns, b_ns, ratio;
};
template <class A, class B>
PairTiming ns_per_call_pair(int repeats, int evals, A&& a, B&& b) {
  double sink = 0;
  std::vector<double> as, bs, ratios;
  for (int r = 0; r < repeats + 1; ++r) {
    double t0 = thread_seconds();
    for (int i = 0; i < evals; ++i) sink += a(i);
    const double a_ns = (thread_seconds() - t0) * 1e9 / evals;
    t0 = thread_seconds();
    for (int i = 0; i < evals; ++i) sink += b(i);
    const double b_ns = (thread_seconds() - t0) * 1e9 / evals;
    if (r == 0) continue;  // the first pass warms caches and clocks
    as.push_back(a_ns);
    bs.push_back(b_ns);
    ratios.push_back(b_ns / a_ns);
  }
  if (sink == 42.0) std::fprintf(stderr, " ");
  return {median(as), median(bs), median(ratios)};
}

// ns per (F, J V) for K random tangent vectors, timed in turn with the plain F at the same
// states; K = 0 is the full Jacobian (Dynamics::jacobian). Fewer evaluations for larger K, so a
// run takes about as long.
PairTiming ns_per_tangent(const Model& model, int K, int repeats) {
  Dynamics dyn(model);
  const int n = model.state_size(), cols = K > 0 ? K : n;
  const auto states = random_vectors(n, 64, 7);
  const std::vector<double> V = random_vectors(n * cols, 1, 8)[0];
  std::vector<double> dx(n), dV(static_cast<std::size_t>(n) * cols);
  const auto plain = [&](int i) {
    dyn(states[i & 63], dx, 0.001 * i);
    return dx[n - 1];
  };
  const auto tangent = [&](int i) {
    if (K > 0) {
      dyn.tangent(states[i & 63].data(), 0.001 * i, V.data(), K, dx.data(), dV.data());
    } else {
      dyn.jacobian(states[i & 63].data(), 0.001 * i, dV.data(), dx.data());
    }
    return dx[n - 1] + dV.back();
  };
  return ns_per_call_pair(repeats, std::max(4000, 200000 / (1 + cols)), plain, tangent);
}

void run_rhs(const BenchOptions& o) {
  struct Row {
    int links;
    std::string kinematics;
    bool closed_form;
    int tangents;      // K; 0 for the plain evaluation
    bool jacobian;     // the full Jacobian (K = 4N through Dynamics::jacobian)
    double ns;
    double ratio;      // to the plain evaluation of the same model, timed in turn with it
  };
  std::vector<Row> plain, tangent;
  std::vector<Model> models;
  for (int links : {1, 2, 5}) {
    for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
      models.push_back(Model::compile(paper_chain(links, kin)));
      if (links == 1 && kin == Kinematics::gimbal) {
        ModelSpec general = paper_chain(1, kin);
        general.dynamics = "general";
        models.push_back(Model::compile(general));
      }
    }
  }
  // The plain rows first, all together, as they were timed before there were tangent rows.
  for (const Model& model : models) {
    plain.push_back({model.links(), std::string(model.joint->name), model.closed_form(), 0, false,
                     ns_per_eval(model, o.repeats), 1.0});
  }
  for (const Model& model : models) {
    const int n = model.state_size();
    for (int K : {1, 2, n, 0}) {
      const PairTiming t = ns_per_tangent(model, K, o.repeats);
      tangent.push_back({model.links(), std::string(model.joint->name), model.closed_form(), K > 0 ? K : n, K == 0,
                         t.b_ns, t.ratio});
    }
  }
  std::printf("right-hand side q, q' -> q'' (thread CPU time, median of %d runs of 200000 evaluations)\n", o.repeats);
  std::printf("%6s  %-9s %-12s %12s\n", "links", "kinematics", "formulation", "ns/eval");
  for (const auto& r : plain) {
    std::printf("%6d  %-9s %-12s %12.1f\n", r.links, r.kinematics.c_str(), r.closed_form ? "closed form" : "general", r.ns);
  }
  std::printf("\ntangent dynamics x, V -> F, J V for K tangent vectors (thread CPU time, median of %d runs);\n"
              "x plain: median ratio to plain evaluations timed in turn with it, against 1 + K for K extra\n"
              "trajectories; J: Dynamics::jacobian\n",
              o.repeats);
  std::printf("%6s  %-9s %-12s %4s %12s %8s %6s\n", "links", "kinematics", "formulation", "K", "ns/eval", "x plain", "1 + K");
  for (const auto& r : tangent) {
    char k[16];
    std::snprintf(k, sizeof k, r.jacobian ? "J" : "%d", r.tangents);
    std::printf("%6d  %-9s %-12s %4s %12.1f %8.2f %6d\n", r.links, r.kinematics.c_str(),
                r.closed_form ? "closed form" : "general", k, r.ns, r.ratio, 1 + r.tangents);
  }
  if (!o.json.empty()) {
    io::AtomicFile f(o.json);
    f.stream() << "[\n";
    std::vector<Row> rows = plain;
    rows.insert(rows.end(), tangent.begin(), tangent.end());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      char buf[300];
      std::snprintf(buf, sizeof buf,
                    "  {\"links\": %d, \"kinematics\": \"%s\", \"formulation\": \"%s\", \"tangents\": %d, "
                    "\"jacobian\": %s, \"ns_per_eval\": %.2f, \"ratio_to_plain\": %.3f}%s\n",
                    r.links, r.kinematics.c_str(), r.closed_form ? "closed_form" : "general", r.tangents,
                    r.jacobian ? "true" : "false", r.ns, r.ratio, i + 1 < rows.size() ? "," : "");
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

// --- maps -----------------------------------------------------------------------------------

// The angle columns (the first dofs state columns) of a run's Poincare points.
AngleMap angle_map(const MapPoints& p, int dofs) {
  AngleMap m;
  m.dims = dofs;
  for (std::int64_t i = 0; i < p.count(); ++i) {
    const auto row = p.row(i);
    m.n.push_back(static_cast<std::int64_t>(row[0]));
    m.angles.insert(m.angles.end(), row.begin() + 2, row.begin() + 2 + dofs);
  }
  return m;
}

// Index of an angle column by name, or -1.
int angle_column(const Model& model, const std::string& name) {
  const auto names = model.state_names();
  for (int c = 0; c < model.dofs(); ++c) if (names[static_cast<std::size_t>(c)] == name) return c;
  return -1;
}

// The plane of the density histogram: --plane X,Y; else the x, y of the scene's first sheet or
// poincare plot when they are angles; else the last link's (theta, phi).
std::pair<int, int> density_plane(const SceneSpec& spec, const Model& model, const std::string& plane) {
  if (!plane.empty()) {
    const auto comma = plane.find(',');
    const int x = comma == std::string::npos ? -1 : angle_column(model, plane.substr(0, comma));
    const int y = comma == std::string::npos ? -1 : angle_column(model, plane.substr(comma + 1));
    if (x < 0 || y < 0) {
      std::string names;
      for (int c = 0; c < model.dofs(); ++c) names += (c ? ", " : "") + model.state_names()[static_cast<std::size_t>(c)];
      throw std::runtime_error("--plane " + plane + ": expected two angle columns X,Y out of " + names);
    }
    return {x, y};
  }
  for (const auto& out : spec.outputs) {
    const auto plot = out.table["plot"].value<std::string>();
    if (out.kind != "sheet" && plot != "poincare") continue;
    const int x = angle_column(model, out.table["x"].value_or(std::string()));
    const int y = angle_column(model, out.table["y"].value_or(std::string()));
    if (x >= 0 && y >= 0) return {x, y};
  }
  return {model.dofs() - 1, model.dofs() - 2};
}

// The scene's Poincare map(s) at its tolerance against rtol/F, atol/F with the same method.
void run_maps(const BenchOptions& o) {
  if (!(o.tighten > 1)) throw std::runtime_error("--tighten must be greater than 1");
  const SceneSpec spec = load_scene(o.scene, o.overrides);
  print_warnings(spec, o.quiet);
  if (!spec.poincare) throw std::runtime_error(o.scene + ": --maps compares Poincare maps: add a [poincare] table");
  const Model model = Model::compile(spec.model);
  // The tight scene is the same scene with two more overrides, so that sweep values apply to it
  // too; replica j is the tight one with the tolerance j x 0.1% tighter still: another run of it.
  const double tight_rtol = spec.integrator.rtol / o.tighten, tight_atol = spec.integrator.atol / o.tighten;
  auto with_tolerance = [&](double rtol, double atol) {
    std::vector<std::string> overrides = o.overrides;
    overrides.push_back("integrator.rtol=" + format_number(rtol));
    overrides.push_back("integrator.atol=" + format_number(atol));
    return load_scene(o.scene, overrides);
  };
  std::vector<SceneSpec> scenes{spec, with_tolerance(tight_rtol, tight_atol)};
  for (int j = 1; j <= o.replicas; ++j) scenes.push_back(with_tolerance(tight_rtol * (1 - 1e-3 * j), tight_atol * (1 - 1e-3 * j)));
  const std::string method = resolve_method(model, spec.integrator.method);
  const int threads = o.threads;  // 0: balanced over all cores (run_parallel)
  MapCompareOptions opt;
  std::tie(opt.plane_x, opt.plane_y) = density_plane(spec, model, o.plane);
  opt.bins = o.bins;

  // runs[s][v]: scene s (loose, tight, replicas) at sweep value v.
  const bool show = !o.quiet && isatty_stderr();
  std::vector<std::vector<SweepResult>> runs(scenes.size());
  const char* labels[] = {"loose", "tight", "replica"};
  if (spec.sweep) {
    for (std::size_t k = 0; k < scenes.size(); ++k) {
      runs[k] = run_sweep(scenes[k], threads, {}, [&](std::size_t done, std::size_t total) {
        if (show) std::fprintf(stderr, "\rcardan: maps %s %zu/%zu values", labels[std::min<std::size_t>(k, 2)], done, total);
      });
      if (show) std::fprintf(stderr, "\n");
    }
  } else {
    for (auto& r : runs) r.resize(1);
    run_parallel(scenes.size(), threads, [&](std::size_t k) {
      try {
        runs[k][0].points = poincare_points(scenes[k]);
      } catch (const std::exception& e) {
        runs[k][0].error = e.what();
      }
    });
  }
  std::vector<SweepResult>& loose_runs = runs[0];
  std::vector<SweepResult>& tight_runs = runs[1];

  struct Row {
    SweepResult* loose;
    SweepResult* tight;
    MapComparison c;
  };
  std::vector<Row> rows;
  int disagree = 0, inconclusive = 0;
  for (std::size_t i = 0; i < loose_runs.size(); ++i) {
    Row r{&loose_runs[i], &tight_runs[i], {}};
    if (!r.loose->error.empty() || !r.tight->error.empty()) {
      r.c.verdict = MapVerdict::disagree;
      r.c.reason = "run stopped: " + (r.loose->error.empty() ? "tight: " + r.tight->error : r.loose->error);
    } else {
      const AngleMap tight_map = angle_map(r.tight->points, model.dofs());
      r.c = compare_maps(angle_map(r.loose->points, model.dofs()), tight_map, opt);
      std::vector<MapComparison> replicas;
      for (std::size_t k = 2; k < runs.size(); ++k) {
        if (runs[k][i].error.empty()) replicas.push_back(compare_maps(angle_map(runs[k][i].points, model.dofs()), tight_map, opt));
      }
      if (!replicas.empty()) judge_with_replicas(r.c, replicas, opt);
    }
    disagree += r.c.verdict == MapVerdict::disagree;
    inconclusive += r.c.verdict == MapVerdict::inconclusive;
    rows.push_back(std::move(r));
  }

  const auto names = model.state_names();
  std::string angles;
  for (int c = 0; c < model.dofs(); ++c) angles += (c ? ", " : "") + names[static_cast<std::size_t>(c)];
  std::printf("maps of %s (%s %s, points n = %lld .. %lld), %s at rtol %.3g atol %.3g against %g times tighter "
              "(rtol %.3g atol %.3g)\n",
              spec.name.c_str(), spec.poincare->kind.c_str(), spec.poincare->kind == "strobe" ? "every period" : "crossings",
              static_cast<long long>(spec.poincare->transient), static_cast<long long>(spec.poincare->periods - 1),
              method.c_str(), spec.integrator.rtol, spec.integrator.atol, o.tighten, tight_rtol, tight_atol);
  std::printf("  point by point: largest angle difference over the points both maps have; first n where it exceeds %.0e rad;\n"
              "    growth: decorr if the largest difference exceeds a tenth of the region (chaos, or a phase drift that\n"
              "    large), else p in D(n) ~ n^p, D(n) the\n"
              "    largest difference up to n, from the middle point to the last (regular orbit: slow phase drift)\n"
              "  region: bounding boxes in %s; largest bound difference, rad and %% of the union extent (floor: the\n"
              "    tight map's first half against its second half)\n"
              "  density: total-variation distance of %dx%d histograms in (%s, %s) over the union box; floor: the same\n"
              "    statistic for the tight map's even/odd points and its first/second halves, the larger one used\n"
              "  verdict: regular-agree if every point agrees to %.0e rad; else chaotic-agree if box %% <= %.0f (or\n"
              "    <= %.1f x its floor, when larger) and TV <= %.1f x its floor; else inconclusive if a replica (the\n"
              "    tight run again at its tolerance less j x 0.1%%) differs from the tight map as much (TV rep, box rep:\n"
              "    the largest over the replicas);\n"
              "    else DISAGREE\n",
              opt.point_tolerance, angles.c_str(), opt.bins, opt.bins, names[static_cast<std::size_t>(opt.plane_x)].c_str(),
              names[static_cast<std::size_t>(opt.plane_y)].c_str(), opt.point_tolerance, 100 * opt.box_tolerance,
              opt.noise_factor, opt.noise_factor);
  if (spec.sweep) std::printf("  value: %s\n", spec.sweep->key.c_str());
  std::printf("%8s %7s %10s %9s %7s %10s %6s %6s %6s %7s %7s %7s %7s %11s %11s  %s\n", "value", "points", "max diff",
              "first n", "growth", "box diff", "box %", "floor", "rep", "TV", "evenodd", "halves", "TV rep", "rhs loose", "rhs tight",
              "verdict");
  for (const auto& r : rows) {
    const auto& c = r.c;
    const std::string value = spec.sweep ? format_number(r.loose->value) : std::string("-");
    const std::string first = c.first_exceed < 0 ? std::string("never") : std::to_string(c.first_exceed);
    char rep_box[16] = "-", rep_tv[16] = "-";
    if (c.replicas > 0) {
      std::snprintf(rep_box, sizeof rep_box, "%.2f", 100 * c.replica_box_rel);
      std::snprintf(rep_tv, sizeof rep_tv, "%.4f", c.replica_tv);
    }
    char growth[16];
    if (c.decorrelated) std::snprintf(growth, sizeof growth, "decorr");
    else std::snprintf(growth, sizeof growth, "n^%.1f", c.growth_exponent);
    std::printf("%8s %7lld %10.2e %9s %7s %10.2e %6.2f %6.2f %6s %7.4f %7.4f %7.4f %7s %11lld %11lld  %s\n", value.c_str(),
                static_cast<long long>(c.points), c.max_point_diff, first.c_str(), growth, c.box_diff, 100 * c.box_rel,
                100 * c.box_noise_rel, rep_box, c.tv, c.tv_noise_parity, c.tv_noise_halves, rep_tv,
                static_cast<long long>(r.loose->points.stats.rhs_evals),
                static_cast<long long>(r.tight->points.stats.rhs_evals), std::string(verdict_name(c.verdict)).c_str());
  }
  for (const auto& r : rows) {
    std::printf("  %s: %s\n", spec.sweep ? format_number(r.loose->value).c_str() : spec.name.c_str(), r.c.reason.c_str());
  }
  std::printf("%zu map(s): %zu agree, %d disagree, %d inconclusive\n", rows.size(),
              rows.size() - static_cast<std::size_t>(disagree + inconclusive), disagree, inconclusive);

  if (!o.json.empty()) {
    auto number = [](double v) {
      if (!std::isfinite(v)) return std::string("null");
      char b[40];
      std::snprintf(b, sizeof b, "%.6g", v);
      return std::string(b);
    };
    io::AtomicFile f(o.json);
    f.stream() << "[\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      const auto& c = r.c;
      f.stream() << "  {\"key\": " << (spec.sweep ? json_string(spec.sweep->key) : "null")
                 << ", \"value\": " << (spec.sweep ? format_number(r.loose->value) : "null")
                 << ", \"method\": " << json_string(method) << ", \"rtol\": " << number(spec.integrator.rtol)
                 << ", \"atol\": " << number(spec.integrator.atol) << ", \"tight_rtol\": " << number(tight_rtol)
                 << ", \"tight_atol\": " << number(tight_atol) << ", \"points\": " << c.points
                 << ", \"points_tight\": " << c.points_b << ", \"max_point_diff\": " << number(c.max_point_diff)
                 << ", \"first_exceed\": " << (c.first_exceed < 0 ? "null" : std::to_string(c.first_exceed))
                 << ", \"decorrelated\": " << (c.decorrelated ? "true" : "false")
                 << ", \"growth_exponent\": " << number(c.growth_exponent)
                 << ", \"box_diff\": " << number(c.box_diff) << ", \"box_rel\": " << number(c.box_rel)
                 << ", \"box_noise_rel\": " << number(c.box_noise_rel) << ", \"tv\": " << number(c.tv)
                 << ", \"tv_noise\": " << number(c.tv_noise) << ", \"tv_noise_parity\": " << number(c.tv_noise_parity)
                 << ", \"tv_noise_halves\": " << number(c.tv_noise_halves)
                 << ", \"replicas\": " << c.replicas << ", \"replica_tv\": " << (c.replicas ? number(c.replica_tv) : "null")
                 << ", \"replica_box_rel\": " << (c.replicas ? number(c.replica_box_rel) : "null")
                 << ", \"rhs_evals\": " << r.loose->points.stats.rhs_evals
                 << ", \"rhs_evals_tight\": " << r.tight->points.stats.rhs_evals
                 << ", \"verdict\": " << json_string(std::string(verdict_name(c.verdict)))
                 << ", \"reason\": " << json_string(c.reason) << "}" << (i + 1 < rows.size() ? "," : "") << "\n";
    }
    f.stream() << "]\n";
    f.commit();
  }
  if (disagree) throw Exit{1};
  if (inconclusive) throw Exit{2};
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure the cost of the dynamics, or speed against error of the integrators");
  cmd->footer(
      "Examples:\n"
      "  cardan bench --rhs --json out/rhs.json\n"
      "  cardan bench scenes/double.toml --methods dopri5,fehlberg78 --tolerances 1e-8,1e-10 --json out/wp.json\n"
      "  cardan bench scenes/double.toml --plot out/double/workprecision.png\n"
      "  cardan bench scenes/kseries.toml --maps --set poincare.periods=4000 --json out/kseries/maps.json\n"
      "--maps exits with status 1 if any map disagrees with its tighter twin, 2 if none does but some are\n"
      "inconclusive (a rerun at the tight tolerance differs as much: run longer).");
  cmd->add_option("scene", o->scene, "Scene to run (work-precision mode)")->check(CLI::ExistingFile);
  cmd->add_flag("--rhs", o->rhs,
                "Time one right-hand-side evaluation, and one tangent evaluation (F, J V), for 1, 2 and 5 links");
  cmd->add_option("--methods", o->methods, "Methods to compare (default: all)")->delimiter(',');
  cmd->add_option("--tolerances", o->tolerances, "rtol = atol values for adaptive methods")->delimiter(',');
  cmd->add_option("--dts", o->dts, "Step sizes for fixed-step methods, s")->delimiter(',');
  cmd->add_option("--repeats", o->repeats, "Runs per point; the minimum time is kept")->check(CLI::PositiveNumber);
  cmd->add_option("--json", o->json, "Write the results as JSON");
  cmd->add_option("--csv", o->csv, "Write the results as CSV");
  cmd->add_option("--plot", o->plot, "Draw the work-precision plot (error against time and evaluations) as PNG");
  cmd->add_option("--set", o->overrides, "Override a scene value: KEY=VALUE");
  cmd->add_flag("--maps", o->maps, "Check the scene's Poincare map(s) against maps at a tighter tolerance");
  cmd->add_option("--tighten", o->tighten, "--maps: divide rtol and atol by this (default 100)");
  cmd->add_option("--replicas", o->replicas,
                  "--maps: reruns at the tight tolerance (nudged by 0.1% each) that tell run-to-run scatter from "
                  "tolerance error (default 1; 0 skips)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", o->threads, "--maps: worker threads for a sweep (default: all cores)");
  cmd->add_option("--bins", o->bins, "--maps: histogram bins per axis (default 16)")->check(CLI::PositiveNumber);
  cmd->add_option("--plane", o->plane, "--maps: the two angle columns X,Y of the density histogram (default: the sheet's)");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress or warnings");
  cmd->callback([o] {
    if (o->rhs) return run_rhs(*o);
    if (o->maps) {
      if (o->scene.empty()) throw std::runtime_error("bench --maps: give a SCENE with a [poincare] table");
      return run_maps(*o);
    }
    if (o->scene.empty()) throw std::runtime_error("bench: give a SCENE for work-precision, or --rhs");
    run_workprecision(*o);
  });
}

}  // namespace cardan::app
