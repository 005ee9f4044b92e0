// Lane vectors: W doubles worked on together, one trajectory per lane (docs/ensembles.md).
//
// Lanes<W, Tag> is a scalar for the code templated on S (chain.hpp, forward.hpp, equations.hpp,
// mass_solve.hpp, closed_form.hpp, and the Runge-Kutta stages of integrate/explicit_rk.hpp). Every
// operation acts on each lane alone with the IEEE operation a double uses: + - * / and negation,
// comparisons (a mask per lane), abs (the sign bit cleared), max and min selecting as std::max and
// std::min do, sqrt. So code written once for S gives in lane l, bit for bit, what it gives on
// doubles from lane l's inputs: the same operations in the same order, none fused
// (-ffp-contract=off on both sides), none across lanes. What has no lane instruction (libm's sin,
// cos) is called lane by lane; sin_cos of joint and drive angles evaluates the argument reduction
// and the msun polynomials of sincos.hpp on all lanes at once (the same arithmetic), and libm's
// sincos on the lanes beyond their range, exactly as the scalar sin_cos decides per angle.
//
// W is 2 or 4 (GCC vector extensions: one SSE2 register, or one AVX register when the translation
// unit is compiled with -mavx2). Tag tells apart the instantiations of translation units built for
// different instruction sets: the AVX2 unit passes a type of its own anonymous namespace, so every
// function it instantiates on its lanes has internal linkage and the linker cannot hand AVX code
// to a caller running on a CPU without AVX.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <Eigen/Core>

#include "model/chain.hpp"
#include "model/sincos.hpp"

namespace cardan {

namespace detail {
// The vector of W doubles (a dependent vector_size is not possible in an alias). may_alias, as
// the intrinsics' types: lane-minor buffers of doubles are read as these vectors.
template <int W>
struct LaneVector;
template <>
struct LaneVector<2> {
  typedef double type __attribute__((vector_size(16), __may_alias__));
};
template <>
struct LaneVector<4> {
  typedef double type __attribute__((vector_size(32), __may_alias__));
};
// The lanes' bits as unsigned integers (by_quadrant: arithmetic on them wraps).
template <int W>
struct LaneBits;
template <>
struct LaneBits<2> {
  typedef std::uint64_t type __attribute__((vector_size(16)));
};
template <>
struct LaneBits<4> {
  typedef std::uint64_t type __attribute__((vector_size(32)));
};
}  // namespace detail

template <int W, class Tag = void>
struct Lanes {
  static_assert(W == 2 || W == 4, "lanes are SSE2 pairs or AVX quadruples");
  using Vec = typename detail::LaneVector<W>::type;
  using Mask = decltype(Vec{} < Vec{});  // per lane: all ones (true) or zero
  static constexpr int width = W;
  Vec v;

  Lanes() = default;  // uninitialised, like a double
  Lanes(double x) : v(broadcast(x)) {}
  explicit Lanes(Vec x) : v(x) {}

  double operator[](int l) const { return v[l]; }
  void set(int l, double x) { v[l] = x; }
  // W doubles from p, and back; p need not be aligned.
  static Lanes load(const double* p) {
    Lanes r;
    std::memcpy(&r.v, p, sizeof r.v);
    return r;
  }
  void store(double* p) const { std::memcpy(p, &v, sizeof v); }

  Lanes& operator+=(const Lanes& o) { v += o.v; return *this; }
  Lanes& operator-=(const Lanes& o) { v -= o.v; return *this; }

  friend Lanes operator+(const Lanes& a, const Lanes& b) { return Lanes(a.v + b.v); }
  friend Lanes operator-(const Lanes& a, const Lanes& b) { return Lanes(a.v - b.v); }
  friend Lanes operator*(const Lanes& a, const Lanes& b) { return Lanes(a.v * b.v); }
  friend Lanes operator/(const Lanes& a, const Lanes& b) { return Lanes(a.v / b.v); }
  friend Lanes operator-(const Lanes& a) { return Lanes(-a.v); }
  // Mixed with a double: the double stands in every lane (the conversion is exact).
  friend Lanes operator+(const Lanes& a, double s) { return Lanes(a.v + s); }
  friend Lanes operator+(double s, const Lanes& a) { return Lanes(s + a.v); }
  friend Lanes operator-(const Lanes& a, double s) { return Lanes(a.v - s); }
  friend Lanes operator-(double s, const Lanes& a) { return Lanes(s - a.v); }
  friend Lanes operator*(const Lanes& a, double s) { return Lanes(a.v * s); }
  friend Lanes operator*(double s, const Lanes& a) { return Lanes(s * a.v); }
  friend Lanes operator/(const Lanes& a, double s) { return Lanes(a.v / s); }
  friend Lanes operator/(double s, const Lanes& a) { return Lanes(s / a.v); }

