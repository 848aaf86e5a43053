#!/usr/bin/python3
"""symref.py -- independent reference for two composite-Bezier interpolation
methods on S^2 and SPD(3) (numpy only; written without looking at riembez).

Usage:
  symref.py --manifold S^2|SPD(3) --method sa-c1|sa-c2-exact --input DATA.csv
            [--t0 T --dt D] --samples K --output CURVE.csv [--control CTRL.csv]

Curve structure (data R_0..R_N, N >= 3, t_i = t0 + i dt, u = (t - t_{i-1})/dt):
  segment 1      quadratic  (R_0, Z_1^-, R_1)
  segment i      cubic      (R_{i-1}, Z_{i-1}^+, Z_i^-, R_i),  i = 2..N-1
  segment N      quadratic  (R_{N-1}, Z_{N-1}^+, R_N)
each a geodesic de Casteljau Bezier.  C1 ties:
  Z_i^+ = Exp_{R_i}(-w_i Log_{R_i} Z_i^-),  w_1 = 2/3, w_{N-1} = 3/2, else 1.

sa-c1  (the paper's Algorithm 1): D = (N-1)x(N+1) Euclidean MSA weights
  (minimiser of the exact integral of |gamma''|^2 over the flat C1 composite
  curve, from the normal equations of the quadratic form built with the
  Bernstein second-derivative Gram matrices); Z_i^- = Exp_{R_i}(sum_k D_ik
  Log_{R_i} R_k).
sa-c2-exact: unknowns V_i = Log_{R_i} Z_i^- (i = 1..N-1), in orthonormal
  coordinates of T_{R_i}; equations: covariant acceleration from the left
  equals the one from the right at every interior knot, as tangent vectors
  at R_i.  Solved by damped Newton (finite-difference block-tridiagonal
  Jacobian; the residual itself is exact to round-off), started at sa-c1.

Accelerations: truncated Taylor (jet) arithmetic of order 2 (value, first and
  second Taylor coefficient) pushed through Exp, Log and de Casteljau.
  One-sided acceleration at knot c = R_i: xi(s) = Log_c(gamma(t_i + s)) in
  normal coordinates at c; D_t gamma' = xi''(0) (Christoffel symbols vanish
  at the centre).  S^2: Exp/Log written with entire functions of |v|^2
  (cos sqrt x, sin sqrt x / sqrt x) and theta/sin(theta) as a function of
  <p,q> (series near the base point, closed forms elsewhere), so the jets
  are exact at v = 0 and at q = p.  SPD(3): matrix functions of symmetric
  jets by the first and second order Daleckii-Krein formulas in an eigh
  basis, with divided differences of exp and log computed stably (closed
  forms e^m sinh(d)/d and atanh(r)/(r m), series of complete homogeneous
  polynomials for (near-)confluent triples); Cholesky factors of jets by
  the exact triangular recursion (the affine-invariant Exp, Log and geodesic
  are invariant under the choice of square-root factor G with G G^T = P, so
  G = chol(P) gives the same maps as P^{1/2}).
Coordinates: S^2 tangent vectors in an orthonormal frame (e1, e2) of T_p;
  SPD tangent V at P is whitened S = G^-1 V G^-T and stored as
  (S11, S22, S33, sqrt2 S12, sqrt2 S13, sqrt2 S23): both isometric.

Exit 1 (message on stderr) on cut-locus inputs (S^2: an antipodal pair in a
Log, or a tie -w Log Z^- of length >= pi), bad input, or no convergence.
"""
import argparse
import math
import sys

import numpy as np

SQRT2 = math.sqrt(2.0)


class SolveError(Exception):
    pass


class CutLocusError(SolveError):
    pass


# ----------------------------------------------------------------------------
# Truncated Taylor jets: a jet is a list [x0, x1, x2] (length 1..3) meaning
# x(s) = x0 + x1 s + x2 s^2 (Taylor coefficients, so x'' = 2 x2).
# ----------------------------------------------------------------------------
def jc(x):
    return [np.asarray(x, dtype=float)]


