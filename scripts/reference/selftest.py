#!/usr/bin/python3
"""selftest.py -- checks of symref.py against itself, flat reductions,
ERRATA's Euclidean matrices and (if available) mpmath high-precision finite
differences.  Prints a summary; exit status 1 if any check fails.

  /usr/bin/python3 scripts/reference/selftest.py [--quick]
"""
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import symref as S  # noqa: E402

try:
    import mpmath as mp
except ImportError:  # pragma: no cover
    mp = None

RESULTS = []
NOTES = []


def check(name, ok, detail=""):
    RESULTS.append((name, bool(ok), detail))
    print("%-4s %s  %s" % ("ok" if ok else "FAIL", name, detail), flush=True)


def note(msg):
    NOTES.append(msg)
    print("     note: " + msg, flush=True)


# ----------------------------------------------------------------------------
# data generators
# ----------------------------------------------------------------------------
def s2_walk(rng, N, lo=0.3, hi=0.8):
    sp = S.Sphere2()
    p = rng.normal(size=3)
    pts = [p / np.linalg.norm(p)]
    for _ in range(N):
        e1, e2 = sp.frame(pts[-1])
        a = rng.uniform(0, 2 * np.pi)
        L = rng.uniform(lo, hi)
        pts.append(sp.Exp(pts[-1], L * (np.cos(a) * e1 + np.sin(a) * e2)))
    return pts


def spd_walk(rng, N, lo=0.3, hi=1.0):
    sp = S.SPD3()
    A = rng.normal(size=(3, 3))
    P = A @ A.T + 0.5 * np.eye(3)
    pts = [P]
    for _ in range(N):
        a = rng.normal(size=6)
        a /= np.linalg.norm(a)
        sig = rng.uniform(lo, hi)
        pts.append(sp.Exp(pts[-1], sp.from_coords(pts[-1], sig * a)))
    return pts


# ----------------------------------------------------------------------------
# flat (Euclidean) reference, written independently of symref's jets
# ----------------------------------------------------------------------------
def flat_segments(P, bm):
    """P: (N+1, m) data, bm: (N-1, m) = b_1^-..b_{N-1}^-."""
    N = len(P) - 1
    w = S.tie_weights(N)
    bp = [None] + [P[i] + w[i] * (P[i] - bm[i - 1]) for i in range(1, N)]
    segs = [np.array([P[0], bm[0], P[1]])]
    for i in range(2, N):
        segs.append(np.array([P[i - 1], bp[i - 1], bm[i - 1], P[i]]))
    segs.append(np.array([P[N - 1], bp[N - 1], P[N]]))
    return segs


def bern(ctrl, u, d=0):
    k = len(ctrl) - 1
    pts = np.array(ctrl, dtype=float)
    for _ in range(d):
        pts = k * (pts[1:] - pts[:-1])
        k -= 1
    while len(pts) > 1:
        pts = (1 - u) * pts[:-1] + u * pts[1:]
    return pts[0]


def flat_knot_jumps(P, bm):
    segs = flat_segments(P, bm)
    N = len(P) - 1
    c1 = [bern(segs[i - 1], 1.0, 1) - bern(segs[i], 0.0, 1) for i in range(1, N)]
    c2 = [bern(segs[i - 1], 1.0, 2) - bern(segs[i], 0.0, 2) for i in range(1, N)]
    return np.array(c1), np.array(c2)


def flat_energy(P, bm):
    """Exact MSA by 4-point Gauss-Legendre (exact for degree <= 7)."""
    x, wq = np.polynomial.legendre.leggauss(4)
    u = 0.5 * (x + 1)
    wq = 0.5 * wq
    E = 0.0
    for seg in flat_segments(P, bm):
        for uu, ww in zip(u, wq):
            a = bern(seg, uu, 2)
            E += ww * float(np.dot(a, a))
    return E


def flat_sa_c1(P):
    return S.msa_matrix(len(P) - 1) @ P


