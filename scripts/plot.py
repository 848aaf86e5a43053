#!/usr/bin/python3
"""Draws the figures of one sweep results folder (riembez run ... --out DIR).

Reads only DIR/table.csv, DIR/convergence.csv and DIR/orders.csv; writes PNGs
to DIR/plots/ (or --out). Every figure uses the colour and marker of
plotstyle.METHOD_STYLE for each method. Points are medians over the seeds of
a grid point, the band the interquartile range; rows whose status is not ok
are left out and counted in the legend ("3/10 failed"). Figures:

  vs-N_<group>.png          interp_err_last and c2_defect_max against N
  msa-ratio-vs-sigma_<g>.png  msa_ratio (msa / msa of riemannian-cubic) against sigma
  msa-ratio-vs-n_<g>.png      msa_ratio against n
  traces.png                cost and gradient norm against iteration, every iterative method
  orders_<group>.png        truth_err_max (and dashed truth_err_interior) against h, log-log, fitted slopes in the legend
  construct-vs-N_<g>.png    construct_s against N, log-log, fitted exponent in the legend

<group> names the study, the manifold (SO3, S2, SPD3, Gr4-2, ...) and the
other fixed axes, so a sweep over several spaces gets one figure per space.
DIR/plots/ belongs to this script: its old PNGs are removed first. A figure
whose data are absent (no N axis, no riemannian-cubic, no traces) is
skipped with a line on stderr. Prints the paths written, one per line.
"""
import argparse
import glob
import os
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plotstyle as ps  # noqa: E402
from plotstyle import plt  # noqa: E402


def label_value(x):
    if x in ("", None):
        return ""
    try:
        return f"{float(x):g}"
    except ValueError:  # a manifold's name
        return str(x)


def group_name(study, fixed):
    # The manifold's name alone ("SO3", "S2", "Gr4-2"); other axes keyed ("sigma0.2").
    parts = [study] + [label_value(v) if k == "manifold" else f"{k}{label_value(v)}" for k, v in fixed if v != ""]
    return "_".join(p.replace("(", "").replace(")", "").replace(" ", "").replace("^", "").replace(",", "-")
                    for p in parts if p)


def series(rows, xkey, fixed_keys, with_h=False):
    """{(study, fixed values): {method: {x: [rows]}}} for the groups where x
    takes at least three values (fewer make no curve worth a figure). Rows of
    convergence studies (an h axis) only when with_h: there N = span / h is
    not a grid axis of its own."""
    groups = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    for r in rows:
        if r["status"] == "unsupported" or r.get(xkey, "") == "":
            continue
        if r.get("h", "") != "" and not with_h and xkey != "h":
            continue
        key = (r["study"], tuple((k, r.get(k, "")) for k in fixed_keys))
        groups[key][r["method"]][float(r[xkey])].append(r)
    return {k: v for k, v in groups.items() if len({x for m in v.values() for x in m}) >= 3}


def draw_metric(ax, by_method, metric, logx=False, floor=True):
    drawn = False
    for method in sorted(by_method, key=ps.method_sort_key):
        xs, med, lo, hi = [], [], [], []
        failed = total = 0
        for x in sorted(by_method[method]):
            rows = by_method[method][x]
            total += len(rows)
            failed += sum(r["status"] != "ok" for r in rows)
            vals = [ps.num(r, metric) for r in rows if r["status"] == "ok"]
            vals = [v for v in vals if v is not None]
            if not vals:
                continue
            if floor:
                vals = [max(v, ps.LOG_FLOOR) for v in vals]
            xs.append(x)
            med.append(ps.median(vals))
            lo.append(ps.quantile(vals, 0.25))
            hi.append(ps.quantile(vals, 0.75))
        c = ps.color(method)
        if not xs:
            if total:  # say so rather than leave it out silently
                ax.plot([], [], marker=ps.marker(method), color=c, linestyle="none",
                        label=f"{method} (all {total} failed)")
            continue
        label = method + (f" ({failed}/{total} failed)" if failed else "")
        ax.plot(xs, med, marker=ps.marker(method), color=c, label=label)
        if len(xs) > 1:
            ax.fill_between(xs, lo, hi, color=c, alpha=0.12, linewidth=0)
        drawn = True
    if logx:
        ax.set_xscale("log")
    ax.set_yscale("log")
    return drawn


def title_of(study, fixed):
    bits = [f"{k} = {label_value(v)}" for k, v in fixed if v != ""]
    return f"{study}: " + ", ".join(bits) if bits else study


