// Tests of the flat (R^m) part of Samir & Adouani, GSI 2019, section 2, and
// of ERRATA.md items 1-7. Each ERRATA item is confirmed INDEPENDENTLY of the
// implementation: coefficients are re-derived here by numerical assembly
// (polarisation of the energy, linear maps probed on unit vectors) and by
// direct evaluation of the Bernstein formulas, never copied from the code.
#include "riembez/methods/flat_paper.hpp"

#include "riembez/core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace rf = riembez::flat;
using riembez::MethodError;
using Eigen::MatrixXd;
using Eigen::RowVectorXd;
using Eigen::VectorXd;

namespace {

// Seeded, platform-independent random numbers: std::mt19937_64 is fully
// specified; the std::*_distribution classes are not, so we map bits ourselves.
class TestRng {
 public:
  explicit TestRng(std::uint64_t seed) : eng_(seed) {}
  double uniform01() { return static_cast<double>(eng_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform01(); }
  MatrixXd matrix(Eigen::Index r, Eigen::Index c, double a = -1.0, double b = 1.0) {
    MatrixXd M(r, c);
    for (Eigen::Index i = 0; i < r; ++i)
      for (Eigen::Index j = 0; j < c; ++j) M(i, j) = uniform(a, b);
    return M;
  }
  // Random-walk data: p_0 = 0, p_k = p_{k-1} + uniform step in [-1,1]^m.
  MatrixXd random_walk(int N, int m) {
    MatrixXd P = MatrixXd::Zero(N + 1, m);
    for (int k = 1; k <= N; ++k)
      for (int c = 0; c < m; ++c) P(k, c) = P(k - 1, c) + uniform(-1.0, 1.0);
    return P;
  }

 private:
  std::mt19937_64 eng_;
};

double max_abs(const MatrixXd& M) { return M.size() ? M.cwiseAbs().maxCoeff() : 0.0; }

// Direct Bernstein evaluation (independent of rf::evaluate): sum_j C(n,j) u^j (1-u)^(n-j) b_j.
RowVectorXd bernstein(const std::vector<RowVectorXd>& b, double u) {
  const int n = static_cast<int>(b.size()) - 1;
  RowVectorXd s = RowVectorXd::Zero(b[0].size());
  double binom = 1.0;
  for (int j = 0; j <= n; ++j) {
    s += binom * std::pow(u, j) * std::pow(1.0 - u, n - j) * b[static_cast<std::size_t>(j)];
    binom = binom * (n - j) / (j + 1);
  }
  return s;
}

// The segment containing t (s = floor, clamped) as a list of control points,
// built from the paper's definition of beta (section 2), not from the library.
std::vector<RowVectorXd> segment_controls(const MatrixXd& P, const MatrixXd& Bm, const MatrixXd& Bp, int s) {
  const int N = static_cast<int>(P.rows()) - 1;
  if (s == 0) return {P.row(0), Bm.row(0), P.row(1)};
  if (s == N - 1) return {P.row(N - 1), Bp.row(N - 2), P.row(N)};
  return {P.row(s), Bp.row(s - 1), Bm.row(s), P.row(s + 1)};
}

// One-sided accelerations at knot k from rf::evaluate (which is itself checked
// against finite differences of the direct Bernstein sum below).
RowVectorXd acc(const MatrixXd& P, const MatrixXd& Bm, const MatrixXd& Bp, int k, bool right) {
  return rf::evaluate(P, Bm, Bp, static_cast<double>(k), right).d2;
}

// Largest relative C2 defect over the given knots, relative to the largest
// one-sided acceleration (so that it measures round-off, whatever the scale).
double c2_defect(const MatrixXd& P, const MatrixXd& Bm, const MatrixXd& Bp, int k_first, int k_last) {
  double jump = 0.0, scale = 0.0;
  for (int k = k_first; k <= k_last; ++k) {
    const RowVectorXd l = acc(P, Bm, Bp, k, false), r = acc(P, Bm, Bp, k, true);
    jump = std::max(jump, (r - l).norm());
    scale = std::max(scale, std::max(l.norm(), r.norm()));
  }
  return jump / std::max(scale, 1e-300);
}

// 5-point Gauss-Legendre on [0,1]: exact for polynomials of degree <= 9, far
// above the degree 2 of |beta''|^2 on a cubic segment.
struct GL5 {
  double x[5], w[5];
  GL5() {
    const double a = std::sqrt(5.0 - 2.0 * std::sqrt(10.0 / 7.0)) / 3.0;
    const double b = std::sqrt(5.0 + 2.0 * std::sqrt(10.0 / 7.0)) / 3.0;
    const double wa = (322.0 + 13.0 * std::sqrt(70.0)) / 900.0;
    const double wb = (322.0 - 13.0 * std::sqrt(70.0)) / 900.0;
    const double xs[5] = {-b, -a, 0.0, a, b}, ws[5] = {wb, wa, 128.0 / 225.0, wa, wb};
    for (int i = 0; i < 5; ++i) {
      x[i] = 0.5 * (xs[i] + 1.0);
      w[i] = 0.5 * ws[i];
    }
  }
};

double quadrature_energy(const MatrixXd& P, const MatrixXd& Bm, const MatrixXd& Bp) {
  const int N = static_cast<int>(P.rows()) - 1;
  const GL5 gl;
  double e = 0.0;
  for (int s = 0; s < N; ++s)
    for (int q = 0; q < 5; ++q) e += gl.w[q] * rf::evaluate(P, Bm, Bp, s + gl.x[q], true).d2.squaredNorm();
  return e;
}

// Numerical assembly of the MSA energy (5) as a quadratic form. With the C1
// ties substituted, E is a HOMOGENEOUS quadratic form in z = (y, p), y = the
// N-1 minus points, p = the N+1 data points (one coordinate, m = 1), because
// every tie and every Bernstein acceleration is linear without constant term.
// Polarisation Q_ab = (E(e_a + e_b) - E(e_a) - E(e_b))/2 recovers it exactly
// (up to rounding) from composite_energy alone.
struct AssembledEnergy {
  MatrixXd Qyy, Qyp;  // E = y^T Qyy y + 2 y^T Qyp p + p^T Qpp p
};

AssembledEnergy assemble_energy(int N) {
  const int ny = N - 1, np = N + 1, n = ny + np;
  auto E = [&](const VectorXd& z) {
    const MatrixXd y = z.head(ny), p = z.tail(np);
    return rf::composite_energy(p, y);
  };
  std::vector<double> diag(static_cast<std::size_t>(n));
  for (int a = 0; a < n; ++a) diag[static_cast<std::size_t>(a)] = E(VectorXd::Unit(n, a));
  MatrixXd Q(n, n);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      if (a == b) {
        Q(a, a) = diag[static_cast<std::size_t>(a)];
      } else {
        Q(a, b) = 0.5 * (E(VectorXd::Unit(n, a) + VectorXd::Unit(n, b)) - diag[static_cast<std::size_t>(a)] -
                         diag[static_cast<std::size_t>(b)]);
      }
    }
  }
  return {Q.topLeftCorner(ny, ny), Q.topRightCorner(ny, np)};
}

