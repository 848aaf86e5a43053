// ceres::Jet passes through the scalar-generic geometry (Sophus-style
// explicit instantiation), and Jet derivatives of exp and log match finite
// differences on every code path (closed forms, Pade, Cayley, inverse
// scaling and squaring) over SO(2..6).
#include "riembez/geometry/jet_support.hpp"  // first: value_of for Jets

#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/special_orthogonal.hpp"
#include "test_support.hpp"

namespace riembez {
// Explicit instantiation: every member must compile on Jets.
template class SpecialOrthogonal<ceres::Jet<double, 3>>;
template class Euclidean<ceres::Jet<double, 3>>;
template class SpecialOrthogonal<Taylor2>;
template struct so::So3ExpJacobians<ceres::Jet<double, 3>>;
template struct so::So3ExpJacobians<Taylor2>;

namespace {
using J = ceres::Jet<double, 1>;

MatX<J> seed_direction(const Mat& base, const Mat& dir) {
  MatX<J> out(base.rows(), base.cols());
  for (Eigen::Index i = 0; i < base.size(); ++i) {
    out(i) = J(base(i));
    out(i).v(0) = dir(i);
  }
  return out;
}
Mat derivative(const MatX<J>& m) {
  Mat out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.size(); ++i) out(i) = m(i).v(0);
  return out;
}

class JetDerivatives : public ::testing::TestWithParam<int> {};

TEST_P(JetDerivatives, ExpSkewMatchesFiniteDifferences) {
  const int n = GetParam();
  Rng rng(31);
  for (double scale : {1e-7, 0.2, 1.5, 3.0}) {
    for (int trial = 0; trial < 5; ++trial) {
      Mat W = so::skew_part(Mat(Mat::NullaryExpr(n, n, [&]() { return rng.normal(); })));
      W *= scale / W.norm();
      Mat D = so::skew_part(Mat(Mat::NullaryExpr(n, n, [&]() { return rng.normal(); })));
      const double h = 1e-6;
      const Mat fd = (so::exp_skew(Mat(W + h * D)) - so::exp_skew(Mat(W - h * D))) / (2 * h);
      EXPECT_MAT_NEAR(derivative(so::exp_skew(seed_direction(W, D))), fd, 1e-8) << "scale " << scale;
    }
  }
}

TEST_P(JetDerivatives, LogRotationMatchesFiniteDifferences) {
  const int n = GetParam();
  Rng rng(32);
  auto M = make_special_orthogonal(n);
  // Angles: tiny (series / Cayley paths), moderate, large (closed form near
  // pi / inverse scaling and squaring).
  for (double scale : {1e-7, 0.2, 1.5, 2.8}) {
    for (int trial = 0; trial < 5; ++trial) {
      Mat W = so::skew_part(Mat(Mat::NullaryExpr(n, n, [&]() { return rng.normal(); })));
      W *= scale / std::max(1e-300, so::rotation_angles(so::exp_skew(W)).maxCoeff());
      if (scale < 1e-3) W *= 1.0;  // tiny: rotation_angles ~ scale already
      const Mat R = so::exp_skew(W);
      if (so::kPi - so::rotation_angles(R).maxCoeff() < 1e-3) continue;
      const Mat D = R * so::skew_part(Mat(Mat::NullaryExpr(n, n, [&]() { return rng.normal(); })));
      // Perturb along the group: R exp(s X) with X = R^T D; the Jet carries
      // dR = R X = D at s = 0.
      const Mat X = R.transpose() * D;
      const double h = 1e-6;
      const Mat fd = (so::log_rotation(Mat(R * so::exp_skew(Mat(h * X)))) -
                      so::log_rotation(Mat(R * so::exp_skew(Mat(-h * X))))) /
                     (2 * h);
      EXPECT_MAT_NEAR(derivative(so::log_rotation(seed_direction(R, D))), fd, 2e-8) << "scale " << scale;
    }
  }
}

TEST_P(JetDerivatives, GeodesicAndDistanceOnJets) {
  const int n = GetParam();
  SpecialOrthogonal<J> G(n);
  auto M = make_special_orthogonal(n);
  Rng rng(33);
  const Mat A = M->random_point(rng);
  const Mat B = M->exp(A, M->random_unit_tangent(A, rng) * 1.7);
  const Mat D = A * so::skew_part(Mat(Mat::NullaryExpr(n, n, [&]() { return rng.normal(); })));
  const double h = 1e-6;
  const Mat Ap = M->exp(A, D * h), Am = M->exp(A, D * -h);
  const Mat fd = (M->geodesic(Ap, B, 0.4) - M->geodesic(Am, B, 0.4)) / (2 * h);
  EXPECT_MAT_NEAR(derivative(G.geodesic(seed_direction(A, D), seed_direction(B, Mat::Zero(n, n)), J(0.4))), fd,
                  1e-8);
  const double dfd = (M->distance(Ap, B) - M->distance(Am, B)) / (2 * h);
  EXPECT_NEAR(G.distance(seed_direction(A, D), seed_direction(B, Mat::Zero(n, n))).v(0), dfd, 1e-8);
}

TEST(JetSo3ExpJacobians, InverseRightJacobianDerivativeIsTheAnalyticD) {
  // d/da [J_r^{-1}(a) b] along a direction, through the Jet arithmetic of the
  // series branch (|a| < 1) and of the closed form (|a| >= 1, up to near pi),
  // equals the analytic D(a, b) applied to that direction.
  Rng rng(41);
  for (double t : {0.0, 1e-8, 0.3, 0.99, 1.01, 2.0, 3.1}) {
    Eigen::Vector3d a(rng.normal(), rng.normal(), rng.normal()), b(rng.normal(), rng.normal(), rng.normal()),
        d(rng.normal(), rng.normal(), rng.normal());
    a *= t / a.norm();
    so::Vec3<J> aj, bj;
    for (int i = 0; i < 3; ++i) {
      aj(i) = J(a(i));
      aj(i).v(0) = d(i);
      bj(i) = J(b(i));
    }
    const so::Vec3<J> y = so::So3ExpJacobians<J>(aj).right_jacobian_inverse_times(bj);
    const Eigen::Vector3d dy(y(0).v(0), y(1).v(0), y(2).v(0));
    const Eigen::Vector3d expected = so::So3ExpJacobians<double>(a).right_jacobian_inverse_derivative(b) * d;
    EXPECT_LE((dy - expected).norm(), 1e-12 * (1.0 + expected.norm())) << "t " << t;
  }
}

TEST(JetProducts, CoefficientProductEqualsEigensProductBitForBit) {
  // matfun::mul on Jets and Taylor2 is the coefficient-based product at
  // every size; Eigen's own switches to blocked GEMM from n = 7. Up to
  // n = 8 both sum each entry in the same order: the values are the same
  // doubles (and so are the derivative parts), on both sides of the switch;
  // at n = 9 GEMM's blocking reorders the sums (equal to rounding).
  Rng rng(7);
  using J6 = ceres::Jet<double, 6>;
  using T2J = Taylor2T<J6>;
  for (int n = 2; n <= 9; ++n) {
    MatX<J6> A(n, n), B(n, n);
    MatX<T2J> P(n, n), Q(n, n);
    for (Eigen::Index i = 0; i < A.size(); ++i) {
      A(i) = J6(rng.normal());
      B(i) = J6(rng.normal());
      for (int l = 0; l < 6; ++l) {
        A(i).v(l) = rng.normal();
        B(i).v(l) = rng.normal();
      }
      P(i) = T2J(A(i), B(i), A(i) * B(i));
      Q(i) = T2J(B(i), A(i), B(i) - A(i));
    }
    const MatX<J6> eigen = A * B, ours = matfun::mul(A, B);
    const MatX<T2J> eigen2 = P * Q.transpose(), ours2 = matfun::mul(P, Q.transpose());
    if (n == 9) {
      for (Eigen::Index i = 0; i < A.size(); ++i) {
        EXPECT_NEAR(ours(i).a, eigen(i).a, 1e-14 * n);
        EXPECT_LE((ours(i).v - eigen(i).v).norm(), 1e-14 * n * n);
      }
      continue;
    }
    for (Eigen::Index i = 0; i < A.size(); ++i) {
      EXPECT_EQ(ours(i).a, eigen(i).a) << "n " << n;
      for (int l = 0; l < 6; ++l) EXPECT_EQ(ours(i).v(l), eigen(i).v(l)) << "n " << n;
      for (const auto& [x, y] : {std::pair{ours2(i).v, eigen2(i).v}, {ours2(i).d, eigen2(i).d},
                                 {ours2(i).dd, eigen2(i).dd}}) {
        EXPECT_EQ(x.a, y.a) << "n " << n;
        for (int l = 0; l < 6; ++l) EXPECT_EQ(x.v(l), y.v(l)) << "n " << n;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SO2to6, JetDerivatives, ::testing::Values(2, 3, 4, 5, 6));

}  // namespace
}  // namespace riembez
