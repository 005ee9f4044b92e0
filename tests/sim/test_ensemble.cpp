// Ensembles (integrate/ensemble.hpp) through the runs layer as `cardan sweep` uses them: the sweep
// file's bytes, every record's states, map points and stats, and the errors of values that stop,
// are the same at lane widths 1 (one value at a time, the scalar loop), 2 and 4, for 1-, 2- and
// 3-link chains of both kinematics with and without damping, each explicit pair that runs in
// lanes, sweeps that mix lane shapes and methods, and any thread count. Width 4 runs only on a CPU
// with AVX2 (else a warning says it was skipped; tests/sim/ensemble_cli_test.sh skips then).
// Members that continue in their lane (into another block too) with their own first step.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "helpers.hpp"
#include "integrate/ensemble.hpp"
#include "integrate/time_grid.hpp"
#include "model/lane_dynamics.hpp"
#include "output/sweep_csv.hpp"
#include "scene/scene.hpp"

using namespace cardan;

namespace {

std::vector<int> widths_here() {
  std::vector<int> w{1, 2};
  if (lanes_available(4)) {
    w.push_back(4);
  } else {
    WARN("this CPU has no AVX2: lane width 4 is skipped");
  }
  return w;
}

// A chain of `links` links (the first two as in the paper's scale, smaller ones below), its map,
// a trajectory grid, and a sweep of 6 values (more than a block of 4, so lanes are refilled and
// idle at the end).
std::string chain_scene(int links, const std::string& kinematics, double damping, const std::string& method,
                        const std::string& key = "model.link[*].stiffness",
                        const std::string& values = "[0.8, 1.0, 1.3, 1.7, 2.2, 3.0]") {
  std::ostringstream s;
  s << "[model]\nkinematics = \"" << kinematics << "\"\nomega = 0.9\npsi0 = 0.3\n";
  for (int i = 0; i < links; ++i) {
    s << "[[model.link]]\nmass = " << 1.0 - 0.2 * i << "\nlength = 1.0\ncom = 0.5\n"
      << "inertia = [" << 0.02 + 0.01 * i << ", " << 0.03 + 0.01 * i << ", 0.01]\n"
      << "stiffness = 1.5\ndamping = " << damping * (1 + i) << "\n";
  }
  s << "[initial]\nphi = [";
  for (int i = 0; i < links; ++i) s << (i ? ", " : "") << 0.4 - 0.15 * i;
  s << "]\ntheta = [";
  for (int i = 0; i < links; ++i) s << (i ? ", " : "") << 0.2 + 0.1 * i;
  s << "]\n[integrator]\nmethod = \"" << method << "\"\nrtol = 1e-9\natol = 1e-9\n"
    << "[poincare]\nkind = \"strobe\"\nperiods = 25\ntransient = 3\n"
    << "[sweep]\nkey = \"" << key << "\"\nvalues = " << values << "\n";
  return s.str();
}

struct SweepRun {
  std::vector<runs::Record> records;
  std::string csv;
};

SweepRun sweep(const SceneSpec& scene, int lanes, int threads, const runs::Grid& grid = {}) {
  runs::RunPlan plan;
  plan.sweep.map = scene.poincare.has_value();
  if (!grid.empty()) plan.want_grid(plan.sweep, grid);
  runs::RunOptions o;
  o.threads = threads;
  o.lanes = lanes;
  o.keep_going = true;
  SweepRun r;
  r.records = runs::SceneRuns(scene).run(plan, o).sweep;
  if (plan.sweep.map) {
    std::ostringstream csv;
    std::vector<std::size_t> indices;
    for (const auto& rec : r.records) indices.push_back(rec.index);
    output::write_sweep_csv(csv, scene, output::sweep_provenance(scene, {}, indices), r.records);
    r.csv = csv.str();
  }
  return r;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Every record of `got` is bit for bit `want`'s: stops, states, map, stats (but wall time), error.
void check_same(const SweepRun& want, const SweepRun& got, const std::string& what) {
  INFO(what);
  CHECK(got.csv == want.csv);
  REQUIRE(got.records.size() == want.records.size());
  for (std::size_t k = 0; k < want.records.size(); ++k) {
    const runs::Record& a = want.records[k];
    const runs::Record& b = got.records[k];
    INFO("value " << a.value);
    CHECK(b.index == a.index);
    CHECK(same_bits(b.stops, a.stops));
    CHECK(same_bits(b.states, a.states));
    CHECK(same_bits(b.map.rows, a.map.rows));
    CHECK(b.error == a.error);
    CHECK(b.stats.steps == a.stats.steps);
    CHECK(b.stats.rejected == a.stats.rejected);
    CHECK(b.stats.rhs_evals == a.stats.rhs_evals);
    CHECK(b.integrations == a.integrations);
  }
}

// The sweep at every width (and at width 1 on one thread, the reference) gives the same bytes.
int check_widths(const SceneSpec& scene, const std::string& what, const runs::Grid& grid = {}) {
  const SweepRun want = sweep(scene, 1, 1, grid);
  for (const auto& r : want.records) CHECK(!r.stops.empty());
  int runs = 0;
  for (int lanes : widths_here()) {
    for (int threads : {1, 2}) {
      check_same(want, sweep(scene, lanes, threads, grid),
                 what + ", " + std::to_string(lanes) + " lanes, " + std::to_string(threads) + " threads");
      ++runs;
    }
  }
  return runs;
}

}  // namespace

TEST_CASE("sweep files and records are the same bytes at lane widths 1, 2 and 4", "[ensemble][sweep]") {
  const runs::Grid grid = sample_times(6.0, 0.25);
  for (int links : {1, 2, 3})
    for (const char* kin : {"gimbal", "hooke"})
      for (double damping : {0.0, 0.05}) {
        const std::string what = std::to_string(links) + " links, " + kin + ", damping " + std::to_string(damping);
        const SceneSpec scene = parse_scene(chain_scene(links, kin, damping, "verner87"), "ensemble.toml");
        CHECK(check_widths(scene, what, grid) > 0);
      }
}

TEST_CASE("the paper's axisymmetric single link in closed form runs in lanes as alone", "[ensemble][sweep]") {
  std::string text = chain_scene(1, "gimbal", 0.02, "auto");
  text.replace(text.find("inertia = [0.02, 0.03, 0.01]"), 28, "inertia = [0.02, 0.02, 0.01]");
  const SceneSpec scene = parse_scene(text, "closed_form.toml");
  REQUIRE(Model::compile(scene.model).closed_form());
  check_widths(scene, "closed form");
}

TEST_CASE("every pair that runs in lanes steps there as alone", "[ensemble][sweep]") {
  for (const char* method : {"verner65", "verner98", "dop853"}) {
    const SceneSpec scene = parse_scene(chain_scene(2, "gimbal", 0.01, method), "methods.toml");
    REQUIRE(runs_in_lanes(scene.integrator.method));
    check_widths(scene, method);
  }
  const SceneSpec dopri = parse_scene(chain_scene(2, "hooke", 0.0, "dopri5"), "dopri5.toml");
  CHECK_FALSE(runs_in_lanes(dopri.integrator.method));
  check_widths(dopri, "dopri5, one value at a time at every width");
}

TEST_CASE("a sweep that mixes lane shapes and methods gives each value its own run", "[ensemble][sweep]") {
  // I1 of link 1 equal to I2 (0.03) for one value: another branch of the dynamics (another shape).
  check_widths(parse_scene(chain_scene(2, "gimbal", 0.0, "verner87", "model.link[0].inertia[0]",
                                       "[0.02, 0.03, 0.025, 0.04, 0.03, 0.05]"),
                           "shapes.toml"),
               "I1 = I2 for some values");
  // A joint stiff enough (sqrt(k / J) > 300 rad/s) makes "auto" rosenbrock4 for some values only.
  // Over 0.3 s: the stiff joint swings at 300 rad/s.
  const SceneSpec stiff =
      parse_scene(chain_scene(2, "gimbal", 0.0, "auto", "model.link[*].stiffness", "[1.5, 2.0, 25000, 2.5, 3.0]"),
                  "stiff.toml", {"poincare.periods=1", "poincare.transient=0"});
  ModelSpec stiffest = stiff.model;
  for (auto& l : stiffest.links) l.stiffness = 25000;
  REQUIRE(resolve_method(Model::compile(stiffest), Method::automatic) == Method::rosenbrock4);
  check_widths(stiff, "rosenbrock4 for one value", sample_times(0.3, 0.01));
}

TEST_CASE("a lane that fails stops where, and with the message, of its run alone", "[ensemble][sweep]") {
  // Link 2 without inertia swinging through phi_2 = 90 deg for some of the rates: a singular mass
  // matrix, where the run stops, naming time and link; a small step budget stops the others.
  const std::string text = R"(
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
inertia = [0.0, 0.0, 0.0]
stiffness = 35.005
[initial]
phi = [0.0, 1.5697963]
theta = [0.0, 0.0]
dphi = [0.0, 1.0]
[integrator]
method = "verner87"
rtol = 1e-10
atol = 1e-10
[sweep]
key = "initial.dphi[1]"
values = [1.0, 0.5, -1.0, 0.001, 2.0, -0.3, 0.0]
)";
  const runs::Grid grid = sample_times(3.0, 0.01);
  const SceneSpec scene = parse_scene(text, "singular.toml");
  const SweepRun want = sweep(scene, 1, 1, grid);
  int failed = 0;
  for (const auto& r : want.records) failed += r.failed();
  CHECK(failed >= 2);
  CHECK(failed < static_cast<int>(want.records.size()));
  check_widths(scene, "singular link 2", grid);
  check_widths(parse_scene(text, "budget.toml", {"integrator.max_steps=400"}), "step budget", grid);
}

