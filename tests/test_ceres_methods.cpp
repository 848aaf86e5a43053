// The Ceres-based methods (msa-ceres, riemannian-cubic) and the SO(n)
// ceres::Manifold:
//  - Ceres' own manifold invariants over SO(2..5) (and R^m);
//  - autodiff gradients of both discrete energies against central finite
//    differences along the manifold (SO(3), SO(4), R^3);
//  - msa-ceres on R^m converges to the paper's flat C1 MSA optimum as K grows;
//    on SO(3) random walks it never ends above sa-c1's msa and interpolates;
//  - riemannian-cubic: (a) discrete energy converges as K grows (order
//    printed and bounded), (b) the metrics' msa of its curve converges to the
//    same limit, (c) on R^m and SO(2) both converge to the natural cubic
//    spline's closed-form energy, (d) it interpolates to 1e-12; its curve is
//    C2 to rounding;
//  - traces non-empty and non-increasing; construct-time scaling in N printed.
#include <ceres/manifold_test_utils.h>
#include <glog/logging.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "riembez/core/error.hpp"
#include "riembez/core/logging.hpp"
#include "riembez/core/taylor2.hpp"
#include "riembez/curves/curve.hpp"
#include "riembez/geometry/so_n.hpp"
#include "riembez/geometry/special_orthogonal.hpp"
#include "riembez/experiments/generators.hpp"
#include "riembez/methods/ceres_methods.hpp"
#include "riembez/methods/flat_paper.hpp"
#include "riembez/methods/method.hpp"
#include "riembez/methods/paper_composite.hpp"
#include "riembez/metrics/metrics.hpp"
#include "rotation_support.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

using ceres::Vector;
// The matchers behind EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD.
using ceres::HasCorrectMinusJacobianAt;
using ceres::HasCorrectPlusJacobianAt;
using ceres::HasCorrectRightMultiplyByPlusJacobianAt;
using ceres::MinusPlusIsIdentityAt;
using ceres::MinusPlusJacobianIsIdentityAt;
using ceres::PlusMinusIsIdentityAt;
using ceres::XMinusXIsZeroAt;
using ceres::XPlusZeroIsXAt;

Mat rot2(double a) {
  Mat R(2, 2);
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return R;
}

InterpolationProblem make_problem(ManifoldPtr M, std::vector<Mat> pts, double t0 = 0.0, double dt = 1.0) {
  InterpolationProblem p;
  p.manifold = std::move(M);
  p.points = std::move(pts);
  p.t0 = t0;
  p.dt = dt;
  return p;
}

std::vector<Mat> minus_controls(const Solution& s) {
  std::vector<Mat> out;
  for (const auto& [label, m] : s.control_points)
    if (label.back() == '-') out.push_back(m);
  return out;
}

double msa_of(const Solution& s) { return mean_square_acceleration(*s.curve).value; }

/// Observed order of a sequence converging as h halves: log2 of the ratio of
/// successive differences.
double order_from_three(double a, double b, double c) { return std::log2(std::abs(a - b) / std::abs(b - c)); }

// ------------------------------------------------------------ manifold ----

TEST(SOManifold, CeresInvariantsHoldOverSO2to5) {
  for (int n = 2; n <= 5; ++n) {
    SCOPED_TRACE("SO(" + std::to_string(n) + ")");
    const SpecialOrthogonalManifold manifold(n);
    auto M = make_special_orthogonal(n);
    Rng rng(100 + n);
    for (int trial = 0; trial < 4; ++trial) {
      const Mat R = M->random_point(rng);
      const Vector x = Eigen::Map<const Vector>(R.data(), R.size());
      Vector delta(manifold.TangentSize()), dy(manifold.TangentSize());
      for (int k = 0; k < delta.size(); ++k) {
        delta(k) = rng.normal();
        dy(k) = rng.normal();
      }
      delta *= (0.3 + 0.5 * trial) / delta.norm();  // max rotation angle <= |delta|: inside the injectivity radius
      dy *= 1.2 / dy.norm();
      Vector y(x.size());
      ASSERT_TRUE(manifold.Plus(x.data(), dy.data(), y.data()));
      EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-9);
    }
  }
}

TEST(GeometryManifold, CeresInvariantsHoldOnEveryOtherSpace) {
  for (const std::string spec : {"S^1", "S^2", "S^3", "SPD(1)", "SPD(2)", "SPD(3)", "Gr(3,1)", "Gr(4,2)", "Gr(5,2)",
                                 "H^1", "H^2", "H^3"}) {
    SCOPED_TRACE(spec);
    const ManifoldPtr M = make_manifold(spec);
    const auto manifold = make_ceres_manifold(*M);
    ASSERT_NE(dynamic_cast<const GeometryManifold*>(manifold.get()), nullptr);
    ASSERT_EQ(manifold->AmbientSize(), M->rows() * M->cols());
    ASSERT_EQ(manifold->TangentSize(), M->dim());
    Rng rng(300);
    for (int trial = 0; trial < 4; ++trial) {
      const Mat X = M->random_point(rng);
      const Vector x = Eigen::Map<const Vector>(X.data(), X.size());
      Vector delta(manifold->TangentSize()), dy(manifold->TangentSize());
      for (int k = 0; k < delta.size(); ++k) {
        delta(k) = rng.normal();
        dy(k) = rng.normal();
      }
      // Well inside the injectivity radius (pi/2 on Gr, pi on S^d).
      delta *= (0.2 + 0.3 * trial) / delta.norm();
      dy *= 0.9 / dy.norm();
      Vector y(x.size());
      ASSERT_TRUE(manifold->Plus(x.data(), dy.data(), y.data()));
      EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD((*manifold), x, delta, y, 1e-9);
    }
  }
}

TEST(GeometryManifold, MinusIsTheSpacesCoordinatesOfItsLogAndACutLocusIsARejectedStep) {
  // One coordinate system: Ceres' Minus is to_coordinates(Log) on every
  // space, the SO(n) fast path included.
  for (const std::string spec : {"SO(3)", "SO(4)", "S^2", "SPD(3)", "Gr(4,2)", "H^2"}) {
    SCOPED_TRACE(spec);
    const ManifoldPtr M = make_manifold(spec);
    const auto manifold = make_ceres_manifold(*M);
    Rng rng(301);
    const Mat X = M->random_point(rng);
    const Mat Y = M->exp(X, M->random_unit_tangent(X, rng) * 0.7);
    Eigen::VectorXd d(M->dim());
    ASSERT_TRUE(manifold->Minus(Y.data(), X.data(), d.data()));
    EXPECT_LE((d - M->to_coordinates(X, M->log(X, Y))).norm(), 1e-14);
  }
  const ManifoldPtr S2 = make_manifold("S^2");
  const auto sphere = make_ceres_manifold(*S2);
  const Mat p = S2->identity();
  const Mat q = -p;
  Eigen::VectorXd d(2);
  EXPECT_FALSE(sphere->Minus(q.data(), p.data(), d.data()));
}

