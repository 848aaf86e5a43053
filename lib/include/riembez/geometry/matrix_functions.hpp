#pragma once
// Dense matrix types and the matrix functions shared by the geometries,
// scalar-generic (double, Taylor2, ceres::Jet) unless marked double-only.
//
//  expm_pade        exp of any square matrix: scaling and squaring with the
//                   diagonal [8/8] Pade approximant (SO(n) for n >= 4, the
//                   Grassmann exponential, SPD exponentials on Jets/Taylor2)
//  gregory_series   2 atanh(C) = 2 (C + C^3/3 + ...), the log of the matrix
//                   whose Cayley transform is C (SO(n) near I, SPD near I)
//  sqrt_spd         principal square root of an SPD matrix by the
//                   Denman-Beavers iteration (no eigenvectors, so it runs on
//                   Jets and Taylor2)
//  log_spd_iss      log of an SPD matrix by inverse scaling and squaring:
//                   square roots until |S - I|_F < 0.39, then the Gregory
//                   series
//  *_eig            double-only exp/log/power of a symmetric matrix from its
//                   eigendecomposition (accurate to rounding at any
//                   condition number); the generic routines are tested
//                   against them.
#include <cmath>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "riembez/core/random.hpp"
#include "riembez/core/taylor2.hpp"

namespace riembez {

template <typename S>
using MatX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
using Mat = MatX<double>;
template <typename S>
using VecX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
using MatT2 = MatX<Taylor2>;

/// Value part of a matrix of any supported scalar.
template <typename S>
Mat value_of(const MatX<S>& m) {
  if constexpr (std::is_same_v<S, double>) {
    return m;
  } else {
    Mat out(m.rows(), m.cols());
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) out(i, j) = value_of(m(i, j));
    return out;
  }
}

/// A rows x cols matrix of independent standard normals, filled column by
/// column (the order fixes the random stream).
inline Mat gaussian_matrix(Rng& rng, int rows, int cols) {
  Mat m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = rng.normal();
  return m;
}

