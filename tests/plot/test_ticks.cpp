// Ticks at round numbers and their labels (no GL).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>

#include "plot/ticks.hpp"

using namespace cardan::plot;

namespace {

std::vector<std::string> labels(const std::vector<Tick>& ticks) {
  std::vector<std::string> out;
  for (const Tick& t : ticks)
    if (t.major) out.push_back(t.label);
  return out;
}

const std::string kMinus = "\xE2\x88\x92";

}  // namespace

TEST_CASE("linear ticks of a unit range", "[plot][ticks]") {
  CHECK(labels(make_ticks(0, 1, Scale::linear, 5)) == std::vector<std::string>{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"});
  CHECK(labels(make_ticks(-3.2, 3.2, Scale::linear, 6)) ==
        std::vector<std::string>{kMinus + "3", kMinus + "2", kMinus + "1", "0", "1", "2", "3"});
  CHECK(labels(make_ticks(33, 37.5, Scale::linear, 5)) == std::vector<std::string>{"33", "34", "35", "36", "37"});
}

TEST_CASE("linear ticks are round, evenly spaced, inside and about as many as asked", "[plot][ticks]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> expo(-6, 6), u(-1, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    double scale = std::pow(10.0, expo(rng));
    double a = u(rng) * scale, b = u(rng) * scale;
    if (a == b) continue;
    double lo = std::min(a, b), hi = std::max(a, b);
    int target = 2 + trial % 7;
    auto ticks = make_ticks(lo, hi, Scale::linear, target);
    REQUIRE(ticks.size() >= 2);
    REQUIRE(static_cast<int>(ticks.size()) <= 2 * target + 2);
    CHECK(static_cast<int>(ticks.size()) >= target / 2);
    double step = ticks[1].value - ticks[0].value;
    double e = std::floor(std::log10(step) + 1e-9);
    double m = step / std::pow(10.0, e);
    CHECK((std::fabs(m - 1) < 1e-6 || std::fabs(m - 2) < 1e-6 || std::fabs(m - 5) < 1e-6));
    std::set<std::string> unique;
    for (std::size_t k = 0; k < ticks.size(); ++k) {
      CHECK(ticks[k].value >= lo - 1e-9 * (hi - lo));
      CHECK(ticks[k].value <= hi + 1e-9 * (hi - lo));
      if (k > 0) CHECK(ticks[k].value - ticks[k - 1].value == Approx(step).epsilon(1e-9));
      unique.insert(ticks[k].label);
    }
    CHECK(unique.size() == ticks.size());   // labels tell ticks apart
  }
}

TEST_CASE("tick labels: minus sign, decimals, powers of ten", "[plot][ticks]") {
  CHECK(format_tick(-0.5, 0.1) == kMinus + "0.5");
  CHECK(format_tick(0.25, 0.05) == "0.25");
  CHECK(format_tick(35, 1) == "35");
  CHECK(format_tick(0, 0.1) == "0.0");
  CHECK(format_tick(0, 1) == "0");
  CHECK(format_tick(200000, 100000) == "2\xC3\x97" "10^{5}");
  CHECK(format_tick(1e-5, 1e-5) == "10^{" + kMinus + "5}");
}

TEST_CASE("log ticks at decades with minor ticks", "[plot][ticks]") {
  auto ticks = make_ticks(1e-3, 1e2, Scale::log, 6);
  CHECK(labels(ticks) == std::vector<std::string>{"10^{" + kMinus + "3}", "10^{" + kMinus + "2}", "10^{" + kMinus + "1}",
                                                  "10^{0}", "10^{1}", "10^{2}"});
  int minor = 0;
  for (const Tick& t : ticks) minor += t.major ? 0 : 1;
  CHECK(minor == 5 * 8);
  // A short range labels 2 and 5 too.
  CHECK(labels(make_ticks(1.5, 30, Scale::log, 6)) == std::vector<std::string>{"2", "5", "10^{1}", "20"});
  CHECK_THROWS(make_ticks(0, 10, Scale::log));
  CHECK_THROWS(make_ticks(1, 1, Scale::linear));
}

TEST_CASE("data limits pad the range and ignore non-finite values", "[plot][ticks]") {
  std::vector<double> v{1, 3, NAN, INFINITY, 2};
  Limits l = data_limits(v, Scale::linear, 0.05);
  CHECK(l.lo == Approx(0.9));
  CHECK(l.hi == Approx(3.1));
  std::vector<double> one{2, 2};
  CHECK(data_limits(one, Scale::linear).lo == Approx(1.5));
  std::vector<double> lg{-1, 0, 10, 1000};
  Limits ll = data_limits(lg, Scale::log, 0.0);
  CHECK(ll.lo == Approx(10));
  CHECK(ll.hi == Approx(1000));
}
