// Non-uniform times: the physical-time forms of the paper's constructions.
//
// The flat (R^m) systems are held to an independent dense minimisation of
// the energy measured on the curve itself, and to the curve's one-sided
// jets; the manifold methods to the flat systems on R^m, to each other
// (sa-c1-local against sa-c1), and to their own C1 property in physical
// time (shoemake and squad too: C1, not C2, on SO(3); their flat
// reductions are in test_so3_methods.cpp). Uniform times given one by one
// must reproduce the uniform curves.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "riembez/core/error.hpp"
#include "riembez/core/random.hpp"
#include "riembez/curves/bezier.hpp"
#include "riembez/curves/extrapolation.hpp"
#include "riembez/experiments/generators.hpp"
#include "riembez/experiments/io.hpp"
#include "riembez/methods/flat_paper.hpp"
#include "riembez/methods/method.hpp"
#include "riembez/methods/paper_composite.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

using ::testing::HasSubstr;

Eigen::MatrixXd random_data(int N, int m, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd P(N + 1, m);
  for (int k = 0; k <= N; ++k)
    for (int c = 0; c < m; ++c) P(k, c) = (k > 0 ? P(k - 1, c) : 0.0) + 2.0 * rng.uniform() - 1.0;
  return P;
}

/// Steps in [lo, hi], log-uniform.
std::vector<double> random_steps(int N, double lo, double hi, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> h;
  for (int s = 0; s < N; ++s) h.push_back(lo * std::pow(hi / lo, rng.uniform()));
  return h;
}

std::vector<double> knots_of(const std::vector<double>& steps, double t0 = 0.25) {
  std::vector<double> t{t0};
  for (double h : steps) t.push_back(t.back() + h);
  return t;
}

/// The composite curve (quadratic, cubics, quadratic) on R^m at the knots of
/// `steps`, from Bminus and Bplus as given.
BezierSpline flat_curve(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bm, const Eigen::MatrixXd& Bp,
                        const std::vector<double>& steps) {
  const int N = static_cast<int>(P.rows()) - 1;
  const auto pt = [](const Eigen::RowVectorXd& r) { return Mat(r.transpose()); };
  std::vector<std::vector<Mat>> seg;
  seg.push_back({pt(P.row(0)), pt(Bm.row(0)), pt(P.row(1))});
  for (int i = 1; i <= N - 2; ++i) seg.push_back({pt(P.row(i)), pt(Bp.row(i - 1)), pt(Bm.row(i)), pt(P.row(i + 1))});
  seg.push_back({pt(P.row(N - 1)), pt(Bp.row(N - 2)), pt(P.row(N))});
  return BezierSpline(make_euclidean(static_cast<int>(P.cols())), knots_of(steps), std::move(seg));
}

/// The plus points that make the curve C1 in physical time, in the test's
/// own words: the start velocity of segment j equals the end velocity of
/// segment j - 1 (degree k over duration h times the control polygon's
/// end leg).
Eigen::MatrixXd tied_plus(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bm, const std::vector<double>& h) {
  const int N = static_cast<int>(P.rows()) - 1;
  const auto degree = [N](int s) { return (s == 0 || s == N - 1) ? 2.0 : 3.0; };
  Eigen::MatrixXd Bp(N - 1, P.cols());
  for (int j = 1; j <= N - 1; ++j) {
    const Eigen::RowVectorXd v = degree(j - 1) / h[j - 1] * (P.row(j) - Bm.row(j - 1));
    Bp.row(j - 1) = P.row(j) + v * h[j] / degree(j);
  }
  return Bp;
}

/// int |gamma''|^2 dt measured on the curve: 3-point Gauss-Legendre per
/// segment (exact: |gamma''|^2 is a quadratic in t on each piece).
double measured_energy(const BezierSpline& c) {
  const double g = std::sqrt(0.6) / 2.0;
  const double nodes[3] = {0.5 - g, 0.5, 0.5 + g}, weights[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  double e = 0.0;
  for (int s = 0; s < c.segment_count(); ++s) {
    const double a = c.knot(s), h = c.knot(s + 1) - a;
    for (int q = 0; q < 3; ++q) e += weights[q] * h * c.jet(a + nodes[q] * h, Side::Right).acceleration.squaredNorm();
  }
  return e;
}

/// The largest one-sided velocity and acceleration jumps over the interior
/// knots, relative to the largest velocity and acceleration seen there.
std::pair<double, double> knot_jumps(const Curve& c) {
  const std::vector<double> b = c.breakpoints();
  const Manifold& M = c.manifold();
  double dv = 0, da = 0, sv = 0, sa = 0;
  for (std::size_t k = 1; k + 1 < b.size(); ++k) {
    CurveJet l = c.jet(b[k], Side::Left);
    const CurveJet r = c.jet(b[k], Side::Right);
    if ((l.value - r.value).norm() > 1e-12) {
      // Two representations of one point (Gr(n,k): two bases of the plane):
      // compare the vectors at the same representative.
      l.velocity = M.transport(l.value, r.value, l.velocity);
      l.acceleration = M.transport(l.value, r.value, l.acceleration);
    }
    dv = std::max(dv, (l.velocity - r.velocity).norm());
    da = std::max(da, (l.acceleration - r.acceleration).norm());
    sv = std::max({sv, l.velocity.norm(), r.velocity.norm()});
    sa = std::max({sa, l.acceleration.norm(), r.acceleration.norm()});
  }
  return {dv / std::max(sv, 1e-300), da / std::max(sa, 1e-300)};
}

// ------------------------------------------------------------------ flat --

TEST(FlatSteps, UnitStepsGiveThePapersSystem) {
  // Half the Hessian is twice the paper's A (whose energy is 2 y'Ay - 4 y'Cp).
  for (int N : {3, 4, 5, 9}) {
    const flat::StepBands b = flat::msa_step_bands(std::vector<double>(static_cast<std::size_t>(N), 1.0));
    const Eigen::MatrixXd A = flat::msa_matrix_A(N), C = flat::msa_matrix_C(N);
    for (int r = 0; r < N - 1; ++r) {
      EXPECT_NEAR(b.diag(r), 2.0 * A(r, r), 1e-12) << "N " << N << " row " << r;
      if (r > 0) {
        EXPECT_NEAR(b.sub(r), 2.0 * A(r, r - 1), 1e-12);
      }
      if (r + 1 < N - 1) {
        EXPECT_NEAR(b.sup(r), 2.0 * A(r, r + 1), 1e-12);
      }
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.rhs(r, c), 2.0 * C(r, r + c), 1e-12) << "N " << N << " row " << r;
    }
  }
}

TEST(FlatSteps, ACommonStepReproducesTheUniformCurves) {
  for (int N : {3, 4, 12}) {
    const Eigen::MatrixXd P = random_data(N, 3, 100 + N);
    for (double h : {1.0, 0.37, 250.0}) {
      const std::vector<double> steps(static_cast<std::size_t>(N), h);
      const Eigen::MatrixXd c1 = flat::c1_msa_controls(P), c1s = flat::c1_msa_controls(P, steps);
      const Eigen::MatrixXd c2 = flat::c2_exact_controls(P), c2s = flat::c2_exact_controls(P, steps);
      EXPECT_LE((c1 - c1s).norm(), 1e-13 * c1.norm()) << "N " << N << " h " << h;
      EXPECT_LE((c2 - c2s).norm(), 1e-13 * c2.norm()) << "N " << N << " h " << h;
      EXPECT_LE((flat::c1_plus_from_minus(P, c1) - flat::c1_plus_from_minus(P, c1, steps)).norm(), 1e-13 * c1.norm());
    }
  }
}

