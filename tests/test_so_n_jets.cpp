// The fast exact jets of geodesic Bezier segments on SO(n), 4 <= n <= 8
// (lib/src/curves/bezier_so_n.hpp), against
//  - the generic path, BezierSpline::jet (the de Casteljau on Taylor2
//    matrices through the scalar-generic log and exp), to 1e-12 relative:
//    |fast - generic|_F <= 1e-12 max(1, |generic|_F), for degrees 1..5,
//    leg angles from 1e-8 rad to within 0.35 rad of pi, u including 0 and 1,
//    several dt, multi-segment curves;
//  - central differences (Richardson-extrapolated) of the double de Casteljau
//    in the same normal coordinates xi(s) = c log(c^T gamma(t + s)), an
//    independent check of the definition (loose tolerance);
// closer to the cut locus against its own reversal symmetry and one-sided
// differences; and its hand-over to the generic path within 1e-6 rad of it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "curves/bezier_so_n.hpp"
#include "riembez/core/random.hpp"
#include "riembez/curves/bezier.hpp"
#include "riembez/geometry/manifold.hpp"
#include "riembez/geometry/so_n.hpp"
#include "rotation_support.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

using detail::SoNBezierJets;

/// rotation_support.hpp's structured rotations: the legs of the test segments.
const auto& random_leg = testing::structured_rotation;

/// A Bezier segment of degree k whose legs b_j^T b_{j+1} are random_leg's.
std::vector<Mat> random_segment(const Manifold& M, Rng& rng, int k, double angle, const Mat& start) {
  std::vector<Mat> seg{start};
  for (int j = 0; j < k; ++j) {
    const int r = static_cast<int>(rng.uniform() * 8.0);  // kinds 1, 2, 3 for one leg in 8 each
    seg.push_back(seg.back() * random_leg(M, rng, angle, r >= 4 && r <= 6 ? r - 3 : 0));
  }
  return seg;
}

/// The control points in BezierSpline's layout (shared end points once).
struct Flat {
  std::vector<double> points;
  std::vector<std::size_t> offset{0};
};
Flat flatten(const std::vector<std::vector<Mat>>& segments) {
  Flat f;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    for (std::size_t j = i > 0 ? 1 : 0; j < segments[i].size(); ++j)
      f.points.insert(f.points.end(), segments[i][j].data(), segments[i][j].data() + segments[i][j].size());
    f.offset.push_back(f.offset.back() + segments[i].size() - 1);
  }
  return f;
}

struct FastJet {
  bool ok = false;
  CurveJet jet;
};
FastJet fast_jet(const SoNBezierJets& fast, int n, int i, double u, double dudt) {
  FastJet f;
  f.jet = {Mat(n, n), Mat(n, n), Mat(n, n)};
  f.ok = fast.jet(i, u, dudt, 2, f.jet.value.data(), f.jet.velocity.data(), f.jet.acceleration.data());
  return f;
}

double relative(const Mat& fast, const Mat& generic) {
  return (fast - generic).norm() / std::max(1.0, generic.norm());
}

const std::vector<double> kFixedU = {0.0, 1e-9, 0.013, 0.25, 0.5, 0.77, 1.0 - 1e-9, 1.0};

