// The batch SO(3) kernels (riembez/geometry/so3_kernels.hpp) and
// BezierSpline::evaluate_batch: on every ISA this machine has (the AVX2 + FMA
// build and the generic one), the kernels equal the scalar formulas built on
// std::sin, std::cos and std::atan2 to 1e-13, over the whole range their
// callers use (S^3 half angles up to pi/2, rotation vectors up to |theta| = 4),
// and flag what lies outside it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "riembez/core/error.hpp"
#include "riembez/curves/bezier.hpp"
#include "riembez/geometry/so3_kernels.hpp"
#include "riembez/geometry/quaternion.hpp"
#include "riembez/methods/so3_methods.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

using Q = quat::Quaternion<double>;

/// The ISAs to test: generic always, AVX2 where the CPU has it. Restores the
/// default on destruction.
struct IsaGuard {
  so3k::Isa saved = so3k::active_isa();
  ~IsaGuard() { so3k::set_isa(saved); }
};
std::vector<so3k::Isa> isas() {
  std::vector<so3k::Isa> v{so3k::Isa::Generic};
  IsaGuard g;
  if (so3k::set_isa(so3k::Isa::Avx2)) v.push_back(so3k::Isa::Avx2);
  return v;
}

Q random_unit(Rng& rng) {
  Q q{rng.normal(), rng.normal(), rng.normal(), rng.normal()};
  return quat::normalized(q);
}
/// exp of the pure quaternion (0, v), from std::sin and std::cos.
Q exp_ref(const Eigen::Vector3d& v) {
  const double a = v.norm();
  if (a == 0.0) return {1.0, 0.0, 0.0, 0.0};
  const Eigen::Vector3d w = v * (std::sin(a) / a);
  return {std::cos(a), w(0), w(1), w(2)};
}
/// The reference slerp p exp(u log(p* q)) with the short-arc sign choice and
/// std::atan2.
Q slerp_ref(const Q& p, const Q& q, double u) {
  Q r = conj(p) * q;
  if (r.w < 0.0) r = -r;
  const Eigen::Vector3d v = r.vec();
  const double s = v.norm();
  const Eigen::Vector3d h = s == 0.0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(v * (std::atan2(s, r.w) / s));
  return p * exp_ref(u * h);
}
Mat rotation_of(const Q& q) { return quat::to_rotation(quat::normalized(q)); }

