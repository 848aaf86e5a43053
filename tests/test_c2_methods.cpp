// sa-c2-exact, sa-c2-shoot, popiel-noakes (c2_methods.hpp) and the pieces
// they share:
//  - the closed-form end acceleration of a geodesic Bezier curve against
//    the exact Taylor2 jets of BezierSpline; dexp / dexpinv; the analytic
//    Jacobian of the C2 system against finite differences, SO(3) closed
//    forms against the generic Schur path;
//  - flat reductions (SO(2), R^m) of all three methods to 1e-12;
//  - sa-c2-exact's targets on SO(3) (N = 10, 100, 1000), SO(4), SO(5); its
//    three starts; the fixed point of Bogfjellmo, Modin & Verdier (2018);
//  - how the paper's Algorithm 2 relates to Popiel-Noakes, knot by knot;
//    the instability of forward recursions, measured;
//  - shooting: success at small N and the recorded failure curve;
//  - bad input.
// Fixed seeds everywhere; measured quantities are printed.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "riembez/geometry/so_n.hpp"
#include "riembez/core/error.hpp"
#include "riembez/core/random.hpp"
#include "riembez/curves/bezier.hpp"
#include "riembez/experiments/generators.hpp"
#include "riembez/methods/builtin.hpp"
#include "riembez/methods/c2_methods.hpp"
#include "riembez/methods/flat_paper.hpp"
#include "riembez/methods/paper_composite.hpp"
#include "riembez/metrics/metrics.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

Mat rot2(double a) {
  Mat R(2, 2);
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return R;
}

InterpolationProblem walk_problem(int n, int N, double sigma, std::uint64_t seed) {
  InterpolationProblem p;
  p.manifold = make_special_orthogonal(n);
  p.points = testing::random_walk(*p.manifold, N, sigma, seed);
  return p;
}

std::vector<Mat> controls(const Solution& s, char sign) {
  std::vector<Mat> out;
  for (const auto& [label, m] : s.control_points)
    if (label.back() == sign) out.push_back(m);
  return out;
}

double max_c2_defect(const Curve& c) {
  double worst = 0.0;
  for (const KnotDefect& k : knot_defects(c)) worst = std::max(worst, k.acceleration_jump);
  return worst;
}
double max_c1_defect(const Curve& c) {
  double worst = 0.0;
  for (const KnotDefect& k : knot_defects(c)) worst = std::max(worst, k.velocity_jump);
  return worst;
}
double max_interp_error(const Solution& s, const InterpolationProblem& p) {
  double worst = 0.0;
  for (double e : interpolation_errors(*s.curve, p)) worst = std::max(worst, e);
  return worst;
}

Mat random_point_near(const Manifold& M, const Mat& p, double r, Rng& rng) {
  return M.exp(p, M.random_unit_tangent(p, rng) * r);
}

// ---------------------------------------------------------------------------
// The shared formulas
// ---------------------------------------------------------------------------

/// A steady spin about z by `a` rad per step with a random wobble of 0.3
/// (seed 77), `steps` steps from I on SO(3): near-antipodal consecutive data
/// for a close to pi.
InterpolationProblem steady_spin(double a, int steps) {
  InterpolationProblem p;
  p.manifold = make_special_orthogonal(3);
  Rng rng(77);
  Mat R = Mat::Identity(3, 3);
  p.points.push_back(R);
  for (int k = 0; k < steps; ++k) {
    const Mat wobble = p.manifold->to_algebra(R, p.manifold->random_unit_tangent(R, rng)) * 0.3;
    R = R * so::exp_skew(Mat(so::hat3(0.0, 0.0, a) + wobble));
    p.points.push_back(p.manifold->project_point(R));
  }
  return p;
}

TEST(EndAcceleration, ClosedFormEqualsTheTaylor2JetsOfBezierSpline) {
  for (const ManifoldPtr& M : {make_special_orthogonal(3), make_special_orthogonal(4), make_special_orthogonal(5),
                               make_special_orthogonal(2), make_euclidean(3)}) {
    Rng rng(17);
    // Control legs 0.3 to 1.8 rad (the last two trials reach the closed-form
    // branches of the SO(3) coefficients, angle >= 0.5, and large ad spectra).
    for (int trial = 0; trial < 7; ++trial) {
      for (int degree : {2, 3}) {
        std::vector<Mat> b{M->random_point(rng)};
        const double leg = trial < 5 ? 0.3 + 0.4 * trial / 4.0 : (trial == 5 ? 1.3 : 1.8);
        for (int k = 1; k <= degree; ++k) b.push_back(random_point_near(*M, b.back(), leg, rng));
        const BezierSpline curve(M, 0.0, 1.0, {b});
        const CurveJet start = curve.jet(0.0, Side::Right);
        const CurveJet end = curve.jet(1.0, Side::Left);
        const Mat a0 = c2::bezier_start_acceleration(*M, b[0], b[1], b[2], degree);
        const Mat a1 = c2::bezier_start_acceleration(*M, b[degree], b[degree - 1], b[degree - 2], degree);
        EXPECT_MAT_NEAR(a0, start.acceleration, 1e-11 * (1.0 + a0.norm())) << M->name() << " degree " << degree;
        EXPECT_MAT_NEAR(a1, end.acceleration, 1e-11 * (1.0 + a1.norm())) << M->name() << " degree " << degree;
      }
    }
  }
}

TEST(EndAcceleration, EqualsTheCurvesOwnJetsOnEverySpace) {
  // bezier_end_acceleration (the C2 systems' and popiel-noakes's end
  // accelerations) against the jets of the BezierSpline with the same
  // control points (the path the metrics measure), at both ends, for
  // quadratics and cubics with legs up to 1.2. The tolerance grows with the
  // ambient size of the end point: on H^d far from the origin the
  // coordinates are e^r and an ambient acceleration carries a normal part
  // |v|^2 |p| that the projection removes.
  for (const char* spec : {"S^2", "S^3", "SPD(3)", "Gr(4,2)", "Gr(5,3)", "H^2", "H^3", "SO(3)", "SO(4)", "R^3"}) {
    const ManifoldPtr M = make_manifold(spec);
    Rng rng(23);
    for (int trial = 0; trial < 6; ++trial) {
      for (int degree : {2, 3}) {
        std::vector<Mat> b{M->random_point(rng)};
        const double leg = 0.3 + 0.9 * trial / 5.0;
        for (int k = 1; k <= degree; ++k) b.push_back(random_point_near(*M, b.back(), leg, rng));
        const BezierSpline curve(M, 0.0, 1.0, {b});
        for (double u0 : {0.0, 1.0}) {
          const Mat a = c2::bezier_end_acceleration(*M, b, u0);
          // The curve's jet is at its own representative of the end point
          // (another basis of the same plane on Gr): moved to b's.
          const CurveJet j = curve.jet(u0, u0 == 0.0 ? Side::Right : Side::Left);
          const Mat& end = u0 == 0.0 ? b.front() : b.back();
          const Mat jet = M->transport(j.value, end, j.acceleration);
          EXPECT_GT(jet.norm(), 1e-3) << "a geodesic polygon tests nothing";
          EXPECT_MAT_NEAR(a, jet, 1e-11 * (1.0 + jet.norm()) * std::max(1.0, end.norm()))
              << spec << " degree " << degree << " u0 " << u0 << " leg " << leg;
        }
      }
    }
  }
}

