"""Pickling: a Curve is stored as its problem and method and rebuilt on
unpickling, and the rebuilt curve evaluates to the same doubles as the
original (bit for bit), here and in other processes; a Manifold is stored as
its spec."""

import concurrent.futures
import multiprocessing
import pickle
import unittest

import numpy as np

import riembez
from helpers import nonuniform_times, random_walk

# (method, space, N, sigma, seed, non-uniform times, extra keywords)
CASES = [
    ("sa-c2-exact", None, 8, 0.6, 1, False, {}),
    ("sa-c2-exact", "SO(3)", 7, 0.5, 2, True, {"ends": "natural"}),
    ("sa-c1", "S^2", 6, 0.5, 3, True, {}),
    ("sa-c2-exact", "SPD(3)", 5, 0.4, 4, False, {"ends": "periodic"}),
    ("sa-c2", "Gr(4,2)", 5, 0.3, 5, False, {}),
    ("rotation-spline", None, 6, 0.8, 6, True, {}),
    ("squad", "SO(3)", 5, 0.7, 8, True, {}),
    ("sa-c1-local", "H^2", 6, 0.4, 9, False, {"window": 2}),
    ("msa-ceres", "SO(3)", 4, 0.5, 11, False, {}),
    ("riemannian-cubic", "S^2", 4, 0.5, 16, False, {"points_per_segment": 8}),
    ("sa-c2-printed", "SO(3)", 5, 0.5, 14, True, {"parametrisation": "unit"}),
    ("sa-c2-exact", "R^3", 5, 1.0, 10, False, {"ends": "clamped"}),
]


def make_curve(method, spec, N, sigma, seed, nonuniform, extra):
    points = random_walk(spec or "SO(3)", N, sigma, seed)
    if extra.get("ends") == "periodic":
        points[-1] = points[0]
    times = nonuniform_times(N, seed, t0=0.5) if nonuniform else None
    kwargs = dict(extra)
    if kwargs.get("ends") == "clamped":
        kwargs["end_velocities"] = (np.array([0.1, 0.2, -0.3]), np.array([1.0, 0.0, 0.5]))
    return riembez.interpolate(points, times=times, method=method, manifold=spec, **kwargs)


def samples(curve):
    """Values, velocities and accelerations at 97 times over the span and both sides of every knot: the bytes
    (so that -0.0 and 0.0, or two NaNs, are told apart as they would be by an exact comparison)."""
    t = np.linspace(curve.t_begin, curve.t_end, 97)
    out = [np.concatenate([a.ravel() for a in curve(t, order=2)])]
    for side in ("left", "right"):
        out.append(np.concatenate([a.ravel() for a in curve(curve.breakpoints, order=2, side=side)]))
    out.append(curve(np.array([curve.t_begin - 1.0, curve.t_end + 2.0]), extrapolate="geodesic").ravel())
    return b"".join(a.tobytes() for a in out)


def account(curve):
    """What a Curve says besides its values."""
    return (curve.method, curve.manifold, curve.status, curve.notes, curve.t_begin, curve.t_end,
            curve.times.tobytes(), curve.breakpoints.tobytes(), curve.construct_s,
            [(label, p.tobytes()) for label, p in curve.control_points],
            [(m["index"], m["original"].tobytes(), m["moved"].tobytes()) for m in curve.moved_points])


def untimed(metrics):
    """The metrics but the timings, as text (so that NaN equals NaN)."""
    return repr(sorted((k, v) for k, v in metrics.items() if k not in ("construct_s", "eval_ns")))


def evaluate_in_worker(blob):
    """In another process: unpickle, evaluate, and send back the samples and the curve, pickled again there."""
    curve = pickle.loads(blob)
    return samples(curve), pickle.dumps(curve)


