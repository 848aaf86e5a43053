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
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "riembez/core/error.hpp"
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


// -------------------------------------- symmetric functions on jets -----
//
// exp, log and sqrt of a symmetric matrix X over a derivative-carrying
// scalar (Taylor2, ceres::Jet, Taylor2 over a Jet) from the
// eigendecomposition of its VALUE, exactly. Write X = A + Delta with A =
// value(X) = Q diag(l) Q^T (double) and Delta the derivative parts (value 0,
// so a product of more than InfinitesimalOrder<S> entries of it vanishes).
// With D = Q^T Delta Q the Daleckii-Krein expansion
//   f(A + Delta) = Q F Q^T,
//   F_ij = sum_m sum_{k_1..k_{m-1}} f[l_i, l_k1, ..., l_j] D_i,k1 ... D_k(m-1),j
// (f[..] the divided differences of the scalar function) is a finite sum:
// m <= InfinitesimalOrder<S>. It needs no eigenvector derivatives, so it
// holds at repeated eigenvalues (the identity) where those do not exist: the
// divided differences there are the derivatives f^(m)(l)/m!. The value part
// is the double eigendecomposition path's own result (the same rounding).
// Cost O(n^(m+1)) after one double eigendecomposition, against the
// iterations of Pade squaring, Denman-Beavers and inverse scaling and
// squaring on the derivative scalar (dozens of products and inverses of
// the scalar type; on far SPD points hundreds).

enum class SymmetricFunction { Exp, Log, Sqrt };