TEST(FlatSteps, MsaOptimumEqualsADenseMinimisationOfTheMeasuredEnergy) {
  // E(x) over x = (b_1^-, ..., b_{N-1}^-) (one coordinate) is measured on the
  // curve by quadrature; being quadratic, its Hessian and gradient follow
  // from values at 0, e_a and e_a + e_b, and the dense minimiser must be the
  // banded one.
  for (int N : {3, 4, 6, 9}) {
    for (const auto& [lo, hi] : {std::pair{0.5, 2.0}, std::pair{0.01, 10.0}}) {
      const std::vector<double> h = random_steps(N, lo, hi, 7 * N);
      const Eigen::MatrixXd P = random_data(N, 1, 11 * N);
      const int n = N - 1;
      const auto energy = [&](const Eigen::VectorXd& x) {
        const Eigen::MatrixXd Bm = x;
        return measured_energy(flat_curve(P, Bm, tied_plus(P, Bm, h), h));
      };
      const double e0 = energy(Eigen::VectorXd::Zero(n));
      Eigen::VectorXd e1(n);
      for (int a = 0; a < n; ++a) e1(a) = energy(Eigen::VectorXd::Unit(n, a));
      Eigen::MatrixXd H(n, n);
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
          H(a, b) = energy(Eigen::VectorXd::Unit(n, a) + Eigen::VectorXd::Unit(n, b)) - e1(a) - e1(b) + e0;
      // E(x) = x'Hx/2 + g'x + e0 with g_a = E(e_a) - e0 - H_aa/2.
      Eigen::VectorXd g(n);
      for (int a = 0; a < n; ++a) g(a) = e1(a) - e0 - 0.5 * H(a, a);
      const Eigen::VectorXd dense = H.ldlt().solve(-g);
      const Eigen::MatrixXd banded = flat::c1_msa_controls(P, h);
      EXPECT_LE((banded.col(0) - dense).norm(), 1e-7 * (1.0 + dense.norm())) << "N " << N << " steps in [" << lo << ", "
                                                                            << hi << "]";
      // The closed-form energy is the measured one.
      EXPECT_NEAR(flat::composite_energy(P, banded, flat::c1_plus_from_minus(P, banded, h), h), energy(banded.col(0)),
                  1e-9 * energy(banded.col(0)));
    }
  }
}

TEST(FlatSteps, WeightsRowsAndWindowsAreRowsOfTheSolve) {
  const int N = 40;
  for (const std::vector<double>& h :
       {random_steps(N, 0.1, 10.0, 3), random_steps(N, 1e-3, 1e3, 4), [] {
          std::vector<double> g;  // geometric spacing, ratio 1e6 end to end
          for (int s = 0; s < 40; ++s) g.push_back(std::pow(1e6, s / 39.0));
          return g;
        }()}) {
    const Eigen::MatrixXd P = random_data(N, 2, 5);
    const Eigen::MatrixXd B = flat::c1_msa_controls(P, h);
    // A short step next to a long one throws the control points far out
    // (the ties scale by the step ratio): rounding is relative to them.
    const double scale = B.norm();
    for (int i = 1; i <= N - 1; ++i) {
      const Eigen::VectorXd w = flat::msa_weights_row(h, i);
      EXPECT_NEAR(w.sum(), 1.0, 1e-10) << "constant data are reproduced";
      EXPECT_LE((w.transpose() * P - B.row(i - 1)).norm(), 1e-13 * scale) << "row " << i;
      const flat::WeightWindow win = flat::msa_weights_window(h, i, 4);
      Eigen::RowVectorXd y = Eigen::RowVectorXd::Zero(2);
      for (Eigen::Index j = 0; j < win.weights.size(); ++j) y += win.weights(j) * P.row(win.k_begin + j);
      EXPECT_LE((y - B.row(i - 1)).norm(), 1e-13 * scale) << "window, row " << i;
    }
  }
}

TEST(FlatSteps, ExactC2IsC2InPhysicalTimeAndTheMsaOptimumIsC1) {
  for (int N : {3, 4, 7, 20}) {
    // Moderate steps, then neighbours up to 1e6 apart (rounding grows with the ratio).
    for (const auto& [h, tol] : {std::pair{random_steps(N, 0.2, 5.0, 40 + N), 1e-12},
                                 std::pair{random_steps(N, 1e-3, 1e3, 50 + N), 1e-10}}) {
      const Eigen::MatrixXd P = random_data(N, 2, 60 + N);
      const Eigen::MatrixXd B2 = flat::c2_exact_controls(P, h);
      const BezierSpline c2 = flat_curve(P, B2, flat::c1_plus_from_minus(P, B2, h), h);
      const auto [v2, a2] = knot_jumps(c2);
      EXPECT_LE(v2, tol) << "N " << N;
      EXPECT_LE(a2, 100 * tol) << "N " << N;
      const Eigen::MatrixXd B1 = flat::c1_msa_controls(P, h);
      const auto [v1, a1] = knot_jumps(flat_curve(P, B1, flat::c1_plus_from_minus(P, B1, h), h));
      EXPECT_LE(v1, tol) << "N " << N;
      EXPECT_GT(a1, 1e-6) << "the C1 optimum is not C2 (else this test checks nothing)";
      for (int k = 0; k <= N; ++k)
        EXPECT_LE((c2.evaluate(c2.knot(k)) - Mat(P.row(k).transpose())).norm(), 1e-12 * (1.0 + P.norm()));
    }
  }
}

TEST(FlatSteps, RefusesBadSteps) {
  const Eigen::MatrixXd P = random_data(4, 1, 1);
  EXPECT_THROW(flat::c1_msa_controls(P, {1.0, 1.0, 1.0}), MethodError);  // 3 steps for 5 points
  EXPECT_THROW(flat::c1_msa_controls(P, {1.0, 0.0, 1.0, 1.0}), MethodError);
  EXPECT_THROW(flat::c2_exact_controls(P, {1.0, NAN, 1.0, 1.0}), MethodError);
}

// ------------------------------------------------------------- BezierSpline --

TEST(NonUniformBezierSpline, DerivativesAreInPhysicalTime) {
  // Finite differences in t of the value against the jet's velocity, on a
  // short and a long segment, on R^2 and SO(3) (the SO(3) kernel scales its
  // derivatives per point).
  for (const char* spec : {"R^2", "SO(3)"}) {
    const ManifoldPtr M = make_manifold(spec);
    const std::vector<Mat> pts = testing::random_walk(*M, 9, 0.4, 9);
    std::vector<std::vector<Mat>> seg;
    for (int s = 0; s < 3; ++s) seg.push_back({pts[3 * s], pts[3 * s + 1], pts[3 * s + 2], pts[3 * s + 3]});
    const BezierSpline c(M, {0.0, 0.01, 2.0, 2.5}, seg);
    for (double t : {0.004, 1.3, 2.2}) {
      const double e = 1e-6 * (t < 0.01 ? 0.01 : 1.0);
      const Mat fd = (c.evaluate(t + e) - c.evaluate(t - e)) / (2.0 * e);
      const CurveJet j = c.jet(t, Side::Right);
      EXPECT_LE((fd - j.velocity).norm(), 1e-6 * j.velocity.norm()) << spec << " t " << t;
      const CurveSamples s = c.evaluate_batch({t}, 2, Side::Right);
      EXPECT_LE((Eigen::Map<const Mat>(s.velocity.data(), M->rows(), M->cols()) - j.velocity).norm(),
                1e-12 * j.velocity.norm())
          << spec;
      EXPECT_LE((Eigen::Map<const Mat>(s.acceleration.data(), M->rows(), M->cols()) - j.acceleration).norm(),
                1e-11 * (1.0 + j.acceleration.norm()))
          << spec;
    }
    EXPECT_MAT_NEAR(c.evaluate(0.01), pts[3], 0.0);
    EXPECT_MAT_NEAR(c.evaluate(2.5), pts[9], 0.0);
    EXPECT_THROW(c.evaluate(2.6), MethodError);
  }
  const ManifoldPtr R1 = make_euclidean(1);
  const std::vector<Mat> a{Mat::Zero(1, 1), Mat::Ones(1, 1)};
  EXPECT_THROW(BezierSpline(R1, std::vector<double>{0.0, 0.0}, std::vector<std::vector<Mat>>{a}), MethodError);
  EXPECT_THROW(BezierSpline(R1, std::vector<double>{0.0, 1.0, 2.0}, std::vector<std::vector<Mat>>{a}), MethodError);
}

