// The uncertainty exponent (basins/uncertainty.hpp): the estimator on boundaries whose answer is
// known in closed form, a driven chain whose basins are separated by smooth curves, and
// `cardan attractors --uncertainty` end to end (one attractor, the same bytes for any --threads,
// the JSON's arithmetic redone from its counts, bad input).
//
// The estimator. For a smooth curve of length L in the unit square, a start lies within
// epsilon |cos| of it (the segment to its twin crosses it) with probability L epsilon |cos|, so
// f(epsilon) = (2 / pi) L epsilon for epsilon well below the curve's radius of curvature. For the
// graph of the Weierstrass function W(x) = sum_k a^k cos(2 pi b^k x) (b = 4, a = 1/2) the box
// dimension is s = 2 + ln a / ln b = 1.5 (Kaplan, Mallet-Paret and Yorke 1984): W is Hoelder of
// order 1/2, a segment of horizontal extent h meets the graph when the start lies within the
// oscillation of W over h, of order h^(1/2), so f ~ epsilon^(1/2) = epsilon^(2 - s).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "basins/basins.hpp"
#include "basins/uncertainty.hpp"
#include "run_cardan.hpp"
#include "scenes.hpp"
#include "work_dir.hpp"

using namespace cardan;
using namespace cardan::basins;
namespace fs = std::filesystem;

namespace {

// A scan rectangle [x0, x1] x [y0, y1] (only its extent matters to the starts).
ScanSpec rectangle(double x0, double x1, double y0, double y1) {
  ScanSpec s;
  s.x = {"initial.phi[0]", {x0, x1}};
  s.y = {"initial.theta[0]", {y0, y1}};
  return s;
}

// Labels 0 / 1 of the starts by the side of the curve y = g(x) they lie on, in the unit square's
// coordinates of `scan`.
template <class G>
std::vector<int> side_labels(const ScanSpec& scan, const std::vector<std::array<double, 2>>& starts, G g) {
  const double x0 = scan.x.values[0], wx = scan.x.values[1] - x0, y0 = scan.y.values[0], wy = scan.y.values[1] - y0;
  std::vector<int> labels;
  for (const auto& p : starts) labels.push_back((p[1] - y0) / wy > g((p[0] - x0) / wx) ? 1 : 0);
  return labels;
}

// The standard error of a least-squares slope of ln f against ln epsilon when the only noise is
// each f's binomial one: var(ln f_i) = (1 - f_i) / (M_i f_i), slope = sum w_i ln f_i,
// w_i = (x_i - mean x) / sum (x_j - mean x)^2.
double binomial_slope_error(const UncertaintyResult& u) {
  std::vector<double> x, var;
  for (std::size_t i = 0; i < u.epsilons.size(); ++i) {
    if (!(u.fraction[i] > 0)) continue;
    const double M = static_cast<double>(u.pairs[i] - u.excluded[i]);
    x.push_back(std::log(u.epsilons[i]));
    var.push_back((1 - u.fraction[i]) / (M * u.fraction[i]));
  }
  double mx = 0;
  for (double v : x) mx += v;
  mx /= static_cast<double>(x.size());
  double sxx = 0, s2 = 0;
  for (double v : x) sxx += (v - mx) * (v - mx);
  for (std::size_t i = 0; i < x.size(); ++i) s2 += (x[i] - mx) * (x[i] - mx) / (sxx * sxx) * var[i];
  return std::sqrt(s2);
}

}  // namespace

TEST_CASE("Starts are uniform in the scan's rectangle and their twins epsilon away in its scaled units",
          "[basins][uncertainty]") {
  const ScanSpec scan = rectangle(-2, 2, 10, 11);
  const UncertaintySettings s{{0.1, 0.001}, 20000};
  const auto starts = uncertainty_starts(scan, s, 5);
  REQUIRE(starts.size() == 2 * 2 * 20000);
  CHECK(starts == uncertainty_starts(scan, s, 5));
  CHECK(starts != uncertainty_starts(scan, s, 6));
  double mean_x = 0, mean_y = 0, mean_cos2 = 0, worst_distance = 0;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t j = 0; j < 20000; ++j) {
      const auto& a = starts[2 * (i * 20000 + j)];
      const auto& b = starts[2 * (i * 20000 + j) + 1];
      if (a[0] < -2 || a[0] > 2 || a[1] < 10 || a[1] > 11) ++outside;
      const double dx = (b[0] - a[0]) / 4, dy = (b[1] - a[1]) / 1;
      worst_distance = std::max(worst_distance, std::abs(std::hypot(dx, dy) / s.epsilons[i] - 1));
      mean_x += a[0] / 40000, mean_y += a[1] / 40000;
      mean_cos2 += dx * dx / (dx * dx + dy * dy) / 40000;
    }
  CHECK(outside == 0);
  CHECK(worst_distance < 1e-9);   // in units of each axis's range
  // Uniform: means of U(-2, 2) and U(10, 11), sd 4 / sqrt(12) and 1 / sqrt(12) over sqrt(40000);
  // a uniform direction has <cos^2> = 1/2, sd 1 / sqrt(8) over sqrt(40000).
  CHECK(std::abs(mean_x) < 4 * 4 / std::sqrt(12.0) / 200);
  CHECK(std::abs(mean_y - 10.5) < 4 / std::sqrt(12.0) / 200);
  CHECK(std::abs(mean_cos2 - 0.5) < 4 / std::sqrt(8.0) / 200);
}