TEST(So3Kernels, BezierEqualsTheScalarSlerpDeCasteljauOnEveryIsa) {
  IsaGuard guard;
  for (so3k::Isa isa : isas()) {
    ASSERT_TRUE(so3k::set_isa(isa));
    Rng rng(77);
    double worst = 0.0;
    for (int k = 1; k <= 7; ++k) {
      // 40 segments of degree k; legs with S^3 angles up to just below pi/2
      // (rotation angles up to pi - 2e-6), including tiny ones.
      const int S = 40;
      std::vector<double> ctrl, half;
      std::vector<std::vector<Q>> segs;
      for (int s = 0; s < S; ++s) {
        std::vector<Q> q{random_unit(rng)};
        const double leg = s % 5 == 0 ? 1e-9 * rng.uniform() : (s % 7 == 0 ? 1.5707953 : 1.5707953 * rng.uniform());
        for (int j = 0; j < k; ++j) {
          Eigen::Vector3d axis(rng.normal(), rng.normal(), rng.normal());
          axis.normalize();
          q.push_back(q.back() * exp_ref(leg * axis));
        }
        for (int j = 0; j < k; ++j) ctrl.insert(ctrl.end(), {q[j].w, q[j].x, q[j].y, q[j].z});
        for (int j = 0; j < k; ++j) {
          const Q r = conj(q[j]) * q[j + 1];
          const double sn = r.vec().norm(), a = std::atan2(sn, r.w);
          const Eigen::Vector3d h = sn == 0.0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(r.vec() * (a / sn));
          half.insert(half.end(), {h(0), h(1), h(2), a});
        }
        segs.push_back(q);
      }
      std::vector<std::int32_t> seg;
      std::vector<double> u;
      for (int p = 0; p < 203; ++p) {  // not a multiple of the 4 lanes
        seg.push_back(static_cast<std::int32_t>(rng.uniform() * S) % S);
        u.push_back(p % 11 == 0 ? 1e-12 : (p % 13 == 0 ? 1.0 - 1e-12 : rng.uniform()));
      }
      std::vector<double> out(9 * u.size());
      std::vector<unsigned char> bad(u.size(), 7);
      const std::size_t nbad = so3k::bezier(k, ctrl.data(), half.data(), seg.data(), u.data(), u.size(), out.data(),
                                            bad.data());
      EXPECT_EQ(nbad, 0u);
      for (std::size_t p = 0; p < u.size(); ++p) {
        EXPECT_EQ(bad[p], 0);
        std::vector<Q> level = segs[static_cast<std::size_t>(seg[p])];
        for (std::size_t m = level.size() - 1; m >= 1; --m)
          for (std::size_t j = 0; j < m; ++j) level[j] = slerp_ref(level[j], level[j + 1], u[p]);
        const Mat R = Eigen::Map<const Mat>(out.data() + 9 * p, 3, 3);
        const double d = (R - rotation_of(level[0])).norm();
        worst = std::max(worst, d);
        ASSERT_LE(d, 1e-13) << so3k::isa_name(isa) << " degree " << k << " point " << p << " u " << u[p];
      }
    }
    std::printf("bezier kernel (%s) vs scalar slerp de Casteljau: max |difference|_F = %.2e\n", so3k::isa_name(isa),
                worst);
  }
}

TEST(So3Kernels, BezierFlagsPairsNearTheCutLocus) {
  IsaGuard guard;
  for (so3k::Isa isa : isas()) {
    ASSERT_TRUE(so3k::set_isa(isa));
    // Degree 2, legs of S^3 angle a = pi/2 - 1e-9 (rotations by pi - 2e-9)
    // about z, then about x. At u = 1 the later-level pair is (q1, q2),
    // within 1e-6 rad of the cut locus: flagged. At u = 1/4 the pair turns
    // by 0.75 a about z then 0.25 a about x (w = cos(0.75 a) cos(0.25 a) ~
    // 0.35): not flagged.
    const double a = 0.5 * so::kPi - 1e-9;
    const Q q0{1, 0, 0, 0};
    const Q q1 = exp_ref(Eigen::Vector3d(0, 0, a));
    // q2 = q1 Exp((a, 0, 0)) is not stored: the kernel needs q0, q1 and the
    // half logs only.
    std::vector<double> ctrl;
    for (const Q& c : {q0, q1}) ctrl.insert(ctrl.end(), {c.w, c.x, c.y, c.z});
    const std::vector<double> half{0, 0, a, a, a, 0, 0, a};
    const std::int32_t seg[2] = {0, 0};
    const double u[2] = {1.0, 0.25};
    double out[18];
    unsigned char bad[2];
    so3k::bezier(2, ctrl.data(), half.data(), seg, u, 2, out, bad);
    EXPECT_EQ(bad[0], 1) << so3k::isa_name(isa);
    EXPECT_EQ(bad[1], 0) << so3k::isa_name(isa);
  }
}