def jadd(a, b):
    n = max(len(a), len(b))
    return [(a[k] if k < len(a) else 0.0) + (b[k] if k < len(b) else 0.0)
            for k in range(n)]


def jsub(a, b):
    n = max(len(a), len(b))
    return [(a[k] if k < len(a) else 0.0) - (b[k] if k < len(b) else 0.0)
            for k in range(n)]


def jscale(alpha, a):
    return [alpha * x for x in a]


def _jprod(a, b, op):
    n = max(len(a), len(b))
    out = []
    for k in range(n):
        acc = None
        for i in range(min(k, len(a) - 1) + 1):
            j = k - i
            if j < len(b):
                t = op(a[i], b[j])
                acc = t if acc is None else acc + t
        out.append(acc)
    return out


def jmul(a, b):
    return _jprod(a, b, np.multiply)


def jdot(a, b):
    return _jprod(a, b, np.dot)


def jmm(a, b):
    return _jprod(a, b, np.matmul)


def jfun(x, f0, f1, f2):
    """Scalar function of a scalar jet, given f, f', f'' at x[0]."""
    out = [np.float64(f0)]
    if len(x) > 1:
        out.append(f1 * x[1])
    if len(x) > 2:
        out.append(f1 * x[2] + 0.5 * f2 * x[1] * x[1])
    return out


def jsym(a):
    return [0.5 * (x + x.T) for x in a]


def jT(a):
    return [x.T for x in a]


# ----------------------------------------------------------------------------
# S^2
# ----------------------------------------------------------------------------
def _series_with_derivs(coef):
    c = np.asarray(coef, dtype=float)
    n = np.arange(len(c), dtype=float)
    c1 = n[1:] * c[1:]
    c2 = n[2:] * (n[2:] - 1.0) * c[2:]
    return c, c1, c2


_NCS = 34
_C_SER = _series_with_derivs([(-1.0) ** n / math.factorial(2 * n) for n in range(_NCS)])
_S_SER = _series_with_derivs([(-1.0) ** n / math.factorial(2 * n + 1) for n in range(_NCS)])
# theta/sin(theta) = sum_n a_n z^n, z = sin^2(theta/2) = (1 - c)/2,
# a_n = 4^n (n!)^2 / (2n+1)!  (series of asin(x)/(x sqrt(1-x^2)))
_a = [1.0]
for _n in range(1, 110):
    _a.append(_a[-1] * (2.0 * _n) / (2.0 * _n + 1.0))
_H_SER = _series_with_derivs(_a)
_pv = np.polynomial.polynomial.polyval


def _cs_derivs(x):
    """C(x) = cos(sqrt x), S(x) = sin(sqrt x)/sqrt x and their first two
    derivatives in x (x = |v|^2 >= 0)."""
    if x <= 16.0:
        C = tuple(_pv(x, c) for c in _C_SER)
        S = tuple(_pv(x, c) for c in _S_SER)
        return C, S
    r = math.sqrt(x)
    C0 = math.cos(r)
    S0 = math.sin(r) / r
    C1 = -0.5 * S0
    S1 = (C0 - S0) / (2.0 * x)
    C2 = -0.5 * S1
    S2 = (C1 - S1) / (2.0 * x) - S1 / x
    return (C0, C1, C2), (S0, S1, S2)


def _h_derivs(c0, theta):
    """H(c) = acos(c)/sqrt(1-c^2) = theta/sin(theta) and dH/dc, d2H/dc2."""
    z = math.sin(0.5 * theta) ** 2
    if z < 0.5:
        h0 = _pv(z, _H_SER[0])
        hz = _pv(z, _H_SER[1])
        hzz = _pv(z, _H_SER[2])
        return h0, -0.5 * hz, 0.25 * hzz
    s = math.sin(theta)
    c = math.cos(theta)
    h0 = theta / s
    h1 = (theta * c - s) / s ** 3
    h2 = (h0 + 3.0 * c * h1) / s ** 2
    return h0, h1, h2


CUT_TOL = 1e-8  # refuse Log when pi - theta < CUT_TOL