TEST_CASE("The estimator finds f = (2/pi) L epsilon and alpha = 1 on a smooth curve, alpha = 2 - s on a Weierstrass graph",
          "[basins][uncertainty]") {
  const ScanSpec scan = rectangle(-2, 2, 10, 11);   // unequal ranges: epsilon is scaled per axis
  const std::vector<bool> settled_only{false, false};
  SECTION("a sine curve") {
    auto g = [](double x) { return 0.5 + 0.2 * std::sin(2 * std::numbers::pi * x); };
    // Its length in the unit square, by the midpoint rule on 10^5 pieces.
    double L = 0;
    for (int i = 0; i < 100000; ++i) {
      const double x = (i + 0.5) / 100000.0;
      L += std::hypot(1.0, 0.4 * std::numbers::pi * std::cos(2 * std::numbers::pi * x)) / 100000.0;
    }
    const UncertaintySettings s{{1e-2, 3e-3, 1e-3, 3e-4}, 200000};
    const auto starts = uncertainty_starts(scan, s, 1);
    const UncertaintyResult u = measure_uncertainty(s, side_labels(scan, starts, g), settled_only);
    for (std::size_t i = 0; i < s.epsilons.size(); ++i) {
      const double want = 2 / std::numbers::pi * L * s.epsilons[i];
      INFO("epsilon " << s.epsilons[i] << ": f " << u.fraction[i] << " +- " << u.fraction_error[i] << ", (2/pi) L epsilon " << want);
      CHECK(u.excluded[i] == 0);
      CHECK(std::abs(u.fraction[i] - want) < 4 * std::sqrt(want * (1 - want) / 200000));
    }
    REQUIRE(u.alpha);
    REQUIRE(u.alpha_error);
    const double sigma = binomial_slope_error(u);
    INFO("alpha " << *u.alpha << " +- " << *u.alpha_error << " (binomial " << sigma << ")");
    CHECK(std::abs(*u.alpha - 1) < 4 * sigma);
    CHECK(*u.dimension() == Approx(2 - *u.alpha));
    CHECK(u.message.empty());
  }
  SECTION("a Weierstrass graph") {
    // 14 terms: the finest wiggle, 4^-13 = 1.5e-8, lies far below the smallest epsilon.
    auto g = [](double x) {
      double w = 0, a = 1, b = 1;
      for (int k = 0; k < 14; ++k, a *= 0.5, b *= 4) w += a * std::cos(2 * std::numbers::pi * b * x);
      return 0.5 + 0.2 * w;
    };
    const UncertaintySettings s{{1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5}, 40000};
    const auto starts = uncertainty_starts(scan, s, 1);
    const UncertaintyResult u = measure_uncertainty(s, side_labels(scan, starts, g), settled_only);
    REQUIRE(u.alpha);
    const double sigma = binomial_slope_error(u);
    INFO("alpha " << *u.alpha << " +- " << *u.alpha_error << " (binomial " << sigma << ")");
    CHECK(std::abs(*u.alpha - 0.5) < 0.1);
    CHECK(*u.dimension() == Approx(1.5).margin(0.1));
  }
}

TEST_CASE("Pairs with an unsettled start are excluded, and alpha needs two epsilons with f > 0", "[basins][uncertainty]") {
  // Attractor 2 is the unsettled entry. Epsilon 0: pairs (0, 1) uncertain, (0, 2) excluded,
  // (1, 1) certain; epsilon 1: (0, 0), (2, 2), (1, 1).
  const UncertaintySettings s{{0.1, 0.01}, 3};
  const UncertaintyResult u = measure_uncertainty(s, {0, 1, 0, 2, 1, 1, 0, 0, 2, 2, 1, 1}, {false, false, true});
  CHECK(u.uncertain == std::vector<std::size_t>{1, 0});
  CHECK(u.excluded == std::vector<std::size_t>{1, 1});
  CHECK(u.fraction[0] == 0.5);
  CHECK(u.fraction_error[0] == Approx(0.5 / std::sqrt(2.0)));
  CHECK(u.fraction[1] == 0.0);
  CHECK(u.fitted == 1);
  CHECK_FALSE(u.alpha);
  CHECK_FALSE(u.dimension());
  CHECK(u.message.find("undefined") != std::string::npos);
  // Every pair excluded: f is not a number, and that epsilon is not fitted either.
  const UncertaintyResult none = measure_uncertainty({{0.1}, 1}, {2, 0}, {false, false, true});
  CHECK(std::isnan(none.fraction[0]));
  CHECK(none.fitted == 0);
}

