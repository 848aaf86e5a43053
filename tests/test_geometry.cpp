// Property tests of the manifolds over SO(2..6) and R^m (STYLE lesson 4):
// round trips at the identity, at 1e-8 scale, at random points and within
// 1e-8 of pi; the geodesic symmetry; its differential against finite
// differences; the cut locus as a typed error; the algorithms of exp and log
// against each other.
#include <cmath>
#include <cstdio>
#include <vector>

#include "riembez/core/error.hpp"
#include "riembez/core/taylor2.hpp"
#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/so_n.hpp"
#include "riembez/geometry/special_orthogonal.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

using testing::random_walk;

struct Case {
  std::string spec;
};

class ManifoldProperties : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { M = make_manifold(GetParam()); }
  ManifoldPtr M;
  double tol() const { return 1e-12 * std::max(1, M->rows()); }
};

TEST_P(ManifoldProperties, ExpLogRoundTripAtIdentityAndRandomPoints) {
  Rng rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat p = trial == 0 ? M->identity() : M->random_point(rng);
    for (double scale : {1e-8, 1e-3, 0.5, 1.0, 2.0, 3.0}) {
      const Mat v = M->random_unit_tangent(p, rng) * scale;
      const Mat q = M->exp(p, v);
      ASSERT_EQ(M->check_point(q, 1e-12), "") << "exp left the manifold";
      const Mat back = M->log(p, q);
      // Relative accuracy: also at 1e-8 scale.
      EXPECT_LE((back - v).norm(), 1e-13 * scale + 1e-15) << M->name() << " scale " << scale;
      EXPECT_NEAR(M->distance(p, q), scale, 1e-13 * scale + 1e-15);
    }
  }
}

TEST_P(ManifoldProperties, LogExpRoundTripOnPointPairs) {
  Rng rng(12);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat p = M->random_point(rng);
    const Mat q = M->exp(p, M->random_unit_tangent(p, rng) * (3.0 * rng.uniform()));
    EXPECT_MAT_NEAR(M->exp(p, M->log(p, q)), q, tol());
    EXPECT_NEAR(M->distance(p, q), M->distance(q, p), 1e-12);
    EXPECT_NEAR(M->distance(p, q), M->norm(p, M->log(p, q)), 1e-12);
    const Mat v = M->log(p, q);
    EXPECT_MAT_NEAR(M->project_tangent(p, v), v, 1e-13);
  }
}

TEST_P(ManifoldProperties, GeodesicEndsAndConstantSpeed) {
  Rng rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat p = M->random_point(rng);
    const Mat q = M->exp(p, M->random_unit_tangent(p, rng) * 2.5);
    EXPECT_MAT_NEAR(M->geodesic(p, q, 0.0), p, 1e-14);
    EXPECT_MAT_NEAR(M->geodesic(p, q, 1.0), q, tol());
    const double L = M->distance(p, q);
    for (double t : {0.1, 0.37, 0.5, 0.9}) {
      const Mat g = M->geodesic(p, q, t);
      EXPECT_NEAR(M->distance(p, g), t * L, 1e-12);
      EXPECT_NEAR(M->distance(g, q), (1 - t) * L, 1e-12);
    }
  }
}

TEST_P(ManifoldProperties, SymmetryIsAnInvolutiveIsometryReversingGeodesics) {
  Rng rng(14);
  for (int trial = 0; trial < 30; ++trial) {
    const Mat p = M->random_point(rng);
    const Mat a = M->exp(p, M->random_unit_tangent(p, rng) * 0.9);
    const Mat b = M->exp(p, M->random_unit_tangent(p, rng) * 1.3);
    EXPECT_MAT_NEAR(M->symmetry(p, M->symmetry(p, a)), a, tol());
    EXPECT_MAT_NEAR(M->symmetry(p, p), p, tol());
    EXPECT_NEAR(M->distance(M->symmetry(p, a), M->symmetry(p, b)), M->distance(a, b), 1e-12);
    const Mat v = M->random_unit_tangent(p, rng) * 1.1;
    EXPECT_MAT_NEAR(M->symmetry(p, M->exp(p, v)), M->exp(p, -v), tol());
  }
}