TEST_CASE("ensemble workers fill their lanes first, and give every core work", "[ensemble][sweep]") {
  using W = std::vector<int>;
  CHECK(ensemble_workers(2, 9, 4) == W{4, 4, 1});   // the k-series: 8 values in lanes, one alone
  CHECK(ensemble_workers(2, 8, 4) == W{4, 4});
  CHECK(ensemble_workers(2, 10, 4) == W{4, 4, 2});
  CHECK(ensemble_workers(2, 11, 4) == W{4, 4, 4});  // 3 in a block of 4
  CHECK(ensemble_workers(2, 4, 4) == W{2, 2});      // one block would leave a core idle
  CHECK(ensemble_workers(2, 3, 4) == W{2, 2});
  CHECK(ensemble_workers(2, 2, 4) == W{1, 1});      // a value alone is fastest on a core of its own
  CHECK(ensemble_workers(2, 9, 2) == W{2, 2, 2, 2, 1});
  CHECK(ensemble_workers(2, 9, 1) == W{1, 1, 1});   // balanced_workers
  CHECK(ensemble_workers(2, 100, 4) == W(5, 4));    // 25 blocks: refilled lanes, balanced rounds
  CHECK(ensemble_workers(0, 5, 4) == W{4, 1});
}

TEST_CASE("members that outnumber the lanes take turns in them, on one core a lane each", "[ensemble][sweep]") {
  using W = std::vector<int>;
  CHECK(plan_ensemble(2, 9, 4).widths == W{4, 4});   // the k-series: 9 values take turns in 8 lanes
  CHECK(plan_ensemble(2, 9, 4).turns);
  CHECK(plan_ensemble(2, 32, 4).turns);
  CHECK_FALSE(plan_ensemble(2, 33, 4).turns);        // many: lanes refilled (ensemble_workers)
  CHECK(plan_ensemble(2, 33, 4).widths == ensemble_workers(2, 33, 4));
  CHECK(plan_ensemble(2, 8, 4).widths == W{4, 4});   // as many as the lanes: no turns
  CHECK_FALSE(plan_ensemble(2, 8, 4).turns);
  CHECK(plan_ensemble(2, 5, 4).widths == W{4, 1});
  CHECK_FALSE(plan_ensemble(2, 5, 4).turns);
  CHECK(plan_ensemble(2, 9, 1).widths == W{1, 1, 1});  // no lanes, no turns
  CHECK_FALSE(plan_ensemble(2, 9, 1).turns);
  CHECK(plan_ensemble(2, 9, 4, 1).widths == W{4});     // --threads 1
  CHECK(plan_ensemble(2, 9, 4, 1).turns);
  CHECK_FALSE(plan_ensemble(2, 9, 4, 3).turns);        // 12 lanes for 9
}

