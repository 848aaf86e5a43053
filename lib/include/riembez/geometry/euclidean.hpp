#pragma once
// Euclidean R^m, the flat check: points and tangent vectors are m x 1
// matrices, Exp_p(v) = p + v, Log_p(q) = q - p, the geodesic symmetry is
// s_p(q) = 2p - q with differential -id. Every method must reduce to its
// Euclidean formula here exactly.
#include <limits>
#include <string>
#include <vector>

#include "riembez/core/random.hpp"
#include "riembez/geometry/matrix_functions.hpp"

namespace riembez {

template <typename S>
class Euclidean {
 public:
  using Scalar = S;
  using Point = MatX<S>;
  using Tangent = MatX<S>;

  static constexpr const char* kFamily = "R";
  static constexpr bool kPowerSpec = true;
  static constexpr int kSizeCount = 1;
  static constexpr bool kLieGroup = true;
  static constexpr bool kAmbientMetric = true;  // inner is the Frobenius product
  static std::string size_problem(const std::vector<int>& s) {
    return s[0] >= 1 ? "" : "R^m needs m >= 1, got m = " + std::to_string(s[0]);
  }

  explicit Euclidean(int m) : m_(m) {}
  explicit Euclidean(const std::vector<int>& s) : m_(s[0]) {}
  int n() const { return m_; }
  std::vector<int> sizes() const { return {m_}; }
  int dim() const { return m_; }
  int rows() const { return m_; }
  int cols() const { return 1; }
  std::string name() const { return "R^" + std::to_string(m_); }

  Point identity() const { return Point::Zero(m_, 1); }
  Point exp(const Point& p, const Tangent& v) const { return p + v; }
  Tangent log(const Point& p, const Point& q) const { return q - p; }
  MatX<S> log_algebra(const Point& p, const Point& q) const { return q - p; }
  Point geodesic(const Point& a, const Point& b, const S& t) const { return a + (b - a) * t; }
  S inner(const Point&, const Tangent& u, const Tangent& v) const { return u.cwiseProduct(v).sum(); }
  S distance(const Point& a, const Point& b) const {
    using std::sqrt;
    return sqrt((b - a).squaredNorm());
  }
  Point symmetry(const Point& p, const Point& q) const { return p * S(2.0) - q; }
  Tangent dsymmetry(const Point&, const Point&, const Tangent& v) const { return -v; }
  Tangent project_tangent(const Point&, const MatX<S>& x) const { return x; }
  MatX<S> to_algebra(const Point&, const Tangent& v) const { return v; }
  Tangent from_algebra(const Point&, const MatX<S>& v) const { return v; }
  Tangent transport(const Point&, const Point&, const Tangent& v) const { return v; }
  Tangent covariant_acceleration(const Point&, const Tangent&, const MatX<S>& a) const { return a; }
  double injectivity_radius() const { return std::numeric_limits<double>::infinity(); }
  double injectivity_fraction(const Mat&, const Mat&) const { return 0.0; }
  VecX<S> to_coordinates(const Point&, const Tangent& v) const { return v.col(0); }
  Mat from_coordinates(const Mat&, const Eigen::VectorXd& c) const { return c; }

  Mat project_point(const Mat& x) const { return x; }
  std::string check_point(const Mat& p, double) const {
    if (p.rows() != m_ || p.cols() != 1)
      return "expected a " + std::to_string(m_) + "-vector, got " + std::to_string(p.rows()) + "x" +
             std::to_string(p.cols());
    if (!p.allFinite()) return "not finite (NaN or Inf)";
    return "";
  }
  Mat random_point(Rng& rng) const { return gaussian_matrix(rng, m_, 1); }
  Mat random_unit_tangent(const Mat&, Rng& rng) const {
    Mat v = gaussian_matrix(rng, m_, 1);
    return v / v.norm();
  }

 private:
  int m_;
};

}  // namespace riembez
