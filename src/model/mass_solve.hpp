// Solving M x = b for the symmetric positive definite mass matrix (row-major n x n, n <= 16):
// factor once, then solve for any number of right-hand sides (tangent.cpp solves 1 + K). Throws
// detail::LostPivot on a pivot below mass_pivot_floor of the largest diagonal entry. Internal to
// src/model.
//
// Two links (n = 4): block elimination on the links' 2 x 2 blocks, M = [A B; B^T C]:
//   y = A^-1 b1,  S = C - B^T A^-1 B,  x2 = S^-1 (b2 - B^T y),  x1 = y - A^-1 B x2,
// with the 2 x 2 inverses in closed form: two divisions where LDL^T needs four in sequence.
// The pivots are those of LDL^T: A00, det A / A00, S00, det S / S00.
// Otherwise LDL^T, whose pivots D_j are Cholesky's squared diagonal, without the square roots.
//
// Written for T = double or lane vectors (lanes.hpp), with the same operations; a pivot check
// goes to `fail` (ThrowSingular, which throws the LostPivot, for doubles; lanes record the lanes
// that fail, and go on).
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "model/dynamics.hpp"
#include "scene/chain_limits.hpp"

namespace cardan::detail {

// The 2 x 2 block factors of a 4 x 4 mass matrix.
template <class T>
struct Block4Factor {
  T a00, a01, a11, b00, b01, b10, b11;
  T ia;                 // 1 / det A
  T x00, x01, x10, x11; // A^-1 B
  T s00, s01, s11;      // S = C - B^T A^-1 B
  T is;                 // 1 / det S

  template <class Fail = ThrowSingular>
  void factor(int, const T* M, Fail&& fail = {}) {
    using std::abs;
    using std::max;
    a00 = M[0], a01 = M[1], a11 = M[5];
    b00 = M[2], b01 = M[3], b10 = M[6], b11 = M[7];
    const T c00 = M[10], c01 = M[11], c11 = M[15];
    const T scale = max(max(abs(a00), abs(a11)), max(abs(c00), abs(c11)));
    const T tiny = mass_pivot_floor * scale;
    const T det_a = a00 * a11 - a01 * a01;
    fail(a00 > tiny, 0, a00, a00, scale);
    fail(det_a > tiny * a00, 1, det_a / a00, a11, scale);
    ia = 1.0 / det_a;
    x00 = (a11 * b00 - a01 * b10) * ia, x01 = (a11 * b01 - a01 * b11) * ia;
    x10 = (a00 * b10 - a01 * b00) * ia, x11 = (a00 * b11 - a01 * b01) * ia;
    s00 = c00 - (b00 * x00 + b10 * x10), s01 = c01 - (b00 * x01 + b10 * x11), s11 = c11 - (b01 * x01 + b11 * x11);
    const T det_s = s00 * s11 - s01 * s01;
    fail(s00 > tiny, 2, s00, c00, scale);
    fail(det_s > tiny * s00, 3, det_s / s00, c11, scale);
    is = 1.0 / det_s;
  }
  // b <- M^-1 b.
  void solve(int, T* b) const {
    const T y0 = (a11 * b[0] - a01 * b[1]) * ia, y1 = (a00 * b[1] - a01 * b[0]) * ia;
    const T r0 = b[2] - (b00 * y0 + b10 * y1), r1 = b[3] - (b01 * y0 + b11 * y1);
    const T z0 = (s11 * r0 - s01 * r1) * is, z1 = (s00 * r1 - s01 * r0) * is;
    b[0] = y0 - (x00 * z0 + x01 * z1);
    b[1] = y1 - (x10 * z0 + x11 * z1);
    b[2] = z0;
    b[3] = z1;
  }
};

// LDL^T of an n x n mass matrix; ND > 0 fixes n at compile time.
template <class T, int ND>
struct LdltFactor {
  T L[16 * 16], D_inv[16];

  template <class Fail = ThrowSingular>
  void factor(int n_runtime, const T* M, Fail&& fail = {}) {
    using std::abs;
    using std::max;
    const int n = ND > 0 ? ND : n_runtime;
    T D[16], v[16];
    T scale = 0.0;
    for (int i = 0; i < n; ++i) scale = max(scale, abs(M[i * n + i]));
    const T tiny = mass_pivot_floor * scale;  // |phi - 90 deg| ~ 1e-5 rad for a point mass
    for (int j = 0; j < n; ++j) {
      T d = M[j * n + j];
      for (int k = 0; k < j; ++k) {
        v[k] = L[j * 16 + k] * D[k];
        d -= L[j * 16 + k] * v[k];
      }
      fail(d > tiny, j, d, M[j * n + j], scale);
      D[j] = d;
      D_inv[j] = 1.0 / d;
      for (int i = j + 1; i < n; ++i) {
        T s = M[i * n + j];
        for (int k = 0; k < j; ++k) s -= L[i * 16 + k] * v[k];
        L[i * 16 + j] = s * D_inv[j];
      }
    }
  }
  // b <- M^-1 b (n as given to factor).
  void solve(int n_runtime, T* b) const {
    const int m = ND > 0 ? ND : n_runtime;
    for (int i = 0; i < m; ++i) {
      T s = b[i];
      for (int k = 0; k < i; ++k) s -= L[i * 16 + k] * b[k];
      b[i] = s;
    }
    for (int i = m - 1; i >= 0; --i) {
      T s = b[i] * D_inv[i];
      for (int k = i + 1; k < m; ++k) s -= L[k * 16 + i] * b[k];
      b[i] = s;
    }
  }
};

// The factor for ND dofs (ND = 0: any number) on T.
template <int ND, class T = double>
using MassFactor = std::conditional_t<ND == 4, Block4Factor<T>, LdltFactor<T, ND>>;

}  // namespace cardan::detail