TEST_CASE("a sweep's progress counts the stops reached, so it moves while values take turns", "[ensemble][sweep]") {
  const SceneSpec scene = parse_scene(chain_scene(2, "gimbal", 0.0, "verner87"), "progress.toml");
  runs::RunPlan plan;
  plan.sweep.map = true;
  for (int lanes : widths_here()) {
    if (lanes == 1) continue;
    std::vector<runs::SweepProgress> told;
    runs::RunOptions o;
    o.threads = 1;
    o.lanes = lanes;  // 6 values on 2 or 4 lanes: they take turns
    o.progress = [&](const runs::SweepProgress& p) { told.push_back(p); };
    runs::SceneRuns(scene).run(plan, o);
    INFO(lanes << " lanes");
    CHECK(told.size() > 100);  // by thousandths of the stops, not by values
    REQUIRE_FALSE(told.empty());
    CHECK(told.back().done == 6);
    CHECK(told.back().values == 6);
    CHECK(told.back().fraction == 1.0);
    // Before any value ended, most of the work was told done: the first W + 1 values take turns in
    // W lanes and end together at (W + 1) / 6 of it, where without turns W would end at W / 6.
    const double before_any_end = lanes == 2 ? 0.4 : 0.75;
    CHECK(std::any_of(told.begin(), told.end(),
                      [&](const auto& p) { return p.done == 0 && p.fraction >= before_any_end; }));
  }
}

