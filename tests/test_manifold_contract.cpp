// The manifold contract: every geometry of the type list satisfies the
// axioms of manifold.hpp, checked with reusable matchers, one line per
// manifold in kSpecs. A new manifold adds its spec there.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "riembez/core/error.hpp"
#include "riembez/core/random.hpp"
#include "riembez/curves/curve.hpp"
#include "riembez/geometry/manifold.hpp"
#include "riembez/geometry/matrix_functions.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

const std::vector<std::string> kSpecs = {"R^3",    "SO(2)",  "SO(3)",   "SO(4)",   "SO(5)",   "S^1",
                                         "S^2",    "S^3",    "SPD(1)",  "SPD(2)",  "SPD(3)",  "Gr(3,1)",
                                         "Gr(4,2)", "Gr(5,2)", "Gr(6,3)", "H^1",     "H^2",     "H^3"};

/// Distance between points that must coincide (bases of one plane count as
/// the same point on Gr).
double gap(const Manifold& M, const Mat& a, const Mat& b) { return M.distance(a, b); }

/// The norm at p of the tangential part of x (the ambient form is not
/// positive definite on H^d, and a difference of two tangent vectors is
/// tangent only up to rounding).
double tn(const Manifold& M, const Mat& p, const Mat& x) { return M.norm(p, M.project_tangent(p, x)); }

/// |u - v| relative to 1 + |u| in the metric at p.
double rel(const Manifold& M, const Mat& p, const Mat& u, const Mat& v) {
  return tn(M, p, Mat(u - v)) / (1.0 + tn(M, p, u));
}

/// Tangent lengths to test: tiny, moderate, and (compact spaces) up to just
/// inside the cut locus; Hadamard spaces also at 3.
std::vector<double> lengths(const Manifold& M) {
  std::vector<double> r = {1e-9, 1e-4, 0.3, 1.0};
  if (std::isfinite(M.injectivity_radius())) {
    r.push_back(0.9 * M.injectivity_radius());
  } else {
    r.push_back(3.0);
  }
  return r;
}

class ManifoldContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { M = make_manifold(GetParam()); }
  ManifoldPtr M;
};

TEST_P(ManifoldContract, NameRoundTripsAndShapesAgree) {
  EXPECT_EQ(make_manifold(M->name())->name(), M->name());
  EXPECT_EQ(M->identity().rows(), M->rows());
  EXPECT_EQ(M->identity().cols(), M->cols());
  EXPECT_EQ(M->check_point(M->identity(), 1e-12), "");
}

TEST_P(ManifoldContract, RandomPointsAreValidAndSeeded) {
  Rng a(3), b(3);
  for (int k = 0; k < 20; ++k) {
    const Mat p = M->random_point(a);
    EXPECT_EQ(M->check_point(p, 1e-10), "") << k;
    EXPECT_EQ((p - M->random_point(b)).norm(), 0.0);
    const Mat v = M->random_unit_tangent(p, a);
    (void)M->random_unit_tangent(p, b);
    EXPECT_NEAR(M->norm(p, v), 1.0, 1e-12);
    EXPECT_LE((M->project_tangent(p, v) - v).norm(), 1e-12 * (1.0 + p.norm()));
  }
}

// An acceleration computed along a geodesic is rounding: a tiny vector
// whose error, of the same size, is in every ambient direction, so it is
// tangent only to rounding. Its norm must still be a number (the msa
// integrates it): on H^d the indefinite ambient form gave it a negative
// square about one time in two.
TEST_P(ManifoldContract, NormOfAVectorTangentOnlyToRoundingIsFinite) {
  Rng rng(10);
  int negative = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Mat p = M->random_point(rng);
    const Mat noise = gaussian_matrix(rng, M->rows(), M->cols()) * 1e-16;
    const Mat v = M->random_unit_tangent(p, rng) * 1e-16 + noise;
    const double sq = M->inner(p, v, v);
    if (!(sq >= 0.0)) ++negative;
    EXPECT_TRUE(std::isfinite(M->norm(p, v))) << "trial " << trial << ": <v, v> = " << sq;
  }
  EXPECT_EQ(negative, 0);
}

