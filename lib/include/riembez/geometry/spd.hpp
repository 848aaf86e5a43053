#pragma once
// SPD(n): symmetric positive definite n x n matrices with the
// affine-invariant metric <U, V>_P = tr(P^-1 U P^-1 V); tangent vectors are
// symmetric n x n matrices. Distance |logm(P^-1/2 Q P^-1/2)|_F. A Hadamard
// space: no cut locus, injectivity radius infinite.
//
// Algorithms and why:
//  The metric is invariant under P -> G P G^T, so every operation is done
//  at the identity after the congruence by the Cholesky factor L (P = L L^T),
//  which is cheaper than P^{1/2} and gives the same results:
//  L f(L^-1 X L^-T) L^T = P^{1/2} f(P^-1/2 X P^-1/2) P^{1/2} for the
//  matrix functions f used here (L = P^{1/2} O with O orthogonal).
//  exp    Exp_P(V) = L expm(L^-1 V L^-T) L^T;
//  log    Log_P(Q) = L logm(L^-1 Q L^-T) L^T;
//         both from the eigendecomposition of the symmetric middle matrix
//         (accurate at any condition number). For Taylor2 and Jets from the
//         eigendecomposition of its value and the exact Daleckii-Krein sum
//         of divided differences over the derivative parts
//         (matfun::symmetric_function_jets), which needs no eigenvector
//         derivatives (those do not exist at repeated eigenvalues, the
//         identity!). It replaced [8/8] Pade squaring and inverse scaling and
//         squaring with Denman-Beavers square roots on the derivative
//         scalar, which took seconds on far points (a square root per
//         halving of a large log) and remain in matrix_functions.hpp as the
//         tests' second implementation.
//  symmetry     s_P(Q) = P Q^-1 P, differential V -> -P Q^-1 V Q^-1 P.
//  transport    V -> E V E^T with E = L S^{1/2} L^-1, S = L^-1 Q L^-T
//               (= (Q P^-1)^{1/2}).
//  acceleration D_t gamma' = gamma'' - gamma' gamma^-1 gamma'.
//  coordinates  L E_ij L^T for the Frobenius-orthonormal basis E_ij of
//               symmetric matrices (e_ii; (e_ij + e_ji)/sqrt 2), which is
//               orthonormal in the metric at P.
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "riembez/core/error.hpp"
#include "riembez/core/random.hpp"
#include "riembez/geometry/matrix_functions.hpp"

namespace riembez {

template <typename S>
class SymmetricPositiveDefinite {
 public:
  using Scalar = S;
  using Point = MatX<S>;
  using Tangent = MatX<S>;
  static constexpr const char* kFamily = "SPD";
  static constexpr bool kPowerSpec = false;
  static constexpr int kSizeCount = 1;
  static constexpr bool kLieGroup = false;
  static std::string size_problem(const std::vector<int>& s) {
    return s[0] >= 1 ? "" : "SPD(n) needs n >= 1, got n = " + std::to_string(s[0]);
  }

  explicit SymmetricPositiveDefinite(const std::vector<int>& s) : n_(s[0]) {}
  std::vector<int> sizes() const { return {n_}; }
  int dim() const { return n_ * (n_ + 1) / 2; }
  int rows() const { return n_; }
  int cols() const { return n_; }
  std::string name() const { return "SPD(" + std::to_string(n_) + ")"; }

  Point identity() const { return Point::Identity(n_, n_); }

  Point exp(const Point& P, const Tangent& V) const {
    const MatX<S> L = cholesky(P);
    return congruence(L, expm_sym(whiten(L, matfun::sym(V))));
  }
  Tangent log(const Point& P, const Point& Q) const {
    const MatX<S> L = cholesky(P);
    return congruence(L, logm_spd(whiten(L, Q)));
  }
  Point geodesic(const Point& A, const Point& B, const S& t) const {
    const MatX<S> L = cholesky(A);
    return congruence(L, expm_sym(MatX<S>(logm_spd(whiten(L, B)) * t)));
  }
  S inner(const Point& P, const Tangent& U, const Tangent& V) const {
    const MatX<S> L = cholesky(P);
    return (whiten(L, U).array() * whiten(L, V).array()).sum();
  }
  S distance(const Point& P, const Point& Q) const {
    using std::sqrt;
    if constexpr (std::is_same_v<S, double>) {
      const Eigen::SelfAdjointEigenSolver<Mat> es(whiten(cholesky(P), Q), Eigen::EigenvaluesOnly);
      return std::sqrt(es.eigenvalues().array().log().square().sum());
    } else {
      const MatX<S> W = logm_spd(whiten(cholesky(P), Q));
      return sqrt(W.squaredNorm());
    }
  }
  Point symmetry(const Point& P, const Point& Q) const {
    return matfun::sym(MatX<S>(P * Q.ldlt().solve(P)));
  }
  Tangent dsymmetry(const Point& P, const Point& Q, const Tangent& V) const {
    const auto ldlt = Q.ldlt();
    const MatX<S> X = ldlt.solve(P);  // Q^-1 P
    return matfun::sym(MatX<S>(-(X.transpose() * V * X)));
  }
  Tangent transport(const Point& P, const Point& Q, const Tangent& V) const {
    const MatX<S> L = cholesky(P);
    const MatX<S> root = sqrt_spd(whiten(L, Q));
    // E = L root L^-1, so E V E^T = L root (L^-1 V L^-T) root L^T.
    return congruence(L, MatX<S>(root * whiten(L, V) * root));
  }
  Tangent project_tangent(const Point&, const MatX<S>& X) const { return matfun::sym(X); }
  Tangent covariant_acceleration(const Point& P, const Tangent& V, const MatX<S>& A) const {
    return matfun::sym(MatX<S>(A - V * P.ldlt().solve(V)));
  }
  double injectivity_radius() const { return std::numeric_limits<double>::infinity(); }
  double injectivity_fraction(const Mat&, const Mat&) const { return 0.0; }

