// The paper's methods on SO(n) and R^m: sa-c1 (Algorithm 1), sa-c2-printed
// and sa-c2 (Algorithm 2 as printed and as corrected in ERRATA 11).
//  - flat reductions: on SO(2) (angles) and R^m they equal the Euclidean
//    section-2 constructions of flat_paper to 1e-12;
//  - sa-c2-printed shows the flat-space failure of ERRATA 11;
//  - on SO(3..6) sa-c1 interpolates to 1e-12 and is C1 to 1e-9;
//  - the C2 defects of sa-c2 and sa-c2-printed on SO(3) are measured and
//    printed knot by knot (not asserted to a hoped-for value).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gmock/gmock.h>

#include "riembez/geometry/so_n.hpp"
#include "riembez/core/error.hpp"
#include "riembez/curves/bezier.hpp"
#include "riembez/methods/flat_paper.hpp"
#include "riembez/methods/paper_composite.hpp"
#include "riembez/methods/method.hpp"
#include "riembez/metrics/metrics.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

Mat rot2(double a) {
  Mat R(2, 2);
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return R;
}

Solution run(const std::string& method, const InterpolationProblem& p) {
  return MethodRegistry::builtin().get(method).solve(p);
}

/// Z^- (or Z^+) matrices of a solution, in order.
std::vector<Mat> controls(const Solution& s, char sign) {
  std::vector<Mat> out;
  for (const auto& [label, m] : s.control_points)
    if (label.back() == sign) out.push_back(m);
  return out;
}

/// Geodesic de Casteljau written out with M.geodesic only: an evaluation
/// independent of BezierSpline (its flat storage and SO(3) kernels).
Mat casteljau_by_geodesics(const Manifold& M, std::vector<Mat> b, double u) {
  for (std::size_t r = b.size() - 1; r > 0; --r)
    for (std::size_t j = 0; j < r; ++j) b[j] = M.geodesic(b[j], b[j + 1], u);
  return b[0];
}

/// The control points of segment a (0-based) of the paper's C1 composite:
/// (R_0, Z_1^-, R_1), (R_a, Z_a^+, Z_{a+1}^-, R_{a+1}), (R_{N-1}, Z_{N-1}^+, R_N).
std::vector<Mat> paper_segment(const std::vector<Mat>& R, const Solution& s, int a) {
  const int N = static_cast<int>(R.size()) - 1;
  const std::vector<Mat> zm = controls(s, '-'), zp = controls(s, '+');
  if (a == 0) return {R[0], zm[0], R[1]};
  if (a == N - 1) return {R[N - 1], zp[N - 2], R[N]};
  return {R[a], zp[a - 1], zm[a], R[a + 1]};
}

struct AngleData {
  Eigen::MatrixXd P;  // (N+1) x 1 angles
  InterpolationProblem problem;
};

/// Angles 0.25 k - 1 plus uniform noise of the given amplitude. With N <= 12
/// and noise < 0.1 they stay in a window of width < pi, so that every
/// Log_{R_i}(R_k) is the plain angle difference (Theorem 1's hypothesis, no
/// wrapping); amplitude 0 gives a geodesic.
AngleData so2_data(int N, std::uint64_t seed, double noise) {
  Rng rng(seed);
  AngleData d;
  d.P.resize(N + 1, 1);
  for (int k = 0; k <= N; ++k) d.P(k, 0) = 0.25 * k - 1.0 + noise * (rng.uniform() - 0.5);
  d.problem.manifold = make_special_orthogonal(2);
  for (int k = 0; k <= N; ++k) d.problem.points.push_back(rot2(d.P(k, 0)));
  d.problem.t0 = 1.0;
  d.problem.dt = 4.0;
  return d;
}