TEST(Dexpinv, IsTheDerivativeOfLogAndInvertsDexp) {
  for (const ManifoldPtr& M : {make_special_orthogonal(3), make_special_orthogonal(4), make_special_orthogonal(6)}) {
    Rng rng(23);
    const Mat I = M->identity();
    for (int trial = 0; trial < 5; ++trial) {
      // Largest rotation angle of exp(A) 0.5, 1.125, ..., 3.0 rad: close to,
      // but inside, the injectivity radius (A is scaled by its rotation
      // angle, not by its Frobenius norm).
      const Mat A0 = M->to_algebra(I, M->random_unit_tangent(I, rng));
      const Mat A = A0 * ((0.5 + 0.625 * trial) / c2::algebra_angle(*M, A0));
      ASSERT_NEAR(c2::algebra_angle(*M, A), 0.5 + 0.625 * trial, 1e-12);
      const Mat W = M->to_algebra(I, M->random_unit_tangent(I, rng));
      const Mat J = c2::dexpinv(*M, A, W);
      EXPECT_MAT_NEAR(c2::dexp(*M, A, J), W, 1e-12) << M->name();
      // log(exp(A) exp(sW)) = A + s dexpinv(A)[W] + O(s^2): central difference.
      const double s = 1e-5;
      auto L = [&](double ss) {
        return Mat(so::log_rotation(Mat(so::exp_skew(A) * so::exp_skew(Mat(W * ss)))));
      };
      EXPECT_MAT_NEAR(J, Mat((L(s) - L(-s)) / (2 * s)), 1e-8) << M->name() << " |A| " << A.norm();
    }
  }
}

TEST(C2System, ResidualsAreTheMeasuredAccelerationJumps) {
  // On the sa-c1 curve (C1, not C2) the algebra residuals must equal the
  // jumps that the metrics measure through the exact Taylor2 jets.
  for (int n : {3, 4}) {
    const InterpolationProblem p = walk_problem(n, 7, 0.6, 300 + n);
    const Solution s = MethodRegistry::builtin().get("sa-c1").solve(p);
    const std::vector<Mat> r = c2::paper_c2_residuals(*p.manifold, p.points, controls(s, '-'));
    const auto defects = knot_defects(*s.curve);
    ASSERT_EQ(r.size(), defects.size());
    for (std::size_t i = 0; i < r.size(); ++i)
      EXPECT_NEAR(r[i].norm(), defects[i].acceleration_jump, 1e-11 * (1.0 + defects[i].acceleration_left))
          << "SO(" << n << ") knot " << i + 1;
  }
}

TEST(C2System, AnalyticJacobianMatchesFiniteDifferences) {
  struct Case {
    ManifoldPtr M;
    c2::LieBackend backend;
    double tol;
  };
  // The generic SO(n) path differentiates dexpinv(A) in A by a central
  // difference (~1e-10); everything else is analytic. sigma 0.7 keeps every
  // control angle |x_j| below 0.5 rad, where the SO(3) Jacobians' coefficients
  // (numerics.hpp) use their series; sigma 2.0 and 2.5 reach 1-1.8 rad, the
  // closed-form branches (past the series threshold t = 1: (t - sin t)/t^3,
  // the J_r^{-1} coefficient k and its derivative) with the sa-c1 controls'
  // angles doubled.
  // Besides the global check, every 3x3 (d x d) block must match to 1e-6
  // relative: the term 2 dc (a x (a x b)) a^T of D(a, b) is ~1e-3 of a
  // block there, so dropping it fails this.
  double max_angle = 0.0;
  for (const Case& c : {Case{make_special_orthogonal(3), c2::LieBackend::Auto, 1e-7},
                        Case{make_special_orthogonal(3), c2::LieBackend::Generic, 1e-7},
                        Case{make_special_orthogonal(4), c2::LieBackend::Auto, 1e-7},
                        Case{make_euclidean(2), c2::LieBackend::Auto, 1e-7}}) {
    for (double sigma : {0.7, 2.0, 2.5})
    for (int N : {3, 4, 7}) {
      InterpolationProblem p;
      p.manifold = c.M;
      p.points = testing::random_walk(*c.M, N, sigma, 40 + N);
      std::vector<Mat> z = controls(MethodRegistry::builtin().get("sa-c1").solve(p), '-');
      if (sigma > 1.0) {
        // sa-c1's control angles are about a third of the step (<= 0.9 rad
        // here); double them (any controls will do for a Jacobian check) to
        // reach 1-1.8 rad.
        for (int j = 0; j < N - 1; ++j)
          z[j] = c.M->exp(p.points[j + 1], Mat(2.0 * c.M->log(p.points[j + 1], z[j])));
      }
      const c2::C2Linearisation lin = c2::paper_c2_linearisation(*c.M, p.points, z, c.backend);
      const int d = c.M->dim();
      // Finite differences of the public residual in x_j (Z_j^- = R_j exp(x_j)).
      auto stacked = [&](const std::vector<Mat>& zz) {
        const std::vector<Mat> r = c2::paper_c2_residuals(*c.M, p.points, zz);
        Eigen::VectorXd v(static_cast<Eigen::Index>(r.size()) * d);
        for (std::size_t i = 0; i < r.size(); ++i) v.segment(static_cast<Eigen::Index>(i) * d, d) = c2::algebra_coordinates(*c.M, r[i]);
        return v;
      };
      EXPECT_LE((stacked(z) - lin.residual).norm(), 1e-12 * (1.0 + lin.residual.norm()));
      Eigen::MatrixXd fd(lin.jacobian.rows(), lin.jacobian.cols());
      const double h = 1e-6;
      for (int j = 0; j < N - 1; ++j) {
        const Eigen::VectorXd xj = c2::algebra_coordinates(*c.M, c.M->to_algebra(p.points[j + 1], c.M->log(p.points[j + 1], z[j])));
        for (int k = 0; k < d; ++k) {
          std::vector<Mat> zp = z, zm = z;
          Eigen::VectorXd e = Eigen::VectorXd::Zero(d);
          e(k) = h;
          auto at = [&](const Eigen::VectorXd& x) {
            return c.M->exp(p.points[j + 1], c.M->from_algebra(p.points[j + 1], c2::algebra_from_coordinates(*c.M, x)));
          };
          zp[j] = at(xj + e);
          zm[j] = at(xj - e);
          fd.col(j * d + k) = (stacked(zp) - stacked(zm)) / (2 * h);
        }
      }
      EXPECT_LE((fd - lin.jacobian).norm(), c.tol * (1.0 + lin.jacobian.norm()))
          << c.M->name() << " N " << N << " backend " << (c.backend == c2::LieBackend::Auto ? "auto" : "generic");
      double worst = 0.0;
      for (int bi = 0; bi < N - 1; ++bi)
        for (int bj = 0; bj < N - 1; ++bj) {
          const Eigen::MatrixXd Jb = lin.jacobian.block(bi * d, bj * d, d, d), Fb = fd.block(bi * d, bj * d, d, d);
          const double rel = (Fb - Jb).norm() / (1e-9 + Jb.norm());
          worst = std::max(worst, rel);
          EXPECT_LE(rel, 1e-6) << c.M->name() << " sigma " << sigma << " N " << N << " block (" << bi << ", " << bj
                               << ") backend " << (c.backend == c2::LieBackend::Auto ? "auto" : "generic");
        }
      double ang = 0.0;
      for (int j = 0; j < N - 1; ++j)
        ang = std::max(ang, c2::algebra_angle(*c.M, c.M->to_algebra(p.points[j + 1], c.M->log(p.points[j + 1], z[j]))));
      max_angle = std::max(max_angle, ang);
      std::printf("Jacobian %s %s sigma %.1f N %d: max control angle %.2f rad, worst block relative error %.1e\n",
                  c.M->name().c_str(), c.backend == c2::LieBackend::Auto ? "auto" : "generic", sigma, N, ang, worst);
    }
  }
  EXPECT_GT(max_angle, 1.0) << "the closed-form branches (angle >= 0.5) were not reached";
}