TEST_P(ManifoldContract, BatchNormsAreTheNorms) {
  // norms() (the metrics' batch form, a Frobenius shortcut where the metric
  // is the ambient one) equals norm() point by point.
  Rng rng(11);
  const std::size_t P = static_cast<std::size_t>(M->rows() * M->cols());
  std::vector<double> points, vectors;
  std::vector<double> expected;
  for (int k = 0; k < 20; ++k) {
    const Mat p = M->random_point(rng);
    const Mat v = M->random_unit_tangent(p, rng) * std::pow(10.0, k % 5 - 2);
    points.insert(points.end(), p.data(), p.data() + P);
    vectors.insert(vectors.end(), v.data(), v.data() + P);
    expected.push_back(M->norm(p, v));
  }
  std::vector<double> got(expected.size());
  M->norms(points.data(), vectors.data(), expected.size(), got.data());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(got[k], expected[k], 1e-14 * expected[k]) << k;
}

TEST_P(ManifoldContract, ExpLogRoundTripAtEveryScale) {
  Rng rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Mat p = M->random_point(rng);
    const Mat u = M->random_unit_tangent(p, rng);
    for (double r : lengths(*M)) {
      const Mat v = u * r;
      const Mat q = M->exp(p, v);
      ASSERT_EQ(M->check_point(q, 1e-10), "") << "r = " << r;
      const Mat back = M->log(p, q);
      EXPECT_LE(tn(*M, p, Mat(back - v)), 1e-10 * (1e-3 + r)) << "r = " << r << " trial " << trial;
      EXPECT_NEAR(M->distance(p, q), r, 1e-10 * (1e-3 + r)) << "r = " << r;
      EXPECT_NEAR(M->distance(q, p), r, 1e-10 * (1e-3 + r)) << "r = " << r;
      EXPECT_LE(gap(*M, M->exp(p, M->log(p, q)), q), 1e-10 * (1e-3 + r));
    }
  }
}

TEST_P(ManifoldContract, GeodesicHasTheRightEndsAndConstantSpeed) {
  Rng rng(12);
  for (int trial = 0; trial < 10; ++trial) {
    const Mat p = M->random_point(rng);
    const Mat q = M->exp(p, M->random_unit_tangent(p, rng) * 0.8);
    const double d = M->distance(p, q);
    EXPECT_LE(gap(*M, M->geodesic(p, q, 0.0), p), 1e-13);
    EXPECT_LE(gap(*M, M->geodesic(p, q, 1.0), q), 1e-12);
    for (double t : {0.1, 0.5, 0.77})
      EXPECT_NEAR(M->distance(p, M->geodesic(p, q, t)), t * d, 1e-12) << "t = " << t;
  }
}

TEST_P(ManifoldContract, SymmetryIsAnInvolutiveIsometryReversingGeodesics) {
  Rng rng(13);
  for (int trial = 0; trial < 10; ++trial) {
    const Mat p = M->random_point(rng);
    const Mat q = M->exp(p, M->random_unit_tangent(p, rng) * 0.6);
    const Mat r = M->exp(p, M->random_unit_tangent(p, rng) * 0.5);
    EXPECT_LE(gap(*M, M->symmetry(p, p), p), 1e-13);
    EXPECT_LE(gap(*M, M->symmetry(p, M->symmetry(p, q)), q), 1e-12);
    EXPECT_NEAR(M->distance(M->symmetry(p, q), M->symmetry(p, r)), M->distance(q, r), 1e-12);
    const Mat v = M->random_unit_tangent(p, rng) * 0.7;
    EXPECT_LE(gap(*M, M->symmetry(p, M->exp(p, v)), M->exp(p, Mat(-v))), 1e-12);
  }
}

