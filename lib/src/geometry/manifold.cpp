#include "riembez/geometry/manifold.hpp"

#include <cctype>
#include <cmath>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "riembez/core/error.hpp"
#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/special_orthogonal.hpp"

namespace riembez {
namespace {

bool all_finite(const Mat& m) { return m.allFinite(); }

/// Wraps a scalar-generic geometry class (SpecialOrthogonal, Euclidean) as
/// a runtime Manifold, instantiating it for double and Taylor2.
template <template <typename> class Geo>
class ManifoldModel : public Manifold {
 public:
  explicit ManifoldModel(int size) : g_(size), gt_(size) {}

  std::string name() const override { return g_.name(); }
  int dim() const override { return g_.dim(); }
  int rows() const override { return g_.rows(); }
  int cols() const override { return g_.cols(); }
  bool is_flat() const override { return Geo<double>::kFlat; }
  int size_parameter() const override { return g_.n(); }
  bool is_special_orthogonal() const override { return !Geo<double>::kFlat; }

  Mat identity() const override { return g_.identity(); }
  Mat exp(const Mat& p, const Mat& v) const override { return g_.exp(p, v); }
  Mat log(const Mat& p, const Mat& q) const override { return g_.log(p, q); }
  Mat geodesic(const Mat& p, const Mat& q, double t) const override { return g_.geodesic(p, q, t); }
  double inner(const Mat& p, const Mat& u, const Mat& v) const override { return g_.inner(p, u, v); }
  double distance(const Mat& p, const Mat& q) const override { return g_.distance(p, q); }
  Mat symmetry(const Mat& p, const Mat& q) const override { return g_.symmetry(p, q); }
  Mat dsymmetry(const Mat& p, const Mat& q, const Mat& v) const override { return g_.dsymmetry(p, q, v); }
  Mat project_tangent(const Mat& p, const Mat& x) const override { return g_.project_tangent(p, x); }
  Mat to_algebra(const Mat& p, const Mat& v) const override { return g_.to_algebra(p, v); }
  Mat from_algebra(const Mat& p, const Mat& xi) const override { return g_.from_algebra(p, xi); }

  Mat project_point(const Mat& x) const override;
  std::string check_point(const Mat& p, double tol) const override;
  Mat random_point(Rng& rng) const override;
  Mat random_unit_tangent(const Mat& p, Rng& rng) const override;

  MatT2 exp(const MatT2& p, const MatT2& v) const override { return gt_.exp(p, v); }
  MatT2 log(const MatT2& p, const MatT2& q) const override { return gt_.log(p, q); }
  MatT2 geodesic(const MatT2& p, const MatT2& q, const Taylor2& t) const override {
    return gt_.geodesic(p, q, t);
  }

 private:
  Geo<double> g_;
  Geo<Taylor2> gt_;
};

Mat gaussian_matrix(Rng& rng, int rows, int cols) {
  Mat m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = rng.normal();
  return m;
}

// ---- SO(n) ----
template <>
Mat ManifoldModel<SpecialOrthogonal>::project_point(const Mat& x) const {
  Eigen::JacobiSVD<Mat> svd(x, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat U = svd.matrixU();
  const Mat V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0) U.col(U.cols() - 1) *= -1.0;
  return U * V.transpose();
}
template <>
std::string ManifoldModel<SpecialOrthogonal>::check_point(const Mat& p, double tol) const {
  const int n = g_.n();
  if (p.rows() != n || p.cols() != n)
    return "expected a " + std::to_string(n) + "x" + std::to_string(n) + " matrix, got " +
           std::to_string(p.rows()) + "x" + std::to_string(p.cols());
  if (!all_finite(p)) return "not finite (NaN or Inf)";
  double orth, det;
  if (n == 3) {  // fixed size: no allocation (every data point is checked; issue 6)
    const Eigen::Matrix3d R = p;
    orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
    det = R.determinant();
  } else {
    orth = (p.transpose() * p - Mat::Identity(n, n)).norm();
    det = p.determinant();
  }
  if (!(orth <= tol)) return "not orthogonal: |R^T R - I|_F = " + std::to_string(orth);
  if (det < 0) return "det = " + std::to_string(det) + " (a reflection, not a rotation)";
  return "";
}
template <>
Mat ManifoldModel<SpecialOrthogonal>::random_point(Rng& rng) const {
  // Haar measure: QR of a Gaussian matrix with the signs of R's diagonal
  // moved into Q (Mezzadri 2007), then det fixed by flipping one column.
  const int n = g_.n();
  const Mat G = gaussian_matrix(rng, n, n);
  Eigen::HouseholderQR<Mat> qr(G);
  Mat Q = qr.householderQ();
  const Mat R = qr.matrixQR().triangularView<Eigen::Upper>();
  for (int i = 0; i < n; ++i)
    if (R(i, i) < 0) Q.col(i) *= -1.0;
  if (Q.determinant() < 0) Q.col(0) *= -1.0;
  return Q;
}
template <>
Mat ManifoldModel<SpecialOrthogonal>::random_unit_tangent(const Mat& p, Rng& rng) const {
  const int n = g_.n();
  Mat W = so::skew_part(gaussian_matrix(rng, n, n));
  W /= W.norm();
  return p * W;
}

// ---- R^m ----
template <>
Mat ManifoldModel<Euclidean>::project_point(const Mat& x) const {
  return x;
}
template <>
std::string ManifoldModel<Euclidean>::check_point(const Mat& p, double) const {
  if (p.rows() != g_.n() || p.cols() != 1)
    return "expected a " + std::to_string(g_.n()) + "-vector, got " + std::to_string(p.rows()) + "x" +
           std::to_string(p.cols());
  if (!all_finite(p)) return "not finite (NaN or Inf)";
  return "";
}
template <>
Mat ManifoldModel<Euclidean>::random_point(Rng& rng) const {
  return gaussian_matrix(rng, g_.n(), 1);
}
template <>
Mat ManifoldModel<Euclidean>::random_unit_tangent(const Mat&, Rng& rng) const {
  Mat v = gaussian_matrix(rng, g_.n(), 1);
  return v / v.norm();
}

}  // namespace

ManifoldPtr make_special_orthogonal(int n) {
  if (n < 2) throw InputError("", "SO(n) needs n >= 2, got n = " + std::to_string(n));
  return std::make_shared<ManifoldModel<SpecialOrthogonal>>(n);
}

ManifoldPtr make_euclidean(int m) {
  if (m < 1) throw InputError("", "R^m needs m >= 1, got m = " + std::to_string(m));
  return std::make_shared<ManifoldModel<Euclidean>>(m);
}

ManifoldPtr make_manifold(const std::string& spec) {
  std::string s;
  for (char c : spec)
    if (!std::isspace(static_cast<unsigned char>(c)) && c != '(' && c != ')' && c != '^') s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  auto parse_int = [&](const std::string& digits) -> int {
    if (digits.empty() || digits.size() > 4) throw InputError("", "cannot read the size in manifold name '" + spec + "'");
    for (char c : digits)
      if (!std::isdigit(static_cast<unsigned char>(c)))
        throw InputError("", "cannot read the size in manifold name '" + spec + "'");
    return std::stoi(digits);
  };
  if (s.rfind("so", 0) == 0) return make_special_orthogonal(parse_int(s.substr(2)));
  if (s.rfind("r", 0) == 0) return make_euclidean(parse_int(s.substr(1)));
  throw InputError("", "unknown manifold '" + spec + "' (expected SO(n) or R^m)");
}

}  // namespace riembez