/// Every n, degrees 1..5, leg angles 1e-8 .. pi - 0.35 (closer to pi the
/// generic path is not accurate to 1e-12 at the segment ends, see the test
/// near the cut locus): the fast jet equals the generic one to 1e-12
/// relative, and it is never refused there.
TEST(SoNJets, EqualTheGenericTaylor2JetsToOneInATrillion) {
  const std::vector<double> angles = {1e-8, 1e-5, 0.01, 0.2, 0.7, 1.5, 2.3, so::kPi - 0.35};
  // dt scales velocity by 1/dt and acceleration by 1/dt^2, and with them the
  // rounding floor of both paths: an acceleration is a cancellation of terms
  // ~|velocity|^2 (nearly geodesic segments have ~0), so under the absolute
  // part of max(1, |.|) both paths drift apart by ~eps |velocity|^2 ~ 1e-12
  // at dt = 0.1 with fast legs; these dt keep that floor well below 1e-12.
  const std::vector<double> dts = {1.0, 0.5, 2.5};
  double worst[3] = {0.0, 0.0, 0.0};
  int compared = 0;
  for (int n = 4; n <= 8; ++n) {
    const ManifoldPtr M = make_special_orthogonal(n);
    Rng rng(1000 + static_cast<std::uint64_t>(n));
    for (std::size_t a = 0; a < angles.size(); ++a)
      for (int trial = 0; trial < 10; ++trial) {
        const int degree = 1 + trial % 5;
        const double dt = dts[(a + static_cast<std::size_t>(trial)) % dts.size()];
        const std::vector<Mat> seg = random_segment(*M, rng, degree, angles[a], M->random_point(rng));
        const BezierSpline curve(M, -0.5, dt, {seg});
        const Flat flat = flatten({seg});
        const auto fast = SoNBezierJets::make(n, flat.points, flat.offset);
        ASSERT_NE(fast, nullptr);
        std::vector<double> us = kFixedU;
        for (int r = 0; r < 2; ++r) us.push_back(rng.uniform());
        for (double u0 : us) {
          const double t = curve.t0() + u0 * dt;
          const Side side = u0 == 1.0 ? Side::Left : Side::Right;
          const auto [i, u] = knots::locate_uniform(curve.t0(), dt, 1, t, side, "test");
          const CurveJet g = curve.jet(t, side);
          const FastJet f = fast_jet(*fast, n, i, u, 1.0 / dt);
          ASSERT_TRUE(f.ok) << "n " << n << " degree " << degree << " angle " << angles[a] << " u " << u;
          const double e[3] = {relative(f.jet.value, g.value), relative(f.jet.velocity, g.velocity),
                               relative(f.jet.acceleration, g.acceleration)};
          for (int o = 0; o < 3; ++o) {
            worst[o] = std::max(worst[o], e[o]);
            EXPECT_LE(e[o], 1e-12) << "order " << o << ", n " << n << ", degree " << degree << ", leg angle "
                                   << angles[a] << ", u " << u << ", dt " << dt;
          }
          ++compared;
        }
      }
  }
  std::printf("fast vs generic SO(n) jets, %d points: max relative difference value %.2e, velocity %.2e, "
              "acceleration %.2e\n",
              compared, worst[0], worst[1], worst[2]);
}

/// Composite curves: segment i's control points are found through the
/// offsets (shared end points stored once), at interior points and at both
/// sides of every knot.
TEST(SoNJets, FindEachSegmentOfACompositeCurve) {
  for (int n : {4, 7}) {
    const ManifoldPtr M = make_special_orthogonal(n);
    Rng rng(77 + static_cast<std::uint64_t>(n));
    std::vector<std::vector<Mat>> segs;
    Mat start = M->random_point(rng);
    for (int degree : {2, 3, 1, 5, 3}) {
      segs.push_back(random_segment(*M, rng, degree, 0.6, start));
      start = segs.back().back();
    }
    const double dt = 0.25;
    const BezierSpline curve(M, 2.0, dt, segs);
    const Flat flat = flatten(segs);
    const auto fast = SoNBezierJets::make(n, flat.points, flat.offset);
    ASSERT_NE(fast, nullptr);
    for (int k = 0; k <= 4 * curve.segment_count(); ++k) {
      const double t = curve.t0() + 0.25 * k * dt;
      for (Side side : {Side::Left, Side::Right}) {
        const auto [i, u] = knots::locate_uniform(curve.t0(), dt, curve.segment_count(), t, side, "test");
        const CurveJet g = curve.jet(t, side);
        const FastJet f = fast_jet(*fast, n, i, u, 1.0 / dt);
        ASSERT_TRUE(f.ok);
        EXPECT_LE(relative(f.jet.value, g.value), 1e-12) << "segment " << i << " u " << u;
        EXPECT_LE(relative(f.jet.velocity, g.velocity), 1e-12) << "segment " << i << " u " << u;
        EXPECT_LE(relative(f.jet.acceleration, g.acceleration), 1e-12) << "segment " << i << " u " << u;
      }
    }
  }
}