TEST_CASE("members that take turns in lanes observe what they observe alone, and start before others end", "[ensemble]") {
  // Five chains of 2 links on one worker of 2 or 4 lanes, 40 stops each: without turns member W
  // would start when the first W end. Each member gives its lane up 32 times to a waiting one
  // (with its step, controller and first stage: FSAL verner65 keeps one across the hand-over);
  // the observations stay integrate_at's alone. A continued leg takes its turn at its end.
  for (const char* method : {"verner87", "verner65", "dop853"}) {
    const SceneSpec scene = parse_scene(chain_scene(2, "hooke", 0.05, method), "turns.toml");
    const Model model = Model::compile(scene.model);
    const auto shared = std::make_shared<const Model>(model);
    constexpr std::size_t members = 5;
    constexpr std::int64_t stops = 40;
    auto x0_of = [&](std::size_t k) {
      std::vector<double> x(static_cast<std::size_t>(model.state_size()), 0.0);
      for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.05 * static_cast<double>(i + 1) + 0.02 * static_cast<double>(k);
      return x;
    };
    auto stop = [](std::int64_t i) { return 0.2 * static_cast<double>(i + 1); };
    for (bool legs : {false, true}) {
      INFO(method << (legs ? ", two legs of 20 stops" : ", one leg of 40 stops"));
      const std::int64_t per_leg = legs ? stops / 2 : stops;
      std::vector<std::vector<double>> want(members);
      std::vector<RunStats> want_stats(members);
      const auto add = [](RunStats& sum, const RunStats& s) {
        sum.steps += s.steps;
        sum.rejected += s.rejected;
        sum.rhs_evals += s.rhs_evals;
      };
      for (std::size_t k = 0; k < members; ++k) {
        auto& w = want[k];
        const auto keep = [&w](double, std::span<const double> x) { w.insert(w.end(), x.begin(), x.end()); };
        if (!legs) {
          add(want_stats[k], integrate_at(model, scene.integrator, x0_of(k), 0.0, stops, stop, keep));
          continue;
        }
        add(want_stats[k], integrate_at(model, scene.integrator, x0_of(k), 0.0, per_leg, stop, keep));
        const std::vector<double> mid(w.end() - model.state_size(), w.end());
        add(want_stats[k], integrate_at(model, scene.integrator, mid, stop(per_leg - 1), per_leg,
                                        [&](std::int64_t i) { return stop(per_leg + i); }, keep));
      }
      for (int width : widths_here()) {
        if (width == 1) continue;
        std::vector<std::vector<double>> got(members);
        std::vector<std::int64_t> seen(members, 0);
        std::vector<std::size_t> order;  // member of each observation (k) and its last leg's end (members + k)
        std::vector<int> finished(members, 0);
        std::vector<RunStats> stats(members);
        std::size_t next = 0;
        std::function<void(std::size_t, int, EnsembleMember&)> fill = [&](std::size_t k, int leg, EnsembleMember& m) {
          m.model = shared;
          m.x0 = leg == 0 ? x0_of(k) : std::vector<double>(got[k].end() - model.state_size(), got[k].end());
          m.t0 = leg == 0 ? 0.0 : stop(per_leg - 1);
          m.count = per_leg;
          const std::int64_t first = leg * per_leg;
          m.time = [stop, first](std::int64_t i) { return stop(first + i); };
          m.observe = [&, k](double, std::span<const double> x) {
            got[k].insert(got[k].end(), x.begin(), x.end());
            order.push_back(k);
          };
          m.finish = [&finished, &stats, &add, &order, legs, k](const RunStats& s, std::exception_ptr e) {
            CHECK_FALSE(e);
            ++finished[k];
            add(stats[k], s);
            if (finished[k] == (legs ? 2 : 1)) order.push_back(members + k);
          };
          if (legs)  // a member without a continuation takes turns after slices
            m.then = [&fill, k, leg](EnsembleMember& more) {
              if (leg == 1) return false;
              fill(k, 1, more);
              return true;
            };
        };
        const MemberSource source = [&](EnsembleMember& m) {
          if (next == members) return false;
          fill(next++, 0, m);
          return true;
        };
        EnsemblePlan plan = plan_ensemble(1, members, width, 1);
        REQUIRE(plan.turns);
        integrate_ensembles(scene.integrator, source, plan);
        for (std::size_t k = 0; k < members; ++k) {
          INFO("width " << width << ", member " << k);
          CHECK(finished[k] == (legs ? 2 : 1));
          CHECK(stats[k].steps == want_stats[k].steps);
          CHECK(stats[k].rejected == want_stats[k].rejected);
          CHECK(stats[k].rhs_evals == want_stats[k].rhs_evals);
          REQUIRE(got[k].size() == want[k].size());
          CHECK(std::memcmp(got[k].data(), want[k].data(), got[k].size() * sizeof(double)) == 0);
        }
        // The first member that found no lane observed its first stop before any member ended: it
        // did not wait for a lane to be freed.
        const auto first_of_next = std::find(order.begin(), order.end(), static_cast<std::size_t>(width));
        const auto first_end = std::find_if(order.begin(), order.end(), [&](std::size_t e) { return e >= members; });
        INFO("width " << width);
        CHECK(first_of_next < first_end);
      }
    }
  }
}

