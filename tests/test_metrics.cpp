// Metrics with known answers (issue 3): a geodesic has msa 0 and no
// defects; on R^m and SO(2) the msa equals the closed-form Euclidean energy
// (ERRATA 2); a curve with a known acceleration jump reports it; the
// Euclidean C1 optimum is C2-defective at knots 1 and N-1 only. And the data
// generators: exact spacing, seeded reproducibility, Fig. 1 data.
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "riembez/curves/bezier.hpp"
#include "riembez/experiments/generators.hpp"
#include "riembez/geometry/numerics.hpp"
#include "riembez/geometry/special_orthogonal.hpp"
#include "riembez/methods/flat_paper.hpp"
#include "riembez/metrics/metrics.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

Solution run(const std::string& method, const InterpolationProblem& p) {
  return MethodRegistry::builtin().get(method).solve(p);
}

TEST(Metrics, GeodesicHasZeroMsaAndNoDefects) {
  for (const char* spec : {"SO(3)", "SO(5)", "R^2"}) {
    auto M = make_manifold(spec);
    Rng rng(1);
    const Mat p = M->random_point(rng);
    const Mat v = M->random_unit_tangent(p, rng) * 0.7;
    // Three segments of degrees 1, 3, 2 along one geodesic, at the right speed.
    auto at = [&](double x) { return M->exp(p, v * x); };
    BezierSpline c(M, 2.0, 0.5,
                   {{at(0), at(1)}, {at(1), at(4.0 / 3), at(5.0 / 3), at(2)}, {at(2), at(2.5), at(3)}});
    const auto d = knot_defects(c);
    ASSERT_EQ(d.size(), 2u);
    for (const auto& k : d) {
      EXPECT_LE(k.velocity_jump, 1e-12) << spec;
      EXPECT_LE(k.acceleration_jump, 1e-10) << spec;
    }
    EXPECT_LE(mean_square_acceleration(c).value, 1e-20) << spec;
  }
}

TEST(Metrics, MsaEqualsClosedFormEuclideanEnergyOnRm) {
  auto M = make_euclidean(3);
  Rng rng(2);
  for (int N : {3, 5, 9}) {
    InterpolationProblem p;
    p.manifold = M;
    p.dt = 0.7;
    p.t0 = -3.0;
    Eigen::MatrixXd P(N + 1, 3);
    for (int k = 0; k <= N; ++k) {
      p.points.push_back(M->random_point(rng));
      P.row(k) = p.points.back().transpose();
    }
    const Solution s = run("sa-c1", p);
    const double closed = flat::composite_energy(P, flat::c1_msa_controls(P)) / std::pow(p.dt, 3);
    const MsaResult msa = mean_square_acceleration(*s.curve);
    EXPECT_NEAR(msa.value, closed, 1e-9 * closed) << "N " << N;
  }
}

TEST(Metrics, MsaEqualsClosedFormEnergyOnSO2Angles) {
  auto M = make_special_orthogonal(2);
  Rng rng(3);
  const int N = 6;
  InterpolationProblem p;
  p.manifold = M;
  p.dt = 2.0;
  Eigen::MatrixXd P(N + 1, 1);
  for (int k = 0; k <= N; ++k) {
    P(k, 0) = 0.3 * k + 0.2 * (rng.uniform() - 0.5);
    Mat R(2, 2);
    R << std::cos(P(k, 0)), -std::sin(P(k, 0)), std::sin(P(k, 0)), std::cos(P(k, 0));
    p.points.push_back(R);
  }
  const Solution s = run("sa-c1", p);
  // The Frobenius norm of an so(2) element with angle rate w is sqrt(2) |w|.
  const double closed = 2.0 * flat::composite_energy(P, flat::c1_msa_controls(P)) / std::pow(p.dt, 3);
  EXPECT_NEAR(mean_square_acceleration(*s.curve).value, closed, 1e-9 * closed);
}