TEST(So3Kernels, RotvecEqualsExpOfTheRotationVectorOnEveryIsa) {
  IsaGuard guard;
  for (so3k::Isa isa : isas()) {
    ASSERT_TRUE(so3k::set_isa(isa));
    Rng rng(78);
    std::vector<double> base;
    std::vector<Q> bq;
    for (int s = 0; s < 10; ++s) {
      bq.push_back(random_unit(rng));
      base.insert(base.end(), {bq.back().w, bq.back().x, bq.back().y, bq.back().z});
    }
    std::vector<std::int32_t> seg;
    std::vector<double> theta;
    for (int p = 0; p < 301; ++p) {
      seg.push_back(p % 10);
      Eigen::Vector3d v(rng.normal(), rng.normal(), rng.normal());
      const double len = p % 9 == 0 ? 1e-10 * rng.uniform() : (p % 10 == 3 ? 3.9999999 : (p % 50 == 7 ? 4.0000001 : 4.0 * rng.uniform()));
      v *= len / v.norm();
      theta.insert(theta.end(), {v(0), v(1), v(2)});
    }
    std::vector<double> out(9 * seg.size());
    std::vector<unsigned char> bad(seg.size());
    const std::size_t nbad = so3k::rotvec(base.data(), seg.data(), theta.data(), seg.size(), out.data(), bad.data());
    std::size_t expected_bad = 0;
    double worst = 0.0;
    for (std::size_t p = 0; p < seg.size(); ++p) {
      const Eigen::Vector3d v(theta[3 * p], theta[3 * p + 1], theta[3 * p + 2]);
      const bool far = v.norm() > 4.0;
      expected_bad += far;
      EXPECT_EQ(bad[p], far ? 1 : 0) << p;
      if (far) continue;
      const Mat ref = rotation_of(bq[static_cast<std::size_t>(seg[p])]) * so::exp_skew(so::hat3(v(0), v(1), v(2)));
      const double d = (Eigen::Map<const Mat>(out.data() + 9 * p, 3, 3) - ref).norm();
      worst = std::max(worst, d);
      ASSERT_LE(d, 1e-13) << so3k::isa_name(isa) << " |theta| " << v.norm();
    }
    EXPECT_EQ(nbad, expected_bad);
    EXPECT_GT(expected_bad, 0u);
    std::printf("rotvec kernel (%s) vs Exp: max |difference|_F = %.2e\n", so3k::isa_name(isa), worst);
  }
}

/// A composite SO(3) spline with quadratic ends and cubic inside, as the
/// paper's methods build them.
BezierSpline composite(const ManifoldPtr& M, int S, double leg, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::vector<Mat>> segs;
  Mat start = M->random_point(rng);
  for (int i = 0; i < S; ++i) {
    const int k = (i == 0 || i == S - 1) ? 2 : 3;
    std::vector<Mat> seg{start};
    for (int j = 0; j < k; ++j) seg.push_back(M->exp(seg.back(), M->random_unit_tangent(seg.back(), rng) * leg));
    start = seg.back();
    segs.push_back(seg);
  }
  return BezierSpline(M, -1.0, 0.5, segs);
}

TEST(BezierSpline, EvaluateBatchEqualsPointwiseGenericDeCasteljauOnEveryIsa) {
  IsaGuard guard;
  auto M = make_special_orthogonal(3);
  const BezierSpline c = composite(M, 30, 1.2, 5);
  Rng rng(6);
  std::vector<double> ts;
  for (int i = 0; i <= 30; ++i) ts.push_back(c.knot(i));  // knots: exact end points
  for (int i = 0; i < 700; ++i) ts.push_back(c.t_begin() + (c.t_end() - c.t_begin()) * rng.uniform());  // unsorted
  for (so3k::Isa isa : isas()) {
    ASSERT_TRUE(so3k::set_isa(isa));
    const std::vector<Mat> batch = c.evaluate_batch(ts);
    ASSERT_EQ(batch.size(), ts.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < ts.size(); ++k) {
      const double x = (ts[k] - c.t0()) / c.dt();
      const int i = std::min(c.segment_count() - 1, static_cast<int>(std::floor(x)));
      const Mat ref = de_casteljau(*M, c.control_points(i), x - i);
      const double d = (batch[k] - ref).norm();
      worst = std::max(worst, d);
      ASSERT_LE(d, 1e-13) << so3k::isa_name(isa) << " t " << ts[k];
      EXPECT_EQ((batch[k] - c.evaluate(ts[k])).norm(), 0.0) << "evaluate(t) is the batch at one time";
    }
    for (int i = 0; i <= 30; ++i)
      EXPECT_EQ((batch[static_cast<std::size_t>(i)] - c.control_points(std::min(i, 29))[i == 30 ? 2 : 0]).norm(), 0.0);
    std::printf("evaluate_batch (%s) vs generic de Casteljau: max |difference|_F = %.2e\n", so3k::isa_name(isa), worst);
  }
  EXPECT_THROW((void)c.evaluate_batch(std::vector<double>{0.0, c.t_end() + 1.0}), MethodError);
}

