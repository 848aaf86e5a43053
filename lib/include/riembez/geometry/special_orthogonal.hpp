#pragma once
// SO(n) with the bi-invariant metric <H1, H2>_R = trace(H1^T H2) of the
// paper's Table 1 (Frobenius; ERRATA item 8). Points are n x n rotation
// matrices; tangent vectors at R are AMBIENT n x n matrices H = R Omega with
// Omega skew (the paper's convention), so Exp_R(H) = R exp(R^T H) and
// Log_R(Q) = R log(R^T Q). Scalar-generic: S = double, Taylor2, ceres::Jet.
#include <string>
#include <vector>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "riembez/core/random.hpp"
#include "riembez/geometry/so_n.hpp"

namespace riembez {

template <typename S>
class SpecialOrthogonal {
 public:
  using Scalar = S;
  using Point = MatX<S>;
  using Tangent = MatX<S>;

  static constexpr const char* kFamily = "SO";
  static constexpr bool kPowerSpec = false;
  static constexpr int kSizeCount = 1;
  static constexpr bool kLieGroup = true;
  static constexpr bool kAmbientMetric = true;  // inner is the Frobenius product
  static std::string size_problem(const std::vector<int>& s) {
    return s[0] >= 2 ? "" : "SO(n) needs n >= 2, got n = " + std::to_string(s[0]);
  }

  explicit SpecialOrthogonal(int n) : n_(n) {}
  explicit SpecialOrthogonal(const std::vector<int>& s) : n_(s[0]) {}
  int n() const { return n_; }
  std::vector<int> sizes() const { return {n_}; }
  int dim() const { return n_ * (n_ - 1) / 2; }
  int rows() const { return n_; }
  int cols() const { return n_; }
  std::string name() const { return "SO(" + std::to_string(n_) + ")"; }

  Point identity() const { return Point::Identity(n_, n_); }

  /// Exp_R(H) = R exp(R^T H); R^T H is skew-symmetrised first (projection).
  Point exp(const Point& R, const Tangent& H) const {
    return matfun::mul(R, so::exp_skew(matfun::mul(R.transpose(), H)));
  }
  /// Log_R(Q) = R log(R^T Q); throws CutLocusError naming R and Q.
  Tangent log(const Point& R, const Point& Q) const {
    try {
      return matfun::mul(R, so::log_rotation(matfun::mul(R.transpose(), Q)));
    } catch (const CutLocusError& e) {
      throw CutLocusError(e.what(), value_of(R), value_of(Q));
    }
  }
  /// Left-trivialised log: log(R^T Q) in so(n).
  MatX<S> log_algebra(const Point& R, const Point& Q) const {
    try {
      return so::log_rotation(matfun::mul(R.transpose(), Q));
    } catch (const CutLocusError& e) {
      throw CutLocusError(e.what(), value_of(R), value_of(Q));
    }
  }
  /// alpha(t, A, B) = A exp(t log(A^T B)), eq. (16).
  Point geodesic(const Point& A, const Point& B, const S& t) const {
    return matfun::mul(A, so::exp_skew(MatX<S>(log_algebra(A, B) * t)));
  }
  S inner(const Point&, const Tangent& U, const Tangent& V) const { return (U.transpose() * V).trace(); }
  S distance(const Point& A, const Point& B) const {
    using std::sqrt;
    return sqrt(log_algebra(A, B).squaredNorm());
  }
  /// Geodesic symmetry phi_P(Q) = P Q^T P (section 3).
  Point symmetry(const Point& P, const Point& Q) const { return matfun::mul(matfun::mul(P, Q.transpose()), P); }
  /// (d phi_P)_Q [H] = P H^T P, a vector at phi_P(Q) (ERRATA 13).
  Tangent dsymmetry(const Point& P, const Point&, const Tangent& H) const { return P * H.transpose() * P; }
  /// Orthogonal projection of an ambient matrix onto T_R: R skew(R^T X).
  Tangent project_tangent(const Point& R, const MatX<S>& X) const {
    return R * so::skew_part(MatX<S>(R.transpose() * X));
  }
  MatX<S> to_algebra(const Point& R, const Tangent& H) const { return R.transpose() * H; }
  Tangent from_algebra(const Point& R, const MatX<S>& Omega) const { return R * Omega; }