// ----------------------------------------------------------------- methods --

InterpolationProblem problem_on(const std::string& spec, int N, double sigma, std::uint64_t seed,
                                const std::vector<double>& times) {
  InterpolationProblem p;
  p.manifold = make_manifold(spec);
  p.points = testing::random_walk(*p.manifold, N, sigma, seed);
  p.times = times;
  return p;
}

/// Jittered times with a gap: the shapes of real sensor logs.
std::vector<double> jittered_times(int N, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> t{3.0};
  for (int k = 0; k < N; ++k) t.push_back(t.back() + (k == N / 2 ? 6.0 : 0.6 + 0.8 * rng.uniform()));
  return t;
}

/// Jittered times without a gap (neighbouring steps within a factor 2): the
/// forward recursions multiply their control legs by the step ratio at
/// every knot, so a gap of 6 steps sends them past the cut locus at once.
std::vector<double> gentle_times(int N, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> t{1.5};
  for (int k = 0; k < N; ++k) t.push_back(t.back() + 0.7 + 0.7 * rng.uniform());
  return t;
}

std::vector<Mat> minus_points(const Solution& s) {
  std::vector<Mat> z;
  for (std::size_t j = 0; j < s.control_points.size(); j += 2) z.push_back(s.control_points.matrix(j));
  return z;
}

TEST(NonUniformMethods, SaC1OnRmIsTheFlatPhysicalTimeOptimum) {
  const int N = 12;
  const std::vector<double> times = jittered_times(N, 1);
  for (const char* method : {"sa-c1", "sa-c1-local"}) {
    const InterpolationProblem p = problem_on("R^3", N, 0.7, 2, times);
    const Solution s = MethodRegistry::builtin().get(method).solve(p);
    Eigen::MatrixXd P(N + 1, 3);
    for (int k = 0; k <= N; ++k) P.row(k) = p.points[static_cast<std::size_t>(k)].transpose();
    const Eigen::MatrixXd B = flat::c1_msa_controls(P, p.nonuniform_steps());
    const std::vector<Mat> z = minus_points(s);
    ASSERT_EQ(z.size(), static_cast<std::size_t>(N - 1));
    for (int j = 1; j <= N - 1; ++j)
      EXPECT_LE((z[static_cast<std::size_t>(j) - 1].transpose() - B.row(j - 1)).norm(), 1e-12 * P.norm()) << method;
    EXPECT_EQ(s.curve->t_begin(), times.front());
    EXPECT_EQ(s.curve->t_end(), times.back());
    EXPECT_LE(knot_jumps(*s.curve).first, 1e-12) << method;
  }
}

TEST(NonUniformMethods, SaC1IsC1InPhysicalTimeOnCurvedSpaces) {
  const int N = 15;
  for (const char* spec : {"SO(3)", "S^2", "SPD(3)", "SO(5)"}) {
    const InterpolationProblem p = problem_on(spec, N, 0.4, 3, jittered_times(N, 4));
    const Solution a = MethodRegistry::builtin().get("sa-c1").solve(p);
    const Solution b = MethodRegistry::builtin().get("sa-c1-local").solve(p);
    EXPECT_LE(knot_jumps(*a.curve).first, 1e-9) << spec;
    for (int k = 0; k <= N; ++k)
      EXPECT_LE(p.manifold->distance(a.curve->evaluate(p.time(k)), p.points[static_cast<std::size_t>(k)]), 1e-12)
          << spec << " knot " << k;
    const std::vector<Mat> za = minus_points(a), zb = minus_points(b);
    for (std::size_t j = 0; j < za.size(); ++j) EXPECT_LE((za[j] - zb[j]).norm(), 1e-12) << spec << " sa-c1-local";
  }
}

TEST(NonUniformMethods, ShoemakeAndSquadAreC1InPhysicalTimeNotC2AndInterpolate) {
  // Generic SO(3) data on jittered, gapped (every fifth step 20 times the
  // others) and geometric times: the velocities match at every knot to
  // round-off (shoemake: b_n is a_n reflected through q_n; squad: its e_i),
  // the accelerations do not.
  const int N = 14;
  const std::vector<std::pair<std::string, std::vector<double>>> spacings = {
      {"jitter", jittered_times(N, 61)},
      {"gaps-20", spaced_times(TimeSpacing::Gaps, 20.0, N, 62)},
      {"geometric-1.3", spaced_times(TimeSpacing::Geometric, 1.3, N, 63)}};
  for (const char* method : {"shoemake", "squad"}) {
    for (const auto& [spacing, times] : spacings) {
      const InterpolationProblem p = problem_on("SO(3)", N, 0.4, 60, times);
      const Solution s = MethodRegistry::builtin().get(method).solve(p);
      const auto [dv, da] = knot_jumps(*s.curve);
      double at_keys = 0.0;
      for (int k = 0; k <= N; ++k)
        at_keys = std::max(at_keys,
                           p.manifold->distance(s.curve->evaluate(p.time(k)), p.points[static_cast<std::size_t>(k)]));
      std::printf("%-8s %-13s C1 jump %.1e  C2 jump %.2e (relative)  at the keys %.1e\n", method, spacing.c_str(), dv,
                  da, at_keys);
      EXPECT_LE(dv, 1e-12) << method << " " << spacing;
      EXPECT_GE(da, 1e-2) << method << " " << spacing << " is C1, not C2";
      EXPECT_LE(at_keys, 1e-12) << method << " " << spacing;
      EXPECT_EQ(s.curve->t_begin(), times.front());
      EXPECT_EQ(s.curve->t_end(), times.back());
    }
  }
}

TEST(NonUniformMethods, ShoemakeNotesAMidpointPastAHalfTurnAndStaysC1) {
  // A step 60 times its neighbours next to steps of 0.5 rad: the
  // three-point rule carries the short chord's rate over the long step,
  // past a half turn of S^3, where slerp's principal log cannot reach.
  const int N = 10;
  std::vector<double> times{0.0};
  for (int k = 0; k < N; ++k) times.push_back(times.back() + (k == 4 ? 60.0 : 1.0));
  const InterpolationProblem p = problem_on("SO(3)", N, 0.5, 64, times);
  const Solution s = MethodRegistry::builtin().get("shoemake").solve(p);
  bool noted = false;
  for (const std::string& n : s.notes) noted = noted || n.find("past a half turn of S^3 from q_") != std::string::npos;
  EXPECT_TRUE(noted);
  EXPECT_LE(knot_jumps(*s.curve).first, 1e-12);
  const Solution even = MethodRegistry::builtin().get("shoemake").solve(problem_on("SO(3)", N, 0.5, 64, {}));
  for (const std::string& n : even.notes) EXPECT_EQ(n.find("half turn"), std::string::npos) << n;
}