/// xi(s) = c log(c^T gamma(t + s)) from the double de Casteljau (an
/// analytic function of u, so also just outside [0, 1]).
Mat normal_coordinates(const Manifold& M, const std::vector<Mat>& seg, const Mat& c, double u) {
  return M.log(c, de_casteljau(M, seg, u));
}

/// Velocity and acceleration are the first two derivatives of xi: central
/// differences with one Richardson step (error O(h^4)), h = 2e-3 in u.
TEST(SoNJets, VelocityAndAccelerationAreTheDerivativesOfTheNormalCoordinates) {
  double worst_v = 0.0, worst_a = 0.0;
  for (int n = 4; n <= 8; ++n) {
    const ManifoldPtr M = make_special_orthogonal(n);
    Rng rng(31 + static_cast<std::uint64_t>(n));
    for (double angle : {1e-3, 0.3, 1.2, 2.6})
      for (int degree = 1; degree <= 5; ++degree) {
        const std::vector<Mat> seg = random_segment(*M, rng, degree, angle, M->random_point(rng));
        const Flat flat = flatten({seg});
        const auto fast = SoNBezierJets::make(n, flat.points, flat.offset);
        const double dt = degree % 2 ? 0.5 : 2.0, dudt = 1.0 / dt;
        for (double u : {0.0, 0.37, 1.0}) {
          const FastJet f = fast_jet(*fast, n, 0, u, dudt);
          ASSERT_TRUE(f.ok);
          const Mat& c = f.jet.value;
          auto xi = [&](double h) { return normal_coordinates(*M, seg, c, u + h); };
          auto first = [&](double h) { return Mat((xi(h) - xi(-h)) / (2.0 * h)); };
          auto second = [&](double h) { return Mat((xi(h) - 2.0 * xi(0.0) + xi(-h)) / (h * h)); };
          const double h = 2e-3;
          const Mat v = (4.0 * first(h / 2) - first(h)) / 3.0 * dudt;
          const Mat a = (4.0 * second(h / 2) - second(h)) / 3.0 * (dudt * dudt);
          const double ev = relative(f.jet.velocity, v), ea = relative(f.jet.acceleration, a);
          worst_v = std::max(worst_v, ev);
          worst_a = std::max(worst_a, ea);
          EXPECT_LE(ev, 1e-7) << "n " << n << " degree " << degree << " angle " << angle << " u " << u;
          EXPECT_LE(ea, 1e-6) << "n " << n << " degree " << degree << " angle " << angle << " u " << u;
          // the jet's value is the de Casteljau point itself
          EXPECT_LE((c - de_casteljau(*M, seg, u)).norm(), 1e-13);
        }
      }
  }
  std::printf("fast SO(n) jets vs central differences: max relative difference velocity %.2e, acceleration %.2e\n",
              worst_v, worst_a);
}