def flat_sa_c2(P):
    """Exact C2 (all interior knots): affine system in bm, solved directly."""
    N = len(P) - 1
    m = P.shape[1]
    n = N - 1
    r0 = flat_knot_jumps(P, np.zeros((n, m)))[1]
    M = np.zeros((n, n))
    for j in range(n):
        e = np.zeros((n, m))
        e[j, 0] = 1.0
        M[:, j] = (flat_knot_jumps(P, e)[1] - r0)[:, 0]
    return np.linalg.solve(M, -r0)


def flat_curve(P, bm, t):
    N = len(P) - 1
    segs = flat_segments(P, bm)
    i = min(max(int(math.floor(t)) + 1, 1), N)
    return bern(segs[i - 1], t - (i - 1))


# ----------------------------------------------------------------------------
# helpers on symref curves
# ----------------------------------------------------------------------------
def curve_defects(cur):
    kd = cur.knot_data()
    c1 = max(np.linalg.norm(vl - vr) for vl, al, vr, ar in kd)
    c2 = max(np.linalg.norm(al - ar) for vl, al, vr, ar in kd)
    vs = max(max(np.linalg.norm(vl), np.linalg.norm(vr)) for vl, al, vr, ar in kd)
    ac = max(max(np.linalg.norm(al), np.linalg.norm(ar)) for vl, al, vr, ar in kd)
    c2k = [np.linalg.norm(al - ar) for vl, al, vr, ar in kd]
    return c1, c2, vs, ac, c2k


def interp_error(cur):
    err = 0.0
    for k in range(cur.N + 1):
        t = cur.t0 + k * cur.dt
        err = max(err, float(np.max(np.abs(cur.point(t) - cur.R[k]))))
    return err


# ----------------------------------------------------------------------------
# mpmath reference (spec formulas: P^{1/2} via eigenvectors, atan2 Log)
# ----------------------------------------------------------------------------
class MPS2:
    def exp(self, p, v):
        nv = mp.sqrt(sum(x * x for x in v))
        if nv == 0:
            return list(p)
        return [mp.cos(nv) * a + mp.sin(nv) / nv * b for a, b in zip(p, v)]

    def log(self, p, q):
        c = sum(a * b for a, b in zip(p, q))
        w = [b - c * a for a, b in zip(p, q)]
        nw = mp.sqrt(sum(x * x for x in w))
        if nw == 0:
            return [mp.mpf(0)] * 3
        th = mp.atan2(nw, c)
        return [th / nw * x for x in w]

    def conv(self, x):
        return [mp.mpf(float(v)) for v in x]

    def tocoords(self, c, v):
        sp = S.Sphere2()
        e1, e2 = sp.frame(np.array([float(x) for x in c]))
        return np.array([float(sum(mp.mpf(float(a)) * b for a, b in zip(e, v))) for e in (e1, e2)])


class MPSPD:
    def _f(self, A, f):
        E, Q = mp.eigsy(A)
        D = mp.diag([f(E[i]) for i in range(3)])
        return Q * D * Q.T

    def exp(self, P, V):
        Ph = self._f(P, mp.sqrt)
        Pih = self._f(P, lambda x: 1 / mp.sqrt(x))
        M = Pih * V * Pih
        M = (M + M.T) / 2
        return Ph * self._f(M, mp.exp) * Ph

    def log(self, P, Q):
        Ph = self._f(P, mp.sqrt)
        Pih = self._f(P, lambda x: 1 / mp.sqrt(x))
        M = Pih * Q * Pih
        M = (M + M.T) / 2
        return Ph * self._f(M, mp.log) * Ph

    def conv(self, X):
        return mp.matrix([[mp.mpf(float(X[i, j])) for j in range(3)] for i in range(3)])

    def tocoords(self, c, V):
        cf = np.array([[float(c[i, j]) for j in range(3)] for i in range(3)])
        Vf = np.array([[float(V[i, j]) for j in range(3)] for i in range(3)])
        return S.SPD3().coords(cf, 0.5 * (Vf + Vf.T))