class Sphere2:
    name = "S^2"
    dim = 2
    npt = 3
    header = ["x1", "x2", "x3"]

    # ---- jets ----
    def exp(self, p, v):
        x = jdot(v, v)
        (C0, C1, C2), (S0, S1, S2) = _cs_derivs(float(x[0]))
        Cj = jfun(x, C0, C1, C2)
        Sj = jfun(x, S0, S1, S2)
        return jadd(jmul(Cj, p), jmul(Sj, v))

    def log(self, p, q):
        c = jdot(p, q)
        w = jsub(q, jmul(c, p))
        r0 = float(np.linalg.norm(w[0]))
        theta = math.atan2(r0, float(c[0]))
        if math.pi - theta < CUT_TOL:
            raise CutLocusError("S^2: Log at (nearly) antipodal points "
                                "(theta = %.17g)" % theta)
        h0, h1, h2 = _h_derivs(float(c[0]), theta)
        return jmul(jfun(c, h0, h1, h2), w)

    def geodesic(self, u, A, B):
        return self.exp(A, jmul(u, self.log(A, B)))

    # ---- constants ----
    def Exp(self, p, v):
        return self.exp(jc(p), jc(v))[0]

    def Log(self, p, q):
        return self.log(jc(p), jc(q))[0]

    def dist(self, p, q):
        return float(np.linalg.norm(self.Log(p, q)))

    def frame(self, p):
        e = np.zeros(3)
        e[int(np.argmin(np.abs(p)))] = 1.0
        e1 = e - np.dot(e, p) * p
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(p, e1)
        return e1, e2

    def coords(self, p, v):
        e1, e2 = self.frame(p)
        return np.array([np.dot(v, e1), np.dot(v, e2)])

    def from_coords(self, p, a):
        e1, e2 = self.frame(p)
        return a[0] * e1 + a[1] * e2

    def tnorm(self, p, v):
        return float(np.linalg.norm(v))

    def check_tie(self, p, v):
        if np.linalg.norm(v) >= math.pi - CUT_TOL:
            raise CutLocusError("S^2: C1 tie vector of length %.6g >= pi "
                                "(control point past the cut locus)"
                                % np.linalg.norm(v))

    def parse(self, row):
        if len(row) != 3:
            raise ValueError("S^2 needs 3 numbers per line")
        x = np.array(row, dtype=float)
        nx = np.linalg.norm(x)
        if abs(nx - 1.0) > 1e-6:
            raise ValueError("S^2 point not unit (|x| = %.17g)" % nx)
        return x / nx

    def flat(self, x):
        return list(np.asarray(x, dtype=float))


# ----------------------------------------------------------------------------
# SPD(3): matrix functions of symmetric jets (Daleckii-Krein)
# ----------------------------------------------------------------------------
def _shc(d):
    """sinh(d)/d, vectorised."""
    d = np.asarray(d, dtype=float)
    out = np.empty_like(d)
    small = np.abs(d) < 0.5
    ds = d[small]
    d2 = ds * ds
    acc = np.zeros_like(ds)
    term = np.ones_like(ds)
    for j in range(12):
        acc = acc + term
        term = term * d2 / ((2 * j + 2) * (2 * j + 3))
    out[small] = acc
    db = d[~small]
    out[~small] = np.sinh(db) / db
    return out


def _atc(r):
    """atanh(r)/r, vectorised, |r| < 1."""
    r = np.asarray(r, dtype=float)
    out = np.empty_like(r)
    small = np.abs(r) < 0.3
    rs = r[small]
    r2 = rs * rs
    acc = np.zeros_like(rs)
    p = np.ones_like(rs)
    for j in range(40):
        acc = acc + p / (2 * j + 1)
        p = p * r2
    out[small] = acc
    rb = r[~small]
    out[~small] = np.arctanh(rb) / rb
    return out


def _dd1(a, b, kind):
    m = 0.5 * (a + b)
    d = 0.5 * (a - b)
    if kind == "exp":
        return np.exp(m) * _shc(d)
    return _atc(d / m) / m


