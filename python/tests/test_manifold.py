"""riembez.Manifold: the library's spaces from numpy, their operations
round-trip (the axioms of geometry/manifold.hpp on random points)."""

import unittest

import numpy as np

import riembez

SPACES = {  # spec: (intrinsic dimension, numpy shape of a point)
    "SO(3)": (3, (3, 3)),
    "SO(4)": (6, (4, 4)),
    "R^3": (3, (3,)),
    "S^2": (2, (3,)),
    "SPD(3)": (6, (3, 3)),
    "Gr(4,2)": (4, (4, 2)),
    "H^2": (2, (3,)),
}


class ManifoldOperations(unittest.TestCase):
    # Points are compared by their distance: a point of Gr(n,k) is a plane,
    # and two bases of one plane are the same point.
    def test_axioms_on_random_points(self):
        for spec, (dim, shape) in SPACES.items():
            with self.subTest(space=spec):
                M = riembez.Manifold(spec)
                self.assertEqual((M.name, M.dim, M.shape), (spec, dim, shape))
                p, q = M.random_point(1), M.random_point(2)
                self.assertEqual(p.shape, shape)
                self.assertEqual(M.check_point(p), "")
                v = M.log(p, q)
                if M.injectivity_radius < np.inf and M.norm(p, v) > 0.9 * M.injectivity_radius:
                    q = M.exp(p, 0.5 * v)  # keep the round trip clear of the cut locus
                    v = M.log(p, q)
                # Exp and Log are inverse; distance is the norm of the log, symmetric.
                self.assertLess(M.distance(M.exp(p, v), q), 1e-12)
                self.assertTrue(np.allclose(M.log(p, M.exp(p, v)), v, atol=1e-11), spec)
                self.assertAlmostEqual(M.distance(p, q), M.norm(p, v), places=12)
                self.assertAlmostEqual(M.distance(p, q), M.distance(q, p), places=12)
                self.assertAlmostEqual(M.inner(p, v, v), M.norm(p, v) ** 2, places=11)
                # The geodesic runs from p to q at constant speed.
                self.assertLess(M.distance(M.geodesic(p, q, 0.0), p), 1e-13)
                self.assertLess(M.distance(M.geodesic(p, q, 1.0), q), 1e-12)
                g = M.geodesic(p, q, np.array([0.0, 0.25, 0.5]))
                self.assertEqual(g.shape, (3,) + shape)
                self.assertLess(M.distance(g[2], M.exp(p, 0.5 * v)), 1e-12)
                self.assertAlmostEqual(M.distance(p, g[1]), 0.25 * M.distance(p, q), places=11)
                # The symmetry is an involution fixing p that reverses geodesics through p.
                s = M.symmetry(p, q)
                self.assertLess(M.distance(M.symmetry(p, s), q), 1e-11)
                self.assertLess(M.distance(M.symmetry(p, p), p), 1e-12)
                self.assertLess(M.distance(s, M.exp(p, -v)), 1e-11)
                # Transport is an isometry carrying log_p(q) to -log_q(p).
                w = M.transport(p, q, v)
                self.assertTrue(np.allclose(w, -M.log(q, p), atol=1e-11))
                u = M.random_tangent(p, 3)
                self.assertAlmostEqual(M.norm(p, u), 1.0, places=12)
                self.assertAlmostEqual(M.norm(q, M.transport(p, q, u)), 1.0, places=11)
                self.assertTrue(np.allclose(M.project_tangent(p, u), u, atol=1e-12))
                self.assertLess(M.distance(M.project_point(p), p), 1e-12)
                # Seeds are deterministic; size=K gives K points from one stream.
                self.assertTrue(np.array_equal(M.random_point(1), p))
                many = M.random_point(7, size=4)
                self.assertEqual(many.shape, (4,) + shape)
                self.assertTrue(all(M.check_point(x) == "" for x in many))
                self.assertEqual(M, riembez.Manifold(spec))
                self.assertEqual(M.identity().shape, shape)

    def test_check_point_gives_the_reason(self):
        M = riembez.Manifold("S^2")
        self.assertIn("unit", M.check_point(np.array([1.0, 1.0, 0.0])))
        R = riembez.Manifold("SO(3)")
        self.assertNotEqual(R.check_point(np.diag([1.0, 1.0, -1.0])), "")  # det -1
        self.assertEqual(R.check_point(np.eye(3) + 1e-12), "")
        self.assertNotEqual(R.check_point(np.eye(3) + 1e-12, tol=1e-14), "")

    def test_shapes_are_checked(self):
        M = riembez.Manifold("SO(3)")
        with self.assertRaisesRegex(ValueError, r"p: expected shape \(3, 3\) for a point of SO\(3\), got \(9,\)"):
            M.exp(np.zeros(9), np.zeros((3, 3)))
        with self.assertRaisesRegex(ValueError, r"expected shape \(3,\)"):
            riembez.Manifold("S^2").log(np.zeros((3, 1, 1)), np.zeros(3))
        with self.assertRaisesRegex(ValueError, "Q"):
            riembez.Manifold("Q(3)")

    def test_spec_spelling_is_canonicalised(self):
        self.assertEqual(riembez.Manifold("so3").name, "SO(3)")
        self.assertEqual(repr(riembez.Manifold("gr(4, 2)")), "riembez.Manifold('Gr(4,2)')")


if __name__ == "__main__":
    unittest.main()
