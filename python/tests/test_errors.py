"""Errors map as the package documents: bad input is a ValueError with the
library's message, a method's failure a RuntimeError, the cut locus a
riembez.CutLocusError (RuntimeError) carrying both points, evaluation outside
the span a riembez.OutOfRangeError (ValueError)."""

import unittest

import numpy as np

import riembez
from helpers import random_walk


class BadInputIsValueError(unittest.TestCase):
    def setUp(self):
        self.R = random_walk("SO(3)", 6, 0.5, 1)

    def test_unknown_method_lists_the_known_ones(self):
        with self.assertRaisesRegex(ValueError, r"method 'no-such': unknown method \(known: sa-c1, "):
            riembez.interpolate(self.R, method="no-such")

    def test_unknown_option_names_the_method_and_its_keys(self):
        with self.assertRaisesRegex(ValueError, r"unknown option 'windw' of sa-c1-local \(known: window, parametrisation\)"):
            riembez.interpolate(self.R, method="sa-c1-local", windw=8)
        with self.assertRaisesRegex(ValueError, r"unknown option 'window' of sa-c1 \(it has no options but parametrisation\)"):
            riembez.interpolate(self.R, method="sa-c1", window=8)

    def test_a_malformed_option_value(self):
        with self.assertRaisesRegex(ValueError, "option 'window'.*expected an integer, got '2.5'"):
            riembez.interpolate(self.R, method="sa-c1-local", window=2.5)

    def test_options_are_passed_as_text(self):
        a = riembez.interpolate(self.R, method="sa-c1-local", window=2)
        b = riembez.interpolate(self.R, method="sa-c1-local", window="2")
        c = riembez.interpolate(self.R, method="sa-c1-local")
        t = np.linspace(0, 6, 61)
        self.assertTrue(np.array_equal(a(t), b(t)))
        self.assertGreater(np.max(np.abs(a(t) - c(t))), 1e-6)  # the window matters at 2
        with self.assertRaises(TypeError):
            riembez.interpolate(self.R, method="sa-c1-local", window=[2])

    def test_non_uniform_times_on_a_method_without_that_form(self):
        times = np.array([0.0, 1.0, 2.5, 3.0, 4.5, 5.0, 7.0])
        with self.assertRaisesRegex(ValueError, "sa-c2-printed: the times are not uniformly spaced and this method "
                                                "has no non-uniform form \\(methods that take any increasing "
                                                "times: sa-c1, sa-c1-local, sa-c2, sa-c2-exact, sa-c2-shoot, "
                                                "popiel-noakes, msa-ceres, riemannian-cubic, shoemake, squad, "
                                                "rotation-spline; or option parametrisation: unit\\)"):
            riembez.interpolate(self.R, times=times, method="sa-c2-printed")
        # Uniform to round-off is uniform, as the CLI reads a time column.
        curve = riembez.interpolate(self.R, times=0.1 * np.arange(7) + 3.0, method="sa-c2")
        self.assertAlmostEqual(curve.t_end, 3.6, places=14)

    def test_times_that_do_not_increase_or_do_not_match(self):
        with self.assertRaisesRegex(ValueError, "strictly increasing: time 2 is 1 after 2"):
            riembez.interpolate(self.R, times=[0, 2, 1, 3, 4, 5, 6.5], method="sa-c1")
        with self.assertRaisesRegex(ValueError, "times: 3 times for 7 points"):
            riembez.interpolate(self.R, times=[0, 1, 2])
        with self.assertRaisesRegex(ValueError, "not both"):
            riembez.interpolate(self.R, times=np.arange(7.0), dt=2.0)

    def test_points_off_the_manifold_and_bad_shapes(self):
        bad = self.R.copy()
        bad[3] *= 1.01
        with self.assertRaisesRegex(ValueError, "data point 3 is not on SO\\(3\\)"):
            riembez.interpolate(bad)
        with self.assertRaisesRegex(ValueError, "points of shape \\(7, 3\\): without manifold= only rotations"):
            riembez.interpolate(np.zeros((7, 3)))
        with self.assertRaisesRegex(ValueError, "expected shape \\(N\\+1, 3\\) or|expected shape \\(N\\+1, 3\\)"):
            riembez.interpolate(np.zeros((7, 4)), manifold="S^2")
        with self.assertRaisesRegex(ValueError, "unknown|S\\^d"):
            riembez.interpolate(self.R, manifold="Q(3)")

    def test_too_few_points(self):
        with self.assertRaisesRegex(ValueError, "needs at least"):
            riembez.interpolate(self.R[:1], method="sa-c1")

    def test_end_conditions_are_checked(self):
        riembez.interpolate(self.R, ends="paper")
        riembez.interpolate(self.R, ends=None)
        with self.assertRaisesRegex(ValueError, "ends='loose': expected one of"):
            riembez.interpolate(self.R, ends="loose")
        with self.assertRaisesRegex(ValueError, "cannot honour ends 'natural'"):
            riembez.interpolate(self.R, method="sa-c1-local", ends="natural")
        with self.assertRaisesRegex(ValueError, "needs end_velocities"):
            riembez.interpolate(self.R, ends="clamped")
        with self.assertRaisesRegex(ValueError, "repeat the first"):
            riembez.interpolate(self.R, ends="periodic")

    def test_an_unsupported_space(self):
        with self.assertRaisesRegex(ValueError, "shoemake"):
            riembez.interpolate(random_walk("SO(4)", 4, 0.4, 2), method="shoemake")

    def test_evaluation_arguments(self):
        curve = riembez.interpolate(self.R)
        with self.assertRaisesRegex(ValueError, "order: must be 0, 1 or 2"):
            curve(1.0, order=3)
        with self.assertRaisesRegex(ValueError, "side: expected 'right' or 'left'"):
            curve(1.0, side="up")
        with self.assertRaisesRegex(ValueError, "extrapolate: expected error, clamp or geodesic, got 'wrap'"):
            curve(1.0, extrapolate="wrap")
        with self.assertRaisesRegex(ValueError, "angular_rate: defined on SO\\(3\\) only; this curve is on S\\^2"):
            riembez.interpolate(random_walk("S^2", 4, 0.4, 3), manifold="S^2").angular_rate(1.0)


