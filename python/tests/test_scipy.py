"""rotation-spline from Python equals scipy's RotationSpline: the rotations,
the angular rates RotationSpline(t, 1) and the angular accelerations
RotationSpline(t, 2), on uniform and non-uniform times; scipy Rotation
stacks are accepted as points."""

import sys
import unittest

import numpy as np

import riembez

import os

try:
    from scipy.spatial.transform import Rotation, RotationSpline
except ImportError:
    # scripts/test.sh sets RIEMBEZ_REQUIRE_SCIPY=1 (setup.sh installs
    # python3-scipy): there a missing scipy fails instead of skipping.
    if os.environ.get("RIEMBEZ_REQUIRE_SCIPY") == "1":
        raise
    Rotation = RotationSpline = None


def relative_error(a, b):
    return float(np.max(np.abs(a - b))) / max(1.0, float(np.max(np.abs(b))))


@unittest.skipIf(Rotation is None, "scipy is not importable by " + sys.executable)
class RotationSplineEqualsScipy(unittest.TestCase):
    def check(self, times, rotations, label):
        ours = riembez.interpolate(rotations, times=times, method="rotation-spline")
        theirs = RotationSpline(times, rotations)
        # Inside every segment and at the knots (from the right, scipy's side).
        t = np.unique(np.concatenate([np.linspace(times[0], times[-1], 997), times]))
        R = ours(t)
        self.assertEqual(R.shape, (len(t), 3, 3))
        errors = {
            "rotation": relative_error(R, theirs(t).as_matrix()),
            "rate": relative_error(ours.angular_rate(t), theirs(t, 1)),
            "acceleration": relative_error(ours.angular_acceleration(t), theirs(t, 2)),
        }
        print(f"{label}: " + ", ".join(f"{k} {v:.1e}" for k, v in errors.items()), file=sys.stderr)
        for what, e in errors.items():
            self.assertLessEqual(e, 1e-10, f"{label}: {what} differs from scipy by {e:.3g} (relative)")
        self.assertEqual(ours.status, "ok")

    def test_uniform_times(self):
        rotations = Rotation.from_rotvec(np.random.default_rng(1).normal(scale=0.6, size=(12, 3)))
        self.check(np.arange(12.0), rotations, "uniform")

    def test_non_uniform_times(self):
        rng = np.random.default_rng(2)
        times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.2, 1.5, 15))])
        # Steps of at most ~1 rad, so scipy's fixed point converges.
        steps = Rotation.from_rotvec(rng.normal(scale=0.35, size=(15, 3)))
        rotations = [Rotation.identity()]
        for s in steps:
            rotations.append(rotations[-1] * s)
        self.check(times, Rotation.concatenate(rotations), "non-uniform")

    def test_the_docstring_example(self):
        # scipy's RotationSpline docstring: intrinsic 'XYZ' Euler angles in degrees.
        times = np.array([0, 10, 20, 40])
        angles = [[-10, 20, 30], [0, 15, 40], [-30, 45, 30], [20, 45, 90]]
        self.check(times.astype(float), Rotation.from_euler("XYZ", angles, degrees=True), "docstring")

    def test_a_rotation_stack_is_points_and_a_single_rotation_is_refused(self):
        r = Rotation.from_rotvec(np.random.default_rng(3).normal(scale=0.5, size=(6, 3)))
        a = riembez.interpolate(r, method="sa-c1")
        b = riembez.interpolate(r.as_matrix(), method="sa-c1")
        t = np.linspace(0, 5, 51)
        self.assertTrue(np.array_equal(a(t), b(t)))
        self.assertEqual(a.manifold, "SO(3)")
        with self.assertRaisesRegex(ValueError, "single Rotation"):
            riembez.interpolate(r[0])
        with self.assertRaisesRegex(ValueError, "not of S\\^2"):
            riembez.interpolate(r, manifold="S^2")


@unittest.skipIf(Rotation is None, "scipy is not importable by " + sys.executable)
class EndConditionsEqualScipyCubicSpline(unittest.TestCase):
    """On R^m the C2 curve with natural, clamped and periodic ends is scipy's CubicSpline with that bc_type."""

    def test_natural_clamped_periodic(self):
        from scipy.interpolate import CubicSpline
        rng = np.random.default_rng(5)
        t = np.cumsum(np.concatenate([[0.5], rng.uniform(0.3, 1.4, 10)]))
        y = np.cumsum(rng.normal(size=(11, 2)), axis=0)
        ts = np.linspace(t[0], t[-1], 77)
        v0, vN = rng.normal(size=2), rng.normal(size=2)
        yp = y.copy()
        yp[-1] = yp[0]
        for ends, data, bc, extra in [("natural", y, "natural", {}),
                                      ("clamped", y, ((1, v0), (1, vN)), {"end_velocities": (v0, vN)}),
                                      ("periodic", yp, "periodic", {})]:
            c = riembez.interpolate(data, times=t, manifold="R^2", ends=ends, **extra)
            s = CubicSpline(t, data, bc_type=bc)
            values, velocities, accelerations = c(ts, order=2)
            for ours, ref in [(values, s(ts)), (velocities, s(ts, 1)), (accelerations, s(ts, 2))]:
                self.assertLess(np.max(np.abs(np.reshape(ours, ref.shape) - ref)), 1e-10 * max(1.0, np.max(np.abs(ref))),
                                ends)


class ScipyIsNotImportedUnlessUsed(unittest.TestCase):
    def test_import_and_interpolate_leave_scipy_unloaded(self):
        import subprocess

        code = ("import sys, numpy as np, riembez; c = riembez.interpolate(np.array([np.eye(3)] * 4));"
                "c(np.linspace(0, 3, 5)); print('scipy' in sys.modules)")
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
        self.assertEqual(out.strip(), "False")


if __name__ == "__main__":
    unittest.main()
