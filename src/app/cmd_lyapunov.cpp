// `cardan lyapunov`: the Lyapunov exponents of a scene's orbit (Benettin's method,
// chaos/lyapunov.hpp), the largest again from two nearby trajectories, and MEGNO's <Y> of the first
// tangent vector on the way; a JSON file, a summary on stdout, and with --plot the running
// exponents against time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/commands.hpp"
#include "chaos/lyapunov.hpp"
#if CARDAN_WITH_GL
#include "output/figure_file.hpp"
#include "plot/figure.hpp"
#endif
#include "io/atomic_file.hpp"
#include "io/json.hpp"
#include "scene/canonical.hpp"

namespace cardan::app {

namespace {

struct LyapunovOptions {
  SceneArgs scene;
  int exponents = 1;
  std::int64_t periods = 1000;
  std::int64_t transient = 0;
  std::string json, plot;
};

#if CARDAN_WITH_GL
// The running exponents lambda_i(t) against t, one line each, the two-trajectory lambda_1 dashed
// over them, and 0. The first tenth of the run (where the averages still swing by far more than
// their final values) is drawn but left out of the vertical limits.
plot::Figure running_figure(const SceneSpec& spec, const chaos::Spectrum& s, const chaos::TwoTrajectory& two,
                            std::int64_t transient) {
  plot::Figure f;
  f.width = 1800;
  f.height = 1100;
  f.dpi = 300;
  f.font_size = 7;
  f.label_size = 8;
  f.title_size = 8;
  f.figure_title_size = 9;
  f.title = "Lyapunov exponents: " + spec.name + ", " + std::to_string(s.periods) + " periods after " +
            std::to_string(transient);
  plot::Panel panel;
  panel.x.label = "t";
  panel.x.unit = "s";
  panel.y.label = "\\lambda";
  panel.y.unit = "1/s";
  const std::size_t K = s.exponents.size(), first = s.running.size() / 10;
  double lo = 0, hi = 0;
  for (std::size_t i = 0; i < K; ++i) {
    plot::Series line;
    line.name = "\\lambda_" + std::to_string(i + 1);
    line.width = 0.8;
    for (std::size_t r = 0; r < s.running.size(); ++r) {
      const double v = s.running[r][i + 1];
      line.x.push_back(s.running[r][0]);
      line.y.push_back(v);
      if (r >= first) lo = std::min(lo, v), hi = std::max(hi, v);
    }
    panel.series.push_back(std::move(line));
  }
  plot::Series pair;
  pair.name = "\\lambda_1, two trajectories";
  pair.auto_color = false;
  pair.color = {0.35, 0.35, 0.35, 1};
  pair.width = 0.8;
  pair.dash = {4, 2};
  for (std::size_t r = 0; r < two.running.size(); ++r) {
    pair.x.push_back(s.running[r][0]);
    pair.y.push_back(two.running[r]);
    if (r >= first) lo = std::min(lo, two.running[r]), hi = std::max(hi, two.running[r]);
  }
  panel.series.push_back(std::move(pair));
  plot::Series zero;
  zero.x = {s.running.front()[0], s.running.back()[0]};
  zero.y = {0.0, 0.0};
  zero.auto_color = false;
  zero.color = {0.6, 0.6, 0.6, 1};
  zero.width = 0.5;
  zero.dash = {1, 1.5};
  panel.series.push_back(std::move(zero));
  const double pad = 0.08 * std::max(hi - lo, 1e-12);
  panel.y.min = lo - pad;
  panel.y.max = hi + pad;
  panel.legend.show = K <= 8;
  f.panels.push_back(std::move(panel));
  return f;
}

#endif


void run_lyapunov(const LyapunovOptions& o) {
  if (o.periods < 1) throw UsageError("--periods " + std::to_string(o.periods) + ": count at least 1 drive period");
  if (o.transient < 0) throw UsageError("--transient " + std::to_string(o.transient) + ": must be >= 0");
  const SceneSpec spec = load(o.scene);
  const Model model = Model::compile(spec.model);
  const int n = model.state_size();
  if (o.exponents < 1 || o.exponents > n)
    throw UsageError("--exponents " + std::to_string(o.exponents) + ": a chain of " + std::to_string(model.links()) +
                     " link(s) has 1 .. " + std::to_string(n) + " exponents (4 per link)");
  if (model.omega == 0.0)
    throw std::runtime_error(spec.file.string() + ": model.omega is 0: the exponents are counted in drive periods 2 pi / |omega|");
  check_plot_path(o.plot);
  const std::filesystem::path json_path =
      o.json.empty() ? std::filesystem::path("out") / spec.name / "lyapunov.json" : std::filesystem::path(o.json);
  io::AtomicFile json(json_path);   // first: a folder that cannot be written stops the run before it starts

  const bool show = show_progress(o.scene.quiet);
  auto progress = [&](const char* what) {
    return [show, what](std::int64_t done, std::int64_t total) {
      if (show && (done % 10 == 0 || done == total))
        std::fprintf(stderr, "\rcardan: lyapunov: %s: period %lld/%lld", what, static_cast<long long>(done),
                     static_cast<long long>(total));
    };
  };
  const std::vector<double> x0 = initial_state(model, spec.initial);
  const auto start = std::chrono::steady_clock::now();
  const chaos::Spectrum s =
      chaos::lyapunov_spectrum(model, spec.integrator, x0, o.exponents, o.periods, o.transient, progress("exponents"));
  if (show) std::fputc('\n', stderr);
  const chaos::TwoTrajectory two =
      chaos::largest_two_trajectory(model, spec.integrator, x0, o.periods, o.transient, 1e-8, progress("two trajectories"));
  if (show) std::fputc('\n', stderr);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  io::Provenance provenance = scene_provenance(spec);
  provenance.set("command", "lyapunov");
  provenance.set("exponents", std::to_string(o.exponents));
  provenance.set("periods", std::to_string(o.periods));
  provenance.set("transient", std::to_string(o.transient));
  io::Json doc;
  io::Json exponents = io::Json::array();
  for (double l : s.exponents) exponents.push_back(io::json_number(l));
  doc["exponents"] = exponents;
  doc["largest"] = io::json_number(s.exponents.front());
  doc["largest_two_trajectory"] = io::json_number(two.largest);
  doc["time"] = io::json_number(s.time);
  doc["periods"] = s.periods;
  doc["unit"] = "1/s";
  io::Json running = io::Json::array();
  for (const auto& row : s.running) {
    io::Json r = io::Json::array();
    for (double v : row) r.push_back(io::json_number(v));
    running.push_back(std::move(r));
  }
  doc["running"] = std::move(running);
  doc["megno"] = io::json_number(s.megno);
  doc["provenance"] = io::to_json(provenance);
  json.stream() << io::json_text(doc);
  json.commit();

#if CARDAN_WITH_GL
  if (!o.plot.empty()) output::write_figure_file(o.plot, running_figure(spec, s, two, o.transient), provenance, spec.name + "/lyapunov");
#endif

  if (o.scene.quiet) return;
  std::printf("%s: Lyapunov exponents over %lld drive periods (%.6g s) after %lld, 1/s:\n", spec.name.c_str(),
              static_cast<long long>(s.periods), s.time, static_cast<long long>(o.transient));
  std::printf(" ");
  for (double l : s.exponents) std::printf(" %.6g", l);
  double sum = 0;
  for (double l : s.exponents) sum += l;
  std::printf("\n  largest %.6g (two trajectories %.6g), sum %.3g, MEGNO <Y> %.4g\n", s.exponents.front(), two.largest,
              sum, s.megno);
  std::printf("  %lld + %lld evaluations, %.2f s -> %s%s%s\n", static_cast<long long>(s.evaluations),
              static_cast<long long>(two.evaluations), seconds, json_path.string().c_str(), o.plot.empty() ? "" : ", ",
              o.plot.c_str());
}

}  // namespace

void add_lyapunov_command(CLI::App& app) {
  auto o = std::make_shared<LyapunovOptions>();
  CLI::App* cmd = app.add_subcommand("lyapunov", "Lyapunov exponents of a scene's orbit, and MEGNO");
  cmd->footer(
      "Benettin's method: K tangent vectors of the exact linearised flow, re-orthonormalised (QR) once per\n"
      "drive period T = 2 pi / |omega|; exponents in 1/s over the periods after the transient, in the QR's\n"
      "column order (descending once converged). The largest again from two trajectories 1e-8 apart, and\n"
      "MEGNO <Y> of the first vector (2 regular, growing like lambda t / 2 chaotic). docs/chaos.md has the\n"
      "definitions and checks. JSON: exponents, largest, largest_two_trajectory, time (s), periods, unit,\n"
      "running ([t, lambda_1, ...] per period), megno, provenance.\n"
      "Examples:\n"
      "  cardan lyapunov scenes/kseries.toml --exponents 8 --periods 1000 --plot out/lyapunov/kseries.png\n"
      "  cardan lyapunov scenes/double.toml --set 'model.link[*].stiffness=36' --json out/k36.json");
  add_scene_args(cmd, o->scene);
  cmd->add_option("--exponents", o->exponents, "K: how many exponents, 1 .. 4N (default 1, the largest)");
  cmd->add_option("--periods", o->periods, "Drive periods averaged over (default 1000)");
  cmd->add_option("--transient", o->transient, "Drive periods integrated first and not counted (default 0)");
  cmd->add_option("--json", o->json, "JSON output (default out/<scene>/lyapunov.json)");
  cmd->add_option("--plot", o->plot, "Draw the running exponents against time: PATH.png, .pdf or .svg");
  cmd->callback([o] { run_lyapunov(*o); });
}

}  // namespace cardan::app