TEST(C2System, GenericJacobianBlocksMatchFiniteDifferences) {
  // The geometries without the Lie structure: the exact blocks (Jets, built
  // segment by segment) against central differences of the residual, at
  // random coordinates of the size of sa-c1's controls; and a blocks-only
  // call (values = false) gives the same blocks and leaves the residual as
  // it was.
  for (const std::string spec : {"S^2", "SPD(3)", "Gr(4,2)", "H^2"}) {
    const ManifoldPtr M = make_manifold(spec);
    for (int N : {3, 4, 7}) {
      const std::vector<Mat> R = testing::random_walk(*M, N, 0.5, 60 + N);
      const int d = M->dim(), n = N - 1;
      Rng rng(80 + N);
      std::vector<Eigen::VectorXd> x(static_cast<std::size_t>(n));
      for (auto& v : x) v = gaussian_matrix(rng, d, 1) * 0.1;
      c2::GenericC2Eval e;
      c2::generic_c2_evaluate(*M, R, x, true, e);
      c2::GenericC2Eval blocks_only;
      blocks_only.rmax = -1.0;
      c2::generic_c2_evaluate(*M, R, x, true, blocks_only, false);
      EXPECT_TRUE(blocks_only.r.empty());
      EXPECT_EQ(blocks_only.rmax, -1.0);
      const double h = 1e-6;
      double worst = 0.0;
      for (int j = 1; j <= n; ++j)
        for (int k = 0; k < d; ++k) {
          std::vector<Eigen::VectorXd> xp = x, xm = x;
          xp[static_cast<std::size_t>(j - 1)](k) += h;
          xm[static_cast<std::size_t>(j - 1)](k) -= h;
          c2::GenericC2Eval ep, em;
          c2::generic_c2_evaluate(*M, R, xp, false, ep);
          c2::generic_c2_evaluate(*M, R, xm, false, em);
          for (int i = std::max(1, j - 1); i <= std::min(n, j + 1); ++i) {
            const Eigen::VectorXd fd = (ep.r[static_cast<std::size_t>(i - 1)] - em.r[static_cast<std::size_t>(i - 1)]) / (2 * h);
            const auto& blocks = j == i - 1 ? e.lower : j == i ? e.diag : e.upper;
            const auto& blocks2 = j == i - 1 ? blocks_only.lower : j == i ? blocks_only.diag : blocks_only.upper;
            const Eigen::VectorXd col = blocks[static_cast<std::size_t>(i - 1)].col(k);
            EXPECT_EQ(col, Eigen::VectorXd(blocks2[static_cast<std::size_t>(i - 1)].col(k)));
            const double err = (fd - col).norm() / (1.0 + col.norm());
            worst = std::max(worst, err);
            EXPECT_LE(err, 1e-7) << spec << " N " << N << " knot " << i << " x_" << j << " component " << k;
          }
        }
      std::printf("generic Jacobian %s N %d: worst column error %.1e\n", spec.c_str(), N, worst);
    }
  }
}

// ---------------------------------------------------------------------------
// sa-c2-exact
// ---------------------------------------------------------------------------

TEST(SaC2Exact, SO2AndRmEqualTheFlatSquareSolveOfErrata7) {
  const auto method = make_sa_c2_exact();
  // SO(2): angles in a window narrower than pi (no wrapping).
  for (int N : {3, 4, 7, 12}) {
    Rng rng(500 + N);
    Eigen::MatrixXd P(N + 1, 1);
    InterpolationProblem p;
    p.manifold = make_special_orthogonal(2);
    for (int k = 0; k <= N; ++k) {
      P(k, 0) = 0.25 * k - 1.0 + 0.1 * (rng.uniform() - 0.5);
      p.points.push_back(rot2(P(k, 0)));
    }
    p.t0 = 1.0;
    p.dt = 4.0;
    const Solution s = method->solve(p);
    EXPECT_EQ(s.status, "ok");
    const Eigen::MatrixXd Bm = flat::c2_exact_controls(P);
    const Eigen::MatrixXd Bp = flat::c1_plus_from_minus(P, Bm);
    const std::vector<Mat> zm = controls(s, '-'), zp = controls(s, '+');
    for (int j = 0; j < N - 1; ++j) {
      EXPECT_MAT_NEAR(zm[j], rot2(Bm(j, 0)), 1e-12) << "SO(2) N " << N << " Z" << j + 1 << "-";
      EXPECT_MAT_NEAR(zp[j], rot2(Bp(j, 0)), 1e-12) << "SO(2) N " << N << " Z" << j + 1 << "+";
    }
    EXPECT_LE(s.extra.at("iterations"), 2.0) << "the flat system is linear";
  }
  // R^m.
  for (int N : {3, 5, 10}) {
    auto M = make_euclidean(3);
    Rng rng(600 + N);
    InterpolationProblem p;
    p.manifold = M;
    Eigen::MatrixXd P(N + 1, 3);
    for (int k = 0; k <= N; ++k) {
      p.points.push_back(M->random_point(rng));
      P.row(k) = p.points.back().transpose();
    }
    const Solution s = method->solve(p);
    EXPECT_EQ(s.status, "ok");
    const Eigen::MatrixXd Bm = flat::c2_exact_controls(P);
    const std::vector<Mat> zm = controls(s, '-');
    for (int j = 0; j < N - 1; ++j)
      EXPECT_MAT_NEAR(zm[j], Mat(Bm.row(j).transpose()), 1e-12) << "R^3 N " << N << " Z" << j + 1 << "-";
    EXPECT_LE(max_c2_defect(*s.curve), 1e-11);
  }
}

struct TargetCase {
  int n, N;
  double sigma;
};

void check_targets(const TargetCase& c, std::uint64_t seed) {
  const InterpolationProblem p = walk_problem(c.n, c.N, c.sigma, seed);
  const auto t = Clock::now();
  const Solution s = make_sa_c2_exact()->solve(p);
  const double build = seconds_since(t);
  const double c2d = max_c2_defect(*s.curve), c1d = max_c1_defect(*s.curve), ie = max_interp_error(s, p);
  std::printf("sa-c2-exact SO(%d) N %4d sigma %.1f: %s, %2.0f Newton steps, start %.2e -> %.2e, c2_defect_max %.2e, "
              "c1 %.1e, interp %.1e, construct %.3f s\n",
              c.n, c.N, c.sigma, s.status.c_str(), s.extra.at("iterations"), s.extra.at("start_residual_max"),
              s.extra.at("c2_residual_max"), c2d, c1d, ie, build);
  EXPECT_EQ(s.status, "ok") << s.notes.back();
  EXPECT_LE(c2d, 1e-9) << "SO(" << c.n << ") N " << c.N << " sigma " << c.sigma;
  EXPECT_LE(c1d, 1e-9);
  EXPECT_LE(ie, 1e-12);
  EXPECT_TRUE(s.moved_points.empty());
}

TEST(SaC2Exact, TargetsOnSO3ForN10And100) {
  for (double sigma : {0.3, 1.0})
    for (int N : {10, 100}) check_targets({3, N, sigma}, 7000 + N);
}

TEST(SaC2Exact, TargetsOnSO3ForN1000) { check_targets({3, 1000, 1.0}, 7999); }