TEST_CASE("CARDAN_LANES forces the lane width, and names itself when it cannot", "[ensemble]") {
  const char* saved = std::getenv("CARDAN_LANES");
  const std::string keep = saved ? saved : "";
  setenv("CARDAN_LANES", "1", 1);
  CHECK(ensemble_lanes() == 1);
  setenv("CARDAN_LANES", "2", 1);
  CHECK(ensemble_lanes() == 2);
  setenv("CARDAN_LANES", "3", 1);
  CHECK_THROWS_WITH(ensemble_lanes(), Catch::Contains("CARDAN_LANES=3"));
  setenv("CARDAN_LANES", "4", 1);
  if (lanes_available(4)) {
    CHECK(ensemble_lanes() == 4);
  } else {
    CHECK_THROWS_WITH(ensemble_lanes(), Catch::Contains("AVX2"));
  }
  unsetenv("CARDAN_LANES");
  CHECK(ensemble_lanes() == (lanes_available(4) ? 4 : 2));
  if (saved) setenv("CARDAN_LANES", keep.c_str(), 1);
}

TEST_CASE("members continue in their lane, into another block too, with their own first step", "[ensemble]") {
  // Chains of 2 links (one block) continued by 1-link chains of another shape (another block),
  // each leg with its own first trial step: every leg is integrate_at of it alone with that dt.
  const Model two = Model::compile(parse_scene(chain_scene(2, "gimbal", 0.1, "verner87"), "two.toml").model);
  const Model one = Model::compile(parse_scene(chain_scene(1, "hooke", 0.0, "verner87"), "one.toml").model);
  REQUIRE_FALSE(LaneShape::of(two) == LaneShape::of(one));
  const IntegratorSpec spec = parse_scene(chain_scene(2, "gimbal", 0.1, "verner87"), "two.toml").integrator;
  static constexpr int legs = 3;
  const std::size_t chains = 6;
  auto model_of = [&](std::size_t c, int leg) { return (leg + static_cast<int>(c)) % 2 ? one : two; };
  auto x0_of = [&](std::size_t c, int leg) {
    const Model& m = model_of(c, leg);
    std::vector<double> x(static_cast<std::size_t>(m.state_size()), 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.1 * static_cast<double>(i + 1) + 0.01 * static_cast<double>(c + leg);
    return x;
  };
  auto dt_of = [](std::size_t c, int leg) { return 1e-3 * static_cast<double>(1 + c + leg); };
  auto stop = [](std::int64_t i) { return 0.25 * static_cast<double>(i + 1); };

  // Alone: each leg through integrate_at with its first step.
  std::vector<std::vector<double>> want(chains * legs);
  for (std::size_t c = 0; c < chains; ++c)
    for (int leg = 0; leg < legs; ++leg) {
      IntegratorSpec s = spec;
      s.dt = dt_of(c, leg);
      auto& w = want[c * legs + leg];
      integrate_at(model_of(c, leg), s, x0_of(c, leg), 0.0, 4, stop,
                   [&](double, std::span<const double> x) { w.insert(w.end(), x.begin(), x.end()); });
    }

  for (int width : widths_here()) {
    std::vector<std::vector<double>> got(chains * legs);
    std::vector<int> finished(chains * legs, 0);
    std::vector<std::shared_ptr<const Model>> models{std::make_shared<const Model>(two), std::make_shared<const Model>(one)};
    std::function<void(std::size_t, int, EnsembleMember&)> fill = [&](std::size_t c, int leg, EnsembleMember& m) {
      m.model = models[(leg + static_cast<int>(c)) % 2];
      m.x0 = x0_of(c, leg);
      m.t0 = 0.0;
      m.count = 4;
      m.time = stop;
      m.dt = dt_of(c, leg);
      auto& g = got[c * legs + leg];
      m.observe = [&g](double, std::span<const double> x) { g.insert(g.end(), x.begin(), x.end()); };
      m.finish = [&finished, c, leg](const RunStats&, std::exception_ptr e) {
        CHECK_FALSE(e);
        ++finished[c * legs + leg];
      };
      m.then = [&fill, c, leg](EnsembleMember& next) {
        if (leg + 1 == legs) return false;
        fill(c, leg + 1, next);
        return true;
      };
    };
    std::size_t next = 0;
    const MemberSource source = [&](EnsembleMember& m) {
      if (next == chains) return false;
      fill(next++, 0, m);
      return true;
    };
    integrate_ensemble(spec, source, width);
    for (std::size_t k = 0; k < chains * legs; ++k) {
      INFO("width " << width << ", chain " << k / legs << ", leg " << k % legs);
      CHECK(finished[k] == 1);
      REQUIRE(got[k].size() == want[k].size());
      CHECK(std::memcmp(got[k].data(), want[k].data(), got[k].size() * sizeof(double)) == 0);
    }
  }
}
