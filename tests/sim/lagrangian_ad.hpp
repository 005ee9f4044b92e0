// An independent formulation of the chain for tests: the Lagrangian L(q, q', psi, psi') written
// straight from docs/model.md with rotation-matrix products, and Lagrange's equations from its exact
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

// Derivatives of L at Q = (q, psi), Qd = (q', psi') for T = double or a dual number (whose own
// direction then rides along): `which` = 0 picks Q, 1 picks Qd.
// The second derivative d2L / dX_a dY_b:
template <class T>
T lagrangian_second(const Model& model, const std::vector<T>& Q, const std::vector<T>& Qd, int wa, int a, int wb, int b) {
  using D1 = Dual<T>;
  using D2 = Dual<D1>;
  const std::size_t m = Q.size();
  std::vector<D2> q2(m), qd2(m);
  for (std::size_t i = 0; i < m; ++i) {
    q2[i] = D2(D1(Q[i], T(0.0)), D1(T(0.0), T(0.0)));
    qd2[i] = D2(D1(Qd[i], T(0.0)), D1(T(0.0), T(0.0)));
  }
  auto& A = wa == 0 ? q2 : qd2;
  A[a].b.a = A[a].b.a + T(1.0);  // outer direction
  auto& B = wb == 0 ? q2 : qd2;
  B[b].a.b = B[b].a.b + T(1.0);  // inner direction
  return lagrangian(model, q2, qd2).b.b;
}
// L and its first derivative along X_a:
template <class T>
Dual<T> lagrangian_first(const Model& model, const std::vector<T>& Q, const std::vector<T>& Qd, int wa, int a) {
  using D1 = Dual<T>;
  const std::size_t m = Q.size();
  std::vector<D1> q1(m), qd1(m);
  for (std::size_t i = 0; i < m; ++i) {
    q1[i] = D1(Q[i], T(0.0));
    qd1[i] = D1(Qd[i], T(0.0));
  }
  (wa == 0 ? q1 : qd1)[a].b = T(1.0);
  return lagrangian(model, q1, qd1);
}

// Lagrange's equations M q'' = f at (q, q', t), M row-major, for T = double or a dual number:
// with duals, M and f carry their derivatives along the direction seeded in q, q'.
template <class T>
void lagrange_equations(const Model& model, const T* q, const T* qd, double t, std::vector<T>& M, std::vector<T>& f) {
  const int dofs = model.dofs(), m = dofs + 1;  // + psi
  std::vector<T> Q(q, q + dofs), Qd(qd, qd + dofs);
  Q.push_back(T(model.drive_angle(t)));
  Qd.push_back(T(model.omega));
  M.assign(dofs * dofs, T(0.0));
  f.assign(dofs, T(0.0));
  for (int j = 0; j < dofs; ++j) {
    T rhs = lagrangian_first(model, Q, Qd, 0, j).b - model.link[j / 2].damping * qd[j];
    // d/dt of dL/dq'_j: the q' terms and the psi' term
    for (int k = 0; k < m; ++k) rhs = rhs - lagrangian_second(model, Q, Qd, 1, j, 0, k) * Qd[k];
    for (int k = 0; k < dofs; ++k) M[j * dofs + k] = lagrangian_second(model, Q, Qd, 1, j, 1, k);
    f[j] = rhs;
  }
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
  const int dofs = model.dofs();
  std::vector<double> Q(q, q + dofs), Qd(qd, qd + dofs);
  Q.push_back(model.drive_angle(t));
  Qd.push_back(model.omega);
  auto second = [&](int wa, int a, int wb, int b) { return lagrangian_second(model, Q, Qd, wa, a, wb, b); };
  auto first = [&](int wa, int a) { return lagrangian_first(model, Q, Qd, wa, a); };
  LagrangeResult r;
  std::vector<double> M, f;
  lagrange_equations(model, q, qd, t, M, f);
  r.M = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(M.data(), dofs, dofs);
  r.f = Eigen::Map<const Eigen::VectorXd>(f.data(), dofs);
  r.qdd = r.M.ldlt().solve(r.f);
  const Dual<double> base = first(0, 0);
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

// The Jacobian of x' = F(x, t) = (q', q'') of the independent formulation (4N x 4N): one more
// dual level seeds each state direction e_j, and M q'' = f differentiated along it gives
// dq'' = M^-1 (df - dM q'').
inline Eigen::MatrixXd lagrange_jacobian(const Model& model, const double* x, double t) {
  using T = Dual<double>;
  const int dofs = model.dofs(), n4 = 2 * dofs;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n4, n4);
  Eigen::VectorXd qdd;
  Eigen::LDLT<Eigen::MatrixXd> factor;
  for (int j = 0; j < n4; ++j) {
    std::vector<T> xs(n4);
    for (int i = 0; i < n4; ++i) xs[i] = T(x[i], i == j ? 1.0 : 0.0);
    std::vector<T> M, f;
    lagrange_equations(model, xs.data(), xs.data() + dofs, t, M, f);
    Eigen::MatrixXd M0(dofs, dofs), dM(dofs, dofs);
    Eigen::VectorXd f0(dofs), df(dofs);
    for (int r = 0; r < dofs; ++r) {
      f0(r) = f[r].a;
      df(r) = f[r].b;
      for (int c = 0; c < dofs; ++c) {
        M0(r, c) = M[r * dofs + c].a;
        dM(r, c) = M[r * dofs + c].b;
      }
    }
    if (j == 0) {
      factor.compute(M0);
      qdd = factor.solve(f0);
    }
    if (j >= dofs) J(j - dofs, j) = 1.0;  // dq'/dq' = 1
    J.block(dofs, j, dofs, 1) = factor.solve(df - dM * qdd);
  }
  return J;
}

}  // namespace cardan::test