TEST(SOManifold, BasisIsFrobeniusOrthonormalAndMatchesTheDocumentedLayout) {
  using SO = SpecialOrthogonal<double>;
  for (int n = 2; n <= 5; ++n) {
    const int d = n * (n - 1) / 2;
    Rng rng(7 + n);
    Eigen::VectorXd a(d), b(d);
    for (int k = 0; k < d; ++k) {
      a(k) = rng.normal();
      b(k) = rng.normal();
    }
    const Mat A = SO::hat(n, a), B = SO::hat(n, b);
    EXPECT_NEAR((A.transpose() * B).trace(), a.dot(b), 1e-12);
    EXPECT_MAT_NEAR(Mat(A + A.transpose()), Mat::Zero(n, n), 0.0);
    EXPECT_MAT_NEAR(Mat(SO::vee(A)), Mat(a), 1e-14);
    // E_k(j, i) = +1/sqrt 2 for the k-th pair (i, j), i < j, lexicographic.
    int k = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j, ++k) {
        const Mat E = SO::hat(n, Eigen::VectorXd::Unit(d, k));
        EXPECT_NEAR(E(j, i), 1.0 / std::sqrt(2.0), 2e-16) << k;
        EXPECT_EQ(E(i, j), -E(j, i));
        EXPECT_EQ(E.cwiseAbs().sum(), 2.0 * std::abs(E(j, i)));
      }
    const Mat R = make_special_orthogonal(n)->random_point(rng);
    const Mat P = SpecialOrthogonalManifold::tangent_basis(R);
    EXPECT_MAT_NEAR(Mat(P.transpose() * P), Mat::Identity(d, d), 1e-13);
    // Column-major ambient layout: column k of P is vec(R E_k).
    Eigen::VectorXd e = Eigen::VectorXd::Zero(d);
    e(d - 1) = 1.0;
    const Mat RE = R * SO::hat(n, e);
    EXPECT_MAT_NEAR(Mat(P.col(d - 1)), Mat(Eigen::Map<const Eigen::VectorXd>(RE.data(), n * n)), 1e-15);
  }
  // SO(2): delta = sqrt(2) * (counter-clockwise angle).
  const SpecialOrthogonalManifold so2(2);
  const Mat R = rot2(0.4);
  const double delta = 0.3 * std::sqrt(2.0);
  Mat out(2, 2);
  ASSERT_TRUE(so2.Plus(R.data(), &delta, out.data()));
  EXPECT_MAT_NEAR(out, rot2(0.7), 1e-15);
}

TEST(SOManifold, EuclideanFactoryAndInvariants) {
  auto M = make_euclidean(3);
  auto manifold = make_ceres_manifold(*M);
  ASSERT_EQ(manifold->AmbientSize(), 3);
  ASSERT_EQ(manifold->TangentSize(), 3);
  const Vector x = Vector::Constant(3, 0.5), delta = Vector::Constant(3, -0.25), y = Vector::Constant(3, 2.0);
  EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD((*manifold), x, delta, y, 1e-12);
  EXPECT_EQ(make_ceres_manifold(*make_special_orthogonal(4))->TangentSize(), 6);
}

// ------------------------------------------------- autodiff vs finite diff ----

/// Central differences of f along the tangent coordinates of every block.
Eigen::VectorXd fd_gradient(const Manifold& M, std::vector<Mat> X,
                            const std::function<double(const std::vector<Mat>&)>& f, double eps) {
  auto manifold = make_ceres_manifold(M);
  const int d = manifold->TangentSize();
  Eigen::VectorXd g(static_cast<Eigen::Index>(X.size()) * d);
  for (std::size_t b = 0; b < X.size(); ++b) {
    const Mat x0 = X[b];
    for (int k = 0; k < d; ++k) {
      Eigen::VectorXd delta = Eigen::VectorXd::Zero(d);
      delta(k) = eps;
      Mat xp(x0.rows(), x0.cols()), xm(x0.rows(), x0.cols());
      manifold->Plus(x0.data(), delta.data(), xp.data());
      delta(k) = -eps;
      manifold->Plus(x0.data(), delta.data(), xm.data());
      X[b] = xp;
      const double fp = f(X);
      X[b] = xm;
      const double fm = f(X);
      X[b] = x0;
      g(static_cast<Eigen::Index>(b) * d + k) = (fp - fm) / (2 * eps);
    }
  }
  return g;
}

TEST(CeresAutodiff, CompositeEnergyGradientMatchesFiniteDifferences) {
  struct Case {
    ManifoldPtr M;
    double sigma;
  };
  for (const Case& c : {Case{make_special_orthogonal(3), 0.8}, Case{make_special_orthogonal(4), 0.6},
                        Case{make_special_orthogonal(2), 0.5}, Case{make_euclidean(3), 1.0},
                        Case{make_manifold("S^2"), 0.6}, Case{make_manifold("SPD(3)"), 0.6},
                        Case{make_manifold("Gr(4,2)"), 0.4}, Case{make_manifold("H^2"), 0.6}}) {
    SCOPED_TRACE(c.M->name());
    const int N = 5, K = 6;
    const double dt = 0.7;
    const std::vector<Mat> R = generate_random_walk(*c.M, N, c.sigma, 11).points;
    std::vector<Mat> Z;
    Rng rng(12);
    for (int i = 1; i <= N - 1; ++i) {  // sa-c1 controls, perturbed so the gradient is far from zero
      const Mat z = paper::algorithm1_control(*c.M, R, i);
      Z.push_back(c.M->exp(z, c.M->random_unit_tangent(z, rng) * 0.2));
    }
    for (auto mode : {ceres_detail::MsaDiscretisation::Gauss, ceres_detail::MsaDiscretisation::FiniteDifference}) {
      SCOPED_TRACE(mode == ceres_detail::MsaDiscretisation::Gauss ? "gauss" : "fd");
      Eigen::VectorXd g;
      const double E = ceres_detail::composite_discrete_energy_gradient(*c.M, R, Z, K, dt, mode, &g);
      EXPECT_NEAR(E, ceres_detail::composite_discrete_energy(*c.M, R, Z, K, dt, mode), 1e-12 * E);
      const Eigen::VectorXd fd = fd_gradient(
          *c.M, Z,
          [&](const std::vector<Mat>& X) { return ceres_detail::composite_discrete_energy(*c.M, R, X, K, dt, mode); },
          1e-5);
      ASSERT_EQ(g.size(), fd.size());
      EXPECT_GT(g.norm(), 1e-3);
      EXPECT_LT((g - fd).norm(), 1e-6 * g.norm()) << "autodiff " << g.transpose() << "\nfd       " << fd.transpose();
    }
  }
}

