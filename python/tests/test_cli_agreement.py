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
from helpers import CLI, SOURCE_DIR, CliRun, flat, nonuniform_times, random_walk, write_data_csv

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


def cli_refusal(points, times=None, manifold=None, args=()):
    """`riembez interpolate` on data it must refuse (exit 2): (line, problem) of its "FILE:LINE: problem"."""
    with tempfile.TemporaryDirectory(prefix="riembez-pyrefuse-") as d:
        data = os.path.join(d, "data.csv")
        write_data_csv(data, points, times)
        cmd = [CLI, "interpolate", "--method", "sa-c1", "--input", data, "--output", os.path.join(d, "curve.csv")]
        cmd += (["--manifold", manifold] if manifold else []) + list(args)
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        m = re.match(r"^riembez: error: (.*):(\d+): (.*)\n$", r.stderr, re.S)
        if r.returncode != 2 or not m or m.group(1) != data:
            raise AssertionError(f"{' '.join(cmd)} exited {r.returncode}: {r.stderr}")
        return int(m.group(2)), m.group(3)


def by_index(problem):
    """The CLI's message with file lines (1-based, no header) as the points' indices, as Python names them."""
    problem = re.sub(r"\(lines (\d+)-(\d+)\)", lambda m: f"(indices {int(m.group(1)) - 1}-{int(m.group(2)) - 1})",
                     problem)
    problem = re.sub(r"\(lines (\d+) and (\d+)\)",
                     lambda m: f"(indices {int(m.group(1)) - 1} and {int(m.group(2)) - 1})", problem)
    problem = re.sub(r"\(line (\d+)\)", lambda m: f"(index {int(m.group(1)) - 1})", problem)
    return problem.replace("(--max-step-ratio)", "(max_step_ratio)")


def rotation(angle, axis):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


