#!/usr/bin/python3
"""riembez from Python in one page: interpolate rotations (SO(3)) and
directions (S^2), evaluate the curves and their derivatives, print the
metrics, and save a plot.

    PYTHONPATH=build/python /usr/bin/python3 examples/quickstart.py [PLOT.png]

Without PLOT.png the figure goes to a new temporary folder; the path is
printed either way."""

import argparse
import os
import tempfile

import numpy as np

import riembez

import matplotlib  # noqa: E402  (after numpy/riembez; the backend before pyplot)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def random_walk(manifold, n_points, step, seed):
    """n_points points of `manifold`, consecutive ones `step` apart along random geodesics."""
    points = [manifold.random_point(seed)]
    for k in range(1, n_points):
        u = manifold.random_tangent(points[-1], seed + k)
        points.append(manifold.exp(points[-1], step * u))
    return np.array(points)


def print_metrics(label, curve):
    m = curve.metrics()
    print(f"{label:32s} status {curve.status:4s}  interp_err_max {m['interp_err_max']:.1e}  "
          f"c1_defect_max {m['c1_defect_max']:.1e}  c2_defect_max {m['c2_defect_max']:.1e}  msa {m['msa']:.4g}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("plot", nargs="?", help="where to write the PNG (default: a new temporary folder)")
    args = parser.parse_args()
    print(f"riembez {riembez.__version__}")

    # --- SO(3): 9 rotations at t = 0..8, two interpolants ---------------
    so3 = riembez.Manifold("SO(3)")
    R = random_walk(so3, 9, 0.9, seed=7)                      # (9, 3, 3)
    c2 = riembez.interpolate(R)                                # sa-c2-exact: C2, every point kept
    spline = riembez.interpolate(R, method="rotation-spline")  # scipy's RotationSpline algorithm
    t = np.linspace(c2.t_begin, c2.t_end, 801)
    values, velocities, accelerations = c2(t, order=2)       # (801, 3, 3) each
    assert np.allclose(c2(np.arange(9.0)), R, atol=1e-12)    # it interpolates
    rates = {c.method: c.angular_rate(t) for c in (c2, spline)}          # body rates, (801, 3)
    spins = {c.method: c.angular_acceleration(t) for c in (c2, spline)}
    print_metrics("SO(3) sa-c2-exact", c2)
    print_metrics("SO(3) rotation-spline", spline)

    # --- S^2: 7 directions at non-uniform times --------------------------
    s2 = riembez.Manifold("S^2")
    X = random_walk(s2, 7, 0.6, seed=3)                       # (7, 3) unit vectors
    times = np.array([0.0, 0.7, 1.2, 2.5, 3.0, 4.4, 5.0])
    path = riembez.interpolate(X, times=times, manifold=s2)   # sa-c2-exact on the sphere
    ts = np.linspace(path.t_begin, path.t_end, 601)
    points, v = path(ts, order=1)
    speed = np.linalg.norm(v, axis=1)
    # Beyond the data: continue along the end geodesics for 0.5 time units.
    before = path(np.linspace(path.t_begin - 0.5, path.t_begin, 51), extrapolate="geodesic")
    after = path(np.linspace(path.t_end, path.t_end + 0.5, 51), extrapolate="geodesic")
    print_metrics("S^2 sa-c2-exact, non-uniform t", path)
    print(f"S^2 knots: {path.breakpoints}")

    # --- the plot ---------------------------------------------------------
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    ax = axes[0, 0]
    for (name, w), style in zip(rates.items(), ("-", "--")):
        for k, axis in enumerate("xyz"):
            ax.plot(t, w[:, k], style, color=f"C{k}", label=f"{name} w{axis}")
    ax.set(title="SO(3): body angular rate", xlabel="t", ylabel="rad / unit time")
    ax.legend(fontsize=7, ncol=2)
    ax = axes[0, 1]
    for (name, a), style in zip(spins.items(), ("-", "--")):
        ax.plot(t, np.linalg.norm(a, axis=1), style, label=name)
    ax.set(title="SO(3): |angular acceleration| (both C2)", xlabel="t")
    ax.legend(fontsize=8)
    ax = axes[1, 0]
    ax.plot(before[:, 0], before[:, 1], ":", color="0.5", label="geodesic extrapolation")
    ax.plot(after[:, 0], after[:, 1], ":", color="0.5")
    ax.plot(points[:, 0], points[:, 1], color="C2", label="sa-c2-exact")
    ax.plot(X[:, 0], X[:, 1], "o", color="k", label="data")
    ax.set(title="S^2: the path seen from above (x, y)", xlabel="x", ylabel="y", aspect="equal")
    ax.legend(fontsize=8)
    ax = axes[1, 1]
    ax.plot(ts, speed, color="C2")
    for tk in times:
        ax.axvline(tk, color="0.85", lw=0.8)
    ax.set(title="S^2: speed |gamma'(t)| (non-uniform knots in grey)", xlabel="t")
    fig.tight_layout()

    out = args.plot or os.path.join(tempfile.mkdtemp(prefix="riembez-quickstart-"), "quickstart.png")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