TEST(CeresAutodiff, GridEnergyGradientMatchesFiniteDifferences) {
  for (const ManifoldPtr& M : {make_special_orthogonal(3), make_special_orthogonal(5), make_euclidean(2),
                               make_manifold("S^2"), make_manifold("SPD(3)"), make_manifold("Gr(4,2)"),
                               make_manifold("H^3")}) {
    SCOPED_TRACE(M->name());
    const int Mg = 7;
    const double h = 0.1;
    Rng rng(21);
    std::vector<Mat> grid{M->random_point(rng)};
    Mat v = M->random_unit_tangent(grid[0], rng);
    for (int j = 0; j < Mg; ++j) {  // a curving walk with steps ~0.1
      const Mat next = M->exp(grid.back(), v * 0.1);
      v = M->project_tangent(next, Mat(M->transport(grid.back(), next, v) + 0.5 * M->random_unit_tangent(next, rng)));
      grid.push_back(next);
    }
    Eigen::VectorXd g;
    const double E = ceres_detail::grid_discrete_energy(*M, grid, h, &g);
    const Eigen::VectorXd fd = fd_gradient(
        *M, grid, [&](const std::vector<Mat>& X) { return ceres_detail::grid_discrete_energy(*M, X, h); }, 1e-6);
    EXPECT_GT(E, 0.0);
    EXPECT_LT((g - fd).norm(), 1e-6 * g.norm()) << "autodiff " << g.transpose() << "\nfd       " << fd.transpose();
    // The energy is the direct sum of |Log_{g_j} g_{j+1} + Log_{g_j} g_{j-1}|^2
    // h / h^4 in the metric at g_j (on SO(n) the residual's algebra form
    // log(g_j^T g_{j+1}) - log(g_{j-1}^T g_j) is the same vector).
    double direct = 0.0;
    for (int j = 1; j < Mg; ++j) {
      const Mat a = M->log(grid[j], grid[j + 1]) + M->log(grid[j], grid[j - 1]);
      direct += M->inner(grid[j], a, a) / (h * h * h);
    }
    EXPECT_NEAR(E, direct, 1e-10 * E);
  }
}

using testing::structured_rotation;

TEST(CeresAutodiff, GridAccelerationAnalyticJacobiansEqualTheJetsToOneInATrillion) {
  // riemannian-cubic's residual on SO(4..8): the analytic Jacobians of the
  // edge increments (so::log_increment_jacobians) against the same cost on
  // ceres::Jet, residuals and all three ambient Jacobian blocks, from grid
  // steps to edges near the cut locus, uniform and non-uniform steps.
  for (int n = 4; n <= 8; ++n) {
    const ManifoldPtr M = make_special_orthogonal(n);
    SCOPED_TRACE(M->name());
    Rng rng(100 + n);
    const int amb = n * n, d = n * (n - 1) / 2;
    for (double angle : {1e-9, 1e-3, 0.05, 0.5, 1.5, 2.5, 3.0}) {
      for (int kind = 0; kind < 3; ++kind) {
        for (const auto& [ha, hb] : {std::pair<double, double>{0.1, 0.1}, {0.1, 0.25}}) {
          SCOPED_TRACE("angle " + std::to_string(angle) + " kind " + std::to_string(kind));
          std::vector<Mat> X{M->random_point(rng)};
          for (int j = 0; j < 2; ++j) X.push_back(X.back() * structured_rotation(*M, rng, angle, kind));
          Mat DA, DB;  // the analytic path is the one compared (no fallback to the Jets)
          ASSERT_TRUE(so::log_increment_jacobians(Mat(X[0].transpose() * M->log(X[0], X[1])), &DA, &DB));
          const std::unique_ptr<ceres::CostFunction> fast(
              ceres_detail::make_grid_acceleration_cost(*M, ha, hb, 1.0, true));
          const std::unique_ptr<ceres::CostFunction> ref(
              ceres_detail::make_grid_acceleration_cost(*M, ha, hb, 1.0, false));
          const double* params[3] = {X[0].data(), X[1].data(), X[2].data()};
          std::vector<double> rf(d), rr(d);
          std::vector<std::vector<double>> jf(3, std::vector<double>(d * amb)), jr = jf;
          double* pf[3] = {jf[0].data(), jf[1].data(), jf[2].data()};
          double* pr[3] = {jr[0].data(), jr[1].data(), jr[2].data()};
          ASSERT_TRUE(fast->Evaluate(params, rf.data(), pf));
          ASSERT_TRUE(ref->Evaluate(params, rr.data(), pr));
          auto close = [](const std::vector<double>& a, const std::vector<double>& b) {
            const Eigen::Map<const Eigen::VectorXd> va(a.data(), a.size()), vb(b.data(), b.size());
            return (va - vb).norm() <= 1e-12 * std::max(1.0, vb.norm());
          };
          EXPECT_TRUE(close(rf, rr)) << "residuals";
          for (int b = 0; b < 3; ++b) EXPECT_TRUE(close(jf[b], jr[b])) << "Jacobian block " << b;
          // Without Jacobians: the residuals alone, the same doubles as with them.
          std::vector<double> r0(d);
          ASSERT_TRUE(fast->Evaluate(params, r0.data(), nullptr));
          EXPECT_EQ(r0, rf);
        }
      }
    }
  }
}

// ------------------------------------------------------------ msa-ceres ----