TEST(NonUniformMethods, ShoemakeAndSquadOnEqualStepsAreTheUniformConstructionBitForBit) {
  // Times given one by one whose steps are exactly equal (t0 = 2, dt = 0.5:
  // every knot exact in binary) take the printed uniform formulas key by
  // key: the control points are the uniform ones, bit for bit. A single
  // unequal step changes the two keys beside it only.
  const int N = 10;
  InterpolationProblem u = problem_on("SO(3)", N, 0.5, 8, {});
  u.t0 = 2.0;
  u.dt = 0.5;
  InterpolationProblem g = u;
  g.times = u.knot_times();
  InterpolationProblem one = g;
  for (int k = 6; k <= N; ++k) one.times[static_cast<std::size_t>(k)] += 0.125;  // step 5 is 0.625
  for (const char* method : {"shoemake", "squad"}) {
    const Solution su = MethodRegistry::builtin().get(method).solve(u);
    const Solution sg = MethodRegistry::builtin().get(method).solve(g);
    const Solution so = MethodRegistry::builtin().get(method).solve(one);
    ASSERT_EQ(su.control_points.size(), sg.control_points.size());
    for (std::size_t j = 0; j < su.control_points.size(); ++j) {
      EXPECT_EQ((su.control_points.matrix(j) - sg.control_points.matrix(j)).norm(), 0.0) << method << " " << j;
      // shoemake: a_i, b_{i+1} of segment i at 2i, 2i + 1; squad: s_i at i.
      const int key = std::string(method) == "squad" ? static_cast<int>(j) : static_cast<int>((j + 1) / 2);
      const double d = (su.control_points.matrix(j) - so.control_points.matrix(j)).norm();
      if (key == 5 || key == 6) {
        EXPECT_GT(d, 1e-6) << method << " control point " << j << " (key " << key << ")";
      } else {
        EXPECT_EQ(d, 0.0) << method << " control point " << j << " (key " << key << ")";
      }
    }
  }
}

TEST(NonUniformMethods, UniformTimesGivenOneByOneReproduceTheUniformCurve) {
  // The forward recursions (sa-c2, sa-c2-shoot, popiel-noakes) at the small
  // N where they exist; every other method at N = 10.
  const std::vector<std::pair<const char*, bool>> cases = {
      {"sa-c1", false},       {"sa-c1-local", false}, {"rotation-spline", false}, {"sa-c2-exact", false},
      {"msa-ceres", false},   {"riemannian-cubic", false}, {"shoemake", false},  {"squad", false},
      {"sa-c2", true},        {"sa-c2-shoot", true},  {"popiel-noakes", true}};
  for (const auto& [method, fwd] : cases) {
    const int N = fwd ? 5 : 10;
    InterpolationProblem u = problem_on("SO(3)", N, fwd ? 0.1 : 0.5, fwd ? 46 : 5, {});
    u.t0 = 2.0;
    u.dt = 0.5;
    InterpolationProblem g = u;
    g.times = u.knot_times();
    const Solution su = MethodRegistry::builtin().get(method).solve(u);
    const Solution sg = MethodRegistry::builtin().get(method).solve(g);
    for (double t = 2.0; t <= 2.0 + 0.5 * N; t += 0.1237)
      EXPECT_LE((su.curve->evaluate(t) - sg.curve->evaluate(t)).norm(), 1e-12) << method << " t " << t;
    const CurveJet ju = su.curve->jet(3.3, Side::Right), jg = sg.curve->jet(3.3, Side::Right);
    EXPECT_LE((ju.velocity - jg.velocity).norm(), 1e-11 * ju.velocity.norm()) << method;
  }
}

TEST(NonUniformMethods, SaC2ExactOnRmIsTheFlatPhysicalTimeSolve) {
  for (int N : {3, 4, 11}) {
    std::vector<double> times = jittered_times(N, 30 + N);
    const InterpolationProblem p = problem_on("R^2", N, 0.8, 31, times);
    const Solution s = MethodRegistry::builtin().get("sa-c2-exact").solve(p);
    EXPECT_EQ(s.status, "ok");
    Eigen::MatrixXd P(N + 1, 2);
    for (int k = 0; k <= N; ++k) P.row(k) = p.points[static_cast<std::size_t>(k)].transpose();
    const Eigen::MatrixXd B = flat::c2_exact_controls(P, p.nonuniform_steps());
    const std::vector<Mat> z = minus_points(s);
    for (int j = 1; j <= N - 1; ++j)
      EXPECT_LE((z[static_cast<std::size_t>(j) - 1].transpose() - B.row(j - 1)).norm(), 1e-11 * P.norm()) << "N " << N;
  }
}

TEST(NonUniformMethods, SaC2ExactIsC2InPhysicalTimeFromEveryStart) {
  const int N = 14;
  for (const char* spec : {"SO(3)", "S^2", "SPD(3)", "SO(4)", "H^2", "Gr(4,2)"}) {
    InterpolationProblem p = problem_on(spec, N, 0.35, 32, jittered_times(N, 33));
    std::vector<Mat> first;
    for (const char* start : {"auto", "sa-c1", "window", "catmull-rom", "zero"}) {
      p.options = Options(std::map<std::string, std::string>{{"start", start}});
      const Solution s = MethodRegistry::builtin().get("sa-c2-exact").solve(p);
      EXPECT_EQ(s.status, "ok") << spec << " start " << start;
      const auto [dv, da] = knot_jumps(*s.curve);
      EXPECT_LE(dv, 1e-10) << spec << " start " << start;
      EXPECT_LE(da, 1e-8) << spec << " start " << start;
      const std::vector<Mat> z = minus_points(s);
      if (first.empty()) first = z;
      for (std::size_t j = 0; j < z.size(); ++j) EXPECT_LE((z[j] - first[j]).norm(), 1e-9) << spec << " start " << start;
    }
  }
}

TEST(NonUniformMethods, MsaCeresOnRmIsTheFlatOptimumAndNeverEndsAboveItsStart) {
  const int N = 9;
  const InterpolationProblem p = problem_on("R^2", N, 0.8, 34, jittered_times(N, 35));
  const Solution s = MethodRegistry::builtin().get("msa-ceres").solve(p);
  EXPECT_EQ(s.status, "ok");
  Eigen::MatrixXd P(N + 1, 2);
  for (int k = 0; k <= N; ++k) P.row(k) = p.points[static_cast<std::size_t>(k)].transpose();
  const Eigen::MatrixXd B = flat::c1_msa_controls(P, p.nonuniform_steps());
  const std::vector<Mat> z = minus_points(s);
  for (int j = 1; j <= N - 1; ++j)
    EXPECT_LE((z[static_cast<std::size_t>(j) - 1].transpose() - B.row(j - 1)).norm(), 1e-8 * B.norm()) << j;
  for (const char* spec : {"SO(3)", "S^2"}) {
    const InterpolationProblem q = problem_on(spec, N, 0.6, 36, jittered_times(N, 37));
    const Solution c = MethodRegistry::builtin().get("msa-ceres").solve(q);
    EXPECT_EQ(c.status, "ok") << spec;
    EXPECT_LE(c.extra.at("msa_final"), c.extra.at("msa_start")) << spec;
    EXPECT_LE(knot_jumps(*c.curve).first, 1e-9) << spec << ": C1 in physical time";
  }
}

