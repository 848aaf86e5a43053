#!/usr/bin/python3
"""Merges one bench run (Google Benchmark JSON of bench_riembez, the JSON
line of bench_scipy.py and the JSON lines of bench_memory, measured in the
same run) into OUT/bench.csv, OUT/bench.md (the table the README shows) and
OUT/construct.png.

bench.csv: kind (construct | evaluate | evaluate_one | fit | memory | read),
method, N, value, unit, speedup_vs_scipy (scipy's time / ours; > 1: ours is
faster), target (the issue-6 target: a speed-up, for memory the MiB limit, for
read the limit in seconds), machine. evaluate is evaluate_batch (sorted times,
chunks of 4096), evaluate_one one evaluate(t) call per time, read
io::read_data_csv of an N-point SO(3) data CSV (BM_ReadCsv)."""
import argparse
import json
import os
import platform
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plotstyle as ps  # noqa: E402
from plotstyle import plt  # noqa: E402

# issue 6: same-run speed-ups over scipy's RotationSpline at N = 2e4
TARGETS = {("construct", "rotation-spline"): 20.0, ("evaluate", "rotation-spline"): 10.0,
           ("construct", "sa-c2-exact"): 1.0, ("construct", "sa-c1-local"): 1.0, ("evaluate", "sa-c1-local"): 4.0,
           ("evaluate", "sa-c2-exact"): 4.0}
