// Geodesic de Casteljau Bezier curves and the composite BezierSpline:
// known answers (control points on one geodesic), end velocities
// k Log_{b0}(b1), exact Taylor2 derivatives against finite differences, and
// the flat reductions (SO(2), R^m) to the Euclidean Bernstein formulas.
#include <cmath>

#include "riembez/geometry/so_n.hpp"
#include "riembez/core/error.hpp"
#include "riembez/curves/bezier.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

double binom(int k, int j) {
  double b = 1;
  for (int i = 1; i <= j; ++i) b = b * (k - j + i) / i;
  return b;
}
/// Bernstein value and first two derivatives (in u) of scalar coefficients.
std::array<double, 3> bernstein(const std::vector<double>& c, double u) {
  const int k = static_cast<int>(c.size()) - 1;
  auto B = [&](const std::vector<double>& cc, int deg) {
    double s = 0;
    for (int j = 0; j <= deg; ++j) s += cc[j] * binom(deg, j) * std::pow(u, j) * std::pow(1 - u, deg - j);
    return s;
  };
  std::vector<double> d1, d2;
  for (int j = 0; j < k; ++j) d1.push_back(k * (c[j + 1] - c[j]));
  for (int j = 0; j + 1 < k; ++j) d2.push_back((k - 1) * (d1[j + 1] - d1[j]));
  return {B(c, k), k >= 1 ? B(d1, k - 1) : 0.0, k >= 2 ? B(d2, k - 2) : 0.0};
}

class BezierOnManifolds : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { M = make_manifold(GetParam()); }
  ManifoldPtr M;
};

TEST_P(BezierOnManifolds, ControlPointsOnAGeodesicGiveThatGeodesicWithZeroAcceleration) {
  Rng rng(41);
  for (int degree = 1; degree <= 5; ++degree) {
    const Mat p = M->random_point(rng);
    const Mat v = M->random_unit_tangent(p, rng) * 2.0;
    std::vector<Mat> ctrl;
    for (int j = 0; j <= degree; ++j) ctrl.push_back(M->exp(p, v * (static_cast<double>(j) / degree)));
    const double t0 = 1.0, dt = 4.0;
    BezierSpline curve(M, t0, dt, {ctrl});
    for (double u : {0.0, 0.2, 0.5, 0.77, 1.0}) {
      EXPECT_MAT_NEAR(curve.evaluate(t0 + dt * u), M->exp(p, v * u), 1e-12 * M->rows()) << "degree " << degree;
      const CurveJet j = curve.jet(t0 + dt * u, Side::Right);
      EXPECT_LE(j.acceleration.norm(), 1e-11) << "degree " << degree << " u " << u;
      EXPECT_NEAR(M->norm(j.value, j.velocity), 2.0 / dt, 1e-12);
    }
  }
}

TEST_P(BezierOnManifolds, EndVelocitiesAreDegreeTimesLog) {
  Rng rng(42);
  for (int degree = 1; degree <= 4; ++degree) {
    std::vector<Mat> ctrl = testing::random_walk(*M, degree, 0.8, 100 + degree);
    const double dt = 2.5;
    BezierSpline curve(M, 0.0, dt, {ctrl});
    const CurveJet a = curve.jet(0.0, Side::Right);
    const CurveJet b = curve.jet(dt, Side::Left);
    EXPECT_MAT_NEAR(a.velocity, M->log(ctrl[0], ctrl[1]) * (degree / dt), 1e-12);
    EXPECT_MAT_NEAR(b.velocity, M->log(ctrl[degree], ctrl[degree - 1]) * (-degree / dt), 1e-12);
  }
}

TEST_P(BezierOnManifolds, JetsMatchFiniteDifferencesInNormalCoordinates) {
  Rng rng(43);
  std::vector<Mat> ctrl = testing::random_walk(*M, 3, 0.9, 7);
  const double dt = 0.5;
  BezierSpline curve(M, -1.0, dt, {ctrl});
  for (double u : {0.13, 0.5, 0.81}) {
    const double t = -1.0 + dt * u;
    const CurveJet j = curve.jet(t, Side::Right);
    // Steps balancing truncation (h^2/6 times a third derivative ~ dt^-3)
    // against rounding.
    const double h1 = 1e-5, h2 = 2e-4;
    auto xi = [&](double s) { return M->log(j.value, curve.evaluate(t + s)); };
    const Mat fd1 = (xi(h1) - xi(-h1)) / (2 * h1);
    const Mat fd2 = (xi(h2) - 2 * xi(0) + xi(-h2)) / (h2 * h2);
    EXPECT_MAT_NEAR(j.value, curve.evaluate(t), 1e-14);
    EXPECT_MAT_NEAR(j.velocity, fd1, 1e-7);
    EXPECT_MAT_NEAR(j.acceleration, fd2, 1e-5);
  }
}

INSTANTIATE_TEST_SUITE_P(Manifolds, BezierOnManifolds,
                         ::testing::Values("SO(2)", "SO(3)", "SO(4)", "SO(5)", "R^1", "R^3"),
                         [](const auto& info) {
                           std::string s;
                           for (char c : info.param)
                             if (std::isalnum(static_cast<unsigned char>(c))) s += c;
                           return s;
                         });

Mat rot2(double a) {
  Mat R(2, 2);
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return R;
}

