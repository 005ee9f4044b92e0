// `cardan bench --rhs`: thread-CPU time of one right-hand-side evaluation q, q' -> q'' of the
// paper's chain for 1, 2 and 5 links, both kinematics, the closed form too, of the tangent
// dynamics (F, J V) for 1, 2 and 4N tangent vectors and the full Jacobian, and per lane of the
// lane evaluators (model/lane_dynamics.hpp) of widths 1 (the scalar Dynamics, or TangentSystem),
// 2 and 4 for the double link, plain and variational (medians of repeats).
#include <algorithm>
#include <cstdio>
#include <random>

#include "app/bench.hpp"
#include "io/json.hpp"
#include "io/provenance.hpp"
#include "io/system.hpp"
#include "io/version.hpp"
#include "integrate/tangent_system.hpp"
#include "model/dynamics.hpp"
#include "model/lane_dynamics.hpp"

namespace cardan::app {

namespace {

ModelSpec paper_chain(int links, Kinematics kin) {
  ModelSpec spec;
  spec.kinematics = kin;
  spec.omega = 0.5;
  for (int i = 0; i < links; ++i) spec.links.push_back(LinkSpec{1.0, 20.0, 10.0, {0.005, 0.005, 33.0}, false, 35.005, 0.0, 0.1});
  return spec;
}

// Median over repeats of the thread CPU time per call of eval(i), i = 0 .. evals - 1; eval
// returns a number that is summed, so the work is not optimised away.
template <class Eval>
double ns_per_call(int repeats, int evals, Eval&& eval) {
  double sink = 0;
  std::vector<double> samples;
  for (int r = 0; r < repeats + 1; ++r) {
    const double t0 = io::thread_cpu_seconds();
    for (int i = 0; i < evals; ++i) sink += eval(i);
    const double ns = (io::thread_cpu_seconds() - t0) * 1e9 / evals;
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
    double t0 = io::thread_cpu_seconds();
    for (int i = 0; i < evals; ++i) sink += a(i);
    const double a_ns = (io::thread_cpu_seconds() - t0) * 1e9 / evals;
    t0 = io::thread_cpu_seconds();
    for (int i = 0; i < evals; ++i) sink += b(i);
    const double b_ns = (io::thread_cpu_seconds() - t0) * 1e9 / evals;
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

// Lanes: ns per evaluation per lane for each width (1: the scalar Dynamics), timed in turn within
// each repeat on the same 64 random states (W different states and times per call), with the
// median of the per-repeat ratios of the scalar time to each width's.
struct LaneTiming {
  int width;
  double ns_per_lane;
  double speedup;  // scalar ns per evaluation / this width's ns per lane
};
// With `tangent`, the variational system with one tangent vector and MEGNO's quadratures
// running (TangentSystem; its lane evaluator) instead of the plain dynamics.
std::vector<LaneTiming> ns_per_lane(const Model& model, int repeats, bool tangent) {
  std::vector<int> widths{1};
  for (int w : {2, 4})
    if (lanes_available(w)) widths.push_back(w);
  const int n = tangent ? static_cast<int>(tangent_state_size(model, 1)) : model.state_size();
  const auto states = random_vectors(n, 64, 7);
  Dynamics dyn(model);
  const TangentSystem system(model, TangentSpec{1, true, -1.0});
  std::vector<double> dx(n);
  std::vector<std::unique_ptr<LaneDynamics>> lanes(widths.size());
  std::vector<std::vector<double>> packed(widths.size());
  for (std::size_t k = 1; k < widths.size(); ++k) {
    const int w = widths[k];
    lanes[k] = tangent ? make_lane_tangent_dynamics(w, LaneShape::of(model)) : make_lane_dynamics(w, LaneShape::of(model));
    for (int l = 0; l < w; ++l) {
      lanes[k]->set_model(l, model);
      if (tangent) lanes[k]->set_quadratures(l, true, -1.0);
    }
    // 64 groups of w states, lane-minor: group g holds states g, g + 1, ..., g + w - 1 (mod 64).
    packed[k].resize(static_cast<std::size_t>(64 * n * w));
    for (int g = 0; g < 64; ++g)
      for (int l = 0; l < w; ++l)
        for (int i = 0; i < n; ++i) packed[k][static_cast<std::size_t>((g * n + i) * w + l)] = states[(g + l) & 63][i];
  }
  const int evals = tangent ? 100000 : 200000;
  std::vector<std::vector<double>> ns(widths.size()), ratios(widths.size());
  double sink = 0;
  std::vector<double> out(static_cast<std::size_t>(n * kMaxLanes));
  for (int r = 0; r < repeats + 1; ++r) {
    std::vector<double> here(widths.size());
    for (std::size_t k = 0; k < widths.size(); ++k) {
      const int w = widths[k];
      const int calls = evals / w;
      const double t0 = io::thread_cpu_seconds();
      if (w == 1) {
        for (int i = 0; i < calls; ++i) {
          if (tangent) {
            system.rhs(states[i & 63].data(), dx.data(), 0.001 * i);
          } else {
            dyn(states[i & 63], dx, 0.001 * i);
          }
          sink += dx[n - 1];
        }
      } else {
        double t[kMaxLanes];
        LanePivot pivots[kMaxLanes];
        for (int i = 0; i < calls; ++i) {
          for (int l = 0; l < w; ++l) t[l] = 0.001 * (i * w + l);
          lanes[k]->evaluate(&packed[k][static_cast<std::size_t>((i & 63) * n * w)], t, out.data(), pivots);
          sink += out[static_cast<std::size_t>(n * w - 1)];
        }
      }
      here[k] = (io::thread_cpu_seconds() - t0) * 1e9 / (static_cast<double>(calls) * w);
    }
    if (r == 0) continue;  // the first pass warms caches and clocks
    for (std::size_t k = 0; k < widths.size(); ++k) {
      ns[k].push_back(here[k]);
      ratios[k].push_back(here[0] / here[k]);
    }
  }
  if (sink == 42.0) std::fprintf(stderr, " ");
  std::vector<LaneTiming> result;
  for (std::size_t k = 0; k < widths.size(); ++k) result.push_back({widths[k], median(ns[k]), median(ratios[k])});
  return result;
}

}  // namespace

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void run_rhs_bench(const BenchOptions& o) {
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
        general.dynamics = DynamicsForm::general;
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
  std::printf("\nlanes: W trajectories per evaluation, one per vector lane (docs/ensembles.md), the double link;\n"
              "ns per evaluation per lane (thread CPU time, median of %d runs), and the median ratio of the\n"
              "scalar evaluation's time to it (timed in turn); width 1 is the scalar Dynamics (plain) or\n"
              "TangentSystem (tangent: one tangent vector and MEGNO's quadratures, as a MEGNO cell)\n",
              o.repeats);
  std::printf("%-9s %-8s %6s %12s %9s\n", "kinematics", "system", "width", "ns/lane", "speedup");
  struct LaneRow {
    std::string kinematics;
    bool tangent;
    LaneTiming timing;
  };
  std::vector<LaneRow> lane_rows;
  for (bool tangent : {false, true}) {
    for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
      const Model model = Model::compile(paper_chain(2, kin));
      for (const LaneTiming& t : ns_per_lane(model, o.repeats, tangent)) {
        lane_rows.push_back({std::string(model.joint->name), tangent, t});
        std::printf("%-9s %-8s %6d %12.1f %9.2f\n", model.joint->name.data(), tangent ? "tangent" : "plain", t.width,
                    t.ns_per_lane, t.speedup);
      }
    }
  }
  if (!lanes_available(4)) std::printf("(width 4 needs AVX2, which this CPU lacks)\n");
  if (!o.json.empty()) {
    io::Json doc;
    io::Provenance p;
    p.version = io::version();
    p.set("benchmark", "rhs");
    doc["provenance"] = io::to_json(p);
    doc["results"] = io::Json::array();
    std::vector<Row> rows = plain;
    rows.insert(rows.end(), tangent.begin(), tangent.end());
    for (const auto& r : rows)
      doc["results"].push_back({{"links", r.links},
                                {"kinematics", r.kinematics},
                                {"formulation", r.closed_form ? "closed_form" : "general"},
                                {"tangents", r.tangents},
                                {"jacobian", r.jacobian},
                                {"ns_per_eval", r.ns},
                                {"ratio_to_plain", r.ratio}});
    doc["lanes"] = io::Json::array();
    for (const auto& r : lane_rows)
      doc["lanes"].push_back({{"links", 2},
                              {"kinematics", r.kinematics},
                              {"system", r.tangent ? "tangent" : "plain"},
                              {"width", r.timing.width},
                              {"ns_per_lane", r.timing.ns_per_lane},
                              {"speedup", r.timing.speedup}});
    io::write_json(o.json, doc);
  }
}

}  // namespace cardan::app