TEST_P(ManifoldProperties, SymmetryDifferentialMatchesFiniteDifferences) {
  Rng rng(15);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat p = M->random_point(rng);
    const Mat q = M->exp(p, M->random_unit_tangent(p, rng) * 1.2);
    const Mat v = M->random_unit_tangent(q, rng);
    const double h = 1e-5;
    // Central difference of s_p along the geodesic through q with velocity v.
    const Mat fd = (M->symmetry(p, M->exp(q, v * h)) - M->symmetry(p, M->exp(q, v * -h))) / (2 * h);
    const Mat ds = M->dsymmetry(p, q, v);
    EXPECT_MAT_NEAR(ds, fd, 1e-9);
    // It maps T_q into T_{s_p(q)}, isometrically.
    const Mat sq = M->symmetry(p, q);
    EXPECT_MAT_NEAR(M->project_tangent(sq, ds), ds, 1e-13);
    EXPECT_NEAR(M->norm(sq, ds), M->norm(q, v), 1e-13);
  }
}

TEST_P(ManifoldProperties, ExpLogDerivativesViaTaylor2MatchFiniteDifferences) {
  // Taylor2 carries first and second derivatives of geodesic(p, q, t) in t;
  // compare with central differences of the double path.
  Rng rng(16);
  for (int trial = 0; trial < 10; ++trial) {
    const Mat p = M->random_point(rng);
    const Mat q = M->exp(p, M->random_unit_tangent(p, rng) * 2.0);
    MatT2 pt(p.rows(), p.cols()), qt(q.rows(), q.cols());
    for (Eigen::Index i = 0; i < p.size(); ++i) {
      pt(i) = Taylor2(p(i));
      qt(i) = Taylor2(q(i));
    }
    const double t = 0.3;
    const MatT2 g = M->geodesic(pt, qt, Taylor2::variable(t));
    const double h = 1e-4;
    const Mat gp = M->geodesic(p, q, t + h), gm = M->geodesic(p, q, t - h), g0 = M->geodesic(p, q, t);
    const Mat d1 = (gp - gm) / (2 * h), d2 = (gp - 2 * g0 + gm) / (h * h);
    Mat a1(p.rows(), p.cols()), a2(p.rows(), p.cols()), a0(p.rows(), p.cols());
    for (Eigen::Index i = 0; i < p.size(); ++i) {
      a0(i) = g(i).v;
      a1(i) = g(i).d;
      a2(i) = g(i).dd;
    }
    EXPECT_MAT_NEAR(a0, g0, 1e-13);
    EXPECT_MAT_NEAR(a1, d1, 1e-7);
    EXPECT_MAT_NEAR(a2, d2, 1e-5);
  }
}

INSTANTIATE_TEST_SUITE_P(AllManifolds, ManifoldProperties,
                         ::testing::Values("SO(2)", "SO(3)", "SO(4)", "SO(5)", "SO(6)", "R^1", "R^3", "R^7"),
                         [](const auto& info) {
                           std::string s;
                           for (char c : info.param)
                             if (std::isalnum(static_cast<unsigned char>(c))) s += c;
                           return s;
                         });

// ------------------------------------------------------- SO(n) specifics --

class SONumerics : public ::testing::TestWithParam<int> {};

/// A rotation by `angle` in the (0,1) plane conjugated by a random rotation,
/// plus smaller random angles in the other planes.
Mat rotation_with_angle(int n, double angle, Rng& rng) {
  auto M = make_special_orthogonal(n);
  Mat W = Mat::Zero(n, n);
  W(1, 0) = angle;
  W(0, 1) = -angle;
  for (int k = 1; 2 * k + 1 < n; ++k) {
    const double a = 0.3 + rng.uniform();
    W(2 * k + 1, 2 * k) = a;
    W(2 * k, 2 * k + 1) = -a;
  }
  const Mat Q = M->random_point(rng);
  return Q * so::exp_skew_pade(W) * Q.transpose();
}