def mp_bezier(M, ctrl, u):
    pts = list(ctrl)
    while len(pts) > 1:
        nxt = []
        for a, b in zip(pts[:-1], pts[1:]):
            L = M.log(a, b)
            if isinstance(L, list):
                nxt.append(M.exp(a, [u * x for x in L]))
            else:
                nxt.append(M.exp(a, u * L))
        pts = nxt
    return pts[0]


def mp_vel_acc(M, ctrl, u0, centre, h="1e-9"):
    """5-point finite differences of xi(s) = Log_c(bezier(u0 + s)) in mpmath."""
    h = mp.mpf(h)
    c = M.conv(centre)
    ctrl = [M.conv(x) for x in ctrl]
    vals = [M.log(c, mp_bezier(M, ctrl, mp.mpf(u0) + k * h)) for k in (-2, -1, 0, 1, 2)]

    def comb(ws, den):
        if isinstance(vals[0], list):
            return [sum(w * v[j] for w, v in zip(ws, vals)) / den for j in range(3)]
        out = vals[0] * 0
        for w, v in zip(ws, vals):
            out += w * v
        return out / den

    vel = comb([1, -8, 0, 8, -1], 12 * h)
    acc = comb([-1, 16, -30, 16, -1], 12 * h * h)
    return M.tocoords(c, vel), M.tocoords(c, acc)


# ----------------------------------------------------------------------------
# checks
# ----------------------------------------------------------------------------
def test_D():
    # rows sum to one, ERRATA's A and C, normal equations
    worst_sum = max(np.max(np.abs(S.msa_matrix(N).sum(1) - 1)) for N in range(3, 31))
    check("D rows sum to 1 (N=3..30)", worst_sum < 1e-13, "max dev %.1e" % worst_sum)
    worst = 0.0
    for N in range(4, 13):
        n = N - 1
        A = np.zeros((n, n))
        C = np.zeros((n, N + 1))
        for r in range(1, N):
            i = r - 1
            if r == 1:
                A[i, 0:2] = [16, 6]
                C[i, 0], C[i, 1] = 4, 18
            elif r == 2 and r != N - 1:
                A[i, 0:3] = [6, 36, 9]
                C[i, 1], C[i, 2] = 15, 36
            elif r == N - 1:
                A[i, i - 1:i + 1] = [9, 36]
                C[i, N - 2], C[i, N - 1], C[i, N] = 18, 33, -6
            else:
                A[i, i - 1:i + 2] = [9, 36, 9]
                C[i, r - 1], C[i, r] = 18, 36
        worst = max(worst, np.max(np.abs(np.linalg.solve(A, C) - S.msa_matrix(N))))
    check("D equals ERRATA A^-1 C (N=4..12)", worst < 1e-13, "max diff %.1e" % worst)
    # N = 3: row 2 is both ERRATA's "row 2" (A) and "row N-1" (C)
    A3 = np.array([[16.0, 6.0], [6.0, 36.0]])
    C3 = np.array([[4.0, 18.0, 0.0, 0.0], [0.0, 15.0, 33.0, -6.0]])
    d3 = np.max(np.abs(np.linalg.solve(A3, C3) - S.msa_matrix(3)))
    check("D (N=3) = A^-1 C, A = [16 6; 6 36], C rows [4 18 0 0; 0 15 33 -6]", d3 < 1e-14,
          "max diff %.1e" % d3)
    D3 = S.msa_matrix(3)
    note("N=3: D = %s" % np.array2string(D3, precision=6, separator=","))
    # interior decay (2 - sqrt 3)^|i-k|
    D = S.msa_matrix(40)
    row = D[19]                      # b_20^-
    ratios = row[21:28] / row[20:27]
    dev = np.max(np.abs(ratios + (2 - math.sqrt(3))))
    check("interior D weights decay by -(2-sqrt3) per knot", dev < 1e-6,
          "ratios %s (2-sqrt3 = %.9f)" % (np.array2string(ratios, precision=9), 2 - math.sqrt(3)))
    note("interior row: D_i,i-1 = %.12f, D_i,i = %.12f, D_i,i+1 = %.12f" % (row[19], row[20], row[21]))
    # minimality in R^1 and R^3 (energy by Gauss quadrature, not by symref's Gram matrices)
    rng = np.random.default_rng(7)
    ok = True
    gmax = 0.0
    for N in (3, 4, 5, 8, 12):
        P = np.cumsum(rng.normal(size=(N + 1, 1)), axis=0)
        b = flat_sa_c1(P)
        E0 = flat_energy(P, b)
        for _ in range(20):
            d = rng.normal(size=b.shape) * 10 ** rng.uniform(-4, 0)
            if flat_energy(P, b + d) <= E0:
                ok = False
        # gradient by central differences of the quadratic (exact up to rounding)
        for j in range(N - 1):
            e = np.zeros_like(b)
            e[j, 0] = 1e-3
            g = (flat_energy(P, b + e) - flat_energy(P, b - e)) / 2e-3
            gmax = max(gmax, abs(g) / max(1.0, E0))
    check("flat sa-c1 minimises MSA (random perturbations, R^1)", ok)
    check("flat MSA gradient vanishes at D p", gmax < 1e-9, "max |dE/db| %.1e" % gmax)
    # ERRATA item 4: flat sa-c1 C2 at knots 2..N-2; jumps 2:1 at knots 1, N-1
    worst_in = 0.0
    worst_end = 0.0
    for N in (4, 5, 7, 10):
        P = np.cumsum(rng.normal(size=(N + 1, 2)), axis=0)
        b = flat_sa_c1(P)
        segs = flat_segments(P, b)
        acc = [(bern(segs[i - 1], 1.0, 2), bern(segs[i], 0.0, 2)) for i in range(1, N)]
        for i in range(2, N - 1):
            worst_in = max(worst_in, np.linalg.norm(acc[i - 1][0] - acc[i - 1][1]))
        worst_end = max(worst_end, np.linalg.norm(acc[0][1] - 2 * acc[0][0]),
                        np.linalg.norm(acc[N - 2][0] - 2 * acc[N - 2][1]))
    check("flat sa-c1 is C2 at knots 2..N-2", worst_in < 1e-12, "max jump %.1e" % worst_in)
    check("flat sa-c1: a(1+) = 2 a(1-), a(N-1 -) = 2 a(N-1 +)", worst_end < 1e-12,
          "max dev %.1e" % worst_end)