// The paper's A as printed in eqs. (7)-(10), for N >= 4 (with N = 3 the
// printed rows (8) and (10) both claim the last row).
MatrixXd paper_printed_A(int N) {
  const int n = N - 1;
  MatrixXd A = MatrixXd::Zero(n, n);
  A(0, 0) = 16;
  A(0, 1) = 6;  // (7)
  A(1, 0) = 6;
  A(1, 1) = 36;
  A(1, 2) = 9;  // (8)
  for (int i = 3; i <= n - 1; ++i) {
    A(i - 1, i - 2) = 9;
    A(i - 1, i - 1) = 36;
    A(i - 1, i) = 9;  // (9)
  }
  A(n - 1, n - 2) = 9;
  A(n - 1, n - 1) = 36;  // (10)
  return A;
}

// C as ERRATA 3 states it (N >= 4; columns p_0..p_N).
MatrixXd errata_stated_C(int N) {
  MatrixXd C = MatrixXd::Zero(N - 1, N + 1);
  C(0, 0) = 4;
  C(0, 1) = 18;
  C(1, 1) = 15;
  C(1, 2) = 36;
  for (int i = 3; i <= N - 2; ++i) {
    C(i - 1, i - 1) = 18;
    C(i - 1, i) = 36;
  }
  C(N - 2, N - 2) = 18;
  C(N - 2, N - 1) = 33;
  C(N - 2, N) = -6;
  return C;
}

// The C2 jump conditions as a linear map, assembled from rf::evaluate on unit
// vectors (m = 1): jump_k(x, p) = beta''(k+) - beta''(k-) = Jx x + Jp p, with
// the plus points from the C1 ties (checked separately in ERRATA 1).
struct JumpMap {
  MatrixXd Jx, Jp;
};

JumpMap assemble_jumps(int N) {
  const int ny = N - 1, np = N + 1;
  auto jumps = [&](const VectorXd& x, const VectorXd& p) {
    const MatrixXd P = p, X = x;
    const MatrixXd Bp = rf::c1_plus_from_minus(P, X);
    VectorXd j(ny);
    for (int k = 1; k <= N - 1; ++k) j(k - 1) = acc(P, X, Bp, k, true)(0) - acc(P, X, Bp, k, false)(0);
    return j;
  };
  JumpMap J{MatrixXd(ny, ny), MatrixXd(ny, np)};
  for (int a = 0; a < ny; ++a) J.Jx.col(a) = jumps(VectorXd::Unit(ny, a), VectorXd::Zero(np));
  for (int a = 0; a < np; ++a) J.Jp.col(a) = jumps(VectorXd::Zero(ny), VectorXd::Unit(np, a));
  return J;
}

}  // namespace

// ---------------------------------------------------------------------------
// evaluate() itself: the later tests rely on it, so check it against the
// direct Bernstein sum and finite differences of that sum.
// ---------------------------------------------------------------------------
TEST(FlatPaperEvaluate, MatchesBernsteinSumAndFiniteDifferences) {
  TestRng rng(101);
  for (int N : {3, 4, 7}) {
    const MatrixXd P = rng.matrix(N + 1, 3), Bm = rng.matrix(N - 1, 3), Bp = rng.matrix(N - 1, 3);
    for (int s = 0; s < N; ++s) {
      const auto ctrl = segment_controls(P, Bm, Bp, s);
      for (double u : {0.13, 0.5, 0.77}) {
        const double t = s + u, h = 1e-3;
        const rf::FlatJet j = rf::evaluate(P, Bm, Bp, t, true);
        const RowVectorXd f0 = bernstein(ctrl, u), fp = bernstein(ctrl, u + h), fm = bernstein(ctrl, u - h);
        EXPECT_LT((j.value - f0).norm(), 1e-13);
        // Central differences: O(h^2 f''') for d1; exact for d2 on a cubic up to rounding eps/h^2.
        EXPECT_LT((j.d1 - (fp - fm) / (2 * h)).norm(), 1e-5);
        EXPECT_LT((j.d2 - (fp - 2 * f0 + fm) / (h * h)).norm(), 1e-6);
      }
    }
    // One-sided limits at a knot: `right` must pick the segment to the right.
    for (int k = 1; k <= N - 1; ++k) {
      const rf::FlatJet r = rf::evaluate(P, Bm, Bp, k, true), l = rf::evaluate(P, Bm, Bp, k, false);
      EXPECT_LT((r.d2 - rf::evaluate(P, Bm, Bp, k + 1e-9, true).d2).norm(), 1e-6);
      EXPECT_LT((l.d2 - rf::evaluate(P, Bm, Bp, k - 1e-9, true).d2).norm(), 1e-6);
      EXPECT_LT((r.value - P.row(k)).norm(), 1e-15);
      EXPECT_LT((l.value - P.row(k)).norm(), 1e-15);
    }
    EXPECT_LT((rf::evaluate(P, Bm, Bp, 0.0, false).value - P.row(0)).norm(), 1e-15);
    EXPECT_LT((rf::evaluate(P, Bm, Bp, N, true).value - P.row(N)).norm(), 1e-15);
    // knot_accelerations is the closed form of the same one-sided limits.
    const rf::KnotAccelerations ka = rf::knot_accelerations(P, Bm, Bp);
    for (int k = 1; k <= N - 1; ++k) {
      EXPECT_LT((ka.left.row(k - 1) - acc(P, Bm, Bp, k, false)).norm(), 1e-13);
      EXPECT_LT((ka.right.row(k - 1) - acc(P, Bm, Bp, k, true)).norm(), 1e-13);
    }
  }
}

