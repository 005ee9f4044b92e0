#!/usr/bin/env python3
"""Independent reference trajectories for `cardan simulate`, from the model's specification (docs/model.md) alone.

Formulation (symbolic Lagrangian, no recursion shared with the C++ code):
  gimbal: R_i = R_{i-1} Ry(theta_i) Rx(phi_i) Rz(psi_i),  hooke: R_i = R_{i-1} Rz(psi_i) Rx(phi_i) Ry(theta_i),
  R_0 = I, psi_1 = omega t + psi0, psi_i = 0 (i >= 2). Link i lies along its local -z:
  P_1 = 0, C_i = P_i - e_i R_i z, P_{i+1} = P_i - L_i R_i z.
  T = sum 1/2 m |dC/dt|^2 + 1/2 W^T diag(I1, I2, I3) W,  skew(W) = R^T dR/dt,
  V = sum m g x3(C),  U = sum k/2 (phi^2 + theta^2),  L = T - V - U,  Q = -c q'.
  Lagrange: d/dt dL/dq' - dL/dq = Q  =>  M q'' = f with
  M = d2L/dq'dq',  f = dL/dq - (d2L/dq'dq) q' - d2L/dq'dt - c q'.
  Jacobi h = q' . dL/dq' - L; power balance dh/dt = -dL/dt|explicit - sum c q'^2.
Integration: scipy DOP853 at rtol = atol = 1e-13, checked against 1e-12 and 1e-11, and for
chaos by a 1e-9 perturbation of phi_1. Outputs: <case>.toml and <case>.csv beside this file.

Run: python3 tests/reference/make_reference.py   (Debian's python3 with sympy, numpy, scipy)
"""

import math
import os
import sys
import time

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
RTOL_REF = 1e-13
t_sym = sp.Symbol("t", real=True)


def rot_x(a):
    """Right-handed rotation about the local x axis."""
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    """Right-handed rotation about the local y axis."""
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    """Right-handed rotation about the local z axis."""
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def vee(S):
    """Vector of a skew-symmetric matrix (averaging the two copies of each entry)."""
    return sp.Matrix([(S[2, 1] - S[1, 2]) / 2, (S[0, 2] - S[2, 0]) / 2, (S[1, 0] - S[0, 1]) / 2])


