// An independent formulation of the chain for tests: the Lagrangian L(q, q', psi, psi') written
// straight from MODEL.md with rotation-matrix products, and Lagrange's equations from its exact
// derivatives by nested forward-mode dual numbers. It shares no code with src/model (which
// projects Newton-Euler onto joint axes), so agreement between the two is a real check.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "model/model.hpp"

namespace cardan::test {

template <class T>
struct Dual {
  T a{}, b{};  // value, derivative
  Dual() = default;
  Dual(double v) : a(v), b(0.0) {}
  Dual(T v, T d) : a(v), b(d) {}
};
template <class T> Dual<T> operator+(const Dual<T>& x, const Dual<T>& y) { return {x.a + y.a, x.b + y.b}; }
template <class T> Dual<T> operator-(const Dual<T>& x, const Dual<T>& y) { return {x.a - y.a, x.b - y.b}; }
template <class T> Dual<T> operator-(const Dual<T>& x) { return {-x.a, -x.b}; }
template <class T> Dual<T> operator*(const Dual<T>& x, const Dual<T>& y) { return {x.a * y.a, x.a * y.b + x.b * y.a}; }
template <class T> Dual<T> operator*(double s, const Dual<T>& y) { return {s * y.a, s * y.b}; }
template <class T> Dual<T> sin(const Dual<T>& x) { using std::sin; using std::cos; return {sin(x.a), cos(x.a) * x.b}; }
template <class T> Dual<T> cos(const Dual<T>& x) { using std::sin; using std::cos; return {cos(x.a), -(sin(x.a) * x.b)}; }

template <class S>
using Mat3 = std::array<std::array<S, 3>, 3>;

template <class S>
Mat3<S> mul(const Mat3<S>& A, const Mat3<S>& B) {
  Mat3<S> C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      S s(0.0);
      for (int k = 0; k < 3; ++k) s = s + A[i][k] * B[k][j];
      C[i][j] = s;
    }
  return C;
}

// Rotation about axis 0 (x), 1 (y), 2 (z) by angle with value c = cos, s = sin; `derivative`
// gives d/dangle of that matrix instead.
template <class S>
Mat3<S> rot(int axis, const S& angle, bool derivative) {
  using std::cos; using std::sin;
  const S c = cos(angle), s = sin(angle), z(0.0), o(1.0);
  Mat3<S> R;
  if (!derivative) {
    if (axis == 0) R = {{{o, z, z}, {z, c, -s}, {z, s, c}}};
    if (axis == 1) R = {{{c, z, s}, {z, o, z}, {-s, z, c}}};
    if (axis == 2) R = {{{c, -s, z}, {s, c, z}, {z, z, o}}};
  } else {
    if (axis == 0) R = {{{z, z, z}, {z, -s, -c}, {z, c, -s}}};
    if (axis == 1) R = {{{-s, z, c}, {z, z, z}, {-c, z, -s}}};
    if (axis == 2) R = {{{-s, -c, z}, {c, -s, z}, {z, z, z}}};
  }
  return R;
}

// L = T - V - U at generalized coordinates Q = (phi_1, theta_1, ..., phi_N, theta_N, psi) and
// rates Qd. Velocities from the chain rule: dR/dt = sum_k dR/dangle_k angle_k'.
template <class S>
S lagrangian(const Model& model, const std::vector<S>& Q, const std::vector<S>& Qd) {
  const int n = model.links();
  // The factors of each R_i in order, as (axis, coordinate index); psi is index 2n.
  std::vector<std::pair<int, int>> factors;
  S T(0.0), V(0.0), U(0.0);
  std::array<S, 3> P{S(0.0), S(0.0), S(0.0)}, Pd{S(0.0), S(0.0), S(0.0)};
  for (int i = 0; i < n; ++i) {
    if (model.kinematics == Kinematics::gimbal) {
      factors.push_back({1, 2 * i + 1});
      factors.push_back({0, 2 * i});
      if (i == 0) factors.push_back({2, 2 * n});
    } else {
      if (i == 0) factors.push_back({2, 2 * n});
      factors.push_back({0, 2 * i});
      factors.push_back({1, 2 * i + 1});
    }
    // R and dR/dt as products over the factors so far.
    Mat3<S> R = rot<S>(0, S(0.0), false);
    Mat3<S> Rd;
    for (auto& row : Rd) row = {S(0.0), S(0.0), S(0.0)};
    for (std::size_t f = 0; f < factors.size(); ++f) {
      Mat3<S> term = rot<S>(0, S(0.0), false);
      for (std::size_t g = 0; g < factors.size(); ++g) {
        term = mul(term, rot<S>(factors[g].first, Q[factors[g].second], g == f));
      }
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) Rd[r][c] = Rd[r][c] + Qd[factors[f].second] * term[r][c];
    }
    for (auto& f : factors) R = mul(R, rot<S>(f.first, Q[f.second], false));
    const Link& L = model.link[i];
    std::array<S, 3> C, Cd;
    for (int r = 0; r < 3; ++r) {
      C[r] = P[r] - L.com * R[r][2];
      Cd[r] = Pd[r] - L.com * Rd[r][2];
    }
    // skew(W) = R^T dR/dt: W = (w32, w13, w21).
    auto RtRd = [&](int a, int b) {
      S s(0.0);
      for (int k = 0; k < 3; ++k) s = s + R[k][a] * Rd[k][b];
      return s;
    };
    const std::array<S, 3> W{RtRd(2, 1), RtRd(0, 2), RtRd(1, 0)};
    S v2(0.0);
    for (int r = 0; r < 3; ++r) v2 = v2 + Cd[r] * Cd[r];
    T = T + 0.5 * L.mass * v2;
    for (int r = 0; r < 3; ++r) T = T + 0.5 * L.inertia[r] * W[r] * W[r];
    V = V + (L.mass * model.gravity) * C[2];
    U = U + (0.5 * L.stiffness) * (Q[2 * i] * Q[2 * i] + Q[2 * i + 1] * Q[2 * i + 1]);
    for (int r = 0; r < 3; ++r) {
      P[r] = P[r] - L.length * R[r][2];
      Pd[r] = Pd[r] - L.length * Rd[r][2];
    }
  }
  return T - V - U;
}