def _dd2(x, y, z, kind):
    """Second divided differences f[x, y, z] of exp or log (vectorised)."""
    pts = np.sort(np.stack(np.broadcast_arrays(x, y, z), axis=-1), axis=-1)
    a, b, c = pts[..., 0], pts[..., 1], pts[..., 2]
    spread = c - a
    m = (a + b + c) / 3.0
    if kind == "exp":
        near = spread <= 1.0
    else:
        near = spread <= 0.1 * m
    out = np.empty_like(a)
    if np.any(near):
        # series about the mean m: f[a,b,c] = sum_{n>=2} t_n h_{n-2}(a-m, b-m, c-m),
        # t_n = f^(n)(m)/n!, h_k = complete homogeneous symmetric polynomial
        an, bn, cn, mn = a[near], b[near], c[near], m[near]
        K = 20
        if kind == "exp":
            da, db, dc = an - mn, bn - mn, cn - mn
            coef = [1.0 / math.factorial(n) for n in range(K + 1)]
            pref = np.exp(mn)
        else:
            da, db, dc = (an - mn) / mn, (bn - mn) / mn, (cn - mn) / mn
            coef = [0.0] + [(-1.0) ** (n + 1) / n for n in range(1, K + 1)]
            pref = 1.0 / (mn * mn)
        h1 = np.ones_like(da)
        h2 = np.zeros_like(da)
        h3 = np.zeros_like(da)
        ser = np.zeros_like(da)
        for k in range(0, K - 1):
            h2 = h1 + db * h2
            h3 = h2 + dc * h3
            ser = ser + coef[k + 2] * h3
            h1 = h1 * da
        out[near] = pref * ser
    far = ~near
    if np.any(far):
        af, bf, cf = a[far], b[far], c[far]
        out[far] = (_dd1(bf, cf, kind) - _dd1(af, bf, kind)) / (cf - af)
    return out


def symfun_jet(X, kind):
    """exp or log of a symmetric-matrix jet X (Daleckii-Krein)."""
    X0 = 0.5 * (X[0] + X[0].T)
    lam, Q = np.linalg.eigh(X0)
    if kind == "log":
        if lam[0] <= 0.0:
            raise SolveError("SPD: log of a non-positive matrix")
        f = np.log(lam)
    else:
        f = np.exp(lam)
    out = [(Q * f) @ Q.T]
    if len(X) > 1:
        D1 = _dd1(lam[:, None], lam[None, :], kind)
        Y1 = Q.T @ X[1] @ Q
        Y1 = 0.5 * (Y1 + Y1.T)
        out.append(Q @ (D1 * Y1) @ Q.T)
    if len(X) > 2:
        D2 = _dd2(lam[:, None, None], lam[None, :, None], lam[None, None, :], kind)
        Y2 = Q.T @ X[2] @ Q
        Y2 = 0.5 * (Y2 + Y2.T)
        T = D1 * Y2 + np.einsum("ikj,ik,kj->ij", D2, Y1, Y1)
        out.append(Q @ T @ Q.T)
    return jsym(out)


def _phi(M):
    return np.tril(M) - 0.5 * np.diag(np.diag(M))


def chol_jet(A):
    A0 = 0.5 * (A[0] + A[0].T)
    try:
        L0 = np.linalg.cholesky(A0)
    except np.linalg.LinAlgError:
        raise SolveError("SPD: matrix not positive definite")
    out = [L0]
    if len(A) > 1:
        L0i = np.linalg.inv(L0)
        L1 = L0 @ _phi(L0i @ A[1] @ L0i.T)
        out.append(L1)
    if len(A) > 2:
        L2 = L0 @ _phi(L0i @ (A[2] - L1 @ L1.T) @ L0i.T)
        out.append(L2)
    return out


def inv_jet(X):
    Y0 = np.linalg.inv(X[0])
    out = [Y0]
    if len(X) > 1:
        Y1 = -Y0 @ X[1] @ Y0
        out.append(Y1)
    if len(X) > 2:
        out.append(-Y0 @ (X[1] @ Y1 + X[2] @ Y0))
    return out


def vec6(S):
    return np.array([S[0, 0], S[1, 1], S[2, 2],
                     SQRT2 * S[0, 1], SQRT2 * S[0, 2], SQRT2 * S[1, 2]])


