// `cardan bench --rhs`: thread-CPU time of one right-hand-side evaluation q, q' -> q'' of the
// paper's chain for 1, 2 and 5 links, both kinematics, the closed form too (medians of repeats).
#include <algorithm>
#include <cstdio>
#include <random>

#include "app/bench.hpp"
#include "io/json.hpp"
#include "io/provenance.hpp"
#include "io/system.hpp"
#include "io/version.hpp"
#include "model/dynamics.hpp"

namespace cardan::app {

namespace {

ModelSpec paper_chain(int links, Kinematics kin) {
  ModelSpec spec;
  spec.kinematics = kin;
  spec.omega = 0.5;
  for (int i = 0; i < links; ++i) spec.links.push_back(LinkSpec{1.0, 20.0, 10.0, {0.005, 0.005, 33.0}, false, 35.005, 0.0, 0.1});
  return spec;
}

// Median over repeats of the thread CPU time per evaluation, cycling through 64 random states.
double ns_per_eval(const Model& model, int repeats) {
  Dynamics dyn(model);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = model.state_size();
  std::vector<std::vector<double>> states(64, std::vector<double>(n));
  for (auto& s : states)
    for (auto& v : s) v = u(rng);
  std::vector<double> dx(n);
  double sink = 0;
  std::vector<double> samples;
  const int evals = 200000;
  for (int r = 0; r < repeats + 1; ++r) {
    const double t0 = io::thread_cpu_seconds();
    for (int i = 0; i < evals; ++i) {
      const auto& x = states[i & 63];
      dyn(x, dx, 0.001 * i);
      sink += dx[n - 1];
    }
    const double ns = (io::thread_cpu_seconds() - t0) * 1e9 / evals;
    if (r > 0) samples.push_back(ns);  // the first pass warms caches and clocks
  }
  if (sink == 42.0) std::fprintf(stderr, " ");  // keeps the loop from being optimised away
  return median(samples);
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
    Kinematics kinematics;
    bool closed_form;
    double ns;
  };
  std::vector<Row> rows;
  for (int links : {1, 2, 5}) {
    for (Kinematics kin : {Kinematics::gimbal, Kinematics::hooke}) {
      const Model model = Model::compile(paper_chain(links, kin));
      rows.push_back({links, kin, model.closed_form(), ns_per_eval(model, o.repeats)});
      if (links == 1 && kin == Kinematics::gimbal) {
        ModelSpec general = paper_chain(1, kin);
        general.dynamics = DynamicsForm::general;
        rows.push_back({1, kin, false, ns_per_eval(Model::compile(general), o.repeats)});
      }
    }
  }
  std::printf("right-hand side q, q' -> q'' (thread CPU time, median of %d runs of 200000 evaluations; load average %.2f)\n",
              o.repeats, io::load_average());
  std::printf("%6s  %-9s %-12s %12s\n", "links", "kinematics", "formulation", "ns/eval");
  for (const auto& r : rows)
    std::printf("%6d  %-9s %-12s %12.1f\n", r.links, std::string(name_of(r.kinematics, kinematics_names)).c_str(),
                r.closed_form ? "closed form" : "general", r.ns);
  if (!o.json.empty()) {
    io::Json doc;
    io::Provenance p;
    p.version = io::version();
    p.set("benchmark", "rhs");
    doc["provenance"] = io::to_json(p);
    doc["results"] = io::Json::array();
    for (const auto& r : rows)
      doc["results"].push_back({{"links", r.links},
                                {"kinematics", std::string(name_of(r.kinematics, kinematics_names))},
                                {"formulation", r.closed_form ? "closed_form" : "general"},
                                {"ns_per_eval", r.ns}});
    io::write_json(o.json, doc);
  }
}

}  // namespace cardan::app