TEST(BezierSpline, EvaluateBatchOnOtherManifoldsIsEvaluate) {
  for (const ManifoldPtr& M : {make_special_orthogonal(4), make_special_orthogonal(2), make_euclidean(3)}) {
    const BezierSpline c = composite(M, 6, 0.7, 8);
    const std::vector<double> ts = {c.t_end(), c.t_begin(), 0.1, 0.3, 1.49};
    const std::vector<Mat> b = c.evaluate_batch(ts);
    for (std::size_t k = 0; k < ts.size(); ++k) EXPECT_EQ((b[k] - c.evaluate(ts[k])).norm(), 0.0) << M->name();
  }
}

}  // namespace
}  // namespace riembez

namespace riembez {
namespace {

TEST(RotationSpline, EvaluateBatchEqualsRiExpThetaOnEveryIsa) {
  IsaGuard guard;
  auto M = make_special_orthogonal(3);
  const std::vector<Mat> R = testing::random_walk(*M, 60, 0.9, 11);
  std::vector<double> t{0.0};
  Rng rng(12);
  for (std::size_t k = 1; k < R.size(); ++k) t.push_back(t.back() + 0.2 + rng.uniform());  // non-uniform
  const so3::RotationSplineCurve c(t, R);
  std::vector<double> ts(t);  // the knots themselves
  for (int k = 0; k < 500; ++k) ts.push_back(t.front() + (t.back() - t.front()) * rng.uniform());
  std::vector<double> sorted(ts);
  std::sort(sorted.begin(), sorted.end());
  for (so3k::Isa isa : isas()) {
    ASSERT_TRUE(so3k::set_isa(isa));
    double worst = 0.0;
    for (const std::vector<double>* times : {&ts, &sorted}) {
      const std::vector<Mat> batch = c.evaluate_batch(*times);
      for (std::size_t k = 0; k < times->size(); ++k) {
        const double x = (*times)[k];
        const auto [i, tau] = knots::locate_piece(t, x, Side::Right);
        const Eigen::Vector3d th = c.segment_rotvec(i, tau);
        const Mat ref = R[static_cast<std::size_t>(i)] * so::exp_skew(so::hat3(th(0), th(1), th(2)));
        const double d = (batch[k] - ref).norm();
        worst = std::max(worst, d);
        ASSERT_LE(d, 1e-13) << so3k::isa_name(isa) << " t " << x;
        EXPECT_EQ((batch[k] - c.evaluate(x)).norm(), 0.0) << "evaluate(t) is the batch at one time";
      }
    }
    std::printf("rotation-spline evaluate_batch (%s) vs R_i Exp(theta): max |difference|_F = %.2e\n",
                so3k::isa_name(isa), worst);
  }
  EXPECT_THROW((void)c.evaluate_batch(std::vector<double>{t.back() + 1.0}), MethodError);
}

}  // namespace
}  // namespace riembez

// ---- derivatives: jet_batch against the generic Taylor2 jet() ----