TEST_P(SONumerics, RoundTripWithinOneEMinus8OfPi) {
  const int n = GetParam();
  auto M = make_special_orthogonal(n);
  Rng rng(21);
  for (double gap : {1e-8, 1e-6, 1e-3}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Mat R = rotation_with_angle(n, so::kPi - gap, rng);
      const Mat L = so::log_rotation(R);
      EXPECT_MAT_NEAR(L, so::skew_part(L), 1e-15);
      EXPECT_MAT_NEAR(so::exp_skew(L), R, 1e-12 * n) << "gap " << gap;
      // The largest angle is recovered.
      EXPECT_NEAR(so::rotation_angles(so::exp_skew(L)).maxCoeff(), so::kPi - gap, 1e-9);
    }
  }
}

TEST_P(SONumerics, CutLocusIsATypedErrorNamingBothPoints) {
  const int n = GetParam();
  auto M = make_special_orthogonal(n);
  Rng rng(22);
  const Mat A = M->random_point(rng);
  const Mat B = A * rotation_with_angle(n, so::kPi, rng);
  try {
    (void)M->log(A, B);
    FAIL() << "log at the cut locus must throw";
  } catch (const CutLocusError& e) {
    EXPECT_MAT_NEAR(e.a(), A, 0.0);
    EXPECT_MAT_NEAR(e.b(), B, 0.0);
    EXPECT_NE(std::string(e.what()).find("pi"), std::string::npos);
  }
  // Also a hair (1e-12) away from pi: inside the tolerance.
  EXPECT_THROW((void)M->log(A, A * rotation_with_angle(n, so::kPi - 1e-12, rng)), CutLocusError);
  EXPECT_THROW((void)M->distance(A, B), CutLocusError);
}

TEST_P(SONumerics, LogAlgorithmsAgree) {
  // Closed form (n <= 3) / Cayley / complex Schur / inverse scaling and
  // squaring, on random rotations of every size of angle.
  const int n = GetParam();
  Rng rng(23);
  auto M = make_special_orthogonal(n);
  for (int trial = 0; trial < 40; ++trial) {
    const double scale = trial < 10 ? 1e-6 * (trial + 1) : 0.1 * (trial - 9);
    Mat W = so::skew_part(Mat(Mat::NullaryExpr(n, n, [&]() { return rng.normal(); })));
    W *= scale / std::max(1.0, so::rotation_angles(so::exp_skew_pade(W)).maxCoeff());
    const Mat R = so::exp_skew_pade(W);
    if (so::kPi - so::rotation_angles(R).maxCoeff() < 1e-6) continue;
    const Mat Ls = so::log_schur(R);
    const Mat Li = so::log_iss(R);
    EXPECT_MAT_NEAR(Li, Ls, 1e-12) << "scale " << scale;
    EXPECT_MAT_NEAR(so::log_rotation(R), Ls, 1e-12);
    if ((R - Mat::Identity(n, n)).norm() < so::kCayleyDirect) {
      EXPECT_MAT_NEAR(so::log_cayley_series(R), Ls, 1e-14);
    }
    if (n == 3) {
      EXPECT_MAT_NEAR(so::log_so3_closed(R), Ls, 1e-12);
    }
  }
}

TEST_P(SONumerics, ExpAlgorithmsAgreeAndStayOrthogonal) {
  const int n = GetParam();
  Rng rng(24);
  for (int trial = 0; trial < 40; ++trial) {
    Mat W = so::skew_part(Mat(Mat::NullaryExpr(n, n, [&]() { return rng.normal(); })));
    W *= (trial < 5 ? 1e-9 : 0.2 * trial) / W.norm();
    const Mat E = so::exp_skew(W);
    EXPECT_LE((E.transpose() * E - Mat::Identity(n, n)).norm(), 1e-14 * n);
    EXPECT_NEAR(E.determinant(), 1.0, 1e-13);
    EXPECT_MAT_NEAR(E, so::exp_skew_pade(W), 2e-14 * n * std::max(1.0, W.norm()));
    if (n == 3) {
      EXPECT_MAT_NEAR(so::exp_skew_rodrigues(W), so::exp_skew_pade(W), 1e-14 * std::max(1.0, W.norm()));
    }
  }
}

