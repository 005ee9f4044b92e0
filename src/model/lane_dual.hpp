// Dual numbers over lanes: Dual<1> (dual.hpp) with a lane vector (lanes.hpp) in each of its two
// parts, so W trajectories carry one directional derivative each through the dynamics at once.
//
// Every operation does, per lane, what Dual<1>'s does to its (value, derivative) pair, with the
// same IEEE operations in the same order: a product's value is a.v b.v (Dual<1> adds -0.0 to it,
// which changes no double), its derivative a.d b.v + a.v b.d; a quotient's derivative
// (a.d - (a.v / b.v) b.d) (1 / b.v); sums, differences and products by constants part by part.
// So lane l of a computation on LaneDual<V> is bit for bit that computation on Dual<1> from lane
// l's inputs (tests/sim/test_lanes.cpp compares them). Model parameters next to these are
// lanes (one model per lane), and act as Dual<1>'s double constants do.
#pragma once

#include <type_traits>

#include <Eigen/Core>

#include "model/chain.hpp"
#include "model/lanes.hpp"

namespace cardan {

template <class V>
struct LaneDual;

// What stands beside a LaneDual<V> as a constant: a number (as Dual<1> takes it, converted to
// double), or lanes of parameters.
template <class C, class V>
concept LaneConstant = std::is_arithmetic_v<C> || std::is_same_v<C, V>;

template <class V>
struct LaneDual {
  V v, d;

  LaneDual() = default;  // uninitialised, like a double
  LaneDual(double x) : v(x), d(0.0) {}
  LaneDual(const V& x) : v(x), d(0.0) {}
  LaneDual(const V& value, const V& deriv) : v(value), d(deriv) {}

  const V& value() const { return v; }

  LaneDual& operator+=(const LaneDual& o) {
    v += o.v;
    d += o.d;
    return *this;
  }
  LaneDual& operator-=(const LaneDual& o) {
    v -= o.v;
    d -= o.d;
    return *this;
  }
  // Dual<1>'s += double: the value alone (adding a zero derivative could turn -0.0 into +0.0).
  template <class C>
  LaneDual& operator+=(const C& s) requires LaneConstant<C, V> {
    v += V(s);
    return *this;
  }

  friend LaneDual operator+(const LaneDual& a, const LaneDual& b) { return {a.v + b.v, a.d + b.d}; }
  friend LaneDual operator-(const LaneDual& a, const LaneDual& b) { return {a.v - b.v, a.d - b.d}; }
  friend LaneDual operator-(const LaneDual& a) { return {-a.v, -a.d}; }
  friend LaneDual operator*(const LaneDual& a, const LaneDual& b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
  friend LaneDual operator/(const LaneDual& a, const LaneDual& b) {
    const V q = a.v / b.v, inv = 1.0 / b.v;
    return {q, (a.d - q * b.d) * inv};
  }

  // With a constant C (a double, or lanes of parameters): the derivative is untouched by sums.
  template <class C>
  friend LaneDual operator+(const LaneDual& a, const C& s) requires LaneConstant<C, V> { return {a.v + s, a.d}; }
  template <class C>
  friend LaneDual operator+(const C& s, const LaneDual& a) requires LaneConstant<C, V> { return {s + a.v, a.d}; }
  template <class C>
  friend LaneDual operator-(const LaneDual& a, const C& s) requires LaneConstant<C, V> { return {a.v - s, a.d}; }
  template <class C>
  friend LaneDual operator-(const C& s, const LaneDual& a) requires LaneConstant<C, V> { return {s - a.v, -a.d}; }
  template <class C>
  friend LaneDual operator*(const LaneDual& a, const C& s) requires LaneConstant<C, V> { return {a.v * s, a.d * s}; }
  template <class C>
  friend LaneDual operator*(const C& s, const LaneDual& a) requires LaneConstant<C, V> { return {s * a.v, s * a.d}; }
  template <class C>
  friend LaneDual operator/(const LaneDual& a, const C& s) requires LaneConstant<C, V> {
    const V inv = 1.0 / V(s);
    return {a.v / s, a.d * inv};
  }
};

// f(x) with f(x.v) = fv, f'(x.v) = dv (dual.hpp's chain_rule).
template <class V>
inline LaneDual<V> chain_rule(const LaneDual<V>& x, const V& fv, const V& dv) {
  return {fv, dv * x.d};
}
template <class V>
inline LaneDual<V> sin(const LaneDual<V>& x) {
  return chain_rule(x, sin(x.v), cos(x.v));
}
template <class V>
inline LaneDual<V> cos(const LaneDual<V>& x) {
  return chain_rule(x, cos(x.v), -sin(x.v));
}

template <class V>
inline const V& value_of(const LaneDual<V>& x) {
  return x.v;
}

namespace detail {

template <class V>
struct ParamOf<LaneDual<V>> {
  using type = V;
};

// sin and cos of a joint angle with their derivatives (dual.hpp's sin_cos).
template <class V>
inline void sin_cos(const LaneDual<V>& x, LaneDual<V>& s, LaneDual<V>& c) {
  V sv, cv;
  sin_cos(x.v, sv, cv);
  s = chain_rule(x, sv, cv);
  c = chain_rule(x, cv, -sv);
}

// chain.hpp's dot for duals: the value is the double dot of the values, which the products
// and sums below give as they stand.
template <class V>
inline LaneDual<V> dot(const Vec3<LaneDual<V>>& a, const Vec3<LaneDual<V>>& b) {
  return a.x() * b.x() + a.y() * b.y() + a.z() * b.z();
}

}  // namespace detail

}  // namespace cardan

namespace Eigen {

template <class V>
struct NumTraits<cardan::LaneDual<V>> : NumTraits<double> {
  using Real = cardan::LaneDual<V>;
  using NonInteger = cardan::LaneDual<V>;
  using Nested = cardan::LaneDual<V>;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 2,
    AddCost = 2,
    MulCost = 4,
  };
};

template <class V, class Op>
struct ScalarBinaryOpTraits<cardan::LaneDual<V>, double, Op> {
  using ReturnType = cardan::LaneDual<V>;
};
template <class V, class Op>
struct ScalarBinaryOpTraits<double, cardan::LaneDual<V>, Op> {
  using ReturnType = cardan::LaneDual<V>;
};
template <int W, class Tag, class Op>
struct ScalarBinaryOpTraits<cardan::LaneDual<cardan::Lanes<W, Tag>>, cardan::Lanes<W, Tag>, Op> {
  using ReturnType = cardan::LaneDual<cardan::Lanes<W, Tag>>;
};
template <int W, class Tag, class Op>
struct ScalarBinaryOpTraits<cardan::Lanes<W, Tag>, cardan::LaneDual<cardan::Lanes<W, Tag>>, Op> {
  using ReturnType = cardan::LaneDual<cardan::Lanes<W, Tag>>;
};

}  // namespace Eigen