def test_basic_maps():
    rng = np.random.default_rng(3)
    s2 = S.Sphere2()
    err = 0.0
    for _ in range(50):
        p = rng.normal(size=3)
        p /= np.linalg.norm(p)
        e1, e2 = s2.frame(p)
        v = rng.uniform(0.01, 3.0) * (np.cos(1.3) * e1 + np.sin(1.3) * e2) * rng.uniform(0.1, 1)
        q = s2.Exp(p, v)
        err = max(err, np.linalg.norm(s2.Log(p, q) - v), abs(np.linalg.norm(q) - 1))
    check("S^2 Log(Exp(v)) = v, |Exp| = 1", err < 1e-13, "max err %.1e" % err)
    import scipy.linalg as sl
    sp = S.SPD3()
    err = 0.0
    for P, Q in zip(spd_walk(rng, 10)[:-1], spd_walk(rng, 10)[1:]):
        Ph = sl.sqrtm(P).real
        Pih = np.linalg.inv(Ph)
        Lref = Ph @ sl.logm(Pih @ Q @ Pih).real @ Ph
        L = sp.Log(P, Q)
        err = max(err, np.max(np.abs(L - Lref)) / np.max(np.abs(Lref)))
        Eref = Ph @ sl.expm(Pih @ L @ Pih) @ Ph
        err = max(err, np.max(np.abs(sp.Exp(P, L) - Eref)) / np.max(np.abs(Eref)),
                  np.max(np.abs(sp.Exp(P, L) - Q)) / np.max(np.abs(Q)))
    check("SPD Exp/Log (Cholesky route) = scipy sqrtm/expm/logm route", err < 1e-12,
          "max rel err %.1e" % err)