TEST_P(SONumerics, TinyRotationsAreRelativelyAccurate) {
  const int n = GetParam();
  Rng rng(25);
  for (double scale : {1e-12, 1e-8, 1e-4}) {
    Mat W = so::skew_part(Mat(Mat::NullaryExpr(n, n, [&]() { return rng.normal(); })));
    W *= scale / W.norm();
    const Mat L = so::log_rotation(so::exp_skew(W));
    EXPECT_LE((L - W).norm(), 1e-14 * scale) << "scale " << scale;
  }
}

INSTANTIATE_TEST_SUITE_P(SO2to6, SONumerics, ::testing::Values(2, 3, 4, 5, 6));

TEST(SO3, Taylor2LogIsAccurateAcrossHalfPi) {
  // Along a(s) = (theta + s) u + s^2 w (|a| < pi), log(exp(hat a(s))) =
  // hat a(s): value a, first derivative u, second derivative 2 w at s = 0,
  // exactly. log_so3_closed used to take theta = asin(|v|) up to pi/2, whose
  // derivatives lose ~eps / cos^k(theta) there (1e-6 rad from pi/2: second
  // derivatives wrong by O(1)). Angles from pi/3 (the branch switch) to 2.
  Rng rng(91);
  auto M = make_special_orthogonal(3);
  const Mat I = M->identity();
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Vector3d u = so::vee3(Mat(M->to_algebra(I, M->random_unit_tangent(I, rng)))).normalized();
    const Eigen::Vector3d w = so::vee3(Mat(M->to_algebra(I, M->random_unit_tangent(I, rng)))) * 0.7;
    for (double theta : {so::kPi / 3 - 1e-9, so::kPi / 3 + 1e-9, 1.2, so::kPi / 2 - 1e-3, so::kPi / 2 - 1e-6,
                         so::kPi / 2 - 1e-9, so::kPi / 2, so::kPi / 2 + 1e-9, so::kPi / 2 + 1e-6, 2.0}) {
      const Taylor2 s = Taylor2::variable(0.0);
      Taylor2 a[3];
      for (int k = 0; k < 3; ++k) a[k] = (theta + s) * u(k) + (s * s) * w(k);
      const MatT2 R = so::exp_skew(MatT2(so::hat3(a[0], a[1], a[2])));
      const MatT2 L = so::log_so3_closed(R);
      const MatT2 Lg = so::log_rotation(R);  // the dispatcher takes the same path on SO(3)
      for (int k = 0; k < 3; ++k) {
        const int i = k == 0 ? 2 : (k == 1 ? 0 : 1), j = k == 0 ? 1 : (k == 1 ? 2 : 0);  // (vee a)_k = L(i, j)
        EXPECT_NEAR(L(i, j).v, a[k].v, 1e-12) << "theta " << theta;
        EXPECT_NEAR(L(i, j).d, a[k].d, 1e-10) << "theta " << theta;
        EXPECT_NEAR(L(i, j).dd, a[k].dd, 1e-10) << "theta " << theta;
        EXPECT_EQ(Lg(i, j).dd, L(i, j).dd);
      }
    }
  }
}

TEST(SO3, KnownAnswers) {
  // Rotation by pi/2 about z.
  Mat R(3, 3);
  R << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Mat L = so::log_rotation(R);
  Mat expected = Mat::Zero(3, 3);
  expected(1, 0) = so::kPi / 2;
  expected(0, 1) = -so::kPi / 2;
  EXPECT_MAT_NEAR(L, expected, 1e-15);
  // Frobenius metric: |hat(w)|_F^2 = 2 |w|^2 (ERRATA 8), so the distance of
  // a rotation by angle a from I is sqrt(2) a.
  auto M = make_special_orthogonal(3);
  EXPECT_NEAR(M->distance(Mat::Identity(3, 3), R), std::sqrt(2.0) * so::kPi / 2, 1e-15);
}

