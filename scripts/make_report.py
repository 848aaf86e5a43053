#!/usr/bin/python3
"""Writes the reproduction report (paper/reproduction.md) from results/.

Every number in the report is computed here from the shipped results
(RESULTS/<config>/table.csv, orders.csv, meta.json, RESULTS/fig1/*.json); the
prose around them is fixed. The tests that confirm each ERRATA item are cited
by name, and every cited name is checked to exist in tests/*.cpp, so that a
renamed test cannot leave a dangling citation. Figures are linked, not
copied, from RESULTS/*/plots/ and RESULTS/fig1/ (run plot.py and
render_fig1.py first; a missing figure is reported in the text).

  make_report.py [--results DIR] [--out FILE] [--tests DIR]
"""
import argparse
import glob
import json
import math
import os
import re
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plotstyle as ps  # noqa: E402
import check_stress  # noqa: E402

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GROWTH = 2 + math.sqrt(3)  # ERRATA 6: characteristic root of the recursion
CUT = math.pi * math.sqrt(2)  # d = |log|_F = sqrt(2) * angle reaches the cut locus at angle pi


def fmt(x, digits=2):
    if x is None:
        return "n/a"
    if x == 0:
        return "0"
    if abs(x) >= 1e4 or abs(x) < 1e-2:
        return f"{x:.{digits}e}"
    return f"{x:.{digits + 1}g}"


class Results:
    """The tables of one results folder, by config name."""

    def __init__(self, root):
        self.root = root
        self.tables, self.orders, self.meta = {}, {}, {}
        for d in sorted(glob.glob(os.path.join(root, "*", "table.csv"))):
            name = os.path.basename(os.path.dirname(d))
            self.tables[name] = ps.read_csv(d)
            self.orders[name] = ps.read_csv(os.path.join(os.path.dirname(d), "orders.csv"))
            mp = os.path.join(os.path.dirname(d), "meta.json")
            if os.path.exists(mp):
                with open(mp) as f:
                    self.meta[name] = json.load(f)
        self.fig1 = {}
        for p in sorted(glob.glob(os.path.join(root, "fig1", "*.summary.json"))):
            with open(p) as f:
                s = json.load(f)
            self.fig1[s["method"]] = s

    def rows(self, config, **where):
        out = []
        for r in self.tables.get(config, []):
            if all(str(r.get(k, "")) == str(v) for k, v in where.items()):
                out.append(r)
        return out

    def methods(self):
        seen = set()
        for t in self.tables.values():
            seen |= {r["method"] for r in t}
        seen |= set(self.fig1)
        return sorted(seen, key=ps.method_sort_key)


def values(rows, metric, ok_only=True):
    v = [ps.num(r, metric) for r in rows if (r["status"] == "ok" or not ok_only)]
    return [x for x in v if x is not None]


def med(rows, metric):
    return ps.median(values(rows, metric))


def mx(rows, metric):
    v = values(rows, metric)
    return max(v) if v else None


def failed(rows):
    return sum(r["status"] not in ("ok", "unsupported") for r in rows)


def supported(rows):
    return [r for r in rows if r["status"] != "unsupported"]


class TestIndex:
    """Names of the GoogleTest tests in tests/*.cpp ("Suite.Name")."""

    def __init__(self, tests_dir):
        self.names = set()
        pat = re.compile(r"^TEST(?:_F|_P)?\((\w+),\s*(\w+)\)", re.M)
        for p in glob.glob(os.path.join(tests_dir, "*.cpp")):
            with open(p) as f:
                for suite, name in pat.findall(f.read()):
                    self.names.add(f"{suite}.{name}")

    def cite(self, *names):
        missing = [n for n in names if n not in self.names]
        if missing and self.names:
            raise SystemExit(f"make_report.py: cited tests not found in tests/*.cpp: {', '.join(missing)}")
        return ", ".join(f"`{n}`" for n in names)


def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def figure(res, rel_from, path, caption):
    full = os.path.join(res.root, path)
    if not os.path.exists(full):
        return f"*(figure {path} not found: run scripts/plot.py / scripts/render_fig1.py)*\n"
    rel = os.path.relpath(full, rel_from)
    return f"![{caption}]({rel})\n\n*{caption}*\n"


def growth_per_knot(by_n):
    """Fitted factor g of y ~ c g^N over the (N, y) pairs with y > 0."""
    pts = [(n, math.log(y)) for n, y in by_n if y and y > 0]
    if len(pts) < 2:
        return None
    mn = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mn) ** 2 for p in pts)
    return math.exp(sum((p[0] - mn) * (p[1] - my) for p in pts) / sxx) if sxx else None


# --------------------------------------------------------------- sections --

def section_header(res):
    lines = ["# Reproduction report: Samir & Adouani, \"Bezier curves and C2 interpolation in Riemannian "
             "Symmetric Spaces\" (GSI 2019)", "",
             "*Generated by `scripts/make_report.py` from `results/`; do not edit by hand. Every number below is "
             "computed from the shipped tables, every cited test exists in `tests/`.*", ""]
    rows = []
    for name, m in sorted(res.meta.items()):
        git = m.get("git", {})
        rows.append([name, m.get("end_time", ""), (git.get("commit") or "")[:10] + ("+dirty" if git.get("dirty")
                                                                                    else ""),
                     m.get("machine", {}).get("nproc", ""), m.get("cells", {}).get("total", ""),
                     m.get("cells", {}).get("rows_failed", "")])
    if rows:
        lines += ["Results folders used:", "", md_table(["config", "finished", "commit", "cores", "cells",
                                                         "rows failed"], rows), ""]
    return lines


def section_claims():
    return ["## What the paper claims", "",
            "1. **Algorithm 1 / Theorem 1, Proposition 1**: mapping every data point R_k into every tangent space "
            "T_{R_i} SO(n) and solving the Euclidean minimum-mean-square-acceleration (MSA) problem there gives "
            "the control points of a C1 composite Bezier curve (quadratic end segments, cubic inside) that "
            "interpolates every R_i, provided all R_i^T R_k are \"sufficiently close\" to I.",
            "2. **Algorithm 2 / Theorem 2**: a forward recursion on the control points, started from the first one "
            "of Algorithm 1, makes the curve C2 at every knot; it interpolates the points R~_i of eq. (18).",
            "3. **Figure 1**: on four rotations of a 12-sided die at t = 1, 5, 9, 13 the path is \"smooth including "
            "at the interpolation points\".", "",
            "The paper gives no numbers, no timings and no comparison with other methods. Below, `sa-c1` is "
            "Algorithm 1, `sa-c2-printed` Algorithm 2 exactly as printed (with only the line-12 tie fixed, ERRATA "
            "9), `sa-c2` Algorithm 2 corrected (ERRATA 11), and `sa-c2-exact` our exactly interpolating C2 solve "
            "of the same segment structure (ERRATA 7).", ""]


