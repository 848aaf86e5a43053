#pragma once
// The Grassmannian Gr(n,k) of k-planes in R^n with the canonical metric. A
// point is an n x k matrix Y with orthonormal columns; any basis Y O
// (O in O(k)) names the same plane. A tangent vector at Y is its horizontal
// lift: an n x k matrix D with Y^T D = 0, and <D1, D2> = tr(D1^T D2). The
// distance is the 2-norm of the principal angles; the cut locus is where a
// principal angle reaches pi/2 (injectivity radius pi/2).
//
// Algorithms and why (Edelman, Arias & Smith 1998; Bendokat, Zimmermann &
// Absil 2020):
//  exp    with M = D^T D, the geodesic is Y(t) = Y cos(t sqrt M) +
//         D sin(t sqrt M)/sqrt M; both factors are read off the first block
//         column of expm([[0, -M], [I, 0]]) (2k x 2k, Pade), which needs no
//         SVD and is smooth in D, so it runs on Taylor2 and Jets. One
//         Newton-Schulz step keeps the columns orthonormal. Doubles with
//         |D|_F > kExpPadeMaxNorm take the SVD form instead (the squarings
//         lose the point there; see the constant).
//  log    double: Procrustes-align X to Y (SVD of X^T Y = Q S R^T,
//         X* = X Q R^T), thin SVD of the horizontal part
//         (I - Y Y^T) X* = U sin(T) V^T, and each angle by
//         atan2(sin, cos) with cos from V^T Y^T X* V, accurate both near 0
//         and near pi/2. Other scalars: T = (I - Y Y^T) X (Y^T X)^-1 =
//         U tan(Theta) V^T, halved m times by T <- T (I + sqrt(I + T^T T))^-1
//         (tan(a/2) = tan a / (1 + sec a)) until |T|_F < 0.2, then
//         Log = 2^m T atan(sqrt G)/sqrt G, G = T^T T, by its series; smooth
//         at X = Y. The tests hold the two to each other.
//  cut    the smallest singular value of Y^T X (the cosine of the largest
//         principal angle) below 1e-10 throws.
//  symmetry  s_Y(X) = (2 Y Y^T - I) X (reflection in the plane Y), the same
//         linear map on tangent vectors.
//  transport  along Y(t) with Log_Y(X) = U Sigma V^T:
//         (-Y V sin(Sigma) U^T + U cos(Sigma) U^T + I - U U^T) D, a lift at
//         the basis Exp_Y(Log_Y X), then re-expressed at X's own basis.
//  acceleration  for any smooth basis curve Y(t) (not necessarily
//         horizontal), D_t gamma' = (I - Y Y^T)(Y'' - 2 Y' Y^T Y').
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "riembez/core/error.hpp"
#include "riembez/core/random.hpp"
#include "riembez/geometry/matrix_functions.hpp"
#include "riembez/geometry/so_n.hpp"

namespace riembez {

template <typename S>
class Grassmann {
 public:
  using Scalar = S;
  using Point = MatX<S>;
  using Tangent = MatX<S>;
  static constexpr const char* kFamily = "Gr";
  static constexpr bool kPowerSpec = false;
  static constexpr int kSizeCount = 2;
  static constexpr bool kLieGroup = false;
  static constexpr bool kAmbientMetric = true;  // inner is the Frobenius product
  /// cos(largest principal angle) below this: on the cut locus.
  static constexpr double kCutCosTol = 1e-10;
  /// |D|_F above this: exp of doubles by the SVD of D instead of the Pade
  /// expm of [[0, -M], [I, 0]], M = D^T D. |K|_1 grows like |D|^2, and each
  /// of the ~2 log2 |D| squarings of that non-normal K doubles its rounding.
  /// Measured against the SVD form on Gr(3,1) to Gr(6,3) (100 random
  /// directions each): the planes differ by at most 5e-15 at |D| = 1, 3e-10
  /// at 1e4 and 2e-7 at 1e6; the Pade result is no point at all from about
  /// 1e9 and NaN from about 1e12, which project_point turned into a finite
  /// non-point (the moved end point of sa-c2-printed on Gr(4,2) at N = 32,
  /// where (2 + sqrt 3)^N has grown past 1e18). Below the threshold nothing
  /// changes, so curves near the data keep their exact digits.
  static constexpr double kExpPadeMaxNorm = 1e4;
  static std::string size_problem(const std::vector<int>& s) {
    if (s[1] < 1 || s[0] <= s[1])
      return "Gr(n,k) needs 1 <= k < n, got n = " + std::to_string(s[0]) + ", k = " + std::to_string(s[1]);
    return "";
  }

  explicit Grassmann(const std::vector<int>& s) : n_(s[0]), k_(s[1]) {}
  std::vector<int> sizes() const { return {n_, k_}; }
  int dim() const { return k_ * (n_ - k_); }
  int rows() const { return n_; }
  int cols() const { return k_; }
  std::string name() const { return "Gr(" + std::to_string(n_) + "," + std::to_string(k_) + ")"; }