TEST(SaC1, SO2EqualsEuclideanOnAngles) {
  for (int N : {3, 4, 7, 12}) {
    const AngleData d = so2_data(N, 50 + N, 0.1);
    const Solution s = run("sa-c1", d.problem);
    const Eigen::MatrixXd Bm = flat::c1_msa_controls(d.P);
    const Eigen::MatrixXd Bp = flat::c1_plus_from_minus(d.P, Bm);
    const std::vector<Mat> zm = controls(s, '-'), zp = controls(s, '+');
    ASSERT_EQ(static_cast<int>(zm.size()), N - 1);
    for (int j = 0; j < N - 1; ++j) {
      EXPECT_MAT_NEAR(zm[j], rot2(Bm(j, 0)), 1e-12) << "N " << N << " Z" << j + 1 << "-";
      EXPECT_MAT_NEAR(zp[j], rot2(Bp(j, 0)), 1e-12) << "N " << N << " Z" << j + 1 << "+";
    }
    // Curve values too, at points between the knots (t0 = 1, dt = 4).
    for (double x : {0.3, 1.5, N - 0.2}) {
      const flat::FlatJet fj = flat::evaluate(d.P, Bm, Bp, x, true);
      EXPECT_MAT_NEAR(s.curve->evaluate(1.0 + 4.0 * x), rot2(fj.value(0)), 1e-12);
    }
  }
}

TEST(SaC2, SO2EqualsEuclideanSection2Construction) {
  // The forward recursion amplifies the data's departure from C2 by 2+sqrt(3)
  // per knot (ERRATA 6). On SO(2) the angles are only defined mod 2 pi, so
  // the flat equality can hold only while every control point stays within
  // pi of its neighbours: small noise keeps 3.73^N * noise well below pi.
  for (int N : {3, 4, 6, 8}) {
    const AngleData d = so2_data(N, 60 + N, 1e-5);
    const Solution s = run("sa-c2", d.problem);
    const flat::PaperC2 ref = flat::c2_paper(d.P);
    const std::vector<Mat> zm = controls(s, '-'), zp = controls(s, '+');
    for (int j = 0; j < N - 1; ++j) {
      // The recursion grows by 2+sqrt(3) per knot (ERRATA 6); compare
      // relative to the size of the flat control points.
      const double scale = std::max(1.0, std::abs(ref.Bminus(j, 0)));
      EXPECT_MAT_NEAR(zm[j], rot2(ref.Bminus(j, 0)), 1e-12 * scale) << "N " << N << " Z" << j + 1 << "-";
      EXPECT_MAT_NEAR(zp[j], rot2(ref.Bplus(j, 0)), 1e-12 * scale) << "N " << N << " Z" << j + 1 << "+";
    }
    ASSERT_EQ(s.moved_points.size(), 1u);
    EXPECT_EQ(s.moved_points[0].index, N);
    EXPECT_MAT_NEAR(s.moved_points[0].moved, rot2(ref.moved_pN(0)), 1e-11 * std::max(1.0, std::abs(ref.moved_pN(0))));
    // On flat SO(2) the corrected recursion is C2 at every interior knot.
    const auto defects = knot_defects(*s.curve);
    for (const KnotDefect& k : defects)
      EXPECT_LE(k.acceleration_jump, 1e-9 * std::max(1.0, k.acceleration_left)) << "N " << N << " t " << k.t;
  }
}

TEST(SaC2, SO2DepartsFromTheEuclideanFormulaOnceTheRecursionWrapsAround) {
  // The same construction on rougher data: the flat control points run more
  // than pi away from their knots, the principal logs on SO(2) wrap, and the
  // curve is no longer C2 there. Recorded as a finding (see the README):
  // this is ERRATA 6's instability meeting ERRATA 14's cut locus.
  const int N = 9;
  const AngleData d = so2_data(N, 69, 0.1);
  const flat::PaperC2 ref = flat::c2_paper(d.P);
  double spread = 0.0;
  for (int j = 0; j < N - 1; ++j) spread = std::max(spread, std::abs(ref.Bminus(j, 0) - d.P(j + 1, 0)));
  ASSERT_GT(spread, so::kPi) << "the data no longer exercise the wrap-around";
  const Solution s = run("sa-c2", d.problem);
  double worst = 0.0;
  for (const KnotDefect& k : knot_defects(*s.curve)) worst = std::max(worst, k.acceleration_jump);
  EXPECT_GT(worst, 1e-3);
}