// ------------------------------------------------ Jacobians of exp -----

/// Bernoulli numbers B_0..B_m in long double by the recurrence
/// sum_{j<=m} C(m+1, j) B_j = 0 (independent of the double tables).
std::vector<long double> bernoulli(int m) {
  std::vector<long double> B(m + 1, 0.0L);
  B[0] = 1.0L;
  for (int n = 1; n <= m; ++n) {
    long double acc = 0.0L, binom = 1.0L;  // C(n+1, j)
    for (int j = 0; j < n; ++j) {
      acc += binom * B[j];
      binom = binom * (n + 1 - j) / (j + 1);
    }
    B[n] = -acc / (n + 1);
  }
  return B;
}

/// k(t) = (1 - (t/2) cot(t/2))/t^2 and dk/d(t^2) in long double: the series
/// sum |B_2n| t^(2n-2)/(2n)! (14 terms) for small t, where the closed forms
/// cancel; the closed forms above (their cancellation, <= 1e3 ulps of long
/// double, stays below 1e-16 of the result).
struct HalfCotReference {
  std::vector<long double> c;  // c[n-1] = |B_2n| / (2n)!
  HalfCotReference() {
    const std::vector<long double> B = bernoulli(28);
    long double f = 1.0L;
    for (int n = 1; n <= 14; ++n) {
      f *= (2 * n - 1) * (2 * n);
      c.push_back(std::fabs(B[2 * n]) / f);
    }
  }
  long double k(long double t) const {
    if (t < 0.3L) {
      long double acc = 0.0L;
      for (int n = static_cast<int>(c.size()) - 1; n >= 0; --n) acc = acc * t * t + c[n];
      return acc;
    }
    return 1.0L / (t * t) - std::cos(t / 2) / (2 * t * std::sin(t / 2));
  }
  long double dk(long double t) const {
    if (t < 0.6L) {
      long double acc = 0.0L;
      for (int n = static_cast<int>(c.size()) - 1; n >= 1; --n) acc = acc * t * t + n * c[n];
      return acc;
    }
    const long double h = t / 2, sh = std::sin(h), cot = std::cos(h) / sh;
    return (-2.0L / (t * t * t) + (t / (sh * sh) + 2 * cot) / (4 * t * t)) / (2 * t);
  }
};

const std::vector<double>& jacobian_angles() {
  static const std::vector<double> a = {0.0,  1e-12, 1e-8, 1e-4,   0.01,   0.3,   0.4999, 0.5001, 0.9,
                                        0.999999, 1.000001, 1.3,  2.0, 2.7, 3.0, so::kPi - 1e-4, so::kPi - 1e-8};
  return a;
}

TEST(SO3Jacobians, InverseCoefficientAndItsDerivativeMatchHighPrecision) {
  // Near 0 (series), on both sides of the series threshold t = 1 and of
  // the former thresholds t = 0.1 and 0.5, at moderate angles and near pi.
  // The closed form of k cancels ~1/(k t^2) ~ 12 ulps at t = 1; that of
  // dk/d(t^2) ~700 ulps there (-2/t^3 against a term of the same size).
  const HalfCotReference ref;
  double worst_k = 0.0, worst_dk = 0.0;
  for (double t : jacobian_angles()) {
    const double t2 = t * t;
    const long double k = ref.k(t), dk = ref.dk(t);
    const double ek = static_cast<double>(std::fabs((numerics::one_minus_half_cot_half_over_sq(t2) - k) / k));
    const double edk =
        static_cast<double>(std::fabs((numerics::one_minus_half_cot_half_over_sq_derivative(t2) - dk) / dk));
    // The half-angle form (sine and cosine of t/2 given) is the same function.
    const double ek_half = static_cast<double>(std::fabs(
        (numerics::one_minus_half_cot_half_over_sq(t2, std::sin(0.5 * t), std::cos(0.5 * t)) - k) / k));
    EXPECT_LE(ek, 4e-15) << "t " << t;
    EXPECT_LE(ek_half, 4e-15) << "t " << t;
    EXPECT_LE(edk, t2 < numerics::kSeriesThresholdSq ? 4e-15 : 3e-13) << "t " << t;
    worst_k = std::max(worst_k, ek);
    worst_dk = std::max(worst_dk, edk);
  }
  std::printf("k: max relative error %.1e, dk/d(t^2): %.1e\n", worst_k, worst_dk);
}