/// Near the cut locus (legs rotating a plane by pi - gap) the jets are
/// ill-conditioned: with kappa = pi / gap the log's condition number, its
/// second derivative carries kappa^2, and perturbing the control points by
/// 1e-15 moves the jets at the segment ends by ~1e-16 kappa^2 relative (for
/// any algorithm; measured on this one). And the generic path is no
/// reference at the ends: its Taylor2 log (inverse scaling and squaring)
/// loses derivative accuracy there, ~1e-12 at gap 0.15 and ~1e-9 at gap 0.01
/// in the acceleration (its own reversal asymmetry shows that). So the fast
/// path is held to
///  - the reversal symmetry beta(u; b_0..b_k) = beta(1 - u; b_k..b_0) (value
///    and acceleration equal, velocity opposite), to max(1e-12, 1e-15 kappa^2)
///    relative;
///  - the generic path at interior u, to 1e-12 kappa;
///  - one-sided differences (inside [0, 1]: beyond it the pairs pass the cut
///    locus) at the ends, at gap 0.15 (closer, the double de Casteljau they
///    difference has rounding ~kappa eps, too much for h ~ gap / 300).
TEST(SoNJets, NearTheCutLocusAreSymmetricAndAgreeUpToTheConditionOfTheLog) {
  double worst_symmetry = 0.0;  // relative difference / kappa^2
  for (int n : {4, 5, 8}) {
    const ManifoldPtr M = make_special_orthogonal(n);
    Rng rng(5 + static_cast<std::uint64_t>(n));
    for (double gap : {0.15, 1e-2, 1e-3, 1e-5})
      for (int degree : {1, 2, 3, 4}) {
        std::vector<Mat> seg{M->random_point(rng)};
        for (int j = 0; j < degree; ++j) seg.push_back(seg.back() * random_leg(*M, rng, so::kPi - gap, j % 3));
        const std::vector<Mat> rev(seg.rbegin(), seg.rend());
        const double dt = 0.5, dudt = 1.0 / dt;
        const BezierSpline curve(M, 0.0, dt, {seg});
        const Flat flat = flatten({seg}), flat_rev = flatten({rev});
        const auto fast = SoNBezierJets::make(n, flat.points, flat.offset);
        const auto fast_rev = SoNBezierJets::make(n, flat_rev.points, flat_rev.offset);
        for (double u : {0.0, 0.3, 0.5, 1.0}) {
          const FastJet f = fast_jet(*fast, n, 0, u, dudt), r = fast_jet(*fast_rev, n, 0, 1.0 - u, dudt);
          ASSERT_TRUE(f.ok && r.ok) << "gap " << gap;
          const std::string where = "n " + std::to_string(n) + " gap " + std::to_string(gap) + " degree " +
                                    std::to_string(degree) + " u " + std::to_string(u);
          const double kappa = so::kPi / gap, symmetry_tol = std::max(1e-12, 1e-15 * kappa * kappa);
          const double sym[3] = {relative(f.jet.value, r.jet.value), relative(f.jet.velocity, Mat(-r.jet.velocity)),
                                 relative(f.jet.acceleration, r.jet.acceleration)};
          for (int o = 0; o < 3; ++o) {
            EXPECT_LE(sym[o], symmetry_tol) << "order " << o << ", " << where;
            worst_symmetry = std::max(worst_symmetry, sym[o] / (kappa * kappa));
          }
          if (u > 0.0 && u < 1.0) {
            const CurveJet g = curve.jet(u * dt, Side::Right);
            const double tol = 1e-12 * kappa;
            EXPECT_LE(relative(f.jet.value, g.value), tol) << where;
            EXPECT_LE(relative(f.jet.velocity, g.velocity), tol) << where;
            EXPECT_LE(relative(f.jet.acceleration, g.acceleration), tol) << where;
            continue;
          }
          // one-sided: f'(0) ~ (-3 f(0) + 4 f(h) - f(2h)) / (2h) and
          // f''(0) ~ (2 f(0) - 5 f(h) + 4 f(2h) - f(3h)) / h^2, both O(h^2),
          // with one Richardson step, h < 0 at u = 1; the jet varies on a
          // scale ~gap in u there, so h = gap / 300
          if (gap < 0.1) continue;
          const Mat& c = f.jet.value;
          const double sign = u == 0.0 ? 1.0 : -1.0;
          auto xi = [&](double h) { return normal_coordinates(*M, seg, c, u + sign * h); };
          auto first = [&](double h) { return Mat((-3.0 * xi(0.0) + 4.0 * xi(h) - xi(2.0 * h)) / (2.0 * h) * sign); };
          auto second = [&](double h) {
            return Mat((2.0 * xi(0.0) - 5.0 * xi(h) + 4.0 * xi(2.0 * h) - xi(3.0 * h)) / (h * h));
          };
          const double h = gap / 300.0;
          const Mat v = (4.0 * first(h / 2) - first(h)) / 3.0 * dudt;
          const Mat a = (4.0 * second(h / 2) - second(h)) / 3.0 * (dudt * dudt);
          EXPECT_LE(relative(f.jet.velocity, v), 1e-5) << where;
          EXPECT_LE(relative(f.jet.acceleration, a), 1e-4) << where;
        }
      }
  }
  std::printf("near the cut locus: max reversal asymmetry of the fast jets / kappa^2 = %.2e\n", worst_symmetry);
}