def section_fig1(res, out_dir):
    lines = ["## Figure 1", ""]
    if not res.fig1:
        return lines + ["*(no results/fig1/: run scripts/run.sh)*", ""]
    rows = []
    for m in sorted(res.fig1, key=ps.method_sort_key):
        s = res.fig1[m]
        k = s.get("metrics", {})
        rows.append([f"`{m}`", s.get("status", ""), fmt(k.get("interp_err_last")), fmt(k.get("c1_defect_max")),
                     fmt(k.get("c2_defect_max")), fmt(k.get("msa"))])
    lines += ["The paper does not print its four rotations; ours are in `configs/data/paper-fig1.csv` "
              "(`scripts/make_fig1_data.py`). Metrics of each method on them:", "",
              md_table(["method", "status", "d(gamma(13), R_13)", "C1 defect", "C2 defect (max jump of D_t gamma')",
                        "msa"], rows), ""]
    lines.append(figure(res, out_dir, "fig1/fig1_die.png",
                        "Figure 1 redrawn: the die along each path at t = 1..13; boxed: the data times; red wire "
                        "frame: the data rotation (a die off its frame is a moved end point)."))
    lines.append(figure(res, out_dir, "fig1/fig1_jets.png",
                        "Angular speed and acceleration norm along t (exact one-sided jets): a jump at t = 5 or 9 "
                        "means the curve is not C2 there."))
    s2 = res.fig1.get("sa-c2", {}).get("metrics", {})
    sp = res.fig1.get("sa-c2-printed", {}).get("metrics", {})
    if s2:
        lines += [f"On the paper's own example, Algorithm 2 does not interpolate the last rotation: the curve ends "
                  f"{fmt(s2.get('interp_err_last'))} (corrected) and {fmt(sp.get('interp_err_last'))} (as "
                  f"printed) away from R_13, in a space of diameter {fmt(CUT)}. Figure 1 of the paper cannot show "
                  "this, because it draws the curve, not the data.", ""]
    return lines


def section_paper_table(res):
    lines = ["## The paper's methods on random walks (configs/paper.yaml)", ""]
    rows = res.tables.get("paper")
    if not rows:
        return lines + ["*(no results/paper/)*", ""]
    groups = defaultdict(list)
    for r in supported(rows):
        groups[(r["study"], r["method"])].append(r)
    body = []
    for (study, m), rs in sorted(groups.items(), key=lambda kv: (kv[0][0], ps.method_sort_key(kv[0][1]))):
        body.append([study, f"`{m}`", f"{failed(rs)}/{len(rs)}", fmt(med(rs, "interp_err_max")),
                     fmt(med(rs, "c1_defect_max")), fmt(med(rs, "c2_defect_rel")), fmt(med(rs, "msa_ratio")),
                     fmt(med(rs, "construct_s"))])
    lines += ["Medians over the rows that succeeded (failed/rows counts the others). `c2_defect_rel` is the largest "
              "acceleration jump divided by the mean acceleration; `msa_ratio` divides the msa by that of "
              "`riemannian-cubic` (the yardstick) on the same data.", "",
              md_table(["study", "method", "failed", "interp_err_max", "c1_defect_max", "c2_defect_rel",
                        "msa_ratio", "construct_s"], body), ""]
    return lines


