"""The shape of the API: what a Curve returns for scalars and arrays, its
sides and extrapolation policies, its properties, and the version."""

import subprocess
import unittest

import numpy as np

import riembez
from helpers import CLI, nonuniform_times, random_walk


class Evaluation(unittest.TestCase):
    def test_shapes_for_matrix_and_vector_spaces(self):
        so3 = riembez.interpolate(random_walk("SO(3)", 5, 0.5, 1))
        s2 = riembez.interpolate(random_walk("S^2", 5, 0.5, 2), manifold="S^2")
        gr = riembez.interpolate(random_walk("Gr(4,2)", 5, 0.3, 3), manifold=riembez.Manifold("Gr(4,2)"))
        for curve, shape in ((so3, (3, 3)), (s2, (3,)), (gr, (4, 2))):
            with self.subTest(space=curve.manifold):
                self.assertEqual(curve(0.5).shape, shape)
                self.assertEqual(curve(np.float64(0.5)).shape, shape)
                self.assertEqual(curve(1).shape, shape)
                self.assertEqual(curve(np.array(0.5)).shape, shape)
                self.assertEqual(curve([0.5, 1.5]).shape, (2,) + shape)
                self.assertEqual(curve(np.zeros((2, 3))).shape, (2, 3) + shape)
                self.assertEqual(curve(np.array([])).shape, (0,) + shape)
                x, v = curve(np.linspace(0, 5, 7), order=1)
                self.assertEqual((x.shape, v.shape), ((7,) + shape, (7,) + shape))
                x, v, a = curve(2.5, order=2)
                self.assertEqual(a.shape, shape)
                self.assertTrue(x.flags.c_contiguous and v.flags.c_contiguous)
                # Every value is a point of the space.
                M = riembez.Manifold(curve.manifold)
                for p in curve(np.linspace(0, 5, 11)):
                    self.assertEqual(M.check_point(p), "")

    def test_row_major_layout_matches_the_manifold(self):
        # The value at a knot is the data point, in the same layout as the input.
        points = random_walk("Gr(4,2)", 4, 0.3, 4)
        curve = riembez.interpolate(points, manifold="Gr(4,2)", method="sa-c1")
        self.assertTrue(np.allclose(curve(2.0), points[2], atol=1e-12))
        R = random_walk("SO(3)", 4, 0.5, 5)
        curve = riembez.interpolate(R, method="sa-c1")
        self.assertTrue(np.allclose(curve(np.arange(5.0)), R, atol=1e-12))
        # The velocity is tangent at the point: R^T R' is skew (row-major, not transposed).
        x, v = curve(1.3, order=1)
        omega = x.T @ v
        self.assertTrue(np.allclose(omega, -omega.T, atol=1e-12))
        self.assertGreater(np.abs(omega).max(), 1e-3)

    def test_velocity_is_the_derivative(self):
        curve = riembez.interpolate(random_walk("SPD(3)", 5, 0.4, 6), manifold="SPD(3)",
                                    times=nonuniform_times(5, 6))
        t, h = 2.3, 1e-6
        x, v = curve(t, order=1)
        fd = (curve(t + h) - curve(t - h)) / (2 * h)
        self.assertTrue(np.allclose(v, fd, atol=1e-7))

    def test_sides_at_a_knot(self):
        # sa-c1 is C1, not C2: at an interior knot the two one-sided accelerations differ, the values and
        # velocities do not.
        curve = riembez.interpolate(random_walk("SO(3)", 6, 0.6, 7), method="sa-c1")
        xl, vl, al = curve(3.0, order=2, side="left")
        xr, vr, ar = curve(3.0, order=2, side="right")
        self.assertTrue(np.allclose(xl, xr, atol=1e-14))
        self.assertTrue(np.allclose(vl, vr, atol=1e-11))
        self.assertGreater(np.abs(al - ar).max(), 1e-4)
        self.assertTrue(np.array_equal(curve(3.0, order=2)[2], ar))  # right is the default
        wl, wr = curve.angular_acceleration(3.0, side="left"), curve.angular_acceleration(3.0)
        self.assertGreater(np.abs(wl - wr).max(), 1e-4)
        self.assertEqual(curve.angular_rate([1.0, 2.0]).shape, (2, 3))


class OutArrays(unittest.TestCase):
    def setUp(self):
        self.curve = riembez.interpolate(random_walk("SO(3)", 5, 0.5, 11))
        self.t = np.linspace(0, 5, 23)

    def test_out_is_written_and_returned(self):
        x = np.empty((23, 3, 3))
        self.assertIs(self.curve(self.t, out=x), x)
        self.assertTrue(np.array_equal(x, self.curve(self.t)))
        bufs = (np.empty((23, 3, 3)), np.empty((23, 3, 3)), np.empty((23, 3, 3)))
        got = self.curve(self.t, order=2, out=bufs)
        self.assertTrue(all(a is b for a, b in zip(got, bufs)))
        for a, b in zip(bufs, self.curve(self.t, order=2)):
            self.assertTrue(np.array_equal(a, b))
        scalar = np.empty((3, 3))
        self.assertIs(self.curve(2.5, out=scalar), scalar)

    def test_unusable_out_arrays_are_refused(self):
        c, t = self.curve, self.t
        with self.assertRaisesRegex(ValueError, r"out: expected shape \(23, 3, 3\), got \(23, 9\)"):
            c(t, out=np.empty((23, 9)))
        with self.assertRaisesRegex(ValueError, "float64"):
            c(t, out=np.empty((23, 3, 3), dtype=np.float32))
        with self.assertRaisesRegex(ValueError, "C-contiguous"):
            c(t, out=np.empty((23, 3, 3)).transpose(0, 2, 1))
        read_only = np.empty((23, 3, 3))
        read_only.flags.writeable = False
        with self.assertRaisesRegex(ValueError, "writeable"):
            c(t, out=read_only)
        with self.assertRaisesRegex(ValueError, "a tuple of 2 arrays for order 1"):
            c(t, order=1, out=np.empty((23, 3, 3)))
        same = np.empty((23, 3, 3))
        with self.assertRaisesRegex(ValueError, "must not overlap"):
            c(t, order=1, out=(same, same))