TEST(BezierFlat, SO2EqualsBernsteinOnAnglesWithDerivatives) {
  auto M = make_special_orthogonal(2);
  Rng rng(44);
  for (int degree = 1; degree <= 5; ++degree) {
    std::vector<double> ang;
    std::vector<Mat> ctrl;
    double a = 0.3;
    for (int j = 0; j <= degree; ++j) {
      ang.push_back(a);
      ctrl.push_back(rot2(a));
      a += 1.2 * (rng.uniform() - 0.5);
    }
    const double dt = 3.0;
    BezierSpline curve(M, 2.0, dt, {ctrl});
    for (double u : {0.0, 0.1, 0.45, 0.9, 1.0}) {
      const auto b = bernstein(ang, u);
      EXPECT_MAT_NEAR(curve.evaluate(2.0 + dt * u), rot2(b[0]), 1e-12);
      const CurveJet j = curve.jet(2.0 + dt * u, u == 1.0 ? Side::Left : Side::Right);
      // In so(2), the angle rate is the (1,0) entry of c^T xi'.
      EXPECT_NEAR((j.value.transpose() * j.velocity)(1, 0), b[1] / dt, 1e-12);
      EXPECT_NEAR((j.value.transpose() * j.acceleration)(1, 0), b[2] / (dt * dt), 1e-12);
    }
  }
}

TEST(BezierFlat, RmEqualsBernsteinWithDerivatives) {
  auto M = make_euclidean(3);
  Rng rng(45);
  for (int degree = 1; degree <= 5; ++degree) {
    std::vector<Mat> ctrl;
    for (int j = 0; j <= degree; ++j) ctrl.push_back(M->random_point(rng));
    BezierSpline curve(M, 0.0, 1.0, {ctrl});
    for (double u : {0.0, 0.3, 0.6, 1.0}) {
      const CurveJet j = curve.jet(u, u == 1.0 ? Side::Left : Side::Right);
      for (int c = 0; c < 3; ++c) {
        std::vector<double> coef;
        for (const Mat& p : ctrl) coef.push_back(p(c, 0));
        const auto b = bernstein(coef, u);
        EXPECT_NEAR(curve.evaluate(u)(c, 0), b[0], 1e-12);
        EXPECT_NEAR(j.velocity(c, 0), b[1], 1e-12);
        EXPECT_NEAR(j.acceleration(c, 0), b[2], 1e-12);
      }
    }
  }
}

TEST(BezierSpline, KnotSidesPickTheRightSegment) {
  auto M = make_euclidean(1);
  auto pt = [](double x) { return Mat::Constant(1, 1, x); };
  // Two linear segments with slopes 1 and 3 (per unit local parameter).
  BezierSpline curve(M, 10.0, 2.0, {{pt(0), pt(1)}, {pt(1), pt(4)}});
  EXPECT_NEAR(curve.jet(12.0, Side::Left).velocity(0, 0), 0.5, 1e-15);
  EXPECT_NEAR(curve.jet(12.0, Side::Right).velocity(0, 0), 1.5, 1e-15);
  EXPECT_NEAR(curve.evaluate(14.0)(0, 0), 4.0, 1e-15);
  EXPECT_NEAR(curve.evaluate(11.0)(0, 0), 0.5, 1e-15);
  EXPECT_THROW(curve.evaluate(14.5), MethodError);
  EXPECT_THROW(curve.evaluate(9.0), MethodError);
  EXPECT_THROW(BezierSpline(M, 0.0, 1.0, {{pt(0), pt(1)}, {pt(2), pt(4)}}), MethodError);
  EXPECT_THROW(BezierSpline(M, 0.0, 0.0, {{pt(0), pt(1)}}), MethodError);
  const std::vector<double> b = curve.breakpoints();
  ASSERT_EQ(b.size(), 3u);
  EXPECT_DOUBLE_EQ(b[1], 12.0);
}

}  // namespace
}  // namespace riembez

namespace riembez {
namespace {

// The fast SO(3) path of BezierSpline::evaluate (quaternions, precomputed
// first-level logs) is the generic geodesic de Casteljau to 1e-13, at any
// degree and at leg angles up to 3 rad; near the cut locus it hands over to
// the generic path (which then decides: here a CutLocusError).
TEST(BezierSpline, FastSO3PathEqualsTheGenericDeCasteljau) {
  auto M = make_special_orthogonal(3);
  Rng rng(4242);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const int degree = 1 + trial % 4;
    const double leg = 0.05 + 2.95 * rng.uniform();  // rotation angle of each leg (rad)
    std::vector<Mat> seg{M->random_point(rng)};
    for (int j = 0; j < degree; ++j) {
      const Mat v = M->random_unit_tangent(seg.back(), rng) * (leg * std::sqrt(2.0));  // |v|_F = sqrt 2 angle
      seg.push_back(M->exp(seg.back(), v));
    }
    const BezierSpline c(M, 0.0, 1.0, {seg});
    for (double u : {0.013, 0.25, 0.5, 0.77, 0.999}) {
      Mat generic;
      try {
        generic = de_casteljau(*M, seg, u);
      } catch (const CutLocusError&) {
        EXPECT_THROW((void)c.evaluate(u), CutLocusError);
        continue;
      }
      const double d = (c.evaluate(u) - generic).norm();
      worst = std::max(worst, d);
      EXPECT_LE(d, 1e-13) << "degree " << degree << " leg " << leg << " u " << u;
    }
  }
  std::printf("fast SO(3) evaluate vs generic de Casteljau: max |difference|_F = %.2e\n", worst);
  // a leg exactly at angle pi: the generic path's answer (an error), not a guess
  const Mat A = Mat::Identity(3, 3);
  const Mat B = so::exp_skew(so::hat3(0.0, 0.0, so::kPi));
  const BezierSpline c(M, 0.0, 1.0, {{A, B}});
  EXPECT_THROW((void)c.evaluate(0.5), CutLocusError);
}

}  // namespace
}  // namespace riembez