TEST(MsaCeres, FlatRmReproducesThePapersC1MsaOptimum) {
  // On R^m the paper's C1 MSA optimum (flat::c1_msa_controls) is the exact
  // minimiser. "gauss" integrates the (quadratic) integrand exactly: the
  // discrete optimum is that optimum for every K >= 2, from any start.
  // "fd" has an O(h^2) quadrature bias: its optimum converges to it as K
  // grows (and, being worse in the true msa, the method returns its start).
  const int N = 6, m = 2;
  Rng rng(31);
  Eigen::MatrixXd P(N + 1, m);
  for (int k = 0; k <= N; ++k)
    for (int c = 0; c < m; ++c) P(k, c) = 0.8 * k * (c == 0) + rng.normal();
  std::vector<Mat> pts;
  for (int k = 0; k <= N; ++k) pts.push_back(Mat(P.row(k).transpose()));
  const auto M = make_euclidean(m);
  InterpolationProblem p = make_problem(M, pts, 0.5, 1.5);
  const Eigen::MatrixXd B = flat::c1_msa_controls(P);
  const double E_exact = flat::composite_energy(P, B) / (1.5 * 1.5 * 1.5);  // t = t0 + 1.5 x
  auto err_of = [&](const std::vector<Mat>& Z) {
    double e = 0.0;
    for (int j = 0; j < N - 1; ++j) e = std::max(e, (Z[j] - Mat(B.row(j).transpose())).norm());
    return e;
  };
  std::vector<Mat> Zbad;  // a start far from the optimum
  for (int j = 0; j < N - 1; ++j) Zbad.push_back(Mat(B.row(j).transpose()) + Mat::Constant(m, 1, 0.7));
  ceres_detail::SolverSettings settings;  // tight: a linear least-squares problem, solved to rounding
  settings.function_tolerance = settings.gradient_tolerance = settings.parameter_tolerance = 1e-16;
  for (int K : {2, 4, 8}) {
    p.options.set("samples_per_segment", std::to_string(K));
    const Solution s = make_msa_ceres()->solve(p);
    EXPECT_LT(err_of(minus_controls(s)), 1e-12) << "K " << K;
    EXPECT_NEAR(s.extra.at("msa_discrete"), E_exact, 1e-12 * E_exact);
    EXPECT_NEAR(msa_of(s), E_exact, 1e-9 * E_exact);
    const std::vector<Mat> Z =
        ceres_detail::optimise_composite(*M, pts, Zbad, K, 1.5, ceres_detail::MsaDiscretisation::Gauss, settings);
    // A cost-based stopping rule resolves the minimiser to ~sqrt(eps) only.
    EXPECT_LT(err_of(Z), 1e-7) << "gauss from a far start, K " << K;
  }
  std::vector<double> err;
  for (int K : {8, 16, 32}) {
    const std::vector<Mat> Z = ceres_detail::optimise_composite(
        *M, pts, Zbad, K, 1.5, ceres_detail::MsaDiscretisation::FiniteDifference, settings);
    err.push_back(err_of(Z));
    std::printf("fd K=%2d: max |Z - flat optimum| = %.3e\n", K, err.back());
  }
  std::printf("fd: control-point error order %.2f, %.2f\n", std::log2(err[0] / err[1]), std::log2(err[1] / err[2]));
  EXPECT_LT(err[1], err[0] / 3.0);
  EXPECT_LT(err[2], err[1] / 3.0);
  // And through the method: it returns the (better) start with a note.
  p.options.set("discretisation", "fd");
  p.options.set("samples_per_segment", "16");
  const Solution s = make_msa_ceres()->solve(p);
  EXPECT_EQ(s.extra.at("returned_start"), 1.0);
  EXPECT_LT(err_of(minus_controls(s)), 1e-12);
}

TEST(MsaCeres, FlatSmallestNAndSO2) {
  // N = 3 (one cubic between two quadratics, both ties at quadratic-cubic
  // knots) on R^1, and SO(2) angles (flat: the same optimum as the angles'),
  // both from a far start so that the optimiser, not sa-c1, finds it.
  ceres_detail::SolverSettings settings;
  settings.function_tolerance = settings.gradient_tolerance = settings.parameter_tolerance = 1e-16;
  Eigen::MatrixXd P(4, 1);
  P << 0.1, 0.9, 0.4, 1.3;
  std::vector<Mat> ptsR, ptsS;
  for (int k = 0; k <= 3; ++k) {
    ptsR.push_back(Mat::Constant(1, 1, P(k, 0)));
    ptsS.push_back(rot2(P(k, 0)));
  }
  const Eigen::MatrixXd B = flat::c1_msa_controls(P);
  const std::vector<Mat> ZR = ceres_detail::optimise_composite(
      *make_euclidean(1), ptsR, {Mat::Constant(1, 1, 2.0), Mat::Constant(1, 1, -1.0)}, 3, 1.0,
      ceres_detail::MsaDiscretisation::Gauss, settings);
  const std::vector<Mat> ZS = ceres_detail::optimise_composite(*make_special_orthogonal(2), ptsS,
                                                               {rot2(1.5), rot2(-0.5)}, 3, 1.0,
                                                               ceres_detail::MsaDiscretisation::Gauss, settings);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(ZR[j](0, 0), B(j, 0), 1e-7);
    EXPECT_MAT_NEAR(ZS[j], rot2(B(j, 0)), 1e-7);
  }
}

TEST(MsaCeres, NeverIncreasesMsaOverSaC1OnSO3AndInterpolates) {
  auto M = make_special_orthogonal(3);
  auto method = make_msa_ceres();
  int improved = 0, cases = 0;
  for (double sigma : {0.3, 1.0}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const GeneratedData data = generate_random_walk(*M, 7, sigma, seed);
      InterpolationProblem p = make_problem(M, data.points, 0.0, 1.0);
      const Solution start = MethodRegistry::builtin().get("sa-c1").solve(p);
      const Solution s = method->solve(p);
      const double m0 = msa_of(start), m1 = msa_of(s);
      ++cases;
      if (m1 < m0 * (1 - 1e-8)) ++improved;  // the msa metric is accurate to 1e-9 relative
      EXPECT_LE(m1, m0) << "sigma " << sigma << " seed " << seed;
      // m1 <= m0 is guaranteed by the method's fallback to its start; with
      // the default gauss discretisation the optimiser's result must be the
      // one returned, and strictly better.
      EXPECT_EQ(s.extra.at("returned_start"), 0.0) << "sigma " << sigma << " seed " << seed;
      for (const std::string& n : s.notes)
        EXPECT_EQ(n.find("returned the start"), std::string::npos) << n;
      EXPECT_LT(m1, m0) << "sigma " << sigma << " seed " << seed;
      EXPECT_NEAR(s.extra.at("msa_ratio_to_start"), m1 / m0, 1e-9);
      EXPECT_NEAR(s.extra.at("msa_start"), m0, 1e-9 * m0);
      for (double e : interpolation_errors(*s.curve, p)) EXPECT_LE(e, 1e-12);
      for (const KnotDefect& k : knot_defects(*s.curve)) EXPECT_LE(k.velocity_jump, 1e-9);
      // The trace: iteration 0 is the start, the cost never goes up.
      ASSERT_GE(s.trace.size(), 2u);
      EXPECT_EQ(s.trace.front().iteration, 0);
      EXPECT_NEAR(s.trace.front().cost, s.extra.at("msa_discrete_start"), 1e-12 * s.trace.front().cost);
      for (std::size_t i = 1; i < s.trace.size(); ++i) EXPECT_LE(s.trace[i].cost, s.trace[i - 1].cost);
      EXPECT_LT(s.trace.back().cost, s.trace.front().cost);
      std::printf("msa-ceres SO(3) sigma %.1f seed %d: msa %.8g -> %.8g (ratio - 1 = %.2e), %d iterations\n", sigma,
                  static_cast<int>(seed), m0, m1, m1 / m0 - 1, static_cast<int>(s.extra.at("iterations")));
    }
  }
  EXPECT_EQ(improved, cases);  // sa-c1 is never the optimum on curved data
}