TEST_P(ManifoldContract, DsymmetryIsTheDifferentialOfTheSymmetry) {
  Rng rng(14);
  const double h = 1e-5;
  for (int trial = 0; trial < 10; ++trial) {
    const Mat p = M->random_point(rng);
    const Mat q = M->exp(p, M->random_unit_tangent(p, rng) * 0.6);
    const Mat v = M->random_unit_tangent(q, rng);
    // exp(q, s v) has ambient derivative v at s = 0 (also for a Grassmann
    // basis curve), and the symmetries are smooth maps of ambient matrices.
    const Mat fd = (M->symmetry(p, M->exp(q, Mat(v * h))) - M->symmetry(p, M->exp(q, Mat(v * -h)))) / (2 * h);
    const Mat dv = M->dsymmetry(p, q, v);
    EXPECT_LE((fd - dv).norm(), 1e-8 * (1.0 + dv.norm()));
    const Mat sq = M->symmetry(p, q);
    EXPECT_LE((M->project_tangent(sq, dv) - dv).norm(), 1e-12 * (1.0 + dv.norm()));
    EXPECT_NEAR(M->norm(sq, dv), 1.0, 1e-12);
  }
}

TEST_P(ManifoldContract, TransportIsTheTransvectionsDifferentialAndAnIsometry) {
  Rng rng(15);
  for (int trial = 0; trial < 10; ++trial) {
    const Mat p = M->random_point(rng);
    const Mat q = M->exp(p, M->random_unit_tangent(p, rng) * 0.9);
    const Mat u = M->random_unit_tangent(p, rng), w = M->random_unit_tangent(p, rng) * 0.5;
    const Mat Tu = M->transport(p, q, u), Tw = M->transport(p, q, w);
    EXPECT_LE((M->project_tangent(q, Tu) - Tu).norm(), 1e-12 * (1.0 + q.norm()));
    EXPECT_NEAR(M->inner(q, Tu, Tw), M->inner(p, u, w), 1e-12);
    EXPECT_NEAR(M->norm(q, Tu), 1.0, 1e-12);
    // Carries the geodesic's velocity: T(Log_p q) = -Log_q p.
    EXPECT_LE(rel(*M, q, M->transport(p, q, M->log(p, q)), Mat(-M->log(q, p))), 1e-11);
    // On a symmetric space the transvection s_m s_p (m the midpoint) maps p
    // to q, and its differential at p is the parallel transport along the
    // geodesic: T = -(d s_m)_p. On Gr the symmetry's image is another basis
    // of q's plane; a zero-length transport re-expresses it at q's basis.
    const Mat m = M->geodesic(p, q, 0.5);
    const Mat sp = M->symmetry(m, p);
    EXPECT_LE(gap(*M, sp, q), 1e-12);
    const Mat via_symmetry = M->transport(sp, q, Mat(-M->dsymmetry(m, p, u)));
    EXPECT_LE(rel(*M, q, Tu, via_symmetry), 1e-11);
  }
}

TEST_P(ManifoldContract, CoordinatesAreOrthonormal) {
  Rng rng(16);
  for (int trial = 0; trial < 5; ++trial) {
    const Mat p = M->random_point(rng);
    const int d = M->dim();
    std::vector<Mat> basis;
    for (int i = 0; i < d; ++i) basis.push_back(M->from_coordinates(p, Eigen::VectorXd::Unit(d, i)));
    for (int i = 0; i < d; ++i) {
      EXPECT_LE((M->project_tangent(p, basis[i]) - basis[i]).norm(), 1e-12 * (1.0 + p.norm()));
      for (int j = 0; j < d; ++j) EXPECT_NEAR(M->inner(p, basis[i], basis[j]), i == j ? 1.0 : 0.0, 1e-12);
    }
    const Mat v = M->random_unit_tangent(p, rng);
    const Eigen::VectorXd c = M->to_coordinates(p, v);
    ASSERT_EQ(c.size(), d);
    EXPECT_NEAR(c.norm(), 1.0, 1e-12);
    EXPECT_LE(rel(*M, p, M->from_coordinates(p, c), v), 1e-12);
  }
}