TEST(SaC2Exact, TargetsOnSO4AndSO5) {
  for (int n : {4, 5})
    for (int N : {3, 6, 12})
      for (double sigma : {0.5, 1.0}) check_targets({n, N, sigma}, 8000 + 10 * n + N);
}

TEST(SaC2Exact, EveryStartReachesTheSameSolution) {
  const InterpolationProblem base = walk_problem(3, 30, 0.8, 4242);
  std::vector<Mat> ref;
  for (const char* start : {"sa-c1", "window", "catmull-rom"}) {
    InterpolationProblem p = base;
    p.options.set("start", start);
    const Solution s = make_sa_c2_exact()->solve(p);
    std::printf("start %-12s: %2.0f Newton steps, start residual %.3e\n", start, s.extra.at("iterations"),
                s.extra.at("start_residual_max"));
    ASSERT_EQ(s.status, "ok") << start;
    const std::vector<Mat> z = controls(s, '-');
    if (ref.empty()) ref = z;
    for (std::size_t j = 0; j < z.size(); ++j) EXPECT_MAT_NEAR(z[j], ref[j], 1e-11) << start << " Z" << j + 1;
  }
  // The O(N) window start is already close to the C2 solution: its residual
  // is well below sa-c1's (which is not C2 at knots 1 and N-1).
  const std::vector<Mat> w = c2::window_start(*base.manifold, base.points, 6);
  std::vector<Mat> sa;
  for (int i = 1; i < base.N(); ++i) sa.push_back(paper::algorithm1_control(*base.manifold, base.points, i));
  double rw = 0.0, rs = 0.0;
  for (const Mat& r : c2::paper_c2_residuals(*base.manifold, base.points, w)) rw = std::max(rw, r.norm());
  for (const Mat& r : c2::paper_c2_residuals(*base.manifold, base.points, sa)) rs = std::max(rs, r.norm());
  std::printf("start residuals: window %.3e, sa-c1 %.3e\n", rw, rs);
  EXPECT_LT(rw, rs);
}

TEST(SaC2Exact, AutoStartFallsBackToTheWindowWhenSaC1HitsTheCutLocus) {
  // Rotations about z by k pi/4: R_0 and R_4 are exactly pi apart, so
  // Algorithm 1 (which maps every point into every tangent space) fails,
  // while consecutive points are pi/4 apart and the C2 problem is fine.
  // A small out-of-plane tilt keeps the data off a single geodesic; R_4 is
  // set to exactly R_0 rotated by pi.
  InterpolationProblem p;
  p.manifold = make_special_orthogonal(3);
  for (int k = 0; k <= 8; ++k) {
    const Mat turn = so::exp_skew(Mat(so::hat3(0.0, 0.0, k * so::kPi / 4)));
    const Mat tilt = so::exp_skew(Mat(so::hat3(0.05 * std::sin(1.3 * k), 0.0, 0.0)));
    p.points.push_back(turn * tilt);
  }
  p.points[4] = p.points[0] * so::exp_skew(Mat(so::hat3(0.0, 0.0, so::kPi)));
  EXPECT_THROW(MethodRegistry::builtin().get("sa-c1").solve(p), CutLocusError);
  const Solution s = make_sa_c2_exact()->solve(p);
  EXPECT_EQ(s.status, "ok");
  bool noted = false;
  for (const std::string& note : s.notes) noted = noted || note.find("sa-c1 impossible") != std::string::npos;
  EXPECT_TRUE(noted);
  EXPECT_LE(max_c2_defect(*s.curve), 1e-9);
  InterpolationProblem q = p;
  q.options.set("start", "sa-c1");
  EXPECT_THROW(make_sa_c2_exact()->solve(q), CutLocusError);
}

TEST(SaC2Exact, ComparedWithTheFixedPointOfBogfjellmoModinVerdier) {
  // Same equations, two solvers: Newton (analytic block-tridiagonal Jacobian)
  // and BMV's fixed point x <- x - r / diag (V <- V + residual/4).
  std::printf("solver comparison on SO(3) random walks (start: window)\n");
  std::printf("  %5s %5s | %-13s %6s %9s | %-13s %6s %9s | %s\n", "N", "sigma", "newton", "iters", "time", "fixed-point",
              "iters", "time", "max |Z_newton - Z_fp|");
  for (double sigma : {0.3, 1.0, 1.5, 2.0}) {
    for (int N : {50, 400}) {
      const InterpolationProblem base = walk_problem(3, N, sigma, 9100 + N);
      Solution res[2];
      double time[2];
      for (int k = 0; k < 2; ++k) {
        InterpolationProblem p = base;
        p.options.set("start", "window");
        p.options.set("solver", k == 0 ? "newton" : "fixed-point");
        const auto t = Clock::now();
        try {
          res[k] = make_sa_c2_exact()->solve(p);
        } catch (const Error& e) {
          res[k].status = std::string("error: ") + e.what();
        }
        time[k] = seconds_since(t);
      }
      double diff = -1.0;
      if (res[0].curve && res[1].curve && res[0].status == "ok" && res[1].status == "ok") {
        const std::vector<Mat> a = controls(res[0], '-'), b = controls(res[1], '-');
        diff = 0.0;
        for (std::size_t j = 0; j < a.size(); ++j) diff = std::max(diff, (a[j] - b[j]).norm());
      }
      auto it = [](const Solution& s) { return s.extra.count("iterations") ? s.extra.at("iterations") : -1.0; };
      std::printf("  %5d %5.1f | %-13s %6.0f %8.4fs | %-13s %6.0f %8.4fs | %.1e\n", N, sigma, res[0].status.c_str(),
                  it(res[0]), time[0], res[1].status.c_str(), it(res[1]), time[1], diff);
      // Up to sigma = 2 both converge, to the same curve, Newton in fewer steps.
      EXPECT_EQ(res[0].status, "ok");
      EXPECT_EQ(res[1].status, "ok") << (res[1].notes.empty() ? "" : res[1].notes.front());
      EXPECT_LE(diff, 1e-10);
      EXPECT_LT(it(res[0]), it(res[1]));
    }
  }
  // Where they fail: a steady spin about one axis with a small random wobble,
  // step angle a = 2.83, 2.97, 3.11 rad (near pi: consecutive data almost
  // antipodal). The fixed point's contraction factor tends to 1 (hundreds,
  // then thousands of sweeps: ~2200 at 3.11); Newton keeps a handful of
  // steps, but at 3.11 rad, from the window start (which degrades to
  // Catmull-Rom there), it stalls at a non-zero local minimum of |r|^2. The
  // default start (auto) then retries from zero, which converges.
  std::printf("  steady spin, N = 200 (one seed):\n");
  for (double a : {2.83, 2.97, 3.11}) {
    InterpolationProblem p = steady_spin(a, 200);
    Solution res[2];
    for (int k = 0; k < 2; ++k) {
      InterpolationProblem q = p;
      q.options.set("start", "window");
      q.options.set("solver", k == 0 ? "newton" : "fixed-point");
      res[k] = make_sa_c2_exact()->solve(q);
    }
    std::printf("  step %.2f rad | %-13s %6.0f | %-13s %6.0f | residual %.1e / %.1e\n", a, res[0].status.c_str(),
                res[0].extra.at("iterations"), res[1].status.c_str(), res[1].extra.at("iterations"),
                res[0].extra.at("c2_residual_max"), res[1].extra.at("c2_residual_max"));
    if (a < 3.0) {
      EXPECT_EQ(res[0].status, "ok");
      EXPECT_EQ(res[1].status, "ok");
      EXPECT_LT(res[0].extra.at("iterations"), res[1].extra.at("iterations"));
      if (a > 2.9) {
        EXPECT_GT(res[1].extra.at("iterations"), 100.0) << "the fixed point's contraction nears 1";
      }
    } else {
      // 3.11 rad: Newton from the window start stalls at a non-zero local
      // minimum; the fixed point stops at its cap of sweeps, not yet converged.
      EXPECT_EQ(res[0].status, "not_converged");
      EXPECT_GT(res[0].extra.at("c2_residual_max"), 1e-3);
      EXPECT_EQ(res[1].status, "not_converged");
    }
    const Solution by_default = make_sa_c2_exact()->solve(p);
    std::printf("                 default start: %s after %.0f Newton steps (%s)\n", by_default.status.c_str(),
                by_default.extra.at("iterations"), by_default.notes.back().substr(0, 40).c_str());
    EXPECT_EQ(by_default.status, "ok") << "step " << a;
  }
}