  Point identity() const { return Point::Identity(n_, k_); }

  Point exp(const Point& Y, const Tangent& Din) const {
    const Tangent D = project_tangent(Y, Din);
    if constexpr (std::is_same_v<S, double>) {
      if (D.norm() > kExpPadeMaxNorm) return exp_svd(Y, D);
    }
    const MatX<S> M = D.transpose() * D;
    MatX<S> K = MatX<S>::Zero(2 * k_, 2 * k_);
    K.block(0, k_, k_, k_) = -M;
    K.block(k_, 0, k_, k_) = MatX<S>::Identity(k_, k_);
    const MatX<S> E = matfun::expm_pade(K);
    const MatX<S> X = Y * E.block(0, 0, k_, k_) + D * E.block(k_, 0, k_, k_);
    // One Newton-Schulz step X (3I - X^T X)/2 towards orthonormal columns.
    return X * (MatX<S>::Identity(k_, k_) * S(3.0) - X.transpose() * X) * S(0.5);
  }
  Tangent log(const Point& Y, const Point& X) const {
    check_not_cut(Y, X);
    if constexpr (std::is_same_v<S, double>) {
      return log_svd(Y, X);
    } else {
      return log_halving(Y, X);
    }
  }
  Point geodesic(const Point& A, const Point& B, const S& t) const { return exp(A, log(A, B) * t); }
  S inner(const Point&, const Tangent& U, const Tangent& V) const { return (U.array() * V.array()).sum(); }
  S distance(const Point& Y, const Point& X) const {
    using std::sqrt;
    return sqrt(log(Y, X).squaredNorm());
  }
  Point symmetry(const Point& Y, const Point& X) const { return Y * (Y.transpose() * X) * S(2.0) - X; }
  Tangent dsymmetry(const Point& Y, const Point&, const Tangent& D) const {
    return Y * (Y.transpose() * D) * S(2.0) - D;
  }
  Tangent project_tangent(const Point& Y, const MatX<S>& Z) const { return Z - Y * (Y.transpose() * Z); }
  Tangent covariant_acceleration(const Point& Y, const Tangent& V, const MatX<S>& A) const {
    return project_tangent(Y, MatX<S>(A - V * (Y.transpose() * V) * S(2.0)));
  }
  double injectivity_radius() const { return 0.5 * so::kPi; }
  double injectivity_fraction(const Mat&, const Mat& D) const {
    return Eigen::JacobiSVD<Mat>(D).singularValues()(0) / (0.5 * so::kPi);
  }

