#!/usr/bin/python3
"""Turns one run of bench_scaling (JSON lines: space, method, N, sigma,
seconds, status, reason, ...) into OUT/scaling.csv, OUT/scaling.md (the
README's table) and OUT/scaling.png.

scaling.csv: kind (construct | fit | ratio), space, method, N, sigma, value,
unit, status, reason, machine. A fit row holds the least-squares slope of
log(construction time) against log N over the method's cells on that space
(all of them must have run: a failed cell leaves the fit empty, with the
reason); the target is <= 1.15. The ratio row is sa-c2-exact's build time on
S^2 over SO(3) at the largest N, both from the same run (target <= 3)."""
import argparse
import json
import os
import platform
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plotstyle as ps  # noqa: E402
from plotstyle import cpu_model, plt  # noqa: E402

EXPONENT_TARGET = 1.15
RATIO_TARGET = 3.0


def machine():
    model = cpu_model()
    return f"{model + ', ' if model else ''}{os.cpu_count()} CPUs, host {platform.node()}"


def fmt_s(x):
    return f"{x:.3g} s"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("cells", help="bench_scaling output (JSON lines)")
    parser.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    with open(args.cells) as f:
        cells = [json.loads(line) for line in f if line.strip()]
    if not cells:
        raise SystemExit("bench_scaling_report.py: no cells")
    spaces = list(dict.fromkeys(c["space"] for c in cells))
    methods = list(dict.fromkeys(c["method"] for c in cells))
    by = {}
    for c in cells:
        by.setdefault((c["space"], c["method"]), []).append(c)
    mach = machine()
    rows = []
    fits = {}
    for (space, method), cs in by.items():
        cs.sort(key=lambda c: c["N"])
        for c in cs:
            rows.append(("construct", space, method, c["N"], c["sigma"], c["seconds"] if c["status"] != "failed" else "",
                         "s", c["status"], c["reason"]))
        failed = [c for c in cs if c["status"] == "failed"]
        p = None if failed else ps.fit_power([c["N"] for c in cs], [c["seconds"] for c in cs])
        reason = ""
        if failed:
            reason = f"fails at N = {', '.join(str(c['N']) for c in failed)}: {failed[-1]['reason']}"
        fits[(space, method)] = (p, reason, cs[0]["N"], cs[-1]["N"], cs[0]["sigma"])
        rows.append(("fit", space, method, cs[-1]["N"], cs[0]["sigma"], "" if p is None else f"{p:.4f}",
                     "exponent of construction time in N", "ok" if p is not None and p <= EXPONENT_TARGET else "above target"
                     if p is not None else "failed", reason))
    ratio = None
    s2 = [c for c in by.get(("S^2", "sa-c2-exact"), []) if c["status"] != "failed"]
    so3 = [c for c in by.get(("SO(3)", "sa-c2-exact"), []) if c["status"] != "failed"]
    common = sorted({c["N"] for c in s2} & {c["N"] for c in so3})
    if common:
        nmax = common[-1]
        t_s2 = next(c["seconds"] for c in s2 if c["N"] == nmax)
        t_so3 = next(c["seconds"] for c in so3 if c["N"] == nmax)
        ratio = (nmax, t_s2, t_so3, t_s2 / t_so3)
        rows.append(("ratio", "S^2 / SO(3)", "sa-c2-exact", nmax, "", f"{ratio[3]:.4f}", "time ratio",
                     "ok" if ratio[3] <= RATIO_TARGET else "above target", ""))
    os.makedirs(args.out, exist_ok=True)

    def q(v):
        v = str(v)
        return '"' + v.replace('"', '""') + '"' if ("," in v or '"' in v) else v

    lines = ["kind,space,method,N,sigma,value,unit,status,reason,machine"]
    for r in rows:
        lines.append(",".join(q(v if not isinstance(v, float) else f"{v:.6g}") for v in r) + "," + q(mach))
    ps.write_text_atomic(os.path.join(args.out, "scaling.csv"), "\n".join(lines) + "\n")

    Ns = sorted({c["N"] for c in cells})
    md = [f"Construction time (`Method::solve`, the fastest of up to 5 builds) on random walks, N = "
          f"{', '.join(str(n) for n in Ns)}; {mach}. Exponent: least-squares slope of log time against log N "
          f"(target <= {EXPONENT_TARGET:g}).", "",
          "| method | " + " | ".join(spaces) + " |", "|---|" + "---|" * len(spaces)]
    notes = []
    for method in methods:
        cellstr = []
        for space in spaces:
            if (space, method) not in fits:
                cellstr.append("")
                continue
            p, reason, n0, n1, sigma = fits[(space, method)]
            if p is None:
                notes.append(f"`{method}` on {space}: {reason}")
                cellstr.append(f"fails [{len(notes)}]")
            else:
                t1 = next(c["seconds"] for c in by[(space, method)] if c["N"] == n1)
                mark = "" if p <= EXPONENT_TARGET else " (above)"
                extra = f", N <= {n1}" if n1 != Ns[-1] else ""
                cellstr.append(f"{p:.2f}{mark} ({fmt_s(t1)} at {n1}{extra}, sigma {sigma:g})")
        md.append(f"| `{method}` | " + " | ".join(cellstr) + " |")
    if ratio:
        md += ["", f"sa-c2-exact at N = {ratio[0]}: S^2 {fmt_s(ratio[1])}, SO(3) {fmt_s(ratio[2])}, "
               f"ratio {ratio[3]:.2f} (target <= {RATIO_TARGET:g}), in the same run."]
    if notes:
        md += [""] + [f"{k + 1}. {n[:600]}" for k, n in enumerate(notes)]
    ps.write_text_atomic(os.path.join(args.out, "scaling.md"), "\n".join(md) + "\n")

    ps.apply()
    fig, axes = plt.subplots(1, len(spaces), figsize=(3.2 * len(spaces), 3.4), sharey=True)
    if len(spaces) == 1:
        axes = [axes]
    for ax, space in zip(axes, spaces):
        for method in sorted(methods, key=ps.method_sort_key):
            cs = [c for c in by.get((space, method), []) if c["status"] != "failed"]
            if cs:
                ax.plot([c["N"] for c in cs], [c["seconds"] for c in cs], marker=ps.marker(method),
                        color=ps.color(method), label=method)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("N")
        ax.set_title(space)
    axes[0].set_ylabel("build time (s)")
    axes[-1].legend(fontsize=6)
    ps.savefig(fig, os.path.join(args.out, "scaling.png"))
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
