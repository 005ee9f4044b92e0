// MEGNO against its definition evaluated independently from a sampled tangent vector, and its
// three regimes: -> 2 on a quasi-periodic orbit, <= 0 (lambda tau / 2) on a damped one, large on a
// chaotic one, with the verdicts of evaluate_indicator agreeing with the largest exponent's sign.
#include <catch2/catch.hpp>

#include <algorithm>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "chaos/indicator.hpp"
#include "chaos/megno.hpp"
#include "integrate/poincare.hpp"
#include "model/lane_dynamics.hpp"
#include "model/variational.hpp"
#include "scenes.hpp"

using namespace cardan;
using namespace cardan::test;

namespace {

// The tangent system of model/variational.hpp behind the integrator's extended-system interface.
class VariationalSystem final : public ExtendedSystem {
 public:
  explicit VariationalSystem(const Model& model) : var_(model, 1) {}
  const Model& model() const override { return var_.model(); }
  std::size_t state_size() const override { return static_cast<std::size_t>(var_.state_size()); }
  void rhs(const double* s, double* ds, double t) const override {
    const int n = var_.model().state_size();
    var_.dynamics().tangent(s, t, s + n, 1, ds, ds + n);
  }

 private:
  Variational var_;
};

// Simpson's rule over equally spaced samples (an even number of intervals) of f, spacing h.
double simpson(const std::vector<double>& f, double h) {
  double s = f.front() + f.back();
  for (std::size_t i = 1; i + 1 < f.size(); ++i) s += (i % 2 ? 4 : 2) * f[i];
  return s * h / 3;
}

}  // namespace

TEST_CASE("MEGNO equals its definition from the sampled log growth of one tangent vector", "[chaos][megno]") {
  // Counted from t0 = transient T, tau = t - t0:
  //   Y = 2/tau int_0^tau s (ln|v|)' ds = 2 (ln|v(t)| - ln|v(t0)|) - (2/tau) int_t0^t (ln|v| - ln|v(t0)|) ds,
  //   <Y> = 1/tau int_0^tau Y,
  // from ln|v| sampled 1024 times a period along one tangent vector integrated without
  // renormalisation (it grows by e^4 at most here), by Simpson's rule.
  struct Case {
    const char* what;
    std::string scene;
    int periods, transient;
  };
  for (const Case& c : {Case{"one link, regular", paper_single(), 40, 0}, Case{"one link, after 10 periods", paper_single(), 30, 10},
                        Case{"double link, chaotic", paper_double(), 25, 0}}) {
    const SceneSpec scene = scene_of(c.scene);
    const Model model = Model::compile(scene.model);
    const std::vector<double> x0 = initial_state(model, scene.initial);
    const double T = drive_period(model);
    const int per = 1024, n = model.state_size();

    const chaos::Megno m = chaos::megno(model, scene.integrator, x0, c.periods, c.transient);

    VariationalSystem var(model);
    std::vector<double> s0(x0);
    const Eigen::MatrixXd v0 = chaos::initial_tangents(n, 1);
    s0.insert(s0.end(), v0.data(), v0.data() + n);
    const double h = T / per;
    const std::int64_t first = static_cast<std::int64_t>(c.transient) * per;
    std::vector<double> log_v;   // ln|v| - ln|v(t0)| at t0 + k h
    integrate_extended_at(var, scene.integrator, s0, 0.0, (c.transient + c.periods) * per + 1,
                          [&](std::int64_t i) { return static_cast<double>(i) * h; },
                          [&, i = std::int64_t{0}](double, std::span<const double> s) mutable {
                            double vv = 0;
                            for (int j = 0; j < n; ++j) vv += s[n + j] * s[n + j];
                            if (i++ >= first) log_v.push_back(0.5 * std::log(vv));
                          });
    for (std::size_t k = log_v.size(); k-- > 0;) log_v[k] -= log_v[0];
    // Y at every even sample (Simpson needs an even count of intervals), then <Y> over those.
    std::vector<double> Y{0.0};
    for (std::size_t k = 2; k < log_v.size(); k += 2) {
      const double tau = static_cast<double>(k) * h;
      Y.push_back(2 * log_v[k] - 2 / tau * simpson({log_v.begin(), log_v.begin() + static_cast<std::ptrdiff_t>(k) + 1}, h));
    }
    const double tau = c.periods * T;
    const double mean = simpson(Y, 2 * h) / tau;
    INFO(c.what << ": <Y> from the quadratures " << m.mean << ", from the sampled definition " << mean
                << "; lambda_1 " << m.largest << " against " << log_v.back() / tau);
    CHECK(std::abs(m.mean - mean) < 2e-6 * std::max(1.0, std::abs(mean)));
    CHECK(std::abs(m.largest - log_v.back() / tau) < 1e-8);   // the renormalisations' ln|v| sum
    REQUIRE(m.running.size() == static_cast<std::size_t>(c.periods));
    CHECK(m.running.back() == m.mean);
    CHECK(m.time == Approx(tau).epsilon(1e-14));
  }
}