  Mat transport(const Mat& Y, const Mat& X, const Mat& D) const {
    const Mat H = log(Y, X);
    Eigen::JacobiSVD<Mat> svd(H, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Mat& U = svd.matrixU();
    const Mat& V = svd.matrixV();
    const Eigen::ArrayXd sig = svd.singularValues().array();
    const Mat sinS = sig.sin().matrix().asDiagonal(), cosS = sig.cos().matrix().asDiagonal();
    const Mat moved = (-Y * V * sinS * U.transpose() + U * cosS * U.transpose() + Mat::Identity(n_, n_) -
                       U * U.transpose()) *
                      D;
    // The lift above is at the basis Y' = Y V cos(Sigma) V^T + U sin(Sigma) V^T
    // of X's plane; at X = Y' O, O = Y'^T X, the same vector is moved O.
    const Mat Yp = Y * V * cosS * V.transpose() + U * sinS * V.transpose();
    return moved * (Yp.transpose() * X);
  }

  /// Coordinates (column-major) of B = Yperp^T D, where [Y Yperp] is the
  /// full Householder QR factor of Y with its first k columns' signs matched
  /// to Y (so the basis depends on Y only).
  VecX<S> to_coordinates(const Point& Y, const Tangent& D) const {
    const MatX<S> B = complement(Y).transpose() * D;
    return Eigen::Map<const VecX<S>>(B.data(), B.size());
  }
  Mat from_coordinates(const Mat& Y, const Eigen::VectorXd& c) const {
    return complement(Y) * Eigen::Map<const Mat>(c.data(), n_ - k_, k_);
  }

  /// The orthonormal polar factor (nearest matrix with orthonormal columns).
  Mat project_point(const Mat& x) const {
    Eigen::JacobiSVD<Mat> svd(x, Eigen::ComputeThinU | Eigen::ComputeThinV);
    return svd.matrixU() * svd.matrixV().transpose();
  }
  std::string check_point(const Mat& p, double tol) const {
    if (p.rows() != n_ || p.cols() != k_)
      return "expected a " + std::to_string(n_) + "x" + std::to_string(k_) + " matrix, got " +
             std::to_string(p.rows()) + "x" + std::to_string(p.cols());
    if (!p.allFinite()) return "not finite (NaN or Inf)";
    const double e = (p.transpose() * p - Mat::Identity(k_, k_)).norm();
    if (!(e <= tol)) return "columns not orthonormal: |Y^T Y - I|_F = " + std::to_string(e);
    return "";
  }
  /// Uniform on Gr(n,k): the orthonormal polar factor of a Gaussian n x k
  /// matrix spans a uniformly distributed plane.
  Mat random_point(Rng& rng) const { return project_point(gaussian_matrix(rng, n_, k_)); }
  Mat random_unit_tangent(const Mat& Y, Rng& rng) const {
    const Mat D = project_tangent(Y, gaussian_matrix(rng, n_, k_));
    return D / D.norm();
  }

 private:
  void check_not_cut(const Point& Y, const Point& X) const {
    const Mat A = value_of(Y).transpose() * value_of(X);
    const double smin = Eigen::JacobiSVD<Mat>(A).singularValues().minCoeff();
    if (smin < kCutCosTol)
      throw CutLocusError("log is not unique: the planes of " + name() + " have a principal angle within " +
                              std::to_string(kCutCosTol) + " of pi/2 (cos = " + std::to_string(smin) + ")",
                          value_of(Y), value_of(X));
  }

  /// Edelman, Arias & Smith (1998), Thm 2.3: with the thin SVD
  /// D = U Sigma V^T, Exp_Y(D) = Y V cos(Sigma) V^T + U sin(Sigma) V^T.
  /// Orthonormal columns for any finite D (cos^2 + sin^2 = 1 per angle),
  /// up to the rounding of D's horizontal projection: its residue along Y,
  /// about eps |D|, becomes singular directions of that size whose U columns
  /// may point along Y, hence the same Newton-Schulz step as the Pade path.
  /// The angles are known only to about eps |D|, as on every compact space.
  Mat exp_svd(const Mat& Y, const Mat& D) const {
    Eigen::JacobiSVD<Mat> svd(D, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::ArrayXd sig = svd.singularValues().array();
    const Mat& V = svd.matrixV();
    const Mat X = Y * V * sig.cos().matrix().asDiagonal() * V.transpose() +
                  svd.matrixU() * sig.sin().matrix().asDiagonal() * V.transpose();
    return X * (Mat::Identity(k_, k_) * 3.0 - X.transpose() * X) * 0.5;
  }

  Mat log_svd(const Mat& Y, const Mat& X) const {
    Eigen::JacobiSVD<Mat> pro(X.transpose() * Y, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Mat Xs = X * pro.matrixU() * pro.matrixV().transpose();
    const Mat H = Xs - Y * (Y.transpose() * Xs);
    Eigen::JacobiSVD<Mat> svd(H, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Mat& U = svd.matrixU();
    const Mat& V = svd.matrixV();
    const Mat C = V.transpose() * (Y.transpose() * Xs) * V;
    Eigen::VectorXd theta(k_);
    for (int i = 0; i < k_; ++i) theta(i) = std::atan2(svd.singularValues()(i), C(i, i));
    return U * theta.asDiagonal() * V.transpose();
  }

  MatX<S> log_halving(const Point& Y, const Point& X) const {
    const MatX<S> A = Y.transpose() * X;
    MatX<S> T = (X - Y * A) * A.partialPivLu().inverse();
    const MatX<S> I = MatX<S>::Identity(k_, k_);
    int m = 0;
    while (value_of(T).norm() >= 0.2 && m < 60) {
      const MatX<S> root = matfun::sqrt_spd(MatX<S>(I + T.transpose() * T));
      T = T * (I + root).partialPivLu().inverse();
      ++m;
    }
    // atan(sqrt g)/sqrt g = sum_j (-1)^j g^j / (2j + 1); |G| < 0.04, so 14
    // terms leave 0.04^14 / 29 < 1e-21.
    const MatX<S> G = T.transpose() * T;
    constexpr int terms = 14;
    MatX<S> acc = I * S(((terms - 1) % 2 ? -1.0 : 1.0) / (2 * terms - 1));
    for (int j = terms - 2; j >= 0; --j) acc = G * acc + I * S((j % 2 ? -1.0 : 1.0) / (2 * j + 1));
    return T * acc * S(std::ldexp(1.0, m));
  }

  /// An orthonormal basis of the complement of span(Y): the last n - k
  /// columns of the Householder QR's Q, smooth in Y away from the sign
  /// switches of the reflections (the residuals differentiate through it).
  template <typename T>
  MatX<T> complement(const MatX<T>& Y) const {
    Eigen::HouseholderQR<MatX<T>> qr(Y);
    const MatX<T> Q = qr.householderQ();
    return Q.rightCols(n_ - k_);
  }

  int n_, k_;
};

}  // namespace riembez