namespace detail {

inline double symmetric_function_value(SymmetricFunction f, double x) {
  switch (f) {
    case SymmetricFunction::Exp: return std::exp(x);
    case SymmetricFunction::Log: return std::log(x);
    default: return std::sqrt(x);
  }
}

/// 1/j for j = 0..31 (entry 0 unused): the coefficient recurrences below
/// multiply by it, since a chain of dependent divisions was most of the
/// time of an SPD jet.
struct InverseIntegers {
  double v[32];
  constexpr InverseIntegers() : v{} {
    for (int j = 1; j < 32; ++j) v[j] = 1.0 / j;
  }
};
inline constexpr InverseIntegers kInverseIntegers{};

/// a[j] = f^(j)(c) / j! for j = 0..count-1 (count <= 32), the Taylor
/// coefficients of f about c, by their recurrences.
inline void symmetric_function_taylor(SymmetricFunction f, double c, int count, double* a) {
  const double* inv_j = kInverseIntegers.v;
  const double inv_c = 1.0 / c;
  switch (f) {
    case SymmetricFunction::Exp:
      a[0] = std::exp(c);
      for (int j = 1; j < count; ++j) a[j] = a[j - 1] * inv_j[j];
      return;
    case SymmetricFunction::Log: {
      a[0] = std::log(c);
      double inv = 1.0;  // c^-j
      for (int j = 1; j < count; ++j) {
        inv *= inv_c;
        a[j] = ((j % 2 == 1) ? inv : -inv) * inv_j[j];
      }
      return;
    }
    default:  // binom(1/2, j) c^(1/2 - j)
      a[0] = std::sqrt(c);
      for (int j = 1; j < count; ++j) a[j] = a[j - 1] * (1.5 - j) * inv_j[j] * inv_c;
      return;
  }
}

/// Whether the points y[lo..hi] (sorted) are close enough for the Taylor
/// series of the divided difference about their midpoint: exp's series
/// converges everywhere and is used for a spread up to 1; log's and sqrt's
/// converge within c of the midpoint c and are used for a spread up to a
/// tenth of the smallest point (every |y - c| <= 0.05 c).
inline bool divided_difference_close(SymmetricFunction f, double lo, double hi) {
  const double spread = hi - lo;
  if (f == SymmetricFunction::Exp) return spread <= 1.0;
  return spread <= 0.1 * lo;
}

/// f[y_lo, ..., y_hi] by its Taylor series about the midpoint c of the
/// points: sum_p a_(k+p) h_p(y - c) (k = hi - lo; h_p the complete
/// homogeneous symmetric polynomials; 18 terms, below 1e-18 relative where
/// divided_difference_close holds).
inline double divided_difference_series(SymmetricFunction f, const double* y, int lo, int hi) {
  constexpr int kTerms = 18;
  const double c = 0.5 * (y[lo] + y[hi]);
  double h[kTerms + 1];  // h_p over the points so far
  const double z0 = y[lo] - c;
  h[0] = 1.0;
  for (int p = 1; p <= kTerms; ++p) h[p] = h[p - 1] * z0;
  for (int i = lo + 1; i <= hi; ++i) {
    const double z = y[i] - c;
    for (int p = 1; p <= kTerms; ++p) h[p] += z * h[p - 1];
  }
  const int k = hi - lo;
  double coef[kTerms + 4];
  symmetric_function_taylor(f, c, k + kTerms + 1, coef);
  double sum = 0.0;
  for (int p = kTerms; p >= 0; --p) sum += coef[k + p] * h[p];
  return sum;
}

/// f[y_lo, ..., y_hi] for sorted points: the series for close points, else
/// the recursion (f[y_lo+1..] - f[..y_hi-1]) / (y_hi - y_lo), whose
/// subtraction loses at most a factor of about 10 at the thresholds above;
/// first differences of far points in closed form.
inline double divided_difference_sorted(SymmetricFunction f, const double* y, int lo, int hi) {
  // hi <= lo rather than ==: the callers pass lo <= hi, and the bound lets
  // GCC see that the recursion below never indexes before lo.
  if (hi <= lo) return symmetric_function_value(f, y[lo]);
  const double a = y[lo], b = y[hi];
  if (divided_difference_close(f, a, b)) return divided_difference_series(f, y, lo, hi);
  if (hi - lo == 1) {
    switch (f) {
      case SymmetricFunction::Exp: return std::exp(a) * std::expm1(b - a) / (b - a);
      case SymmetricFunction::Log: return std::log(b / a) / (b - a);
      default: return 1.0 / (std::sqrt(a) + std::sqrt(b));
    }
  }
  return (divided_difference_sorted(f, y, lo + 1, hi) - divided_difference_sorted(f, y, lo, hi - 1)) / (b - a);
}

/// x c with c a double: the scalar's own scaling (every part times c)
/// rather than a product with the constant lifted to the scalar type.
template <typename S>
S scaled(const S& x, double c) {
  return x * c;
}
inline double scaled(double x, double c) { return x * c; }
template <typename U>
Taylor2T<U> scaled(const Taylor2T<U>& x, double c) {
  return {scaled(x.v, c), scaled(x.d, c), scaled(x.dd, c)};
}

/// A^T X B for double A, B and a scalar-type X.
template <typename S>
MatX<S> congruence_mixed(const Mat& A, const MatX<S>& X, const Mat& B) {
  const Eigen::Index n = X.rows();
  MatX<S> T(A.cols(), X.cols());
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    for (Eigen::Index i = 0; i < A.cols(); ++i) {
      S acc = scaled(X(0, j), A(0, i));
      for (Eigen::Index k = 1; k < n; ++k) acc += scaled(X(k, j), A(k, i));
      T(i, j) = acc;
    }
  MatX<S> out(A.cols(), B.cols());
  for (Eigen::Index j = 0; j < B.cols(); ++j)
    for (Eigen::Index i = 0; i < T.rows(); ++i) {
      S acc = scaled(T(i, 0), B(0, j));
      for (Eigen::Index k = 1; k < T.cols(); ++k) acc += scaled(T(i, k), B(k, j));
      out(i, j) = acc;
    }
  return out;
}

}  // namespace detail