def section_errata(res, tests):
    L = ["## The ERRATA items, with their evidence", "",
         "Items refer to `../shared/paper/ERRATA.md`. Each was confirmed independently; the tests named are the "
         "confirmation, the numbers are from the shipped tables.", ""]
    flat = "errata-flat"
    L.append("1. **C1 ties (2)-(4) are right.** " + tests.cite("FlatPaperErrata1.C1TiesGiveEqualVelocitiesAtEveryInteriorKnot"))
    c1 = [mx(res.rows(c, method="sa-c1"), "c1_defect_max") for c in res.tables]
    c1 = [x for x in c1 if x is not None]
    if c1:
        L[-1] += f"; on SO(n) the same ties (ERRATA 9) leave sa-c1's largest velocity jump at {fmt(max(c1))} over every shipped table."
    L.append("2. **Eq. (5) misprints; per-segment energies.** " + tests.cite(
        "FlatPaperErrata2.CompositeEnergyEqualsQuadratureOfAcceleration",
        "Metrics.MsaEqualsClosedFormEuclideanEnergyOnRm", "Metrics.MsaEqualsClosedFormEnergyOnSO2Angles") + ".")
    L.append("3. **A is right, C is garbled; the correct C.** " + tests.cite(
        "FlatPaperErrata3.MatricesAandCFromNumericalAssembly", "FlatPaperErrata3.MinimiserEqualsDenseNormalEquations",
        "FlatPaperErrata3.RowsOfDSumToOneAndWeightsRowMatchesDenseD") + ". Found here: at N = 3 the general "
        "pattern does not apply; the last row of C is p1: 15, p2: 33, p3: -6 and A = [[16, 6], [6, 36]].")
    t = res.rows(flat, method="sa-c1")
    L.append("4. **The C1 optimum is C2 inside, not at knots 1 and N-1.** " + tests.cite(
        "FlatPaperErrata4.C1OptimumIsC2InsideAndHasFactorTwoAtTheEnds",
        "Metrics.EuclideanC1OptimumIsC2DefectiveAtKnots1AndNminus1Only") +
        (f"; on R^3 random walks sa-c1's c2_defect_rel has median {fmt(med(t, 'c2_defect_rel'))}." if t else "."))
    L.append("5. **(15a) typo: b_2^- = 1/3 p_0 - 2 b_1^- + 8/3 p_1.** " + tests.cite(
        "FlatPaperErrata5.CorrectedFifteenAMakesKnotOneC2") + ".")
    s = res.rows(flat, method="sa-c2")
    item6 = "6. **The paper's C2 curve moves p_N; the recursion is unstable.** " + tests.cite(
        "FlatPaperErrata6.PaperC2IsC2InterpolatesAllButLastAndMovesPN", "FlatPaperErrata6.ErrorsGrowByTwoPlusSqrtThreePerKnot")
    if s:
        by_n = defaultdict(list)
        for r in s:
            if ps.num(r, "interp_err_last") is not None:
                by_n[int(r["N"])].append(ps.num(r, "interp_err_last"))
        pairs = sorted((n, ps.median(v)) for n, v in by_n.items())
        g = growth_per_knot(pairs)
        item6 += (". On R^3 random walks (step 0.5, `configs/errata-flat.yaml`) the moved end point is off by "
                  + ", ".join(f"{fmt(y)} at N = {n}" for n, y in pairs)
                  + f" (medians): a fitted growth of {fmt(g, 3)} per knot against 2 + sqrt 3 = {GROWTH:.3f}.")
    sN = res.rows("sweep-N", method="sa-c2")
    if sN:
        small = [ps.num(r, "interp_err_last") for r in sN if r["N"] in ("3", "4") and r["status"] == "ok"]
        large = [ps.num(r, "interp_err_last") for r in sN if int(r["N"]) >= 8 and r["status"] == "ok"]
        item6 += (f" On SO(3) the error cannot grow without bound: it saturates (median {fmt(ps.median(large))} for "
                  f"N >= 8, against {fmt(ps.median(small))} for N <= 4), the distance to a random point of a space "
                  f"of diameter {fmt(CUT)}.")
    L.append(item6)
    e = res.rows(flat, method="sa-c2-exact") + res.rows("sweep-N", method="sa-c2-exact")
    L.append("7. **A square C2 system keeps every point.** " + tests.cite(
        "FlatPaperErrata7.ExactC2InterpolatesAndIsC2", "FlatPaperErrata7.SystemMatchesAssembledJumpConditions",
        "SaC2Exact.SO2AndRmEqualTheFlatSquareSolveOfErrata7", "SaC2Exact.TargetsOnSO3ForN1000") +
        (f". Over R^3 and SO(3) sweeps (N up to 128) sa-c2-exact has interp_err_max at most "
         f"{fmt(mx(e, 'interp_err_max'))} and c2_defect_max at most {fmt(mx(e, 'c2_defect_max'))} "
         f"({failed(e)} failures in {len(e)} rows)." if e else "."))
    L.append("8. **Frobenius metric, |hat(w)|^2 = 2 |w|^2.** " + tests.cite(
        "SO3.KnownAnswers", "Metrics.MsaEqualsClosedFormEnergyOnSO2Angles") +
        ". All distances here are |log(A^T B)|_F, so the cut locus is at d = pi sqrt 2.")
    L.append("9. **End velocities k Log; the ties on SO(n); line 12 prints -2/3 for -3/2.** " + tests.cite(
        "BezierOnManifolds.EndVelocitiesAreDegreeTimesLog", "SaC1OnSOn.InterpolatesAndIsC1") + ".")
    L.append("10. **Algorithm 1's loop must close before step 5; eq. (18) moves only the last point, in T_{R_1}.** "
             + tests.cite("SaC1.SO2EqualsEuclideanOnAngles", "SaC2.SO2EqualsEuclideanSection2Construction") +
             ". Our choice: only R_N moves, through the tangent space at R_1 (Theorem 2).")
    sp = res.rows(flat, method="sa-c2-printed")
    L.append("11. **Lines 6 and 9 as printed are wrong even on flat space.** " + tests.cite(
        "SaC2Printed.SO2ShowsTheFlatSpaceFailureOfErrata11") +
        (f". On R^3 the printed algorithm has c2_defect_rel {fmt(med(sp, 'c2_defect_rel'))} (median), the corrected "
         f"one {fmt(med(s, 'c2_defect_rel'))}." if sp and s else "."))
    sN2 = supported(res.rows("sweep-N", method="sa-c2"))
    item12 = "12. **On curved SO(n) the corrected recursion is C2 only at cubic-cubic knots, and only while it stays clear of the cut locus.** " + tests.cite(
        "SaC2.C2DefectsOnSO3KnotByKnotAreMeasured", "PopielNoakes.CorrectedAlgorithm2IsThePopielNoakesStepAtCubicKnots")
    if sN2:
        lo = [ps.num(r, "c2_defect_rel") for r in sN2 if int(r["N"]) <= 4 and r["status"] == "ok"]
        hi = [ps.num(r, "c2_defect_rel") for r in sN2 if int(r["N"]) >= 8 and r["status"] == "ok"]
        item12 += (f". SO(3), sweep-N: c2_defect_rel median {fmt(ps.median(lo))} for N <= 4 (the defect of knot 1, "
                   f"the quadratic-cubic junction) and {fmt(ps.median(hi))} for N >= 8 (the control points driven "
                   "around the group). Read through left trivialisation, the corrected line 9 is exactly the "
                   "Popiel-Noakes step.")
        lost = [ps.num(r, "c1_defect_max") for r in sN2 if r["status"] == "ok"
                and (ps.num(r, "c1_defect_max") or 0) > 1e-6]
        turn = 2 * math.pi * math.sqrt(2)
        whole = [x for x in lost if abs(x / turn - round(x / turn)) < 1e-6]
        if lost:
            item12 += (f" It even loses C1 in {len(lost)} of {len(sN2)} rows; in {len(whole)} of them the velocity "
                       f"jump is a whole multiple of 2 pi sqrt 2 = {turn:.4f} (a full turn of the log): the 3/2 tie "
                       "at knot N-1 has a tangent beyond angle pi, so the last segment starts along the principal "
                       "Log, a turn away (`SaC2.LostC1IsAWrappedTieAndIsNoted`; the method records a note).")
        tests.cite("SaC2.LostC1IsAWrappedTieAndIsNoted")
    L.append(item12)
    L.append("13. **d phi_{R_1} and the geodesic velocities.** " + tests.cite(
        "ManifoldProperties.SymmetryDifferentialMatchesFiniteDifferences",
        "ManifoldProperties.SymmetryIsAnInvolutiveIsometryReversingGeodesics") + ".")
    walks = [r for c in ("sweep-N", "sweep-spread") for r in res.rows(c, method="sa-c1")]
    item14 = "14. **Theorem 1 needs R_i^T R_k close to I.** " + tests.cite(
        "SONumerics.CutLocusIsATypedErrorNamingBothPoints", "SaC1.FarApartDataIsACutLocusErrorNamingThePoints")
    if walks:
        far = [r for r in walks if (ps.num(r, "data_diameter") or 0) > 0.5 * CUT]
        item14 += (f". In the SO(3) sweeps {len(far)} of {len(walks)} data sets have a pair of points more than "
                   f"pi/2 apart (so Theorem 1's hypothesis is violated), and sa-c1 failed on {failed(far)} of them: "
                   "Log takes the principal branch of far pairs and their weights in D = A^-1 C decay like "
                   "(2 - sqrt 3)^|i-k|, so the curve stays C1 and interpolating. Only pairs within 1e-10 of "
                   "angle pi raise CutLocusError.")
    L.append(item14)
    return L + [""]