READ_LIMIT_S = 1.0  # reading the data CSV at N = 10^6 SO(3) points
UNIT_S = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}
# Derivatives: values, velocities and accelerations together at least 5x
# faster than scipy's spline(t, 2) alone, and at most 3x the value-only batch;
# the metrics of one curve in at most 50 ms.
JET_SPEEDUP_TARGET = 5.0
JET_COST_TARGET = 3.0
METRICS_MS_TARGET = 50.0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("gbench", help="bench_riembez --benchmark_format=json output")
    parser.add_argument("scipy", help="bench_scipy.py output")
    parser.add_argument("--memory", help="bench_memory output (JSON lines)")
    parser.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    with open(args.gbench) as f:
        gb = json.load(f)
    with open(args.scipy) as f:
        sp = json.loads(f.read().strip().splitlines()[-1])
    memory = []
    if args.memory:
        with open(args.memory) as f:
            memory = [json.loads(line) for line in f if line.strip()]
    model = ps.cpu_model()
    machine = (f"{model + ', ' if model else ''}{gb['context'].get('num_cpus', '?')} x "
               f"{gb['context'].get('mhz_per_cpu', '?')} MHz, host {platform.node()}")
    rows, construct, reads = [], {}, []
    for b in gb["benchmarks"]:
        parts = b["name"].split("/")
        kind = {"BM_Construct": "construct", "BM_Evaluate": "evaluate", "BM_EvaluateOne": "evaluate_one",
                "BM_Jets": "jets", "BM_JetGeneric": "jet_generic", "BM_Metrics": "metrics",
                "BM_ReadCsv": "read"}.get(parts[0])
        if kind is None:
            raise SystemExit(f"bench_report.py: unknown benchmark {b['name']}")
        method = "read_data_csv" if kind == "read" else parts[1]
        N = int(b.get("N", 0))
        if kind == "jets":
            kind = f"jets{parts[2]}"  # order 1 or 2
        if kind == "read":
            secs = b["real_time"] * UNIT_S[b["time_unit"]]
            reads.append((N, secs, b.get("bytes")))
            rows.append(("read", method, N, secs, "s", None))
        elif kind == "metrics":
            ms = 1e3 * b["real_time"] * UNIT_S[b["time_unit"]]
            rows.append(("metrics", method, N, ms, "ms", None))
        elif kind in ("jets1", "jets2", "jet_generic"):
            ns = 1e9 / b["items_per_second"]
            ref = sp.get("rate_ns_per_point" if kind == "jets1" else "acceleration_ns_per_point")
            rows.append((kind, method, N, ns, "ns/point", None if ref is None else ref / ns))
        elif kind == "construct":
            secs = b["real_time"] * UNIT_S[b["time_unit"]]
            construct.setdefault(method, []).append((N, secs))
            speed = sp["construct_s"] / secs if N == sp["N"] else None
            rows.append(("construct", method, N, secs, "s", speed))
        else:
            ns = 1e9 / b["items_per_second"]
            rows.append((kind, method, N, ns, "ns/point", sp["eval_ns_per_point"] / ns))
    fit_range = {}
    for method, pts in construct.items():
        p = ps.fit_power([n for n, _ in pts], [s for _, s in pts])
        fit_range[method] = (min(n for n, _ in pts), max(n for n, _ in pts))
        rows.append(("fit", method, max(n for n, _ in pts), p, "exponent of construct_s in N", None))
    for m in memory:
        rows.append(("memory", m["method"], m["N"], m["peak_rss_mib"], "MiB", None))
    rows.append(("construct", "scipy RotationSpline", sp["N"], sp["construct_s"], "s", 1.0))
    rows.append(("evaluate", "scipy RotationSpline", sp["N"], sp["eval_ns_per_point"], "ns/point", 1.0))
    os.makedirs(args.out, exist_ok=True)
    lines = ["kind,method,N,value,unit,speedup_vs_scipy,target,machine"]
    for kind, method, N, v, unit, speed in rows:
        t = TARGETS.get((kind, method)) if N == sp["N"] else None
        if kind == "memory":
            t = 1024.0
        if kind == "read":
            t = READ_LIMIT_S
        lines.append(",".join([kind, method, str(N), f"{v:.6g}", unit, "" if speed is None else f"{speed:.3g}",
                               "" if t is None else f"{t:g}", f'"{machine}"']))
    ps.write_text_atomic(os.path.join(args.out, "bench.csv"), "\n".join(lines) + "\n")

    md = [f"SO(3), N = {sp['N']} (random walk, steps 0.35 rad), one core of {machine}; scipy {sp['scipy']} "
          "measured in the same run. Speed-up = scipy's time / ours.", "",
          "| what | method | ours | scipy | speed-up | target |", "|---|---|---|---|---|---|"]
    what = {"construct": "build", "evaluate": "evaluate (batch)", "evaluate_one": "evaluate (one call per time)"}
    for kind, method, N, v, unit, speed in sorted(rows, key=lambda r: list(what).index(r[0]) if r[0] in what else 9):
        if N != sp["N"] or method.startswith("scipy") or kind not in what:
            continue
        ref = sp["construct_s"] if kind == "construct" else sp["eval_ns_per_point"]
        t = TARGETS.get((kind, method))
        md.append(f"| {what[kind]} | `{method}` | {v:.3g} {unit} | {ref:.3g} {unit} "
                  f"| {speed:.2g}x | {'' if t is None else f'>= {t:g}x'} |")
    md += ["", "Fitted exponents of build time in N (range): " + ", ".join(
        f"`{m}` {v:.2f} ({fit_range[m][0]:g}..{fit_range[m][1]:g})"
        for k, m, _, v, _, _ in rows if k == "fit" and v is not None) + "."]
    for N, secs, size in reads:
        md += ["", f"Reading the data CSV (`riembez interpolate --input`: a time and the 9 entries of R_k per line, "
               f"17 digits) of N = {N:g} SO(3) points{f', {size / 2**20:.0f} MiB' if size else ''}: {secs:.3g} s "
               f"(limit {READ_LIMIT_S:g} s; `io::read_data_csv`, every check included)."]
    if memory:
        md += ["", f"Build and evaluate at N = {memory[0]['N']:g} ({memory[0]['evals']:g} evaluations, one process each; "
               "then the metrics; peak RSS of the whole process, data included; limit 1024 MiB):", "",
               "| method | build | evaluate | metrics | peak RSS |", "|---|---|---|---|---|"]
        for m in memory:
            md.append(f"| `{m['method']}` | {m['build_s']:.3g} s | {m['eval_ns_per_point']:.3g} ns/point "
                      f"| {m['metrics_s']:.3g} s "
                      f"| {m['peak_rss_mib']:.0f} MiB |")
    # Derivatives: ours against scipy's spline(t, 1) / (t, 2), and against our
    # own value-only batch and generic Taylor2 jets measured in the same run.
    by = {(k, m): v for k, m, N, v, _, _ in rows if N == sp["N"]}
    jet_methods = sorted({m for k, m in by if k == "jets2"}, key=ps.method_sort_key)
    if jet_methods:
        md += ["", "Derivatives at the same times (ns per point; jets: value, velocity and covariant acceleration "
               "together; scipy's spline(t, 1) gives only the rates, spline(t, 2) only the accelerations):", "",
               "| method | value | + velocity | + acceleration | cost vs value | generic jet | fast vs generic "
               f"| scipy (t, 2) | speed-up | metrics | targets |", "|---|---|---|---|---|---|---|---|---|---|---|"]
        for m in jet_methods:
            v0, v1, v2 = by.get(("evaluate", m)), by.get(("jets1", m)), by.get(("jets2", m))
            g, met = by.get(("jet_generic", m)), by.get(("metrics", m))
            a = sp.get("acceleration_ns_per_point")
            f = lambda x: "" if x is None else f"{x:.3g}"
            md.append(f"| `{m}` | {f(v0)} | {f(v1)} | {f(v2)} | {f(v2 / v0 if v0 and v2 else None)}x "
                      f"| {f(g)} | {f(g / v2 if g and v2 else None)}x | {f(a)} | {f(a / v2 if a and v2 else None)}x "
                      f"| {f(met)} ms | cost <= {JET_COST_TARGET:g}x, speed-up >= {JET_SPEEDUP_TARGET:g}x, "
                      f"metrics <= {METRICS_MS_TARGET:g} ms |")
    ps.write_text_atomic(os.path.join(args.out, "bench.md"), "\n".join(md) + "\n")

    ps.apply()
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for method, pts in sorted(construct.items(), key=lambda kv: ps.method_sort_key(kv[0])):
        pts.sort()
        ax.plot([n for n, _ in pts], [s for _, s in pts], marker=ps.marker(method), color=ps.color(method),
                label=method)
    ax.plot([sp["N"]], [sp["construct_s"]], marker="*", markersize=12, color="#d62728", linestyle="none",
            label=f"scipy RotationSpline {sp['scipy']}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("N")
    ax.set_ylabel("build time (s)")
    ax.set_title("construction on SO(3)")
    ax.legend()
    ps.savefig(fig, os.path.join(args.out, "construct.png"))
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