/// gamma(t) = R0 exp(t V + t^2/2 A_side) on [-1, 1], breakpoint 0: in
/// normal coordinates at R0 the velocity is R0 V and the one-sided
/// accelerations are R0 A_left, R0 A_right exactly.
class JumpCurve : public Curve {
 public:
  JumpCurve(Mat R0, Mat V, Mat Al, Mat Ar) : M_(make_special_orthogonal(3)), R0_(R0), V_(V), Al_(Al), Ar_(Ar) {}
  const Manifold& manifold() const override { return *M_; }
  double t_begin() const override { return -1.0; }
  double t_end() const override { return 1.0; }
  Mat evaluate(double t) const override {
    const Mat& A = t < 0 ? Al_ : Ar_;
    return R0_ * so::exp_skew(Mat(V_ * t + A * (0.5 * t * t)));
  }
  CurveJet jet(double t, Side side) const override {
    const Mat& A = (t < 0 || (t == 0 && side == Side::Left)) ? Al_ : Ar_;
    const Taylor2 s = Taylor2::variable(t);
    MatT2 xi(3, 3), R0t(3, 3);
    for (int i = 0; i < 9; ++i) {
      xi(i) = s * V_(i) + s * s * (0.5 * A(i));
      R0t(i) = Taylor2(R0_(i));
    }
    const MatT2 g = R0t * so::exp_skew(xi);
    Mat c(3, 3);
    MatT2 ct(3, 3);
    for (int i = 0; i < 9; ++i) {
      c(i) = g(i).v;
      ct(i) = Taylor2(c(i));
    }
    const MatT2 n = M_->log(ct, g);
    Mat v(3, 3), a(3, 3);
    for (int i = 0; i < 9; ++i) {
      v(i) = n(i).d;
      a(i) = n(i).dd;
    }
    return {c, v, a};
  }
  std::vector<double> breakpoints() const override { return {-1.0, 0.0, 1.0}; }

 private:
  ManifoldPtr M_;
  Mat R0_, V_, Al_, Ar_;
};

TEST(Metrics, KnownAccelerationJumpIsReported) {
  Rng rng(4);
  auto M = make_special_orthogonal(3);
  const Mat R0 = M->random_point(rng);
  const Mat e = Mat::Identity(3, 3);
  const Mat V = M->to_algebra(e, M->random_unit_tangent(e, rng)) * 0.8;
  const Mat Al = M->to_algebra(e, M->random_unit_tangent(e, rng)) * 0.5;
  const Mat Ar = M->to_algebra(e, M->random_unit_tangent(e, rng)) * 1.3;
  JumpCurve c(R0, V, Al, Ar);
  const auto d = knot_defects(c);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0].velocity_jump, 0.0, 1e-12);
  EXPECT_NEAR(d[0].acceleration_jump, (Ar - Al).norm(), 1e-7);
  EXPECT_NEAR(d[0].acceleration_left, Al.norm(), 1e-7);
}

TEST(Metrics, EuclideanC1OptimumIsC2DefectiveAtKnots1AndNminus1Only) {
  auto M = make_euclidean(2);
  Rng rng(5);
  const int N = 8;
  InterpolationProblem p;
  p.manifold = M;
  for (int k = 0; k <= N; ++k) p.points.push_back(M->random_point(rng));
  const Solution s = run("sa-c1", p);
  const auto d = knot_defects(*s.curve);
  ASSERT_EQ(static_cast<int>(d.size()), N - 1);
  for (int i = 1; i <= N - 1; ++i) {
    const auto& k = d[i - 1];
    const double scale = std::max(k.acceleration_left, k.acceleration_right);
    if (i == 1 || i == N - 1) {
      EXPECT_GT(k.acceleration_jump, 1e-3 * scale) << "knot " << i;
    } else {
      EXPECT_LE(k.acceleration_jump, 1e-10 * scale) << "knot " << i;
    }
  }
}

TEST(Metrics, ComputeMetricsHasEveryName) {
  auto M = make_special_orthogonal(3);
  const GeneratedData g = generate_smooth(*M, 8, 0.25, 7);
  InterpolationProblem p{make_special_orthogonal(3), g.points, g.t0, g.dt, {}, {}, {}};
  const Solution s = run("sa-c1", p);
  const auto m = compute_metrics(*s.curve, p, {}, &g.truth);
  for (const char* k : {"interp_err_max", "interp_err_last", "c1_defect_max", "c2_defect_max", "c2_defect_rel",
                        "c2_defect_cubic_max", "c2_defect_cubic_rel", "c2_defect_end_max", "msa", "truth_err_max",
                        "eval_ns"})
    EXPECT_EQ(m.count(k), 1u) << k;
  EXPECT_LE(m.at("interp_err_max"), 1e-12);
  EXPECT_GT(m.at("truth_err_max"), 0.0);
  EXPECT_LT(m.at("truth_err_max"), 1e-2);
}

