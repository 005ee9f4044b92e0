// MEGNO against its definition evaluated independently from a sampled tangent vector, and its
// three regimes: -> 2 on a quasi-periodic orbit, <= 0 (lambda tau / 2) on a damped one, large on a
// chaotic one, with the verdicts of evaluate_indicator agreeing with the largest exponent's sign.
#include <catch2/catch.hpp>

#include <cmath>

#include "chaos/indicator.hpp"
#include "chaos/megno.hpp"
#include "integrate/poincare.hpp"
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