// ---------------------------------------------------------------------------
// 1. ERRATA 1: the C1 ties (2)-(4) give equal one-sided velocities.
// ---------------------------------------------------------------------------
TEST(FlatPaperErrata1, C1TiesGiveEqualVelocitiesAtEveryInteriorKnot) {
  TestRng rng(1);
  for (int N = 3; N <= 9; ++N) {
    const MatrixXd P = rng.matrix(N + 1, 3), Bm = rng.matrix(N - 1, 3);
    const MatrixXd Bp = rf::c1_plus_from_minus(P, Bm);
    for (int k = 1; k <= N - 1; ++k) {
      const RowVectorXd vl = rf::evaluate(P, Bm, Bp, k, false).d1, vr = rf::evaluate(P, Bm, Bp, k, true).d1;
      EXPECT_LT((vl - vr).norm(), 1e-12 * std::max(1.0, vl.norm())) << "N=" << N << " knot " << k;
    }
    // Negative control: the test can fail. Swapping tie (2) for the naive
    // point reflection 2p_1 - b_1^- breaks C1 at knot 1.
    MatrixXd Bbad = Bp;
    Bbad.row(0) = 2.0 * P.row(1) - Bm.row(0);
    EXPECT_GT((rf::evaluate(P, Bm, Bbad, 1, false).d1 - rf::evaluate(P, Bm, Bbad, 1, true).d1).norm(), 1e-3);
  }
}

// ---------------------------------------------------------------------------
// 2. ERRATA 2: the per-segment closed forms of the MSA energy.
// ---------------------------------------------------------------------------
TEST(FlatPaperErrata2, CompositeEnergyEqualsQuadratureOfAcceleration) {
  TestRng rng(2);
  for (int N : {3, 4, 5, 12}) {
    const MatrixXd P = rng.matrix(N + 1, 3), Bm = rng.matrix(N - 1, 3);
    const MatrixXd Bp = rf::c1_plus_from_minus(P, Bm);
    const double q = quadrature_energy(P, Bm, Bp);
    EXPECT_NEAR(rf::composite_energy(P, Bm), q, 1e-12 * q) << "N=" << N;
    // General overload with arbitrary (untied) plus points.
    const MatrixXd Bfree = rng.matrix(N - 1, 3);
    const double qf = quadrature_energy(P, Bm, Bfree);
    EXPECT_NEAR(rf::composite_energy(P, Bm, Bfree), qf, 1e-12 * qf);
    // Eq. (5) as printed (cubics with b_i^- instead of b_i^+, last term the
    // undotted |beta_2|^2 with b_{N-1}^-) is not the curve's MSA.
    const GL5 gl;
    double printed = 4.0 * (P.row(0) - 2.0 * Bm.row(0) + P.row(1)).squaredNorm();
    for (int i = 1; i <= N - 2; ++i) {
      const RowVectorXd a = P.row(i) - 2.0 * Bm.row(i - 1) + Bm.row(i);
      const RowVectorXd b = Bm.row(i - 1) - 2.0 * Bm.row(i) + P.row(i + 1);
      printed += 12.0 * (a.squaredNorm() + a.dot(b) + b.squaredNorm());
    }
    for (int g = 0; g < 5; ++g)
      printed += gl.w[g] * bernstein({P.row(N - 1), Bm.row(N - 2), P.row(N)}, gl.x[g]).squaredNorm();
    EXPECT_GT(std::abs(printed - q), 1e-3 * q);
  }
}

// ---------------------------------------------------------------------------
// 3. ERRATA 3: the normal equations A Y = C P.
// ---------------------------------------------------------------------------
TEST(FlatPaperErrata3, MatricesAandCFromNumericalAssembly) {
  for (int N : {3, 4, 5, 6, 9}) {
    const AssembledEnergy ae = assemble_energy(N);
    // grad_y E = 2 Qyy y + 2 Qyp p = 0; with the paper's scaling (Hessian 4A):
    const MatrixXd A_num = ae.Qyy / 2.0, C_num = -ae.Qyp / 2.0;
    EXPECT_LT(max_abs(A_num - rf::msa_matrix_A(N)), 1e-9) << "N=" << N << "\n" << A_num;
    EXPECT_LT(max_abs(C_num - rf::msa_matrix_C(N)), 1e-9) << "N=" << N << "\n" << C_num;
    if (N >= 4) {
      // The paper's printed A (7)-(10) is right, including the scale: the
      // SAME factor 4 relates every entry to the Hessian.
      EXPECT_LT(max_abs(A_num - paper_printed_A(N)), 1e-9) << "N=" << N;
      EXPECT_LT(max_abs(C_num - errata_stated_C(N)), 1e-9) << "N=" << N << "\n" << C_num;
    } else {
      // N = 3: the last row is both "row 2" and "row N-1" of ERRATA 3.
      MatrixXd A3(2, 2), C3(2, 4);
      A3 << 16, 6, 6, 36;
      C3 << 4, 18, 0, 0, 0, 15, 33, -6;
      EXPECT_LT(max_abs(A_num - A3), 1e-9) << A_num;
      EXPECT_LT(max_abs(C_num - C3), 1e-9) << C_num;
    }
    // The printed C row (11) = [16 6] on p_0, p_1 is not the real one.
    EXPECT_GT(std::abs(C_num(0, 0) - 16.0) + std::abs(C_num(0, 1) - 6.0), 1.0);
  }
}