TEST(MsaCeres, CoarseDiscretisationFallsBackToTheStartWhenWorse) {
  // With "fd" and K = 4 the discrete energy is biased by O(h^2) ~ 1e-1; its
  // optimum need not lower the true msa. Whatever happens, the returned curve is not
  // worse than sa-c1, and if the start was returned a note says so.
  auto M = make_special_orthogonal(3);
  auto method = make_msa_ceres();
  int fallbacks = 0;
  for (std::uint64_t seed : {5u, 6u, 7u, 8u}) {
    InterpolationProblem p = make_problem(M, generate_random_walk(*M, 6, 1.2, seed).points);
    p.options.set("samples_per_segment", "4");
    p.options.set("discretisation", "fd");
    const Solution s = method->solve(p);
    InterpolationProblem start = p;
    start.options = Options();  // sa-c1 has no options
    const double m0 = msa_of(MethodRegistry::builtin().get("sa-c1").solve(start));
    // Never worse than its start beyond the msa's own accuracy (1e-9): the
    // method keeps its optimum when the two agree within it.
    EXPECT_LE(msa_of(s), m0 * (1.0 + 1e-9));
    if (s.extra.at("returned_start") == 1.0) {
      ++fallbacks;
      EXPECT_DOUBLE_EQ(s.extra.at("msa_ratio_to_start"), 1.0);
      bool noted = false;
      for (const std::string& n : s.notes) noted = noted || n.find("returned the start") != std::string::npos;
      EXPECT_TRUE(noted);
    }
  }
  std::printf("msa-ceres fd K=4: %d of 4 runs returned the start\n", fallbacks);
  EXPECT_GT(fallbacks, 0);  // the branch is exercised
}