TEST_CASE("The overdamped Hooke governor's basins are parted by smooth curves: alpha = 1", "[basins][uncertainty]") {
  // test_governor.cpp's link with c = 300 instead of 20. At c = 20 the starts spiral out of the
  // unstable hanging state (the Coriolis force of the turning frame against the damping) and the
  // four basins wind round it as interleaved spiral arms, several turns over [-1, 1]^2, so
  // epsilon >= 1e-4 sees the arms' spacing, not the asymptotic scaling. At c = 300 the arms turn
  // little: four smooth curves from the centre to the edges of the square, stable manifolds of
  // the saddles between neighbouring tilted states, of length about 3.5 in the unit square.
  test::LinkCase c;
  c.kinematics = "hooke";
  c.omega = 2.0;
  c.damping = 300;
  BasinSettings s;
  s.settle.transient = 30;
  s.settle.periods = 1500;
  s.uncertainty = UncertaintySettings{{0.1, 0.05, 0.025, 0.0125}, 800};
  const BasinResult r = find_attractors(test::link_spec(c), s);
  REQUIRE(r.attractors.size() == 4);   // the pairs found no attractor the grid had not
  REQUIRE(r.uncertainty);
  const UncertaintyResult& u = *r.uncertainty;
  for (std::size_t i = 0; i < u.epsilons.size(); ++i) {
    INFO("epsilon " << u.epsilons[i] << ": f = " << u.fraction[i] << " +- " << u.fraction_error[i]);
    CHECK(u.excluded[i] == 0);
    CHECK(u.uncertain[i] > 0);
  }
  REQUIRE(u.alpha);
  REQUIRE(u.alpha_error);
  // The spread of the fit is the binomial one: 3 of its standard errors (about 0.1 with 800 pairs).
  const double sigma = binomial_slope_error(u);
  INFO("alpha " << *u.alpha << " +- " << *u.alpha_error << " (binomial " << sigma << ")");
  CHECK(sigma < 0.15);
  CHECK(std::abs(*u.alpha - 1) < 3 * sigma);
  CHECK(*u.alpha_error < 3 * sigma);
}

namespace {

struct Run {
  int status;
  std::string out, err;
};

// The command-line runs: the governor (c = 20) and the paper's damped link (one attractor, rest) on
// 4 x 4 grids, in a folder of their own.
const fs::path& folder() {
  static const fs::path dir = [] {
    const fs::path d = testing::work_dir("cardan_uncertainty_cli", "run");
    test::LinkCase gov;
    gov.kinematics = "hooke";
    gov.omega = 2.0;
    std::ofstream(d / "gov.toml") << "[scene]\nname = \"gov\"\n" << test::link_scene(gov);
    std::ofstream(d / "rest.toml") << "[scene]\nname = \"rest\"\n" << test::link_scene(test::LinkCase{});
    return d;
  }();
  return dir;
}

// Runs cardan in the folder, keeping standard output too.
Run run_cardan(const std::string& args) {
  const fs::path out = folder() / "stdout.txt", err = folder() / "stderr.txt";
  const std::string cmd = "cd '" + folder().string() + "' && '" CARDAN_BINARY "' " + args + " > '" + out.string() + "' 2> '" +
                          err.string() + "'";
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, testing::read_file(out), testing::read_file(err)};
}

const std::string budget = " --transient 30 --periods 1500";

}  // namespace

TEST_CASE("cardan attractors --uncertainty: one attractor leaves f = 0 and alpha undefined", "[basins][uncertainty][cli]") {
  const Run r = run_cardan("attractors rest.toml --uncertainty --epsilons 0.1,0.01 --uncertainty-starts 30 --json out/rest.json" + budget);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(testing::read_file(folder() / "out/rest.json"));
  REQUIRE(j["attractors"].size() == 1);
  const auto& u = j["uncertainty"];
  CHECK(u["epsilons"] == nlohmann::json::array({0.1, 0.01}));
  CHECK(u["pairs"] == nlohmann::json::array({30, 30}));
  CHECK(u["uncertain"] == nlohmann::json::array({0, 0}));
  CHECK(u["excluded"] == nlohmann::json::array({0, 0}));
  CHECK(u["fraction"] == nlohmann::json::array({0.0, 0.0}));
  CHECK(u["alpha"].is_null());
  CHECK(u["alpha_error"].is_null());
  CHECK(u["dimension"].is_null());
  CHECK(u["message"].get<std::string>().find("alpha undefined: f = 0 at every epsilon") != std::string::npos);
  CHECK(r.out.find("alpha undefined") != std::string::npos);
}