TEST(FlatPaperErrata3, MinimiserEqualsDenseNormalEquations) {
  TestRng rng(3);
  for (int N : {3, 4, 5, 6, 9}) {
    const AssembledEnergy ae = assemble_energy(N);
    const MatrixXd P = rng.matrix(N + 1, 3);
    // Dense, independent: minimise y^T Qyy y + 2 y^T Qyp p per coordinate.
    const MatrixXd Y_dense = ae.Qyy.ldlt().solve(-ae.Qyp * P);
    const MatrixXd Y = rf::c1_msa_controls(P);
    EXPECT_LT(max_abs(Y - Y_dense), 1e-10 * std::max(1.0, max_abs(Y_dense))) << "N=" << N;
    // It is a strict minimum of composite_energy.
    const double e0 = rf::composite_energy(P, Y);
    for (int trial = 0; trial < 5; ++trial)
      EXPECT_GT(rf::composite_energy(P, Y + 1e-3 * rng.matrix(N - 1, 3)), e0);
  }
}

TEST(FlatPaperErrata3, RowsOfDSumToOneAndWeightsRowMatchesDenseD) {
  TestRng rng(33);
  for (int N : {3, 4, 5, 10, 50}) {
    const MatrixXd D = rf::msa_matrix_A(N).partialPivLu().solve(rf::msa_matrix_C(N));
    const MatrixXd P = rng.matrix(N + 1, 2);
    const MatrixXd Y = rf::c1_msa_controls(P);
    for (int i = 1; i <= N - 1; ++i) {
      EXPECT_NEAR(D.row(i - 1).sum(), 1.0, 1e-13) << "N=" << N << " row " << i;
      const VectorXd w = rf::msa_weights_row(N, i);
      ASSERT_EQ(w.size(), N + 1);
      EXPECT_LT((w.transpose() - D.row(i - 1)).cwiseAbs().maxCoeff(), 1e-13) << "N=" << N << " row " << i;
      EXPECT_LT((w.transpose() * P - Y.row(i - 1)).norm(), 1e-12);
    }
  }
}

// The windowed weights of sa-c1-local (issue 6): inside the window they are
// the full row's to O(rho^(2h)), rho = 2 - sqrt 3; outside, the full row's
// entries are below O(rho^h); a window wider than the data is exact.
TEST(FlatPaperWindow, WeightsEqualTheFullRowInsideAndDecayOutside) {
  const double rho = 2.0 - std::sqrt(3.0);
  for (int N : {3, 4, 5, 10, 50, 200}) {
    for (int i : {1, 2, N / 2, N - 2, N - 1}) {
      if (i < 1 || i > N - 1) continue;
      const VectorXd full = rf::msa_weights_row(N, i);
      const double top = full.cwiseAbs().maxCoeff();
      for (int h : {2, 4, 8, rf::kMsaWindowHalfWidth}) {
        const rf::WeightWindow w = rf::msa_weights_window(N, i, h);
        ASSERT_GE(w.k_begin, 0);
        ASSERT_LE(w.k_begin + w.weights.size() - 1, N);
        VectorXd embedded = VectorXd::Zero(N + 1);
        embedded.segment(w.k_begin, w.weights.size()) = w.weights;
        const double err = (embedded - full).cwiseAbs().maxCoeff() / top;
        const double bound = 40.0 * std::pow(rho, h + 1) + 1e-15;
        EXPECT_LE(err, bound) << "N=" << N << " i=" << i << " h=" << h;
        if (h >= N) {
          EXPECT_LE(err, 1e-15) << "the window covers the data: exact";
        }
        EXPECT_NEAR(w.weights.sum(), 1.0, 1e-14 + bound) << "constant data are still reproduced";
      }
      const rf::WeightWindow w = rf::msa_weights_window(N, i, rf::kMsaWindowHalfWidth);
      VectorXd embedded = VectorXd::Zero(N + 1);
      embedded.segment(w.k_begin, w.weights.size()) = w.weights;
      EXPECT_LE((embedded - full).cwiseAbs().maxCoeff(), 1e-17 * top) << "N=" << N << " i=" << i;
    }
  }
  EXPECT_THROW((void)rf::msa_weights_window(10, 0, 4), MethodError);
  EXPECT_THROW((void)rf::msa_weights_window(10, 3, 0), MethodError);
}

// WeightWindows reuses one solve for the interior windows: every window,
// interior or near an end, is bit for bit msa_weights_window's.
TEST(FlatPaperWindow, CachedWindowsAreTheSolvedOnesBitForBit) {
  for (int N : {3, 4, 9, 10, 11, 40, 200}) {
    for (int h : {1, 2, 4, rf::kMsaWindowHalfWidth}) {
      rf::WeightWindows windows(N, h);
      for (int i = 1; i <= N - 1; ++i) {
        const rf::WeightWindow want = rf::msa_weights_window(N, i, h);
        const rf::WeightWindow& got = windows(i);
        ASSERT_EQ(got.k_begin, want.k_begin) << "N=" << N << " h=" << h << " i=" << i;
        ASSERT_EQ(got.weights.size(), want.weights.size()) << "N=" << N << " h=" << h << " i=" << i;
        for (Eigen::Index j = 0; j < want.weights.size(); ++j)
          ASSERT_EQ(got.weights(j), want.weights(j)) << "N=" << N << " h=" << h << " i=" << i << " j=" << j;
      }
    }
  }
  rf::WeightWindows bad(10, 4);
  EXPECT_THROW((void)bad(0), MethodError);
  rf::WeightWindows narrow(10, 0);
  EXPECT_THROW((void)narrow(5), MethodError);
}