TEST(SO3Jacobians, RightJacobianAndInverseAreThoseOfExp) {
  // exp(w + e d) = exp(w) exp(e J_r(w) d) + O(e^2), J_r^{-1} J_r = I, and
  // log(exp(w) exp(s x)) = w + s J_r^{-1}(w) x + O(s^2) (dexpinv), by
  // central differences, near 0, at moderate angles and near pi.
  Rng rng(5);
  auto log3 = [](const Eigen::Matrix3d& R) { return Eigen::Vector3d(so::vee3(so::log_rotation(Mat(R)))); };
  for (double t : jacobian_angles()) {
    Eigen::Vector3d w(rng.normal(), rng.normal(), rng.normal()), d(rng.normal(), rng.normal(), rng.normal());
    w *= t / w.norm();
    const so::So3ExpJacobians<double> J(w);
    const Eigen::Matrix3d Jr = J.right_jacobian(), Ji = J.right_jacobian_inverse();
    EXPECT_MAT_NEAR(Mat(Ji * Jr), Mat::Identity(3, 3), 1e-14) << "t " << t;
    EXPECT_LE((J.right_jacobian_times(d) - Jr * d).norm(), 1e-15 * d.norm()) << "t " << t;
    EXPECT_LE((J.right_jacobian_inverse_times(d) - Ji * d).norm(), 2e-15 * d.norm()) << "t " << t;
    // J_l^{-1}(w) = J_r^{-1}(-w).
    EXPECT_MAT_NEAR(Mat(J.left_jacobian_inverse()), Mat(so::So3ExpJacobians<double>(Eigen::Vector3d(-w)).right_jacobian_inverse()),
                    1e-15)
        << "t " << t;
    // The left Jacobian is J_r(-w): exp(w + e d) = exp(e J_r(-w) d) exp(w).
    if (so::kPi - t < 1e-6) continue;  // the differences below would cross the cut locus
    const double e = 1e-6;
    const Eigen::Matrix3d E = so::exp3(w), Et = E.transpose();
    const Eigen::Vector3d fd_r =
        (log3(Et * so::exp3(Eigen::Vector3d(w + e * d))) - log3(Et * so::exp3(Eigen::Vector3d(w - e * d)))) / (2 * e);
    EXPECT_LE((fd_r - Jr * d).norm(), 1e-9 * d.norm()) << "t " << t;
    const Eigen::Vector3d fd_l =
        (log3(so::exp3(Eigen::Vector3d(w + e * d)) * Et) - log3(so::exp3(Eigen::Vector3d(w - e * d)) * Et)) / (2 * e);
    EXPECT_LE((fd_l - so::So3ExpJacobians<double>(Eigen::Vector3d(-w)).right_jacobian() * d).norm(), 1e-9 * d.norm())
        << "t " << t;
    const Eigen::Vector3d fd_inv =
        (log3(E * so::exp3(Eigen::Vector3d(e * d))) - log3(E * so::exp3(Eigen::Vector3d(-e * d)))) / (2 * e);
    EXPECT_LE((fd_inv - Ji * d).norm(), 1e-9 * (Ji * d).norm()) << "t " << t;
  }
}