def test_geodesic_acc():
    s2 = S.Sphere2()
    sp = S.SPD3()
    rng = np.random.default_rng(11)
    worst = 0.0
    for space, pts in ((s2, s2_walk(rng, 1)), (sp, spd_walk(rng, 1))):
        A, B = pts
        V = space.Log(A, B)
        for k in (2, 3):
            ctrl = [space.Exp(A, j / k * V) for j in range(k + 1)]
            for u0 in (0.0, 0.37, 1.0):
                Y = S.bezier(space, ctrl, [np.float64(u0), np.float64(1.0), np.float64(0.0)])
                c = Y[0]
                xi = space.log(S.jc(c), Y)
                acc = space.coords(c, 2 * xi[2])
                vel = space.coords(c, xi[1])
                worst = max(worst, np.linalg.norm(acc) / np.linalg.norm(vel))
    check("geodesic Bezier (equally spaced controls): acceleration 0", worst < 1e-13,
          "max |acc|/|vel| %.1e" % worst)


def test_jets_vs_mpmath():
    if mp is None:
        note("mpmath not available: jet-vs-mpmath check skipped")
        return
    mp.mp.dps = 40
    rng = np.random.default_rng(5)
    for space, MP, pts, h in ((S.Sphere2(), MPS2(), s2_walk(rng, 3), "1e-9"),
                              (S.SPD3(), MPSPD(), spd_walk(rng, 3), "1e-9")):
        worst = 0.0
        for ctrl in (pts[:3], pts[:4]):
            for u0 in (0.0, 0.6, 1.0):
                Y = S.bezier(space, ctrl, [np.float64(u0), np.float64(1.0), np.float64(0.0)])
                c = ctrl[-1] if u0 == 1.0 else (ctrl[0] if u0 == 0.0 else Y[0])
                xi = space.log(S.jc(c), Y)
                v, a = space.coords(c, xi[1]), space.coords(c, 2 * xi[2])
                vm, am = mp_vel_acc(MP, ctrl, u0, c, h)
                sc = max(np.linalg.norm(v), np.linalg.norm(a))
                worst = max(worst, np.linalg.norm(v - vm) / sc, np.linalg.norm(a - am) / sc)
        check("%s jets = mpmath 40-digit finite differences (vel, acc)" % space.name,
              worst < 1e-13, "max rel diff %.1e" % worst)


def mp_c2_check(space, MP, cur, knots):
    mp.mp.dps = 30
    worst1 = worst2 = 0.0
    for i in knots:
        vl, al = mp_vel_acc(MP, cur.controls(i), 1.0, cur.R[i], "1e-6")
        vr, ar = mp_vel_acc(MP, cur.controls(i + 1), 0.0, cur.R[i], "1e-6")
        sc = max(np.linalg.norm(al), np.linalg.norm(vl), 1e-300)
        worst1 = max(worst1, np.linalg.norm(vl - vr) / sc)
        worst2 = max(worst2, np.linalg.norm(al - ar) / sc)
    return worst1, worst2


def test_random_walks(quick):
    rng = np.random.default_rng(2024)
    tstats = {}
    cases = []
    for N in range(3, 13):
        cases.append(("S^2", N, s2_walk(rng, N)))
    for N in ((3, 6, 9) if quick else (3, 4, 5, 7, 9, 12)):
        cases.append(("SPD(3)", N, spd_walk(rng, N)))
    sa1_c2 = {"S^2": [], "SPD(3)": []}
    for name, N, R in cases:
        space = S.SPACES[name]()
        t0, dt = 0.25, 0.7
        for meth in ("sa-c1", "sa-c2-exact"):
            tt = time.time()
            try:
                cur = S.METHODS[meth](space, R, t0, dt)
            except S.SolveError as e:
                check("%s %s N=%d builds" % (name, meth, N), False, str(e))
                continue
            tstats.setdefault((name, meth), []).append((N, time.time() - tt))
            ie = interp_error(cur)
            c1, c2, vs, ac, c2k = curve_defects(cur)
            extra = ""
            if name == "S^2":
                ts = np.linspace(t0, t0 + N * dt, 97)
                un = max(abs(np.linalg.norm(cur.point(t)) - 1) for t in ts)
                extra = " unit dev %.1e" % un
                ok_unit = un < 1e-14
            else:
                ok_unit = True
            okc2 = True
            if meth == "sa-c2-exact":
                okc2 = c2 <= 1e-12 * max(ac, vs)
            else:
                sa1_c2[name].append(c2 / ac)
            check("%s %-11s N=%2d interp/C1%s" % (name, meth, N, "/C2" if meth != "sa-c1" else ""),
                  ie < 1e-13 and c1 < 1e-12 * vs and okc2 and ok_unit,
                  "interp %.1e C1 %.1e C2 %.1e (|acc| %.2g)%s" % (ie, c1 / vs, c2, ac, extra))
    note("sa-c1 on curved data is not C2: relative acceleration jump max/knot "
         "S^2 %.2g..%.2g, SPD %.2g..%.2g" % (min(sa1_c2["S^2"]), max(sa1_c2["S^2"]),
                                             min(sa1_c2["SPD(3)"]), max(sa1_c2["SPD(3)"])))
    return tstats