/// Data points 0..N-1 interpolated at their times (the forward recursions
/// of the paper move R_N; Popiel-Noakes interpolates it too).
void expect_interpolates(const Solution& s, const InterpolationProblem& p, int upto, const std::string& what) {
  for (int k = 0; k <= upto; ++k)
    EXPECT_LE(p.manifold->distance(s.curve->evaluate(p.time(k)), p.points[static_cast<std::size_t>(k)]), 1e-12)
        << what << " knot " << k;
}

TEST(NonUniformMethods, ForwardRecursionsOnRmAreC2InPhysicalTime) {
  // On R^m the lifted recursions are the flat physical-time ones, so each
  // curve is C2 at every knot (measured on its jets); sa-c2-shoot, once its
  // end point lands on R_N, is the unique exact C2 interpolant of the
  // paper's segment structure: sa-c2-exact's.
  const int N = 7;
  const InterpolationProblem p = problem_on("R^2", N, 0.8, 40, gentle_times(N, 41));
  for (const char* method : {"sa-c2", "sa-c2-shoot", "popiel-noakes"}) {
    const Solution s = MethodRegistry::builtin().get(method).solve(p);
    EXPECT_EQ(s.status, "ok") << method;
    const auto [dv, da] = knot_jumps(*s.curve);
    EXPECT_LE(dv, 1e-12) << method;
    EXPECT_LE(da, 1e-10) << method;
    expect_interpolates(s, p, std::string(method) == "sa-c2" ? N - 1 : N, method);
    EXPECT_EQ(s.curve->t_end(), p.times.back()) << method;
  }
  Eigen::MatrixXd P(N + 1, 2);
  for (int k = 0; k <= N; ++k) P.row(k) = p.points[static_cast<std::size_t>(k)].transpose();
  const Eigen::MatrixXd B = flat::c2_exact_controls(P, p.nonuniform_steps());
  const std::vector<Mat> z = minus_points(MethodRegistry::builtin().get("sa-c2-shoot").solve(p));
  for (int j = 1; j <= N - 1; ++j)
    EXPECT_LE((z[static_cast<std::size_t>(j) - 1].transpose() - B.row(j - 1)).norm(), 1e-8 * B.norm()) << j;
  // The paper's recursion itself, in the test's own words: from b_1^- of
  // the C1 optimum, b_{i+1}^- solves the physical-time C2 condition
  // k_{i-1}(k_{i-1}-1)(a - 2b + p)/h_{i-1}^2 = k_i(k_i-1)(p - 2b^+ + c)/h_i^2.
  const std::vector<double> h = p.nonuniform_steps();
  const Eigen::MatrixXd B1 = flat::c1_msa_controls(P, h);
  const auto degree = [N](int seg) { return (seg == 0 || seg == N - 1) ? 2.0 : 3.0; };
  Eigen::MatrixXd Bm(N - 1, 2), Bp(N - 1, 2);
  Bm.row(0) = B1.row(0);
  Eigen::RowVectorXd moved;
  for (int i = 1; i <= N - 1; ++i) {
    const double kl = degree(i - 1), kr = degree(i);
    const Eigen::RowVectorXd pi = P.row(i), b = Bm.row(i - 1);
    Bp.row(i - 1) = pi + (kl * h[i]) / (kr * h[i - 1]) * (pi - b);
    const Eigen::RowVectorXd a = i == 1 ? Eigen::RowVectorXd(P.row(0)) : Eigen::RowVectorXd(Bp.row(i - 2));
    const Eigen::RowVectorXd c = 2.0 * Bp.row(i - 1) - pi +
                                 (kl * (kl - 1.0)) / (kr * (kr - 1.0)) * (h[i] * h[i]) / (h[i - 1] * h[i - 1]) *
                                     (a - 2.0 * b + pi);
    if (i < N - 1) Bm.row(i) = c;
    else moved = c;
  }
  const Solution s = MethodRegistry::builtin().get("sa-c2").solve(p);
  const std::vector<Mat> zs = minus_points(s);
  for (int j = 1; j <= N - 1; ++j)
    EXPECT_LE((zs[static_cast<std::size_t>(j) - 1].transpose() - Bm.row(j - 1)).norm(), 1e-11 * P.norm()) << j;
  ASSERT_EQ(s.moved_points.size(), 1u);
  EXPECT_LE((s.moved_points[0].moved.transpose() - moved).norm(), 1e-10 * P.norm());
}

TEST(NonUniformMethods, PopielNoakesIsExactlyC2InPhysicalTimeOnCurvedSpaces) {
  // Small N: the recursion multiplies perturbations by ~3.7 (and the step
  // ratio) per knot until it leaves the injectivity radius.
  const int N = 4;
  for (const char* spec : {"SO(3)", "S^2", "SPD(3)", "SO(4)", "H^2", "Gr(4,2)"}) {
    for (const char* start : {"natural-chord", "three-point"}) {
      InterpolationProblem p = problem_on(spec, N, 0.1, 42, gentle_times(N, 43));
      if (std::string(start) == "three-point" && !p.manifold->is_lie_group()) continue;
      p.options = Options(std::map<std::string, std::string>{{"start", start}});
      Solution s;
      try {
        s = MethodRegistry::builtin().get("popiel-noakes").solve(p);
      } catch (const std::exception& e) {
        ADD_FAILURE() << spec << " " << start << ": " << e.what();
        continue;
      }
      const auto [dv, da] = knot_jumps(*s.curve);
      EXPECT_LE(dv, 1e-10) << spec << " " << start;
      EXPECT_LE(da, 1e-9) << spec << " " << start;
      expect_interpolates(s, p, N, std::string(spec) + " " + start);
    }
  }
}

TEST(NonUniformMethods, SaC2IsC1AndCloseToC2InPhysicalTime) {
  // The lift is exact on flat space; on curved data its C2 defect in
  // physical time is a curvature term, far below the jump by the squared
  // step ratio of the same recursion run on unit knots.
  const int N = 5;
  for (const char* spec : {"SO(3)", "S^2", "SPD(3)"}) {
    const InterpolationProblem p = problem_on(spec, N, 0.1, 44, gentle_times(N, 45));
    const Solution s = MethodRegistry::builtin().get("sa-c2").solve(p);
    InterpolationProblem q = p;
    q.options = Options(std::map<std::string, std::string>{{kParametrisationKey, "unit"}});
    const Solution u = MethodRegistry::builtin().get("sa-c2").solve(q);
    const auto [dv, da] = knot_jumps(*s.curve);
    const double da_unit = knot_jumps(*u.curve).second;
    EXPECT_LE(dv, 1e-10) << spec;
    EXPECT_LE(da, 0.05 * da_unit) << spec << ": physical-time defect " << da << ", unit-knot " << da_unit;
    expect_interpolates(s, p, N - 1, spec);
  }
}

TEST(NonUniformMethods, SaC2ShootLandsOnTheLastPointOnCurvedSpaces) {
  const int N = 4;
  for (const char* spec : {"SO(3)", "S^2"}) {
    const InterpolationProblem p = problem_on(spec, N, 0.1, 46, gentle_times(N, 47));
    const Solution s = MethodRegistry::builtin().get("sa-c2-shoot").solve(p);
    EXPECT_EQ(s.status, "ok") << spec;
    ASSERT_EQ(s.moved_points.size(), 1u);
    EXPECT_LE(p.manifold->distance(s.moved_points[0].moved, p.points.back()), 1e-9) << spec;
    EXPECT_LE(knot_jumps(*s.curve).first, 1e-10) << spec;
  }

}

