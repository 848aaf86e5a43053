#pragma once
// SO(n) with the bi-invariant metric <H1, H2>_R = trace(H1^T H2) of the
// paper's Table 1 (Frobenius; ERRATA item 8). Points are n x n rotation
// matrices; tangent vectors at R are AMBIENT n x n matrices H = R Omega with
// Omega skew (the paper's convention), so Exp_R(H) = R exp(R^T H) and
// Log_R(Q) = R log(R^T Q). Scalar-generic: S = double, Taylor2, ceres::Jet.
#include <string>

#include "riembez/geometry/so_n.hpp"

namespace riembez {

template <typename S>
class SpecialOrthogonal {
 public:
  using Scalar = S;
  using Point = MatX<S>;
  using Tangent = MatX<S>;

  explicit SpecialOrthogonal(int n) : n_(n) {}
  int n() const { return n_; }
  int dim() const { return n_ * (n_ - 1) / 2; }
  int rows() const { return n_; }
  int cols() const { return n_; }
  std::string name() const { return "SO(" + std::to_string(n_) + ")"; }
  static constexpr bool kFlat = false;

  Point identity() const { return Point::Identity(n_, n_); }

  /// Exp_R(H) = R exp(R^T H); R^T H is skew-symmetrised first (projection).
  Point exp(const Point& R, const Tangent& H) const { return R * so::exp_skew(Point(R.transpose() * H)); }
  /// Log_R(Q) = R log(R^T Q); throws CutLocusError naming R and Q.
  Tangent log(const Point& R, const Point& Q) const {
    try {
      return R * so::log_rotation(Point(R.transpose() * Q));
    } catch (const CutLocusError& e) {
      throw CutLocusError(e.what(), value_of(R), value_of(Q));
    }
  }
  /// Left-trivialised log: log(R^T Q) in so(n).
  MatX<S> log_algebra(const Point& R, const Point& Q) const {
    try {
      return so::log_rotation(Point(R.transpose() * Q));
    } catch (const CutLocusError& e) {
      throw CutLocusError(e.what(), value_of(R), value_of(Q));
    }
  }
  /// alpha(t, A, B) = A exp(t log(A^T B)), eq. (16).
  Point geodesic(const Point& A, const Point& B, const S& t) const {
    return A * so::exp_skew(MatX<S>(log_algebra(A, B) * t));
  }
  S inner(const Point&, const Tangent& U, const Tangent& V) const { return (U.transpose() * V).trace(); }
  S distance(const Point& A, const Point& B) const {
    using std::sqrt;
    return sqrt(log_algebra(A, B).squaredNorm());
  }
  /// Geodesic symmetry phi_P(Q) = P Q^T P (section 3).
  Point symmetry(const Point& P, const Point& Q) const { return P * Q.transpose() * P; }
  /// (d phi_P)_Q [H] = P H^T P, a vector at phi_P(Q) (ERRATA 13).
  Tangent dsymmetry(const Point& P, const Point&, const Tangent& H) const { return P * H.transpose() * P; }
  /// Orthogonal projection of an ambient matrix onto T_R: R skew(R^T X).
  Tangent project_tangent(const Point& R, const MatX<S>& X) const {
    return R * so::skew_part(MatX<S>(R.transpose() * X));
  }
  MatX<S> to_algebra(const Point& R, const Tangent& H) const { return R.transpose() * H; }
  Tangent from_algebra(const Point& R, const MatX<S>& Omega) const { return R * Omega; }

 private:
  int n_;
};

}  // namespace riembez
