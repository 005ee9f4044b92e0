// Order conditions of the Runge-Kutta tableaus: for every rooted tree t with |t| <= p,
// b . Phi(t) = 1 / gamma(t) (Butcher), with Phi(leaf) = 1, Phi([t1..tm])_i = prod_k (A Phi(t_k))_i
// and gamma([t1..tm]) = |t| prod_k gamma(t_k). A Phi(leaf) is taken as c, as the stepper uses it
// (explicit_rk.hpp writes each stage as c_i k_1 + sum_j a_ij (k_j - k_1)); the row sums are
// checked against c separately, to the rounding of the row's coefficients. The trees are generated here and counted against
// the known numbers of rooted trees (OEIS A000081). Each propagated and each embedded weight
// vector must satisfy all conditions of its order and violate some condition of the next order.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "integrate/dop853.hpp"
#include "integrate/verner.hpp"

using namespace cardan::rk;

namespace {

struct Tree {
  int order;
  double gamma;
  std::vector<int> children;  // indices into the forest, non-decreasing
};

// All rooted trees with up to max_order vertices, by increasing order.
std::vector<Tree> forest(int max_order) {
  std::vector<Tree> trees{{1, 1.0, {}}};
  for (int n = 2; n <= max_order; ++n) {
    const std::size_t before = trees.size();
    std::vector<int> picked;
    // Multisets of existing trees (order < n) whose orders sum to n - 1.
    auto gen = [&](auto&& self, int remaining, std::size_t min_index) -> void {
      if (remaining == 0) {
        double g = n;
        for (int c : picked) g *= trees[c].gamma;
        trees.push_back({n, g, picked});
        return;
      }
      for (std::size_t i = min_index; i < before; ++i) {
        if (trees[i].order > remaining) continue;
        picked.push_back(static_cast<int>(i));
        self(self, remaining - trees[i].order, i);
        picked.pop_back();
      }
    };
    gen(gen, n - 1, 0);
  }
  return trees;
}

template <std::size_t S>
using Matrix = std::array<std::array<double, S>, S>;
template <std::size_t S>
using Vector = std::array<double, S>;

// Largest |b . Phi(t) - 1/gamma(t)| over the trees of each order 1..max_order (index = order),
// evaluated in long double so that the cancellations among large coefficients (Vern6's reach 200)
// do not hide or fake defects of the double coefficients themselves.
template <std::size_t S>
std::vector<double> residuals(const Matrix<S>& a, const Vector<S>& c, const Vector<S>& b, int max_order) {
  const auto trees = forest(max_order);
  std::vector<std::array<long double, S>> phi(trees.size()), aphi(trees.size());
  std::vector<double> worst(static_cast<std::size_t>(max_order + 1), 0.0);
  for (std::size_t t = 0; t < trees.size(); ++t) {
    for (std::size_t i = 0; i < S; ++i) {
      long double p = 1.0L;
      for (int ch : trees[t].children) p *= aphi[static_cast<std::size_t>(ch)][i];
      phi[t][i] = p;
    }
    for (std::size_t i = 0; i < S; ++i) {
      long double s = 0.0L;
      for (std::size_t j = 0; j < i; ++j) s += static_cast<long double>(a[i][j]) * phi[t][j];
      aphi[t][i] = trees[t].order == 1 ? static_cast<long double>(c[i]) : s;
    }
    long double s = 0.0L;
    for (std::size_t i = 0; i < S; ++i) s += static_cast<long double>(b[i]) * phi[t][i];
    auto& w = worst[static_cast<std::size_t>(trees[t].order)];
    w = std::max(w, static_cast<double>(std::abs(s - 1.0L / static_cast<long double>(trees[t].gamma))));
  }
  return worst;
}

template <std::size_t S>
Vector<S> minus(const Vector<S>& x, const Vector<S>& y) {
  Vector<S> r{};
  for (std::size_t i = 0; i < S; ++i) r[i] = x[i] - y[i];
  return r;
}

// Checks that w has exactly order p for the tableau's A: conditions up to p hold to tol, and
// some condition of order p + 1 fails by far more (Verner's principal error terms are small).
template <std::size_t S>
void check_order(const Matrix<S>& a, const Vector<S>& c, const Vector<S>& w, int p, double tol) {
  const auto r = residuals(a, c, w, p + 1);
  for (int k = 1; k <= p; ++k) {
    INFO("order " << k << " residual " << r[static_cast<std::size_t>(k)]);
    CHECK(r[static_cast<std::size_t>(k)] < tol);
  }
  INFO("order " << p + 1 << " residual " << r[static_cast<std::size_t>(p + 1)]);
  CHECK(r[static_cast<std::size_t>(p + 1)] > 1e-8);
}

// c_i = sum_j a_ij, to a few roundings of the row's coefficients.
template <class T>
void check_row_sums() {
  for (int i = 0; i < T::stages; ++i) {
    double s = 0.0, size = 0.0;
    for (int j = 0; j < i; ++j) s += T::a[i][j], size += std::abs(T::a[i][j]);
    INFO("stage " << i + 1 << ": sum " << s << " c " << T::c[i]);
    CHECK(std::abs(s - T::c[i]) <= 4e-16 * (size + 1.0));
  }
}

// An FSAL tableau's last row is b and its last node 1.
template <class T>
void check_fsal() {
  if constexpr (T::fsal) {
    CHECK(T::c[T::stages - 1] == 1.0);
    for (int j = 0; j < T::stages; ++j) CHECK(T::a[T::stages - 1][j] == T::b[j]);
  }
}

}  // namespace