def test_restart():
    """sa-c2-exact from perturbed starting points reaches the same curve."""
    rng = np.random.default_rng(57)
    for space, R in ((S.Sphere2(), s2_walk(rng, 9)), (S.SPD3(), spd_walk(rng, 8))):
        cur = S.build_sa_c2_exact(space, R)
        x = np.concatenate([space.coords(cur.R[i], cur.V[i]) for i in range(1, cur.N)])
        ts = np.linspace(0, cur.N, 10 * cur.N + 1)
        ref = [cur.point(t) for t in ts]
        d = 0.0
        for _ in range(2):
            c2 = S.build_sa_c2_exact(space, R, start=x + 0.02 * rng.normal(size=x.shape))
            d = max(d, max(np.max(np.abs(c2.point(t) - g)) / max(1.0, np.max(np.abs(g)))
                           for t, g in zip(ts, ref)))
        check("%s sa-c2-exact: perturbed starts give the same curve" % space.name, d < 1e-12,
              "max rel diff %.1e" % d)


def test_mp_c2(quick):
    if mp is None:
        return
    rng = np.random.default_rng(99)
    R = s2_walk(rng, 6)
    cur = S.build_sa_c2_exact(S.Sphere2(), R)
    w1, w2 = mp_c2_check(S.Sphere2(), MPS2(), cur, range(1, 6))
    check("S^2 sa-c2-exact C1/C2 by mpmath finite differences (N=6, all knots)",
          w1 < 1e-13 and w2 < 1e-13, "C1 %.1e C2 %.1e" % (w1, w2))
    R = spd_walk(rng, 4)
    cur = S.build_sa_c2_exact(S.SPD3(), R)
    w1, w2 = mp_c2_check(S.SPD3(), MPSPD(), cur, (1, 2) if quick else (1, 2, 3))
    check("SPD sa-c2-exact C1/C2 by mpmath finite differences (N=4)",
          w1 < 1e-13 and w2 < 1e-13, "C1 %.1e C2 %.1e" % (w1, w2))


def test_flat_diagonal():
    """Diagonal SPD data lie in a flat totally geodesic submanifold:
    log-diagonal coordinates are Euclidean, so the curve must be
    diag(exp(Euclidean curve of the logs)) exactly."""
    rng = np.random.default_rng(17)
    sp = S.SPD3()
    for N in (3, 4, 7, 10):
        Y = np.cumsum(rng.normal(scale=0.6, size=(N + 1, 3)), axis=0)
        R = [np.diag(np.exp(y)) for y in Y]
        for meth, fb in (("sa-c1", flat_sa_c1), ("sa-c2-exact", flat_sa_c2)):
            cur = S.METHODS[meth](sp, R)
            b = fb(Y)
            err = 0.0
            for t in np.linspace(0, N, 8 * N + 1):
                M = cur.point(t)
                ref = np.diag(np.exp(flat_curve(Y, b, t)))
                err = max(err, np.max(np.abs(M - ref)) / np.max(np.abs(ref)))
            zerr = max(np.max(np.abs(cur.Zm[i] - np.diag(np.exp(b[i - 1])))) /
                       np.max(np.abs(cur.Zm[i])) for i in range(1, N))
            check("flat: diagonal SPD %s N=%d = exp(Euclidean)" % (meth, N),
                  err < 1e-12 and zerr < 1e-12, "curve %.1e controls %.1e" % (err, zerr))