  friend Mask operator<(const Lanes& a, const Lanes& b) { return a.v < b.v; }
  friend Mask operator<=(const Lanes& a, const Lanes& b) { return a.v <= b.v; }
  friend Mask operator>(const Lanes& a, const Lanes& b) { return a.v > b.v; }
  friend Mask operator==(const Lanes& a, const Lanes& b) { return a.v == b.v; }

 private:
  static Vec broadcast(double x) {
    Vec r;
    for (int l = 0; l < W; ++l) r[l] = x;
    return r;
  }
};

// Per lane m ? a : b.
template <int W, class Tag>
inline Lanes<W, Tag> select(const typename Lanes<W, Tag>::Mask& m, const Lanes<W, Tag>& a, const Lanes<W, Tag>& b) {
  return Lanes<W, Tag>(m ? a.v : b.v);
}

// Bit l set where lane l of a mask is.
template <int W, class Mask>
inline unsigned lane_bits(const Mask& m) {
#if defined(__AVX__)
  if constexpr (W == 4) return static_cast<unsigned>(__builtin_ia32_movmskpd256(std::bit_cast<detail::LaneVector<4>::type>(m)));
#endif
#if defined(__SSE2__)
  if constexpr (W == 2) return static_cast<unsigned>(__builtin_ia32_movmskpd(std::bit_cast<detail::LaneVector<2>::type>(m)));
#endif
  unsigned bits = 0;
  for (int l = 0; l < W; ++l)
    if (m[l]) bits |= 1u << l;
  return bits;
}

// 0 where the mask is set, else v.
template <int W, class Tag>
inline Lanes<W, Tag> zero_where(const typename Lanes<W, Tag>::Mask& zero, const Lanes<W, Tag>& v) {
  return Lanes<W, Tag>(zero ? typename Lanes<W, Tag>::Vec{} : v.v);
}

// |x|: the sign bit cleared, as fabs.
template <int W, class Tag>
inline Lanes<W, Tag> abs(const Lanes<W, Tag>& x) {
  using Mask = typename Lanes<W, Tag>::Mask;
  using Vec = typename Lanes<W, Tag>::Vec;
  return Lanes<W, Tag>(std::bit_cast<Vec>(std::bit_cast<Mask>(x.v) & 0x7fffffffffffffffLL));
}
// std::max(a, b) is (a < b) ? b : a: the same choice on NaN and on signed zeros.
template <int W, class Tag>
inline Lanes<W, Tag> max(const Lanes<W, Tag>& a, const Lanes<W, Tag>& b) {
  return Lanes<W, Tag>(a.v < b.v ? b.v : a.v);
}
template <int W, class Tag>
inline Lanes<W, Tag> sqrt(const Lanes<W, Tag>& x) {
  Lanes<W, Tag> r;
  for (int l = 0; l < W; ++l) r.set(l, std::sqrt(x[l]));
  return r;
}
// libm's sin and cos, lane by lane.
template <int W, class Tag>
inline Lanes<W, Tag> sin(const Lanes<W, Tag>& x) {
  Lanes<W, Tag> r;
  for (int l = 0; l < W; ++l) r.set(l, std::sin(x[l]));
  return r;
}
template <int W, class Tag>
inline Lanes<W, Tag> cos(const Lanes<W, Tag>& x) {
  Lanes<W, Tag> r;
  for (int l = 0; l < W; ++l) r.set(l, std::cos(x[l]));
  return r;
}

// The value of lanes (for the code that checks value_of(x) of a double or a dual).
template <int W, class Tag>
inline const Lanes<W, Tag>& value_of(const Lanes<W, Tag>& x) {
  return x;
}

namespace detail {
// Model parameters next to lanes are lanes: each lane has its own model (lane_model.hpp).
template <int W, class Tag>
struct ParamOf<Lanes<W, Tag>> {
  using type = Lanes<W, Tag>;
};
}  // namespace detail

// a . b, associated as the double dot of chain.hpp.
template <int W, class Tag>
inline Lanes<W, Tag> dot(const detail::Vec3<Lanes<W, Tag>>& a, const detail::Vec3<Lanes<W, Tag>>& b) {
  return a.x() * b.x() + a.y() * b.y() + a.z() * b.z();
}

// by_quadrant of sincos.hpp in every lane: n mod 4 from the low bits of `rounded`, the swap and the
// signs as masks (a negation is exact, as the scalar's).
template <int W, class Tag>
inline void by_quadrant(const Lanes<W, Tag>& rounded, const Lanes<W, Tag>& ks, const Lanes<W, Tag>& kc,
                        Lanes<W, Tag>& s, Lanes<W, Tag>& c) {
  using Mask = typename Lanes<W, Tag>::Mask;
  using Bits = typename detail::LaneBits<W>::type;
  const Bits n = std::bit_cast<Bits>(rounded.v), zero{};
  const Mask odd = (n & 1) != zero, negate_s = (n & 2) != zero, negate_c = ((n + 1) & 2) != zero;
  const auto sv = odd ? kc.v : ks.v, cv = odd ? ks.v : kc.v;
  s = Lanes<W, Tag>(negate_s ? -sv : sv);
  c = Lanes<W, Tag>(negate_c ? -cv : cv);
}

// sin_cos of sincos.hpp for lanes with an angle beyond pi/4: the reduction and the kernels on all
// lanes at once, the kernels alone where a lane is within pi/4, and libm's sincos lane by lane
// beyond kReducedMax (and for infinities and NaN). Out of line, as the scalar's.
template <int W, class Tag>
[[gnu::noinline]] void sin_cos_beyond(const Lanes<W, Tag>& x, Lanes<W, Tag>& s, Lanes<W, Tag>& c) {
  constexpr unsigned all = (1u << W) - 1;
  const Lanes<W, Tag> ax = abs(x);
  const auto inside = ax <= Lanes<W, Tag>(detail::kQuarterPi);
  detail::sin_cos_reduced(x, s, c);
  if (lane_bits<W>(inside) != 0) {
    Lanes<W, Tag> ks, kc;
    detail::sin_cos_kernel(x, ks, kc);
    s = select(inside, ks, s);
    c = select(inside, kc, c);
  }
  const unsigned far = all & ~lane_bits<W>(ax <= Lanes<W, Tag>(detail::kReducedMax));
  for (int l = 0; far != 0 && l < W; ++l) {
    if (!(far & (1u << l))) continue;
    double sl, cl;
    ::sincos(x[l], &sl, &cl);
    s.set(l, sl);
    c.set(l, cl);
  }
}

// sin_cos of sincos.hpp in every lane, as the scalar decides for each: the kernels when every lane
// is within pi/4, else sin_cos_beyond.
template <int W, class Tag>
inline void sin_cos(const Lanes<W, Tag>& x, Lanes<W, Tag>& s, Lanes<W, Tag>& c) {
  constexpr unsigned all = (1u << W) - 1;
  if (lane_bits<W>(abs(x) <= Lanes<W, Tag>(detail::kQuarterPi)) == all) detail::sin_cos_kernel(x, s, c);
  else sin_cos_beyond(x, s, c);
}

}  // namespace cardan

namespace Eigen {

template <int W, class Tag>
struct NumTraits<cardan::Lanes<W, Tag>> : NumTraits<double> {
  using Real = cardan::Lanes<W, Tag>;
  using NonInteger = cardan::Lanes<W, Tag>;
  using Nested = cardan::Lanes<W, Tag>;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1,
  };
};

template <int W, class Tag, class Op>
struct ScalarBinaryOpTraits<cardan::Lanes<W, Tag>, double, Op> {
  using ReturnType = cardan::Lanes<W, Tag>;
};
template <int W, class Tag, class Op>
struct ScalarBinaryOpTraits<double, cardan::Lanes<W, Tag>, Op> {
  using ReturnType = cardan::Lanes<W, Tag>;
};

}  // namespace Eigen