TEST(NonUniformMethods, RiemannianCubicConvergesToTheNaturalSplineInPhysicalTime) {
  // The discrete spline on each segment's own grid step converges (O(h^2))
  // to the natural cubic spline in physical time: sa-c2-exact with natural
  // ends on R^m, the exact minimiser of int |gamma''|^2 dt.
  const int N = 6;
  for (const char* spec : {"R^2", "SO(3)"}) {
    InterpolationProblem p = problem_on(spec, N, 0.5, 48, jittered_times(N, 49));
    InterpolationProblem q = p;
    q.ends.kind = EndKind::Natural;
    const Solution exact = MethodRegistry::builtin().get("sa-c2-exact").solve(q);
    double err[2] = {0.0, 0.0};
    for (int r = 0; r < 2; ++r) {
      p.options = Options(std::map<std::string, std::string>{{"points_per_segment", r == 0 ? "8" : "16"}});
      const Solution s = MethodRegistry::builtin().get("riemannian-cubic").solve(p);
      EXPECT_EQ(s.status, "ok") << spec;
      EXPECT_EQ(s.curve->t_end(), p.times.back());
      expect_interpolates(s, p, N, spec);
      for (double t = p.times.front(); t <= p.times.back(); t += 0.0917)
        err[r] = std::max(err[r], p.manifold->distance(s.curve->evaluate(t), exact.curve->evaluate(t)));
      EXPECT_LE(knot_jumps(*s.curve).first, 1e-9) << spec << ": C1 in physical time";
    }
    EXPECT_LE(err[1], 0.4 * err[0]) << spec << ": K = 8 " << err[0] << ", K = 16 " << err[1];
    EXPECT_LE(err[1], 5e-3) << spec;
  }
}

TEST(NonUniformMethods, AWrappedTieIsNotedOrRefused) {
  // Every fifth step 20 times the others (sweep-times' gaps-20, seed 1): the
  // physical-time tie throws Z_j^+ past the cut locus of R_j on S^2.
  InterpolationProblem p;
  p.manifold = make_manifold("S^2");
  p.points = generate_random_walk(*p.manifold, 16, 0.3, 1).points;
  p.times = spaced_times(TimeSpacing::Gaps, 20.0, 16, 1);
  const Solution a = MethodRegistry::builtin().get("sa-c1").solve(p);
  std::vector<Mat> z;
  for (std::size_t j = 0; j < a.control_points.size(); j += 2) z.push_back(a.control_points.matrix(j));
  const int j = paper::wrapped_tie(*p.manifold, p.points, z, p.nonuniform_steps());
  ASSERT_GE(j, 1) << "the data no longer wrap a tie: this test checks nothing";
  EXPECT_GT(knot_jumps(*a.curve).first, 0.1) << "the wrapped tie breaks C1";
  bool noted = false;
  for (const std::string& n : a.notes) noted = noted || n.find("past the cut locus of R_" + std::to_string(j)) != std::string::npos;
  EXPECT_TRUE(noted) << "sa-c1 says where its curve is not C1";
  const Solution m = MethodRegistry::builtin().get("msa-ceres").solve(p);
  EXPECT_EQ(m.status, "not_converged");
  EXPECT_EQ(paper::wrapped_tie(*p.manifold, p.points, z, {}), -1) << "the uniform ties do not wrap";
}

TEST(NonUniformMethods, MethodsWithoutANonUniformFormRefuseAndNameTheOnesThatHaveIt) {
  const MethodRegistry& reg = MethodRegistry::builtin();
  int with = 0;
  for (const std::string& name : reg.names()) {
    const Method& m = reg.get(name);
    InterpolationProblem p = problem_on("SO(3)", 5, 0.1, 6, gentle_times(5, 7));
    if (m.nonuniform_times()) {
      ++with;
      EXPECT_NO_THROW(m.solve(p)) << name;
      continue;
    }
    try {
      m.solve(p);
      ADD_FAILURE() << name << " accepted non-uniform times without a non-uniform form";
    } catch (const MethodError& e) {
      EXPECT_THAT(std::string(e.what()), HasSubstr("not uniformly spaced")) << name;
      EXPECT_THAT(std::string(e.what()), HasSubstr("sa-c1")) << name;
    }
  }
  EXPECT_EQ(with, static_cast<int>(reg.names().size()) - 1) << "every method but sa-c2-printed";
  for (const char* name : {"sa-c1", "sa-c2", "sa-c2-exact", "sa-c2-shoot", "popiel-noakes", "riemannian-cubic",
                           "rotation-spline", "shoemake", "squad"})
    EXPECT_TRUE(reg.get(name).nonuniform_times()) << name;
  try {
    reg.get("sa-c2-printed").solve(problem_on("SO(3)", 8, 0.3, 6, jittered_times(8, 7)));
    ADD_FAILURE() << "sa-c2-printed accepted non-uniform times";
  } catch (const MethodError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("msa-ceres, riemannian-cubic, shoemake, squad, rotation-spline"))
        << "the list names them";
  }
  InterpolationProblem bad = problem_on("SO(3)", 8, 0.3, 6, jittered_times(8, 7));
  bad.times[4] = bad.times[3];
  EXPECT_THROW(reg.get("sa-c1").solve(bad), MethodError);
  bad.times.pop_back();
  EXPECT_THROW(reg.get("sa-c1").solve(bad), MethodError);
}

TEST(NonUniformMethods, UnitParametrisationJumpsByTheStepRatio) {
  // Any method, built on unit knots and shown on the data's times: its
  // velocity at knot j jumps by h_j / h_{j-1} against the physical-time curve's.
  const int N = 8;
  const InterpolationProblem p = problem_on("SO(3)", N, 0.4, 38, jittered_times(N, 39));
  for (const char* method : {"sa-c1", "sa-c2", "shoemake", "squad"}) {
    InterpolationProblem q = p;
    q.options = Options(std::map<std::string, std::string>{{kParametrisationKey, "unit"}});
    const Solution s = MethodRegistry::builtin().get(method).solve(q);
    EXPECT_EQ(s.curve->t_begin(), p.time(0)) << method;
    EXPECT_EQ(s.curve->t_end(), p.time(N)) << method;
    InterpolationProblem u = p;
    u.times.clear();
    const Solution base = MethodRegistry::builtin().get(method).solve(u);
    for (int j = 1; j < N; ++j) {
      const double t = p.time(j), hl = p.step(j - 1), hr = p.step(j);
      EXPECT_LE(p.manifold->distance(s.curve->evaluate(t), base.curve->evaluate(j)), 1e-12) << method;
      const CurveJet l = s.curve->jet(t, Side::Left), r = s.curve->jet(t, Side::Right);
      const CurveJet bl = base.curve->jet(j, Side::Left), br = base.curve->jet(j, Side::Right);
      EXPECT_LE((l.velocity * hl - bl.velocity).norm(), 1e-10 * (1.0 + bl.velocity.norm())) << method;
      EXPECT_LE((r.velocity * hr - br.velocity).norm(), 1e-10 * (1.0 + br.velocity.norm())) << method;
      EXPECT_LE((r.acceleration * hr * hr - br.acceleration).norm(), 1e-9 * (1.0 + br.acceleration.norm())) << method;
    }
  }
  InterpolationProblem bad = p;
  bad.options = Options(std::map<std::string, std::string>{{kParametrisationKey, "arc"}});
  EXPECT_THROW(MethodRegistry::builtin().get("sa-c1").solve(bad), InputError);
  bad.options = Options(std::map<std::string, std::string>{{kParametrisationKey, "unit"}});
  bad.times[3] = bad.times[2];
  EXPECT_THROW(MethodRegistry::builtin().get("sa-c2").solve(bad), MethodError) << "times are checked before the build";
}