class CurvePickles(unittest.TestCase):
    def test_every_case_round_trips_bit_for_bit(self):
        for case in CASES:
            with self.subTest(method=case[0], space=case[1], extra=case[6]):
                curve = make_curve(*case)
                copy = pickle.loads(pickle.dumps(curve, protocol=pickle.HIGHEST_PROTOCOL))
                self.assertIsNot(copy, curve)
                self.assertEqual(samples(copy), samples(curve))
                self.assertEqual(account(copy), account(curve))
                self.assertEqual(untimed(copy.metrics()), untimed(curve.metrics()))
                for protocol in range(pickle.HIGHEST_PROTOCOL):
                    self.assertEqual(samples(pickle.loads(pickle.dumps(curve, protocol=protocol))), samples(curve))

    def test_the_state_is_the_problem_and_the_method(self):
        R = random_walk("S^2", 5, 0.5, 7)
        t = nonuniform_times(5, 7)
        curve = riembez.interpolate(R, times=t, method="sa-c1", manifold="S^2")
        rebuild, (state,) = curve.__reduce__()
        self.assertIs(rebuild, riembez._curve_from_state)
        self.assertEqual(state["method"], "sa-c1")
        self.assertEqual(state["manifold"], "S^2")
        self.assertTrue(np.array_equal(np.array(state["points"]), R))
        self.assertTrue(np.array_equal(state["times"], t))
        self.assertEqual(state["version"], riembez.__version__)

    def test_a_rebuild_that_differs_is_refused(self):
        curve = make_curve(*CASES[0])
        rebuild, (state,) = curve.__reduce__()
        # One ulp off in one fingerprint value: the rebuilt curve no longer matches it.
        tampered = dict(state, fingerprint=state["fingerprint"].copy())
        tampered["fingerprint"][-1] = np.nextafter(tampered["fingerprint"][-1], np.inf)
        with self.assertRaisesRegex(pickle.UnpicklingError, "the rebuilt sa-c2-exact curve differs from the pickled "
                                                            "one"):
            rebuild(tampered)
        # Another data point is another curve: the fingerprint catches it too.
        moved = dict(state, points=[p.copy() for p in state["points"]])
        moved["points"][3] = riembez.Manifold("SO(3)").exp(moved["points"][3], 1e-9 * np.array(
            [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]) @ moved["points"][3])
        with self.assertRaises(pickle.UnpicklingError):
            rebuild(moved)
        with self.assertRaisesRegex(pickle.UnpicklingError, "pickled by riembez 0.0.1, and this is riembez"):
            rebuild(dict(state, version="0.0.1"))
        with self.assertRaisesRegex(pickle.UnpicklingError, "not a state this riembez writes"):
            rebuild(dict(state, format=99))

    def test_multiprocessing_round_trip(self):
        # spawn: a fresh interpreter that imports riembez and this module, as a process pool on any platform
        # may; the curves travel both ways.
        curves = [make_curve(*case) for case in CASES[:4]]
        context = multiprocessing.get_context("spawn")
        with concurrent.futures.ProcessPoolExecutor(max_workers=2, mp_context=context) as pool:
            results = list(pool.map(evaluate_in_worker, [pickle.dumps(c) for c in curves]))
        for curve, (theirs, blob) in zip(curves, results):
            self.assertEqual(theirs, samples(curve))
            back = pickle.loads(blob)
            self.assertEqual(samples(back), samples(curve))
            self.assertEqual(account(back), account(curve))


class ManifoldPickles(unittest.TestCase):
    def test_every_space(self):
        for spec in ("SO(3)", "SO(4)", "R^2", "S^2", "SPD(3)", "Gr(4,2)", "H^2"):
            with self.subTest(space=spec):
                M = riembez.Manifold(spec)
                copy = pickle.loads(pickle.dumps(M))
                self.assertEqual(copy, M)
                self.assertEqual((copy.name, copy.shape, copy.dim), (M.name, M.shape, M.dim))
                p, q = M.random_point(seed=1), M.random_point(seed=2)
                self.assertEqual(copy.geodesic(p, q, 0.3).tobytes(), M.geodesic(p, q, 0.3).tobytes())


if __name__ == "__main__":
    unittest.main()