// ---------------------------------------------------------------------------
// 4. ERRATA 4: the C1 optimum is C2 except at knots 1 and N-1, where
// integration by parts gives beta''(1+) = 2 beta''(1-), beta''(N-1 -) = 2 beta''(N-1 +).
// ---------------------------------------------------------------------------
TEST(FlatPaperErrata4, C1OptimumIsC2InsideAndHasFactorTwoAtTheEnds) {
  TestRng rng(4);
  for (int N : {3, 4, 5, 8, 20}) {
    const MatrixXd P = rng.matrix(N + 1, 3);
    const MatrixXd Bm = rf::c1_msa_controls(P), Bp = rf::c1_plus_from_minus(P, Bm);
    double scale = 0.0;
    for (int k = 1; k <= N - 1; ++k)
      scale = std::max({scale, acc(P, Bm, Bp, k, false).norm(), acc(P, Bm, Bp, k, true).norm()});
    for (int k = 2; k <= N - 2; ++k)
      EXPECT_LT((acc(P, Bm, Bp, k, true) - acc(P, Bm, Bp, k, false)).norm(), 1e-10 * scale) << "N=" << N << " k=" << k;
    const RowVectorXd l1 = acc(P, Bm, Bp, 1, false), r1 = acc(P, Bm, Bp, 1, true);
    const RowVectorXd lN = acc(P, Bm, Bp, N - 1, false), rN = acc(P, Bm, Bp, N - 1, true);
    EXPECT_LT((r1 - 2.0 * l1).norm(), 1e-10 * scale) << "N=" << N;
    EXPECT_LT((lN - 2.0 * rN).norm(), 1e-10 * scale) << "N=" << N;
    // ... so NOT C2 there (the jump equals the one-sided acceleration).
    EXPECT_GT((r1 - l1).norm(), 1e-3 * scale);
    EXPECT_GT((lN - rN).norm(), 1e-3 * scale);
  }
}

// ---------------------------------------------------------------------------
// 5. ERRATA 5: the coefficients of (15a), derived from the C2 condition at
// knot 1 probed through evaluate().
// ---------------------------------------------------------------------------
TEST(FlatPaperErrata5, CorrectedFifteenAMakesKnotOneC2) {
  // Jump at knot 1 as a function of (p_0, b_1^-, p_1, b_2^-) on N = 3, m = 1;
  // it is linear in b_2^- with non-zero slope, so b_2^- = -jump(b2=0)/slope.
  auto jump1 = [](double p0, double b1, double p1, double b2) {
    MatrixXd P(4, 1), Bm(2, 1);
    P << p0, p1, 0.0, 0.0;
    Bm << b1, b2;
    const MatrixXd Bp = rf::c1_plus_from_minus(P, Bm);
    return acc(P, Bm, Bp, 1, true)(0) - acc(P, Bm, Bp, 1, false)(0);
  };
  const double slope = jump1(0, 0, 0, 1) - jump1(0, 0, 0, 0);
  ASSERT_GT(std::abs(slope), 1.0);
  const double c_p0 = -jump1(1, 0, 0, 0) / slope, c_b1 = -jump1(0, 1, 0, 0) / slope,
               c_p1 = -jump1(0, 0, 1, 0) / slope;
  EXPECT_NEAR(c_p0, 1.0 / 3.0, 1e-14);
  EXPECT_NEAR(c_b1, -2.0, 1e-14);  // the paper prints -1/2
  EXPECT_NEAR(c_p1, 8.0 / 3.0, 1e-14);
  EXPECT_NEAR(c_p0 + c_b1 + c_p1, 1.0, 1e-14);
  // The printed weights sum to 5/2: the printed b_2^- is not translation
  // invariant. Shifting every point by 1 (b_1^-, the C1 optimum, shifts by
  // 1 too) shifts it by 5/2, and the corrected one by 1.
  {
    TestRng shift_rng(9);
    const MatrixXd P = shift_rng.matrix(4, 1);
    const MatrixXd Q = (P.array() + 1.0).matrix();
    EXPECT_NEAR(rf::c2_paper(Q, true).Bminus(1, 0) - rf::c2_paper(P, true).Bminus(1, 0), 2.5, 1e-12);
    EXPECT_NEAR(rf::c2_paper(Q).Bminus(1, 0) - rf::c2_paper(P).Bminus(1, 0), 1.0, 1e-12);
  }

  TestRng rng(5);
  for (int N : {3, 4, 6}) {
    const MatrixXd P = rng.matrix(N + 1, 3);
    const rf::PaperC2 ok = rf::c2_paper(P), printed = rf::c2_paper(P, true);
    MatrixXd Pok = P, Ppr = P;
    Pok.row(N) = ok.moved_pN;
    Ppr.row(N) = printed.moved_pN;
    const RowVectorXd jok = acc(Pok, ok.Bminus, ok.Bplus, 1, true) - acc(Pok, ok.Bminus, ok.Bplus, 1, false);
    const RowVectorXd jpr =
        acc(Ppr, printed.Bminus, printed.Bplus, 1, true) - acc(Ppr, printed.Bminus, printed.Bplus, 1, false);
    EXPECT_LT(jok.norm(), 1e-13 * std::max(1.0, max_abs(ok.Bminus)));
    EXPECT_GT(jpr.norm(), 1e-2);
    // Both start from the same b_1^- (the C1 optimum).
    EXPECT_LT((ok.Bminus.row(0) - printed.Bminus.row(0)).norm(), 1e-15);
  }
}