// ------------------------------------------------------------------- ends --

/// Jets at t from both sides compared at one representative (Gr: bases).
std::pair<double, double> jet_gap(const Manifold& M, const CurveJet& a, const CurveJet& b) {
  Mat va = a.velocity, aa = a.acceleration;
  if ((a.value - b.value).norm() > 1e-12) {
    va = M.transport(a.value, b.value, va);
    aa = M.transport(a.value, b.value, aa);
  }
  return {(va - b.velocity).norm() / std::max(1.0, b.velocity.norm()),
          (aa - b.acceleration).norm() / std::max(1.0, b.acceleration.norm())};
}

Solution solve_with_ends(InterpolationProblem p, EndKind kind) {
  p.ends.kind = kind;
  return MethodRegistry::builtin().get("sa-c2-exact").solve(p);
}

TEST(Ends, NaturalEndsHaveNoAccelerationAndTheCurveIsC2) {
  const int N = 10;
  for (const char* spec : {"R^2", "SO(3)", "S^2", "SPD(3)", "H^2", "Gr(4,2)", "SO(4)"}) {
    for (bool uniform : {true, false}) {
      const InterpolationProblem p = problem_on(spec, N, 0.4, 41, uniform ? std::vector<double>{} : jittered_times(N, 42));
      const Solution s = solve_with_ends(p, EndKind::Natural);
      EXPECT_EQ(s.status, "ok") << spec;
      const auto [dv, da] = knot_jumps(*s.curve);
      EXPECT_LE(dv, 1e-10) << spec;
      EXPECT_LE(da, 1e-8) << spec;
      const CurveJet a = s.curve->jet(p.time(0), Side::Right), b = s.curve->jet(p.time(N), Side::Left);
      const double scale = std::max(1.0, s.curve->jet(p.time(N / 2), Side::Right).acceleration.norm());
      EXPECT_LE(a.acceleration.norm(), 1e-9 * scale) << spec << (uniform ? " uniform" : " non-uniform");
      EXPECT_LE(b.acceleration.norm(), 1e-9 * scale) << spec;
      for (int k = 0; k <= N; ++k)
        EXPECT_LE(p.manifold->distance(s.curve->evaluate(p.time(k)), p.points[static_cast<std::size_t>(k)]), 1e-12)
            << spec;
      EXPECT_EQ(s.curve->piece_degrees(), std::vector<int>(N, 3));
    }
  }
}

TEST(Ends, SaC1NaturalIsTheNaturalSplineOnRmAndC1OnCurvedSpaces) {
  const int N = 9;
  for (const bool uniform : {true, false}) {
    InterpolationProblem p = problem_on("R^3", N, 0.8, 50, uniform ? std::vector<double>{} : jittered_times(N, 51));
    p.ends.kind = EndKind::Natural;
    const Solution c1 = MethodRegistry::builtin().get("sa-c1").solve(p);
    const Solution c2 = MethodRegistry::builtin().get("sa-c2-exact").solve(p);
    const auto [dv, da] = knot_jumps(*c1.curve);
    EXPECT_LE(dv, 1e-12);
    EXPECT_LE(da, 1e-11) << "the natural spline is C2";
    for (double t = p.time(0); t <= p.time(N); t += 0.137) {
      const CurveJet a = c1.curve->jet(t, Side::Right), b = c2.curve->jet(t, Side::Right);
      EXPECT_LE((a.value - b.value).norm(), 1e-12 * (1.0 + b.value.norm()));
      EXPECT_LE((a.acceleration - b.acceleration).norm(), 1e-10 * (1.0 + b.acceleration.norm()));
    }
    EXPECT_LE(c1.curve->jet(p.time(0), Side::Right).acceleration.norm(), 1e-11);
    EXPECT_LE(c1.curve->jet(p.time(N), Side::Left).acceleration.norm(), 1e-11);
  }
  for (const char* spec : {"SO(3)", "S^2", "SPD(3)", "Gr(4,2)"}) {
    InterpolationProblem p = problem_on(spec, N, 0.3, 52, jittered_times(N, 53));
    p.ends.kind = EndKind::Natural;
    const Solution s = MethodRegistry::builtin().get("sa-c1").solve(p);
    const Solution e = MethodRegistry::builtin().get("sa-c2-exact").solve(p);
    EXPECT_LE(knot_jumps(*s.curve).first, 1e-10) << spec;
    expect_interpolates(s, p, N, spec);
    double gap = 0.0;
    for (double t = p.time(0); t <= p.time(N); t += 0.211)
      gap = std::max(gap, p.manifold->distance(s.curve->evaluate(t), e.curve->evaluate(t)));
    EXPECT_LE(gap, 0.05) << spec << ": near the exact natural C2 curve";
    EXPECT_GT(gap, 0.0) << spec;
  }
  InterpolationProblem bad = problem_on("SO(3)", N, 0.3, 52, {});
  bad.ends.kind = EndKind::Natural;
  EXPECT_THROW(MethodRegistry::builtin().get("sa-c1-local").solve(bad), MethodError);
  bad.ends.kind = EndKind::Clamped;
  EXPECT_THROW(MethodRegistry::builtin().get("sa-c1").solve(bad), MethodError);
}

TEST(Ends, ClampedEndsHaveTheGivenVelocities) {
  const int N = 9;
  for (const char* spec : {"R^3", "SO(3)", "S^2", "SPD(3)", "H^2"}) {
    InterpolationProblem p = problem_on(spec, N, 0.4, 43, jittered_times(N, 44));
    Rng rng(45);
    p.ends.start_velocity = p.manifold->random_unit_tangent(p.points.front(), rng) * 0.3;
    p.ends.end_velocity = p.manifold->random_unit_tangent(p.points.back(), rng) * 0.2;
    const Solution s = solve_with_ends(p, EndKind::Clamped);
    EXPECT_EQ(s.status, "ok") << spec;
    EXPECT_MAT_NEAR(s.curve->jet(p.time(0), Side::Right).velocity, p.ends.start_velocity, 1e-11);
    EXPECT_MAT_NEAR(s.curve->jet(p.time(N), Side::Left).velocity, p.ends.end_velocity, 1e-11);
    EXPECT_LE(knot_jumps(*s.curve).second, 1e-8) << spec;
  }
}

TEST(Ends, PeriodicCurvesAreC2AcrossTheSeam) {
  const int N = 11;
  for (const char* spec : {"SO(3)", "S^2", "R^2", "SPD(3)", "Gr(4,2)"}) {
    for (bool uniform : {true, false}) {
      InterpolationProblem p = problem_on(spec, N, 0.5, 46, uniform ? std::vector<double>{} : jittered_times(N, 47));
      p.points.back() = p.points.front();  // close the loop
      const Solution s = solve_with_ends(p, EndKind::Periodic);
      EXPECT_EQ(s.status, "ok") << spec;
      const CurveJet a = s.curve->jet(p.time(0), Side::Right), b = s.curve->jet(p.time(N), Side::Left);
      const auto [dv, da] = jet_gap(*p.manifold, b, a);
      EXPECT_LE(dv, 1e-10) << spec << (uniform ? " uniform" : " non-uniform") << ": C1 across the seam";
      EXPECT_LE(da, 1e-8) << spec << (uniform ? " uniform" : " non-uniform") << ": C2 across the seam";
      EXPECT_GT(a.acceleration.norm(), 1e-3) << "a seam with zero acceleration would test nothing";
      EXPECT_LE(knot_jumps(*s.curve).second, 1e-8) << spec;
    }
  }
}

