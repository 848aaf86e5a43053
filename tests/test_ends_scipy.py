#!/usr/bin/python3
"""riembez's end conditions against scipy.interpolate.CubicSpline on R^m.

On a flat space the C2 curve with cubic segments and natural, clamped or
periodic ends is the cubic spline with the same bc_type, so `riembez
interpolate --method sa-c2-exact --ends X` must give scipy's values, first
and second derivatives at any times, uniform or not, to 1e-10 of their
scale; so must sa-c1 with natural ends (the C1 minimiser of the energy with
free ends is the natural spline). Usage: test_ends_scipy.py RIEMBEZ_CLI

Exit 0 pass, 1 fail; 77 (skip) if scipy is missing, unless
RIEMBEZ_REQUIRE_SCIPY=1.
"""
import os
import subprocess
import sys
import tempfile

import numpy as np

try:
    from scipy.interpolate import CubicSpline
except ImportError as e:  # pragma: no cover
    if os.environ.get("RIEMBEZ_REQUIRE_SCIPY") == "1":
        print(f"RIEMBEZ_REQUIRE_SCIPY=1 but scipy is missing: {e}")
        sys.exit(1)
    print(f"skip: scipy is missing: {e}")
    sys.exit(77)


def g17(x):
    return "%.17g" % x


def run_case(cli, tmp, name, t, y, bc, extra, method="sa-c2-exact"):
    data = os.path.join(tmp, name + ".csv")
    with open(data, "w") as f:
        f.write("t," + ",".join(f"x{i + 1}" for i in range(y.shape[1])) + "\n")
        for tk, yk in zip(t, y):
            f.write(",".join(g17(v) for v in [tk, *yk]) + "\n")
    ts = np.concatenate([np.linspace(t[0], t[-1], 97), t[1:-1]])
    at = os.path.join(tmp, name + "-at.csv")
    with open(at, "w") as f:
        f.write("\n".join(g17(v) for v in ts) + "\n")
    curve, deriv = os.path.join(tmp, name + "-curve.csv"), os.path.join(tmp, name + "-d.csv")
    cmd = [cli, "interpolate", "-m", method, "--manifold", f"R^{y.shape[1]}", "-i", data, "-o", curve,
           "--at", at, "--derivatives", deriv] + extra
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        print(f"{name}: riembez failed ({r.returncode}): {r.stderr}")
        return False
    values = np.loadtxt(curve, delimiter=",", skiprows=1, ndmin=2)
    m = y.shape[1]
    d = np.genfromtxt(deriv, delimiter=",", skip_header=1)
    d = np.delete(d, 1, axis=1)  # the side column
    s = CubicSpline(t, y, bc_type=bc)
    ok = True
    for label, ours, ref in [("value", values[:, 1:], s(ts)), ("velocity", d[:, 1:1 + m], s(ts, 1)),
                             ("acceleration", d[:, 1 + m:1 + 2 * m], s(ts, 2))]:
        err = np.max(np.abs(ours - ref)) / max(1.0, np.max(np.abs(ref)))
        good = err <= 1e-10
        ok &= good
        print(f"{name} {label}: max relative difference {err:.2e} {'ok' if good else 'FAIL'}")
    return ok


def main():
    cli = sys.argv[1]
    rng = np.random.default_rng(7)
    ok = True
    with tempfile.TemporaryDirectory(prefix="riembez-test-ends-") as tmp:
        for times in ["uniform", "non-uniform"]:
            N = 12
            t = np.arange(N + 1) * 0.5 + 1.0 if times == "uniform" else np.cumsum(
                np.concatenate([[2.0], rng.uniform(0.2, 1.5, N)]))
            y = np.cumsum(rng.normal(size=(N + 1, 3)), axis=0)
            ok &= run_case(cli, tmp, f"natural-{times}", t, y, "natural", ["--ends", "natural"])
            # sa-c1's natural ends: the C1 MSA optimum with free ends, which
            # on a flat space is the natural cubic spline too.
            ok &= run_case(cli, tmp, f"sa-c1-natural-{times}", t, y, "natural", ["--ends", "natural"], "sa-c1")
            v0, vN = rng.normal(size=3), rng.normal(size=3)
            ok &= run_case(cli, tmp, f"clamped-{times}", t, y, ((1, v0), (1, vN)),
                           ["--ends", "clamped", "--end-velocities", ",".join(g17(v) for v in [*v0, *vN])])
            yp = y.copy()
            yp[-1] = yp[0]
            ok &= run_case(cli, tmp, f"periodic-{times}", t, yp, "periodic", ["--ends", "periodic"])
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