TEST(Metrics, KnotsCarryTheirPieceDegreesAndTheC2DefectSplitsByKind) {
  // The Euclidean C1 optimum (quadratic end pieces, cubics between) has its
  // acceleration jumps at knots 1 and N-1 only: the split must put them in
  // c2_defect_end_max and leave c2_defect_cubic_max at rounding.
  auto M = make_euclidean(2);
  Rng rng(5);
  const int N = 8;
  InterpolationProblem p;
  p.manifold = M;
  for (int k = 0; k <= N; ++k) p.points.push_back(M->random_point(rng));
  const Solution s = run("sa-c1", p);
  const auto d = knot_defects(*s.curve);
  ASSERT_EQ(static_cast<int>(d.size()), N - 1);
  double cubic = 0.0, end = 0.0, scale = 0.0;
  for (int i = 1; i <= N - 1; ++i) {
    const KnotDefect& k = d[i - 1];
    EXPECT_EQ(k.degree_left, i == 1 ? 2 : 3) << "knot " << i;
    EXPECT_EQ(k.degree_right, i == N - 1 ? 2 : 3) << "knot " << i;
    EXPECT_EQ(k.cubic_cubic(), i != 1 && i != N - 1) << "knot " << i;
    double& kind = k.cubic_cubic() ? cubic : end;
    kind = std::max(kind, k.acceleration_jump);
    scale = std::max({scale, k.acceleration_left, k.acceleration_right});
  }
  const auto m = compute_metrics(*s.curve, p);
  EXPECT_EQ(m.at("c2_defect_cubic_max"), cubic);
  EXPECT_EQ(m.at("c2_defect_end_max"), end);
  EXPECT_EQ(m.at("c2_defect_max"), std::max(cubic, end));
  EXPECT_LE(m.at("c2_defect_cubic_max"), 1e-10 * scale);
  EXPECT_GT(m.at("c2_defect_end_max"), 1e-3 * scale);
  // The relative form divides by the same mean acceleration as c2_defect_rel.
  EXPECT_DOUBLE_EQ(m.at("c2_defect_cubic_rel") * m.at("c2_defect_max"), m.at("c2_defect_rel") * cubic);
}

TEST(Metrics, TheSplitIsLeftOutWhereItDoesNotApply) {
  // N = 3: knots 1 and 2 both touch a quadratic end piece, no cubic-cubic knot.
  auto M = make_special_orthogonal(3);
  const GeneratedData g = generate_smooth(*M, 3, 0.25, 7);
  InterpolationProblem p{M, g.points, g.t0, g.dt, {}, {}, {}};
  const auto three = compute_metrics(*run("sa-c1", p).curve, p);
  EXPECT_EQ(three.count("c2_defect_cubic_max"), 0u);
  EXPECT_EQ(three.count("c2_defect_cubic_rel"), 0u);
  EXPECT_EQ(three.at("c2_defect_end_max"), three.at("c2_defect_max"));
  // Degrees 1, 3, 2 along a geodesic: no knot joins two cubics.
  Rng rng(1);
  const Mat q = M->random_point(rng);
  const Mat v = M->random_unit_tangent(q, rng) * 0.7;
  auto at = [&](double x) { return M->exp(q, v * x); };
  const BezierSpline c(M, 2.0, 0.5, {{at(0), at(1)}, {at(1), at(4.0 / 3), at(5.0 / 3), at(2)}, {at(2), at(2.5), at(3)}});
  const auto d = knot_defects(c);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].degree_left, 1);
  EXPECT_EQ(d[1].degree_right, 2);
  EXPECT_FALSE(d[0].cubic_cubic() || d[1].cubic_cubic());
  // A curve that is not a Bezier spline reports no degrees and no split.
  const Mat e = Mat::Identity(3, 3);
  const Mat V = M->to_algebra(e, M->random_unit_tangent(e, rng));
  const JumpCurve jump(q, V, Mat(0.5 * V), Mat(-0.5 * V));
  EXPECT_EQ(knot_defects(jump)[0].degree_left, 0);
  EXPECT_FALSE(knot_defects(jump)[0].cubic_cubic());
  InterpolationProblem pj{M, {jump.evaluate(-1.0), jump.evaluate(0.0), jump.evaluate(1.0)}, -1.0, 1.0, {}, {}, {}};
  const auto mj = compute_metrics(jump, pj);
  EXPECT_EQ(mj.count("c2_defect_cubic_max") + mj.count("c2_defect_end_max"), 0u);
  EXPECT_GT(mj.at("c2_defect_max"), 0.5);
}