namespace riembez {
namespace {

/// |a - b|_F relative to max(1, |b|_F).
double rel(const Eigen::Ref<const Mat>& a, const Mat& b) { return (a - b).norm() / std::max(1.0, b.norm()); }

/// Every sample of jet_batch(order) equals jet(t, side) to 1e-12 relative;
/// returns the largest relative difference over the three parts.
double check_jets(const Curve& c, const std::vector<double>& ts, int order, Side side, const char* what) {
  const CurveSamples s = c.evaluate_batch(ts, order, side);
  EXPECT_EQ(s.size(), ts.size());
  EXPECT_EQ(s.velocity.size(), order >= 1 ? s.value.size() : 0u);
  EXPECT_EQ(s.acceleration.size(), order >= 2 ? s.value.size() : 0u);
  double worst = 0.0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const CurveJet j = c.jet(ts[k], side);
    double d = rel(s.value_at(k), j.value);
    if (order >= 1) d = std::max(d, rel(s.velocity_at(k), j.velocity));
    if (order >= 2) d = std::max(d, rel(s.acceleration_at(k), j.acceleration));
    EXPECT_LE(d, 1e-12) << what << " order " << order << " t " << ts[k]
                        << (side == Side::Left ? " left" : " right");
    worst = std::max(worst, d);
  }
  return worst;
}

TEST(Jets, BezierJetBatchEqualsTheGenericJetOnEveryIsaDegreeAndSide) {
  IsaGuard guard;
  auto M = make_special_orthogonal(3);
  Rng rng(21);
  // Segments of every kernel degree 1..7 and one of degree 8 (generic), legs
  // from 1e-9 rad (nearly repeated control points: |v| -> 0 in the kernel's
  // logs) to 1.4 rad, plus a segment with two equal control points.
  std::vector<std::vector<Mat>> segs;
  Mat start = M->random_point(rng);
  const double legs[] = {1e-9, 1e-4, 0.3, 1.0, 1.4};
  for (int i = 0; i < 24; ++i) {
    const int k = 1 + i % 8;
    const double leg = legs[i % 5];
    std::vector<Mat> seg{start};
    for (int j = 0; j < k; ++j) seg.push_back(M->exp(seg.back(), M->random_unit_tangent(seg.back(), rng) * leg));
    if (i == 9) seg[1] = seg[0];  // repeated control point
    start = seg.back();
    segs.push_back(seg);
  }
  const BezierSpline c(M, 0.25, 0.4, segs);
  std::vector<double> ts;
  for (int i = 0; i <= c.segment_count(); ++i) ts.push_back(c.knot(i));  // knots: both sides differ
  for (int i = 0; i < 600; ++i) ts.push_back(c.t_begin() + (c.t_end() - c.t_begin()) * rng.uniform());
  for (so3k::Isa isa : isas()) {
    ASSERT_TRUE(so3k::set_isa(isa));
    double worst = 0.0;
    for (int order = 0; order <= 2; ++order)
      for (Side side : {Side::Left, Side::Right})
        worst = std::max(worst, check_jets(c, ts, order, side, so3k::isa_name(isa)));
    std::printf("Bezier jet_batch (%s) vs generic Taylor2 jet: max relative difference %.2e\n", so3k::isa_name(isa),
                worst);
  }
  // A point is not moved by asking for derivatives: the value at a knot is
  // the stored control point, exactly.
  const CurveSamples s = c.evaluate_batch({c.knot(3)}, 2, Side::Left);
  EXPECT_EQ((s.value_at(0) - c.control_points(3)[0]).norm(), 0.0);
  EXPECT_THROW((void)c.evaluate_batch({c.t_end() + 1.0}, 1), MethodError);
  EXPECT_THROW((void)c.evaluate_batch({c.t_end()}, 3), InputError);
}

TEST(Jets, BezierJetsAtTheKnotsAreOneSided) {
  // A spline with a velocity jump at its middle knot (two geodesics at an
  // angle): the left and right samples there are the two segments' ends.
  auto M = make_special_orthogonal(3);
  const Mat a = Mat::Identity(3, 3);
  const Mat b = so::exp_skew(so::hat3(0.5, 0.0, 0.0));
  const Mat d = b * so::exp_skew(so::hat3(0.0, 0.7, 0.0));
  const BezierSpline c(M, 0.0, 2.0, std::vector<std::vector<Mat>>{{a, b}, {b, d}});
  const CurveSamples l = c.evaluate_batch({2.0}, 1, Side::Left), r = c.evaluate_batch({2.0}, 1, Side::Right);
  double wl[3], wr[3];
  so3_body_rates(l, wl, nullptr);
  so3_body_rates(r, wr, nullptr);
  EXPECT_NEAR(wl[0], 0.25, 1e-14);  // 0.5 rad in 2 time units about x
  EXPECT_NEAR(wl[1], 0.0, 1e-14);
  EXPECT_NEAR(wr[0], 0.0, 1e-14);
  EXPECT_NEAR(wr[1], 0.35, 1e-14);  // 0.7 rad in 2 time units about y (body frame)
}

TEST(Jets, RotationSplineJetBatchEqualsTheGenericJetOnEveryIsa) {
  IsaGuard guard;
  auto M = make_special_orthogonal(3);
  // Steps up to 2.5 rad: some theta beyond the kernel's range of 4 inside a
  // segment (the closed form takes those points).
  const std::vector<Mat> R = testing::random_walk(*M, 40, 1.6, 31);
  std::vector<double> t{0.0};
  Rng rng(32);
  for (std::size_t k = 1; k < R.size(); ++k) t.push_back(t.back() + 0.2 + rng.uniform());
  const so3::RotationSplineCurve c(t, R);
  std::vector<double> ts(t);
  for (int k = 0; k < 500; ++k) ts.push_back(t.front() + (t.back() - t.front()) * rng.uniform());
  for (so3k::Isa isa : isas()) {
    ASSERT_TRUE(so3k::set_isa(isa));
    double worst = 0.0;
    for (int order = 0; order <= 2; ++order)
      for (Side side : {Side::Left, Side::Right})
        worst = std::max(worst, check_jets(c, ts, order, side, so3k::isa_name(isa)));
    std::printf("rotation-spline jet_batch (%s) vs generic Taylor2 jet: max relative difference %.2e\n",
                so3k::isa_name(isa), worst);
  }
  // The body rates from the samples are the curve's own angular_rate and
  // angular_acceleration (scipy's convention, held to scipy in
  // test_rotation_spline_scipy.cpp).
  const CurveSamples s = c.evaluate_batch(ts, 2);
  std::vector<double> w(3 * ts.size()), a(3 * ts.size());
  so3_body_rates(s, w.data(), a.data());
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const Eigen::Vector3d wr = c.angular_rate(ts[k]), ar = c.angular_acceleration(ts[k]);
    EXPECT_LE((Eigen::Vector3d(w[3 * k], w[3 * k + 1], w[3 * k + 2]) - wr).norm(), 1e-12 * std::max(1.0, wr.norm()));
    EXPECT_LE((Eigen::Vector3d(a[3 * k], a[3 * k + 1], a[3 * k + 2]) - ar).norm(), 1e-12 * std::max(1.0, ar.norm()));
  }
}