class OutOfRange(unittest.TestCase):
    def test_outside_the_span_with_the_error_policy(self):
        curve = riembez.interpolate(random_walk("S^2", 4, 0.4, 3), manifold="S^2", t0=1.0, dt=0.5)
        self.assertEqual((curve.t_begin, curve.t_end), (1.0, 3.0))
        with self.assertRaises(riembez.OutOfRangeError) as caught:
            curve(np.array([1.5, 3.25]))
        e = caught.exception
        self.assertIsInstance(e, ValueError)
        self.assertEqual((e.t, e.t_begin, e.t_end), (3.25, 1.0, 3.0))
        self.assertIn("3.25", str(e))
        with self.assertRaises(riembez.OutOfRangeError):
            curve(float("nan"), extrapolate="clamp")  # NaN is outside whatever the policy
        curve(np.array([1.0, 3.0]))  # the ends themselves are inside


class MethodFailuresAreRuntimeErrors(unittest.TestCase):
    def test_the_cut_locus_names_both_points(self):
        # Antipodal points on S^2 two apart: valid data (consecutive points are a quarter turn apart), but sa-c1
        # takes the log of every point in every tangent space, and e0's of -e0 is not unique. (Consecutive
        # antipodes are bad input, a ValueError: test_cli_agreement.InputChecksEqualTheCli.)
        e0, e1, e2 = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])
        points = np.array([e0, e1, -e0, e2])
        with self.assertRaises(riembez.CutLocusError) as caught:
            riembez.interpolate(points, method="sa-c1", manifold="S^2")
        e = caught.exception
        self.assertIsInstance(e, RuntimeError)
        self.assertNotIsInstance(e, ValueError)
        self.assertEqual(e.a.shape, (3,))
        pair = {tuple(e.a), tuple(e.b)}
        self.assertEqual(pair, {tuple(e0), tuple(-e0)})
        self.assertIn("cut locus", str(e))

    def test_the_cut_locus_in_manifold_log(self):
        M = riembez.Manifold("SO(3)")
        flip = np.diag([1.0, -1.0, -1.0])  # a rotation by pi
        with self.assertRaises(riembez.CutLocusError) as caught:
            M.log(np.eye(3), flip)
        self.assertEqual(caught.exception.b.shape, (3, 3))
        self.assertTrue(np.array_equal(caught.exception.a, np.eye(3)))

    def test_failures_of_a_construction_on_valid_data_are_runtime_errors(self):
        # The forward recursions blow up on SPD(3) and H^2 (README, "Beyond SO(n)"): popiel-noakes with a
        # MethodError, sa-c2 with control points that are no longer positive definite (InvalidPointError).
        # The data are valid, so neither is a ValueError; the CLI exits 1 (internal failure) on both.
        for method, spec, pattern in (("popiel-noakes", "H^2", "forward recursion has blown up"),
                                      ("sa-c2", "SPD(3)", "not positive definite")):
            with self.subTest(method=method, space=spec):
                with self.assertRaisesRegex(RuntimeError, pattern) as caught:
                    riembez.interpolate(random_walk(spec, 8, 1.0, 1), method=method, manifold=spec)
                self.assertNotIsInstance(caught.exception, (ValueError, riembez.CutLocusError))
        # popiel-noakes on SO(3) reaches the cut locus on a long wide walk: the typed subclass.
        with self.assertRaisesRegex(riembez.CutLocusError, "popiel-noakes: the forward recursion reached the cut"):
            riembez.interpolate(random_walk("SO(3)", 24, 1.5, 5), method="popiel-noakes")

    def test_an_invalid_point_given_to_a_manifold_operation_is_bad_input(self):
        M = riembez.Manifold("SPD(3)")
        with self.assertRaisesRegex(ValueError, "not positive definite"):
            M.log(-np.eye(3), np.eye(3))


if __name__ == "__main__":
    unittest.main()
