// Forward-mode dual numbers with K directional derivatives, for exact tangents of the dynamics.
//
// A Dual<K> is v + sum_k d_k eps_k with eps_j eps_k = 0: carried through any arithmetic it gives
// the value and its derivatives along K directions at once. The value part of every operation is
// the plain double operation, so a computation on duals yields bit for bit the values the same
// code gives on doubles. Mixed operations with double constants do not touch the derivatives of
// the constant (they have none). Usable as an Eigen scalar (traits below).
#pragma once

#include <Eigen/Core>

#include "model/sincos.hpp"

namespace cardan {

template <int K>
struct Dual {
  static_assert(K >= 1, "a dual number needs at least one direction");
  // Value and derivatives packed in SSE2 pairs, (v, d_0), (d_1, d_2), ...: sums and products by
  // constants take one instruction per pair, value included. An even K leaves the last lane
  // spare; it stays zero (or at least finite) and is never read.
  using Pair = double __attribute__((vector_size(16)));
  static constexpr int kPairs = (K + 2) / 2;
  Pair p[kPairs];

  Dual() = default;  // uninitialised, like a double
  constexpr Dual(double value) : p{} { p[0][0] = value; }

  double value() const { return p[0][0]; }
  double deriv(int k) const { return p[(k + 1) / 2][(k + 1) % 2]; }
  void set_value(double x) { p[0][0] = x; }
  void set_deriv(int k, double x) { p[(k + 1) / 2][(k + 1) % 2] = x; }

  Dual& operator+=(const Dual& o) {
    for (int j = 0; j < kPairs; ++j) p[j] += o.p[j];
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    for (int j = 0; j < kPairs; ++j) p[j] -= o.p[j];
    return *this;
  }
  Dual& operator+=(double s) {
    p[0][0] += s;
    return *this;
  }

  friend Dual operator+(const Dual& a, const Dual& b) {
    Dual r;
    for (int j = 0; j < kPairs; ++j) r.p[j] = a.p[j] + b.p[j];
    return r;
  }
  friend Dual operator-(const Dual& a, const Dual& b) {
    Dual r;
    for (int j = 0; j < kPairs; ++j) r.p[j] = a.p[j] - b.p[j];
    return r;
  }
  friend Dual operator-(const Dual& a) {
    Dual r;
    for (int j = 0; j < kPairs; ++j) r.p[j] = -a.p[j];
    return r;
  }
  // (a b)' = a' b + a b'. In the first pair the a b' term's value slot is set to -0.0, which
  // added to any x leaves x (even -0.0), so the value is exactly a.v * b.v.
  friend Dual operator*(const Dual& a, const Dual& b) {
    const double av = a.value(), bv = b.value();
    Dual r;
    Pair t = av * b.p[0];
    t[0] = -0.0;
    r.p[0] = a.p[0] * bv + t;
    for (int j = 1; j < kPairs; ++j) r.p[j] = a.p[j] * bv + av * b.p[j];
    return r;
  }
  // (a / b)' = (a' - (a / b) b') / b.
  friend Dual operator/(const Dual& a, const Dual& b) {
    Dual r;
    const double v = a.value() / b.value(), inv = 1.0 / b.value();
    for (int j = 0; j < kPairs; ++j) r.p[j] = (a.p[j] - v * b.p[j]) * inv;
    r.p[0][0] = v;
    return r;
  }
  friend Dual operator+(const Dual& a, double s) {
    Dual r = a;
    r.p[0][0] = a.value() + s;
    return r;
  }
  friend Dual operator+(double s, const Dual& a) {
    Dual r = a;
    r.p[0][0] = s + a.value();
    return r;
  }
  friend Dual operator-(const Dual& a, double s) {
    Dual r = a;
    r.p[0][0] = a.value() - s;
    return r;
  }
  friend Dual operator-(double s, const Dual& a) {
    Dual r = -a;
    r.p[0][0] = s - a.value();
    return r;
  }
  friend Dual operator*(const Dual& a, double s) {
    Dual r;
    for (int j = 0; j < kPairs; ++j) r.p[j] = a.p[j] * s;
    return r;
  }
  friend Dual operator*(double s, const Dual& a) {
    Dual r;
    for (int j = 0; j < kPairs; ++j) r.p[j] = s * a.p[j];
    return r;
  }
  friend Dual operator/(const Dual& a, double s) {
    Dual r;
    const double inv = 1.0 / s;
    for (int j = 0; j < kPairs; ++j) r.p[j] = a.p[j] * inv;
    r.p[0][0] = a.value() / s;
    return r;
  }
};

// f(x) with f(x.v) = fv and f'(x.v) = dv: the chain rule on every direction.
template <int K>
Dual<K> chain_rule(const Dual<K>& x, double fv, double dv) {
  Dual<K> r;
  for (int j = 0; j < Dual<K>::kPairs; ++j) r.p[j] = dv * x.p[j];
  r.p[0][0] = fv;
  return r;
}

template <int K>
Dual<K> sin(const Dual<K>& x) {
  return chain_rule(x, std::sin(x.value()), std::cos(x.value()));
}
template <int K>
Dual<K> cos(const Dual<K>& x) {
  return chain_rule(x, std::cos(x.value()), -std::sin(x.value()));
}

namespace detail {
// sin and cos of a joint angle (sincos.hpp) with their derivatives.
template <int K>
inline void sin_cos(const Dual<K>& x, Dual<K>& s, Dual<K>& c) {
  double sv, cv;
  sin_cos(x.value(), sv, cv);
  s = chain_rule(x, sv, cv);
  c = chain_rule(x, cv, -sv);
}
}  // namespace detail

// The value of a double or a dual.
inline double value_of(double x) { return x; }
template <int K>
double value_of(const Dual<K>& x) {
  return x.value();
}

}  // namespace cardan

namespace Eigen {

template <int K>
struct NumTraits<cardan::Dual<K>> : NumTraits<double> {
  using Real = cardan::Dual<K>;
  using NonInteger = cardan::Dual<K>;
  using Nested = cardan::Dual<K>;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1 + K,
    AddCost = 1 + K,
    MulCost = 1 + 3 * K,
  };
};

// Products and sums of dual matrices with double scalars.
template <int K, class Op>
struct ScalarBinaryOpTraits<cardan::Dual<K>, double, Op> {
  using ReturnType = cardan::Dual<K>;
};
template <int K, class Op>
struct ScalarBinaryOpTraits<double, cardan::Dual<K>, Op> {
  using ReturnType = cardan::Dual<K>;
};

}  // namespace Eigen