TEST(SaC2Printed, SO2ShowsTheFlatSpaceFailureOfErrata11) {
  const int N = 7;
  const AngleData d = so2_data(N, 71, 0.1);
  const Solution s = run("sa-c2-printed", d.problem);
  // As printed, line 6 reduces to b_2^- = (p_0 + b_1^- + p_1)/3 and line 9 to
  // b_{i+1}^- = b_{i-1}^+ (ERRATA 11).
  const Eigen::MatrixXd C1 = flat::c1_msa_controls(d.P);
  std::vector<double> bm(N), bp(N);
  bm[1] = C1(0, 0);
  bp[1] = 5.0 / 3.0 * d.P(1, 0) - 2.0 / 3.0 * bm[1];
  bm[2] = (d.P(0, 0) + bm[1] + d.P(1, 0)) / 3.0;
  for (int i = 2; i <= N - 2; ++i) {
    bp[i] = 2 * d.P(i, 0) - bm[i];
    bm[i + 1] = bp[i - 1];
  }
  const std::vector<Mat> zm = controls(s, '-');
  for (int j = 1; j <= N - 1; ++j) EXPECT_MAT_NEAR(zm[j - 1], rot2(bm[j]), 1e-12) << "Z" << j << "-";
  // ... and the result is not C2: the printed recursion does not impose it.
  double worst = 0.0;
  for (const KnotDefect& k : knot_defects(*s.curve)) worst = std::max(worst, k.acceleration_jump);
  EXPECT_GT(worst, 1e-3);
  // Its end point is eq. (18) in T_{R_1}: the Euclidean moved p_N.
  const flat::PaperC2 ref = flat::c2_paper(d.P);
  EXPECT_MAT_NEAR(s.moved_points.at(0).moved, rot2(ref.moved_pN(0)), 1e-10 * std::max(1.0, std::abs(ref.moved_pN(0))));
}

// Eq. (18) grows like (2 + sqrt 3)^N, so on Gr(4,2) at N = 32 the moved
// end point is Exp_{R_1} of a tangent past 1e18, where Gr's Pade exp gave
// NaN and project_point a finite non-point: the row was "ok" with an
// interpolation error of exactly pi/sqrt 2 (or 1e-15, or a CutLocusError
// under another build's rounding). The end point must be a point of the
// space, however meaningless its place (as on S^2 and SO(3)).
TEST(SaC2Printed, MovedEndPointOnGrassmannIsAPointAtLargeN) {
  const ManifoldPtr M = make_manifold("Gr(4,2)");
  for (int N : {32, 64}) {
    InterpolationProblem p;
    p.manifold = M;
    p.points = testing::random_walk(*M, N, 1.0, 5);
    const Solution s = run("sa-c2-printed", p);
    ASSERT_EQ(s.moved_points.size(), 1u);
    EXPECT_EQ(M->check_point(s.moved_points[0].moved, 1e-10), "") << "N = " << N;
    for (double e : interpolation_errors(*s.curve, p)) {
      EXPECT_TRUE(std::isfinite(e)) << "N = " << N;
      EXPECT_LE(e, 0.5 * std::sqrt(2.0) * 3.141592653589793 + 1e-12) << "N = " << N;  // the diameter
    }
  }
}

TEST(MethodOptions, EveryMethodRefusesAnUnknownKeyNamingItAndTheKnownOnes) {
  InterpolationProblem p;
  p.manifold = make_euclidean(3);
  Rng rng(5);
  for (int k = 0; k <= 6; ++k) p.points.push_back(p.manifold->random_point(rng));
  for (const std::string& name : MethodRegistry::builtin().names()) {
    SCOPED_TRACE(name);
    const Method& m = MethodRegistry::builtin().get(name);
    InterpolationProblem q = p;
    q.options.set("no_such_key", "1");
    try {
      m.solve(q);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("unknown option 'no_such_key' of " + name));
      for (const std::string& k : m.option_keys()) EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr(k));
    }
    // Every listed key passes the check (the values are the methods' to judge).
    Options all;
    for (const std::string& k : m.option_keys()) all.set(k, "x");
    EXPECT_NO_THROW(check_option_keys(m, all));
  }
  // The keys the methods read (a method that lists too few refuses its own options).
  const auto keys = [](const std::string& name) { return MethodRegistry::builtin().get(name).option_keys(); };
  EXPECT_EQ(keys("sa-c1"), std::vector<std::string>{});
  EXPECT_EQ(keys("sa-c1-local"), std::vector<std::string>{"window"});
  EXPECT_EQ(keys("sa-c2"), std::vector<std::string>{"transport"});
  EXPECT_EQ(keys("sa-c2-printed"), std::vector<std::string>{"transport"});
}

