"""The module gives the CLI's answers: the same curves, derivatives, metrics,
control points, extrapolation, method list and sweep tables, on the same
data, from the same build (ctest sets RIEMBEZ_CLI to its riembez)."""

import math
import os
import re
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import riembez
from helpers import CLI, SOURCE_DIR, CliRun, flat, nonuniform_times, random_walk

# (method, space, N, sigma, seed, non-uniform times); SO(3) cases alternate
# between naming the space and letting both front ends infer it.
CASES = [
    ("sa-c2-exact", "SO(3)", 8, 0.6, 1, False),
    ("sa-c2-exact", None, 7, 0.5, 2, True),
    ("sa-c1", "S^2", 6, 0.5, 3, True),
    ("sa-c2-exact", "SPD(3)", 5, 0.4, 4, True),
    ("sa-c2", "Gr(4,2)", 5, 0.3, 5, False),
    ("rotation-spline", None, 6, 0.8, 6, True),
    ("shoemake", "SO(3)", 5, 0.7, 7, False),
    ("squad", None, 5, 0.7, 8, False),
    ("sa-c1-local", "H^2", 6, 0.4, 9, False),
    ("popiel-noakes", "R^3", 5, 1.0, 10, False),
    ("msa-ceres", "SO(3)", 4, 0.5, 11, False),
    ("sa-c2-exact", "SO(4)", 3, 0.5, 12, False),
    ("sa-c1", "SO(3)", 6, 0.5, 13, True),
    ("sa-c2-printed", "SO(3)", 4, 0.5, 14, False),
    ("sa-c2-shoot", "SO(3)", 4, 0.4, 15, False),
    ("riemannian-cubic", "S^2", 4, 0.5, 16, False),
]

TIMINGS = {"construct_s", "eval_ns"}


