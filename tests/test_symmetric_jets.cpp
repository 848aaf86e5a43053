// matfun::symmetric_function_jets: exp, log and sqrt of symmetric matrices
// over derivative scalars by the Daleckii-Krein sum of divided differences,
// held to known answers at repeated eigenvalues, to the iterative generic
// routines it replaced (Pade squaring, Denman-Beavers, inverse scaling and
// squaring) and to finite differences of the double eigendecomposition.
#include "riembez/geometry/jet_support.hpp"  // first: value_of for Jets

#include <cmath>

#include <gtest/gtest.h>

#include "riembez/geometry/matrix_functions.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

using matfun::SymmetricFunction;
using J = ceres::Jet<double, 2>;
using T2J = Taylor2T<J>;

Mat random_symmetric(Rng& rng, int n, double scale) {
  const Mat G = gaussian_matrix(rng, n, n);
  return (G + G.transpose()) * (0.5 * scale);
}
/// Q diag(l) Q^T for a random orthogonal Q.
Mat with_eigenvalues(Rng& rng, const Eigen::VectorXd& l) {
  const Eigen::HouseholderQR<Mat> qr(gaussian_matrix(rng, static_cast<int>(l.size()), static_cast<int>(l.size())));
  const Mat Q = qr.householderQ();
  return matfun::sym(Mat(Q * l.asDiagonal() * Q.transpose()));
}
Mat eig_path(const Mat& A, SymmetricFunction f) {
  switch (f) {
    case SymmetricFunction::Exp: return matfun::expm_sym_eig(A);
    case SymmetricFunction::Log: return matfun::logm_spd_eig(A);
    default: return matfun::symmetric_function_eig(A, [](double x) { return std::sqrt(x); });
  }
}
/// The iterative routines the jets path replaced, on any scalar.
template <typename S>
MatX<S> iterative_path(const MatX<S>& X, SymmetricFunction f) {
  switch (f) {
    case SymmetricFunction::Exp: return matfun::sym(matfun::expm_pade(X));
    case SymmetricFunction::Log: return matfun::log_spd_iss(X);
    default: return matfun::sqrt_spd(X);
  }
}
/// A + s E + s^2 F / 2 as a Taylor2 matrix at s = 0.
MatT2 curve(const Mat& A, const Mat& E, const Mat& F) {
  MatT2 X(A.rows(), A.cols());
  for (Eigen::Index i = 0; i < A.size(); ++i) X(i) = Taylor2(A(i), E(i), F(i));
  return X;
}
Mat part(const MatT2& X, int k) {
  Mat out(X.rows(), X.cols());
  for (Eigen::Index i = 0; i < X.size(); ++i) out(i) = k == 0 ? X(i).v : k == 1 ? X(i).d : X(i).dd;
  return out;
}
double rel(const Mat& a, const Mat& b) { return (a - b).norm() / std::max(1.0, b.norm()); }

const SymmetricFunction kAll[] = {SymmetricFunction::Exp, SymmetricFunction::Log, SymmetricFunction::Sqrt};

TEST(SymmetricJets, KnownAnswersAtTheIdentityWhereEveryEigenvalueIsRepeated) {
  // At A = I (log, sqrt) or A = 0 (exp) along X(s) = A + s E, E symmetric
  // and not diagonal: log(I + sE) = sE - s^2 E^2/2, sqrt(I + sE) = I + sE/2
  // - s^2 E^2/8, exp(sE) = I + sE + s^2 E^2/2, so the Taylor2 parts are
  // (value, E, -E^2), (I, E/2, -E^2/4) and (I, E, E^2).
  Rng rng(11);
  for (int n : {2, 3, 5}) {
    const Mat I = Mat::Identity(n, n), E = random_symmetric(rng, n, 1.0), E2 = E * E, Z = Mat::Zero(n, n);
    const MatT2 L = matfun::symmetric_function_jets(curve(I, E, Z), SymmetricFunction::Log);
    EXPECT_LT(part(L, 0).norm(), 1e-15);
    EXPECT_LT(rel(part(L, 1), E), 1e-14) << n;
    EXPECT_LT(rel(part(L, 2), -E2), 1e-14) << n;
    const MatT2 R = matfun::symmetric_function_jets(curve(I, E, Z), SymmetricFunction::Sqrt);
    EXPECT_LT(rel(part(R, 0), I), 1e-15);
    EXPECT_LT(rel(part(R, 1), E * 0.5), 1e-14) << n;
    EXPECT_LT(rel(part(R, 2), E2 * -0.25), 1e-14) << n;
    const MatT2 X = matfun::symmetric_function_jets(curve(Z, E, Z), SymmetricFunction::Exp);
    EXPECT_LT(rel(part(X, 0), I), 1e-15);
    EXPECT_LT(rel(part(X, 1), E), 1e-14) << n;
    EXPECT_LT(rel(part(X, 2), E2), 1e-14) << n;
  }
}