TEST(Jets, SoNJetBatchEqualsTheGenericJet) {
  // SO(4..8): BezierSpline's jet_batch takes the fixed-size jets
  // (tests/test_so_n_jets.cpp holds them to the generic path in detail).
  for (int n = 4; n <= 8; n += 2) {
    const BezierSpline c = composite(make_special_orthogonal(n), 6, 0.7, 40 + static_cast<std::uint64_t>(n));
    std::vector<double> ts;
    for (int i = 0; i <= 6; ++i) ts.push_back(c.knot(i));
    for (int i = 0; i < 20; ++i) ts.push_back(c.t_begin() + (c.t_end() - c.t_begin()) * (i + 0.37) / 20.0);
    for (int order = 1; order <= 2; ++order)
      for (Side side : {Side::Left, Side::Right}) check_jets(c, ts, order, side, "SO(n)");
  }
}

TEST(Jets, DefaultJetBatchIsTheJetOnOtherSpaces) {
  for (const ManifoldPtr& M : {make_euclidean(3), make_manifold("S^2"), make_manifold("SPD(3)")}) {
    const BezierSpline c = composite(M, 5, 0.6, 41);
    std::vector<double> ts;
    for (int i = 0; i <= 5; ++i) ts.push_back(c.knot(i));
    ts.push_back(0.123);
    for (int order = 0; order <= 2; ++order)
      for (Side side : {Side::Left, Side::Right}) {
        const CurveSamples s = c.evaluate_batch(ts, order, side);
        for (std::size_t k = 0; k < ts.size(); ++k) {
          const CurveJet j = c.jet(ts[k], side);
          EXPECT_LE(rel(s.value_at(k), j.value), 1e-14) << M->name();
          if (order >= 1) {
            EXPECT_EQ((s.velocity_at(k) - j.velocity).norm(), 0.0) << M->name();
          }
          if (order >= 2) {
            EXPECT_EQ((s.acceleration_at(k) - j.acceleration).norm(), 0.0) << M->name();
          }
        }
      }
  }
}

}  // namespace
}  // namespace riembez