TEST(Metrics, TruthErrorOfTheTruthIsZeroAndOfAShiftIsTheShift) {
  auto M = make_special_orthogonal(3);
  const GeneratedData g = generate_smooth(*M, 4, 0.5, 8);
  // A geodesic spline through the samples: its distance from the truth is
  // positive; against itself it is zero.
  std::vector<std::vector<Mat>> seg;
  for (int k = 0; k < 4; ++k) seg.push_back({g.points[k], g.points[k + 1]});
  BezierSpline c(M, 0.0, 0.5, seg);
  const TruthCurve self = [&](double t) { return c.evaluate(t); };
  EXPECT_LE(truth_error_max(c, self), 1e-15);
  // Left-multiplying by a fixed rotation of angle a moves every point by sqrt(2) a.
  const Mat Q = so::exp_skew(so::hat3(0.0, 0.0, 0.1));
  const TruthCurve shifted = [&](double t) { return Mat(Q * c.evaluate(t)); };
  EXPECT_NEAR(truth_error_max(c, shifted), std::sqrt(2.0) * 0.1, 1e-14);
}

/// A curve equal to `inner` except that its one-sided jets at the breakpoint
/// `bad` are NaN (a log or transport that breaks at one knot only): the
/// interior, where the msa quadrature samples, stays finite.
class NaNAtOneKnot : public Curve {
 public:
  NaNAtOneKnot(const Curve& inner, double bad) : c_(inner), bad_(bad) {}
  const Manifold& manifold() const override { return c_.manifold(); }
  double t_begin() const override { return c_.t_begin(); }
  double t_end() const override { return c_.t_end(); }
  Mat evaluate(double t) const override { return c_.evaluate(t); }
  CurveJet jet(double t, Side side) const override {
    CurveJet j = c_.jet(t, side);
    if (t == bad_) {
      j.velocity.setConstant(std::numeric_limits<double>::quiet_NaN());
      j.acceleration.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    return j;
  }
  std::vector<double> breakpoints() const override { return c_.breakpoints(); }
  std::vector<int> piece_degrees() const override { return c_.piece_degrees(); }

 private:
  const Curve& c_;
  double bad_;
};

TEST(Metrics, MaximaPropagateNaN) {
  // std::max and std::max_element compare with <, which drops a NaN that is
  // not the first element: a curve broken at one interior knot, or a data
  // point that is NaN, must not report a finite maximum.
  auto M = make_euclidean(2);
  const auto P = [](double x, double y) { return Mat((Mat(2, 1) << x, y).finished()); };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  BezierSpline fine(M, 0.0, 1.0,
                    {{P(0, 0), P(1, 0), P(2, 1), P(3, 1)},
                     {P(3, 1), P(4, 1), P(5, 3), P(6, 2)},
                     {P(6, 2), P(7, 1), P(8, 3), P(9, 3)},
                     {P(9, 3), P(10, 3), P(11, 4), P(12, 4)}});
  InterpolationProblem p;
  p.manifold = M;
  p.points = {P(0, 0), P(3, 1), P(6, 2), P(9, 3), P(12, 4)};
  MetricOptions options;
  options.eval_samples = 0;
  const auto clean = compute_metrics(fine, p, options);
  for (const auto& [k, v] : clean) EXPECT_TRUE(std::isfinite(v)) << k;
  EXPECT_GT(clean.at("c2_defect_max"), 0.1);  // the knots are C1, not C2

  // NaN jets at the middle knot t = 2: the first knot's defects are finite
  // and come first, so a max that drops NaN would report them.
  NaNAtOneKnot broken(fine, 2.0);
  const auto d = knot_defects(broken);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_TRUE(std::isfinite(d[0].velocity_jump) && std::isnan(d[1].velocity_jump) && std::isfinite(d[2].velocity_jump));
  const auto m = compute_metrics(broken, p, options);
  for (const char* k : {"c1_defect_max", "c2_defect_max", "c2_defect_rel", "c2_defect_cubic_max", "c2_defect_cubic_rel"})
    EXPECT_TRUE(std::isnan(m.at(k))) << k << " = " << m.at(k);
  EXPECT_EQ(m.at("msa"), clean.at("msa"));
  EXPECT_EQ(m.at("interp_err_max"), 0.0);

  // A NaN data point between finite ones: the interpolation error's maximum.
  InterpolationProblem q = p;
  q.points[2] = P(nan, 2);
  const auto mq = compute_metrics(fine, q, options);
  EXPECT_TRUE(std::isnan(mq.at("interp_err_max"))) << mq.at("interp_err_max");
  EXPECT_EQ(mq.at("interp_err_last"), 0.0);

  EXPECT_TRUE(std::isnan(numerics::max_or_nan(1.0, nan)) && std::isnan(numerics::max_or_nan(nan, 1.0)));
  EXPECT_EQ(numerics::max_or_nan(1.0, 2.0), 2.0);
  EXPECT_EQ(numerics::max_or_nan(2.0, 1.0), 2.0);
}

TEST(Generators, RandomWalkStepsAreExactlySigmaAndSeeded) {
  for (const char* spec : {"SO(3)", "SO(6)", "R^4"}) {
    auto M = make_manifold(spec);
    const GeneratedData a = generate_random_walk(*M, 20, 0.37, 42);
    const GeneratedData b = generate_random_walk(*M, 20, 0.37, 42);
    const GeneratedData c = generate_random_walk(*M, 20, 0.37, 43);
    ASSERT_EQ(a.points.size(), 21u);
    EXPECT_MAT_NEAR(a.points[0], M->identity(), 0.0);
    for (int k = 0; k < 20; ++k) {
      EXPECT_NEAR(M->distance(a.points[k], a.points[k + 1]), 0.37, 1e-13) << spec;
      EXPECT_EQ(M->check_point(a.points[k + 1], 1e-13), "");
      EXPECT_TRUE((a.points[k + 1].array() == b.points[k + 1].array()).all()) << "not bit-identical";
    }
    EXPECT_GT((a.points[5] - c.points[5]).norm(), 1e-3);
  }
}

TEST(Generators, RandomWalkIsPortable) {
  // Golden values from this implementation: mt19937_64 is specified by the
  // standard and the transforms are ours, so any machine with IEEE doubles
  // and a correctly rounded libm reproduces them bit for bit.
  const GeneratedData a = generate_random_walk(*make_special_orthogonal(3), 2, 0.5, 2019);
  std::ostringstream os;
  os.precision(17);
  os << a.points[2](0, 1) << " " << a.points[2](2, 0);
  EXPECT_EQ(os.str(), "0.069532752031541481 -0.022817692021792138");
}

TEST(Generators, PaperFig1MatchesTheShippedCsv) {
  const GeneratedData g = generate_paper_fig1();
  ASSERT_EQ(g.points.size(), 4u);
  EXPECT_DOUBLE_EQ(g.t0, 1.0);
  EXPECT_DOUBLE_EQ(g.dt, 4.0);
  std::ifstream in(std::string(RIEMBEZ_SOURCE_DIR) + "/configs/data/paper-fig1.csv");
  ASSERT_TRUE(in.good());
  std::string line;
  std::getline(in, line);  // header
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(static_cast<bool>(std::getline(in, line)));
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');
    EXPECT_DOUBLE_EQ(std::stod(cell), 1.0 + 4.0 * k);
    for (int i = 0; i < 9; ++i) {
      std::getline(ss, cell, ',');
      EXPECT_NEAR(g.points[k](i / 3, i % 3), std::stod(cell), 1e-15) << "point " << k << " entry " << i;
    }
  }
}

TEST(Generators, SmoothSamplesTheTruth) {
  auto M = make_special_orthogonal(4);
  const GeneratedData g = generate_smooth(*M, 10, 0.1, 3);
  ASSERT_EQ(g.points.size(), 11u);
  for (int k = 0; k <= 10; ++k) EXPECT_MAT_NEAR(g.points[k], g.truth(0.1 * k), 0.0);
  EXPECT_THROW(generate_smooth(*M, 10, 0.0, 3), InputError);
  EXPECT_THROW(generate_random_walk(*M, 0, 0.1, 3), InputError);
}

}  // namespace
}  // namespace riembez