TEST_CASE("MEGNO: 2 on a quasi-periodic orbit, lambda tau / 2 < 0 on a damped one, large on a chaotic one",
          "[chaos][megno]") {
  SECTION("quasi-periodic: one paper link from (0.3, 0.2)") {
    const SceneSpec scene = scene_of(paper_single());
    const Model model = Model::compile(scene.model);
    const chaos::Megno m = chaos::megno(model, scene.integrator, initial_state(model, scene.initial), 800, 0);
    INFO("<Y> after 100, 200, 400, 800 periods: " << m.running[99] << ", " << m.running[199] << ", " << m.running[399]
                                                  << ", " << m.mean << "; lambda_1 " << m.largest);
    CHECK(std::abs(m.mean - 2) < 0.1);
    CHECK(std::abs(m.mean - 2) < std::abs(m.running[199] - 2));   // closing in on 2
    CHECK(m.largest < 1e-3);
    const chaos::IndicatorValue y = chaos::evaluate_indicator(scene, Indicator::megno, 800, 0, 4.0);
    const chaos::IndicatorValue l = chaos::evaluate_indicator(scene, Indicator::lyapunov, 800, 0, 0.005);
    CHECK(y.value == m.mean);
    CHECK(l.value == m.largest);
    CHECK_FALSE(y.chaotic);
    CHECK_FALSE(l.chaotic);
  }
  SECTION("damped: the same link with c = 2 N m s/rad comes to rest") {
    const SceneSpec scene = scene_of(paper_single(2.0));
    const Model model = Model::compile(scene.model);
    const chaos::Megno m = chaos::megno(model, scene.integrator, initial_state(model, scene.initial), 100, 0);
    INFO("<Y> " << m.mean << ", lambda_1 " << m.largest << " 1/s, lambda_1 tau / 2 " << m.largest * m.time / 2);
    CHECK(m.largest < 0);
    CHECK(m.mean < 0);
    // ln|v| = lambda t + bounded gives <Y> = lambda tau / 2 + O(1).
    CHECK(std::abs(m.mean - m.largest * m.time / 2) < 2.0);
    const chaos::IndicatorValue y = chaos::evaluate_indicator(scene, Indicator::megno, 100, 0, chaos::default_threshold(Indicator::megno));
    CHECK_FALSE(y.chaotic);
  }
  SECTION("chaotic: the paper's double link from the k-series start") {
    const SceneSpec scene = scene_of(paper_double(), {"integrator.rtol=1e-8", "integrator.atol=1e-8"});
    const chaos::IndicatorValue y = chaos::evaluate_indicator(scene, Indicator::megno, 200, 0, chaos::default_threshold(Indicator::megno));
    const chaos::IndicatorValue l = chaos::evaluate_indicator(scene, Indicator::lyapunov, 200, 0, chaos::default_threshold(Indicator::lyapunov));
    INFO("<Y> " << y.value << ", lambda_1 " << l.value << " 1/s over " << y.time << " s");
    CHECK(y.value > 8);
    CHECK(l.value > 0.005);
    CHECK(y.chaotic);
    CHECK(l.chaotic);
    CHECK(y.evaluations == l.evaluations);
    // A chaotic orbit's <Y> grows like lambda tau / 2.
    CHECK(y.value == Approx(l.value * y.time / 2).epsilon(0.5));
  }
}

TEST_CASE("MEGNO's arguments are checked", "[chaos][megno]") {
  const SceneSpec scene = scene_of(paper_single());
  const Model model = Model::compile(scene.model);
  const auto x0 = initial_state(model, scene.initial);
  CHECK_THROWS_WITH(chaos::megno(model, scene.integrator, x0, 0, 0), Catch::Contains("periods must be >= 1"));
  CHECK_THROWS_WITH(chaos::megno(model, scene.integrator, x0, 10, -1), Catch::Contains("transient must be >= 0"));
  const SceneSpec still = scene_of(paper_single(), {"model.omega=0.0"});
  CHECK_THROWS_WITH(chaos::evaluate_indicator(still, Indicator::megno, 10, 0, 4.0), Catch::Contains("omega"));
}

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Four links of the paper's kind (their MEGNO runs alone: the lanes hold up to three).
std::string four_links() {
  std::string link = "[[model.link]]\nmass = 1.0\nlength = 5.0\ncom = 2.5\ninertia = [0.005, 0.005, 2.0]\nstiffness = 35.0\n";
  return "[model]\nomega = 0.5\n" + link + link + link + link +
         "[initial]\nphi = [0.2, -0.1, 0.0, 0.1]\ntheta = [0.1, 0.0, 0.0, 0.0]\n[integrator]\nrtol = 1e-8\natol = 1e-8\n";
}

}  // namespace

