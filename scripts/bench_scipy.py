#!/usr/bin/python3
"""Times scipy.spatial.transform.RotationSpline on the benchmark data (the
CSV written by bench_riembez with RIEMBEZ_BENCH_DATA): construction, best of
--repeat, and evaluation at --points sorted times, best of --repeat: the
rotations, the angular rates spline(t, 1) and the angular accelerations
spline(t, 2). Prints one JSON object: scipy version, N, construct_s,
eval_ns_per_point, rate_ns_per_point, acceleration_ns_per_point."""
import argparse
import json
import sys
import time

import numpy as np
import scipy
from scipy.spatial.transform import Rotation, RotationSpline


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("data", help="t,m11..m33 CSV")
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    raw = np.loadtxt(args.data, delimiter=",", skiprows=1)
    if raw.ndim != 2 or raw.shape[1] != 10:
        raise SystemExit(f"bench_scipy.py: {args.data}: expected 10 columns t,m11..m33, got shape {raw.shape}")
    t = raw[:, 0]
    rot = Rotation.from_matrix(raw[:, 1:].reshape(-1, 3, 3))
    build = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        spline = RotationSpline(t, rot)
        build.append(time.perf_counter() - t0)
    ts = np.linspace(t[0], t[-1], args.points)
    ev = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        out = spline(ts)
        ev.append(time.perf_counter() - t0)
    assert len(out) == args.points
    # Angular rate and acceleration: spline(t, 1) and spline(t, 2).
    deriv = {}
    for order in (1, 2):
        best = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            d = spline(ts, order)
            best.append(time.perf_counter() - t0)
        assert d.shape == (args.points, 3)
        deriv[order] = 1e9 * min(best) / args.points
    print(json.dumps({"scipy": scipy.__version__, "N": len(t) - 1, "construct_s": min(build),
                      "eval_ns_per_point": 1e9 * min(ev) / args.points, "points": args.points,
                      "rate_ns_per_point": deriv[1], "acceleration_ns_per_point": deriv[2]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