class Symbolic:
    """Symbolic Lagrangian model of N links with symbolic parameters."""

    def __init__(self, n, kinematics):
        self.n = n
        self.kinematics = kinematics
        self.q = sp.symbols(" ".join(f"phi{i+1} theta{i+1}" for i in range(n)), real=True)
        self.qd = sp.symbols(" ".join(f"dphi{i+1} dtheta{i+1}" for i in range(n)), real=True)
        self.g, self.omega, self.psi0 = sp.symbols("g omega psi0", real=True)
        names = ["m", "L", "e", "I1", "I2", "I3", "k", "c"]
        self.lp = [sp.symbols(" ".join(f"{nm}_{i+1}" for nm in names), real=True) for i in range(n)]
        self.params = [self.g, self.omega, self.psi0] + [s for lk in self.lp for s in lk]
        self._build()

    def _ddt(self, expr):
        """Total time derivative along q(t), with q'' absent (velocity level)."""
        d = sp.diff(expr, t_sym)
        for qi, qdi in zip(self.q, self.qd):
            d += sp.diff(expr, qi) * qdi
        return d

    def _build(self):
        n = self.n
        R = sp.eye(3)
        P = sp.zeros(3, 1)
        z = sp.Matrix([0, 0, 1])
        T = 0
        V = 0
        U = 0
        D = 0
        for i in range(n):
            phi, theta = self.q[2 * i], self.q[2 * i + 1]
            psi = self.omega * t_sym + self.psi0 if i == 0 else 0
            if self.kinematics == "gimbal":
                R = R * rot_y(theta) * rot_x(phi) * rot_z(psi)
            elif self.kinematics == "hooke":
                R = R * rot_z(psi) * rot_x(phi) * rot_y(theta)
            else:
                raise ValueError(self.kinematics)
            m, L, e, I1, I2, I3, k, c = self.lp[i]
            C = P - e * R * z
            dC = C.applyfunc(self._ddt)
            dR = R.applyfunc(self._ddt)
            W = vee(R.T * dR)
            T += sp.Rational(1, 2) * m * (dC.T * dC)[0, 0]
            T += sp.Rational(1, 2) * (I1 * W[0] ** 2 + I2 * W[1] ** 2 + I3 * W[2] ** 2)
            V += m * self.g * C[2]
            U += sp.Rational(1, 2) * k * (phi ** 2 + theta ** 2)
            D += c * (self.qd[2 * i] ** 2 + self.qd[2 * i + 1] ** 2)
            P = P - L * R * z
        self.T, self.V, self.U, self.D = T, V, U, D
        Lag = T - V - U
        self.Lag = Lag
        dim = 2 * n
        p = [sp.diff(Lag, v) for v in self.qd]
        self.M = sp.Matrix(dim, dim, lambda a, b: sp.diff(p[a], self.qd[b]))
        f = []
        for a in range(dim):
            fa = sp.diff(Lag, self.q[a]) - sp.diff(p[a], t_sym)
            for b in range(dim):
                fa -= sp.diff(p[a], self.q[b]) * self.qd[b]
            fa -= self.lp[a // 2][7] * self.qd[a]
            f.append(fa)
        self.f = sp.Matrix(f)
        self.h = sum(qdi * pi for qdi, pi in zip(self.qd, p)) - Lag
        self.E = T + V + U
        self.dLdt = sp.diff(Lag, t_sym)

    def lambdify(self):
        """Numeric functions (q, qd, t, params) -> M, f, h, E, dL/dt|explicit, sum c q'^2."""
        if getattr(self, "_numeric", None) is None:
            self._numeric = self._lambdify()
        return self._numeric

    def _lambdify(self):
        """Lambdify M, f and the scalars once (common subexpressions eliminated)."""
        args = [list(self.q), list(self.qd), t_sym, self.params]
        dim = 2 * self.n
        m_f = sp.lambdify(args, list(self.M) + list(self.f), modules="math", cse=True)
        scal = sp.lambdify(args, [self.h, self.E, self.dLdt, self.D], modules="math", cse=True)

        def mf(q, qd, t, prm):
            v = m_f(q, qd, t, prm)
            return np.array(v[: dim * dim]).reshape(dim, dim), np.array(v[dim * dim:])

        return mf, scal



# ---------------------------------------------------------------------------------------------
# Cases. Each link: mass, length (L), com (e), inertia (I1, I2, I3), stiffness (k), damping (c), radius.

PAPER_LINK = dict(mass=1.0, length=20.0, com=10.0, inertia=[0.005, 0.005, 33.0],
                  stiffness=35.005, damping=0.0, radius=0.1)


def cylinder_link(m, length, e, r, k, c):
    """Link whose inertia is that of a solid cylinder (I1 = I2 transverse, I3 axial)."""
    it = m * (3.0 * r * r + length * length) / 12.0
    return dict(mass=m, length=length, com=e, inertia=[it, it, m * r * r / 2.0],
                stiffness=k, damping=c, radius=r)


CASES = [
    dict(name="ref_single", kinematics="gimbal", gravity=9.81, omega=0.5, psi0=0.0,
         links=[PAPER_LINK], phi=[0.3], theta=[0.2], dphi=[0.0], dtheta=[0.0],
         t_end=40.0, sample_dt=0.5),
    dict(name="ref_single_damped", kinematics="gimbal", gravity=9.81, omega=2.0, psi0=0.3,
         links=[dict(mass=2.0, length=1.5, com=0.8, inertia=[1.2, 0.9, 0.4],
                     stiffness=3.0, damping=0.4, radius=0.1)],
         phi=[0.4], theta=[-0.3], dphi=[0.5], dtheta=[-0.8], t_end=20.0, sample_dt=0.25),
    dict(name="ref_double_gimbal", kinematics="gimbal", gravity=9.81, omega=0.5, psi0=0.0,
         links=[PAPER_LINK, PAPER_LINK], phi=[0.2, -0.1], theta=[0.1, 0.3],
         dphi=[0.0, 0.0], dtheta=[0.0, 0.0], t_end=40.0, sample_dt=0.5),
    dict(name="ref_double_hooke", kinematics="hooke", gravity=9.81, omega=3.0, psi0=0.0,
         links=[cylinder_link(1.0, 1.0, 0.5, 0.05, 2.0, 0.0),
                cylinder_link(1.0, 1.0, 0.5, 0.05, 2.0, 0.0)],
         phi=[0.3, -0.2], theta=[0.1, 0.25], dphi=[0.5, 0.0], dtheta=[0.0, -0.4],
         t_end=20.0, sample_dt=0.25),
    dict(name="ref_triple", kinematics="gimbal", gravity=9.81, omega=1.3, psi0=0.2,
         links=[dict(mass=1.5, length=1.2, com=0.6, inertia=[0.20, 0.15, 0.06],
                     stiffness=4.0, damping=0.0, radius=0.08),
                dict(mass=1.0, length=1.0, com=0.45, inertia=[0.09, 0.07, 0.025],
                     stiffness=3.0, damping=0.05, radius=0.06),
                dict(mass=0.6, length=0.8, com=0.4, inertia=[0.035, 0.03, 0.008],
                     stiffness=2.0, damping=0.0, radius=0.05)],
         phi=[0.15, -0.1, 0.2], theta=[0.1, 0.2, -0.15], dphi=[0.0, 0.3, 0.0],
         dtheta=[0.2, 0.0, -0.1], t_end=15.0, sample_dt=0.25),
]

AUTONOMOUS = {"ref_single", "ref_double_hooke"}   # undamped, L has no explicit t


def param_vector(case):
    """Numeric parameters in the order of Symbolic.params."""
    p = [case["gravity"], case["omega"], case["psi0"]]
    for lk in case["links"]:
        p += [lk["mass"], lk["length"], lk["com"], *lk["inertia"], lk["stiffness"], lk["damping"]]
    return p


def fmt(x):
    """Shortest text that reads back as the same double."""
    return repr(float(x))


def flist(xs):
    """TOML array of doubles."""
    return "[" + ", ".join(fmt(x) for x in xs) + "]"


def write_toml(case, path, extra="", tol=1e-12):
    """Scene file in cardan's format, numbers written so they round-trip exactly."""
    out = [f'[scene]\nname = "{case["name"]}"\n',
           f'[model]\nkinematics = "{case["kinematics"]}"\ngravity = {fmt(case["gravity"])}\n'
           f'omega = {fmt(case["omega"])}\npsi0 = {fmt(case["psi0"])}\n']
    for lk in case["links"]:
        out.append(f'[[model.link]]\nmass = {fmt(lk["mass"])}\nlength = {fmt(lk["length"])}\n'
                   f'com = {fmt(lk["com"])}\ninertia = {flist(lk["inertia"])}\n'
                   f'stiffness = {fmt(lk["stiffness"])}\ndamping = {fmt(lk["damping"])}\n'
                   f'radius = {fmt(lk["radius"])}\n')
    out.append(f'[initial]\nphi = {flist(case["phi"])}\ntheta = {flist(case["theta"])}\n'
               f'dphi = {flist(case["dphi"])}\ndtheta = {flist(case["dtheta"])}\n')
    out.append(f'[integrator]\nmethod = "dopri5"\nrtol = {tol!r}\natol = {tol!r}\n')
    out.append(f'[simulation]\nt_end = {fmt(case["t_end"])}\nsample_dt = {fmt(case["sample_dt"])}\n')
    if extra:
        out.append(extra)
    with open(path + ".tmp", "w") as fh:
        fh.write("\n".join(out))
    os.replace(path + ".tmp", path)


def write_csv(path, header, rows):
    """CSV with %.17g numbers, written to a temporary name then renamed."""
    with open(path + ".tmp", "w") as fh:
        fh.write(",".join(header) + "\n")
        for r in rows:
            fh.write(",".join(x if isinstance(x, str) else "%.17g" % x for x in r) + "\n")
    os.replace(path + ".tmp", path)


def state_header(n, with_n=False):
    """Column names of the state, angles first then rates."""
    cols = []
    for i in range(n):
        cols += [f"phi{i+1}", f"theta{i+1}"]
    for i in range(n):
        cols += [f"dphi{i+1}", f"dtheta{i+1}"]
    return cols


class Numeric:
    """The lambdified model of one case: first-order ODE, invariants."""

    def __init__(self, sym, case):
        self.n = sym.n
        self.mf, self.scal = sym.lambdify()
        self.prm = param_vector(case)
        self.evals = 0

    def rhs(self, t, y):
        """y = (q, q', W) with W = int (dL/dt|explicit + sum c q'^2) dt for the power balance."""
        d = 2 * self.n
        q, qd = list(y[:d]), list(y[d:2 * d])
        M, f = self.mf(q, qd, t, self.prm)
        qdd = np.linalg.solve(M, f)
        _, _, dldt, diss = self.scal(q, qd, t, self.prm)
        self.evals += 1
        return np.concatenate([y[d:2 * d], qdd, [dldt + diss]])

    def invariants(self, t, y):
        """Jacobi integral h and energy T + V + U at one state."""
        d = 2 * self.n
        h, E, _, _ = self.scal(list(y[:d]), list(y[d:2 * d]), t, self.prm)
        return h, E


def initial_state(case):
    """(q, q', 0) from the case's initial angles and rates."""
    n = len(case["links"])
    q = [v for i in range(n) for v in (case["phi"][i], case["theta"][i])]
    qd = [v for i in range(n) for v in (case["dphi"][i], case["dtheta"][i])]
    return np.array(q + qd + [0.0])


def integrate(num, y0, times, tol, method="DOP853"):
    """States at the given times (dense output of one run), with the rhs-evaluation count."""
    num.evals = 0
    sol = solve_ivp(num.rhs, (times[0], times[-1]), y0, method=method, t_eval=times,
                    rtol=tol, atol=tol)
    if sol.status != 0:
        raise RuntimeError(sol.message)
    return sol.y.T, num.evals


def sample_times(case):
    """t_i = i * sample_dt, i = 0 .. t_end / sample_dt."""
    count = int(round(case["t_end"] / case["sample_dt"]))
    return np.array([i * case["sample_dt"] for i in range(count + 1)])


def angle_diff(a, b, n):
    """Largest absolute difference over all angles and samples."""
    return float(np.max(np.abs(a[:, :2 * n] - b[:, :2 * n])))


def run_case(case, sym, report):
    """Reference trajectory with convergence and chaos checks; writes TOML and CSV."""
    n = len(case["links"])
    num = Numeric(sym, case)
    times = sample_times(case)
    y0 = initial_state(case)
    t0 = time.time()
    ref, ev13 = integrate(num, y0, times, RTOL_REF)
    y12, ev12 = integrate(num, y0, times, 1e-12)
    y11, ev11 = integrate(num, y0, times, 1e-11)
    yp0 = y0.copy()
    yp0[0] += 1e-9
    pert, _ = integrate(num, yp0, times, RTOL_REF)
    d12 = angle_diff(ref, y12, n)
    d11 = angle_diff(y12, y11, n)
    div = angle_diff(ref, pert, n)
    inv = np.array([num.invariants(t, y) for t, y in zip(times, ref)])
    h, E = inv[:, 0], inv[:, 1]
    balance = float(np.max(np.abs(h - h[0] + ref[:, -1])))
    line = (f"{case['name']}: rhs evals {ev13} (1e-13) {ev12} (1e-12) {ev11} (1e-11); "
            f"max|angle| diff 1e-13 vs 1e-12 = {d12:.2e}, 1e-12 vs 1e-11 = {d11:.2e}; "
            f"phi1 + 1e-9 -> max angle divergence {div:.2e} (x{div / 1e-9:.1f}); "
            f"power balance residual {balance:.2e}")
    if case["name"] in AUTONOMOUS:
        line += f"; Jacobi drift max|h - h0| = {float(np.max(np.abs(h - h[0]))):.2e}"
    if n == 1:
        rad, _ = integrate(num, y0, times, 1e-12, method="Radau")
        line += f"; Radau 1e-12 vs DOP853 1e-13 = {angle_diff(ref, rad, n):.2e}"
    line += f"  [{time.time() - t0:.0f}s]"
    print(line, flush=True)
    report.append(line)
    if d12 > 1e-8 or div > 1e-5:
        raise RuntimeError(f"{case['name']}: reference not trustworthy (d12 {d12}, divergence {div})")
    base = os.path.join(HERE, case["name"])
    write_toml(case, base + ".toml")
    header = ["t"] + state_header(n) + ["jacobi", "energy"]
    rows = [[t] + list(y[:4 * n]) + [hh, ee] for t, y, hh, ee in zip(times, ref, h, E)]
    write_csv(base + ".csv", header, rows)
    return num


def strobe_case(case, sym, report, periods=16):
    """Stroboscopic states at t_n = n T, T = 2 pi / omega: dense output and exact stops."""
    n = len(case["links"])
    period = 2.0 * math.pi / case["omega"]
    times = np.array([k * period for k in range(periods + 1)])
    scase = dict(case, name="strobe_double", t_end=periods * period, sample_dt=period)
    num = Numeric(sym, scase)
    y0 = initial_state(scase)
    t0 = time.time()
    dense, _ = integrate(num, y0, times, RTOL_REF)
    stops = [y0]
    y = y0
    for k in range(1, periods + 1):
        seg, _ = integrate(num, y, np.array([times[k - 1], times[k]]), RTOL_REF)
        y = seg[-1]
        stops.append(y)
    stops = np.array(stops)
    y12, _ = integrate(num, y0, times, 1e-12)
    yp0 = y0.copy()
    yp0[0] += 1e-9
    pert, _ = integrate(num, yp0, times, RTOL_REF)
    dstop = float(np.max(np.abs(dense[:, :4 * n] - stops[:, :4 * n])))
    d12 = angle_diff(dense, y12, n)
    div = angle_diff(dense, pert, n)
    line = (f"strobe_double: {periods} periods of T = {period!r}; max|state| dense vs exact stops "
            f"= {dstop:.2e}; max|angle| 1e-13 vs 1e-12 = {d12:.2e}; phi1 + 1e-9 -> {div:.2e} "
            f"(x{div / 1e-9:.1f})  [{time.time() - t0:.0f}s]")
    print(line, flush=True)
    report.append(line)
    for k in range(periods + 1):
        line = (f"  n = {k:2d}: |1e-13 - 1e-12| = {np.max(np.abs(dense[k, :2 * n] - y12[k, :2 * n])):.2e}"
                f", perturbation growth x{np.max(np.abs(dense[k, :2 * n] - pert[k, :2 * n])) / 1e-9:.1f}")
        print(line, flush=True)
        report.append(line)
    # The orbit stretches perturbations ~1000-fold by n = 15: fine for a 1e-7 test at 1e-12.
    if dstop > 1e-9 or d12 > 1e-8 or div > 1e-5:
        raise RuntimeError("strobe_double: reference not trustworthy")
    base = os.path.join(HERE, "strobe_double")
    # cardan writes points n = 0 .. periods - 1; 1e-13 because dopri5 at 1e-12 is off by 8e-8 at n = 15.
    extra = (f'[poincare]\nkind = "strobe"\nperiods = {periods + 1}   # points n = 0 .. {periods}\n'
             f'transient = 0\nphase = 0.0\n')
    write_toml(scase, base + ".toml", extra, tol=1e-13)
    rows = [[k, times[k]] + list(dense[k, :4 * n]) for k in range(periods + 1)]
    write_csv(base + ".csv", ["n", "t"] + state_header(n), rows)


# ---------------------------------------------------------------------------------------------
# Checks of docs/model.md on the symbolic model.

def check_closed_form(sym, report):
    """N = 1 gimbal with I1 = I2: M q'' = f equals the corrected Eq. (5) rows exactly."""
    phi, theta = sym.q
    dphi, dtheta = sym.qd
    m, L, e, I1, I2, I3, k, c = sym.lp[0]
    g, w = sym.g, sym.omega
    sub = {I2: I1, c: 0}
    J1 = I1 + m * e ** 2
    M5 = sp.Matrix([[J1, 0], [0, J1 * sp.cos(phi) ** 2 + I3 * sp.sin(phi) ** 2]])
    f5 = sp.Matrix([
        -k * phi - m * g * e * sp.sin(phi) * sp.cos(theta)
        - dtheta * sp.cos(phi) * (I3 * w + (J1 - I3) * dtheta * sp.sin(phi)),
        -k * theta - m * g * e * sp.cos(phi) * sp.sin(theta)
        + dphi * ((J1 - I3) * dtheta * sp.sin(2 * phi) + I3 * w * sp.cos(phi))])
    h5 = (J1 * (dphi ** 2 + sp.cos(phi) ** 2 * dtheta ** 2) / 2
          + I3 * sp.sin(phi) ** 2 * dtheta ** 2 / 2 - I3 * w ** 2 / 2 + sym.V + sym.U)
    simp = lambda x: sp.simplify(sp.expand_trig(sp.expand(x)))
    dM = [simp(x) for x in (sym.M.subs(sub) - M5)]
    df = [simp(x) for x in (sym.f.subs(sub) - f5)]
    dh = simp(sym.h.subs(sub) - h5)
    line = f"Eq. (5) check (N = 1, gimbal, I1 = I2): M - M5 = {dM}, f - f5 = {df}, h - h5 = {dh}"
    print(line, flush=True)
    report.append(line)
    if any(x != 0 for x in dM + df + [dh]):
        raise RuntimeError("symbolic model disagrees with docs/model.md Eq. (5)")


def main():
    report = []
    t0 = time.time()
    syms = {}

    def model(n, kin):
        """Symbolic model of n links, derived once."""
        if (n, kin) not in syms:
            syms[(n, kin)] = Symbolic(n, kin)
        return syms[(n, kin)]

    only = set(sys.argv[1:])
    if not only or "eq5" in only:
        check_closed_form(model(1, "gimbal"), report)
    for case in CASES:
        if only and case["name"] not in only:
            continue
        run_case(case, model(len(case["links"]), case["kinematics"]), report)
    if not only or "strobe_double" in only:
        strobe_case(CASES[2], model(2, "gimbal"), report)
    print(f"total {time.time() - t0:.0f}s")


if __name__ == "__main__":
    main()
