#!/usr/bin/python3
"""Times the Python bindings against the C++ batch they call, in one process
on the same curves and times (scripts/bench.sh runs it; PYTHONPATH must
reach the build's python/ folder).

Two targets:
  - one call on a small curve (curve(0.5) on an N = 10 SO(3) curve) costs at
    most 20 us more than the library's own batch call at that one time;
  - vectorised evaluation (curve(t) for 1e5 times) takes at most 1.5x the
    library's batch, Curve::evaluate_batch(times, order, side).

The C++ side is riembez._riembez._time_batch, timed by std::chrono with no
Python in the loop (best mean of several measurements), in two forms:
evaluate_batch, which returns new arrays on every call as curve(t) does (the
target's baseline), and jet_batch into buffers allocated once, the floor
(what curve(t, out=...) calls). Fresh multi-megabyte arrays cost page faults
on every call once the allocator has returned freed memory to the system,
in C++ as in Python; the out= rows show what is left without them. The
Python side is timeit on the public call, best mean of as many measurements.
Writes JSON (--json) and a Markdown table (--md), and prints the table.
"""
import argparse
import json
import os
import platform
import sys
import timeit

import numpy as np

import riembez
from riembez import _riembez

OVERHEAD_TARGET_US = 20.0
RATIO_TARGET = 1.5
REPEATS = 7


def walk(spec, n_points, step, seed):
    M = riembez.Manifold(spec)
    points = [M.random_point(seed)]
    for k in range(1, n_points):
        points.append(M.exp(points[-1], step * M.random_tangent(points[-1], seed + k)))
    return np.array(points)


def python_time(call, number):
    return min(timeit.repeat(call, number=number, repeat=REPEATS)) / number


def one_call(curve, label, order, calls):
    t = 0.5
    py = python_time(lambda: curve(t, order=order), calls)
    cpp = _riembez._time_batch(curve, np.array([t]), order=order, calls=calls, repeats=REPEATS, api="jet_batch")
    overhead_us = (py - cpp) * 1e6
    return {"kind": "one_call", "case": label, "method": curve.method, "space": curve.manifold,
            "N": len(curve.times) - 1, "times": 1, "order": order, "python_s": py, "cpp_s": cpp,
            "overhead_us": overhead_us, "target": f"<= {OVERHEAD_TARGET_US:g} us",
            "met": overhead_us <= OVERHEAD_TARGET_US}


def batch(curve, label, order, m):
    t = np.linspace(curve.t_begin, curve.t_end, m)
    py = python_time(lambda: curve(t, order=order), 1)
    out = curve(t, order=order)  # the caller's arrays, reused by every call below
    py_out = python_time(lambda: curve(t, order=order, out=out), 1)
    cpp_api = _riembez._time_batch(curve, t, order=order, calls=1, repeats=REPEATS, api="evaluate_batch")
    cpp_floor = _riembez._time_batch(curve, t, order=order, calls=1, repeats=REPEATS, api="jet_batch")
    ratio = py / cpp_api
    return {"kind": "batch", "case": label, "method": curve.method, "space": curve.manifold,
            "N": len(curve.times) - 1, "times": m, "order": order, "python_s": py, "python_out_s": py_out,
            "cpp_evaluate_batch_s": cpp_api, "cpp_jet_batch_s": cpp_floor, "ratio": ratio,
            "ratio_to_jet_batch": py / cpp_floor, "ratio_out_to_jet_batch": py_out / cpp_floor,
            "per_point_ns": py / m * 1e9, "target": f"<= {RATIO_TARGET:g}x", "met": ratio <= RATIO_TARGET}


def markdown(rows):
    lines = ["One call on a small curve: Python's curve(t) against the library's batch call at that one time "
             "(jet_batch, no Python in the loop).", "",
             "| case | order | Python | C++ | overhead | target | met |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        if r["kind"] == "one_call":
            lines.append(f"| {r['case']} | {r['order']} | {r['python_s'] * 1e6:.2f} us | {r['cpp_s'] * 1e6:.2f} us | "
                         f"+{r['overhead_us']:.2f} us | {r['target']} | {'yes' if r['met'] else 'NO'} |")
    lines += ["", "Vectorised evaluation: curve(t) (new arrays each call) against C++ `evaluate_batch(times, order, "
              "side)` (a new CurveSamples each call), and both, with curve(t, out=...) (the caller's arrays), "
              "against `jet_batch` into buffers allocated once.", "",
              "| case | times | order | curve(t) | evaluate_batch | ratio | target | met | curve(t, out=) | "
              "jet_batch | curve(t) / jet_batch | out= / jet_batch |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        if r["kind"] == "batch":
            ms = lambda x: f"{x * 1e3:.2f} ms"  # noqa: E731
            lines.append(f"| {r['case']} | {r['times']} | {r['order']} | {ms(r['python_s'])} | "
                         f"{ms(r['cpp_evaluate_batch_s'])} | {r['ratio']:.2f}x | {r['target']} | "
                         f"{'yes' if r['met'] else 'NO'} | {ms(r['python_out_s'])} | {ms(r['cpp_jet_batch_s'])} | "
                         f"{r['ratio_to_jet_batch']:.2f}x | {r['ratio_out_to_jet_batch']:.2f}x |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", help="write the rows as JSON here")
    parser.add_argument("--md", help="write the Markdown table here")
    parser.add_argument("--times", type=int, default=100000, help="times of the vectorised evaluation (1e5)")
    parser.add_argument("--calls", type=int, default=20000, help="calls per measurement of the one-time call")
    args = parser.parse_args(argv)

    small = riembez.interpolate(walk("SO(3)", 11, 0.6, 1))  # sa-c2-exact, N = 10
    s2 = riembez.interpolate(walk("S^2", 11, 0.6, 2), manifold="S^2")
    rows = [one_call(small, "SO(3) sa-c2-exact N=10, curve(0.5)", 0, args.calls),
            one_call(small, "SO(3) sa-c2-exact N=10, curve(0.5, order=2)", 2, args.calls),
            one_call(s2, "S^2 sa-c2-exact N=10, curve(0.5)", 0, args.calls)]
    large = riembez.interpolate(walk("SO(3)", 1001, 0.6, 3))  # N = 1000
    spline = riembez.interpolate(walk("SO(3)", 1001, 0.6, 3), method="rotation-spline")
    for order in (0, 1, 2):
        rows.append(batch(large, f"SO(3) sa-c2-exact N=1000, curve(t, order={order})", order, args.times))
    rows.append(batch(spline, "SO(3) rotation-spline N=1000, curve(t)", 0, args.times))
    rows.append(batch(s2, "S^2 sa-c2-exact N=10, curve(t)", 0, args.times))
    rows.append(batch(s2, "S^2 sa-c2-exact N=10, curve(t, order=2)", 2, args.times // 10))

    meta = {"machine": platform.node(), "python": sys.version.split()[0], "numpy": np.__version__,
            "riembez": riembez.__version__, "cpus": os.cpu_count(), "load_average": os.getloadavg()}
    table = markdown(rows)
    print(table, end="")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"meta": meta, "rows": rows}, f, indent=2)
            f.write("\n")
    if args.md:
        with open(args.md, "w") as f:
            f.write(f"Python bindings against the C++ batch, same process and data "
                    f"(load average {meta['load_average'][0]:.1f} on {meta['cpus']} cores):\n\n" + table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