def close(a, b, rel):
    """max |a - b| <= rel * max(1, max |b|): round-off of numbers of b's size."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(1.0, float(np.max(np.abs(b)))) if b.size else 1.0
    return float(np.max(np.abs(a - b))) <= rel * scale if b.size else True


def max_diff(a, b):
    return float(np.max(np.abs(np.asarray(a, float) - np.asarray(b, float))))


class CurvesEqualTheCli(unittest.TestCase):
    def test_the_cases_cover_every_method(self):
        self.assertEqual({c[0] for c in CASES}, set(riembez.methods()))

    def run_case(self, method, spec, N, sigma, seed, nonuniform):
        points = random_walk(spec or "SO(3)", N, sigma, seed)
        times = nonuniform_times(N, seed, t0=0.25) if nonuniform else None
        cli = CliRun(method, points, times, manifold=spec)
        curve = riembez.interpolate(points, times=times, method=method, manifold=spec)
        return points, cli, curve

    def test_every_case(self):
        for case in CASES:
            method, spec, N, sigma, seed, nonuniform = case
            with self.subTest(method=method, space=spec or "SO(3), inferred", nonuniform=nonuniform):
                points, cli, curve = self.run_case(*case)
                self.assertEqual(curve.manifold, cli.summary["manifold"])
                self.assertEqual(curve.method, method)
                self.assertEqual(cli.summary["uniform_times"], not nonuniform)
                # The curve CSV's samples.
                values = curve(cli.t)
                self.assertEqual(values.shape[0], len(cli.t))
                self.assertTrue(close(flat(values), cli.values, 1e-12),
                                f"curve differs from the CLI's by {max_diff(flat(values), cli.values):.3g}")
                # Velocities and covariant accelerations, both sides of every knot.
                t, sides, v_cli = cli.derivative_columns("v_")
                _, _, a_cli = cli.derivative_columns("a_")
                for side in ("left", "right"):
                    rows = [k for k, s in enumerate(sides) if s == side]
                    if not rows:
                        continue
                    x, v, a = curve(t[rows], order=2, side=side)
                    self.assertTrue(close(flat(v), v_cli[rows], 1e-11), f"{side} velocity: {max_diff(flat(v), v_cli[rows]):.3g}")
                    self.assertTrue(close(flat(a), a_cli[rows], 1e-11), f"{side} acceleration: {max_diff(flat(a), a_cli[rows]):.3g}")
                    if curve.manifold == "SO(3)":
                        _, _, w_cli = cli.derivative_columns(["wx", "wy", "wz"])
                        _, _, al_cli = cli.derivative_columns(["ax", "ay", "az"])
                        self.assertTrue(close(curve.angular_rate(t[rows], side=side), w_cli[rows], 1e-11))
                        self.assertTrue(close(curve.angular_acceleration(t[rows], side=side), al_cli[rows], 1e-11))
                # The method's account.
                self.assertEqual(curve.status, cli.summary["status"])
                self.assertEqual(curve.notes, cli.summary["notes"])
                labels = [c["label"] for c in cli.summary["control_points"]]
                self.assertEqual([label for label, _ in curve.control_points], labels)
                for (label, p), c in zip(curve.control_points, cli.summary["control_points"]):
                    self.assertTrue(close(np.ravel(p), np.ravel(c["matrix"]), 1e-14), label)
                self.assertEqual(len(curve.moved_points), len(cli.summary["moved_points"]))
                for mine, theirs in zip(curve.moved_points, cli.summary["moved_points"]):
                    self.assertEqual(mine["index"], theirs["index"])
                    self.assertTrue(close(np.ravel(mine["moved"]), np.ravel(theirs["moved"]), 1e-14))
                    self.assertTrue(close(np.ravel(mine["original"]), np.ravel(theirs["original"]), 0.0))
                # The metrics of --json (every one but the timings).
                metrics = curve.metrics()
                expected = {k: v for k, v in cli.summary["metrics"].items() if k not in TIMINGS}
                self.assertEqual(set(metrics) - TIMINGS, set(expected))
                for key, value in expected.items():
                    if value is None:  # written as null: not finite
                        self.assertFalse(math.isfinite(metrics[key]), key)
                    else:
                        self.assertTrue(math.isclose(metrics[key], value, rel_tol=1e-9, abs_tol=1e-14),
                                        f"{key}: {metrics[key]!r} against the CLI's {value!r}")

    def test_a_moved_point_is_reported(self):
        # sa-c2 moves R_N (the paper's Algorithm 2): the case above must exercise moved_points.
        points = random_walk("Gr(4,2)", 5, 0.3, 5)
        curve = riembez.interpolate(points, method="sa-c2", manifold="Gr(4,2)")
        self.assertEqual([m["index"] for m in curve.moved_points], [5])

    def test_scalar_and_flattened_input_agree_with_the_batch(self):
        points = random_walk("SO(3)", 6, 0.5, 21)
        curve = riembez.interpolate(points)
        same = riembez.interpolate(points.reshape(7, 9))
        t = np.linspace(0, 6, 37)
        self.assertTrue(np.array_equal(curve(t), same(t)))
        for k in (0, 5, 36):
            self.assertTrue(np.array_equal(curve(float(t[k])), curve(t)[k]))


class ExtrapolationEqualsTheCli(unittest.TestCase):
    def test_clamp_and_geodesic_at_times_outside_the_span(self):
        for method, spec, nonuniform in (("sa-c2-exact", "SO(3)", False), ("sa-c1", "S^2", True)):
            points = random_walk(spec, 5, 0.5, 31)
            times = nonuniform_times(5, 31) if nonuniform else None
            curve = riembez.interpolate(points, times=times, method=method, manifold=spec)
            at = np.array([curve.t_begin - 1.5, curve.t_begin - 0.1, curve.t_begin, 0.5 * (curve.t_begin + curve.t_end),
                           curve.t_end, curve.t_end + 0.2, curve.t_end + 2.0])
            for policy in ("clamp", "geodesic"):
                with self.subTest(method=method, space=spec, policy=policy):
                    cli = CliRun(method, points, times, manifold=spec, at=at, extrapolate=policy)
                    self.assertTrue(np.array_equal(cli.t, at))
                    x, v, a = curve(at, order=2, extrapolate=policy)
                    self.assertTrue(close(flat(x), cli.values, 1e-12), f"{max_diff(flat(x), cli.values):.3g}")
                    _, _, v_cli = cli.derivative_columns("v_")
                    _, _, a_cli = cli.derivative_columns("a_")
                    self.assertTrue(close(flat(v), v_cli, 1e-11))
                    self.assertTrue(close(flat(a), a_cli, 1e-11))


class MethodsEqualTheCli(unittest.TestCase):
    def test_every_method_with_its_spaces_and_times(self):
        out = subprocess.run([CLI, "methods"], capture_output=True, text=True, check=True).stdout
        listed = {}
        for line in out.splitlines():
            m = re.match(r"^(\S+)\s+(.*) \[spaces: (.*)\] \[times: (.*)\]$", line)
            self.assertIsNotNone(m, line)
            listed[m.group(1)] = (m.group(2), m.group(3).split(", "), m.group(4) == "any increasing")
        mine = riembez.methods()
        self.assertEqual(list(mine), list(listed))
        self.assertEqual(len(mine), 12)
        for name, (description, spaces, nonuniform) in listed.items():
            with self.subTest(method=name):
                self.assertEqual(mine[name]["description"], description)
                self.assertEqual(mine[name]["spaces"], spaces)
                self.assertEqual(mine[name]["nonuniform_times"], nonuniform)
                self.assertIsInstance(mine[name]["options"], list)
                self.assertGreaterEqual(mine[name]["min_N"], 1)
        self.assertEqual(mine["rotation-spline"]["spaces"], ["SO(3)"])
        self.assertIn("S^d", mine["sa-c1"]["spaces"])


CONFIG = """\
name: py-run
description: a tiny sweep for the Python bindings' test
methods: [sa-c1, sa-c2-exact, shoemake]
manifold: [S^2, SO(3)]
generator: {kind: random-walk, random_start: true}
grid: {N: [4, 6], sigma: [0.5], seeds: [1, 2]}
smoke: {N: [4], seeds: [1]}
metrics: [interp_err_max, c1_defect_max, c2_defect_max, msa]
"""


class RunConfigEqualsTheCli(unittest.TestCase):
    def test_the_same_tables_as_riembez_run(self):
        with tempfile.TemporaryDirectory(prefix="riembez-pyrun-") as d:
            config = os.path.join(d, "py-run.yaml")
            with open(config, "w") as f:
                f.write(CONFIG)
            out = riembez.run_config(config, out=os.path.join(d, "py"), jobs=2, quiet=True)
            self.assertEqual(out, os.path.join(d, "py"))
            subprocess.run([CLI, "run", config, "--out", os.path.join(d, "cli"), "--jobs", "2", "--quiet"],
                           check=True, capture_output=True)
            with open(os.path.join(out, "table.csv")) as f:
                rows = f.read().splitlines()
            self.assertEqual(len(rows), 1 + 8 * 3)  # 2 spaces x 2 N x 2 seeds cells, 3 methods
            compare = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "scripts", "compare_results.py"),
                                      out, os.path.join(d, "cli")], capture_output=True, text=True)
            self.assertEqual(compare.returncode, 0, compare.stdout + compare.stderr)
            # Running into the same folder again is refused as the CLI refuses it (bad input: ValueError).
            with self.assertRaisesRegex(ValueError, "resume"):
                riembez.run_config(config, out=out, quiet=True)
            # smoke=True without out: a new temporary folder, returned.
            smoke = riembez.run_config(config, smoke=True, quiet=True)
            try:
                self.assertTrue(os.path.isfile(os.path.join(smoke, "table.csv")))
            finally:
                subprocess.run(["rm", "-rf", smoke], check=True)


if __name__ == "__main__":
    unittest.main()