TEST(SaC2Exact, BadInputIsRejected) {
  const auto m = make_sa_c2_exact();
  InterpolationProblem p = walk_problem(3, 2, 0.3, 1);  // N = 2 < 3
  EXPECT_THROW(m->solve(p), MethodError);
  p = walk_problem(3, 5, 0.3, 1);
  p.points[2](0, 0) += 1e-3;  // not orthogonal
  EXPECT_THROW(m->solve(p), MethodError);
  p = walk_problem(3, 5, 0.3, 1);
  p.points[3] = Mat::Identity(4, 4);  // wrong size
  EXPECT_THROW(m->solve(p), MethodError);
  p = walk_problem(3, 5, 0.3, 1);
  p.manifold = nullptr;
  EXPECT_THROW(m->solve(p), MethodError);
  p = walk_problem(3, 5, 0.3, 1);
  p.options.set("start", "no-such-start");
  EXPECT_THROW(m->solve(p), InputError);
  p.options.set("start", "window");
  p.options.set("solver", "gauss");
  EXPECT_THROW(m->solve(p), InputError);
  InterpolationProblem q;
  q.manifold = make_euclidean(2);
  q.points = {Mat::Zero(2, 1), Mat::Ones(2, 1), Mat::Zero(3, 1), Mat::Ones(2, 1)};
  EXPECT_THROW(m->solve(q), MethodError);
  EXPECT_THROW(c2::solve_paper_c2(*q.manifold, {Mat::Zero(2, 1), Mat::Ones(2, 1), Mat::Zero(2, 1)}), MethodError);
}

TEST(SaC2Exact, PaperC2ResidualsChecksSizes) {
  const InterpolationProblem p = walk_problem(3, 5, 0.3, 2);
  const std::vector<Mat> z = controls(MethodRegistry::builtin().get("sa-c1").solve(p), '-');
  ASSERT_EQ(z.size(), 4u);
  EXPECT_NO_THROW(c2::paper_c2_residuals(*p.manifold, p.points, z));
  std::vector<Mat> shorter(z.begin(), z.end() - 1), longer = z;
  longer.push_back(z.back());
  EXPECT_THROW(c2::paper_c2_residuals(*p.manifold, p.points, shorter), MethodError);
  EXPECT_THROW(c2::paper_c2_residuals(*p.manifold, p.points, longer), MethodError);
  const std::vector<Mat> R3(p.points.begin(), p.points.begin() + 3);  // N = 2
  EXPECT_THROW(c2::paper_c2_residuals(*p.manifold, R3, {z[0]}), MethodError);
}

/// SO(3) data with R_2 exactly a rotation by pi from R_1 (about z).
InterpolationProblem antipodal_pair_problem() {
  InterpolationProblem p = walk_problem(3, 5, 0.4, 7);
  p.points[2] = p.points[1] * so::exp_skew(Mat(so::hat3(0.0, 0.0, so::kPi)));
  for (int k = 3; k <= 5; ++k)
    p.points[k] = p.manifold->exp(p.points[k - 1], Mat(p.points[k - 1] * so::hat3(0.1 * k, 0.2, -0.3)));
  return p;
}

TEST(SaC2Exact, AStartThatCannotBeEvaluatedHasNoResidualZero) {
  // From the zero start (Z_i^- = R_i) the first log, Log_{R_1} R_2, is on the
  // cut locus: the solver cannot even evaluate its start. That must not read
  // as "residual 0" (it used to: rmax stayed 0.0).
  const InterpolationProblem p = antipodal_pair_problem();
  c2::ExactC2Options opt;
  opt.start = c2::C2Start::Zero;
  const c2::ExactC2Result r = c2::solve_paper_c2(*p.manifold, p.points, opt);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.evaluated);
  EXPECT_TRUE(std::isinf(r.residual_max) && r.residual_max > 0) << r.residual_max;
  EXPECT_TRUE(std::isinf(r.start_residual_max) && r.start_residual_max > 0) << r.start_residual_max;
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.front().find("injectivity radius"), std::string::npos) << r.notes.front();
  // An evaluated start compares as better than it in any "smaller residual" test.
  const InterpolationProblem q = walk_problem(3, 5, 0.4, 7);
  c2::ExactC2Options one = opt;
  one.max_iterations = 1;
  const c2::ExactC2Result e = c2::solve_paper_c2(*q.manifold, q.points, one);
  EXPECT_TRUE(e.evaluated);
  EXPECT_LT(e.residual_max, r.residual_max);
}

TEST(SaC2Exact, AutoReturnsTheBestOfAllItsAttempts) {
  // Newton capped at k steps: no start converges, so Auto tries sa-c1, window
  // and zero and must return the one with the least final residual (it used
  // to choose between window and zero only). At sigma 2, N = 12, sa-c1 is
  // the best after one or two steps (window after more).
  int sa_c1_best = 0;
  for (int k : {1, 2}) {
    for (std::uint64_t seed : {11u, 12u, 13u}) {
      const InterpolationProblem p = walk_problem(3, 12, 2.0, seed);
      double best = std::numeric_limits<double>::infinity();
      std::string best_name;
      for (c2::C2Start st : {c2::C2Start::SaC1, c2::C2Start::Window, c2::C2Start::Zero}) {
        c2::ExactC2Options o;
        o.start = st;
        o.max_iterations = k;
        const c2::ExactC2Result r = c2::solve_paper_c2(*p.manifold, p.points, o);
        if (r.converged) best = -1.0;  // then Auto's first converged attempt wins; not this test's case
        if (best >= 0.0 && r.residual_max < best) {
          best = r.residual_max;
          best_name = r.start_used;
        }
      }
      if (best < 0.0) continue;
      c2::ExactC2Options o;
      o.max_iterations = k;
      const c2::ExactC2Result a = c2::solve_paper_c2(*p.manifold, p.points, o);
      EXPECT_FALSE(a.converged);
      EXPECT_EQ(a.start_used, best_name) << "k " << k << " seed " << seed;
      EXPECT_EQ(a.residual_max, best) << "k " << k << " seed " << seed;
      // The returned controls are the ones whose residual is reported.
      double rm = 0.0;
      for (const Mat& r : c2::paper_c2_residuals(*p.manifold, p.points, a.Zminus)) rm = std::max(rm, r.norm());
      EXPECT_NEAR(rm, a.residual_max, 1e-12 * (1.0 + rm));
      if (best_name == "sa-c1") ++sa_c1_best;
      std::printf("auto, %d Newton steps, seed %d: best start %s (residual %.2e)\n", k, static_cast<int>(seed),
                  best_name.c_str(), best);
    }
  }
  EXPECT_GT(sa_c1_best, 0) << "no case where sa-c1 is the best attempt: the test does not exercise it";
}