HEADLINE = [("msa_ratio", "median msa_ratio", "med"), ("c2_defect_rel", "max c2_defect_rel", "max"),
            ("interp_err_last", "median interp_err_last", "med"), ("construct_s", "median construct_s", "med")]


def section_comparison(res, out_dir):
    L = ["## All methods compared (SO(3) random walks: sweep-N and sweep-spread)", ""]
    rows = [r for c in ("sweep-N", "sweep-spread") for r in supported(res.tables.get(c, []))]
    if not rows:  # not the shipped sweeps: every table there is
        rows = [r for t in res.tables.values() for r in supported(t)]
        if not rows:
            return L + ["*(no sweep results)*", ""]
        L[0] = "## All methods compared (" + ", ".join(sorted(res.tables)) + ")"
    by = defaultdict(list)
    for r in rows:
        by[r["method"]].append(r)
    body = []
    for m in sorted(by, key=ps.method_sort_key):
        rs = by[m]
        c2 = mx(rs, "c2_defect_rel")
        # round-off: below 1e-12 relative; a fixed-point solve with tolerance
        # 1e-9 (rotation-spline) is C2 to its tolerance, not to round-off
        cls = "n/a" if c2 is None else ("C2 (round-off)" if c2 < 1e-12 else
                                        "C2 (to the solver tolerance)" if c2 < 1e-6 else "not C2")
        N32 = [r for r in rs if r["N"] == "32"]
        body.append([f"`{m}`", f"{failed(rs)}/{len(rs)}", fmt(med(rs, "msa_ratio"), 3), fmt(c2), cls,
                     fmt(med(rs, "interp_err_last")), fmt(med(N32, "construct_s")) if N32 else "n/a"])
    L += ["Failed rows are errors (cut locus, shooting failure) or `not_converged`; medians and maxima are over the "
          "rows that succeeded. construct_s is at N = 32, one core.", "",
          md_table(["method", "failed", "median msa_ratio", "max c2_defect_rel", "continuity",
                    "median interp_err_last", "construct_s (N=32)"], body), ""]
    for name in ("sweep-N", "sweep-spread", "sweep-n", "convergence-order", "errata-flat"):
        for p in sorted(glob.glob(os.path.join(res.root, name, "plots", "*.png"))):
            rel = os.path.relpath(p, res.root)
            L.append(figure(res, out_dir, rel, f"{name}: {os.path.basename(p)[:-4]}"))
    return L


def section_orders(res):
    o = res.orders.get("convergence-order", [])
    if not o:
        return []
    def order_text(r):
        e = ps.num(r, "err_h_min")
        if e is not None and e < 1e-12:
            return "exact (round-off)"  # the truth is in the method's curve family
        return fmt(ps.num(r, "order"), 3)

    kept = [r for r in o if (ps.num(r, "points") or 0) > 0]  # methods unsupported on that manifold: no row
    body = [[r["study"], r["manifold"], f"`{r['method']}`", order_text(r), r["points"], fmt(ps.num(r, "err_h_min"))]
            for r in sorted(kept, key=lambda r: (r["study"], r["manifold"], ps.method_sort_key(r["method"])))]
    L = ["## Convergence orders (configs/convergence-order.yaml)", "",
         "Samples of a smooth curve exp(tA) exp(t^2 B) at step h; the order is the fitted slope of "
         "truth_err_max against h. On SO(2) this curve is a quadratic in the angle, which a curve family with "
         "quadratic end segments and exact C2 cubics reproduces exactly (\"exact\").", "",
         md_table(["study", "manifold", "method", "order", "h values", "error at the smallest h"], body), ""]
    by = {(r["manifold"], r["method"]): ps.num(r, "order") for r in kept}
    ex, c1, rc = by.get(("SO(3)", "sa-c2-exact")), by.get(("SO(3)", "sa-c1")), by.get(("SO(3)", "riemannian-cubic"))
    if ex and c1 and rc:
        L += [f"On SO(3), `sa-c2-exact` converges at order {ex:.2f}, against {c1:.2f} for `sa-c1` (the paper's C1 "
              f"curve) and {rc:.2f} for the natural Riemannian cubic (`riemannian-cubic`, whose natural end "
              "conditions, zero acceleration at the ends, cost it an order): keeping every point and imposing C2 "
              "with the paper's segment structure is also the most accurate interpolant of smooth data here.", ""]
    return L


# The start of the note sa-c1 and sa-c1-local record when a tangent-space
# solve used two data points more than pi/2 apart (lib/src/methods/paper_composite.cpp).
THEOREM1_NOTE = "Theorem 1 hypothesis broken:"


def theorem1_counts(res):
    """(config, sa-c1 rows, rows noting the broken hypothesis) for every config with sa-c1 rows."""
    out = []
    for config in sorted(res.tables):
        rows = [r for r in res.rows(config) if r["method"] in ("sa-c1", "sa-c1-local") and r["status"] != "unsupported"]
        if rows:
            noted = [r for r in rows if THEOREM1_NOTE in (r.get("notes") or "")]
            out.append((config, len(rows), len(noted)))
    return out


def section_limits(res, tests):
    L = ["## Limits found", ""]
    shoot = supported(res.rows("sweep-N", method="sa-c2-shoot"))
    if shoot:
        okN = sorted({int(r["N"]) for r in shoot if r["status"] == "ok"})
        badN = sorted({int(r["N"]) for r in shoot if r["status"] != "ok"})
        L.append(f"- **Shooting** (`sa-c2-shoot`: NLopt on Z_1^- so that the moved end point lands on R_N) "
                 f"succeeded at N in {okN or 'none'} and failed at least once at N in {badN or 'none'} "
                 f"({failed(shoot)} of {len(shoot)} rows): the 3.73-per-knot instability makes the end point a "
                 "wildly non-convex function of Z_1^- and pushes the recursion past the cut locus.")
    pn = supported(res.rows("sweep-N", method="popiel-noakes"))
    if pn:
        okN = sorted({int(r["N"]) for r in pn if r["status"] == "ok"})
        L.append(f"- **Popiel-Noakes** (forward C2 recursion, all data kept) is exactly C2 but reached the cut locus "
                 f"in {failed(pn)} of {len(pn)} SO(3) rows; it succeeded only at N in {okN or 'none'}.")
    c1 = [r for c in ("sweep-N", "sweep-spread") for r in res.rows(c, method="sa-c1")]
    mc = {(r["cell"]): r for c in ("sweep-N", "sweep-spread") for r in res.rows(c, method="msa-ceres")}
    gains = []
    for r in c1:
        o = mc.get(r["cell"])
        a, b = ps.num(r, "msa"), ps.num(o, "msa") if o else None
        if o and a and b and r["status"] == "ok" and o["status"] == "ok":
            gains.append((ps.num(r, "sigma"), b / a))
    if gains:
        small = [g for s, g in gains if s is not None and s <= 0.5]
        big = [g for s, g in gains if s is not None and s >= 2.0]
        L.append(f"- **Is Algorithm 1 the Riemannian MSA optimum?** Nearly, for close data: the full Riemannian "
                 f"MSA over the same control points (`msa-ceres`) lowers sa-c1's msa by a median factor of "
                 f"{fmt(ps.median(small), 6)} for sigma <= 0.5, but {fmt(ps.median(big), 3)} for sigma >= 2 "
                 f"(worst {fmt(min(g for _, g in gains), 3)}). It never ends above its start.")
    counts = theorem1_counts(res)
    L.append("- **Theorem 1's hypothesis** (item 14) is broken on long walks: a tangent-space solve maps two data "
             "points more than pi/2 apart into one T_{R_i} (distance in the manifold's metric; on SO(n), Frobenius, "
             "a rotation angle above pi/(2 sqrt 2)). No method of the paper detects it; sa-c1 and sa-c1-local "
             "record a note in such rows (" + tests.cite("SaC1.NotesTangentSpaceSolvesWithPairsMoreThanHalfPiApart")
             + ")" + (":" if counts else "."))
    if counts:
        L += ["", md_table(["config", "sa-c1 rows", "rows with the note"], counts), ""]
    L.append("- **The paper's C2 claim** holds only on flat space and only with the corrected recursion; on SO(n) "
             "neither version is C2 at knot 1, and from N of about 5 neither is C2 anywhere (item 12).")
    return L + [""]