class Options(unittest.TestCase):
    def test_values_become_the_text_the_library_parses(self):
        text = riembez._option_text
        self.assertEqual([text("k", v) for v in (True, False, np.bool_(True), 3, np.int64(4), 1e-10, 0.1, "x")],
                         ["true", "false", "true", "3", "4", "1e-10", "0.1", "x"])


class Extrapolation(unittest.TestCase):
    def setUp(self):
        self.M = riembez.Manifold("S^2")
        self.curve = riembez.interpolate(random_walk("S^2", 4, 0.5, 8), manifold=self.M, method="sa-c2-exact")

    def test_clamp_holds_the_end_points(self):
        c = self.curve
        x, v, a = c(np.array([c.t_begin - 2.0, c.t_end + 0.5]), order=2, extrapolate="clamp")
        self.assertTrue(np.array_equal(x[0], c(c.t_begin)))
        self.assertTrue(np.array_equal(x[1], c(c.t_end)))
        self.assertTrue(np.array_equal(v, np.zeros_like(v)) and np.array_equal(a, np.zeros_like(a)))

    def test_geodesic_continues_with_the_end_velocity(self):
        c = self.curve
        end, v_end = c(c.t_end, order=1, side="left")
        for tau in (0.1, 1.0, 3.0):
            x, v, a = c(c.t_end + tau, order=2, extrapolate="geodesic")
            self.assertTrue(np.allclose(x, self.M.exp(end, tau * v_end), atol=1e-12))
            self.assertAlmostEqual(self.M.norm(x, v), self.M.norm(end, v_end), places=10)  # constant speed
            self.assertLess(np.abs(a).max(), 1e-10)  # a geodesic: no covariant acceleration
        start, v_start = c(c.t_begin, order=1)
        x = c(c.t_begin - 0.5, extrapolate="geodesic")
        self.assertTrue(np.allclose(x, self.M.exp(start, -0.5 * v_start), atol=1e-12))

    def test_inside_the_span_every_policy_is_the_curve(self):
        t = np.linspace(self.curve.t_begin, self.curve.t_end, 41)
        base = self.curve(t, order=2)
        for policy in ("clamp", "geodesic"):
            for a, b in zip(self.curve(t, order=2, extrapolate=policy), base):
                self.assertTrue(np.array_equal(a, b))


class Properties(unittest.TestCase):
    def test_the_account_of_a_method(self):
        points = random_walk("SO(3)", 6, 0.5, 9)
        times = nonuniform_times(6, 9, t0=1.0)
        curve = riembez.interpolate(points, times=times, method="sa-c2-exact")
        self.assertEqual(curve.method, "sa-c2-exact")
        self.assertEqual(curve.manifold, "SO(3)")
        self.assertEqual(curve.status, "ok")
        self.assertEqual((curve.t_begin, curve.t_end), (times[0], times[-1]))
        self.assertTrue(np.array_equal(curve.breakpoints, times))
        self.assertTrue(np.array_equal(curve.times, times))
        self.assertTrue(np.array_equal(np.array(curve.points), points))
        labels = [label for label, _ in curve.control_points]
        self.assertEqual(len(labels), len(set(labels)))
        self.assertTrue(all(p.shape == (3, 3) for _, p in curve.control_points))
        self.assertEqual(curve.moved_points, [])
        self.assertIsInstance(curve.notes, list)
        self.assertGreater(curve.construct_s, 0.0)
        self.assertIsInstance(curve.extra, dict)
        self.assertIn("sa-c2-exact on SO(3), N = 6", repr(curve))
        metrics = curve.metrics()
        for key in ("interp_err_max", "c1_defect_max", "c2_defect_max", "msa", "construct_s"):
            self.assertIn(key, metrics)
        self.assertLess(metrics["interp_err_max"], 1e-12)
        self.assertLess(metrics["c2_defect_max"], 1e-8)

    def test_an_iterative_method_reports_its_trace(self):
        curve = riembez.interpolate(random_walk("SO(3)", 4, 0.5, 10), method="msa-ceres")
        self.assertGreater(len(curve.trace), 0)
        self.assertEqual(set(curve.trace[0]), {"iteration", "cost", "gradient_norm", "step_norm", "elapsed_s"})

    def test_version_is_the_cli_version(self):
        out = subprocess.run([CLI, "--version"], capture_output=True, text=True, check=True).stdout.strip()
        self.assertEqual(out, "riembez " + riembez.__version__)


if __name__ == "__main__":
    unittest.main()