TEST(SymmetricJets, ValueIsTheDoubleEigendecompositionPathBitForBit) {
  Rng rng(12);
  for (SymmetricFunction f : kAll) {
    const Mat A = with_eigenvalues(rng, Eigen::Vector3d(0.3, 1.7, 4.0));
    const Mat E = random_symmetric(rng, 3, 1.0), F = random_symmetric(rng, 3, 1.0);
    const MatT2 Y = matfun::symmetric_function_jets(curve(A, E, F), f);
    EXPECT_EQ(part(Y, 0), eig_path(A, f));
  }
}

TEST(SymmetricJets, Taylor2EqualsTheIterativePathsOnModerateMatrices) {
  // Distinct, repeated and nearly repeated eigenvalues, condition up to 1e2,
  // where the iterative paths are accurate to ~1e-14.
  Rng rng(13);
  const Eigen::Vector3d spectra[] = {{0.5, 1.0, 2.0}, {1.0, 1.0, 3.0}, {2.0, 2.0 + 1e-9, 2.5},
                                     {0.1, 0.1, 0.1}, {0.05, 1.0, 5.0}};
  int checked = 0;
  for (SymmetricFunction f : kAll)
    for (const Eigen::Vector3d& l : spectra) {
      const Mat A = with_eigenvalues(rng, l);
      const Mat E = random_symmetric(rng, 3, 0.7), F = random_symmetric(rng, 3, 0.7);
      const MatT2 X = curve(A, E, F);
      const MatT2 a = matfun::symmetric_function_jets(X, f), b = iterative_path(X, f);
      for (int k = 0; k < 3; ++k)
        EXPECT_LT(rel(part(a, k), part(b, k)), 1e-12) << "f " << static_cast<int>(f) << " l " << l.transpose()
                                                      << " part " << k;
      ++checked;
    }
  EXPECT_EQ(checked, 15);
}

TEST(SymmetricJets, Taylor2MatchesFiniteDifferencesOfTheDoublePathAtWideSpreads) {
  // Eigenvalues from 1e-2 to 1e2 (exp's from -8 to 8), a direction E of
  // norm half the smallest eigenvalue (so A + sE stays SPD), against central
  // differences of the double eigendecomposition path along A + sE with
  // steps 1e-3 (first derivative, truncation ~2e-8) and 1e-2 (second: the
  // double eigensolver's rounding, divided by h^2, grows from ~1e-6 there to
  // 2e-4 at h = 1e-3, measured). The reference also limits the spread: the
  // solver gets an eigenvalue l only to eps |A| absolutely, so at 1e-4..1e4
  // its log's rounding alone is 8% of the second difference; the closed
  // forms below cover the extreme spreads.
  Rng rng(14);
  for (SymmetricFunction f : kAll) {
    const Eigen::Vector4d l = f == SymmetricFunction::Exp ? Eigen::Vector4d(-8.0, -1.0, 0.5, 8.0)
                                                           : Eigen::Vector4d(1e-2, 0.1, 3.0, 1e2);
    const Mat A = with_eigenvalues(rng, l);
    const Mat G = random_symmetric(rng, 4, 1.0);
    const double norm = f == SymmetricFunction::Exp ? 0.5 : 0.5 * l.minCoeff();
    const Mat E = G * (norm / G.operatorNorm());
    const MatT2 Y = matfun::symmetric_function_jets(curve(A, E, Mat::Zero(4, 4)), f);
    auto at = [&](double s) { return eig_path(matfun::sym(Mat(A + s * E)), f); };
    const double h1 = 1e-3, h2 = 1e-2;
    const Mat d1 = (at(h1) - at(-h1)) / (2 * h1), d2 = (at(h2) - 2 * at(0.0) + at(-h2)) / (h2 * h2);
    EXPECT_LT((part(Y, 1) - d1).norm() / d1.norm(), 1e-6) << static_cast<int>(f);
    EXPECT_LT((part(Y, 2) - d2).norm() / d2.norm(), 2e-5) << static_cast<int>(f);
  }
}