  /// Parallel transport along R exp(t Omega), Omega = log(R^T Q): in the
  /// algebra X -> exp(-Omega/2) X exp(Omega/2) (Ad of the half step), i.e.
  /// R X -> R exp(Omega/2) X exp(Omega/2) at Q.
  Tangent transport(const Point& R, const Point& Q, const Tangent& H) const {
    const MatX<S> half = so::exp_skew(MatX<S>(log_algebra(R, Q) * S(0.5)));
    return R * half * (R.transpose() * H) * half;
  }
  /// SO(n) is embedded in R^{n x n} with the induced (Frobenius) metric, so
  /// the Levi-Civita acceleration is the tangential part of gamma''.
  Tangent covariant_acceleration(const Point& R, const Tangent&, const MatX<S>& A) const {
    return project_tangent(R, A);
  }
  /// A rotation by pi in one plane: |Omega|_F = sqrt(2) pi.
  double injectivity_radius() const { return std::sqrt(2.0) * so::kPi; }
  /// The largest rotation angle of Omega = R^T H (n = 2, 3: closed form;
  /// else the largest singular value), over pi.
  double injectivity_fraction(const Mat& R, const Mat& H) const {
    const Mat xi = R.transpose() * H;
    double angle;
    if (n_ == 2) {
      angle = std::abs(xi(1, 0));
    } else if (n_ == 3) {
      angle = std::sqrt(xi(2, 1) * xi(2, 1) + xi(0, 2) * xi(0, 2) + xi(1, 0) * xi(1, 0));
    } else {
      Eigen::SelfAdjointEigenSolver<Mat> es(Mat(xi.transpose() * xi), Eigen::EigenvaluesOnly);
      angle = std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
    }
    return angle / so::kPi;
  }

  /// Coordinates in the orthonormal basis R E_k of T_R, with
  ///     E_k = (e_j e_i^T - e_i e_j^T) / sqrt(2)   (E_k(j, i) = +1/sqrt 2)
  /// for the pairs (i, j), i < j, in lexicographic order ((0,1), (0,2), ...,
  /// (0,n-1), (1,2), ...): the one basis of so(n) in riembez (the Ceres
  /// manifold of SO(n) perturbs along it). Orthonormal for the Frobenius
  /// metric. SO(2): c = sqrt(2) theta, theta the counter-clockwise angle;
  /// SO(3): c = sqrt(2) (w_z, -w_y, w_x) for Omega = hat3(w).
  /// Scalar-generic: the Ceres residuals take coordinates at points that
  /// carry derivatives.
  VecX<S> to_coordinates(const Point& R, const Tangent& H) const { return vee(Point(R.transpose() * H)); }
  Mat from_coordinates(const Mat& R, const Eigen::VectorXd& c) const { return R * SpecialOrthogonal<double>::hat(n_, c); }
  /// c_k = scale <E_k, W>_F = (W(j, i) - W(i, j)) (scale / sqrt 2): the
  /// coordinates of the skew part of any square W (scale folded into the
  /// constant, so that a scaled residual rounds once).
  static VecX<S> vee(const MatX<S>& W, double scale = 1.0) {
    const int n = static_cast<int>(W.rows());
    const double f = scale * kInvSqrt2;
    VecX<S> c(n * (n - 1) / 2);
    int k = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) c(k++) = (W(j, i) - W(i, j)) * f;
    return c;
  }
  /// sum_k c_k E_k.
  static MatX<S> hat(int n, const VecX<S>& c) {
    MatX<S> W = MatX<S>::Zero(n, n);
    int k = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j, ++k) {
        W(j, i) = c(k) * kInvSqrt2;
        W(i, j) = -W(j, i);
      }
    return W;
  }
  static constexpr double kInvSqrt2 = 0.70710678118654752440084436210484903928;

  /// The nearest rotation: the orthogonal polar factor, det fixed to +1.
  Mat project_point(const Mat& x) const {
    Eigen::JacobiSVD<Mat> svd(x, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat U = svd.matrixU();
    const Mat V = svd.matrixV();
    if ((U * V.transpose()).determinant() < 0) U.col(U.cols() - 1) *= -1.0;
    return U * V.transpose();
  }
  std::string check_point(const Mat& p, double tol) const {
    if (p.rows() != n_ || p.cols() != n_)
      return "expected a " + std::to_string(n_) + "x" + std::to_string(n_) + " matrix, got " +
             std::to_string(p.rows()) + "x" + std::to_string(p.cols());
    if (!p.allFinite()) return "not finite (NaN or Inf)";
    double orth, det;
    if (n_ == 3) {  // fixed size: no allocation (every data point is checked)
      const Eigen::Matrix3d R = p;
      orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
      det = R.determinant();
    } else {
      orth = (p.transpose() * p - Mat::Identity(n_, n_)).norm();
      det = p.determinant();
    }
    if (!(orth <= tol)) return "not orthogonal: |R^T R - I|_F = " + std::to_string(orth);
    if (det < 0) return "det = " + std::to_string(det) + " (a reflection, not a rotation)";
    return "";
  }
  /// Haar measure: QR of a Gaussian matrix with the signs of R's diagonal
  /// moved into Q (Mezzadri 2007), then det fixed by flipping one column.
  Mat random_point(Rng& rng) const {
    const Mat G = gaussian_matrix(rng, n_, n_);
    Eigen::HouseholderQR<Mat> qr(G);
    Mat Q = qr.householderQ();
    const Mat R = qr.matrixQR().triangularView<Eigen::Upper>();
    for (int i = 0; i < n_; ++i)
      if (R(i, i) < 0) Q.col(i) *= -1.0;
    if (Q.determinant() < 0) Q.col(0) *= -1.0;
    return Q;
  }
  Mat random_unit_tangent(const Mat& p, Rng& rng) const {
    Mat W = so::skew_part(gaussian_matrix(rng, n_, n_));
    W /= W.norm();
    return p * W;
  }

 private:
  int n_;
};

}  // namespace riembez