// ---------------------------------------------------------------------------
// 6. ERRATA 6: the paper's C2 construction moves p_N and is unstable.
// ---------------------------------------------------------------------------
TEST(FlatPaperErrata6, PaperC2IsC2InterpolatesAllButLastAndMovesPN) {
  TestRng rng(6);
  for (int N : {3, 4, 5, 8, 16}) {
    const MatrixXd P = rng.random_walk(N, 3);
    const rf::PaperC2 pc = rf::c2_paper(P);
    MatrixXd Pm = P;
    Pm.row(N) = pc.moved_pN;
    const double size = std::max({max_abs(pc.Bminus), max_abs(pc.Bplus), max_abs(Pm)});
    for (int k = 1; k <= N - 1; ++k) {
      const RowVectorXd jump = acc(Pm, pc.Bminus, pc.Bplus, k, true) - acc(Pm, pc.Bminus, pc.Bplus, k, false);
      EXPECT_LT(jump.norm(), 1e-13 * size) << "N=" << N << " k=" << k;
    }
    for (int k = 0; k <= N - 1; ++k) EXPECT_LT((rf::evaluate(Pm, pc.Bminus, pc.Bplus, k, true).value - P.row(k)).norm(), 1e-14 * size);
    EXPECT_LT((rf::evaluate(Pm, pc.Bminus, pc.Bplus, N, true).value - pc.moved_pN).norm(), 1e-14 * size);
    // The plus points are the C1 ties of the minus points (so the curve is C1).
    EXPECT_LT(max_abs(pc.Bplus - rf::c1_plus_from_minus(Pm, pc.Bminus)), 1e-14 * size);
    // b_1^- is that of the C1 optimum.
    EXPECT_LT((pc.Bminus.row(0) - rf::c1_msa_controls(P).row(0)).norm(), 1e-14);
    EXPECT_GT((pc.moved_pN - P.row(N)).norm(), 1e-3) << "N=" << N;
    // ERRATA 6's form of (15b) once b_{i-1}^+ is a (3)-tie: i = 3..N-2.
    for (int i = 3; i <= N - 2; ++i) {
      const RowVectorXd lhs = pc.Bminus.row(i) + 4.0 * pc.Bminus.row(i - 1) + pc.Bminus.row(i - 2);
      EXPECT_LT((lhs - 2.0 * P.row(i - 1) - 4.0 * P.row(i)).norm(), 1e-13 * size);
    }
  }
}

TEST(FlatPaperErrata6, ErrorsGrowByTwoPlusSqrtThreePerKnot) {
  TestRng rng(66);
  const int N = 24;
  const MatrixXd P = rng.random_walk(N, 3);
  const rf::PaperC2 base = rf::c2_paper(P);
  const RowVectorXd delta = 1e-10 * rng.matrix(1, 3).normalized();
  const rf::PaperC2 pert = rf::c2_forward_from(P, base.Bminus.row(0) + delta);
  const MatrixXd dev = pert.Bminus - base.Bminus;  // row j-1: deviation of b_j^-
  const double root = 2.0 + std::sqrt(3.0);
  for (int j = 6; j <= N - 2; ++j) {
    const RowVectorXd dj = dev.row(j - 1), dj1 = dev.row(j);
    EXPECT_NEAR(dj1.norm() / dj.norm(), root, 1e-3) << "knot " << j;
    // The dominant characteristic root of x^2 + 4x + 1 is -(2 + sqrt 3): the sign alternates.
    EXPECT_NEAR(dj1.dot(dj) / dj.squaredNorm(), -root, 1e-3) << "knot " << j;
  }
}

TEST(FlatPaperErrata6, PrintMovedEndPointOnRandomWalks) {
  TestRng rng(606);
  double prev = 0.0;
  for (int N : {4, 8, 16, 32}) {
    const MatrixXd P = rng.random_walk(N, 3);
    const double d = (rf::c2_paper(P).moved_pN - P.row(N)).norm();
    std::cout << "[ERRATA 6] random walk (m=3, steps U[-1,1]) N=" << N << ": |moved_pN - p_N| = " << d << "\n";
    EXPECT_TRUE(std::isfinite(d));
    prev = d;
  }
  EXPECT_GT(prev, 0.0);
  // Far enough along, the recursion overflows: an error, never inf/NaN.
  EXPECT_THROW(rf::c2_paper(rng.random_walk(1000, 2)), MethodError);
}

// ---------------------------------------------------------------------------
// 7. ERRATA 7: the exact C2 interpolant from the square tridiagonal system.
// ---------------------------------------------------------------------------
TEST(FlatPaperErrata7, ExactC2InterpolatesAndIsC2) {
  TestRng rng(7);
  for (int N : {3, 4, 5, 10, 100, 1000}) {
    const MatrixXd P = rng.random_walk(N, 3);
    const MatrixXd Bm = rf::c2_exact_controls(P), Bp = rf::c1_plus_from_minus(P, Bm);
    EXPECT_LT(c2_defect(P, Bm, Bp, 1, N - 1), 1e-11) << "N=" << N;
    for (int k = 0; k <= N; ++k) {
      EXPECT_LT((rf::evaluate(P, Bm, Bp, k, true).value - P.row(k)).norm(), 1e-12 * (1.0 + P.row(k).norm()));
      EXPECT_LT((rf::evaluate(P, Bm, Bp, k, false).value - P.row(k)).norm(), 1e-12 * (1.0 + P.row(k).norm()));
    }
    // Still C1 (the ties are part of the construction).
    for (int k = 1; k <= N - 1; ++k)
      EXPECT_LT((rf::evaluate(P, Bm, Bp, k, true).d1 - rf::evaluate(P, Bm, Bp, k, false).d1).norm(),
                1e-11 * (1.0 + max_abs(Bm)));
  }
}