// Lagrange's equations of the independent formulation at (q, q', t).
struct LagrangeResult {
  Eigen::MatrixXd M;          // d2L/dq'dq'
  Eigen::VectorXd f;          // so that M q'' = f
  Eigen::VectorXd qdd;
  double h = 0;               // sum q' dL/dq' - L (psi' prescribed, so not in the sum)
  double dLdt = 0;            // omega dL/dpsi
  double drive_torque = 0;    // d/dt dL/dpsi' - dL/dpsi along the motion
  double L = 0;
};

inline LagrangeResult lagrange(const Model& model, const double* q, const double* qd, double t) {
  using D1 = Dual<double>;
  using D2 = Dual<D1>;
  const int dofs = model.dofs(), m = dofs + 1;  // + psi
  std::vector<double> Q(q, q + dofs), Qd(qd, qd + dofs);
  Q.push_back(model.drive_angle(t));
  Qd.push_back(model.omega);
  // Second derivative d2L / dX_a dY_b, X, Y each one of Q or Qd (which = 0 or 1).
  auto second = [&](int wa, int a, int wb, int b) {
    std::vector<D2> q2(m), qd2(m);
    for (int i = 0; i < m; ++i) {
      q2[i] = D2(D1(Q[i], 0.0), D1(0.0, 0.0));
      qd2[i] = D2(D1(Qd[i], 0.0), D1(0.0, 0.0));
    }
    auto& A = wa == 0 ? q2 : qd2;
    A[a].b.a += 1.0;  // outer direction
    auto& B = wb == 0 ? q2 : qd2;
    B[b].a.b += 1.0;  // inner direction
    return lagrangian(model, q2, qd2).b.b;
  };
  auto first = [&](int wa, int a) {
    std::vector<D1> q1(m), qd1(m);
    for (int i = 0; i < m; ++i) {
      q1[i] = D1(Q[i], 0.0);
      qd1[i] = D1(Qd[i], 0.0);
    }
    (wa == 0 ? q1 : qd1)[a].b = 1.0;
    return lagrangian(model, q1, qd1);
  };
  LagrangeResult r;
  r.M.resize(dofs, dofs);
  r.f.resize(dofs);
  for (int j = 0; j < dofs; ++j) {
    double rhs = first(0, j).b - model.link[j / 2].damping * qd[j];
    for (int k = 0; k < m; ++k) rhs -= second(1, j, 0, k) * Qd[k];  // d/dt of dL/dq'_j: q' terms, psi' term
    for (int k = 0; k < dofs; ++k) r.M(j, k) = second(1, j, 1, k);
    r.f(j) = rhs;
  }
  r.qdd = r.M.ldlt().solve(r.f);
  const D1 base = first(0, 0);
  r.L = base.a;
  double p = 0;
  for (int j = 0; j < dofs; ++j) p += qd[j] * first(1, j).b;
  r.h = p - r.L;
  const double dL_dpsi = first(0, dofs).b;
  r.dLdt = model.omega * dL_dpsi;
  double tau = -dL_dpsi;
  for (int k = 0; k < dofs; ++k) tau += second(1, dofs, 1, k) * r.qdd(k) + second(1, dofs, 0, k) * Qd[k];
  tau += second(1, dofs, 0, dofs) * Qd[dofs];
  r.drive_torque = tau;
  return r;
}

}  // namespace cardan::test