class InputChecksEqualTheCli(unittest.TestCase):
    """The data rules of the CLI's reader (consecutive points on each other's cut locus, the step-ratio cap)
    refuse the same data in interpolate(), with the CLI's message, the points named by index."""

    def assert_same_refusal(self, points, times=None, manifold=None, source="points", line=None, **kwargs):
        cli_line, problem = cli_refusal(points, times, manifold, kwargs.pop("args", ()))
        if line is not None:
            self.assertEqual(cli_line, line)
        with self.assertRaises(ValueError) as caught:
            riembez.interpolate(points, times=times, manifold=manifold, method="sa-c1", **kwargs)
        self.assertEqual(str(caught.exception), f"{source}: {by_index(problem)}")
        return str(caught.exception)

    def test_consecutive_rotations_on_each_others_cut_locus(self):
        R = np.array([rotation(0.1, [0, 0, 1]), np.eye(3), np.diag([1.0, -1.0, -1.0]), np.eye(3)])
        # Inferred rotations: the rotation-angle message; a named SO(3): the named space's.
        message = self.assert_same_refusal(R, line=3)
        self.assertIn("consecutive points (indices 1 and 2) are on each other's cut locus: the rotation angle", message)
        message = self.assert_same_refusal(R, manifold="SO(3)", line=3)
        self.assertIn("cut locus in SO(3)", message)
        # Within 1e-12 of pi is on it; pi - 1e-8 is not, for both.
        near = np.array([np.eye(3), rotation(np.pi - 1e-12, [0, 1, 1])])
        self.assert_same_refusal(near, line=2)
        clear = np.array([np.eye(3), rotation(np.pi - 1e-8, [0, 1, 1])])
        riembez.interpolate(clear, method="shoemake")
        # Points at pi that are not consecutive pass the reader (a method may still fail on them).
        riembez.interpolate(np.array([np.eye(3), rotation(np.pi / 2, [0, 0, 1]), np.diag([-1.0, -1.0, 1.0])]),
                            method="shoemake")

    def test_the_first_problem_in_the_data_is_the_one_named(self):
        # The reader stops at the first bad line: a point off SO(3) before a cut-locus pair is what both
        # report (the point check's own wording differs: "not a rotation matrix" there, validate_problem's here).
        R = np.array([np.eye(3), 1.01 * np.eye(3), np.eye(3), np.diag([1.0, -1.0, -1.0])])
        line, problem = cli_refusal(R)
        self.assertEqual(line, 2)
        self.assertIn("not a rotation matrix", problem)
        with self.assertRaisesRegex(ValueError, "data point 1 is not on SO\\(3\\)"):
            riembez.interpolate(R, method="sa-c1")
        # A cut-locus pair before a bad point, and before the method's own checks (too few points for sa-c1).
        R = np.array([np.eye(3), np.diag([1.0, -1.0, -1.0]), 1.01 * np.eye(3)])
        self.assertEqual(cli_refusal(R)[0], 2)
        with self.assertRaisesRegex(ValueError, "^points: consecutive points \\(indices 0 and 1\\)"):
            riembez.interpolate(R, method="sa-c1")

    def test_a_scipy_rotation_stack_is_checked_as_rotations(self):
        try:
            from scipy.spatial.transform import Rotation
        except ImportError:
            self.skipTest("scipy is not installed")
        R = Rotation.from_rotvec([[0, 0, 0.1], [0, 0, 0], [np.pi, 0, 0], [0, 0, 0.2]])
        with self.assertRaisesRegex(ValueError, r"^points: consecutive points \(indices 1 and 2\) are on each "
                                                r"other's cut locus: the rotation angle"):
            riembez.interpolate(R, method="sa-c1")

    def test_antipodes_on_the_sphere_and_perpendicular_planes(self):
        e0, e1 = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
        message = self.assert_same_refusal(np.array([e1, e0, -e0, e1]), manifold="S^2", line=3)
        self.assertIn("(indices 1 and 2) are on each other's cut locus in S^2", message)
        planes = np.array([[[1, 0], [0, 1], [0, 0], [0, 0]], [[0, 0], [0, 0], [1, 0], [0, 1]]], dtype=float)
        self.assert_same_refusal(planes, manifold="Gr(4,2)", line=2)

    def test_the_step_ratio_cap_and_its_keyword(self):
        R2 = np.array([[0.1 * k, 0.05 * k * k] for k in range(5)])
        wide = [0.0, 1.0, 1.0 + 1e-7, 2.0, 3.0]
        message = self.assert_same_refusal(R2, wide, manifold="R^2", source="times", line=3)
        self.assertIn("(indices 1-2)", message)
        self.assertIn("a ratio above the cap 1e+06 (max_step_ratio)", message)
        # The same on inferred rotations, and the cap's keyword as the CLI's option.
        R = random_walk("SO(3)", 4, 0.5, 3)
        self.assert_same_refusal(R, wide, source="times", line=3)
        self.assert_same_refusal(R, wide, source="times", line=3, args=("--max-step-ratio", "1e6"),
                                 max_step_ratio=1e6)
        narrow = self.assert_same_refusal(R2, [0.0, 1.0, 1.5, 2.0, 12.0], manifold="R^2", source="times",
                                          args=("--max-step-ratio", "4"), max_step_ratio=4)
        self.assertIn("from 0.5 (indices 1-2) to 10 (indices 3-4), a ratio above the cap 4", narrow)
        raised = riembez.interpolate(R2, times=wide, manifold="R^2", method="sa-c1", max_step_ratio=1e8)
        t = np.linspace(0.0, 3.0, 31)
        cli = CliRun("sa-c1", R2, wide, manifold="R^2", at=t, extra_args=("--max-step-ratio", "1e8"))
        self.assertIs(cli.summary["uniform_times"], False)
        self.assertTrue(close(flat(raised(t)), cli.values, 1e-12), f"{max_diff(flat(raised(t)), cli.values):.3g}")
        for bad in (0.5, float("nan"), float("inf")):
            with self.assertRaisesRegex(ValueError, r"^max_step_ratio: must be a number in \[1, 1e300\], got "):
                riembez.interpolate(R2, times=wide, manifold="R^2", method="sa-c1", max_step_ratio=bad)
        # Uniform times have no cap to meet.
        riembez.interpolate(R2, times=np.arange(5.0), manifold="R^2", method="sa-c1", max_step_ratio=1)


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