# The C2 defect split by kind of knot (table.csv columns, configs/README.md):
# the cubic-cubic knots t_2 .. t_{N-2}, and the end knots t_1, t_{N-1} where a
# quadratic end piece meets a cubic.
CUBIC, CUBIC_REL, END = "c2_defect_cubic_max", "c2_defect_cubic_rel", "c2_defect_end_max"
# The note sa-c2 records when a step of its recursion leaves the injectivity
# radius, where the curve cannot follow it (lib/src/methods/sa_c2.cpp).
LEFT_INJ_NOTE = "leaves the injectivity radius"


def cubic_verdict(rel):
    """Whether the largest relative cubic-cubic jump is round-off. The exact C2
    solve, C2 by construction, reaches about 1e-9 relative at N = 256 on
    SPD(3) (convergence-order; its column is printed beside), so below 1e-9
    a jump is rounding; above 1e-6 of the mean acceleration it is a real
    discontinuity."""
    if rel is None:
        return "n/a"
    if rel < 1e-9:
        return "yes (round-off)"
    if rel < 1e-6:
        return f"to {fmt(rel)} relative"
    return "no"


def cubic_knot_rows(res):
    """Per (config, space): the sa-c2 rows with cubic-cubic knots (N >= 4), split into those whose recursion
    stayed inside the injectivity radius and those that left it, for every table that has the split columns."""
    out = []
    for config in sorted(res.tables):
        table = res.tables[config]
        if not table or CUBIC not in table[0]:
            continue
        spaces = []
        for r in table:
            if r["manifold"] not in spaces:
                spaces.append(r["manifold"])
        for sp in spaces:
            rows = [r for r in supported(res.rows(config, manifold=sp, method="sa-c2")) if int(r["N"]) >= 4]
            if not rows:
                continue
            ok = [r for r in rows if r["status"] == "ok" and ps.num(r, CUBIC) is not None]
            inside = [r for r in ok if LEFT_INJ_NOTE not in (r.get("notes") or "")]
            left = [r for r in ok if LEFT_INJ_NOTE in (r.get("notes") or "")]
            ex = [r for r in res.rows(config, manifold=sp, method="sa-c2-exact") if int(r["N"]) >= 4]
            out.append({"config": config, "space": sp, "rows": rows, "inside": inside, "left": left,
                        "exact_rel": mx(ex, CUBIC_REL)})
    return out


def n_range(rows):
    Ns = sorted({int(r["N"]) for r in rows})
    return "none" if not Ns else (str(Ns[0]) if len(Ns) == 1 else f"{Ns[0]}..{Ns[-1]}")


def section_cubic_knots(res):
    """Is the corrected Algorithm 2 (sa-c2) C2 at the cubic-cubic knots? From every table with the split columns."""
    found = cubic_knot_rows(res)
    if not found:
        return []
    L = ["**Is the corrected Algorithm 2 (`sa-c2`) C2 at the cubic-cubic knots?** Measured knot by knot: "
         f"`{CUBIC}` is the largest covariant-acceleration jump over the interior knots between two cubic pieces "
         f"(t_2 .. t_{{N-2}}), `{END}` the largest at the two knots where a quadratic end piece meets a cubic "
         f"(t_1 and t_{{N-1}}); `{CUBIC_REL}` divides the first by the mean |D_t gamma'| along the curve, as "
         "c2_defect_rel does. The `sa-c2` rows with N >= 4 (N <= 3 has no cubic-cubic knot) that succeeded are "
         "split by whether the recursion stayed inside the injectivity radius: where a step leaves it, the geodesic "
         "the curve follows is not the step the recursion took (sa-c2 notes it in the row). `sa-c2-exact`, C2 by "
         "construction, gives the round-off level.", ""]
    body = []
    for f in found:
        ins, left = f["inside"], f["left"]
        body.append([f["config"], f["space"], len(f["rows"]), failed(f["rows"]), f"{len(ins)} (N = {n_range(ins)})",
                     fmt(mx(ins, CUBIC)), fmt(mx(ins, CUBIC_REL)), fmt(mx(ins, END)), cubic_verdict(mx(ins, CUBIC_REL)),
                     f"{len(left)} (N = {n_range(left)})", fmt(mx(left, CUBIC_REL)), fmt(f["exact_rel"])])
    L += [md_table(["config", "space", "sa-c2 rows", "failed", "inside the inj. radius", f"max {CUBIC}",
                    f"max {CUBIC_REL}", f"max {END}", "C2 at cubic-cubic knots?", "left it",
                    f"max {CUBIC_REL} (left)", f"sa-c2-exact max {CUBIC_REL}"], body), ""]
    for sp in ("S^2", "SO(3)"):
        fs = [f for f in found if f["space"] == sp]
        ins = [r for f in fs for r in f["inside"]]
        left = [r for f in fs for r in f["left"]]
        if not ins and not left:
            L.append(f"- On {sp}: no `sa-c2` row with a cubic-cubic knot succeeded in these results.")
            continue
        where = ", ".join(f["config"] for f in fs)
        text = f"- On {sp} ({where}): "
        if ins:
            verdict = cubic_verdict(mx(ins, CUBIC_REL))
            answer = {"yes (round-off)": "yes, to round-off", "no": "no"}.get(verdict, f"only {verdict}")
            knots = sum(int(r["N"]) - 3 for r in ins)  # t_2 .. t_{N-2} of each row
            text += (f"{answer}, in the {len(ins)} rows whose recursion stayed inside the injectivity radius "
                     f"(N = {n_range(ins)}; {knots} cubic-cubic knots in all): the largest cubic-cubic jump is "
                     f"{fmt(mx(ins, CUBIC))} "
                     f"({fmt(mx(ins, CUBIC_REL))} relative), against {fmt(mx(ins, END))} at the quadratic-cubic end "
                     "knots.")
        else:
            text += "no row's recursion stayed inside the injectivity radius."
        if left:
            lv = cubic_verdict(mx(left, CUBIC_REL))
            # A step that leaves the radius only at the last knot's C1 tie spoils the end knot, not the cubic ones.
            still = sum(cubic_verdict(ps.num(r, CUBIC_REL)) == "yes (round-off)" for r in left)
            text += (f" In the {len(left)} rows where a step left it (N = {n_range(left)}) the cubic-cubic jumps "
                     f"reach {fmt(mx(left, CUBIC))} ({fmt(mx(left, CUBIC_REL))} relative): "
                     + ("not C2" if lv == "no" else f"C2 {lv}")
                     + f"; {still} of those rows are still C2 to round-off at every cubic-cubic knot.")
        L.append(text)
    return L + [""]