def test_great_circle():
    rng = np.random.default_rng(23)
    s2 = S.Sphere2()
    for N, lo, hi in ((4, 0.3, 0.8), (6, 0.3, 0.5), (10, 0.3, 0.8)):
        A = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        e1, e2, nrm = A[:, 0], A[:, 1], A[:, 2]
        th = np.concatenate([[0.0], np.cumsum(rng.uniform(lo, hi, size=N))]) + rng.uniform(0, 6)
        R = [np.cos(a) * e1 + np.sin(a) * e2 for a in th]
        span = th[-1] - th[0]
        for meth, fb in (("sa-c1", flat_sa_c1), ("sa-c2-exact", flat_sa_c2)):
            cur = S.METHODS[meth](s2, R)
            b = fb(th[:, None])
            off = 0.0
            err = 0.0
            prev = th[0]
            for t in np.linspace(0, N, 10 * N + 1):
                g = cur.point(t)
                off = max(off, abs(np.dot(g, nrm)))
                ang = math.atan2(np.dot(g, e2), np.dot(g, e1))
                ang += 2 * np.pi * round((prev - ang) / (2 * np.pi))
                prev = ang
                err = max(err, abs(ang - flat_curve(th[:, None], b, t)[0]))
            on = off < 1e-14
            if span < math.pi - 1e-9 or meth == "sa-c2-exact":
                check("great circle %s N=%d (span %.2f): stays on circle, = Euclidean in angle"
                      % (meth, N, span), on and err < 1e-12, "off-plane %.1e angle err %.1e" % (off, err))
            else:
                check("great circle %s N=%d (span %.2f > pi): stays on circle" % (meth, N, span),
                      on, "off-plane %.1e" % off)
                note("great circle sa-c1 with span %.2f > pi: angle differs from Euclidean by %.3g "
                     "(Log_{R_i} R_k wraps to the short arc for |th_k - th_i| > pi)" % (span, err))


def test_near_flat():
    rng = np.random.default_rng(31)
    s2 = S.Sphere2()
    sp = S.SPD3()
    north = np.array([0.0, 0.0, 1.0])
    N = 6
    X2 = np.cumsum(rng.uniform(0.3, 0.8, size=(N + 1, 1)) *
                   np.stack([np.cos(rng.uniform(0, 6.3, N + 1)), np.sin(rng.uniform(0, 6.3, N + 1))], 1), 0)
    X6 = np.cumsum(rng.normal(scale=0.5, size=(N + 1, 6)), 0)
    for meth, fb in (("sa-c1", flat_sa_c1), ("sa-c2-exact", flat_sa_c2)):
        for label, space, X, emb, back in (
                ("S^2", s2, X2, lambda v, e: s2.Exp(north, e * np.array([v[0], v[1], 0.0])),
                 lambda g, e: s2.Log(north, g)[:2] / e),
                ("SPD(3)", sp, X6, lambda v, e: sp.Exp(np.eye(3), e * S.unvec6(v)),
                 lambda g, e: S.vec6(sp.Log(np.eye(3), g)) / e)):
            b = fb(X)
            errs = []
            for eps in (1e-1, 1e-2, 1e-3):
                R = [emb(v, eps) for v in X]
                cur = S.METHODS[meth](space, R)
                err = max(np.max(np.abs(back(cur.point(t), eps) - flat_curve(X, b, t)))
                          for t in np.linspace(0, N, 6 * N + 1))
                errs.append(err)
            rate = errs[1] / errs[0], errs[2] / errs[1]
            check("near-flat %s %s: (curve - Euclidean)/eps -> 0 like eps^2" % (label, meth),
                  errs[2] < 1e-4 and rate[1] < 0.02,
                  "err(eps=.1,.01,.001) = %.1e %.1e %.1e" % tuple(errs))