namespace riembez {
namespace {

TEST(Jets, ShoemakeAndSquadBatchesEqualTheirScalarPathsOnEveryIsa) {
  IsaGuard guard;
  // Steps up to 2.6 rad: some control quaternions more than pi/2 apart on
  // S^3, where the kernel declines (the scalar slerp takes the long arc).
  // Uniform knots, and non-uniform ones (steps from 0.02 to 3, a gap of 8):
  // there the kernel differentiates in u and the curve scales each point.
  Rng trng(53);
  std::vector<double> irregular{-1.0};
  for (int k = 0; k < 40; ++k)
    irregular.push_back(irregular.back() + (k == 17 ? 8.0 : 0.02 * std::pow(150.0, trng.uniform())));
  for (double sigma : {0.3, 1.9}) {
    for (bool uniform : {true, false}) {
      InterpolationProblem p;
      p.manifold = make_special_orthogonal(3);
      p.points = testing::random_walk(*p.manifold, 40, sigma, 51);
      p.t0 = -1.0;
      p.dt = 0.3;
      if (!uniform) p.times = irregular;
      for (const char* name : {"shoemake", "squad"}) {
        const Solution s = MethodRegistry::builtin().get(name).solve(p);
        const Curve& c = *s.curve;
        Rng rng(52);
        std::vector<double> ts;
        for (int i = 0; i <= 40; ++i) ts.push_back(p.time(i));
        for (int i = 0; i < 400; ++i) ts.push_back(c.t_begin() + (c.t_end() - c.t_begin()) * rng.uniform());
        for (so3k::Isa isa : isas()) {
          ASSERT_TRUE(so3k::set_isa(isa));
          double worst = 0.0;
          for (int order = 0; order <= 2; ++order)
            for (Side side : {Side::Left, Side::Right}) worst = std::max(worst, check_jets(c, ts, order, side, name));
          const std::vector<Mat> values = c.evaluate_batch(ts);
          for (std::size_t k = 0; k < ts.size(); ++k)
            EXPECT_LE(rel(values[k], c.evaluate(ts[k])), 1e-13) << name << " t " << ts[k];
          std::printf("%s (sigma %.1f, %s knots) batch (%s) vs scalar path: max relative difference %.2e\n", name,
                      sigma, uniform ? "uniform" : "non-uniform", so3k::isa_name(isa), worst);
        }
      }
    }
  }
}

}  // namespace
}  // namespace riembez