TEST(MethodOptions, ListedKeysReachTheMethod) {
  // A bad value of each key a method lists is refused by the method itself:
  // the key is not only accepted but read.
  InterpolationProblem p;
  p.manifold = make_special_orthogonal(3);
  p.points = testing::random_walk(*p.manifold, 6, 0.3, 2);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sa-c1-local", "window"}, {"sa-c2", "transport"}, {"sa-c2-printed", "transport"},
      {"popiel-noakes", "start"}, {"rotation-spline", "tolerance"}};
  for (const auto& [name, key] : cases) {
    SCOPED_TRACE(name + " " + key);
    InterpolationProblem q = p;
    q.options.set(key, "not-a-value");
    EXPECT_THROW(MethodRegistry::builtin().get(name).solve(q), InputError);
  }
}

TEST(PaperMethods, RmReductionsAreExact) {
  auto M = make_euclidean(3);
  Rng rng(81);
  const int N = 6;
  InterpolationProblem p;
  p.manifold = M;
  Eigen::MatrixXd P(N + 1, 3);
  for (int k = 0; k <= N; ++k) {
    p.points.push_back(M->random_point(rng));
    P.row(k) = p.points.back().transpose();
  }
  const Solution c1 = run("sa-c1", p);
  const Eigen::MatrixXd Bm = flat::c1_msa_controls(P);
  const flat::PaperC2 c2ref = flat::c2_paper(P);
  const Solution c2 = run("sa-c2", p);
  for (int j = 0; j < N - 1; ++j) {
    EXPECT_MAT_NEAR(controls(c1, '-')[j], Mat(Bm.row(j).transpose()), 1e-12);
    EXPECT_MAT_NEAR(controls(c2, '-')[j], Mat(c2ref.Bminus.row(j).transpose()),
                    1e-12 * std::max(1.0, c2ref.Bminus.row(j).norm()));
  }
  EXPECT_MAT_NEAR(c2.moved_points.at(0).moved, Mat(c2ref.moved_pN.transpose()), 1e-10 * c2ref.moved_pN.norm());
}

class SaC1OnSOn : public ::testing::TestWithParam<int> {};