TEST_P(ManifoldContract, CovariantAccelerationEqualsSecondDerivativeInNormalCoordinates) {
  // The curve c(s) = Exp_o(s a + s^2 b) through p = c(s0): its exact ambient
  // jet (Taylor2 through exp) gives D_t c' by the manifold's formula; the
  // reference is xi''(0) of the normal coordinates xi(s) = Log_p c(s0 + s),
  // by central differences (DESIGN.md's definition of the acceleration).
  Rng rng(17);
  for (int trial = 0; trial < 6; ++trial) {
    const Mat o = M->random_point(rng);
    const Mat a = M->random_unit_tangent(o, rng) * 0.7, b = M->random_unit_tangent(o, rng) * 0.4;
    const double s0 = 0.6;
    auto curve = [&](double s) { return M->exp(o, Mat(a * s + b * (s * s))); };
    const Taylor2 s = Taylor2::variable(s0);
    MatT2 arg(a.rows(), a.cols());
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      for (Eigen::Index i = 0; i < a.rows(); ++i) arg(i, j) = s * a(i, j) + s * s * b(i, j);
    const MatT2 c = M->exp(to_taylor2(o), arg);
    const Mat p = taylor2_part(c, 0), v = taylor2_part(c, 1), acc = taylor2_part(c, 2);
    EXPECT_LE(gap(*M, p, curve(s0)), 1e-13);
    const Mat D = M->covariant_acceleration(p, v, acc);
    const double h = 2e-3;
    const Mat xi_p = M->log(p, curve(s0 + h)), xi_m = M->log(p, curve(s0 - h));
    const Mat vel_fd = (xi_p - xi_m) / (2 * h), acc_fd = (xi_p + xi_m) / (h * h);
    // The velocity: the ambient derivative, tangent at p (Gr: its horizontal part).
    EXPECT_LE(tn(*M, p, Mat(M->project_tangent(p, v) - vel_fd)), 1e-5) << "trial " << trial;
    EXPECT_LE(tn(*M, p, Mat(D - acc_fd)), 1e-5 * (1.0 + M->norm(p, D))) << "trial " << trial;
  }
}

TEST_P(ManifoldContract, Taylor2ExpAndLogMatchFiniteDifferencesAndDoubles) {
  // The derivative parts of the generic (Taylor2) paths equal finite
  // differences of the double paths, and their values equal the doubles
  // (which use other algorithms on SPD and Gr).
  Rng rng(18);
  for (int trial = 0; trial < 6; ++trial) {
    const Mat p = M->random_point(rng);
    const Mat q = M->exp(p, M->random_unit_tangent(p, rng) * 0.9);
    const double u0 = 0.35, h = 1e-4;
    const MatT2 g = M->geodesic(to_taylor2(p), to_taylor2(q), Taylor2::variable(u0));
    EXPECT_LE(gap(*M, taylor2_part(g, 0), M->geodesic(p, q, u0)), 1e-12);
    const Mat gp = M->geodesic(p, q, u0 + h), gm = M->geodesic(p, q, u0 - h), g0 = M->geodesic(p, q, u0);
    if (M->cols() == M->rows() || M->cols() == 1) {  // Gr bases may differ by a rotation: compare tangents below
      EXPECT_LE((taylor2_part(g, 1) - (gp - gm) / (2 * h)).norm(), 1e-7 * (1.0 + q.norm()));
      EXPECT_LE((taylor2_part(g, 2) - (gp - 2.0 * g0 + gm) / (h * h)).norm(), 1e-4 * (1.0 + q.norm()));
    }
    // Log at a point against a Taylor2 curve through it: value 0, velocity
    // the geodesic's, acceleration 0 (a geodesic in its own normal
    // coordinates is a straight line).
    const Mat c = taylor2_part(g, 0);
    const MatT2 xi = M->log(to_taylor2(c), g);
    const Mat w = M->log(p, q);
    EXPECT_LE(taylor2_part(xi, 0).norm(), 1e-12);
    EXPECT_NEAR(M->norm(c, taylor2_part(xi, 1)), M->norm(p, w), 1e-10);
    EXPECT_LE(taylor2_part(xi, 2).norm(), 1e-9 * (1.0 + q.norm()));
    EXPECT_LE((taylor2_part(M->log(to_taylor2(p), to_taylor2(q)), 0) - w).norm(), 1e-11 * (1.0 + w.norm()));
  }
}