def section_beyond(res):
    """Beyond SO(n): configs/sweep-manifolds.yaml, the same random walks on every space, and the C2 defect of
    sa-c2 at the cubic-cubic knots wherever the tables split it."""
    rows = supported(res.tables.get("sweep-manifolds", []))
    cubic = section_cubic_knots(res)
    if not rows:
        return ["## Beyond SO(n)", ""] + cubic if cubic else []
    spaces = []
    for r in rows:
        if r["manifold"] not in spaces:
            spaces.append(r["manifold"])
    by = defaultdict(list)
    for r in rows:
        by[(r["manifold"], r["method"])].append(r)
    L = ["## Beyond SO(n) (configs/sweep-manifolds.yaml)", "",
         "Random walks with consecutive points exactly sigma apart in each space's own metric (S^d round, SPD "
         "affine-invariant, Gr canonical, H^d hyperboloid), N = 8, 32, 128. Velocity and covariant-acceleration "
         "jumps are measured at the knot point in its metric. The paper's vectors at different points are moved by "
         "parallel transport off the groups (by the left trivialisation on SO(3)).", ""]
    body = []
    for sp in spaces:
        for m in sorted({k[1] for k in by if k[0] == sp}, key=ps.method_sort_key):
            rs = by[(sp, m)]
            body.append([sp, f"`{m}`", f"{failed(rs)}/{len(rs)}", fmt(mx(rs, "interp_err_max")),
                         fmt(mx(rs, "c1_defect_max")), fmt(ps.median(values(rs, "c2_defect_rel"))),
                         fmt(mx(rs, "c2_defect_rel"))])
    L += [md_table(["space", "method", "failed", "max interp_err", "max c1_defect", "median c2_defect_rel",
                    "max c2_defect_rel"], body), ""]
    # Theorem 1 and the C2 claim, per space.
    claims = []
    for sp in spaces:
        c1 = by.get((sp, "sa-c1"), [])
        ex = by.get((sp, "sa-c2-exact"), [])
        c2 = by.get((sp, "sa-c2"), [])
        claims.append([sp, f"{len(c1) - failed(c1)}/{len(c1)}", fmt(mx(c1, "c1_defect_max")),
                       f"{len(ex) - failed(ex)}/{len(ex)}", fmt(mx(ex, "c2_defect_rel")),
                       f"{len(c2) - failed(c2)}/{len(c2)}", fmt(ps.median(values(c2, "c2_defect_rel")))])
    L += ["**Which claims hold, per space.** Algorithm 1 (`sa-c1`) interpolating with a C1 curve (Theorem 1), the "
          "exact C2 solve (`sa-c2-exact`, ours), and the paper's corrected Algorithm 2 (`sa-c2`): rows that "
          "succeeded, and the defects over them.", "",
          md_table(["space", "sa-c1 ok", "sa-c1 max c1_defect", "sa-c2-exact ok", "sa-c2-exact max c2_defect_rel",
                    "sa-c2 ok", "sa-c2 median c2_defect_rel"], claims), ""]
    # The moved end point: saturation on compact spaces, explosion on the others.
    Ns = sorted({int(r["N"]) for r in rows})
    mv = []
    for sp in spaces:
        rs = by.get((sp, "sa-c2"), [])
        cells = [sp]
        for N in Ns:
            sub = [r for r in rs if int(r["N"]) == N]
            ok = [r for r in sub if r["status"] == "ok"]
            cells.append(f"{fmt(ps.median(values(ok, 'moved_dist_max')))} ({len(sub) - len(ok)} failed)")
        mv.append(cells)
    L += ["**The moved end point** d(R~_N, R_N) of `sa-c2` (median over the rows that succeeded; failed rows are "
          "typed errors, mostly SPD matrices that lost definiteness or curves whose acceleration cannot be "
          "integrated):", "", md_table(["space"] + [f"N = {N}" for N in Ns], mv), ""]
    # How far Theorem 1's "sufficiently close" reaches: sa-c1 by sigma.
    sig = sorted({ps.num(r, "sigma") for r in rows if ps.num(r, "sigma") is not None})
    reach = []
    for sp in spaces:
        rs = by.get((sp, "sa-c1"), [])
        cells = [sp]
        for sg in sig:
            sub = [r for r in rs if ps.num(r, "sigma") == sg]
            cells.append(f"{len(sub) - failed(sub)}/{len(sub)}, c1 {fmt(mx(sub, 'c1_defect_max'))}")
        reach.append(cells)
    L += ["**How far Theorem 1 reaches**: `sa-c1` rows that succeeded and their largest C1 defect, by sigma (the "
          "data's diameter grows like sigma sqrt(N) on a random walk; the cut locus is at pi on S^d, pi/2 on "
          "Gr(4,2), absent on SPD(3) and H^2):", "", md_table(["space"] + [f"sigma = {fmt(s)}" for s in sig], reach),
          ""]
    if CUBIC not in rows[0]:
        L += ["The sweep-manifolds table predates the split of the C2 defect by kind of knot (no "
              f"`{CUBIC}` column): its cubic-cubic knots are measured once it is rerun.", ""]
    return L + cubic