def unvec6(a):
    h = 1.0 / SQRT2
    return np.array([[a[0], h * a[3], h * a[4]],
                     [h * a[3], a[1], h * a[5]],
                     [h * a[4], h * a[5], a[2]]])


class SPD3:
    name = "SPD(3)"
    dim = 6
    npt = 9
    header = ["m%d%d" % (i, j) for i in (1, 2, 3) for j in (1, 2, 3)]

    def _congr(self, L, X):  # L X L^T for jets
        return jsym(jmm(jmm(L, X), jT(L)))

    def exp(self, P, V):
        L = chol_jet(P)
        Li = inv_jet(L)
        return self._congr(L, symfun_jet(self._congr(Li, V), "exp"))

    def log(self, P, Q):
        L = chol_jet(P)
        Li = inv_jet(L)
        return self._congr(L, symfun_jet(self._congr(Li, Q), "log"))

    def geodesic(self, u, A, B):
        L = chol_jet(A)
        Li = inv_jet(L)
        W = symfun_jet(self._congr(Li, B), "log")
        if len(W) == 1 and len(u) == 3:
            # constant end points: W commutes with itself, so
            # expm(u(s) W) = E0 (I + (u1 s + u2 s^2) W + u1^2 s^2 W^2 / 2 + ...)
            W0 = W[0]
            E0 = symfun_jet([u[0] * W0], "exp")[0]
            EW = E0 @ W0
            E = jsym([E0, u[1] * EW, u[2] * EW + 0.5 * u[1] * u[1] * (EW @ W0)])
        else:
            E = symfun_jet(jmul(u, W), "exp")
        return self._congr(L, E)

    def Exp(self, P, V):
        return self.exp(jc(P), jc(V))[0]

    def Log(self, P, Q):
        return self.log(jc(P), jc(Q))[0]

    def _G(self, P):
        return np.linalg.cholesky(0.5 * (P + P.T))

    def coords(self, P, V):
        Gi = np.linalg.inv(self._G(P))
        S = Gi @ V @ Gi.T
        return vec6(0.5 * (S + S.T))

    def from_coords(self, P, a):
        G = self._G(P)
        V = G @ unvec6(a) @ G.T
        return 0.5 * (V + V.T)

    def tnorm(self, P, V):
        return float(np.linalg.norm(self.coords(P, V)))

    def dist(self, P, Q):
        return self.tnorm(P, self.Log(P, Q))

    def check_tie(self, p, v):
        pass

    def parse(self, row):
        if len(row) != 9:
            raise ValueError("SPD(3) needs 9 numbers per line")
        X = np.array(row, dtype=float).reshape(3, 3)
        if np.max(np.abs(X - X.T)) > 1e-10 * max(1.0, np.max(np.abs(X))):
            raise ValueError("SPD(3) matrix not symmetric")
        X = 0.5 * (X + X.T)
        try:
            np.linalg.cholesky(X)
        except np.linalg.LinAlgError:
            raise ValueError("SPD(3) matrix not positive definite")
        return X

    def flat(self, X):
        return list(np.asarray(X, dtype=float).reshape(-1))


SPACES = {"S^2": Sphere2, "SPD(3)": SPD3}


# ----------------------------------------------------------------------------
# Euclidean MSA weights
# ----------------------------------------------------------------------------
def tie_weights(N):
    w = np.ones(N + 1)
    w[1] = 2.0 / 3.0
    w[N - 1] = 1.5
    return w


_A2 = np.array([1.0, -2.0, 1.0])
G_QUAD = 4.0 * np.outer(_A2, _A2)           # int_0^1 of B_a'' B_b'' (degree 2)
_a3 = np.array([1.0, -2.0, 1.0, 0.0])
_b3 = np.array([0.0, 1.0, -2.0, 1.0])
G_CUB = 12.0 * (np.outer(_a3, _a3) + 0.5 * (np.outer(_a3, _b3) + np.outer(_b3, _a3))
                + np.outer(_b3, _b3))       # int_0^1 of B_a'' B_b'' (degree 3)