TEST(SaC2Exact, FixedPointThatStallsReturnsItsBestIterate) {
  // When BMV's fixed point does not converge it must return its best iterate
  // (least max |r_i|_F), as the header promises, with that residual. (In
  // these runs, near-antipodal steady spins, and in a search over random
  // walks up to sigma 3.12 on SO(3) and SO(4), no sweep ever increased
  // max |r_i|_F, so "best" and "last" coincide here; the check guards the
  // bookkeeping.)
  // The residual of what a run returns, recomputed from its control points
  // (independent of the solver's trace).
  const auto returned_residual = [](const InterpolationProblem& p, int iters) {
    c2::ExactC2Options o;
    o.start = c2::C2Start::Window;
    o.solver = c2::C2Solver::FixedPoint;
    o.max_iterations = iters;
    const c2::ExactC2Result r = c2::solve_paper_c2(*p.manifold, p.points, o);
    double rm = 0.0;
    for (const Mat& q : c2::paper_c2_residuals(*p.manifold, p.points, r.Zminus)) rm = std::max(rm, q.norm());
    return std::make_pair(r, rm);
  };
  int stalled = 0;
  for (double a : {3.05, 3.11}) {
    InterpolationProblem p = steady_spin(a, 60);
    for (int iters : {5, 20, 80}) {
      const auto [r, rm] = returned_residual(p, iters);
      ASSERT_TRUE(r.evaluated);
      double least = std::numeric_limits<double>::infinity();
      for (const IterationRecord& t : r.trace) least = std::min(least, t.cost);
      std::printf("fixed point, step %.2f, %d sweeps: %s, start %.3e, last %.3e, least %.3e, returned %.3e\n", a,
                  iters, r.converged ? "converged" : "not converged", r.start_residual_max, r.trace.back().cost, least,
                  r.residual_max);
      EXPECT_FALSE(r.converged) << "step " << a << ", " << iters << " sweeps: the case must stall";
      if (r.converged) continue;
      ++stalled;
      EXPECT_NEAR(rm, r.residual_max, 1e-9 * (1.0 + rm)) << "the reported residual is the returned curve's";
      EXPECT_LE(r.residual_max, r.start_residual_max);
      EXPECT_EQ(r.residual_max, least) << "step " << a << ", " << iters << " sweeps";
      // Best of all iterates: a run capped at k <= iters sweeps returns the
      // best of the first k; the least of those, recomputed from their
      // control points, is the best of the first iters.
      if (iters <= 20) {
        double best = std::numeric_limits<double>::infinity();
        for (int k = 1; k <= iters; ++k) best = std::min(best, returned_residual(p, k).second);
        EXPECT_NEAR(rm, best, 1e-9 * (1.0 + best)) << "step " << a << ", " << iters << " sweeps";
      }
    }
  }
  EXPECT_EQ(stalled, 6);
}

// ---------------------------------------------------------------------------
// Popiel-Noakes and the paper's Algorithm 2
// ---------------------------------------------------------------------------

TEST(PopielNoakes, FlatStepIsRecursion15bAndParabolasAreReproduced) {
  auto M = make_euclidean(2);
  Rng rng(31);
  std::vector<Mat> R;
  for (int k = 0; k <= 8; ++k) R.push_back(M->random_point(rng));
  const Mat a0 = M->random_point(rng), b1 = M->random_point(rng);
  const c2::PopielNoakesControls c = c2::popiel_noakes_forward(*M, R, a0, b1);
  for (int i = 1; i <= 7; ++i) {
    EXPECT_MAT_NEAR(c.plus[i], Mat(2 * R[i] - c.minus[i]), 1e-12);
    EXPECT_MAT_NEAR(c.minus[i + 1], Mat(c.plus[i - 1] + 4 * R[i] - 4 * c.minus[i]),
                    1e-12 * (1.0 + c.minus[i + 1].norm()));
  }
  // Data on a parabola: the three-point start reproduces it exactly (the
  // recursion's 3.73^N amplification acts on rounding only).
  InterpolationProblem p;
  p.manifold = M;
  const Mat a = M->random_point(rng), b = M->random_point(rng), cc = M->random_point(rng);
  for (int k = 0; k <= 10; ++k) p.points.push_back(a + b * k + cc * (0.5 * k * k));
  const Solution s = make_popiel_noakes()->solve(p);
  for (double t : {0.5, 3.3, 9.7})
    EXPECT_MAT_NEAR(s.curve->evaluate(t), Mat(a + b * t + cc * (0.5 * t * t)), 1e-7);
}

InterpolationProblem smooth_problem(int n, int N, double h, std::uint64_t seed) {
  InterpolationProblem p;
  p.manifold = make_special_orthogonal(n);
  const GeneratedData d = generate_smooth(*p.manifold, N, h, seed);
  p.points = d.points;
  p.t0 = d.t0;
  p.dt = d.dt;
  return p;
}

TEST(PopielNoakes, IsExactlyC2AndInterpolatesOnSOn) {
  // Forward recursions survive only a few knots on rough data (next test),
  // so: short random walks, and longer samples of a smooth curve.
  std::vector<InterpolationProblem> problems;
  for (int n : {2, 3, 4}) {
    problems.push_back(walk_problem(n, 4, 0.3, 77 + n));
    problems.push_back(smooth_problem(n, 6, 0.05, 78 + n));
  }
  for (const InterpolationProblem& p : problems) {
    const int n = p.manifold->rows();
    for (const char* start : {"three-point", "natural-chord"}) {
      InterpolationProblem q = p;
      q.options.set("start", start);
      const Solution s = make_popiel_noakes()->solve(q);
      const auto defects = knot_defects(*s.curve);
      for (const KnotDefect& k : defects)
        EXPECT_LE(k.acceleration_jump, 1e-10 * (1.0 + k.acceleration_left)) << "SO(" << n << ") " << start;
      EXPECT_LE(max_c1_defect(*s.curve), 1e-10);
      EXPECT_LE(max_interp_error(s, p), 1e-12);
      EXPECT_TRUE(s.moved_points.empty());
    }
  }
}