def plot_vs_N(rows, out, written):
    for (study, fixed), by_method in sorted(series(rows, "N", ["manifold", "sigma"]).items()):
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
        ok1 = draw_metric(axes[0], by_method, "interp_err_last", logx=True)
        ok2 = draw_metric(axes[1], by_method, "c2_defect_max", logx=True)
        if not (ok1 or ok2):
            plt.close(fig)
            continue
        axes[0].set_title("end point error d(gamma(t_N), R_N)  (the moved end point)")
        axes[1].set_title("C2 defect: max acceleration jump at a knot")
        for ax in axes:
            ax.set_xlabel("N (data points - 1)")
        axes[0].set_ylabel(f"median over seeds (zeros drawn at {ps.LOG_FLOOR:g})")
        axes[1].legend(loc="best")
        fig.suptitle(title_of(study, fixed))
        path = os.path.join(out, f"vs-N_{group_name(study, fixed)}.png")
        ps.savefig(fig, path)
        written.append(path)


def plot_msa_ratio(rows, out, written, xkey, fixed_keys, xlabel, logx):
    if not any(ps.num(r, "msa_ratio") is not None for r in rows):
        print(f"plot.py: no msa_ratio in the table (riemannian-cubic not in the sweep): no msa-ratio-vs-{xkey}",
              file=sys.stderr)
        return
    for (study, fixed), by_method in sorted(series(rows, xkey, fixed_keys).items()):
        fig, axes = plt.subplots(1, 2, figsize=(11, 4))
        if not draw_metric(axes[0], by_method, "msa_ratio", logx=logx, floor=False):
            plt.close(fig)
            continue
        # the close-up: the methods whose median ratio stays below 2
        near = {}
        for m, data in by_method.items():
            meds = [ps.median([v for v in (ps.num(r, "msa_ratio") for r in rs if r["status"] == "ok") if v])
                    for rs in data.values()]
            meds = [v for v in meds if v is not None]
            if meds and max(meds) < 2.0:
                near[m] = data
        draw_metric(axes[1], near, "msa_ratio", logx=logx, floor=False)
        axes[1].set_yscale("linear")
        for ax in axes:
            ax.axhline(1.0, color="k", linewidth=0.6)
            ax.set_xlabel(xlabel)
        axes[0].set_ylabel("msa / msa(riemannian-cubic)")
        axes[0].set_title(title_of(study, fixed) + ": every method")
        axes[1].set_title("close-up: the methods within 2x of the yardstick")
        axes[0].legend(loc="best")
        axes[1].legend(loc="best")
        path = os.path.join(out, f"msa-ratio-vs-{xkey}_{group_name(study, fixed)}.png")
        ps.savefig(fig, path)
        written.append(path)


def plot_traces(trace, out, written):
    """Per iterative method: the cost, and the gradient norm (or the step norm
    when the method records no gradient), against iteration, log scale. When
    the cost falls by less than a factor 10 (msa-ceres starts from sa-c1, a
    near-optimum), the left panel shows the gap (cost - final) / initial cost
    instead, so that the convergence is visible."""
    by_method = defaultdict(lambda: defaultdict(list))
    for r in trace:
        by_method[r["method"]][(r["study"], r["cell"])].append(r)
    if not by_method:
        print("plot.py: convergence.csv has no traces: no traces.png", file=sys.stderr)
        return
    methods = sorted(by_method, key=ps.method_sort_key)
    fig, axes = plt.subplots(len(methods), 2, figsize=(10, 2.6 * len(methods)), squeeze=False)
    for i, method in enumerate(methods):
        c = ps.color(method)
        runs = []
        for cell_rows in by_method[method].values():
            cell_rows.sort(key=lambda r: int(r["iteration"]))
            it = [int(r["iteration"]) for r in cell_rows]
            cost = [ps.num(r, "cost") for r in cell_rows]
            grad = [ps.num(r, "gradient_norm") for r in cell_rows]
            step = [ps.num(r, "step_norm") for r in cell_rows]
            runs.append((it, cost, grad, step))
        ratios = [cost[-1] / cost[0] for _, cost, _, _ in runs if cost and cost[0] and cost[-1] is not None]
        use_gap = bool(ratios) and ps.median(ratios) > 0.1
        has_grad = any(g and g > 0 for _, _, grad, _ in runs for g in grad)
        for it, cost, grad, step in runs:
            c0 = cost[0] if cost and cost[0] else None
            if not c0:
                continue
            if use_gap:
                final = min(v for v in cost if v is not None)
                pts = [(k, (v - final) / abs(c0)) for k, v in zip(it, cost) if v is not None and v > final]
            else:
                pts = [(k, v / c0) for k, v in zip(it, cost) if v is not None and v > 0]
            if pts:
                axes[i][0].plot(*zip(*pts), color=c, alpha=0.35, linewidth=0.8)
            second = grad if has_grad else step
            pts = [(k, g) for k, g in zip(it, second) if g is not None and g > 0]
            if pts:
                axes[i][1].plot(*zip(*pts), color=c, alpha=0.35, linewidth=0.8)
        n = len(runs)
        axes[i][0].set_title(f"{method}: " + ("(cost - final) / initial cost" if use_gap else "cost / initial cost")
                             + f" ({n} runs)")
        axes[i][1].set_title(f"{method}: " + ("gradient norm" if has_grad else "step norm (no gradient recorded)"))
        for ax in axes[i]:
            ax.set_yscale("log")
            ax.set_xlabel("iteration")
    fig.tight_layout()
    path = os.path.join(out, "traces.png")
    ps.savefig(fig, path)
    written.append(path)


