// `cardan bench --lyapunov [SCENE]`: what the chaos indicators cost against the plain orbit at the
// same tolerance, in thread CPU time (these machines are shared), each a median over --repeats
// rounds that time every item in turn, the ratios as medians of the per-round ratios:
//   plain      the orbit over P drive periods, stopping at every period end (as the indicators do);
//   largest    the largest exponent over the same P periods: Benettin with one tangent vector and
//              MEGNO's quadratures beside it (chaos::lyapunov_spectrum, K = 1); target <= 3 x plain;
//   two        the largest exponent from two trajectories (chaos::largest_two_trajectory);
//   cell       MEGNO over C periods (chaos::megno, what one scan cell costs; its ratio is to the
//              plain orbit over C periods), and the 64 x 64 scan on 2 cores it implies (target:
//              5 minutes, so <= 0.15 s a cell on a core).
// Default scene: the paper's double link, k = 35.005, from a chaotic start (phi = (0.2, -0.1),
// theta = (0.1, 0.3); scenes/kseries.toml started there until the k-series plane was scanned), at
// scenes/double.toml's rtol = atol = 1e-10; P = 1000, C = 200.
#include <cstdio>

#include "app/bench.hpp"
#include "chaos/lyapunov.hpp"
#include "chaos/megno.hpp"
#include "integrate/poincare.hpp"
#include "io/json.hpp"
#include "io/system.hpp"
#include "scene/canonical.hpp"
#include "scene/scene.hpp"

namespace cardan::app {

namespace {

constexpr const char* kPaperDouble = R"(
[scene]
name = "paper_double"
[model]
omega = 0.5
[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005
[[model.link]]
mass = 1.0
length = 20.0
com = 10.0
inertia = [0.005, 0.005, 33.0]
stiffness = 35.005
[initial]
phi = [0.2, -0.1]
theta = [0.1, 0.3]
[integrator]
rtol = 1e-10
atol = 1e-10
)";

struct Item {
  const char* name;
  std::vector<double> seconds, ratios;   // per round; ratio to the plain run of the round
  std::int64_t evaluations = 0;
};

}  // namespace

void run_lyapunov_bench(const BenchOptions& o) {
  const SceneSpec spec = o.scene.scene.empty() ? parse_scene(kPaperDouble, "<paper double link>", o.scene.overrides)
                                               : load(o.scene);
  const Model model = Model::compile(spec.model);
  const std::vector<double> x0 = initial_state(model, spec.initial);
  const double T = drive_period(model);
  const std::int64_t P = o.periods, C = o.cell_periods;
  const std::function<double(std::int64_t)> period_end = [&](std::int64_t i) { return static_cast<double>(i + 1) * T; };

  Item plain{"plain", {}, {}}, largest{"largest", {}, {}}, two{"two", {}, {}}, cell{"cell", {}, {}};
  double exponent = 0, exponent_two = 0, megno = 0;
  auto timed = [](Item& item, auto&& run) {
    const double t0 = io::thread_cpu_seconds();
    item.evaluations = run();
    item.seconds.push_back(io::thread_cpu_seconds() - t0);
  };
  const bool show = show_progress(o.scene.quiet);
  for (int r = 0; r < o.repeats; ++r) {
    if (show) std::fprintf(stderr, "\rcardan: bench --lyapunov: round %d/%d", r + 1, o.repeats);
    timed(plain, [&] { return integrate_at(model, spec.integrator, x0, 0.0, P, period_end, [](double, std::span<const double>) {}).rhs_evals; });
    timed(largest, [&] {
      const chaos::Spectrum s = chaos::lyapunov_spectrum(model, spec.integrator, x0, 1, P, 0);
      exponent = s.exponents[0];
      return s.evaluations;
    });
    timed(two, [&] {
      const chaos::TwoTrajectory t = chaos::largest_two_trajectory(model, spec.integrator, x0, P, 0);
      exponent_two = t.largest;
      return t.evaluations;
    });
    timed(cell, [&] {
      const chaos::Megno m = chaos::megno(model, spec.integrator, x0, C, 0);
      megno = m.mean;
      return m.evaluations;
    });
    // The cell against the plain orbit of its own length.
    for (Item* item : {&plain, &largest, &two}) item->ratios.push_back(item->seconds.back() / plain.seconds.back());
    cell.ratios.push_back(cell.seconds.back() / (plain.seconds.back() * static_cast<double>(C) / static_cast<double>(P)));
  }
  if (show) std::fputc('\n', stderr);

  const double cell_s = median(cell.seconds);
  const double scan_minutes = 64.0 * 64.0 * cell_s / 2 / 60;
  std::printf("chaos indicators against the plain orbit (%s, rtol %g, atol %g; thread CPU time, median of %d rounds)\n",
              spec.name.c_str(), spec.integrator.rtol, spec.integrator.atol, o.repeats);
  std::printf("%-50s %10s %12s %8s\n", "", "s", "evaluations", "x plain");
  auto row = [](const char* what, const Item& item) {
    std::printf("%-50s %10.3f %12lld %8.2f\n", what, median(item.seconds), static_cast<long long>(item.evaluations),
                median(item.ratios));
  };
  char what[4][64];
  std::snprintf(what[0], sizeof what[0], "plain orbit, %lld periods", static_cast<long long>(P));
  std::snprintf(what[1], sizeof what[1], "largest exponent (tangent + MEGNO), %lld periods", static_cast<long long>(P));
  std::snprintf(what[2], sizeof what[2], "largest exponent, two trajectories, %lld", static_cast<long long>(P));
  std::snprintf(what[3], sizeof what[3], "MEGNO, one scan cell of %lld periods", static_cast<long long>(C));
  row(what[0], plain);
  row(what[1], largest);
  row(what[2], two);
  row(what[3], cell);
  std::printf("largest exponent %.6g 1/s (two trajectories %.6g 1/s); cell <Y> %.4g\n", exponent, exponent_two, megno);
  std::printf("a 64 x 64 scan of such cells on 2 cores: %.1f min (target 5 min: %.3f s a cell, target <= 0.15 s)\n",
              scan_minutes, cell_s);
  if (!o.json.empty()) {
    io::Json doc;
    io::Provenance p = scene_provenance(spec);
    p.set("benchmark", "lyapunov");
    doc["periods"] = P;
    doc["cell_periods"] = C;
    doc["repeats"] = o.repeats;
    for (const Item* item : {&plain, &largest, &two, &cell})
      doc[item->name] = {{"seconds", median(item->seconds)},
                         {"evaluations", item->evaluations},
                         {"ratio_to_plain", median(item->ratios)}};
    doc["largest_exponent"] = io::json_number(exponent);
    doc["largest_exponent_two_trajectory"] = io::json_number(exponent_two);
    doc["scan_64x64_minutes_on_2_cores"] = scan_minutes;
    doc["provenance"] = io::to_json(p);
    io::write_json(o.json, doc);
  }
}

}  // namespace cardan::app