TEST_CASE("MEGNO in ensembles is megno() of each orbit alone, at every lane width and thread count",
          "[chaos][megno][lanes]") {
  // Orbits of several shapes, each its own integrator dt history: the double link at several k
  // and starts (gimbal and hooke), one link (closed form), a damped one, four links (alone), with
  // and without a transient, and one that cannot run (omega = 0).
  const std::vector<std::string> base{"integrator.rtol=1e-8", "integrator.atol=1e-8"};
  struct Orbit {
    std::string text;
    std::vector<std::string> overrides;
    std::int64_t periods, transient;
  };
  std::vector<Orbit> orbits;
  for (double k : {33.0, 34.5, 36.0, 37.5}) {
    auto o = base;
    o.push_back("model.link[*].stiffness=" + std::to_string(k));
    orbits.push_back({paper_double(), o, 25, k == 34.5 ? 3 : 0});
  }
  orbits.push_back({paper_double(0.0, "hooke"), base, 20, 0});
  orbits.push_back({paper_single(), {}, 40, 2});
  orbits.push_back({paper_single(0.5), {}, 30, 0});
  orbits.push_back({four_links(), {}, 6, 1});
  orbits.push_back({paper_single(), {"model.omega=0.0"}, 10, 0});
  orbits.push_back({paper_double(0.1), base, 15, 0});

  // Every orbit alone (megno(): one member at a time through integrate_extended_at), with the
  // ensemble's one integrator.
  const IntegratorSpec integrator = scene_of(paper_double(), base).integrator;
  std::vector<chaos::MegnoJob> jobs;
  std::vector<chaos::Megno> alone;
  std::vector<bool> fails;
  for (const Orbit& o : orbits) {
    const SceneSpec scene = scene_of(o.text, o.overrides);
    auto model = std::make_shared<const Model>(Model::compile(scene.model));
    jobs.push_back({model, initial_state(*model, scene.initial), o.periods, o.transient});
    try {
      alone.push_back(chaos::megno(*model, integrator, jobs.back().x0, o.periods, o.transient));
      fails.push_back(false);
    } catch (const std::invalid_argument&) {
      alone.push_back({});
      fails.push_back(true);
    }
  }
  REQUIRE(fails[8]);

  std::vector<int> widths{1, 2};
  if (lanes_available(4)) widths.push_back(4);
  for (int lanes : widths) {
    for (int threads : {1, 3}) {
      for (bool running : {false, true}) {
        chaos::MegnoEnsembleOptions options;
        options.lanes = lanes;
        options.threads = threads;
        options.keep_running = running;
        std::vector<std::exception_ptr> failures;
        std::size_t reported = 0;
        options.progress = [&](std::size_t done, std::size_t total) {
          CHECK(total == jobs.size());
          reported = done;
        };
        std::vector<double> fractions;
        options.periods_progress = [&](double f) { fractions.push_back(f); };
        const std::vector<chaos::Megno> got = chaos::megno_ensemble(jobs, integrator, failures, options);
        CHECK(reported == jobs.size());
        // The periods' progress grows to 1 by thousandths, not by jobs (10 of them).
        CHECK(fractions.size() > 100);
        REQUIRE_FALSE(fractions.empty());
        CHECK(fractions.back() == 1.0);
        REQUIRE(got.size() == jobs.size());
        for (std::size_t i = 0; i < jobs.size(); ++i) {
          INFO(lanes << " lanes, " << threads << " threads, orbit " << i << ": <Y> " << got[i].mean << " vs " << alone[i].mean);
          CHECK(static_cast<bool>(failures[i]) == fails[i]);
          if (fails[i]) continue;
          CHECK(same_bits(got[i].mean, alone[i].mean));
          CHECK(same_bits(got[i].largest, alone[i].largest));
          CHECK(same_bits(got[i].time, alone[i].time));
          CHECK(got[i].periods == alone[i].periods);
          CHECK(got[i].evaluations == alone[i].evaluations);
          if (running) {
            REQUIRE(got[i].running.size() == alone[i].running.size());
            for (std::size_t j = 0; j < got[i].running.size(); ++j) CHECK(same_bits(got[i].running[j], alone[i].running[j]));
          } else {
            CHECK(got[i].running.empty());
          }
        }
      }
    }
  }
}