/// f(X) for a symmetric X over a derivative-carrying scalar (see above).
/// Log and Sqrt need a positive definite value (InvalidPointError
/// otherwise, as the double paths).
template <typename S>
MatX<S> symmetric_function_jets(const MatX<S>& X, SymmetricFunction f) {
  constexpr int order = InfinitesimalOrder<S>::value;
  static_assert(order >= 1 && order <= 3, "symmetric_function_jets: a scalar with 1 to 3 infinitesimal factors");
  const int n = static_cast<int>(X.rows());
  const Mat A = sym(value_of(X));
  const Eigen::SelfAdjointEigenSolver<Mat> es(A);
  const Eigen::VectorXd& l = es.eigenvalues();  // ascending
  if (f != SymmetricFunction::Exp && !(l(0) > 0.0))
    throw InvalidPointError("SPD: the log or square root of a matrix that is not positive definite");
  const Mat& Q = es.eigenvectors();
  const Eigen::VectorXd fl = l.unaryExpr([f](double x) { return detail::symmetric_function_value(f, x); });
  const Mat value = sym(Mat(Q * fl.asDiagonal() * Q.transpose()));  // = symmetric_function_eig
  // The divided differences, on index tuples in ascending order (their
  // eigenvalues are then sorted, and f[..] is symmetric in its points).
  auto dd = [&](std::initializer_list<int> idx) {
    double y[4];
    int k = 0;
    for (int i : idx) y[k++] = l(i);
    return detail::divided_difference_sorted(f, y, 0, k - 1);
  };
  std::vector<double> f1(static_cast<std::size_t>(n) * n), f2, f3;
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) f1[i * n + j] = f1[j * n + i] = dd({i, j});
  if constexpr (order >= 2) {
    f2.assign(static_cast<std::size_t>(n) * n * n, 0.0);
    for (int a = 0; a < n; ++a)
      for (int b = a; b < n; ++b)
        for (int c = b; c < n; ++c) f2[(a * n + b) * n + c] = dd({a, b, c});
  }
  if constexpr (order >= 3) {
    f3.assign(static_cast<std::size_t>(n) * n * n * n, 0.0);
    for (int a = 0; a < n; ++a)
      for (int b = a; b < n; ++b)
        for (int c = b; c < n; ++c)
          for (int d = c; d < n; ++d) f3[((a * n + b) * n + c) * n + d] = dd({a, b, c, d});
  }
  auto at2 = [&](int i, int k, int j) {
    int t[3] = {i, k, j};
    std::sort(t, t + 3);
    return f2[(t[0] * n + t[1]) * n + t[2]];
  };
  auto at3 = [&](int i, int k, int m, int j) {
    int t[4] = {i, k, m, j};
    std::sort(t, t + 4);
    return f3[((t[0] * n + t[1]) * n + t[2]) * n + t[3]];
  };
  MatX<S> Delta(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const S x = (X(i, j) + X(j, i)) * S(0.5);
      Delta(i, j) = x - S(value_of(x));
    }
  const MatX<S> D = detail::congruence_mixed(Q, Delta, Q);  // Q^T Delta Q
  MatX<S> F(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      S acc = detail::scaled(D(i, j), f1[i * n + j]);
      if constexpr (order >= 2) {
        for (int k = 0; k < n; ++k) {
          acc += detail::scaled(S(D(i, k) * D(k, j)), at2(i, k, j));
          if constexpr (order >= 3)
            for (int m = 0; m < n; ++m) acc += detail::scaled(S(D(i, k) * D(k, m) * D(m, j)), at3(i, k, m, j));
        }
      }
      F(i, j) = acc;
    }
  const Mat Qt = Q.transpose();
  const MatX<S> dF = detail::congruence_mixed(Qt, F, Qt);  // Q F Q^T
  MatX<S> out(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) out(i, j) = S(value(i, j)) + (dF(i, j) + dF(j, i)) * S(0.5);
  return out;
}
}  // namespace matfun
}  // namespace riembez