def test_cli():
    exe = os.path.join(HERE, "symref.py")
    rng = np.random.default_rng(41)
    with tempfile.TemporaryDirectory() as d:
        R = s2_walk(rng, 5)
        inp = os.path.join(d, "in.csv")
        np.savetxt(inp, np.array(R), delimiter=",", fmt="%.17g")
        out = os.path.join(d, "out.csv")
        ctl = os.path.join(d, "ctl.csv")
        r = subprocess.run([sys.executable, exe, "--manifold", "S^2", "--method", "sa-c2-exact",
                            "--input", inp, "--t0", "1.5", "--dt", "0.5", "--samples", "21",
                            "--output", out, "--control", ctl], capture_output=True, text=True)
        lines = open(out).read().splitlines() if r.returncode == 0 else []
        ok = (r.returncode == 0 and lines[0] == "t,x1,x2,x3" and len(lines) == 22)
        if ok:
            arr = np.loadtxt(out, delimiter=",", skiprows=1)
            ok = (abs(arr[0, 0] - 1.5) < 1e-15 and abs(arr[-1, 0] - 4.0) < 1e-15 and
                  np.max(np.abs(arr[0, 1:] - R[0])) < 1e-14 and np.max(np.abs(arr[-1, 1:] - R[-1])) < 1e-14)
            cl = open(ctl).read().splitlines()
            ok = ok and len(cl) == 8 and cl[0].startswith("Z1-,") and cl[1].startswith("Z1+,")
            cur = S.build_sa_c2_exact(S.Sphere2(), R, 1.5, 0.5)
            ok = ok and np.max(np.abs(arr[7, 1:] - cur.point(arr[7, 0]))) < 1e-14
        check("CLI S^2 run, header, times, end points, control file", ok, r.stderr.strip())
        Rs = spd_walk(rng, 4)
        np.savetxt(inp, np.array([x.reshape(-1) for x in Rs]), delimiter=",", fmt="%.17g")
        r = subprocess.run([sys.executable, exe, "--manifold", "SPD(3)", "--method", "sa-c1",
                            "--input", inp, "--samples", "5", "--output", out],
                           capture_output=True, text=True)
        lines = open(out).read().splitlines() if r.returncode == 0 else []
        ok = (r.returncode == 0 and lines[0] == "t,m11,m12,m13,m21,m22,m23,m31,m32,m33"
              and len(lines) == 6)
        check("CLI SPD(3) run and header", ok, r.stderr.strip())
        # antipodal data must be refused with exit 1
        Ra = [R[0], R[1], -R[0], R[2]]
        np.savetxt(inp, np.array(Ra), delimiter=",", fmt="%.17g")
        r = subprocess.run([sys.executable, exe, "--manifold", "S^2", "--method", "sa-c1",
                            "--input", inp, "--samples", "5", "--output", out],
                           capture_output=True, text=True)
        check("CLI refuses antipodal data (exit 1, message)", r.returncode == 1 and "antipodal" in r.stderr,
              r.stderr.strip())


def main():
    quick = "--quick" in sys.argv
    t_start = time.time()
    test_D()
    test_basic_maps()
    test_geodesic_acc()
    test_jets_vs_mpmath()
    test_flat_diagonal()
    test_great_circle()
    test_near_flat()
    tstats = test_random_walks(quick)
    test_restart()
    test_mp_c2(quick)
    test_cli()
    for (name, meth), lst in sorted(tstats.items()):
        note("timing %s %s: %s" % (name, meth, ", ".join("N=%d %.2fs" % x for x in lst)))
    nfail = sum(1 for r in RESULTS if not r[1])
    print("\nsummary: %d checks, %d failed, %.1f s" % (len(RESULTS), nfail, time.time() - t_start))
    for r in RESULTS:
        if not r[1]:
            print("FAILED: %s  %s" % (r[0], r[2]))
    return 1 if nfail else 0


if __name__ == "__main__":
    sys.exit(main())