TEST(MsaCeres, AnIterationCapIsNotConvergedNeverOk) {
  auto M = make_special_orthogonal(3);
  auto method = make_msa_ceres();
  InterpolationProblem p = make_problem(M, generate_random_walk(*M, 6, 1.2, 11).points);
  p.options.set("start", "local");  // far from the optimum: one step cannot converge
  const Solution full = method->solve(p);
  ASSERT_EQ(full.status, "ok") << (full.notes.empty() ? "" : full.notes.front());
  ASSERT_GT(full.extra.at("iterations"), 1.0);
  p.options.set("max_iterations", "1");
  const Solution capped = method->solve(p);
  EXPECT_EQ(capped.status, "not_converged");
  EXPECT_EQ(capped.extra.at("converged"), 0.0);
  EXPECT_GE(capped.extra.at("iterations"), 1.0);  // successful + unsuccessful steps
  EXPECT_LE(capped.extra.at("iterations"), 2.0);
  bool noted = false;
  for (const std::string& n : capped.notes) noted = noted || n.find("Ceres did not converge") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(MsaCeres, ACutLocusThatStopsCeresIsACutLocusError) {
  // Z_1^- exactly a half turn from R_0: the first segment's geodesic from R_0
  // has no unique log, so Ceres cannot evaluate its start. That is the typed
  // failure of the solve (CutLocusError), not a silent return of the start.
  auto M = make_special_orthogonal(3);
  const std::vector<Mat> R = generate_random_walk(*M, 4, 0.3, 3).points;
  std::vector<Mat> Z;
  for (int i = 1; i <= 3; ++i) Z.push_back(paper::algorithm1_control_local(*M, R, i, 8));
  const Mat half_turn = (Mat(3, 3) << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();
  Z[0] = R[0] * half_turn;
  const ceres_detail::SolverSettings settings;
  for (auto mode : {ceres_detail::MsaDiscretisation::Gauss, ceres_detail::MsaDiscretisation::FiniteDifference}) {
    try {
      (void)ceres_detail::optimise_composite(*M, R, Z, 8, 1.0, mode, settings);
      ADD_FAILURE() << "no error";
    } catch (const CutLocusError& e) {
      EXPECT_THAT(e.what(), ::testing::AllOf(::testing::HasSubstr("msa-ceres: Ceres failed"),
                                              ::testing::HasSubstr("cut locus")));
    }
    EXPECT_THROW((void)ceres_detail::composite_discrete_energy_gradient(*M, R, Z, 8, 1.0, mode, nullptr),
                 CutLocusError);
  }
  // riemannian-cubic's grid energy: neighbouring grid points a half turn apart.
  const std::vector<Mat> grid = {Mat::Identity(3, 3), half_turn, Mat::Identity(3, 3)};
  EXPECT_THROW((void)ceres_detail::grid_discrete_energy(*M, grid, 0.5), CutLocusError);
}

// Ceres prints "Terminating: Residual and Jacobian evaluation failed." through
// glog whatever its logging_type; the CLI and the Python module silence it
// with quiet_solver_logging(), since the failure is in the status.
TEST(MsaCeres, QuietSolverLoggingSilencesCeresFailureLines) {
  auto M = make_special_orthogonal(3);
  const std::vector<Mat> R = generate_random_walk(*M, 4, 0.3, 3).points;
  std::vector<Mat> Z;
  for (int i = 1; i <= 3; ++i) Z.push_back(paper::algorithm1_control_local(*M, R, i, 8));
  Z[0] = R[0] * (Mat(3, 3) << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();
  const auto failing_solve = [&] {
    try {
      (void)ceres_detail::optimise_composite(*M, R, Z, 8, 1.0, ceres_detail::MsaDiscretisation::Gauss, {});
    } catch (const CutLocusError&) {
    }
  };
  const int saved = FLAGS_minloglevel;
  FLAGS_minloglevel = 0;
  ::testing::internal::CaptureStderr();
  failing_solve();
  const std::string loud = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(loud, ::testing::HasSubstr("Terminating")) << "the line this test silences is no longer printed: update it";
  quiet_solver_logging();
  ::testing::internal::CaptureStderr();
  failing_solve();
  const std::string quiet = ::testing::internal::GetCapturedStderr();
  FLAGS_minloglevel = saved;
  EXPECT_EQ(quiet, "");
}

TEST(MsaCeres, WorksOnSO4AndRejectsBadOptions) {
  auto M = make_special_orthogonal(4);
  InterpolationProblem p = make_problem(M, generate_random_walk(*M, 4, 0.6, 9).points, 1.0, 2.0);
  p.options.set("samples_per_segment", "8");
  auto method = make_msa_ceres();
  const Solution s = method->solve(p);
  EXPECT_LT(s.extra.at("msa_ratio_to_start"), 1.0);
  for (double e : interpolation_errors(*s.curve, p)) EXPECT_LE(e, 1e-12);
  p.options.set("samples_per_segment", "1");
  EXPECT_THROW(method->solve(p), InputError);
  p.options.set("samples_per_segment", "x");
  EXPECT_THROW(method->solve(p), InputError);
}

// ---------------------------------------------------- riemannian-cubic ----

/// The natural cubic spline through rows of Y at uniform knots (spacing dt):
/// the second derivatives at the knots.
Eigen::MatrixXd natural_spline_moments(const Eigen::MatrixXd& Y, double dt) {
  const int N = static_cast<int>(Y.rows()) - 1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N - 1, N - 1), rhs(N - 1, Y.cols());
  for (int i = 1; i <= N - 1; ++i) {
    A(i - 1, i - 1) = 4.0;
    if (i > 1) A(i - 1, i - 2) = 1.0;
    if (i < N - 1) A(i - 1, i) = 1.0;
    rhs.row(i - 1) = 6.0 * (Y.row(i + 1) - 2.0 * Y.row(i) + Y.row(i - 1)) / (dt * dt);
  }
  Eigen::MatrixXd Mm = Eigen::MatrixXd::Zero(N + 1, Y.cols());
  Mm.middleRows(1, N - 1) = A.lu().solve(rhs);
  return Mm;
}
double natural_spline_energy(const Eigen::MatrixXd& Y, double dt) {
  const Eigen::MatrixXd Mm = natural_spline_moments(Y, dt);
  double E = 0.0;
  for (int s = 0; s + 1 < Mm.rows(); ++s)
    E += dt / 3.0 * (Mm.row(s).squaredNorm() + Mm.row(s).dot(Mm.row(s + 1)) + Mm.row(s + 1).squaredNorm());
  return E;
}
Eigen::RowVectorXd natural_spline_value(const Eigen::MatrixXd& Y, double dt, double t) {
  const Eigen::MatrixXd Mm = natural_spline_moments(Y, dt);
  const int N = static_cast<int>(Y.rows()) - 1;
  const int i = std::min(N - 1, static_cast<int>(std::floor(t / dt)));
  const double a = (i + 1) * dt - t, b = t - i * dt;
  return Mm.row(i) * a * a * a / (6 * dt) + Mm.row(i + 1) * b * b * b / (6 * dt) +
         (Y.row(i) - Mm.row(i) * dt * dt / 6) * a / dt + (Y.row(i + 1) - Mm.row(i + 1) * dt * dt / 6) * b / dt;
}

TEST(RiemannianCubic, SO3EnergyConvergesAndTheCurvesMsaHasTheSameLimit) {
  auto M = make_special_orthogonal(3);
  const GeneratedData data = generate_random_walk(*M, 5, 0.8, 41);
  InterpolationProblem p = make_problem(M, data.points, 0.0, 1.0);
  auto method = make_riemannian_cubic();
  std::vector<double> E, msa;
  const std::vector<int> Ks{8, 16, 32, 64};
  for (int K : Ks) {
    p.options.set("points_per_segment", std::to_string(K));
    const Solution s = method->solve(p);
    EXPECT_EQ(s.status, "ok") << (s.notes.empty() ? "" : s.notes.front());
    E.push_back(s.extra.at("msa_discrete"));
    msa.push_back(msa_of(s));
    // (d) the data are interpolated exactly.
    for (double e : interpolation_errors(*s.curve, p)) EXPECT_LE(e, 1e-12);
    // C2 to rounding at every grid time (the quintic Hermite curve).
    double c1 = 0.0, c2 = 0.0;
    for (const KnotDefect& k : knot_defects(*s.curve)) {
      c1 = std::max(c1, k.velocity_jump);
      c2 = std::max(c2, k.acceleration_jump);
    }
    EXPECT_LE(c1, 1e-10);
    EXPECT_LE(c2, 1e-8);
    ASSERT_FALSE(s.trace.empty());
    for (std::size_t i = 1; i < s.trace.size(); ++i) EXPECT_LE(s.trace[i].cost, s.trace[i - 1].cost);
    std::printf("riemannian-cubic SO(3) K=%2d: E_h = %.10f, msa(curve) = %.10f, %d iterations, %.3f s\n", K, E.back(),
                msa.back(), static_cast<int>(s.extra.at("iterations")), s.construct_s);
  }
  const double pE = order_from_three(E[1], E[2], E[3]), pM = order_from_three(msa[1], msa[2], msa[3]);
  const double limit = E[3] + (E[3] - E[2]) / (std::pow(2.0, pE) - 1.0);  // Richardson with the observed order
  std::printf("riemannian-cubic SO(3): observed order of E_h %.2f, of msa(curve) %.2f; limit %.10f\n", pE, pM, limit);
  EXPECT_GT(pE, 1.7);
  EXPECT_LT(pE, 2.5);
  // (b) both sequences tend to the same limit, the curve's msa at least at O(h^2).
  EXPECT_LT(std::abs(msa[3] - limit), std::abs(msa[1] - limit) / 8.0 + 1e-9 * limit);
  EXPECT_LT(std::abs(msa[3] - limit) / limit, 2e-3);
  EXPECT_LT(std::abs(E[3] - limit) / limit, 2e-3);
}

TEST(RiemannianCubic, FlatSpacesConvergeToTheNaturalCubicSpline) {
  // R^3 and SO(2) (angles: |hat(theta'')|_F^2 = 2 theta''^2, ERRATA 8).
  const int N = 5;
  const double dt = 0.5;
  Rng rng(51);
  Eigen::MatrixXd Y(N + 1, 3), A(N + 1, 1);
  for (int k = 0; k <= N; ++k) {
    for (int c = 0; c < 3; ++c) Y(k, c) = rng.normal();
    A(k, 0) = 0.3 * k + 0.4 * rng.normal();
  }
  std::vector<Mat> ptsR, ptsS;
  for (int k = 0; k <= N; ++k) {
    ptsR.push_back(Mat(Y.row(k).transpose()));
    ptsS.push_back(rot2(A(k, 0)));
  }
  struct Case {
    std::string name;
    InterpolationProblem p;
    double E_exact;
  };
  std::vector<Case> cases{{"R^3", make_problem(make_euclidean(3), ptsR, 0.0, dt), natural_spline_energy(Y, dt)},
                          {"SO(2)", make_problem(make_special_orthogonal(2), ptsS, 0.0, dt),
                           2.0 * natural_spline_energy(A, dt)}};
  auto method = make_riemannian_cubic();
  for (Case& c : cases) {
    std::vector<double> errE, errM, errX;
    for (int K : {8, 16, 32}) {
      c.p.options.set("points_per_segment", std::to_string(K));
      const Solution s = method->solve(c.p);
      EXPECT_EQ(s.status, "ok");
      errE.push_back(std::abs(s.extra.at("msa_discrete") - c.E_exact) / c.E_exact);
      errM.push_back(std::abs(msa_of(s) - c.E_exact) / c.E_exact);
      double ex = 0.0;  // value error against the spline on a fine grid
      for (int q = 0; q <= 200; ++q) {
        const double t = N * dt * q / 200.0;
        const Mat v = s.curve->evaluate(t);
        const Eigen::RowVectorXd sv = natural_spline_value(c.name == "R^3" ? Y : A, dt, t);
        const Mat truth = c.name == "R^3" ? Mat(sv.transpose()) : rot2(sv(0));
        ex = std::max(ex, c.p.manifold->distance(v, truth));
      }
      errX.push_back(ex);
      for (double e : interpolation_errors(*s.curve, c.p)) EXPECT_LE(e, 1e-12);
      std::printf("riemannian-cubic %s K=%2d: |E_h-E*|/E* %.3e, |msa-E*|/E* %.3e, max dist to spline %.3e\n",
                  c.name.c_str(), K, errE.back(), errM.back(), ex);
    }
    std::printf("riemannian-cubic %s orders: E_h %.2f, msa %.2f, values %.2f\n", c.name.c_str(),
                std::log2(errE[1] / errE[2]), std::log2(errM[1] / errM[2]), std::log2(errX[1] / errX[2]));
    for (int i = 0; i < 2; ++i) {
      EXPECT_LT(errE[i + 1], errE[i] / 3.0) << c.name;
      EXPECT_LT(errM[i + 1], errM[i] / 3.0) << c.name;
      EXPECT_LT(errX[i + 1], errX[i] / 3.0) << c.name;
    }
    EXPECT_LT(errE[2], 2e-3);
    EXPECT_LT(errM[2], 2e-3);
  }
}

TEST(RiemannianCubic, GeodesicStartSmallNAndSO4) {
  // Two points: the cubic is the geodesic (zero energy); from the geodesic
  // start nothing moves.
  auto M3 = make_special_orthogonal(3);
  auto method = make_riemannian_cubic();
  {
    InterpolationProblem p = make_problem(M3, generate_random_walk(*M3, 1, 1.0, 3).points);
    p.options.set("points_per_segment", "8");
    const Solution s = method->solve(p);
    EXPECT_LT(msa_of(s), 1e-20);
    EXPECT_LT(s.extra.at("msa_discrete"), 1e-20);
  }
  // SO(4), both starts reach the same optimum.
  auto M4 = make_special_orthogonal(4);
  InterpolationProblem p = make_problem(M4, generate_random_walk(*M4, 4, 0.7, 4).points, 2.0, 0.5);
  p.options.set("points_per_segment", "12");
  const Solution a = method->solve(p);
  p.options.set("start", "geodesic");
  const Solution b = method->solve(p);
  EXPECT_EQ(a.extra.at("start_is_sa_c1"), 1.0);
  EXPECT_EQ(b.extra.at("start_is_sa_c1"), 0.0);
  EXPECT_NEAR(a.extra.at("msa_discrete"), b.extra.at("msa_discrete"), 1e-8 * a.extra.at("msa_discrete"));
  for (double e : interpolation_errors(*a.curve, p)) EXPECT_LE(e, 1e-12);
  p.options.set("start", "nonsense");
  EXPECT_THROW(method->solve(p), InputError);
}

TEST(RiemannianCubic, IsBelowMsaCeresWhichIsBelowSaC1) {
  for (const std::string spec : {"SO(3)", "S^2", "SPD(3)", "Gr(4,2)", "H^2"}) {
    SCOPED_TRACE(spec);
    const ManifoldPtr M = make_manifold(spec);
    InterpolationProblem p = make_problem(M, generate_random_walk(*M, 6, spec == "Gr(4,2)" ? 0.4 : 0.7, 61).points);
    const Solution cubic = make_riemannian_cubic()->solve(p);
    const double rc = msa_of(cubic);
    const Solution ms = make_msa_ceres()->solve(p);
    const double mc = msa_of(ms);
    const double c1 = msa_of(MethodRegistry::builtin().get("sa-c1").solve(p));
    std::printf("%s msa: riemannian-cubic %.6g <= msa-ceres %.6g <= sa-c1 %.6g\n", spec.c_str(), rc, mc, c1);
    EXPECT_EQ(cubic.status, "ok");
    EXPECT_EQ(ms.status, "ok");
    EXPECT_LE(rc, mc);
    EXPECT_LE(mc, c1);
    // Not just the fallback guard: the optimised (gauss) curve was returned
    // and is strictly below sa-c1.
    EXPECT_EQ(ms.extra.at("returned_start"), 0.0);
    EXPECT_LT(mc, c1);
    for (double e : interpolation_errors(*cubic.curve, p)) EXPECT_LE(e, 1e-12);
    for (double e : interpolation_errors(*ms.curve, p)) EXPECT_LE(e, 1e-12);
  }
}

TEST(MsaCeres, GaussDiscreteEnergyAtTheStartIsTheMetricsMsa) {
  // The msa-ceres "gauss" energy is the msa integral by Gauss quadrature on
  // the exact covariant acceleration; on curved SO(3) and SO(4), at the
  // sa-c1 start, it must equal the metrics module's msa.
  struct Case {
    ManifoldPtr M;
    double sigma;
  };
  // On the other spaces the residual is the space's own covariant
  // acceleration (Manifold::covariant_acceleration of the de Casteljau jet)
  // and the metrics' msa comes from normal coordinates: two independent
  // paths.
  for (const Case& c : {Case{make_special_orthogonal(3), 0.3}, Case{make_special_orthogonal(3), 1.2},
                        Case{make_special_orthogonal(4), 0.6}, Case{make_manifold("S^2"), 0.8},
                        Case{make_manifold("S^3"), 0.5}, Case{make_manifold("SPD(3)"), 0.6},
                        Case{make_manifold("Gr(4,2)"), 0.4}, Case{make_manifold("H^2"), 0.8}}) {
    InterpolationProblem p = make_problem(c.M, generate_random_walk(*c.M, 6, c.sigma, 21).points, 0.0, 0.7);
    const Solution start = MethodRegistry::builtin().get("sa-c1").solve(p);
    const std::vector<Mat> Z = minus_controls(start);
    const double msa = msa_of(start);
    for (int K : {8, 16}) {
      const double E =
          ceres_detail::composite_discrete_energy(*c.M, p.points, Z, K, p.dt, ceres_detail::MsaDiscretisation::Gauss);
      std::printf("%s sigma %.1f K %d: gauss energy %.12g, metrics msa %.12g, relative difference %.1e\n",
                  c.M->name().c_str(), c.sigma, K, E, msa, std::abs(E - msa) / msa);
      EXPECT_NEAR(E, msa, 1e-8 * msa) << c.M->name() << " sigma " << c.sigma << " K " << K;
    }
    // And the method reports that start energy.
    p.options.set("samples_per_segment", "8");
    const Solution s = make_msa_ceres()->solve(p);
    EXPECT_NEAR(s.extra.at("msa_discrete_start"), msa, 1e-8 * msa) << c.M->name();
    EXPECT_NEAR(s.extra.at("msa_start"), msa, 1e-9 * msa);
  }
}

TEST(RiemannianCubic, YardstickBiasIsBelowOneEMinus4AtThirtyTwoPointsPerSegment) {
  // riemannian-cubic is the energy yardstick: its curve's msa must decrease
  // as the grid refines (K = 32, 64, 128 points per segment, option
  // points_per_segment) and the default K = 32 must already be within 1e-4
  // (relative) of K = 128.
  struct Case {
    ManifoldPtr M;
    double sigma;
  };
  auto method = make_riemannian_cubic();
  for (const Case& c : {Case{make_special_orthogonal(3), 1.2}, Case{make_special_orthogonal(4), 1.2}}) {
    InterpolationProblem p = make_problem(c.M, generate_random_walk(*c.M, 4, c.sigma, 81).points);
    std::vector<double> msa;
    for (int K : {32, 64, 128}) {
      p.options.set("points_per_segment", std::to_string(K));
      const Solution s = method->solve(p);
      EXPECT_EQ(s.status, "ok") << c.M->name() << " K " << K << ": " << s.notes.front();
      msa.push_back(msa_of(s));
      std::printf("riemannian-cubic %s sigma %.1f K %3d: msa %.12g (%.2f s)\n", c.M->name().c_str(), c.sigma, K,
                  msa.back(), s.construct_s);
    }
    EXPECT_LT(msa[1], msa[0]) << c.M->name();
    EXPECT_LT(msa[2], msa[1]) << c.M->name();
    const double bias = (msa[0] - msa[2]) / msa[2];
    std::printf("riemannian-cubic %s: (msa(32) - msa(128)) / msa(128) = %.2e\n", c.M->name().c_str(), bias);
    EXPECT_LT(bias, 1e-4) << c.M->name();
  }
}

TEST(GridHermiteCurve, JetsOfSampledSmoothCurveConverge) {
  // Samples of a known smooth curve R(t) = exp(t A) exp(t^2 B): the quintic
  // Hermite curve's accelerations converge to the truth at O(h^4) (6-point
  // stencils).
  auto M = make_special_orthogonal(3);
  Rng rng(71);
  const Mat I = M->identity();
  const Mat A = M->to_algebra(I, M->random_unit_tangent(I, rng)) * 0.8;
  const Mat B = M->to_algebra(I, M->random_unit_tangent(I, rng)) * 0.3;
  auto truth_t2 = [&](double t) {  // R(t) with exact first and second derivatives
    const Taylor2 s = Taylor2::variable(t);
    return MatT2(so::exp_skew(MatT2(to_taylor2(A) * s)) * so::exp_skew(MatT2(to_taylor2(B) * (s * s))));
  };
  auto truth = [&](double t) {
    const MatT2 R = truth_t2(t);
    Mat v(3, 3);
    for (int i = 0; i < 9; ++i) v(i) = R(i).v;
    return v;
  };
  auto sample = [&](int K) {
    std::vector<Mat> grid;
    const double h = 0.5 / K;
    for (int j = 0; j <= 4 * K; ++j) grid.push_back(truth(h * j));
    return ceres_detail::make_grid_hermite_curve(M, 0.0, h, K, grid);
  };
  auto truth_acc = [&](double t) {
    // Exact (Taylor2): with Omega = R^T R', the covariant acceleration in the
    // normal coordinates at R(t) is Omega' = R^T R'' + R'^T R'.
    const MatT2 R = truth_t2(t);
    Mat v(3, 3), d(3, 3), dd(3, 3);
    for (int i = 0; i < 9; ++i) {
      v(i) = R(i).v;
      d(i) = R(i).d;
      dd(i) = R(i).dd;
    }
    return Mat(v.transpose() * dd + d.transpose() * d);
  };
  // The reference against central differences (their noise is ~1e-8 at step
  // 1e-4; the old reference), as a sanity check of the formula.
  for (double t : {0.3, 1.1}) {
    const double e = 1e-4;
    const Mat c = truth(t);
    const Mat fd = (M->to_algebra(c, M->log(c, truth(t + e))) + M->to_algebra(c, M->log(c, truth(t - e)))) / (e * e);
    EXPECT_MAT_NEAR(truth_acc(t), fd, 1e-6);
  }
  std::vector<double> err;
  for (int K : {8, 16, 32}) {
    auto curve = sample(K);
    double ea = 0.0;
    for (int q = 0; q <= 100; ++q) {  // the max over a dense set: the pointwise error changes sign
      const double t = 0.05 + 1.9 * q / 100.0;
      const CurveJet j = curve->jet(t, Side::Right);
      ea = std::max(ea, (M->to_algebra(j.value, j.acceleration) - truth_acc(t)).norm());
    }
    err.push_back(ea);
  }
  std::printf("grid Hermite curve: acceleration error %.2e %.2e %.2e (order %.2f)\n", err[0], err[1], err[2],
              std::log2(err[1] / err[2]));
  EXPECT_LT(err[2], err[1] / 8.0);
  EXPECT_LT(err[1], err[0] / 8.0);
}

// Found by the stress sweep: an H^2 walk with sigma = 3 (N = 8, seed 2)
// goes so far from the origin that the hyperboloid's double-precision
// geodesics come out NaN, so riemannian-cubic's start grid had NaN points;
// Ceres CHECK-fails on such a parameter block ("PlusJacobian computation
// failed") and aborted the whole sweep. A non-finite start is a typed error.
TEST(RiemannianCubic, NonFiniteStartIsATypedErrorNotAnAbort) {
  const ManifoldPtr M = make_manifold("H^2");
  const GeneratedData data = generate_random_walk(*M, 8, 3.0, 2, true);
  for (const Mat& p : data.points) ASSERT_TRUE(p.allFinite());
  const InterpolationProblem p = make_problem(M, data.points);
  // Both Ceres methods: a result or a typed error, never a Ceres abort.
  for (const char* name : {"riemannian-cubic", "msa-ceres"}) {
    try {
      const Solution s = MethodRegistry::builtin().get(name).solve(p);
      ASSERT_TRUE(s.curve) << name;
    } catch (const Error& e) {
      SUCCEED() << name << ": " << e.what();
    }
  }
  // A non-finite control point never reaches a Problem.
  std::vector<Mat> Z(data.points.size() - 2, data.points[1]);
  Z[1](0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ceres_detail::optimise_composite(*M, data.points, Z, 4, 1.0, ceres_detail::MsaDiscretisation::Gauss,
                                                ceres_detail::SolverSettings{}),
               MethodError);
}

}  // namespace
}  // namespace riembez