TEST_P(ManifoldContract, CutLocusThrowsAndJustInsideRoundTrips) {
  if (!std::isfinite(M->injectivity_radius())) {
    // Hadamard spaces: far points still have a unique log.
    Rng rng(19);
    const Mat p = M->random_point(rng);
    const Mat v = M->random_unit_tangent(p, rng) * 6.0;
    EXPECT_LE(tn(*M, p, Mat(M->log(p, M->exp(p, v)) - v)), 1e-8);
    EXPECT_EQ(M->injectivity_fraction(p, v), 0.0);
    return;
  }
  Rng rng(19);
  for (int trial = 0; trial < 10; ++trial) {
    const Mat p = M->random_point(rng);
    Mat v = M->random_unit_tangent(p, rng);
    v /= M->injectivity_fraction(p, v);  // exactly on the boundary of the injectivity domain
    EXPECT_THROW(M->log(p, M->exp(p, v)), CutLocusError) << "trial " << trial;
    const Mat inside = v * (1.0 - 1e-6);
    EXPECT_LE(tn(*M, p, Mat(M->log(p, M->exp(p, inside)) - inside)), 1e-7) << "trial " << trial;
  }
}

TEST_P(ManifoldContract, CheckPointNamesWhatIsWrong) {
  Rng rng(20);
  const Mat p = M->random_point(rng);
  Mat bad = p;
  bad(0, 0) = std::nan("");
  EXPECT_NE(M->check_point(bad, 1e-9), "");
  EXPECT_NE(M->check_point(Mat::Zero(M->rows() + 1, M->cols()), 1e-9), "");
  if (M->name().rfind("R^", 0) != 0) {
    // Off the manifold by 1e-6 in a generic ambient direction (every curved
    // space here is a proper subset of its ambient space).
    Mat off = p + gaussian_matrix(rng, M->rows(), M->cols()) * 1e-6;
    if (M->name().rfind("SPD", 0) == 0) off(0, M->cols() - 1) += 1e-6 + (M->rows() == 1 ? -2.0 * p(0, 0) : 0.0);
    EXPECT_NE(M->check_point(off, 1e-9), "") << off;
    EXPECT_EQ(M->check_point(M->project_point(off), 1e-9), "");
  }
}

INSTANTIATE_TEST_SUITE_P(EveryGeometry, ManifoldContract, ::testing::ValuesIn(kSpecs),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string s;
                           for (char c : i.param) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return s;
                         });

// H^d far from the origin (|p_bar| = 10^8, distance about 19): a unit
// tangent vector along p_bar has spatial part of size p_0, and both the
// ambient |u_bar|^2 - u_0^2 and |u_bar|^2 (1 + |p_bar|^2) - <p_bar, u_bar>^2
// subtract numbers of size 10^16 or 10^32 to get 1 (they gave 0 or +-2); the
// form with the wedge product has no such cancellation.
TEST(HyperbolicMetric, RadialVectorFarFromTheOriginHasItsNorm) {
  const ManifoldPtr H = make_manifold("H^2");
  for (double s : {1e2, 1e5, 1e8}) {
    Mat p(3, 1), u(3, 1);
    p << std::sqrt(1.0 + s * s), 0.6 * s, 0.8 * s;
    // u_bar = p_0 (0.6, 0.8), u_0 = <p_bar, u_bar> / p_0 (tangency): |u| = 1.
    u << 0.0, 0.6 * p(0, 0), 0.8 * p(0, 0);
    u(0, 0) = (p(1, 0) * u(1, 0) + p(2, 0) * u(2, 0)) / p(0, 0);
    EXPECT_NEAR(H->inner(p, u, u), 1.0, 1e-14) << "s = " << s;
    // And one perpendicular to p_bar, where there is nothing to cancel.
    Mat w(3, 1);
    w << 0.0, -0.8, 0.6;
    EXPECT_NEAR(H->inner(p, w, w), 1.0, 1e-14) << "s = " << s;
    EXPECT_NEAR(H->inner(p, u, w), 0.0, 1e-14) << "s = " << s;
  }
}