  VecX<S> to_coordinates(const Point& P, const Tangent& V) const {
    const MatX<S> W = whiten(cholesky(P), matfun::sym(V));
    VecX<S> c(dim());
    int k = 0;
    for (int i = 0; i < n_; ++i) c(k++) = W(i, i);
    for (int i = 0; i < n_; ++i)
      for (int j = i + 1; j < n_; ++j) c(k++) = W(i, j) * std::sqrt(2.0);
    return c;
  }
  Mat from_coordinates(const Mat& P, const Eigen::VectorXd& c) const {
    Mat W = Mat::Zero(n_, n_);
    int k = 0;
    for (int i = 0; i < n_; ++i) W(i, i) = c(k++);
    for (int i = 0; i < n_; ++i)
      for (int j = i + 1; j < n_; ++j, ++k) W(i, j) = W(j, i) = c(k) / std::sqrt(2.0);
    return congruence(cholesky(P), W);
  }

  /// Symmetrised, eigenvalues raised to at least 1e-300 (the nearest SPD
  /// matrix in the Frobenius norm, up to that floor).
  Mat project_point(const Mat& x) const {
    return matfun::symmetric_function_eig(matfun::sym(x), [](double l) { return std::max(l, 1e-300); });
  }
  std::string check_point(const Mat& p, double tol) const {
    if (p.rows() != n_ || p.cols() != n_)
      return "expected a " + std::to_string(n_) + "x" + std::to_string(n_) + " matrix, got " +
             std::to_string(p.rows()) + "x" + std::to_string(p.cols());
    if (!p.allFinite()) return "not finite (NaN or Inf)";
    const double asym = (p - p.transpose()).norm();
    if (!(asym <= tol * std::max(1.0, p.norm())))
      return "not symmetric: |P - P^T|_F = " + std::to_string(asym);
    const Eigen::SelfAdjointEigenSolver<Mat> es(matfun::sym(p), Eigen::EigenvaluesOnly);
    const double lmin = es.eigenvalues()(0);
    if (!(lmin > 0.0)) return "not positive definite: smallest eigenvalue " + std::to_string(lmin);
    return "";
  }
  /// Exp_I of a Gaussian symmetric matrix (entries of standard deviation 1
  /// in the orthonormal basis).
  Mat random_point(Rng& rng) const {
    return exp(identity(), from_coordinates(identity(), gaussian_matrix(rng, dim(), 1).col(0)));
  }
  Mat random_unit_tangent(const Mat& P, Rng& rng) const {
    const Eigen::VectorXd c = gaussian_matrix(rng, dim(), 1).col(0);
    return from_coordinates(P, c / c.norm());
  }

 private:
  static MatX<S> cholesky(const MatX<S>& P) {
    const Eigen::LLT<MatX<S>> llt(P);
    if (llt.info() != Eigen::Success) throw InvalidPointError("SPD: a matrix is not positive definite");
    return llt.matrixL();
  }
  /// L^-1 X L^-T (symmetric for symmetric X).
  static MatX<S> whiten(const MatX<S>& L, const MatX<S>& X) {
    const MatX<S> Y = L.template triangularView<Eigen::Lower>().solve(X);
    return matfun::sym(MatX<S>(L.template triangularView<Eigen::Lower>().solve(Y.transpose())));
  }
  /// L X L^T.
  static MatX<S> congruence(const MatX<S>& L, const MatX<S>& X) { return matfun::sym(MatX<S>(L * X * L.transpose())); }

  static MatX<S> expm_sym(const MatX<S>& X) {
    if constexpr (std::is_same_v<S, double>) {
      return matfun::expm_sym_eig(X);
    } else {
      return matfun::symmetric_function_jets(X, matfun::SymmetricFunction::Exp);
    }
  }
  static MatX<S> logm_spd(const MatX<S>& X) {
    if constexpr (std::is_same_v<S, double>) {
      const Eigen::SelfAdjointEigenSolver<Mat> es(X);
      if (!(es.eigenvalues()(0) > 0.0)) throw InvalidPointError("SPD: log of a matrix that is not positive definite");
      return matfun::logm_spd_eig(X);
    } else {
      return matfun::symmetric_function_jets(X, matfun::SymmetricFunction::Log);
    }
  }
  static MatX<S> sqrt_spd(const MatX<S>& X) {
    if constexpr (std::is_same_v<S, double>) {
      return matfun::symmetric_function_eig(X, [](double l) { return std::sqrt(l); });
    } else {
      return matfun::symmetric_function_jets(X, matfun::SymmetricFunction::Sqrt);
    }
  }

  int n_;
};

}  // namespace riembez
