// sin and cos of one angle, for the joint angles of the chain.
//
// Joint angles are mostly within +-pi/4, where the FreeBSD msun kernels __kernel_sin and
// __kernel_cos (k_sin.c, k_cos.c: minimax polynomials, error below 1 ulp, written for arithmetic
// without fused multiply-add) are exact enough and several times cheaper than a libm call, which
// must first reduce its argument. Outside that range libm's sincos is used. The kernels are plain
// double arithmetic, so the results do not depend on the libm version either; written once for a
// scalar T, they run on doubles here and on all lanes of lane vectors at once (lanes.hpp).
#pragma once

#include <cmath>

namespace cardan::detail {

inline constexpr double kQuarterPi = 0.78539816339744830962;

// The kernels' sin and cos of x for |x| <= pi/4.
template <class T>
inline void sin_cos_kernel(const T& x, T& s, T& c) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const T z = x * x, w = z * z;
  const T rs = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  s = x + z * x * (S1 + z * rs);
  const T rc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const T hz = 0.5 * z, v = 1.0 - hz;
  c = v + (((1.0 - v) - hz) + z * rc);
}

inline void sin_cos(double x, double& s, double& c) {
  if (!(std::abs(x) <= kQuarterPi)) {  // also NaN
    ::sincos(x, &s, &c);
    return;
  }
  sin_cos_kernel(x, s, c);
}

}  // namespace cardan::detail