TEST(Ends, RefusalsNameTheProblem) {
  const MethodRegistry& reg = MethodRegistry::builtin();
  InterpolationProblem p = problem_on("SO(3)", 6, 0.3, 48, {});
  p.ends.kind = EndKind::Natural;
  try {
    reg.get("sa-c1-local").solve(p);
    ADD_FAILURE() << "sa-c1-local accepted natural ends";
  } catch (const MethodError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot honour ends 'natural'"));
  }
  p.ends.kind = EndKind::Clamped;
  EXPECT_THROW(reg.get("sa-c2-exact").solve(p), MethodError) << "no velocities given";
  p.ends.start_velocity = Mat::Identity(3, 3);  // not tangent at R_0 (not skew after R_0^T)
  p.ends.end_velocity = Mat::Zero(3, 3);
  try {
    reg.get("sa-c2-exact").solve(p);
    ADD_FAILURE() << "a non-tangent velocity was accepted";
  } catch (const MethodError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not tangent at data point 0"));
  }
  p.ends.kind = EndKind::Periodic;
  try {
    reg.get("sa-c2-exact").solve(p);
    ADD_FAILURE() << "open data were accepted as periodic";
  } catch (const MethodError& e) {
    EXPECT_THAT(e.what(), HasSubstr("repeat the first"));
  }
  p.ends.kind = EndKind::Paper;
  EXPECT_NO_THROW(reg.get("sa-c2-exact").solve(p));
  EXPECT_EQ(parse_end_kind("periodic"), EndKind::Periodic);
  EXPECT_THROW(parse_end_kind("free"), InputError);
}

// ------------------------------------------------------------ extrapolation --

TEST(Extrapolation, ErrorClampAndGeodesic) {
  const int N = 6;
  for (const char* spec : {"SO(3)", "S^2", "SPD(3)", "R^2", "H^2"}) {
    InterpolationProblem p = problem_on(spec, N, 0.4, 21, jittered_times(N, 22));
    const Solution s = MethodRegistry::builtin().get("sa-c1").solve(p);
    const double a = p.time(0), b = p.time(N);
    const Manifold& M = *p.manifold;

    const ExtrapolatedCurve err(s.curve, Extrapolation::Error);
    EXPECT_THROW(err.evaluate(b + 0.5), OutOfRangeError) << spec;
    try {
      err.jet(a - 1.0, Side::Right);
      ADD_FAILURE() << "no error before the span";
    } catch (const OutOfRangeError& e) {
      EXPECT_EQ(e.t(), a - 1.0);
      EXPECT_EQ(e.t_begin(), a);
      EXPECT_EQ(e.t_end(), b);
    }
    EXPECT_THROW(s.curve->evaluate(b + 0.5), OutOfRangeError) << "the curves' own check is typed too";
    EXPECT_MAT_NEAR(err.evaluate(b), s.curve->evaluate(b), 0.0);

    const ExtrapolatedCurve clamp(s.curve, Extrapolation::Clamp);
    EXPECT_MAT_NEAR(clamp.evaluate(b + 3.0), p.points[N], 1e-14 * (1.0 + p.points[N].norm()));
    EXPECT_MAT_NEAR(clamp.evaluate(a - 3.0), p.points[0], 1e-14 * (1.0 + p.points[0].norm()));
    EXPECT_EQ(clamp.jet(b + 1.0, Side::Right).velocity.norm(), 0.0);

    const ExtrapolatedCurve geo(s.curve, Extrapolation::Geodesic);
    const CurveJet end = s.curve->jet(b, Side::Left), start = s.curve->jet(a, Side::Right);
    for (double tau : {0.1, 0.7}) {
      const Mat fwd = M.exp(end.value, end.velocity * tau), back = M.exp(start.value, start.velocity * -tau);
      EXPECT_MAT_NEAR(geo.evaluate(b + tau), fwd, 1e-13 * (1.0 + fwd.norm())) << spec;
      EXPECT_MAT_NEAR(geo.evaluate(a - tau), back, 1e-13 * (1.0 + back.norm())) << spec;
      const CurveJet j = geo.jet(b + tau, Side::Right);
      EXPECT_NEAR(M.norm(j.value, j.velocity), M.norm(end.value, end.velocity), 1e-10) << spec << ": constant speed";
      EXPECT_LE(M.norm(j.value, j.acceleration), 1e-9 * (1.0 + M.norm(end.value, end.velocity))) << spec;
    }
    // Batches mix inside and outside times and keep their order.
    const std::vector<double> ts{a - 0.3, a, 0.5 * (a + b), b, b + 0.2, p.time(2)};
    const CurveSamples bs = geo.evaluate_batch(ts, 2, Side::Right);
    for (std::size_t k = 0; k < ts.size(); ++k) {
      const CurveJet j = geo.jet(ts[k], Side::Right);
      EXPECT_LE((bs.value_at(k) - j.value).norm(), 1e-12) << spec << " k " << k;
      EXPECT_LE((bs.velocity_at(k) - j.velocity).norm(), 1e-10 * (1.0 + j.velocity.norm())) << spec << " k " << k;
    }
  }
  EXPECT_EQ(parse_extrapolation("geodesic"), Extrapolation::Geodesic);
  EXPECT_THROW(parse_extrapolation("linear"), InputError);
}

// ------------------------------------------------------------------ reader --

std::string r2_csv(const std::vector<double>& t) {
  std::string s = "t,x1,x2\n";
  for (std::size_t k = 0; k < t.size(); ++k)
    s += io::format_double(t[k]) + "," + std::to_string(0.1 * k) + "," + std::to_string(0.05 * k * k) + "\n";
  return s;
}

TEST(NonUniformReader, KeepsNonUniformTimesAndCapsTheStepRatio) {
  io::DataReadOptions o;
  o.manifold = make_euclidean(2);
  const io::DataSet d = io::parse_data_csv(r2_csv({0.0, 1.0, 3.0, 3.5, 7.0}), "d.csv", o);
  EXPECT_FALSE(d.uniform_times);
  const InterpolationProblem p = io::make_problem(d);
  EXPECT_EQ(p.times, (std::vector<double>{0.0, 1.0, 3.0, 3.5, 7.0}));
  EXPECT_EQ(p.step(1), 2.0);

  const io::DataSet u = io::parse_data_csv(r2_csv({0.0, 0.1, 0.2, 0.30000000000000004, 0.4}), "u.csv", o);
  EXPECT_TRUE(u.uniform_times) << "uniform to rounding stays uniform";
  EXPECT_TRUE(io::make_problem(u).uniform_times());

  const std::string wide = r2_csv({0.0, 1.0, 1.0 + 1e-7, 2.0, 3.0});
  try {
    io::parse_data_csv(wide, "w.csv", o);
    ADD_FAILURE() << "a step ratio of 1e7 was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("w.csv:4"));  // the line ending the smallest step
    EXPECT_THAT(e.what(), HasSubstr("lines 3-4"));
    EXPECT_THAT(e.what(), HasSubstr("--max-step-ratio"));
  }
  o.max_step_ratio = 1e8;
  EXPECT_FALSE(io::parse_data_csv(wide, "w.csv", o).uniform_times);
}

}  // namespace
}  // namespace riembez