def positive_medians(data, metric):
    """(xs, medians) over the x values of data ({x: [rows]}) whose rows with
    status ok have a positive value of metric (log axes)."""
    xs, ys = [], []
    for x in sorted(data):
        vals = [ps.num(r, metric) for r in data[x] if r["status"] == "ok"]
        vals = [v for v in vals if v is not None and v > 0]
        if vals:
            xs.append(x)
            ys.append(ps.median(vals))
    return xs, ys


def plot_orders(rows, orders, out, written):
    slope = {(o["study"], o["manifold"], o["method"]): ps.num(o, "order") for o in orders}
    interior = {(o["study"], o["manifold"], o["method"]): ps.num(o, "order_interior") for o in orders}
    for (study, fixed), by_method in sorted(series(rows, "h", ["manifold"]).items()):
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        manifold = dict(fixed).get("manifold", "")
        drawn = False
        for method in sorted(by_method, key=ps.method_sort_key):
            p = slope.get((study, manifold, method))
            xs, ys = positive_medians(by_method[method], "truth_err_max")
            if not xs:
                continue
            lab = f"{method} (slope {p:.2f})" if p is not None else method
            ax.plot(xs, ys, marker=ps.marker(method), color=ps.color(method), label=lab)
            drawn = True
            # Away from the ends (the middle half of the span), dashed.
            xi, yi = positive_medians(by_method[method], "truth_err_interior")
            if xi:
                pi = interior.get((study, manifold, method))
                ax.plot(xi, yi, marker=ps.marker(method), color=ps.color(method), linestyle="--", fillstyle="none",
                        label=f"{method}, interior" + (f" (slope {pi:.2f})" if pi is not None else ""))
        if not drawn:
            plt.close(fig)
            continue
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("h (time step of the samples)")
        ax.set_ylabel("truth_err_max (median over seeds)")
        ax.set_title("convergence order, " + title_of(study, fixed))
        ax.legend(loc="best")
        path = os.path.join(out, f"orders_{group_name(study, fixed)}.png")
        ps.savefig(fig, path)
        written.append(path)


def plot_construct(rows, out, written):
    for (study, fixed), by_method in sorted(series(rows, "N", ["manifold"], with_h=True).items()):
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        drawn = False
        for method in sorted(by_method, key=ps.method_sort_key):
            xs, ys = positive_medians(by_method[method], "construct_s")
            if len(xs) < 2:
                continue
            p = ps.fit_power(xs, ys)
            lab = f"{method} (exponent {p:.2f})" if p is not None else method
            ax.plot(xs, ys, marker=ps.marker(method), color=ps.color(method), label=lab)
            drawn = True
        if not drawn:
            plt.close(fig)
            continue
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("N")
        ax.set_ylabel("construct_s (median over seeds and sigma)")
        ax.set_title("construction time, " + title_of(study, fixed))
        ax.legend(loc="best")
        path = os.path.join(out, f"construct-vs-N_{group_name(study, fixed)}.png")
        ps.savefig(fig, path)
        written.append(path)


def plot_folder(folder, out=None):
    """Draws every figure of one results folder; returns the paths written."""
    table_path = os.path.join(folder, "table.csv")
    if not os.path.exists(table_path):
        raise SystemExit(f"plot.py: {table_path}: no such file (is {folder} a riembez results folder?)")
    rows = ps.read_csv(table_path)
    for col in ("study", "method", "status", "N"):
        if rows and col not in rows[0]:
            raise SystemExit(f"plot.py: {table_path}: no column '{col}'")
    trace = ps.read_csv(os.path.join(folder, "convergence.csv"))
    orders = ps.read_csv(os.path.join(folder, "orders.csv"))
    if not out:
        # The folder's own plots/ is this script's: figures a change of
        # grouping no longer draws must not linger beside the new ones.
        out = os.path.join(folder, "plots")
        for old in glob.glob(os.path.join(out, "*.png")):
            os.remove(old)
    ps.apply()
    written = []
    plot_vs_N(rows, out, written)
    plot_msa_ratio(rows, out, written, "sigma", ["manifold", "N"], "sigma (random-walk step)", logx=False)
    plot_msa_ratio(rows, out, written, "n", ["N", "sigma"], "n (SO(n))", logx=False)
    plot_traces(trace, out, written)
    plot_orders(rows, orders, out, written)
    plot_construct(rows, out, written)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folders", nargs="+", help="results folders (each with a table.csv)")
    parser.add_argument("--out", help="output folder (default: FOLDER/plots); only with one folder")
    args = parser.parse_args(argv)
    if args.out and len(args.folders) > 1:
        parser.error("--out needs exactly one results folder")
    for folder in args.folders:
        for p in plot_folder(folder, args.out):
            print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