TEST(FlatPaperErrata7, SystemMatchesAssembledJumpConditions) {
  TestRng rng(77);
  for (int N : {3, 4, 5, 6, 10}) {
    const JumpMap J = assemble_jumps(N);
    const MatrixXd M = rf::c2_exact_matrix(N);
    // Square and nonsingular (independently of the library's claim).
    const Eigen::FullPivLU<MatrixXd> lu(J.Jx);
    EXPECT_EQ(lu.rank(), N - 1) << "N=" << N;
    const MatrixXd P = rng.matrix(N + 1, 2);
    const MatrixXd X_dense = lu.solve(-J.Jp * P);
    EXPECT_LT(max_abs(rf::c2_exact_controls(P) - X_dense), 1e-12 * std::max(1.0, max_abs(X_dense))) << "N=" << N;
    // The documented matrix is the jump map up to one scale per row (the
    // factor 6 or 2 of the accelerations), and the rhs scales the same way.
    const MatrixXd rhs = rf::c2_exact_rhs(P);
    for (int r = 0; r < N - 1; ++r) {
      const double s = J.Jx(r, r) / M(r, r);
      EXPECT_LT((J.Jx.row(r) - s * M.row(r)).cwiseAbs().maxCoeff(), 1e-12) << "N=" << N << " row " << r;
      EXPECT_LT((-J.Jp.row(r) * P - s * rhs.row(r)).cwiseAbs().maxCoeff(), 1e-12) << "N=" << N << " row " << r;
    }
  }
  // Tridiagonal and strictly row diagonally dominant for every N: this is
  // the nonsingularity argument (Levy-Desplanques) and why Thomas is stable.
  for (int N = 3; N <= 12; ++N) {
    const MatrixXd M = rf::c2_exact_matrix(N);
    for (int r = 0; r < N - 1; ++r) {
      double off = 0.0;
      for (int c = 0; c < N - 1; ++c) {
        if (std::abs(r - c) > 1) {
          EXPECT_EQ(M(r, c), 0.0);
        }
        if (c != r) off += std::abs(M(r, c));
      }
      EXPECT_GT(std::abs(M(r, r)), off) << "N=" << N << " row " << r;
    }
  }
}

TEST(FlatPaperErrata7, ShootingFromExactB1ReproducesExactSolution) {
  // The paper's recursion started from the exact b_1^- gives back the exact
  // C2 interpolant and does not move p_N (up to the amplified round-off).
  TestRng rng(777);
  for (int N : {3, 4, 6, 10}) {
    const MatrixXd P = rng.random_walk(N, 2);
    const MatrixXd X = rf::c2_exact_controls(P);
    const rf::PaperC2 f = rf::c2_forward_from(P, X.row(0));
    EXPECT_LT(max_abs(f.Bminus - X), 1e-9) << "N=" << N;
    EXPECT_LT((f.moved_pN - P.row(N)).norm(), 1e-8) << "N=" << N;
  }
}

// ---------------------------------------------------------------------------
// 8. Reproduction of polynomials. Facts found by computation:
//  - linear data: every method reproduces the line (C1 optimum has zero energy).
//  - quadratic data q: q IS representable (each segment is q, degree-elevated
//    on the cubics) and is C2, so the exact C2 interpolant (unique) equals q;
//    the C1 MSA optimum does NOT (at the optimum beta''(1+) = 2 beta''(1-),
//    while q'' is constant), hence neither does the paper's C2 curve, which
//    starts from the C1 b_1^- and moves p_N; started from q's b_1^- the
//    recursion reproduces q.
//  - cubic data: not reproduced (the end segments are quadratics).
// ---------------------------------------------------------------------------
TEST(FlatPaperPolynomials, ReproductionFacts) {
  for (int N : {3, 4, 5, 8, 20}) {
    // q(t) = (1 + 2t + t^2/2, -3 + t - t^2/4), q'(t) = (2 + t, 1 - t/2).
    auto q = [](double t) { return RowVectorXd((Eigen::RowVector2d() << 1 + 2 * t + 0.5 * t * t, -3 + t - 0.25 * t * t).finished()); };
    auto dq = [](double t) { return RowVectorXd((Eigen::RowVector2d() << 2 + t, 1 - 0.5 * t).finished()); };
    MatrixXd P(N + 1, 2), Q(N - 1, 2), L(N + 1, 2);
    for (int k = 0; k <= N; ++k) {
      P.row(k) = q(k);
      L.row(k) << 1.0 + 2.0 * k, 3.0 - k;
    }
    // q's own minus points: quadratic end velocity 2(p_1 - b_1^-), cubic 3(p_j - b_j^-).
    for (int j = 1; j <= N - 1; ++j) Q.row(j - 1) = P.row(j) - dq(j) / (j == 1 ? 2.0 : 3.0);
    const double sc = max_abs(P);

    // Exact C2: reproduces q, at the control points and along the curve.
    const MatrixXd X = rf::c2_exact_controls(P);
    EXPECT_LT(max_abs(X - Q), 1e-13 * sc) << "N=" << N;
    const MatrixXd Xp = rf::c1_plus_from_minus(P, X);
    for (double t : {0.3, 1.5, N - 0.4}) EXPECT_LT((rf::evaluate(P, X, Xp, t, true).value - q(t)).norm(), 1e-12 * sc);

    // C1 MSA: not q.
    const MatrixXd Y = rf::c1_msa_controls(P);
    EXPECT_GT(max_abs(Y - Q), 1e-2) << "N=" << N;
    // Paper's C2: not q, and p_N moves; from q's b_1^- it is q.
    const rf::PaperC2 pc = rf::c2_paper(P);
    EXPECT_GT((pc.moved_pN - P.row(N)).norm(), 1e-2);
    const rf::PaperC2 fq = rf::c2_forward_from(P, Q.row(0));
    const double amp = std::pow(2.0 + std::sqrt(3.0), N);  // round-off amplification (ERRATA 6)
    EXPECT_LT(max_abs(fq.Bminus - Q), 1e-15 * amp * sc + 1e-13);
    EXPECT_LT((fq.moved_pN - P.row(N)).norm(), 1e-15 * amp * sc + 1e-13);

    // Linear data: all methods reproduce the line.
    MatrixXd Lq(N - 1, 2);
    for (int j = 1; j <= N - 1; ++j) Lq.row(j - 1) = L.row(j) - RowVectorXd((Eigen::RowVector2d() << 2.0, -1.0).finished()) / (j == 1 ? 2.0 : 3.0);
    const double scl = max_abs(L);
    EXPECT_LT(max_abs(rf::c1_msa_controls(L) - Lq), 1e-13 * scl);
    EXPECT_LT(max_abs(rf::c2_exact_controls(L) - Lq), 1e-13 * scl);
    const rf::PaperC2 pl = rf::c2_paper(L);
    EXPECT_LT((pl.moved_pN - L.row(N)).norm(), 1e-15 * amp * scl + 1e-13);

    // Cubic data t^3: the exact C2 interpolant is not t^3 between the knots.
    MatrixXd Cu(N + 1, 1);
    for (int k = 0; k <= N; ++k) Cu(k, 0) = std::pow(k, 3);
    const MatrixXd Xc = rf::c2_exact_controls(Cu), Xcp = rf::c1_plus_from_minus(Cu, Xc);
    EXPECT_GT(std::abs(rf::evaluate(Cu, Xc, Xcp, 0.5, true).value(0) - 0.125), 1e-3);
  }
}