TEST_CASE("rooted trees are counted as in OEIS A000081", "[rk]") {
  const auto trees = forest(10);
  const std::array<int, 11> expected = {0, 1, 1, 2, 4, 9, 20, 48, 115, 286, 719};
  for (int n = 1; n <= 10; ++n) {
    const auto count = std::count_if(trees.begin(), trees.end(), [&](const Tree& t) { return t.order == n; });
    INFO("order " << n);
    CHECK(count == expected[static_cast<std::size_t>(n)]);
  }
}

TEST_CASE("Verner 6(5): order conditions", "[rk][tableau]") {
  using T = Vern6Tableau;
  check_row_sums<T>();
  check_fsal<T>();
  // The correctly rounded coefficients themselves leave defects of ~7e-13 (b up to 176 times
  // a up to 208 times an ulp), which no double tableau of this pair can avoid.
  check_order(T::a, T::c, T::b, 6, 2e-12);
  check_order(T::a, T::c, minus(T::b, T::e), 5, 2e-12);
}

TEST_CASE("Verner 8(7): order conditions", "[rk][tableau]") {
  using T = Vern8Tableau;
  check_row_sums<T>();
  check_order(T::a, T::c, T::b, 8, 1e-13);
  check_order(T::a, T::c, minus(T::b, T::e), 7, 1e-13);
}

TEST_CASE("Verner 9(8): order conditions", "[rk][tableau]") {
  using T = Vern9Tableau;
  check_row_sums<T>();
  check_order(T::a, T::c, T::b, 9, 1e-14);
  check_order(T::a, T::c, minus(T::b, T::e), 8, 1e-14);
}

TEST_CASE("DOP853: order conditions of the 8th-order, 5th-order and 3rd-order weights", "[rk][tableau]") {
  using T = Dop853Tableau;
  check_row_sums<T>();
  check_order(T::a, T::c, T::b, 8, 1e-13);
  check_order(T::a, T::c, minus(T::b, T::e5), 5, 1e-13);
  check_order(T::a, T::c, T::bhh, 3, 1e-13);
  for (int i = 0; i < T::stages; ++i) CHECK(T::e3[i] == T::b[i] - T::bhh[i]);
}