namespace matfun {

/// The matrix product A B, evaluated. For double, Eigen's own product. For
/// the differentiation scalars (Taylor2, ceres::Jet) always coefficient by
/// coefficient (Eigen's lazy product): Eigen switches n x n products to its
/// blocked GEMM from rows + cols + depth >= 20 (n >= 7), and on these scalars
/// GEMM packs the operands and runs its kernel through the generic
/// multiply-add, about 3x slower per multiply-add than the lazy product it
/// uses itself below that size. Up to n = 8 both sum each entry in the same
/// order (the same doubles); from n = 9 GEMM's blocking reorders (rounding).
template <typename DA, typename DB>
MatX<typename DA::Scalar> mul(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B) {
  using S = typename DA::Scalar;
  if constexpr (std::is_same_v<S, double>) {
    return A * B;
  } else {
    MatX<S> out(A.rows(), B.cols());
    out.noalias() = A.lazyProduct(B);
    return out;
  }
}

template <typename S>
MatX<S> sym(const MatX<S>& X) {
  return (X + X.transpose()) * S(0.5);
}

/// exp(A) by scaling and squaring with the [8/8] Pade approximant.
template <typename S>
MatX<S> expm_pade(const MatX<S>& W) {
  const Eigen::Index n = W.rows();
  // Scale so that |W / 2^s|_1 <= 1; the [8/8] Pade error there is below
  // (8!)^2 / (16! 17!) ~ 2e-19 (Higham, Functions of Matrices, eq. 10.25).
  const double norm1 = value_of(W).cwiseAbs().colwise().sum().maxCoeff();
  int s = 0;
  if (norm1 > 1.0) s = static_cast<int>(std::ceil(std::log2(norm1)));
  const MatX<S> A = W * S(std::ldexp(1.0, -s));
  // c_j = (2m-j)! m! / ((2m)! j! (m-j)!), m = 8.
  static const double c[9] = {1.0,
                              1.0 / 2.0,
                              7.0 / 60.0,
                              1.0 / 60.0,
                              1.0 / 624.0,
                              1.0 / 9360.0,
                              1.0 / 205920.0,
                              1.0 / 7207200.0,
                              1.0 / 518918400.0};
  const MatX<S> I = MatX<S>::Identity(n, n);
  const MatX<S> A2 = mul(A, A), A4 = mul(A2, A2), A6 = mul(A4, A2), A8 = mul(A4, A4);
  const MatX<S> U = mul(A, I * S(c[1]) + A2 * S(c[3]) + A4 * S(c[5]) + A6 * S(c[7]));
  const MatX<S> V = I * S(c[0]) + A2 * S(c[2]) + A4 * S(c[4]) + A6 * S(c[6]) + A8 * S(c[8]);
  MatX<S> E = (V - U).partialPivLu().solve(V + U);
  for (int k = 0; k < s; ++k) E = mul(E, E);
  return E;
}

/// 2 C (I + C^2/3 + C^4/5 + ...), `terms` odd terms: log X for the Cayley
/// transform C = (X - I)(X + I)^{-1}.
template <typename S>
MatX<S> gregory_series(const MatX<S>& C, int terms) {
  const Eigen::Index n = C.rows();
  const MatX<S> I = MatX<S>::Identity(n, n);
  const MatX<S> C2 = mul(C, C);
  MatX<S> acc = I * S(1.0 / (2 * terms - 1));
  for (int k = terms - 2; k >= 0; --k) acc = mul(C2, acc) + I * S(1.0 / (2 * k + 1));
  return mul(C, acc) * S(2.0);
}

/// Principal square root of an SPD matrix: Denman-Beavers,
/// Y <- (Y + Z^{-1})/2, Z <- (Z + Y^{-1})/2 from Y = A, Z = I (Y -> A^{1/2},
/// Z -> A^{-1/2}, quadratically for SPD A), with two extra steps after the
/// value converges so that derivative parts converge too. Symmetrised.
template <typename S>
MatX<S> sqrt_spd(const MatX<S>& A) {
  const Eigen::Index n = A.rows();
  MatX<S> Y = A, Z = MatX<S>::Identity(n, n);
  const double tol = 1e-15 * std::sqrt(static_cast<double>(n)) * (1.0 + value_of(A).norm());
  int extra = 0;
  for (int it = 0; it < 100 && extra < 2; ++it) {
    const MatX<S> Yi = Y.partialPivLu().inverse(), Zi = Z.partialPivLu().inverse();
    const MatX<S> Yn = (Y + Zi) * S(0.5);
    Z = (Z + Yi) * S(0.5);
    const double change = (value_of(Yn) - value_of(Y)).norm();
    Y = Yn;
    if (change < tol) ++extra;
  }
  return sym(Y);
}

/// Below this |S - I|_F the Gregory series is summed directly: eigenvalues
/// in [0.61, 1.39] give |z| = |(l - 1)/(l + 1)| <= 0.243, and with 15 odd
/// terms 0.243^31 / 31 < 1e-20.
inline constexpr double kSpdGregoryDirect = 0.39;
inline constexpr int kSpdGregoryTerms = 15;

/// log of an SPD matrix by inverse scaling and squaring (any scalar type).
template <typename S>
MatX<S> log_spd_iss(const MatX<S>& A) {
  const Eigen::Index n = A.rows();
  const MatX<S> I = MatX<S>::Identity(n, n);
  MatX<S> X = A;
  int k = 0;
  while ((value_of(X) - Mat::Identity(n, n)).norm() >= kSpdGregoryDirect && k < 60) {
    X = sqrt_spd(X);
    ++k;
  }
  const MatX<S> C = sym(MatX<S>((X + I).partialPivLu().solve(X - I)));
  return sym(MatX<S>(gregory_series(C, kSpdGregoryTerms) * S(std::ldexp(1.0, k))));
}

/// f(A) = U f(L) U^T for a symmetric double matrix (f applied to the
/// eigenvalues).
template <typename F>
Mat symmetric_function_eig(const Mat& A, F f) {
  Eigen::SelfAdjointEigenSolver<Mat> es(A);
  const Eigen::VectorXd l = es.eigenvalues().unaryExpr(f);
  const Mat& U = es.eigenvectors();
  return sym(Mat(U * l.asDiagonal() * U.transpose()));
}

inline Mat expm_sym_eig(const Mat& A) {
  return symmetric_function_eig(A, [](double x) { return std::exp(x); });
}
inline Mat logm_spd_eig(const Mat& A) {
  return symmetric_function_eig(A, [](double x) { return std::log(x); });
}

}  // namespace matfun
}  // namespace riembez