TEST_CASE("MEGNO in lanes stops at a singular mass matrix with the message of the orbit alone", "[chaos][megno][lanes]") {
  // Its mass matrix loses a pivot (scenes.hpp).
  const std::string text = zero_inertia_double();
  const SceneSpec scene = scene_of(text);
  auto model = std::make_shared<const Model>(Model::compile(scene.model));
  const auto x0 = initial_state(*model, scene.initial);
  std::string want;
  try {
    chaos::megno(*model, scene.integrator, x0, 5, 0);
  } catch (const NumericalError& e) {
    want = e.what();
  }
  REQUIRE_FALSE(want.empty());
  INFO(want);
  CHECK(want.find("singular mass matrix") != std::string::npos);
  std::vector<chaos::MegnoJob> jobs{{model, x0, 5, 0}, {model, x0, 5, 0}};
  for (int lanes : {1, 2}) {
    chaos::MegnoEnsembleOptions options;
    options.lanes = lanes;
    options.threads = 1;
    std::vector<std::exception_ptr> failures;
    chaos::megno_ensemble(jobs, scene.integrator, failures, options);
    for (const auto& f : failures) {
      REQUIRE(f);
      try {
        std::rethrow_exception(f);
      } catch (const NumericalError& e) {
        CHECK(std::string(e.what()) == want);
      }
    }
  }
}

TEST_CASE("megno() is the period-by-period loop on TangentFlow, bit for bit", "[chaos][megno]") {
  // The loop megno() ran before its periods became ensemble members, written out on TangentFlow.
  for (const std::string& text : {paper_double(), paper_single(), paper_single(0.5)}) {
    const SceneSpec scene = scene_of(text, {"integrator.rtol=1e-8", "integrator.atol=1e-8"});
    const Model model = Model::compile(scene.model);
    const auto x0 = initial_state(model, scene.initial);
    const std::int64_t periods = 12, transient = 3;
    chaos::detail::TangentFlow flow(model, scene.integrator, x0, 1);
    std::vector<double> running;
    double log_growth = 0;
    for (std::int64_t n = 0; n < transient + periods; ++n) {
      if (n == transient) flow.start_megno();
      flow.advance();
      const double log_r = flow.renormalise()[0];
      if (n >= transient) {
        log_growth += log_r;
        running.push_back(flow.megno());
      }
    }
    const chaos::Megno m = chaos::megno(model, scene.integrator, x0, periods, transient);
    CHECK(same_bits(m.mean, flow.megno()));
    CHECK(same_bits(m.largest, log_growth / (static_cast<double>(periods) * flow.period())));
    CHECK(m.evaluations == flow.evaluations());
    REQUIRE(m.running.size() == running.size());
    for (std::size_t j = 0; j < running.size(); ++j) CHECK(same_bits(m.running[j], running[j]));
  }
}

TEST_CASE("an ensemble that stops on failure names the same first failing orbit at every width and thread count",
          "[chaos][megno][lanes]") {
  // Orbits 3 and 6 meet a singular mass matrix (link 2 without inertia), the others are the
  // double link at several k; 3 fails after orbit 2 has started, 6 may or may not have run.
  const std::vector<std::string> base{"integrator.rtol=1e-8", "integrator.atol=1e-8"};
  const SceneSpec regular = scene_of(paper_double(), base);
  const std::string singular = zero_inertia_double();
  const SceneSpec bad = scene_of(singular);
  std::vector<chaos::MegnoJob> jobs;
  for (int i = 0; i < 9; ++i) {
    const SceneSpec& s = i == 3 || i == 6 ? bad : regular;
    auto model = std::make_shared<const Model>(Model::compile(s.model));
    jobs.push_back({model, initial_state(*model, s.initial), 8 + i, 0});
  }
  std::vector<int> widths{1, 2};
  if (lanes_available(4)) widths.push_back(4);
  for (int lanes : widths) {
    for (int threads : {1, 2, 3}) {
      chaos::MegnoEnsembleOptions options;
      options.lanes = lanes;
      options.threads = threads;
      options.stop_on_failure = true;
      std::vector<std::exception_ptr> failures;
      const std::vector<chaos::Megno> got = chaos::megno_ensemble(jobs, regular.integrator, failures, options);
      INFO(lanes << " lanes, " << threads << " threads");
      std::size_t first = jobs.size();
      for (std::size_t i = 0; i < jobs.size() && first == jobs.size(); ++i)
        if (failures[i]) first = i;
      CHECK(first == 3);
      for (std::size_t i = 0; i < 3; ++i) {
        const chaos::Megno alone = chaos::megno(*jobs[i].model, regular.integrator, jobs[i].x0, jobs[i].periods, 0);
        CHECK(same_bits(got[i].mean, alone.mean));
        CHECK(got[i].evaluations == alone.evaluations);
      }
    }
  }
}