// Gr(n,k)'s exp of doubles far from the data: the Pade expm of
// [[0, -D^T D], [I, 0]] needs about 2 log2 |D| squarings, which gave a
// non-orthonormal basis from |D| ~ 1e9 and NaN from 1e12 (project_point then
// made a finite non-point of it: sa-c2-printed's moved end point on Gr(4,2)
// at N = 32 and 64, an interpolation error of exactly pi/sqrt 2 or ~1e-15,
// or a CutLocusError, depending on the rounding of the build). Beyond
// Grassmann::kExpPadeMaxNorm the SVD form takes over: a point for every
// finite tangent, the plane rotated by the principal angles mod pi (each
// known to about eps |D|), and continuous across the switch.
TEST(GrassmannExp, FarTangentsGiveAPointAndWrapByPi) {
  constexpr double kPi = 3.141592653589793;
  for (const char* spec : {"Gr(3,1)", "Gr(4,2)", "Gr(5,2)", "Gr(6,3)"}) {
    SCOPED_TRACE(spec);
    const ManifoldPtr G = make_manifold(spec);
    Rng rng(23);
    for (int trial = 0; trial < 5; ++trial) {
      const Mat Y = G->random_point(rng);
      const Mat u = G->random_unit_tangent(Y, rng);
      for (double r : {1e4, 1e6, 1e9, 1e12, 1e36, 1e300})
        EXPECT_EQ(G->check_point(G->exp(Y, u * r), 1e-10), "") << "|D| = " << r;
      // Either side of the switch (the tangents 2e-10 apart): the same plane
      // to the Pade path's accuracy there (3e-10 measured).
      const double at = 1e4 / u.norm();
      EXPECT_LE(G->distance(G->exp(Y, u * (at * (1 - 1e-14))), G->exp(Y, u * (at * (1 + 1e-14)))), 1e-9);
      // A single principal angle of m pi (u's rank-one part): back to Y's plane.
      Eigen::JacobiSVD<Mat> svd(u, Eigen::ComputeThinU | Eigen::ComputeThinV);
      const Mat one = svd.matrixU().col(0) * svd.matrixV().col(0).transpose();
      for (double m : {1e4, 1e6, 1e9}) {
        const Mat q = G->exp(Y, one * (m * kPi));
        EXPECT_EQ(G->check_point(q, 1e-10), "") << "m = " << m;
        EXPECT_LE(G->distance(Y, q), 4e-15 * m * kPi) << "m = " << m;  // ~20 eps |D|
      }
    }
  }
}

TEST(ManifoldSpecs, EveryFormParsesAndBadSpecsAreInputErrors) {
  EXPECT_EQ(make_manifold("so3")->name(), "SO(3)");
  EXPECT_EQ(make_manifold("S^2")->name(), "S^2");
  EXPECT_EQ(make_manifold("spd(3)")->name(), "SPD(3)");
  EXPECT_EQ(make_manifold("Gr(4, 2)")->name(), "Gr(4,2)");
  for (const char* bad : {"S^0", "SO(1)", "Gr(2,2)", "Gr(4)", "SPD(0)", "X^2", "S^", "SO(3,1)", "R^-1"})
    EXPECT_THROW(make_manifold(bad), InputError) << bad;
  const std::vector<std::string> forms = manifold_spec_forms();
  EXPECT_NE(std::find(forms.begin(), forms.end(), "Gr(n,k)"), forms.end());
}

}  // namespace
}  // namespace riembez