TEST(SO3Jacobians, DerivativeOfTheInverseMatchesFiniteDifferencesAndTaylor2) {
  // D(a, b) = d/da [J_r^{-1}(a) b]: against central differences, and
  // against the exact first derivative of the same function evaluated on
  // Taylor2 along a direction (scalar-generic: the series branch and the
  // closed form both see Taylor2 arithmetic).
  Rng rng(6);
  for (double t : jacobian_angles()) {
    Eigen::Vector3d a(rng.normal(), rng.normal(), rng.normal()), b(rng.normal(), rng.normal(), rng.normal()),
        d(rng.normal(), rng.normal(), rng.normal());
    a *= t / a.norm();
    const Eigen::Matrix3d D = so::So3ExpJacobians<double>(a).right_jacobian_inverse_derivative(b);
    const double h = 1e-6;
    Eigen::Matrix3d fd;
    for (int p = 0; p < 3; ++p) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(p);
      fd.col(p) = (so::So3ExpJacobians<double>(Eigen::Vector3d(a + e)).right_jacobian_inverse_times(b) -
                   so::So3ExpJacobians<double>(Eigen::Vector3d(a - e)).right_jacobian_inverse_times(b)) /
                  (2 * h);
    }
    EXPECT_LE((fd - D).norm(), 1e-8 * (1.0 + D.norm())) << "t " << t;
    so::Vec3<Taylor2> at, bt;
    for (int i = 0; i < 3; ++i) {
      at(i) = Taylor2(a(i), d(i), 0.0);
      bt(i) = Taylor2(b(i));
    }
    const so::Vec3<Taylor2> y = so::So3ExpJacobians<Taylor2>(at).right_jacobian_inverse_times(bt);
    const Eigen::Vector3d dy(y(0).d, y(1).d, y(2).d);
    // At t = 0 exactly the first derivative is -[b] d / 2 + O(|a|): exact.
    EXPECT_LE((dy - D * d).norm(), 1e-12 * (1.0 + (D * d).norm())) << "t " << t;
  }
}

TEST(Manifold, FactoryRejectsBadNames) {
  EXPECT_THROW(make_manifold("SO(1)"), InputError);
  EXPECT_THROW(make_manifold("SE(3)"), InputError);
  EXPECT_THROW(make_manifold("SO(x)"), InputError);
  EXPECT_EQ(make_manifold("so3")->name(), "SO(3)");
  EXPECT_EQ(make_manifold("R^4")->name(), "R^4");
}

TEST(Manifold, CheckPointReportsReasons) {
  auto M = make_special_orthogonal(3);
  Mat R = Mat::Identity(3, 3);
  EXPECT_EQ(M->check_point(R, 1e-9), "");
  Mat F = R;
  F(2, 2) = -1;
  EXPECT_NE(M->check_point(F, 1e-9).find("det"), std::string::npos);
  Mat P = R;
  P(0, 1) = 1e-6;
  EXPECT_NE(M->check_point(P, 1e-9).find("orthogonal"), std::string::npos);
  Mat Q = R;
  Q(0, 0) = std::nan("");
  EXPECT_NE(M->check_point(Q, 1e-9).find("finite"), std::string::npos);
  EXPECT_NE(M->check_point(Mat::Identity(2, 2), 1e-9).find("3x3"), std::string::npos);
}

TEST(Random, SeededStreamIsReproducibleAndPortable) {
  // mt19937_64's 10000th output is fixed by the C++ standard.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ULL);
  Rng a(5), b(5);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.normal(), b.normal());
  // Golden values of the transform: mt19937_64's first two outputs from its
  // default seed 5489 are 14514284786278117030 and 4620546740167642908; their
  // top 53 bits through Box-Muller, computed independently (Python's math
  // module), give these two normals.
  Rng g(5489);
  EXPECT_EQ(Rng(5489).uniform(), static_cast<double>(14514284786278117030ULL >> 11) * 0x1.0p-53);
  EXPECT_DOUBLE_EQ(g.normal(), -0.002089907288071888);
  EXPECT_DOUBLE_EQ(g.normal(), 0.6924628162376756);
  // ... and the stream the tests draw from (seed 5), as recorded.
  Rng h(5);
  EXPECT_DOUBLE_EQ(h.normal(), 0.86394503559301294);
  EXPECT_DOUBLE_EQ(h.normal(), 0.21313376994404432);
}

}  // namespace
}  // namespace riembez