def flat_control_rows(N):
    """Rows (over x = [b_1^-..b_{N-1}^-, p_0..p_N]) of the control points of
    every segment of the flat C1 composite curve."""
    nv = 2 * N
    w = tie_weights(N)

    def P(k):
        e = np.zeros(nv)
        e[N - 1 + k] = 1.0
        return e

    def Bm(i):
        e = np.zeros(nv)
        e[i - 1] = 1.0
        return e

    def Bp(i):
        return (1.0 + w[i]) * P(i) - w[i] * Bm(i)

    segs = [np.array([P(0), Bm(1), P(1)])]
    for i in range(2, N):
        segs.append(np.array([P(i - 1), Bp(i - 1), Bm(i), P(i)]))
    segs.append(np.array([P(N - 1), Bp(N - 1), P(N)]))
    return segs


def msa_quadratic_form(N):
    Q = np.zeros((2 * N, 2 * N))
    for K in flat_control_rows(N):
        G = G_QUAD if len(K) == 3 else G_CUB
        Q += K.T @ G @ K
    return Q


def msa_matrix(N):
    """D ((N-1) x (N+1)): b^- = D p minimises the MSA of the flat curve."""
    Q = msa_quadratic_form(N)
    n = N - 1
    return -np.linalg.solve(Q[:n, :n], Q[:n, n:])


# ----------------------------------------------------------------------------
# Composite curve on a space
# ----------------------------------------------------------------------------
def bezier(space, ctrl, u):
    pts = [jc(c) for c in ctrl]
    while len(pts) > 1:
        pts = [space.geodesic(u, pts[j], pts[j + 1]) for j in range(len(pts) - 1)]
    return pts[0]


class Composite:
    def __init__(self, space, R, t0=0.0, dt=1.0):
        self.S = space
        self.R = [np.asarray(r, dtype=float) for r in R]
        self.N = len(R) - 1
        if self.N < 3:
            raise ValueError("need at least 4 data points (N >= 3)")
        self.t0 = float(t0)
        self.dt = float(dt)
        if not self.dt > 0:
            raise ValueError("dt must be positive")
        self.w = tie_weights(self.N)
        self.Zm = [None] * (self.N + 1)
        self.Zp = [None] * (self.N + 1)
        self.V = [None] * (self.N + 1)

    def set_V(self, i, V):
        """Z_i^- = Exp_{R_i}(V), Z_i^+ = Exp_{R_i}(-w_i Log_{R_i} Z_i^-)."""
        S = self.S
        self.V[i] = V
        self.Zm[i] = S.Exp(self.R[i], V)
        tie = -self.w[i] * S.Log(self.R[i], self.Zm[i])
        S.check_tie(self.R[i], tie)
        self.Zp[i] = S.Exp(self.R[i], tie)

    def controls(self, i):
        R, N = self.R, self.N
        if i == 1:
            return [R[0], self.Zm[1], R[1]]
        if i == N:
            return [R[N - 1], self.Zp[N - 1], R[N]]
        return [R[i - 1], self.Zp[i - 1], self.Zm[i], R[i]]

    def locate(self, t):
        N = self.N
        i = int(math.floor((t - self.t0) / self.dt)) + 1
        i = min(max(i, 1), N)
        u = (t - (self.t0 + (i - 1) * self.dt)) / self.dt
        return i, u

    def point(self, t):
        i, u = self.locate(t)
        return bezier(self.S, self.controls(i), [np.float64(u)])[0]

    def end_vel_acc(self, i, end, centre):
        """Velocity and covariant acceleration (coordinates at centre, in
        local-parameter units) of segment i at u = end (0 or 1)."""
        S = self.S
        Y = bezier(S, self.controls(i), [np.float64(end), np.float64(1.0), np.float64(0.0)])
        xi = S.log(jc(centre), Y)
        return S.coords(centre, xi[1]), S.coords(centre, 2.0 * xi[2])

    def knot_data(self):
        """For each knot i = 1..N-1: (velL, accL, velR, accR) in t units."""
        out = []
        for i in range(1, self.N):
            vl, al = self.end_vel_acc(i, 1.0, self.R[i])
            vr, ar = self.end_vel_acc(i + 1, 0.0, self.R[i])
            out.append((vl / self.dt, al / self.dt ** 2, vr / self.dt, ar / self.dt ** 2))
        return out