TEST(PopielNoakes, CorrectedAlgorithm2IsThePopielNoakesStepAtCubicKnots) {
  // 1) Flat R^3: the paper's recursion (sa-c2) from knot 2 on IS the
  //    Popiel-Noakes recursion started from the paper's first cubic
  //    (R_1, Z_1^+, Z_2^-, R_2) on the data R_1..R_N.
  {
    auto M = make_euclidean(3);
    Rng rng(5);
    InterpolationProblem p;
    p.manifold = M;
    for (int k = 0; k <= 9; ++k) p.points.push_back(M->random_point(rng));
    const Solution s = MethodRegistry::builtin().get("sa-c2").solve(p);
    const std::vector<Mat> zm = controls(s, '-'), zp = controls(s, '+');
    const std::vector<Mat> tail(p.points.begin() + 1, p.points.end());
    const c2::PopielNoakesControls c = c2::popiel_noakes_forward(*M, tail, zp[0], zm[1]);
    // PN knot k on `tail` is paper knot k+1; its minus[k+1] is Z_{k+2}^-.
    for (int k = 1; k + 2 <= 9 - 1; ++k) {
      const double scale = 1.0 + zm[k + 1].norm();
      EXPECT_MAT_NEAR(c.minus[k + 1], zm[k + 1], 1e-12 * scale) << "Z" << k + 2 << "-";
      EXPECT_MAT_NEAR(c.plus[k], zp[k], 1e-12 * scale) << "Z" << k + 1 << "+";
    }
  }
  // 2) SO(3) and SO(4), knot by knot: the left-trivialised corrected line 9
  //    and the exact symmetry-differential step coincide to rounding; the
  //    printed line 9 does not; and at knot 1 (degree 2 | 3), where there is
  //    no Popiel-Noakes step, line 6 is C2 only to first order.
  //    (Samples of a smooth curve, h = 0.05, on which the recursion stays
  //    inside the injectivity radius for N = 7: checked first. It leaves it
  //    at N = 9 already.)
  const int N = 7;
  for (int n : {3, 4}) {
    const InterpolationProblem p = smooth_problem(n, N, 0.05, 99);
    const Manifold& M = *p.manifold;
    c2::Algorithm2Options checked;
    checked.wraps = c2::Algorithm2Wraps::Throw;
    ASSERT_NO_THROW(c2::algorithm2_forward(M, p.points, paper::algorithm1_control(M, p.points, 1), checked, "test"));
    const Solution s = MethodRegistry::builtin().get("sa-c2").solve(p);
    const std::vector<Mat> zm = controls(s, '-'), zp = controls(s, '+');
    std::printf("SO(%d), smooth data N = %d, h = 0.05: corrected Algorithm 2 vs Popiel-Noakes, knot by knot\n", n, N);
    for (int i = 2; i <= N - 2; ++i) {
      const auto [next0, next1] = c2::popiel_noakes_step(M, p.points[i], zp[i - 2], zm[i - 1]);
      const auto [v1, v2] = paper::recursion_vectors(M, paper::VectorReading::LeftTrivialisation, p.points[i],
                                                     zp[i - 2], zm[i - 1], next0);
      const Mat printed = M.exp(next0, Mat(v1 - 2.0 * v2));
      const double d_corr = M.distance(next1, zm[i]), d_printed = M.distance(printed, zm[i]);
      std::printf("  knot %d: d(PN, corrected line 9) = %.2e, d(PN, printed line 9) = %.2e, |Log_{R_i} Z_i^-| = %.2f\n",
                  i, d_corr, d_printed, M.distance(p.points[i], zm[i - 1]));
      EXPECT_MAT_NEAR(next0, zp[i - 1], 1e-13);
      EXPECT_LE(d_corr, 1e-12);
      EXPECT_GT(d_printed, 1e-3);
    }
    const auto defects = knot_defects(*s.curve);
    std::printf("  C2 jumps of sa-c2:");
    for (const KnotDefect& k : defects) std::printf(" %.1e", k.acceleration_jump);
    std::printf("\n");
    for (int i = 2; i <= N - 2; ++i)
      EXPECT_LE(defects[i - 1].acceleration_jump, 1e-10 * (1.0 + defects[i - 1].acceleration_left)) << "knot " << i;
    EXPECT_GT(defects[0].acceleration_jump, 1e-8) << "knot 1 (line 6) is exact only on flat space";
    EXPECT_GT(defects[N - 2].acceleration_jump, 1e-8) << "knot N-1 (lifted (15c)) is exact only on flat space";
  }
}

TEST(PopielNoakes, ForwardRecursionGrowsByTwoPlusRootThreePerKnot) {
  std::printf("Popiel-Noakes instability (first segment perturbed by 1e-9):\n");
  for (const ManifoldPtr& M : {make_euclidean(2), make_special_orthogonal(3), make_special_orthogonal(4)}) {
    InterpolationProblem p;
    p.manifold = M;
    const GeneratedData d = generate_smooth(*M, 9, 0.05, 1234);
    p.points = d.points;
    const Solution s = make_popiel_noakes()->solve(p);
    ASSERT_TRUE(s.extra.count("growth_per_knot"));
    const double g = s.extra.at("growth_per_knot");
    std::printf("  %s, smooth data N = 9, h = 0.05: growth per knot %.3f (2+sqrt(3) = %.3f), max control leg %.3g "
                "(data step ~0.05)\n",
                M->name().c_str(), g, 2 + std::sqrt(3.0), s.extra.at("max_control_leg"));
    EXPECT_NEAR(g, 2 + std::sqrt(3.0), 0.3);
    EXPECT_LE(max_interp_error(s, p), 1e-12) << "it moves no point: R_N is the data's";
  }
  // On a longer walk the control polygon blows up until a step leaves the
  // injectivity radius: a CutLocusError naming the knot, not a wrong curve.
  int broke_at = -1;
  for (int N = 3; N <= 40 && broke_at < 0; ++N) {
    const InterpolationProblem p = walk_problem(3, N, 0.5, 2024);
    try {
      (void)make_popiel_noakes()->solve(p);
    } catch (const CutLocusError& e) {
      broke_at = N;
      std::printf("  SO(3), sigma 0.5: first N where the recursion breaks down: %d (%s)\n", N,
                  std::string(e.what()).substr(0, 90).c_str());
    }
  }
  EXPECT_GE(broke_at, 4);
  EXPECT_LE(broke_at, 12);
}

TEST(PopielNoakes, BadInputIsRejected) {
  const auto m = make_popiel_noakes();
  InterpolationProblem p = walk_problem(3, 1, 0.3, 1);
  EXPECT_THROW(m->solve(p), MethodError);
  p = walk_problem(3, 4, 0.3, 1);
  p.options.set("start", "clamped");
  EXPECT_THROW(m->solve(p), InputError);
}

// ---------------------------------------------------------------------------
// sa-c2-shoot
// ---------------------------------------------------------------------------

TEST(Algorithm2Forward, ReproducesTheRegisteredSaC2) {
  // sa-c2 runs c2::algorithm2_forward from Algorithm 1's Z_1^- (recording
  // wraps instead of ignoring them): the public recursion from that Z_1^-
  // must be sa-c2, control point by control point, moved end point
  // included, also on data where the recursion has long left the
  // injectivity radius (no check).
  for (int n : {2, 3, 4})
    for (int N : {3, 4, 8}) {
      const InterpolationProblem p = walk_problem(n, N, 0.5, 600 + 10 * n + N);
      const Solution s = MethodRegistry::builtin().get("sa-c2").solve(p);
      const c2::Algorithm2Controls z =
          c2::algorithm2_forward(*p.manifold, p.points, paper::algorithm1_control(*p.manifold, p.points, 1), {}, "t");
      const std::vector<Mat> zm = controls(s, '-'), zp = controls(s, '+');
      for (int j = 0; j < N - 1; ++j) {
        EXPECT_MAT_NEAR(z.Zminus[j], zm[j], 1e-14) << "SO(" << n << ") N " << N << " Z" << j + 1 << "-";
        EXPECT_MAT_NEAR(z.Zplus[j], zp[j], 1e-14) << "SO(" << n << ") N " << N << " Z" << j + 1 << "+";
      }
      EXPECT_MAT_NEAR(z.moved_end, s.moved_points.at(0).moved, 1e-14) << "SO(" << n << ") N " << N;
    }
}