TEST(SymmetricJets, ExtremeSpreadsGiveTheClosedFormDividedDifferences) {
  // A = diag(a, b), E = e_1 e_2^T + e_2 e_1^T: the first derivative of f(A +
  // sE) is f[a, b] off the diagonal and the second 2 f[a, b, a] at (0, 0),
  // closed forms that hold at any spread (here 1e-8 to 1e8 for log and
  // sqrt, -30 to 30 for exp).
  struct Case {
    SymmetricFunction f;
    double a, b, f1, f2;
  };
  auto f_of = [](SymmetricFunction f, double x) {
    return f == SymmetricFunction::Exp ? std::exp(x) : f == SymmetricFunction::Log ? std::log(x) : std::sqrt(x);
  };
  auto fprime = [](SymmetricFunction f, double x) {
    return f == SymmetricFunction::Exp ? std::exp(x) : f == SymmetricFunction::Log ? 1.0 / x : 0.5 / std::sqrt(x);
  };
  int checked = 0;
  for (SymmetricFunction f : kAll) {
    const double a = f == SymmetricFunction::Exp ? -30.0 : 1e-8, b = f == SymmetricFunction::Exp ? 30.0 : 1e8;
    const double fab = f == SymmetricFunction::Log ? std::log(b / a) / (b - a) : (f_of(f, b) - f_of(f, a)) / (b - a);
    const double faba = (fab - fprime(f, a)) / (b - a);
    Mat A = Mat::Zero(2, 2), E = Mat::Zero(2, 2);
    A(0, 0) = a;
    A(1, 1) = b;
    E(0, 1) = E(1, 0) = 1.0;
    const MatT2 Y = matfun::symmetric_function_jets(curve(A, E, Mat::Zero(2, 2)), f);
    EXPECT_NEAR(Y(0, 1).d, fab, 1e-14 * std::abs(fab)) << static_cast<int>(f);
    EXPECT_NEAR(Y(0, 0).dd, 2.0 * faba, 1e-13 * std::abs(faba)) << static_cast<int>(f);
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

TEST(SymmetricJets, JetsAndTaylor2OverJetsEqualTheIterativePaths) {
  // The first-order (Jet) and third-order (Taylor2 over a Jet: the mixed
  // derivative d^2/ds^2 d/dtheta) parts of the sum against the same
  // arithmetic run through the iterative routines.
  Rng rng(15);
  for (SymmetricFunction f : kAll) {
    const Mat A = with_eigenvalues(rng, Eigen::Vector3d(0.4, 1.0, 1.0 + 1e-7));
    const Mat E = random_symmetric(rng, 3, 0.5), F = random_symmetric(rng, 3, 0.5);
    const Mat G = random_symmetric(rng, 3, 0.5), H = random_symmetric(rng, 3, 0.5);
    MatX<J> XJ(3, 3);
    MatX<T2J> XT(3, 3);
    for (Eigen::Index i = 0; i < 9; ++i) {
      J a(A(i), 0), e(E(i), 0), ff(F(i), 0);
      a.v(1) = G(i);   // a second lane
      e.v(0) = H(i);   // d/dtheta of the s-velocity
      XJ(i) = a;
      XT(i) = T2J(a, e, ff);
    }
    const MatX<J> aj = matfun::symmetric_function_jets(XJ, f), bj = iterative_path(XJ, f);
    const MatX<T2J> at = matfun::symmetric_function_jets(XT, f), bt = iterative_path(XT, f);
    double worst = 0.0, scale = 1.0;
    for (Eigen::Index i = 0; i < 9; ++i) {
      for (int lane = 0; lane < 2; ++lane) {
        worst = std::max(worst, std::abs(aj(i).v(lane) - bj(i).v(lane)));
        for (const auto& [x, y] : {std::pair{at(i).v, bt(i).v}, std::pair{at(i).d, bt(i).d},
                                   std::pair{at(i).dd, bt(i).dd}}) {
          worst = std::max(worst, std::abs(x.v(lane) - y.v(lane)));
          scale = std::max(scale, std::abs(y.v(lane)));
        }
      }
      worst = std::max(worst, std::abs(at(i).dd.a - bt(i).dd.a));
    }
    EXPECT_LT(worst / scale, 1e-11) << static_cast<int>(f);
  }
}

TEST(SymmetricJets, LogAndSqrtOfAnIndefiniteValueAreAnInvalidPoint) {
  MatT2 X = curve(Eigen::Vector3d(1.0, -1.0, 2.0).asDiagonal().toDenseMatrix(), Mat::Zero(3, 3), Mat::Zero(3, 3));
  EXPECT_THROW(matfun::symmetric_function_jets(X, SymmetricFunction::Log), InvalidPointError);
  EXPECT_THROW(matfun::symmetric_function_jets(X, SymmetricFunction::Sqrt), InvalidPointError);
  EXPECT_NO_THROW(matfun::symmetric_function_jets(X, SymmetricFunction::Exp));
}

TEST(SymmetricJets, DividedDifferencesAgreeAcrossTheSeriesAndRecursionBranches) {
  // At the series threshold both forms are valid: the series of the whole
  // set against the recursion over its two subsets.
  using matfun::detail::divided_difference_series;
  using matfun::detail::divided_difference_sorted;
  for (SymmetricFunction f : kAll) {
    const double base = f == SymmetricFunction::Exp ? 0.3 : 2.0;
    const double edge = f == SymmetricFunction::Exp ? 1.0 : 0.1 * base;
    for (int k = 1; k <= 3; ++k) {
      double y[4];
      for (int i = 0; i <= k; ++i) y[i] = base + edge * i / k;
      const double series = divided_difference_series(f, y, 0, k);
      const double recursion =
          (divided_difference_sorted(f, y, 1, k) - divided_difference_sorted(f, y, 0, k - 1)) / (y[k] - y[0]);
      EXPECT_NEAR(series, recursion, 1e-13 * std::pow(10.0, k) * std::abs(series))
          << static_cast<int>(f) << " order " << k;
    }
  }
  // Known values: exp[0, 1] = e - 1, log[1, 2] = log 2, sqrt[1, 4] = 1/3,
  // and coincident points give f^(k)(x)/k!.
  const double y01[2] = {0.0, 1.0}, y12[2] = {1.0, 2.0}, y14[2] = {1.0, 4.0}, y222[3] = {2.0, 2.0, 2.0};
  EXPECT_NEAR(divided_difference_sorted(SymmetricFunction::Exp, y01, 0, 1), std::exp(1.0) - 1.0, 1e-15);
  EXPECT_NEAR(divided_difference_sorted(SymmetricFunction::Log, y12, 0, 1), std::log(2.0), 1e-15);
  EXPECT_NEAR(divided_difference_sorted(SymmetricFunction::Sqrt, y14, 0, 1), 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(divided_difference_sorted(SymmetricFunction::Log, y222, 0, 2), -1.0 / 8.0, 1e-16);
}

}  // namespace
}  // namespace riembez