# ----------------------------------------------------------------------------
# Methods
# ----------------------------------------------------------------------------
def sa_c1_vectors(space, R):
    N = len(R) - 1
    D = msa_matrix(N)
    Vs = []
    for i in range(1, N):
        V = np.zeros_like(np.asarray(R[i], dtype=float))
        for k in range(N + 1):
            if k != i:
                V = V + D[i - 1, k] * space.Log(R[i], R[k])
        Vs.append(V)
    return Vs


def build_sa_c1(space, R, t0=0.0, dt=1.0):
    cur = Composite(space, R, t0, dt)
    for i, V in enumerate(sa_c1_vectors(space, cur.R), start=1):
        cur.set_V(i, V)
    cur.info = {"method": "sa-c1"}
    return cur


class C2System:
    def __init__(self, cur):
        self.c = cur
        self.S = cur.S
        self.N = cur.N
        self.m = cur.S.dim

    def set_x(self, x):
        m = self.m
        for i in range(1, self.N):
            self.c.set_V(i, self.S.from_coords(self.c.R[i], x[(i - 1) * m:i * m]))

    def ends(self, i):
        """(start acc at knot i-1, end acc at knot i) of segment i (None at
        the data end points), plus a magnitude."""
        c = self.c
        st = en = None
        mag = 0.0
        if i >= 2:
            v, st = c.end_vel_acc(i, 0.0, c.R[i - 1])
            mag = max(mag, np.linalg.norm(v), np.linalg.norm(st))
        if i <= self.N - 1:
            v, en = c.end_vel_acc(i, 1.0, c.R[i])
            mag = max(mag, np.linalg.norm(v), np.linalg.norm(en))
        return st, en, mag

    def residual(self, x):
        self.set_x(x)
        N, m = self.N, self.m
        E = [None] + [self.ends(i) for i in range(1, N + 1)]
        r = np.zeros((N - 1) * m)
        for i in range(1, N):
            r[(i - 1) * m:i * m] = E[i][1] - E[i + 1][0]
        scale = max(e[2] for e in E[1:])
        return r, scale, E

    def jacobian(self, x, E, h=1e-7):
        N, m = self.N, self.m
        n = (N - 1) * m
        J = np.zeros((n, n))
        for j in range(1, N):
            for a in range(m):
                col = (j - 1) * m + a
                xp = x.copy()
                xp[col] += h
                V = self.S.from_coords(self.c.R[j], xp[(j - 1) * m:j * m])
                Vold = self.c.V[j]
                self.c.set_V(j, V)
                sj, ej, _ = self.ends(j)
                sk, ek, _ = self.ends(j + 1)
                self.c.set_V(j, Vold)
                # r_{j-1} = E[j-1].en - E[j].st ; r_j = E[j].en - E[j+1].st ;
                # r_{j+1} = E[j+1].en - E[j+2].st
                if j >= 2:
                    J[(j - 2) * m:(j - 1) * m, col] = -(sj - E[j][0]) / h
                J[(j - 1) * m:j * m, col] = ((ej - E[j][1]) - (sk - E[j + 1][0])) / h
                if j + 1 <= N - 1:
                    J[j * m:(j + 1) * m, col] = (ek - E[j + 1][1]) / h
        return J