/// A leg rotating a plane by pi - 1e-9 is refused (the caller then uses the
/// generic path), also when it is not the first leg, and only on that
/// segment; n outside 4..8 has no fast path. (Later de Casteljau levels never
/// rotate by more than the largest leg: each level's pairs are geodesic
/// interpolations of the previous level's, and the largest rotation angle is
/// a bi-invariant distance that grows linearly along geodesics, so the
/// triangle inequality bounds it; the legs are where refusals happen.)
TEST(SoNJets, RefuseALegWithinAMicroradianOfTheCutLocus) {
  for (int n = 4; n <= 8; ++n) {
    const ManifoldPtr M = make_special_orthogonal(n);
    Rng rng(9 + static_cast<std::uint64_t>(n));
    const Mat A = M->random_point(rng);
    const Mat B = A * random_leg(*M, rng, so::kPi - 1e-9, 2);
    const Mat C = B * random_leg(*M, rng, 0.5, 0);
    const Flat flat = flatten({{A, C}, {C, A, B}, {B, C}});
    const auto fast = SoNBezierJets::make(n, flat.points, flat.offset);
    ASSERT_NE(fast, nullptr);
    Mat v(n, n), w(n, n), a(n, n);
    EXPECT_TRUE(fast->jet(0, 0.5, 1.0, 2, v.data(), w.data(), a.data()));
    for (double u : {0.0, 0.5, 1.0}) EXPECT_FALSE(fast->jet(1, u, 1.0, 2, v.data(), w.data(), a.data())) << "u " << u;
    EXPECT_TRUE(fast->jet(2, 0.5, 1.0, 2, v.data(), w.data(), a.data()));
  }
  const std::vector<double> p3(9 * 2, 0.0);
  EXPECT_EQ(SoNBezierJets::make(3, p3, {0, 1}), nullptr);
  const std::vector<double> p9(81 * 2, 0.0);
  EXPECT_EQ(SoNBezierJets::make(9, p9, {0, 1}), nullptr);
}

/// Orders 0 and 1 write the same value and velocity as order 2 and leave
/// the outputs they are not asked for alone (they may be null).
TEST(SoNJets, LowerOrdersAgreeWithOrderTwo) {
  const ManifoldPtr M = make_special_orthogonal(6);
  Rng rng(123);
  const std::vector<Mat> seg = random_segment(*M, rng, 4, 1.0, M->random_point(rng));
  const Flat flat = flatten({seg});
  const auto fast = SoNBezierJets::make(6, flat.points, flat.offset);
  Mat v2(6, 6), w2(6, 6), a2(6, 6), v1(6, 6), w1(6, 6), v0(6, 6);
  ASSERT_TRUE(fast->jet(0, 0.4, 2.0, 2, v2.data(), w2.data(), a2.data()));
  ASSERT_TRUE(fast->jet(0, 0.4, 2.0, 1, v1.data(), w1.data(), nullptr));
  ASSERT_TRUE(fast->jet(0, 0.4, 2.0, 0, v0.data(), nullptr, nullptr));
  EXPECT_EQ((v1 - v2).norm(), 0.0);
  EXPECT_EQ((v0 - v2).norm(), 0.0);
  EXPECT_EQ((w1 - w2).norm(), 0.0);
}

}  // namespace
}  // namespace riembez