TEST_P(SaC1OnSOn, InterpolatesAndIsC1) {
  const int n = GetParam();
  auto M = make_special_orthogonal(n);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    InterpolationProblem p;
    p.manifold = M;
    p.points = testing::random_walk(*M, 6, 0.6, 1000 * n + seed);
    p.t0 = 1.0;
    p.dt = 4.0;
    const Solution s = run("sa-c1", p);
    EXPECT_TRUE(s.moved_points.empty());
    const auto m = compute_metrics(*s.curve, p);
    EXPECT_LE(m.at("interp_err_max"), 1e-12) << "SO(" << n << ") seed " << seed;
    EXPECT_LE(m.at("c1_defect_max"), 1e-9) << "SO(" << n << ") seed " << seed;
    // Between the knots: the curve is the geodesic de Casteljau of its own
    // control points, evaluated here independently.
    for (int a = 0; a < p.N(); ++a)
      for (double u : {0.2, 0.5, 0.85})
        EXPECT_MAT_NEAR(s.curve->evaluate(p.time(a) + u * p.dt), casteljau_by_geodesics(*M, paper_segment(p.points, s, a), u),
                        1e-12);
    // And not C2 (it is a C1 construction): the jump at knot 1 is O(1).
    EXPECT_GT(m.at("c2_defect_max"), 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(SO3to6, SaC1OnSOn, ::testing::Values(3, 4, 5, 6));

TEST(SaC2, C2DefectsOnSO3KnotByKnotAreMeasured) {
  // Measured and printed knot by knot (ERRATA 12). What is asserted: both
  // are C1 (by construction); on curved SO(3) the corrected recursion is C2
  // only in part: to round-off at cubic-cubic knots while its control points
  // stay clear of the cut locus (here 2, 3 and 6 of 2..6), never at knot 1
  // (quadratic | cubic: a jump of about 2% of |a|), while the printed one
  // (ERRATA 11) is not C2 at any knot.
  auto M = make_special_orthogonal(3);
  InterpolationProblem p;
  p.manifold = M;
  p.points = testing::random_walk(*M, 8, 0.5, 99);
  for (const std::string method : {"sa-c2", "sa-c2-printed"}) {
    const Solution s = run(method, p);
    const auto defects = knot_defects(*s.curve);
    std::printf("%s on SO(3), N = 8, sigma = 0.5: knot, |a+ - a-|, |a-|, |v+ - v-|\n", method.c_str());
    int c2_knots = 0;
    for (const KnotDefect& k : defects) {
      std::printf("  t = %g  c2 jump %.3e  |a-| %.3e  c1 jump %.1e\n", k.t, k.acceleration_jump, k.acceleration_left,
                  k.velocity_jump);
      EXPECT_LE(k.velocity_jump, 1e-9 * std::max(1.0, k.acceleration_left));
      if (k.acceleration_jump <= 1e-12 * std::max(1.0, k.acceleration_left)) ++c2_knots;
    }
    ASSERT_EQ(defects.size(), 7u);
    const KnotDefect& first = defects.front();
    EXPECT_GT(first.acceleration_jump, 1e-3 * first.acceleration_left) << method << " is C2 at knot 1";
    if (method == "sa-c2") {
      EXPECT_EQ(c2_knots, 3) << "C2 to round-off at three of the cubic-cubic knots";
      EXPECT_LT(first.acceleration_jump, 0.1 * first.acceleration_left) << "knot 1: a small jump";
    } else {
      EXPECT_EQ(c2_knots, 0) << "the printed recursion is C2 nowhere";
      for (const KnotDefect& k : defects) EXPECT_GT(k.acceleration_jump, 0.5 * k.acceleration_left) << k.t;
    }
    std::printf("  moved end point: d(R~_N, R_N) = %.3e\n",
                M->distance(s.moved_points.at(0).moved, s.moved_points.at(0).original));
  }
}

// Why sa-c2 loses even C1 on some SO(3) walks (sweep-N, N >= 6): the
// recursion drives Z_{N-1}^- so far from R_{N-1} that the 3/2 tie's tangent
// has an angle beyond pi; the last segment then starts along the principal
// Log of Z_{N-1}^+, a full turn away. The velocity jump is then exactly a
// multiple of 2 pi sqrt 2 (degree 2 times one wrap of the log: 4 pi sqrt 2),
// and the method says so in a note.
TEST(SaC2, LostC1IsAWrappedTieAndIsNoted) {
  auto M = make_special_orthogonal(3);
  const double turn = 2.0 * so::kPi * std::sqrt(2.0);
  int wrapped = 0, clean = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    InterpolationProblem p;
    p.manifold = M;
    p.points = testing::random_walk(*M, 6, 0.25, 500 + seed, false);
    const Solution s = run("sa-c2", p);
    double jump = 0.0;
    for (const KnotDefect& k : knot_defects(*s.curve)) jump = std::max(jump, k.velocity_jump);
    bool noted = false;
    for (const std::string& n : s.notes) noted |= n.find("injectivity radius") != std::string::npos;
    if (jump > 1e-6) {
      ++wrapped;
      EXPECT_TRUE(noted) << "seed " << seed << ": C1 lost (jump " << jump << ") without a note";
      const double k = jump / turn;
      EXPECT_NEAR(k, std::round(k), 1e-9) << "seed " << seed << ": jump " << jump << " is not a whole wrap";
    } else {
      ++clean;
    }
  }
  std::printf("sa-c2, SO(3), N = 6, sigma = 0.25: C1 lost by a wrapped tie on %d of 30 walks\n", wrapped);
  EXPECT_GT(wrapped, 0) << "the sweep shows wrapped ties here; the test must see one";
}

// sa-c1-local (issue 6) is sa-c1 to round-off where sa-c1 is defined ...
TEST(SaC1Local, AgreesWithSaC1ToRoundOff) {
  int compared = 0;
  for (int n : {3, 4}) {
    auto M = make_special_orthogonal(n);
    for (int N : {5, 40, 120}) {
      for (double sigma : {0.2, 0.6}) {
        InterpolationProblem p;
        p.manifold = M;
        p.points = testing::random_walk(*M, N, sigma, 7000 + 10 * N + n, false);
        Solution a, b;
        try {
          a = run("sa-c1", p);
        } catch (const CutLocusError&) {
          continue;  // sa-c1 undefined here: the next test
        }
        b = run("sa-c1-local", p);
        ++compared;
        double d = 0.0;
        for (std::size_t j = 0; j < a.control_points.size(); ++j)
          d = std::max(d, (a.control_points[j].second - b.control_points[j].second).norm());
        EXPECT_LE(d, 1e-12) << "SO(" << n << ") N=" << N << " sigma=" << sigma;
        for (double t : {0.3, 0.5 * N, N - 0.2})
          EXPECT_LE((a.curve->evaluate(t) - b.curve->evaluate(t)).norm(), 1e-12);
      }
    }
  }
  EXPECT_EQ(compared, 12) << "sa-c1 threw on some of the 12 walks: the agreement is tested on fewer";
}

// ... and stays defined where far data points are antipodal: rotations about
// one axis by k pi / 50 (R_k and R_{k+50} antipodal, so sa-c1 throws), a flat
// SO(2) subgroup where the answer is the Euclidean C1 optimum on the angles.
TEST(SaC1Local, StaysDefinedPastTheCutLocusAndMatchesTheFlatAnswer) {
  auto M = make_special_orthogonal(3);
  const int N = 150;
  InterpolationProblem p;
  p.manifold = M;
  Eigen::MatrixXd angles(N + 1, 1);
  for (int k = 0; k <= N; ++k) {
    // a wobble of period 50 keeps R_k and R_{k+50} exactly antipodal; not a geodesic
    const double a = k * so::kPi / 50.0 + 0.05 * std::sin(2.0 * so::kPi * 3.0 * k / 50.0);
    angles(k, 0) = a;
    p.points.push_back(so::exp_skew(so::hat3(0.0, 0.0, a)));
  }
  EXPECT_THROW((void)run("sa-c1", p), CutLocusError);
  const Solution s = run("sa-c1-local", p);
  const Eigen::MatrixXd Bm = flat::c1_msa_controls(angles);
  for (int i = 1; i <= N - 1; ++i) {
    const Mat Z = s.control_points[2 * static_cast<std::size_t>(i - 1)].second;
    // Z_i^- is the rotation by the flat control angle (mod 2 pi)
    EXPECT_LE((Z - so::exp_skew(so::hat3(0.0, 0.0, Bm(i - 1, 0)))).norm(), 1e-12) << "knot " << i;
  }
  const auto errs = interpolation_errors(*s.curve, p);
  EXPECT_LE(*std::max_element(errs.begin(), errs.end()), 1e-12);
  for (const KnotDefect& k : knot_defects(*s.curve)) EXPECT_LE(k.velocity_jump, 1e-9);
  // a window of 1 is a different (worse) curve, not an error; 0 is bad input
  InterpolationProblem q = p;
  q.options.set("window", "0");
  EXPECT_THROW((void)run("sa-c1-local", q), InputError);
}

// All knots at once (algorithm1_controls_local, what sa-c1-local runs) is
// the knot-by-knot algorithm1_control_local: on SO(3), where each pair's log
// is computed once in quaternions (half widths up to 128; wider ones go knot
// by knot), to round-off, with the same far-pair record; elsewhere bit for
// bit.
TEST(SaC1Local, AllKnotsAtOnceEqualKnotByKnot) {
  struct Case {
    const char* space;
    int N;
    double sigma;
    int h;
  };
  int cases = 0;
  for (const Case c : {Case{"SO(3)", 3, 0.5, 32}, Case{"SO(3)", 4, 0.5, 1}, Case{"SO(3)", 40, 0.2, 32},
                       Case{"SO(3)", 120, 0.5, 32}, Case{"SO(3)", 120, 1.5, 2}, Case{"SO(3)", 200, 0.8, 5},
                       Case{"SO(3)", 300, 0.3, 128}, Case{"SO(3)", 300, 0.3, 200},
                       Case{"S^2", 80, 0.5, 32}, Case{"SPD(3)", 60, 0.3, 4}, Case{"SO(4)", 50, 0.4, 3}}) {
    SCOPED_TRACE(std::string(c.space) + " N=" + std::to_string(c.N) + " h=" + std::to_string(c.h));
    const ManifoldPtr M = make_manifold(c.space);
    const std::vector<Mat> R = testing::random_walk(*M, c.N, c.sigma, 100 + cases, true);
    paper::FarPairs far_each, far_all;
    std::vector<Mat> each;
    for (int i = 1; i <= c.N - 1; ++i) each.push_back(paper::algorithm1_control_local(*M, R, i, c.h, &far_each));
    const std::vector<Mat> all = paper::algorithm1_controls_local(*M, R, c.h, &far_all);
    ASSERT_EQ(all.size(), each.size());
    const bool so3 = std::string(c.space) == "SO(3)";
    for (std::size_t j = 0; j < all.size(); ++j) {
      if (so3) {
        EXPECT_LE((all[j] - each[j]).norm(), 1e-13 * each[j].norm()) << "Z_" << j + 1 << "^-";
      } else {
        EXPECT_EQ(all[j], each[j]) << "Z_" << j + 1 << "^-";
      }
    }
    EXPECT_EQ(far_all.solves, far_each.solves);
    EXPECT_EQ(far_all.pairs, far_each.pairs);
    EXPECT_NEAR(far_all.max_distance, far_each.max_distance, 1e-13);
    EXPECT_EQ(far_all.note(c.N - 1), far_each.note(c.N - 1));
    ++cases;
  }
  EXPECT_GT(cases, 0);
}

// Pairs near a half turn apart take the knot-by-knot log: a pair exactly pi
// apart is the same CutLocusError naming the same points, and pairs just
// inside pi (within and beyond the 0.02 where the quaternion log is left)
// give the same controls to round-off.
TEST(SaC1Local, AllKnotsAtOnceNearTheCutLocus) {
  auto M = make_special_orthogonal(3);
  const auto about_z = [](double a) { return so::exp_skew(so::hat3(0.0, 0.0, a)); };
  for (double gap : {0.0, 1e-3, 0.015, 0.03}) {
    SCOPED_TRACE("gap " + std::to_string(gap));
    // Rotations about z by 0, 1, 2, pi - gap, 4, 4.5: R_0 and R_3 are
    // pi - gap apart, first met at knot 3.
    std::vector<Mat> R;
    for (double a : {0.0, 1.0, 2.0, so::kPi - gap, 4.0, 4.5}) R.push_back(about_z(a));
    std::string each_error, all_error;
    std::vector<Mat> each, all;
    try {
      for (int i = 1; i <= 4; ++i) each.push_back(paper::algorithm1_control_local(*M, R, i, 32));
    } catch (const CutLocusError& e) {
      each_error = e.what();
    }
    try {
      all = paper::algorithm1_controls_local(*M, R, 32);
    } catch (const CutLocusError& e) {
      all_error = e.what();
    }
    EXPECT_EQ(all_error, each_error);
    if (gap == 0.0) {
      EXPECT_NE(all_error.find("data points 3 and 0"), std::string::npos) << all_error;
      continue;
    }
    ASSERT_EQ(all.size(), each.size());
    for (std::size_t j = 0; j < all.size(); ++j) EXPECT_LE((all[j] - each[j]).norm(), 1e-12) << "Z_" << j + 1 << "^-";
  }
}

TEST(SaC1, FarApartDataIsACutLocusErrorNamingThePoints) {
  auto M = make_special_orthogonal(3);
  InterpolationProblem p;
  p.manifold = M;
  // Rotations about z by 0, 1, 2, pi (exactly), 4: R_0 and R_3 are antipodal.
  for (double a : {0.0, 1.0, 2.0, so::kPi, 4.0}) {
    Mat W = Mat::Zero(3, 3);
    W(1, 0) = a;
    W(0, 1) = -a;
    p.points.push_back(so::exp_skew(W));
  }
  try {
    (void)run("sa-c1", p);
    FAIL() << "expected a CutLocusError";
  } catch (const CutLocusError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("data points"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Theorem 1"), std::string::npos) << msg;
  }
}

TEST(SaC1, NotesTangentSpaceSolvesWithPairsMoreThanHalfPiApart) {
  // S^2, points along the equator 0.3 apart: d(R_i, R_k) = 0.3 |i - k|, so
  // exactly the pairs with |i - k| >= 6 are more than pi/2 apart. Over the
  // solves i = 1..7 of N = 8 they are (1,7) (1,8) (2,8) (6,0) (7,0) (7,1).
  InterpolationProblem p;
  p.manifold = make_manifold("S^2");
  const auto equator = [&](int count, double step) {
    std::vector<Mat> pts;
    for (int k = 0; k < count; ++k) pts.push_back((Mat(3, 1) << std::cos(step * k), std::sin(step * k), 0).finished());
    return pts;
  };
  p.points = equator(9, 0.3);
  for (const char* name : {"sa-c1", "sa-c1-local"}) {
    SCOPED_TRACE(name);
    const Solution s = run(name, p);
    EXPECT_EQ(s.status, "ok");
    ASSERT_EQ(s.notes.size(), 1u);
    EXPECT_EQ(s.notes[0],
              "Theorem 1 hypothesis broken: 4 of 7 tangent-space solves used data points more than pi/2 apart "
              "(6 pairs; farthest R_1 and R_8, distance 2.1)");
  }
  // A window of half width 2 maps only |i - k| <= 3 into T_{R_i}: no far pair.
  InterpolationProblem q = p;
  q.options.set("window", "2");
  EXPECT_TRUE(run("sa-c1-local", q).notes.empty());
  // 0.19 apart, the farthest pair (|i - k| = 8) is 1.52 < pi/2: no note.
  p.points = equator(9, 0.19);
  EXPECT_TRUE(run("sa-c1", p).notes.empty());
  // On SO(3) the metric is Frobenius: rotations about z by 0.2 k are
  // 0.2 sqrt 2 |i - k| apart, past pi/2 from |i - k| = 6.
  p.manifold = make_special_orthogonal(3);
  p.points.clear();
  for (int k = 0; k <= 8; ++k) {
    Mat W = Mat::Zero(3, 3);
    W(1, 0) = 0.2 * k;
    W(0, 1) = -0.2 * k;
    p.points.push_back(so::exp_skew(W));
  }
  const Solution s = run("sa-c1", p);
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_THAT(s.notes[0], ::testing::HasSubstr("4 of 7 tangent-space solves"));
}

TEST(Registry, HasThePaperMethodsAndRejectsUnknownNames) {
  const auto& r = MethodRegistry::builtin();
  for (const char* name : {"sa-c1", "sa-c2", "sa-c2-printed"}) EXPECT_TRUE(r.contains(name)) << name;
  EXPECT_THROW(r.get("no-such-method"), InputError);
  InterpolationProblem p;
  p.manifold = make_special_orthogonal(3);
  p.points = testing::random_walk(*p.manifold, 2, 0.3, 5);  // N = 2 < 3
  EXPECT_THROW(run("sa-c1", p), MethodError);
}

// fill_solution builds the composite curve in place from the labelled
// control points (no nested copy, issue 6); its segments must be exactly
// composite_segments (the readable definition), for every N including the
// two-quadratic N = 2, through both overloads.
TEST(PaperComposite, InPlaceCurveIsCompositeSegmentsExactly) {
  auto M = make_special_orthogonal(3);
  for (int N : {2, 3, 4, 7}) {
    InterpolationProblem p;
    p.manifold = M;
    p.points = testing::random_walk(*M, N, 0.6, 40 + static_cast<std::uint64_t>(N));
    Rng rng(90);
    std::vector<Mat> Zm;
    for (int j = 1; j <= N - 1; ++j) Zm.push_back(M->exp(p.points[j], M->random_unit_tangent(p.points[j], rng) * 0.3));
    const std::vector<Mat> Zp = paper::c1_plus_from_minus(*M, p.points, Zm);
    const std::vector<std::vector<Mat>> ref = paper::composite_segments(p.points, Zm, Zp);
    Solution a, b;
    paper::fill_solution(a, p, p.points, Zm, Zp);
    paper::fill_solution(b, p, p.points, std::vector<Mat>(Zm), std::vector<Mat>(Zp));
    for (const Solution* s : {&a, &b}) {
      const auto* c = dynamic_cast<const BezierSpline*>(s->curve.get());
      ASSERT_NE(c, nullptr);
      ASSERT_EQ(c->segment_count(), N);
      for (int i = 0; i < N; ++i) {
        const std::vector<Mat> got = c->control_points(i);
        ASSERT_EQ(got.size(), ref[static_cast<std::size_t>(i)].size()) << "N " << N << " segment " << i;
        for (std::size_t j = 0; j < got.size(); ++j)
          EXPECT_EQ((got[j] - ref[static_cast<std::size_t>(i)][j]).norm(), 0.0) << "N " << N << " segment " << i << " point " << j;
      }
      ASSERT_EQ(s->control_points.size(), 2 * Zm.size());
      EXPECT_EQ(s->control_points[0].first, "Z1-");
      EXPECT_EQ(s->control_points[1].first, "Z1+");
      EXPECT_EQ((s->control_points[2 * Zm.size() - 1].second - Zp.back()).norm(), 0.0);
    }
  }
}

}  // namespace
}  // namespace riembez