// ---------------------------------------------------------------------------
// 9. Bad input.
// ---------------------------------------------------------------------------
TEST(FlatPaperBadInput, Throws) {
  TestRng rng(9);
  const MatrixXd P2 = rng.matrix(3, 2);  // N = 2: too small
  const MatrixXd B1 = rng.matrix(1, 2);
  EXPECT_THROW(rf::c1_plus_from_minus(P2, B1), MethodError);
  EXPECT_THROW(rf::c1_msa_controls(P2), MethodError);
  EXPECT_THROW(rf::composite_energy(P2, B1), MethodError);
  EXPECT_THROW(rf::evaluate(P2, B1, B1, 0.5, true), MethodError);
  EXPECT_THROW(rf::knot_accelerations(P2, B1, B1), MethodError);
  EXPECT_THROW(rf::c2_paper(P2), MethodError);
  EXPECT_THROW(rf::c2_forward_from(P2, B1.row(0)), MethodError);
  EXPECT_THROW(rf::c2_exact_controls(P2), MethodError);
  EXPECT_THROW(rf::c2_exact_rhs(P2), MethodError);
  for (int N : {-1, 0, 1, 2}) {
    EXPECT_THROW(rf::msa_matrix_A(N), MethodError);
    EXPECT_THROW(rf::msa_matrix_C(N), MethodError);
    EXPECT_THROW(rf::c2_exact_matrix(N), MethodError);
    EXPECT_THROW(rf::msa_weights_row(N, 1), MethodError);
  }
  EXPECT_THROW(rf::msa_weights_row(5, 0), MethodError);
  EXPECT_THROW(rf::msa_weights_row(5, 5), MethodError);
  EXPECT_NO_THROW(rf::msa_weights_row(3, 2));
  EXPECT_THROW(rf::c1_msa_controls(MatrixXd(5, 0)), MethodError);

  // The message names the function and the requirement.
  try {
    rf::c1_msa_controls(P2);
    ADD_FAILURE() << "no throw";
  } catch (const MethodError& e) {
    EXPECT_NE(std::string(e.what()).find("c1_msa_controls"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("N >= 3"), std::string::npos) << e.what();
  }

  // Non-finite data, for every entry point taking P.
  const int N = 5;
  const MatrixXd P = rng.matrix(N + 1, 2), Bm = rng.matrix(N - 1, 2), Bp = rng.matrix(N - 1, 2);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    MatrixXd Pb = P;
    Pb(3, 1) = bad;
    EXPECT_THROW(rf::c1_plus_from_minus(Pb, Bm), MethodError);
    EXPECT_THROW(rf::c1_msa_controls(Pb), MethodError);
    EXPECT_THROW(rf::composite_energy(Pb, Bm), MethodError);
    EXPECT_THROW(rf::evaluate(Pb, Bm, Bp, 1.5, true), MethodError);
    EXPECT_THROW(rf::knot_accelerations(Pb, Bm, Bp), MethodError);
    EXPECT_THROW(rf::c2_paper(Pb), MethodError);
    EXPECT_THROW(rf::c2_forward_from(Pb, Bm.row(0)), MethodError);
    EXPECT_THROW(rf::c2_exact_controls(Pb), MethodError);
    MatrixXd Bb = Bm;
    Bb(2, 0) = bad;
    EXPECT_THROW(rf::c1_plus_from_minus(P, Bb), MethodError);
    EXPECT_THROW(rf::composite_energy(P, Bb), MethodError);
    EXPECT_THROW(rf::composite_energy(P, Bm, Bb), MethodError);
    EXPECT_THROW(rf::evaluate(P, Bm, Bb, 1.5, true), MethodError);
    EXPECT_THROW(rf::knot_accelerations(P, Bb, Bp), MethodError);
    EXPECT_THROW(rf::c2_forward_from(P, Bb.row(2)), MethodError);
    EXPECT_THROW(rf::evaluate(P, Bm, Bp, bad, true), MethodError);
  }

  // Mismatched control-point sizes.
  const MatrixXd short_rows = rng.matrix(N - 2, 2), wrong_cols = rng.matrix(N - 1, 3);
  for (const MatrixXd* B : {&short_rows, &wrong_cols}) {
    EXPECT_THROW(rf::c1_plus_from_minus(P, *B), MethodError);
    EXPECT_THROW(rf::composite_energy(P, *B), MethodError);
    EXPECT_THROW(rf::composite_energy(P, Bm, *B), MethodError);
    EXPECT_THROW(rf::evaluate(P, *B, Bp, 1.5, true), MethodError);
    EXPECT_THROW(rf::evaluate(P, Bm, *B, 1.5, true), MethodError);
    EXPECT_THROW(rf::knot_accelerations(P, *B, Bp), MethodError);
    EXPECT_THROW(rf::knot_accelerations(P, Bm, *B), MethodError);
  }
  EXPECT_THROW(rf::c2_forward_from(P, RowVectorXd::Zero(3)), MethodError);
  // t outside [0, N].
  EXPECT_THROW(rf::evaluate(P, Bm, Bp, -1e-9, true), MethodError);
  EXPECT_THROW(rf::evaluate(P, Bm, Bp, N + 1e-9, true), MethodError);
  EXPECT_NO_THROW(rf::evaluate(P, Bm, Bp, N, true));
  EXPECT_NO_THROW(rf::evaluate(P, Bm, Bp, 0.0, false));
}