TEST(SaC2Shoot, OnRmItFindsTheExactC2Interpolant) {
  // Flat: the end point is affine in b_1^-, the shooting target is unique,
  // and it is the square solve of ERRATA 7.
  auto M = make_euclidean(2);
  for (int N : {3, 5, 7}) {
    Rng rng(70 + N);
    InterpolationProblem p;
    p.manifold = M;
    Eigen::MatrixXd P(N + 1, 2);
    for (int k = 0; k <= N; ++k) {
      p.points.push_back(M->random_point(rng));
      P.row(k) = p.points.back().transpose();
    }
    const Solution s = make_sa_c2_shoot()->solve(p);
    EXPECT_EQ(s.status, "ok") << s.notes.front();
    const Eigen::MatrixXd Bm = flat::c2_exact_controls(P);
    const std::vector<Mat> zm = controls(s, '-');
    for (int j = 0; j < N - 1; ++j) EXPECT_MAT_NEAR(zm[j], Mat(Bm.row(j).transpose()), 1e-8) << "N " << N;
  }
}

TEST(SaC2Shoot, SucceedsAtSmallNOnSO3) {
  // From sa-c1's Z_1^- (the brief's start) at N = 3, 4; from sa-c2-exact's a
  // little further. Either way the result is C2 at the cubic-cubic knots but,
  // at knots 1 and N-1, only as C2 as the paper's degree-changing steps
  // (first order): it is NOT the sa-c2-exact curve.
  for (const char* start : {"sa-c1", "sa-c2-exact"}) {
    for (int N : {3, 4, 5, 6}) {
      if (std::string(start) == "sa-c1" && N > 4) continue;
      InterpolationProblem p = walk_problem(3, N, 0.3, 3300 + N);
      p.options.set("start", start);
      const Solution s = make_sa_c2_shoot()->solve(p);
      ASSERT_EQ(s.status, "ok") << start << " N " << N << ": " << s.notes.front();
      EXPECT_LE(s.extra.at("shoot_residual"), 1e-10);
      EXPECT_FALSE(s.trace.empty());
      bool first_order_noted = false;
      for (const std::string& n : s.notes) first_order_noted = first_order_noted || n.find("first order") != std::string::npos;
      EXPECT_TRUE(first_order_noted) << s.notes.size() << ": " << (s.notes.empty() ? "" : s.notes.back());
      ASSERT_EQ(s.moved_points.size(), 1u);
      EXPECT_LE(max_interp_error(s, p), 1e-10);
      InterpolationProblem q = p;
      q.options = Options();
      const Solution e = make_sa_c2_exact()->solve(q);
      double dz = 0.0;
      const std::vector<Mat> a = controls(s, '-'), b = controls(e, '-');
      for (std::size_t j = 0; j < a.size(); ++j) dz = std::max(dz, (a[j] - b[j]).norm());
      const auto defects = knot_defects(*s.curve);
      for (int i = 2; i <= N - 2; ++i) EXPECT_LE(defects[i - 1].acceleration_jump, 1e-9) << "knot " << i;
      // ... not the sa-c2-exact curve: measured 4e-4 to 9e-4 apart, and a
      // first-order C2 jump (5e-3 to 1e-2) where sa-c2-exact's is round-off.
      EXPECT_GT(dz, 1e-5) << start << " N " << N;
      EXPECT_GT(max_c2_defect(*s.curve), 1e-3) << start << " N " << N;
      EXPECT_LE(max_c2_defect(*e.curve), 1e-12) << start << " N " << N;
      std::printf("sa-c2-shoot (start %s) SO(3) N %d: residual %.1e after %.0f evaluations; C2 jump %.2e (sa-c2-exact "
                  "%.1e); max |Z_shoot - Z_exact| %.2e\n",
                  start, N, s.extra.at("shoot_residual"), s.extra.at("evaluations"), max_c2_defect(*s.curve),
                  max_c2_defect(*e.curve), dz);
    }
  }
}

TEST(SaC2Shoot, FailureCurveOverN) {
  // The finding: where shooting stops converging as N grows. One seed per
  // cell (fixed). "cut locus": every trial Z_1^- drove the recursion out of
  // the injectivity radius. Three variants: plain shooting from sa-c1's
  // Z_1^- (the paper's start), from sa-c2-exact's Z_1^- (a near-solution),
  // and continuation in N from sa-c1's.
  std::printf("sa-c2-shoot failure curve on SO(3) random walks (tolerance 1e-10, LN_BOBYQA, 4 starts x 1500 "
              "evaluations); cells: status d(R~_N, R_N) [evaluations]\n");
  struct Variant {
    const char* label;
    const char* start;
    const char* continuation;
  };
  const Variant variants[3] = {{"sa-c1", "sa-c1", "0"}, {"exact", "sa-c2-exact", "0"}, {"contin.", "sa-c1", "1"}};
  const double sigmas[2] = {0.3, 1.0};
  int first_failure[2][3], last_success[2][3];
  bool fails_at_40[2][3];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 3; ++b) {
      first_failure[a][b] = last_success[a][b] = -1;
      fails_at_40[a][b] = false;
    }
  std::printf("  %3s |", "N");
  for (double sg : sigmas)
    for (const Variant& v : variants) std::printf(" s%.1f %-18s|", sg, v.label);
  std::printf("\n");
  for (int N = 3; N <= 40; ++N) {
    std::printf("  %3d |", N);
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 3; ++b) {
        InterpolationProblem p = walk_problem(3, N, sigmas[a], 5100 + N);
        p.options.set("start", variants[b].start);
        p.options.set("continuation", variants[b].continuation);
        bool ok = false;
        char buf[96];
        try {
          const Solution s = make_sa_c2_shoot()->solve(p);
          ok = s.status == "ok";
          std::snprintf(buf, sizeof buf, "%-4s %.0e [%5.0f]", ok ? "ok" : "FAIL", s.extra.at("shoot_residual"),
                        s.extra.at("evaluations"));
        } catch (const CutLocusError&) {
          std::snprintf(buf, sizeof buf, "FAIL cut locus");
        }
        std::printf(" %-23s|", buf);
        if (!ok && first_failure[a][b] < 0) first_failure[a][b] = N;
        if (ok) last_success[a][b] = N;
        if (N == 40) fails_at_40[a][b] = !ok;
      }
    }
    std::printf("\n");
  }
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 3; ++b)
      std::printf("  sigma %.1f, %-8s: first failure at N = %d, last success at N = %d\n", sigmas[a], variants[b].label,
                  first_failure[a][b], last_success[a][b]);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 3; ++b) {
      EXPECT_TRUE(first_failure[a][b] < 0 || first_failure[a][b] > 4)
          << "shooting should work at N <= 4: sigma " << sigmas[a] << " " << variants[b].label;
      EXPECT_TRUE(fails_at_40[a][b]) << "sigma " << sigmas[a] << " " << variants[b].label;
    }
  EXPECT_GT(first_failure[0][1], first_failure[0][0]) << "the near-solution start should reach further at sigma 0.3";
}

TEST(SaC2Shoot, BadInputIsRejected) {
  const auto m = make_sa_c2_shoot();
  InterpolationProblem p = walk_problem(3, 2, 0.3, 1);
  EXPECT_THROW(m->solve(p), MethodError);
  p = walk_problem(3, 4, 0.3, 1);
  p.options.set("algorithm", "LN_NO_SUCH");
  EXPECT_THROW(m->solve(p), InputError);
  // A real NLopt algorithm that NLopt rejects for this problem (global
  // algorithms need finite bounds): the user's choice, so InputError.
  p.options.set("algorithm", "GN_DIRECT");
  EXPECT_THROW(m->solve(p), InputError);
  p.options.set("algorithm", "LN_BOBYQA");
  p.options.set("starts", "0");
  EXPECT_THROW(m->solve(p), InputError);
  p.options.set("starts", "2");
  p.options.set("start", "random");
  EXPECT_THROW(m->solve(p), InputError);
}

}  // namespace
}  // namespace riembez