TEST_CASE("cardan attractors --uncertainty writes the same bytes for any --threads, its arithmetic redone from the counts",
          "[basins][uncertainty][cli]") {
  const std::string args = " --uncertainty --epsilons 0.1,0.03,0.01 --uncertainty-starts 40 -q" + budget;
  const Run one = run_cardan("attractors gov.toml --threads 1 --json out/one.json" + args);
  INFO(one.err);
  REQUIRE(one.status == 0);
  const Run two = run_cardan("attractors gov.toml --threads 2 --json out/two.json" + args);
  INFO(two.err);
  REQUIRE(two.status == 0);
  const std::string text = testing::read_file(folder() / "out/one.json");
  CHECK(text == testing::read_file(folder() / "out/two.json"));
  const Run plain = run_cardan("attractors gov.toml --threads 2 --json out/plain.json -q" + budget);
  REQUIRE(plain.status == 0);

  const nlohmann::json j = nlohmann::json::parse(text);
  const nlohmann::json p = nlohmann::json::parse(testing::read_file(folder() / "out/plain.json"));
  // The pairs come after the grid: its labels and attractors are those of a run without them.
  CHECK(j["grid"]["labels"] == p["grid"]["labels"]);
  CHECK(j["attractors"].size() == p["attractors"].size());
  CHECK(j["provenance"]["attractors.uncertainty"] == "40 pairs per epsilon, seed 1");
  const auto& u = j["uncertainty"];
  std::vector<double> x, y;
  for (std::size_t i = 0; i < 3; ++i) {
    const double M = u["pairs"][i].get<double>() - u["excluded"][i].get<double>();
    const double f = u["uncertain"][i].get<double>() / M;
    CHECK(u["pairs"][i] == 40);
    CHECK(u["fraction"][i].get<double>() == Approx(f).epsilon(1e-15));
    CHECK(u["fraction_error"][i].get<double>() == Approx(std::sqrt(f * (1 - f) / M)).epsilon(1e-15));
    if (f > 0) x.push_back(std::log(u["epsilons"][i].get<double>())), y.push_back(std::log(f));
  }
  REQUIRE(x.size() == 3);   // the governor's spiral arms: pairs 0.01 apart part too
  // The least-squares slope and its residual standard error, written out for three points.
  const double mx = (x[0] + x[1] + x[2]) / 3, my = (y[0] + y[1] + y[2]) / 3;
  double sxx = 0, sxy = 0;
  for (int i = 0; i < 3; ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  const double b = sxy / sxx;
  double ss = 0;
  for (int i = 0; i < 3; ++i) ss += std::pow(y[i] - my - b * (x[i] - mx), 2);
  CHECK(u["alpha"].get<double>() == Approx(b).epsilon(1e-12));
  CHECK(u["alpha_error"].get<double>() == Approx(std::sqrt(ss / 1 / sxx)).epsilon(1e-9));
  CHECK(u["dimension"].get<double>() == Approx(2 - b).epsilon(1e-12));
  CHECK(u["fitted"] == 3);
  CHECK_FALSE(u.contains("message"));
  CHECK(u["direction"].get<std::string>().find("epsilon") != std::string::npos);
}

TEST_CASE("cardan attractors --uncertainty refuses bad epsilons and counts, naming the option", "[basins][uncertainty][cli]") {
  struct Case {
    std::string args;
    std::vector<std::string> says;
  };
  for (const Case& c : {Case{"--uncertainty --epsilons 0", {"--epsilons 0", "(0, 1)"}},
                        Case{"--uncertainty --epsilons 0.1,1", {"--epsilons 1", "(0, 1)"}},
                        Case{"--uncertainty --epsilons=-0.01", {"--epsilons -0.01"}},
                        Case{"--uncertainty --epsilons 0.1,0.1", {"--epsilons", "once"}},
                        Case{"--uncertainty --uncertainty-starts 0", {"--uncertainty-starts 0", "> 0"}},
                        Case{"--epsilons 0.1", {"--epsilons", "--uncertainty"}},
                        Case{"--uncertainty-starts 10", {"--uncertainty-starts", "--uncertainty"}}}) {
    const Run r = run_cardan("attractors gov.toml " + c.args + " --json out/bad.json");
    INFO(c.args << ": " << r.err);
    CHECK(r.status == 2);
    for (const auto& s : c.says) CHECK(r.err.find(s) != std::string::npos);
    CHECK_FALSE(fs::exists(folder() / "out/bad.json"));
  }
}