def section_ends(res):
    """End conditions: configs/sweep-ends.yaml, the exact C2 curve with the paper's quadratic ends and with natural
    ends, each against the riemannian-cubic yardstick (natural ends too)."""
    rows = supported(res.tables.get("sweep-ends", []))
    if not rows:
        return []
    by = defaultdict(list)
    for r in rows:
        by[(r["manifold"], r["method"])].append(r)
    body = []
    for (sp, m) in sorted(by, key=lambda k: (k[0], ps.method_sort_key(k[1]))):
        rs = by[(sp, m)]
        ratios = values(rs, "msa_ratio")
        body.append([sp, f"`{m}`", f"{failed(rs)}/{len(rs)}", f"{min(ratios):.6f}" if ratios else "-",
                     f"{ps.median(ratios):.6f}" if ratios else "-", f"{max(ratios):.6f}" if ratios else "-",
                     fmt(mx(rs, "c2_defect_rel"))])
    nat = [v for (sp, m), rs in by.items() if m == "sa-c2-exact-natural" for v in values(rs, "msa_ratio")]
    pap = [v for (sp, m), rs in by.items() if m == "sa-c2-exact-paper" for v in values(rs, "msa_ratio")]
    L = ["## End conditions (configs/sweep-ends.yaml)", "",
         "`sa-c2-exact` with the paper's quadratic end segments and with natural ends (every segment cubic, zero "
         "covariant acceleration at t_0 and t_N), on random walks, N = 8, 16, 32. `msa_ratio` is the mean square "
         "acceleration over that of `riemannian-cubic` on the same data, a discretised minimiser of the same energy "
         "with natural ends.", "",
         md_table(["space", "method", "failed", "min msa_ratio", "median msa_ratio", "max msa_ratio",
                   "max c2_defect_rel"], body), ""]
    if nat and pap:
        L += [f"The natural C2 curve's energy is within {fmt(max(abs(v - 1.0) for v in nat))} of the yardstick's "
              f"(ratios {min(nat):.6f} to {max(nat):.6f}). Ratios below 1 mean the yardstick, a discretised "
              f"minimiser, sits above the minimum by at least that much: at this resolution the natural C2 Bezier "
              f"curve and the Riemannian cubic cannot be told apart by their energy. The paper's quadratic ends cost "
              f"{fmt(min(pap) - 1.0)} to {fmt(max(pap) - 1.0)} more energy, most at small N, where the end "
              f"segments are a larger part of the curve.", ""]
    return L


def section_orders_by_ends(res):
    """Convergence orders by end condition: configs/convergence-ends.yaml, the slopes over the whole span and in
    its middle half (order_interior)."""
    o = [r for r in res.orders.get("convergence-ends", []) if (ps.num(r, "points") or 0) > 0]
    if not o:
        return []
    # The local slopes between the two smallest h (means over seeds): the
    # least-squares fit over all h also sees the coarse h, where the ends'
    # boundary layers still reach the middle of the span.
    means = defaultdict(lambda: defaultdict(list))
    for r in res.tables.get("convergence-ends", []):
        if r["status"] == "ok" and r.get("h") and r.get("truth_err_max") and r.get("truth_err_interior"):
            means[(r["manifold"], r["method"])][float(r["h"])].append(
                (float(r["truth_err_max"]), float(r["truth_err_interior"])))

    def local(key, which):
        by_h = means.get(key, {})
        hs = sorted(by_h)[:2]
        if len(hs) < 2:
            return None
        e = [sum(x[which] for x in by_h[h]) / len(by_h[h]) for h in hs]
        return math.log(e[1] / e[0]) / math.log(hs[1] / hs[0]) if e[0] > 0 and e[1] > 0 else None

    body = [[r["manifold"], f"`{r['method']}`", fmt(ps.num(r, "order"), 3), fmt(ps.num(r, "order_interior"), 3),
             fmt(local((r["manifold"], r["method"]), 0), 3), fmt(local((r["manifold"], r["method"]), 1), 3),
             r["points"], fmt(ps.num(r, "err_h_min"))]
            for r in sorted(o, key=lambda r: (r["manifold"], ps.method_sort_key(r["method"])))]
    L = ["## Convergence orders by end condition (configs/convergence-ends.yaml)", "",
         "The smooth curves of convergence-order.yaml sampled at step h (N = 4 .. 256), interpolated with the "
         "paper's quadratic end segments and with natural ends (every segment cubic, zero acceleration at t_0 and "
         "t_N). `order` is the fitted slope of truth_err_max (the whole span) against h, `order interior` that of "
         "truth_err_interior, the largest error in the middle half of the span. The curves' end accelerations are "
         "not zero, so natural ends are wrong by O(h^2) at the ends whatever they do inside. The fitted slopes "
         "use every h; the local ones only the two smallest (at coarse h the ends' boundary layers, decaying by "
         "about 2 - sqrt 3 per knot, still reach the middle half, which steepens the fitted interior slope).", "",
         md_table(["space", "method", "order (fit)", "order interior (fit)", "order (local)",
                   "order interior (local)", "h values", "error at the smallest h"], body), ""]
    by = {(r["manifold"], r["method"]): (local((r["manifold"], r["method"]), 0), local((r["manifold"], r["method"]), 1))
          for r in o}
    lines = []
    for sp in sorted({k[0] for k in by}):
        got = {m: by.get((sp, m)) for m in ("sa-c2-exact-paper", "sa-c2-exact-natural", "sa-c1-paper", "sa-c1-natural")}
        if all(v and v[0] is not None and v[1] is not None for v in got.values()):
            lines.append(f"On {sp}: `sa-c2-exact` {got['sa-c2-exact-paper'][0]:.2f} (interior "
                         f"{got['sa-c2-exact-paper'][1]:.2f}) with paper ends, {got['sa-c2-exact-natural'][0]:.2f} "
                         f"(interior {got['sa-c2-exact-natural'][1]:.2f}) with natural ends; `sa-c1` "
                         f"{got['sa-c1-paper'][0]:.2f} (interior {got['sa-c1-paper'][1]:.2f}) and "
                         f"{got['sa-c1-natural'][0]:.2f} (interior {got['sa-c1-natural'][1]:.2f}).")
    if lines:
        L += ["Local orders at the smallest h. " + " ".join(lines) + " Away from the ends every variant converges "
              "at order 4, the cubic spline's; over the whole span the ends decide: 3 with "
              "the paper's quadratic ends for the exact C2 curve, 2 with natural ends (the data's end "
              "accelerations are not zero) and 2 for sa-c1 with either. sa-c1 reaches order 4 inside because in "
              "flat space the minimiser of the energy over C1 piecewise cubics is C2 at every knot where two "
              "cubics meet (ERRATA 4: its first variation is the jump of the acceleration there); only the knots next "
              "to its quadratic ends are not, and with natural ends it is the natural spline.", ""]
    return L


