#!/usr/bin/python3
"""Known answers for the planner (issue 12, item 6): the time-optimal chapter-7
move, computed independently of planner/ (no rtg code, no Ipopt).

Problem (the planner's, planner/plan.h and plan.c; ../shared/model.md ch. 7):
gantry still, planar swing (r_y = theta_s = 0, where every hoist model has
q = 0, so SCM and MCM coincide). Start at rest with the trolley at
x_T0 = d0 - 8 m (vehicle frame, x_v = 8 m, container at X = 0) and the cable
at l0 = 4 m, swing zero. End at the free time T: trolley over the container
(x_T = -8 m), cable at 10 m, trolley and hoist at rest and the swing exactly
at rest (r_x = r_x' = 0: the planner fixes its final node in 2D). Limits:
|x_T''| <= 0.25, |x_T'| <= 0.87, |l''| <= 0.1, |l'| <= 0.452 (the planner's
velocity bounds carry a relative margin 1e-7, used here too), cable in
[4, 10] m, trolley in [-9.1, trolley_max] m. Minimise T.

Equations (derived here from model.md, planar case): spreader at
x_s = X + r, z_s = z_T - c, c = sqrt(l^2 - r^2). Lagrange's equation for the
free coordinate r with Q_r = -m D r' gives
    (X'' + r'') + (r/c)(g - c'') = -D r',
    c' = (l l' - r r')/c,  c'' = (l'^2 + l l'' - r'^2 - r r'' - c'^2)/c,
so, with 1 + r^2/c^2 = l^2/c^2,
    r'' = [-c^2 X'' - r c g + r (l'^2 + l l'' - r'^2 - c'^2) - c^2 D r'] / l^2.
D is the radial damping D_r = 0.5 1/s of ch. 7; like the model (crane.c),
the radial/tangential split blends into D_alpha = 0.02 1/s below
|r| ~ eps = 1e-4 m: D = D_alpha + (D_r - D_alpha) r^2 / (r^2 + eps^2).
`--check-sim RTG` compares this ODE (scipy solve_ivp, rtol 1e-11) with
`rtg simulate` on a case with given trolley and hoist inputs.

Transcription (not the planner's multiple shooting): direct collocation on N
control intervals of length T/N, controls piecewise constant, each interval
split into M collocation subintervals; trolley and hoist as exact double
integrators (linear recurrences at the nodes), the swing (r, r') by
Hermite-Simpson (order 4) on every subinterval. Velocity bounds at the nodes
hold everywhere (velocities are piecewise linear). As N grows the optimum
converges to the continuous-time optimum (measurable controls); the answer
is the finest level, and the script prints how much T moved between the last
two levels. Every optimum is re-flown with solve_ivp (rtol 1e-11) to report
the swing left at T by the collocated controls.

Solver: a primal-dual interior-point method written here (log barrier on the
simple bounds, Newton steps on the KKT system with a sparse LU, exact Hessian
from complex-step/finite differences, regularised where a step meets negative
curvature (or made positive semidefinite subinterval by subinterval, the
fallback when that does not converge), l1-merit line search with a
second-order correction), only numpy/scipy (Debian python3-numpy,
python3-scipy).

Usage:
    python3 tests/answers/ch7_topt.py [--d0 12,14,16,18] [--levels 20,40,...]
                                      [--out FILE]
    python3 tests/answers/ch7_topt.py --check-sim build/cli/rtg
Environment: MU_WARM (1e-5) the barrier parameter a refined level starts with.
The answer file tests/answers/ch7_topt.csv pastes together one run per d0 (its
header lists them). Known limitation: at d0 = 16 m the solver stalls past
N = 40 (tiny steps, the dual infeasibility does not close).
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.integrate import solve_ivp

# ---------------------------------------------------------------- data
G = 9.81
D_R, D_A, EPS = 0.5, 0.02, 1e-4     # ch. 7 radial damping, tangential, blend radius
A_T, V_T, A_L, V_L = 0.25, 0.87, 0.1, 0.452
VEL_MARGIN = 1e-7
L0, L1, CABLE_MIN, CABLE_MAX = 4.0, 10.0, 4.0, 10.0
X_V, TARGET = 8.0, 0.0
TROLLEY_MIN = -9.1


def trolley_max(d0):
    return 9.1 if d0 - X_V <= 9.1 else 10.1   # D0 = 18 m: limits.trolley_max = 10.1


BLEND = [EPS]   # the transcription sets BLEND[0] = 0 (see main)


def swing_acc(r, rd, aT, l, ld, ll, d_r=D_R):
    """r'' of the planar pendulum (numpy, real or complex)."""
    eps2 = BLEND[0] ** 2
    c2 = l * l - r * r
    c = np.sqrt(c2)
    cd = (l * ld - r * rd) / c
    D = d_r if eps2 == 0 else D_A + (d_r - D_A) * r * r / (r * r + eps2)
    return (-c2 * aT - r * c * G + r * (ld * ld + l * ll - rd * rd - cd * cd) - c2 * D * rd) / (l * l)


# ---------------------------------------------------------------- check against rtg simulate
def check_sim(rtg):
    """Fly given trolley/hoist inputs from a swinging start with `rtg simulate`
    and with this ODE; print the largest difference of r_x."""
    prof_T = [(0.25, 3.0), (0.0, 4.0), (-0.2, 2.5), (0.1, 3.0), (0.0, 2.0)]
    prof_L = [(0.1, 2.0), (0.0, 3.0), (-0.08, 2.5), (0.05, 4.0), (0.0, 3.0)]
    tend = 14.0
    with tempfile.TemporaryDirectory() as d:
        case = os.path.join(d, "chk.ini")
        with open(case, "w") as f:
            f.write("[crane]\ntrolley_height = 10\ndamping_r = 0.5\n[initial]\nx_v = 8\nx_T = -2\nl = 5\n"
                    "r_x = 0.05\nv_r_x = -0.02\n"
                    "[inputs]\nx_T = %s\nl = %s\n[sim]\nt_end = %g\ndt_out = 0.25\nrtol = 1e-11\natol = 1e-13\n" % (
                        ", ".join("%g for %g" % p for p in prof_T), ", ".join("%g for %g" % p for p in prof_L), tend))
        res = subprocess.run([rtg, "simulate", case, "--out", os.path.join(d, "t.csv")],
                             capture_output=True, text=True)
        if res.returncode != 0:
            sys.exit("rtg simulate failed: " + res.stderr)
        data = np.genfromtxt(os.path.join(d, "t.csv"), delimiter=",", names=True)

    def acc(prof, t):
        s = 0.0
        for a, dur in prof:
            if t < s + dur:
                return a
            s += dur
        return 0.0

    cuts = sorted(set(np.cumsum([p[1] for p in prof_T]).tolist() + np.cumsum([p[1] for p in prof_L]).tolist()))
    cuts = [c for c in cuts if c < tend] + [tend]
    y = np.array([-2.0, 0.0, 5.0, 0.0, 0.05, -0.02])   # x_T, v_T, l, v_l, r, r'
    t0, ts_all, rs_all = 0.0, [0.0], [y[4]]
    for t1 in cuts:
        tm = 0.5 * (t0 + t1)
        aT, aL = acc(prof_T, tm), acc(prof_L, tm)

        def f(t, z):
            return [z[1], aT, z[3], aL, z[5], swing_acc(z[4], z[5], aT, z[2], z[3], aL)]
        ev = data["t"][(data["t"] > t0 + 1e-12) & (data["t"] <= t1 + 1e-12)]
        s = solve_ivp(f, (t0, t1), y, rtol=1e-12, atol=1e-14, t_eval=np.clip(ev, t0, t1), method="DOP853",
                      dense_output=True)
        ts_all += list(s.t)
        rs_all += list(s.y[4])
        y = s.sol(t1)
        t0 = t1
    r_py = np.interp(data["t"], ts_all, rs_all)
    err = np.max(np.abs(r_py - data["r_x"]))
    print("check-sim: %d samples over %g s, max |r_x(rtg) - r_x(this ODE)| = %.3g m (max |r_x| %.3g m)" % (
        len(data["t"]), tend, err, np.max(np.abs(data["r_x"]))))
    return err


# ---------------------------------------------------------------- transcription
SC_NODE = np.array([10.0, V_T, 10.0, V_L, 0.1, 0.1])   # x_T, v_T, l, v_l, r, r'
SC_U = np.array([A_T, A_L])
SC_T = 20.0
NLOC = 15                                              # T, node j (6), node j+1 (6), u (2)


def bcb_time(d, a, v):
    """rest-to-rest double integrator, bang-coast-bang (for the initial guess only)."""
    d = abs(d)
    return 2 * math.sqrt(d / a) if d <= v * v / a else d / v + v / a


class Problem:
    """N control intervals, M collocation subintervals each; z is the full scaled
    vector [T, node 0..NM (6 each), control 0..N-1 (2 each)]."""

    def __init__(self, d0, N, M=1):
        self.d0, self.N, self.M = d0, N, M
        self.K = K = N * M
        self.nn = K + 1
        self.nz = 1 + 6 * self.nn + 2 * N
        self.x0 = np.array([d0 - X_V, 0, L0, 0, 0, 0])
        self.x1 = np.array([TARGET - X_V, 0, L1, 0, 0, 0])
        j = np.arange(K)
        idx = np.zeros((K, NLOC), dtype=np.int64)
        idx[:, 0] = 0
        for i in range(6):
            idx[:, 1 + i] = self.inode(j, i)
            idx[:, 7 + i] = self.inode(j + 1, i)
        for c in range(2):
            idx[:, 13 + c] = self.ictl(j // M, c)
        self.idx = idx
        lo, hi = np.full(self.nz, -np.inf), np.full(self.nz, np.inf)
        fixed = np.zeros(self.nz, dtype=bool)
        lo[0] = 1.0 / SC_T
        for k in range(self.nn):
            b = self.inode(k, 0)
            lo[b + 0], hi[b + 0] = TROLLEY_MIN / 10.0, trolley_max(d0) / 10.0
            lo[b + 1], hi[b + 1] = -(1 - VEL_MARGIN), 1 - VEL_MARGIN
            lo[b + 2], hi[b + 2] = CABLE_MIN / 10.0, CABLE_MAX / 10.0
            lo[b + 3], hi[b + 3] = -(1 - VEL_MARGIN), 1 - VEL_MARGIN
            if k == 0 or k == K:
                fixed[b:b + 6] = True
        for k in range(N):
            b = self.ictl(k, 0)
            lo[b:b + 2], hi[b:b + 2] = -1.0, 1.0
        self.lo_full, self.hi_full, self.fixed = lo, hi, fixed
        self.free = np.flatnonzero(~fixed)
        self.n = len(self.free)
        self.m = 6 * K
        self.col_of = np.full(self.nz, -1, dtype=np.int64)
        self.col_of[self.free] = np.arange(self.n)
        self.zfix = np.zeros(self.nz)
        self.zfix[self.inode(0, 0):self.inode(0, 0) + 6] = self.x0 / SC_NODE
        self.zfix[self.inode(K, 0):self.inode(K, 0) + 6] = self.x1 / SC_NODE
        # Jacobian / Hessian patterns (free columns only)
        rows = (6 * j[:, None, None] + np.arange(6)[None, :, None]) * np.ones((1, 1, NLOC), dtype=np.int64)
        cols = np.broadcast_to(self.col_of[idx][:, None, :], (K, 6, NLOC))
        self.jmask = cols >= 0
        self.jrows, self.jcols = rows[self.jmask], cols[self.jmask]
        ci = self.col_of[idx]
        hr = np.broadcast_to(ci[:, :, None], (K, NLOC, NLOC))
        hc = np.broadcast_to(ci[:, None, :], (K, NLOC, NLOC))
        self.hmask = (hr >= 0) & (hc >= 0)
        self.hrows, self.hcols = hr[self.hmask], hc[self.hmask]

    def inode(self, k, i):
        return 1 + 6 * k + i

    def ictl(self, k, c):
        return 1 + 6 * self.nn + 2 * k + c

    def full(self, x):
        z = self.zfix.copy()
        z[self.free] = x
        return z

    # defects of every subinterval from its locals (scaled), real or complex
    def defects(self, L):
        T = L[:, 0] * SC_T
        a = L[:, 1:7] * SC_NODE
        b = L[:, 7:13] * SC_NODE
        uT, uL = L[:, 13] * A_T, L[:, 14] * A_L
        h = T / self.K
        D = np.empty(L.shape[:1] + (6,), dtype=L.dtype)
        D[:, 0] = (b[:, 0] - a[:, 0] - a[:, 1] * h - 0.5 * uT * h * h) / SC_NODE[0]
        D[:, 1] = (b[:, 1] - a[:, 1] - uT * h) / SC_NODE[1]
        D[:, 2] = (b[:, 2] - a[:, 2] - a[:, 3] * h - 0.5 * uL * h * h) / SC_NODE[2]
        D[:, 3] = (b[:, 3] - a[:, 3] - uL * h) / SC_NODE[3]

        def lcab(s):
            return a[:, 2] + a[:, 3] * s + 0.5 * uL * s * s, a[:, 3] + uL * s

        def f(r, rd, s):
            l, ld = lcab(s)
            return rd, swing_acc(r, rd, uT, l, ld, uL)
        f0r, f0v = f(a[:, 4], a[:, 5], 0.0)
        f1r, f1v = f(b[:, 4], b[:, 5], h)
        rm = 0.5 * (a[:, 4] + b[:, 4]) + h / 8 * (f0r - f1r)
        vm = 0.5 * (a[:, 5] + b[:, 5]) + h / 8 * (f0v - f1v)
        fmr, fmv = f(rm, vm, 0.5 * h)
        D[:, 4] = (b[:, 4] - a[:, 4] - h / 6 * (f0r + 4 * fmr + f1r)) / SC_NODE[4]
        D[:, 5] = (b[:, 5] - a[:, 5] - h / 6 * (f0v + 4 * fmv + f1v)) / SC_NODE[5]
        return D

    def locals(self, x):
        return self.full(x)[self.idx]

    def c(self, x):
        return self.defects(self.locals(x)).ravel()

    def jac(self, x, hcs=1e-30):
        L = self.locals(x).astype(complex)
        blk = np.empty((self.K, 6, NLOC))
        for p in range(NLOC):
            Lp = L.copy()
            Lp[:, p] += 1j * hcs
            blk[:, :, p] = self.defects(Lp).imag / hcs
        return sp.csr_matrix((blk[self.jmask], (self.jrows, self.jcols)), shape=(self.m, self.n))

    def hess_blocks(self, x, lam, hcs=1e-30, dlt=1e-6):
        """per-subinterval Hessians of lam . defects wrt the locals (K x 15 x 15)."""
        L0 = self.locals(x)
        lm = lam.reshape(self.K, 6)
        H = np.zeros((self.K, NLOC, NLOC))
        for q in range(NLOC):
            g = []
            for sgn in (1.0, -1.0):
                Lq = L0.astype(complex)
                Lq[:, q] += sgn * dlt
                gq = np.empty((self.K, NLOC))
                for p in range(NLOC):
                    Lp = Lq.copy()
                    Lp[:, p] += 1j * hcs
                    gq[:, p] = np.sum(lm * self.defects(Lp).imag, axis=1) / hcs
                g.append(gq)
            H[:, :, q] = (g[0] - g[1]) / (2 * dlt)
        H = 0.5 * (H + H.transpose(0, 2, 1))
        return H

    def hess(self, x, lam, psd=True):
        H = self.hess_blocks(x, lam)
        if psd:
            w, V = np.linalg.eigh(H)
            H = np.einsum('kij,kj,klj->kil', V, np.maximum(w, 0.0), V)   # PSD per block
        return sp.csr_matrix((H[self.hmask], (self.hrows, self.hcols)), shape=(self.n, self.n))

    # ---- guess
    def guess(self):
        N, K = self.N, self.K
        tb = max(bcb_time(self.x1[0] - self.x0[0], A_T, V_T), bcb_time(self.x1[2] - self.x0[2], A_L, V_L))
        T0 = 1.15 * tb + 1.0
        z = np.zeros(self.nz)
        z[0] = T0 / SC_T

        def trap(d, a, t):
            ta = 0.5 * (T0 - math.sqrt(max(T0 * T0 - 4 * abs(d) / a, 0.0)))
            s = math.copysign(a, d)
            return s if t < ta else (-s if t > T0 - ta else 0.0)
        tc = (np.arange(N) + 0.5) * T0 / N
        u = np.array([[trap(self.x1[0] - self.x0[0], A_T, t), trap(self.x1[2] - self.x0[2], A_L, t)] for t in tc])
        return self.from_controls(T0, u)

    def from_controls(self, T, u, xfin_fixed=True):
        """full z from T and SI controls u[N, 2], nodes by flying them (solve_ivp)."""
        N, M, K = self.N, self.M, self.K
        z = self.zfix.copy()
        z[0] = T / SC_T
        h = T / K
        y = self.x0.astype(float).copy()
        for j in range(K):
            if 0 < j:
                z[self.inode(j, 0):self.inode(j, 0) + 6] = y / SC_NODE
            aT, aL = u[j // M]
            y = fly(y, aT, aL, h)
        for k in range(N):
            z[self.ictl(k, 0):self.ictl(k, 0) + 2] = u[k] / SC_U
        return z


def fly(y, aT, aL, h, rtol=1e-10):
    def f(t, q):
        return [q[1], aT, q[3], aL, q[5], swing_acc(q[4], q[5], aT, q[2], q[3], aL)]
    return solve_ivp(f, (0.0, h), y, rtol=rtol, atol=rtol * 1e-2, method="DOP853").y[:, -1]


def refly(pb, z, rtol=1e-11):
    """fly the controls of z from the start state at rtol; (end state, sway)."""
    T = z[0] * SC_T
    h = T / pb.N
    y = pb.x0.astype(float).copy()
    for k in range(pb.N):
        aT, aL = z[pb.ictl(k, 0):pb.ictl(k, 0) + 2] * SC_U
        y = fly(y, aT, aL, h, rtol)
    sway = math.sqrt(y[4] ** 2 + y[5] ** 2 * y[2] / G)
    return y, sway


# ---------------------------------------------------------------- interior point
def solve_ip(pb, z0, mu0=1e-3, tol=1e-10, max_iter=400, verbose=False):
    """exact Hessian first, the per-subinterval PSD one if that does not converge"""
    try:
        return solve_ip1(pb, z0, mu0, tol, max_iter, verbose, False)
    except RuntimeError as e:
        print("  (%s; again with the PSD Hessian)" % e, flush=True)
        return solve_ip1(pb, z0, mu0, tol, max_iter, verbose, True)


def solve_ip1(pb, z0, mu0, tol, max_iter, verbose, PSD):
    """min T s.t. defects = 0, lo <= x <= hi. Returns (z, lam, iterations)."""
    n, m = pb.n, pb.m
    lo, hi = pb.lo_full[pb.free], pb.hi_full[pb.free]
    hasL, hasU = np.isfinite(lo), np.isfinite(hi)
    x = z0[pb.free].copy()
    # push inside the bounds (Ipopt's kappa_1 = kappa_2 = 1e-2)
    pl = np.where(hasL, np.minimum(1e-2 * np.maximum(1, np.abs(lo)), 1e-2 * np.where(hasU, hi - lo, np.inf)), 0)
    pu = np.where(hasU, np.minimum(1e-2 * np.maximum(1, np.abs(hi)), 1e-2 * np.where(hasL, hi - lo, np.inf)), 0)
    x = np.where(hasL, np.maximum(x, lo + pl), x)
    x = np.where(hasU, np.minimum(x, hi - pu), x)
    mu = mu0
    gf = np.zeros(n)
    gf[0] = 1.0
    sL = np.where(hasL, x - lo, 1.0)
    sU = np.where(hasU, hi - x, 1.0)
    zL = np.where(hasL, mu / sL, 0.0)
    zU = np.where(hasU, mu / sU, 0.0)
    lam = np.zeros(m)
    nu = 1.0
    tau = max(0.99, 1 - mu)
    dw = 0.0

    def barrier(xv, muv):
        a = xv - lo
        b = hi - xv
        if np.any(a[hasL] <= 0) or np.any(b[hasU] <= 0):
            return np.inf
        return xv[0] - muv * (np.sum(np.log(a[hasL])) + np.sum(np.log(b[hasU])))

    c = pb.c(x)
    alpha_last = 0.0
    small = 0
    for it in range(max_iter):
        J = pb.jac(x)
        sL = np.where(hasL, x - lo, 1.0)
        sU = np.where(hasU, hi - x, 1.0)
        rd = gf + J.T @ lam - zL + zU
        sd = max(100.0, (np.abs(lam).sum() + zL.sum() + zU.sum()) / (m + n)) / 100.0
        def err(muv):
            cL = np.abs(np.where(hasL, sL * zL - muv, 0.0)).max()
            cU = np.abs(np.where(hasU, sU * zU - muv, 0.0)).max()
            return max(np.abs(rd).max() / sd, np.abs(c).max(), max(cL, cU) / sd)
        e0 = err(0.0)
        if verbose:
            print("  it %3d  T %.9f  |c| %.2e  dual %.2e  mu %.1e  nu %.2g  alpha %.2g" % (
                it, x[0] * SC_T, np.abs(c).max(), np.abs(rd).max(), mu, nu, alpha_last), flush=True)
        if e0 <= tol:
            return pb.full(x), lam, it
        while err(mu) <= 10 * mu and mu > tol / 10:
            mu = max(tol / 10, 0.2 * mu)
            tau = max(0.99, 1 - mu)
        W = pb.hess(x, lam, psd=PSD)
        Sig = np.where(hasL, zL / sL, 0) + np.where(hasU, zU / sU, 0)
        rmu = gf + J.T @ lam - np.where(hasL, mu / sL, 0) + np.where(hasU, mu / sU, 0)
        Hs = W + sp.diags(Sig + dw + 1e-12)
        Kmat = sp.bmat([[Hs, J.T], [J, -1e-12 * sp.eye(m)]], format="csc")
        try:
            lu = spla.splu(Kmat)
        except RuntimeError:
            dw = max(1e-8, 10 * dw)
            continue
        sol = lu.solve(-np.concatenate([rmu, c]))
        dx, dl = sol[:n], sol[n:]
        if not np.all(np.isfinite(sol)) or (not PSD and dx @ (Hs @ dx) < 0 and dw < 1e6):
            dw = max(1e-6, 10 * dw)
            continue
        dw = dw / 10 if dw > 1e-6 else 0.0
        dzL = np.where(hasL, mu / sL - zL - zL / sL * dx, 0)
        dzU = np.where(hasU, mu / sU - zU + zU / sU * dx, 0)

        def ftb(v, dv, mask):
            neg = mask & (dv < 0)
            return min(1.0, np.min(-tau * v[neg] / dv[neg])) if np.any(neg) else 1.0
        amax = min(ftb(sL, dx, hasL), ftb(sU, -dx, hasU))
        az = min(ftb(zL, dzL, hasL), ftb(zU, dzU, hasU))
        # l1 merit, penalty update
        c1 = np.abs(c).sum()
        gphi = rmu - J.T @ lam        # gradient of the barrier function
        quad = gphi @ dx + 0.5 * max(dx @ (Hs @ dx), 0.0)
        if c1 > 1e-14:
            nreq = quad / (0.9 * c1)
            if nu < nreq:
                nu = nreq + 1.0
        nu = max(nu, 1.1 * np.abs(lam + dl).max())
        phi0 = barrier(x, mu) + nu * c1
        dphi = gphi @ dx - nu * c1
        alpha, acc = amax, False
        if small >= 4:   # watchdog: after 4 short steps in a row, try the full step once
            small = 0
            xt = x + amax * dx
            ct = pb.c(xt)
            if np.isfinite(barrier(xt, mu)) and np.abs(ct).sum() <= 10 * c1 + 1e-8:
                x, c, lam = xt, ct, lam + amax * dl
                zL = zL + az * dzL
                zU = zU + az * dzU
                acc = None
        for ls in range(40 if acc is not None else 0):
            xt = x + alpha * dx
            ct = pb.c(xt)
            phit = barrier(xt, mu) + nu * np.abs(ct).sum()
            th0, tht = c1, np.abs(ct).sum()
            # l1-merit Armijo, or (as a filter would) a step that cuts the
            # infeasibility or the barrier function by enough on its own
            if phit <= phi0 + 1e-4 * alpha * dphi or (th0 > 1e-9 and (
                    tht <= (1 - 1e-5) * th0 and barrier(xt, mu) <= barrier(x, mu) + 1e-5 * th0 or
                    tht <= th0 and barrier(xt, mu) <= barrier(x, mu) - 1e-5 * th0)):
                acc = True
                break
            if ls == 0:   # second-order correction
                cs = alpha * c + ct
                sol2 = lu.solve(-np.concatenate([rmu, cs]))
                dxs = sol2[:n]
                a2 = min(ftb(sL, dxs, hasL), ftb(sU, -dxs, hasU))
                xs = x + a2 * dxs
                cs2 = pb.c(xs)
                phis = barrier(xs, mu) + nu * np.abs(cs2).sum()
                if phis <= phi0 + 1e-4 * alpha * dphi:
                    x, c, lam = xs, cs2, lam + a2 * sol2[n:]
                    zL = zL + az * dzL
                    zU = zU + az * dzU
                    acc = None
                    break
            alpha *= 0.5
        alpha_last = alpha if acc is not None else -1
        small = small + 1 if (acc is not None and alpha < 0.1 * amax) else 0
        if acc is None:
            pass
        elif acc:
            x, c = xt, ct
            lam = lam + alpha * dl
            zL = zL + az * dzL
            zU = zU + az * dzU
        else:
            # tiny step anyway (restoration is not implemented)
            x = x + alpha * dx
            c = pb.c(x)
            lam = lam + alpha * dl
            zL = zL + az * dzL
            zU = zU + az * dzU
        sL = np.where(hasL, x - lo, 1.0)
        sU = np.where(hasU, hi - x, 1.0)
        kS = 1e10
        zL = np.where(hasL, np.clip(zL, mu / (kS * sL), kS * mu / sL), 0)
        zU = np.where(hasU, np.clip(zU, mu / (kS * sU), kS * mu / sU), 0)
    raise RuntimeError("interior point: no convergence in %d iterations (T %.9f, |c| %.2e)" % (
        max_iter, x[0] * SC_T, np.abs(c).max()))


def refine(pb, z, N2):
    """z of pb interpolated onto a Problem with N2 = 2 N intervals (M = 1)."""
    p2 = Problem(pb.d0, N2, 1)
    assert N2 == 2 * pb.N and pb.M == 1
    z2 = p2.zfix.copy()
    z2[0] = z[0]
    h2 = z[0] * SC_T / N2
    for k in range(pb.N):
        u = z[pb.ictl(k, 0):pb.ictl(k, 0) + 2]
        for c in (2 * k, 2 * k + 1):
            z2[p2.ictl(c, 0):p2.ictl(c, 0) + 2] = u
        y = z[pb.inode(k, 0):pb.inode(k, 0) + 6] * SC_NODE
        if k > 0:
            z2[p2.inode(2 * k, 0):p2.inode(2 * k, 0) + 6] = y / SC_NODE
        ym = fly(y, u[0] * A_T, u[1] * A_L, h2)
        z2[p2.inode(2 * k + 1, 0):p2.inode(2 * k + 1, 0) + 6] = ym / SC_NODE
    return p2, z2


# ---------------------------------------------------------------- main
def solve_d0(d0, levels, log):
    """T at each level of the refinement chain (M = 1), warm-started."""
    BLEND[0] = 0.0
    pb = Problem(d0, levels[0], 1)
    z, lam, it = solve_ip(pb, pb.guess())
    out = []
    for k, N in enumerate(levels):
        if k > 0:
            pb, z0 = refine(pb, z, N)
            z, lam, it = solve_ip(pb, z0, mu0=float(os.environ.get("MU_WARM", "1e-5")))
        y, sway = refly(pb, z)
        T = z[0] * SC_T
        out.append((N, T, sway, it))
        log("d0 %g  N %4d  T %.9f  iterations %3d  re-flown (solve_ivp rtol 1e-11): sway %.2e m, "
            "x_T %.2e m, l %.2e m off" % (d0, N, T, it, sway, y[0] - pb.x1[0], y[2] - pb.x1[2]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--d0", default="12,14,16,18")
    ap.add_argument("--levels", default="20,40,80,160,320,640")
    ap.add_argument("--out", default=None)
    ap.add_argument("--check-sim", metavar="RTG", default=None)
    a = ap.parse_args()
    if a.check_sim:
        err = check_sim(a.check_sim)
        sys.exit(0 if err < 1e-7 else 1)
    levels = [int(v) for v in a.levels.split(",")]
    for i in range(1, len(levels)):
        if levels[i] != 2 * levels[i - 1]:
            sys.exit("--levels must double")
    rows, notes = [], []

    def log(msg):
        print(msg, flush=True)
        notes.append(msg)
    for d0 in [float(v) for v in a.d0.split(",")]:
        t0 = time.time()
        res = solve_d0(d0, levels, log)
        (N1, T1, _, _), (N2, T2, _, _) = res[-2], res[-1]
        (N0, T0, _, _) = res[-3] if len(res) >= 3 else res[-2]
        rich = T2 - (T1 - T2) / 3.0          # h^2 extrapolation of the last two levels
        rich0 = T1 - (T0 - T1) / 3.0
        ratio = (T0 - T1) / (T1 - T2) if T1 != T2 else float("nan")
        log("d0 %g: T(N=%d) - T(N=%d) = %.3e s (ratio of successive changes %.2f; 4 = second order); "
            "extrapolated T = %.9f s (from the two levels before: %.9f s), %.0f s" % (
                d0, N1, N2, T1 - T2, ratio, rich, rich0, time.time() - t0))
        rows.append((d0, rich, T2, T1, abs(rich - rich0) / rich, (T2 - rich) / rich))
    if a.out:
        cmd = "python3 tests/answers/ch7_topt.py --d0 %s --levels %s --out %s" % (a.d0, a.levels, a.out)
        with open(a.out + ".tmp", "w") as f:
            f.write("# Time-optimal T (s) of the chapter-7 move (cases/ch7.ini) at each d0, continuous-time\n"
                    "# controls: made by\n#   %s\n" % cmd)
            f.write("# T: h^2 (Richardson) extrapolation of the two finest levels of a direct collocation\n"
                    "# (piecewise-constant controls on N = %s intervals, Hermite-Simpson swing, own\n"
                    "# interior-point solver; see the script). T_N%d, T_N%d: those levels; extrap_change:\n"
                    "# |change of the extrapolation from the previous pair| / T; finest_above: (T_N%d - T) / T.\n"
                    "# d0 = 18 m needs limits.trolley_max = 10.1 m. Swing damping D_r = 0.5 1/s without the\n"
                    "# model's sub-0.1-mm blend (see the script).\n" % (
                        ",".join(str(v) for v in levels), levels[-1], levels[-2], levels[-1]))
            f.write("d0,T,T_N%d,T_N%d,extrap_change,finest_above\n" % (levels[-1], levels[-2]))
            for r in rows:
                f.write("%g,%.9f,%.9f,%.9f,%.2e,%.2e\n" % r)
        os.replace(a.out + ".tmp", a.out)


if __name__ == "__main__":
    main()
