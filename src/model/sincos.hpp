// sin and cos of one angle: the joint angles of the chain and the drive angle psi = omega t + psi0.
//
// The FreeBSD msun kernels __kernel_sin and __kernel_cos (k_sin.c, k_cos.c: minimax polynomials,
// error below 1 ulp, written for arithmetic without fused multiply-add) give sin and cos for
// |x| <= pi/4. Joint angles are mostly there, and take the kernels directly.
//
// Beyond pi/4 (the drive angle almost always: it grows without bound), x is first reduced to
// y = x - n pi/2 with |y| <= pi/4 (msun's e_rem_pio2.c, medium range): n = rint(x 2/pi), and
// n pi/2 is taken off in three pieces of pi/2 of 33 bits each (exact products for |n| <= 2^20)
// plus a tail, which leaves y as a head y0 and a tail y1 good to about 151 bits. msun stops after
// the first or second piece when y is not small; here the three are always taken, so that the
// same operations run on every lane of a lane vector (lanes.hpp). That is never less accurate.
// The kernels with the tail then give sin and cos of y, and n mod 4 says which is which and
// their signs. Past |x| = 2^20 pi/2 (a drive of omega = 1 after 19 days of model time), and for
// infinities and NaN, libm's sincos is used.
//
// All of it is plain double arithmetic (no fused multiply-add: -ffp-contract=off), so the results
// do not depend on the libm version, and written once for a scalar T it runs on doubles here and
// on all lanes of lane vectors at once.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace cardan::detail {

inline constexpr double kQuarterPi = 0.78539816339744830962;
// The largest |x| reduced here: |n| <= 2^20 keeps n times each piece of pi/2 exact.
inline constexpr double kReducedMax = 0x1.921fbp+20;

// The kernels' minimax coefficients (k_sin.c's S1..S6, k_cos.c's C1..C6).
inline constexpr double kS1 = -1.66666666666666324348e-01, kS2 = 8.33333333332248946124e-03,
                        kS3 = -1.98412698298579493134e-04, kS4 = 2.75573137070700676789e-06,
                        kS5 = -2.50507602534068634195e-08, kS6 = 1.58969099521155010221e-10;
inline constexpr double kC1 = 4.16666666666666019037e-02, kC2 = -1.38888888888741095749e-03,
                        kC3 = 2.48015872894767294178e-05, kC4 = -2.75573143513906633035e-07,
                        kC5 = 2.08757232129817482790e-09, kC6 = -1.13596475577881948265e-11;

// The polynomials both kernels share, of z = x^2 and w = z^2, in msun's order of operations.
template <class T>
inline T sin_polynomial(const T& z, const T& w) {
  return kS2 + z * (kS3 + z * kS4) + z * w * (kS5 + z * kS6);
}
template <class T>
inline T cos_polynomial(const T& z, const T& w) {
  return z * (kC1 + z * (kC2 + z * kC3)) + w * w * (kC4 + z * (kC5 + z * kC6));
}

// The kernels' sin and cos of x for |x| <= pi/4 (k_sin.c and k_cos.c without a tail).
template <class T>
inline void sin_cos_kernel(const T& x, T& s, T& c) {
  const T z = x * x, w = z * z;
  const T rs = sin_polynomial(z, w);
  s = x + z * x * (kS1 + z * rs);
  const T rc = cos_polynomial(z, w);
  const T hz = 0.5 * z, v = 1.0 - hz;
  c = v + (((1.0 - v) - hz) + z * rc);
}

// The kernels' sin and cos of y = x + tail, |y| <= pi/4 (k_sin.c with iy = 1, k_cos.c).
template <class T>
inline void sin_cos_kernel(const T& x, const T& tail, T& s, T& c) {
  const T z = x * x, w = z * z;
  const T rs = sin_polynomial(z, w);
  const T v = z * x;
  s = x - ((z * (0.5 * tail - v * rs) - tail) - v * kS1);
  const T rc = cos_polynomial(z, w);
  const T hz = 0.5 * z, u = 1.0 - hz;
  c = u + (((1.0 - u) - hz) + (z * rc - x * tail));
}

// sin and cos of x from those of y = x - n pi/2 (ks, kc), n mod 4 being the low bits of
// `rounded` (x 2/pi + 1.5 2^52: its last place is 1). Without branches (the quadrant of a drive
// angle is as good as random): a swap for odd n, and a negation as a flipped sign bit.
inline void by_quadrant(double rounded, double ks, double kc, double& s, double& c) {
  const std::uint64_t n = std::bit_cast<std::uint64_t>(rounded);
  const double a = (n & 1) ? kc : ks, b = (n & 1) ? ks : kc;
  s = std::bit_cast<double>(std::bit_cast<std::uint64_t>(a) ^ ((n & 2) << 62));
  c = std::bit_cast<double>(std::bit_cast<std::uint64_t>(b) ^ (((n + 1) & 2) << 62));
}

// sin and cos of x for pi/4 < |x| <= kReducedMax: e_rem_pio2.c's medium range with all three
// rounds, the second round's rounding error carried into the tail (msun takes the third round
// only when the second was exact).
template <class T>
inline void sin_cos_reduced(const T& x, T& s, T& c) {
  constexpr double invpio2 = 0x1.45f306dc9c883p-1;                 // 2/pi
  // pi/2 in pieces (e_rem_pio2.c's pio2_1, pio2_2, pio2_3 of 33 bits, and pio2_3t).
  constexpr double pio2_1 = 0x1.921fb544p+0, pio2_2 = 0x1.0b4611a6p-34;
  constexpr double pio2_3 = 0x1.3198a2ep-69, pio2_3t = 0x1.b839a252049c1p-104;
  constexpr double shift = 0x1.8p+52;                              // rounds to an integer
  const T rounded = x * invpio2 + shift;
  const T n = rounded - shift;
  // y = x - n (pio2_1 + pio2_2 + pio2_3 + pio2_3t); each round takes one piece off and keeps
  // the rounding error of the difference (exact: Fast2Sum) for the tail.
  const T r1 = x - n * pio2_1;  // exact
  T w = n * pio2_2;
  const T r2 = r1 - w;
  const T e2 = (r1 - r2) - w;   // r1 - n pio2_2 = r2 + e2
  w = n * pio2_3;
  const T r3 = r2 - w;
  const T e3 = (r2 - r3) - w;   // r2 - n pio2_3 = r3 + e3
  const T tail = (n * pio2_3t - e3) - e2;
  const T y0 = r3 - tail;
  const T y1 = (r3 - y0) - tail;
  T ks, kc;
  sin_cos_kernel(y0, y1, ks, kc);
  by_quadrant(rounded, ks, kc, s, c);
}

// Beyond pi/4: out of line, so that the callers' code (the chain's kinematics, inlined into the
// evaluators) stays the size it has with the kernels alone.
[[gnu::noinline]] inline void sin_cos_beyond(double x, double& s, double& c) {
  if (std::abs(x) <= kReducedMax) sin_cos_reduced(x, s, c);
  else ::sincos(x, &s, &c);  // also infinities and NaN
}

inline void sin_cos(double x, double& s, double& c) {
  if (std::abs(x) <= kQuarterPi) sin_cos_kernel(x, s, c);
  else sin_cos_beyond(x, s, c);
}

}  // namespace cardan::detail