def build_sa_c2_exact(space, R, t0=0.0, dt=1.0, maxit=60, verbose=False, start=None):
    """start: optional initial coordinates (default: the sa-c1 solution)."""
    cur = build_sa_c1(space, R, t0, dt)
    sysm = C2System(cur)
    x = np.concatenate([space.coords(cur.R[i], cur.V[i]) for i in range(1, cur.N)])
    if start is not None:
        x = np.array(start, dtype=float)
    r, scale, E = sysm.residual(x)
    nr = float(np.max(np.abs(r))) if r.size else 0.0
    r0 = nr
    J = None
    fresh = False
    it = 0
    njac = 0
    for it in range(1, maxit + 1):
        if nr <= 1e-15 * scale:
            break
        if J is None:
            sysm.set_x(x)
            J = sysm.jacobian(x, E)
            fresh = True
            njac += 1
        try:
            dx = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            raise SolveError("sa-c2-exact: singular Jacobian")
        lam = 1.0
        accepted = False
        while lam >= 1.0 / 1024:
            xn = x + lam * dx
            try:
                rn, sn, En = sysm.residual(xn)
                nrn = float(np.max(np.abs(rn)))
                if nrn < nr:
                    accepted = True
                    break
            except CutLocusError:
                pass
            lam *= 0.5
        if not accepted:
            if not fresh:
                J = None          # retry with a Jacobian at the current x
                continue
            break                 # no decrease even with a fresh Jacobian
        red = nrn / nr if nr > 0 else 0.0
        x, r, scale, E, nr = xn, rn, sn, En, nrn
        fresh = False
        if verbose:
            print("  newton it %d lam %.3g |r| %.3e (red %.2e)" % (it, lam, nr, red),
                  file=sys.stderr)
        if nr <= 1e-11 * scale and red > 0.25:
            break                 # at the round-off floor
        if lam < 1.0 or red > 0.05:
            J = None
    sysm.residual(x)
    tol = 1e-10 * max(scale, 1e-300)
    if not (nr <= tol or nr == 0.0):
        raise SolveError("sa-c2-exact: Newton did not converge (|r| = %.3e, "
                         "scale %.3e, %d iterations)" % (nr, scale, it))
    cur.info = {"method": "sa-c2-exact", "residual": nr, "scale": scale,
                "iterations": it, "jacobians": njac, "initial_residual": r0}
    return cur


METHODS = {"sa-c1": build_sa_c1, "sa-c2-exact": build_sa_c2_exact}


# ----------------------------------------------------------------------------
# CLI
# ----------------------------------------------------------------------------
def read_data(path, space):
    pts = []
    with open(path) as f:
        for ln, line in enumerate(f, 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            row = [float(v) for v in s.split(",")]
            try:
                pts.append(space.parse(row))
            except ValueError as e:
                raise ValueError("%s line %d: %s" % (path, ln, e))
    return pts


def sample_times(cur, K):
    tN = cur.t0 + cur.N * cur.dt
    if K == 1:
        return [cur.t0]
    return [cur.t0 + j * (tN - cur.t0) / (K - 1) for j in range(K)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--manifold", required=True, choices=sorted(SPACES))
    ap.add_argument("--method", required=True, choices=sorted(METHODS))
    ap.add_argument("--input", required=True)
    ap.add_argument("--t0", type=float, default=0.0)
    ap.add_argument("--dt", type=float, default=1.0)
    ap.add_argument("--samples", type=int, required=True)
    ap.add_argument("--output", required=True)
    ap.add_argument("--control")
    ap.add_argument("--verbose", action="store_true")
    a = ap.parse_args(argv)
    space = SPACES[a.manifold]()
    try:
        R = read_data(a.input, space)
        if a.samples < 1:
            raise ValueError("--samples must be >= 1")
        if a.method == "sa-c2-exact":
            cur = build_sa_c2_exact(space, R, a.t0, a.dt, verbose=a.verbose)
        else:
            cur = build_sa_c1(space, R, a.t0, a.dt)
        rows = []
        for t in sample_times(cur, a.samples):
            rows.append([t] + space.flat(cur.point(t)))
    except (SolveError, ValueError, OSError, np.linalg.LinAlgError) as e:
        print("symref: error: %s" % e, file=sys.stderr)
        return 1
    with open(a.output, "w") as f:
        f.write(",".join(["t"] + space.header) + "\n")
        for row in rows:
            f.write(",".join("%.17g" % v for v in row) + "\n")
    if a.control:
        with open(a.control, "w") as f:
            for i in range(1, cur.N):
                for lab, Z in (("Z%d-" % i, cur.Zm[i]), ("Z%d+" % i, cur.Zp[i])):
                    f.write(",".join([lab] + ["%.17g" % v for v in space.flat(Z)]) + "\n")
    if a.verbose and "residual" in cur.info:
        print("symref: %s" % cur.info, file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