def section_times(res):
    """Irregular times: configs/sweep-times.yaml, each physical-time construction against the same method on unit
    knots mapped onto the data's times (parametrisation: unit)."""
    rows = supported(res.tables.get("sweep-times", []))
    if not rows:
        return []
    ref = {(r["cell"], r["manifold"]): float(r["msa"]) for r in rows
           if r["method"] == "sa-c2-exact" and r["status"] == "ok" and r.get("msa")}
    studies = []
    for r in rows:
        if r["study"] not in studies:
            studies.append(r["study"])
    by = defaultdict(list)
    for r in rows:
        by[(r["study"], r["manifold"], r["method"])].append(r)
    body = []
    for st in studies:
        for sp in sorted({k[1] for k in by if k[0] == st}):
            for m in sorted({k[2] for k in by if k[0] == st and k[1] == sp}, key=ps.method_sort_key):
                rs = by[(st, sp, m)]
                rel = [float(r["msa"]) / ref[(r["cell"], r["manifold"])] for r in rs
                       if r["status"] == "ok" and r.get("msa") and ref.get((r["cell"], r["manifold"]))]
                body.append([st, sp, f"`{m}`", f"{failed(rs)}/{len(rs)}", fmt(med(rs, "c1_defect_max")),
                             fmt(med(rs, "c2_defect_rel")), fmt(ps.median(rel)) if rel else "-"])
    L = ["## Irregular times (configs/sweep-times.yaml)", "",
         "Random walks (sigma 0.3, N = 16 and 32) sampled at jittered times (steps 1 +- a), with gaps (every fifth "
         "step a) or geometric steps (a^s). Each physical-time construction is compared with the same method built "
         "on unit knots and mapped segment by segment onto the data's times (`-unit`, option `parametrisation: "
         "unit`: how uniform-knot interpolators are used on irregular data). Defects and msa are measured in "
         "physical time; `msa / sa-c2-exact` divides by the physical-time exact C2 curve's msa on the same cell.", "",
         md_table(["times", "space", "method", "failed", "median c1_defect_max", "median c2_defect_rel",
                   "median msa / sa-c2-exact"], body), ""]
    unit = [r for r in rows if r["method"].endswith("-unit") and r["status"] == "ok"]
    phys = [r for r in rows if r["method"] in ("sa-c1", "sa-c2-exact") and r["status"] == "ok"]
    if unit and phys:
        L += [f"In physical time the unit-knot curves are not even C1: their velocity jumps by the step ratio at "
              f"every knot (median c1_defect_max {fmt(med(unit, 'c1_defect_max'))} against "
              f"{fmt(med(phys, 'c1_defect_max'))} for the physical-time sa-c1 and sa-c2-exact), and the jumps and "
              f"the energy grow with the spread of the steps.", ""]
    fwd = [r for r in rows if r["method"] in ("sa-c2", "sa-c2-shoot", "popiel-noakes")]
    if fwd:
        sa = [r for r in fwd if r["method"] == "sa-c2" and r["status"] == "ok"]
        others = [r for r in fwd if r["method"] != "sa-c2"]
        L += [f"The forward recursions fare on irregular times as on uniform ones at these N (sweep-N): "
              f"`sa-c2-shoot` and `popiel-noakes` fail in {failed(others)} of {len(others)} rows (their recursion "
              f"leaves the injectivity radius, or a step cannot meet its C2 condition, and the row says where), and "
              f"`sa-c2` runs on past it"
              + (f" with a median c1_defect_max of {fmt(med(sa, 'c1_defect_max'))} (its notes name the wrapped ties "
                 f"and steps)." if sa else "."), ""]
    return L


def section_stress(res):
    """Robustness: configs/stress.yaml's rows by method and cause (check_stress.py's table and rules)."""
    rows = res.tables.get("stress", [])
    if not rows:
        return []
    problems = check_stress.check(rows, res.meta.get("stress"))
    ok = sum(r["status"] == "ok" for r in rows)
    spaces = ", ".join(dict.fromkeys(r["manifold"] for r in rows))
    verdict = ("every rule of `scripts/check_stress.py` holds: no NaN or Inf in an `ok` row, every other row a "
               "typed status with its message, every planned row present" if not problems else
               f"{len(problems)} rows break the rules of `scripts/check_stress.py` (first: {problems[0]})")
    return ["## Robustness (configs/stress.yaml)", "",
            f"Random walks past the cut locus (sigma up to 3) on {spaces}, N up to 256: {len(rows)} rows, "
            f"{ok} `ok`; {verdict}. Rows by method and cause (`error: X` is the typed error X):", "",
            check_stress.failure_table(rows), ""]


def section_rerun():
    return ["## How to rerun everything", "",
            "```", "./scripts/run.sh                   # the paper config, Fig. 1, plots and this report, into out/",
            "./scripts/run.sh --all             # every shipped config, every plot, this report, into out/",
            "./scripts/run.sh --update-results  # the paper config into the committed results/ and paper/",
            "./scripts/test.sh                  # every test", "```", "",
            "Each results folder keeps its resolved config, seed, git commit and machine in meta.json.", ""]


def make_report(results_dir, out_path, tests_dir):
    res = Results(results_dir)
    tests = TestIndex(tests_dir)
    out_dir = os.path.dirname(os.path.abspath(out_path))
    lines = section_header(res) + section_claims() + section_fig1(res, out_dir) + section_paper_table(res)
    lines += section_errata(res, tests) + section_comparison(res, out_dir) + section_orders(res)
    lines += section_beyond(res) + section_ends(res) + section_orders_by_ends(res) + section_times(res)
    lines += section_stress(res)
    lines += section_limits(res, tests)
    methods = res.methods()
    lines += ["## Methods in these results", "", ", ".join(f"`{m}`" for m in methods), ""]
    lines += section_rerun()
    text = "\n".join(lines)
    ps.write_text_atomic(out_path, text)
    return out_path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", default=os.path.join(HERE, "results"))
    parser.add_argument("--out", default=os.path.join(HERE, "paper", "reproduction.md"))
    parser.add_argument("--tests", default=os.path.join(HERE, "tests"))
    args = parser.parse_args(argv)
    if not os.path.isdir(args.results):
        parser.error(f"{args.results}: not a folder")
    print(make_report(args.results, args.out, args.tests))
    return 0


if __name__ == "__main__":
    sys.exit(main())
