#pragma once
// The sphere S^d: unit vectors in R^{d+1} with the round metric (the
// Euclidean inner product of ambient tangent vectors), distance
// arccos <p, q>. Points and tangent vectors are (d+1) x 1. Scalar-generic
// (double, Taylor2, ceres::Jet).
//
// Algorithms and why:
//  exp    cos|v| p + sin|v|/|v| v, with cos and sin(t)/t taken as functions
//         of t^2 (numerics.hpp), so that derivatives at v = 0 are finite.
//  log    w = (q - p) - <p, q - p> p (the component of q orthogonal to p,
//         formed from the difference so that nearby points do not cancel),
//         s = |w| = sin(theta). theta < pi/3: Log = w asin(s)/s as a series
//         in s^2 (smooth at q = p, where the metrics evaluate it on Taylor2
//         curves); beyond: theta = atan2(s, <p, q>), well conditioned up to
//         the cut locus, Log = w theta / s.
//  cut    the antipode: theta within kCutLocusAngleTol of pi throws.
//  transport  v - <q, v> / (1 + <p, q>) (p + q) (the rotation in the plane
//         of p and q).
//  coordinates  the Householder reflection H with H e_0 = -+p; its columns
//         1..d are an orthonormal basis of T_p.
#include <cmath>
#include <string>
#include <vector>

#include "riembez/core/error.hpp"
#include "riembez/core/random.hpp"
#include "riembez/geometry/matrix_functions.hpp"
#include "riembez/geometry/numerics.hpp"
#include "riembez/geometry/so_n.hpp"

namespace riembez {

template <typename S>
class Sphere {
 public:
  using Scalar = S;
  using Point = MatX<S>;
  using Tangent = MatX<S>;
  static constexpr const char* kFamily = "S";
  static constexpr bool kPowerSpec = true;
  static constexpr int kSizeCount = 1;
  static constexpr bool kLieGroup = false;
  static constexpr bool kAmbientMetric = true;  // inner is the Frobenius product
  static std::string size_problem(const std::vector<int>& s) {
    return s[0] >= 1 ? "" : "S^d needs d >= 1, got d = " + std::to_string(s[0]);
  }

  explicit Sphere(const std::vector<int>& s) : d_(s[0]) {}
  std::vector<int> sizes() const { return {d_}; }
  int dim() const { return d_; }
  int rows() const { return d_ + 1; }
  int cols() const { return 1; }
  std::string name() const { return "S^" + std::to_string(d_); }

  Point identity() const {
    Point e = Point::Zero(d_ + 1, 1);
    e(0, 0) = S(1.0);
    return e;
  }
  /// <a, b> of two column vectors: the coefficient-wise sum that Eigen's
  /// inner product a^T b evaluates (the same rounding), without the 1 x 1
  /// dynamic matrix it allocates (on Taylor2 and Jets a malloc per call).
  static S dot(const MatX<S>& a, const MatX<S>& b) { return a.cwiseProduct(b).sum(); }

  Point exp(const Point& p, const Tangent& vin) const {
    using std::sqrt;
    const Tangent v = project_tangent(p, vin);
    const S t2 = dot(v, v);
    const Point x = p * numerics::cos_sq(t2) + v * numerics::sinc_sq(t2);
    return x / sqrt(dot(x, x));
  }
  Tangent log(const Point& p, const Point& q) const {
    using std::atan2;
    using std::sqrt;
    const MatX<S> d = q - p;
    const Tangent w = d - p * dot(p, d);
    const S s2 = dot(w, w);
    const S c = dot(p, q);
    if (value_of(c) > 0.5) return w * numerics::asin_over_arg_sq(s2);
    const S s = sqrt(s2);
    const S theta = atan2(s, c);
    if (so::kPi - value_of(theta) < so::kCutLocusAngleTol)
      throw CutLocusError("log is not unique: the points are antipodal on " + name() + " (angle " +
                              std::to_string(value_of(theta)) + ")",
                          value_of(p), value_of(q));
    return w * (theta / s);
  }
  Point geodesic(const Point& a, const Point& b, const S& t) const { return exp(a, log(a, b) * t); }
  S inner(const Point&, const Tangent& u, const Tangent& v) const { return dot(u, v); }
  S distance(const Point& p, const Point& q) const {
    using std::atan2;
    using std::sqrt;
    const MatX<S> d = q - p;
    const Tangent w = d - p * dot(p, d);
    return atan2(sqrt(dot(w, w)), dot(p, q));
  }
  /// s_p(q) = 2 <p, q> p - q, the rotation by pi about p; linear, so its
  /// differential is the same map.
  Point symmetry(const Point& p, const Point& q) const { return p * (S(2.0) * dot(p, q)) - q; }
  Tangent dsymmetry(const Point& p, const Point&, const Tangent& v) const { return p * (S(2.0) * dot(p, v)) - v; }
  Tangent project_tangent(const Point& p, const MatX<S>& x) const { return x - p * dot(p, x); }
  Tangent transport(const Point& p, const Point& q, const Tangent& v) const {
    const S c = dot(p, q);
    if (value_of(c) < -1.0 + 1e-15)
      throw CutLocusError("parallel transport between antipodal points of " + name() + " is not unique",
                          value_of(p), value_of(q));
    return v - (p + q) * (dot(q, v) / (S(1.0) + c));
  }
  /// The sphere is embedded with the induced metric: the tangential part of
  /// gamma'' (= gamma'' + |gamma'|^2 gamma for a curve on the sphere).
  Tangent covariant_acceleration(const Point& p, const Tangent&, const MatX<S>& a) const {
    return project_tangent(p, a);
  }
  double injectivity_radius() const { return so::kPi; }
  double injectivity_fraction(const Mat& p, const Mat& v) const { return project_tangent(p, v).norm() / so::kPi; }

  VecX<S> to_coordinates(const Point& p, const Tangent& v) const {
    return householder<S>(p, v.col(0)).tail(d_);
  }
  Mat from_coordinates(const Mat& p, const Eigen::VectorXd& c) const {
    Eigen::VectorXd x(d_ + 1);
    x(0) = 0.0;
    x.tail(d_) = c;
    return householder<double>(p, x);
  }

  Mat project_point(const Mat& x) const { return x / x.norm(); }
  std::string check_point(const Mat& p, double tol) const {
    if (p.rows() != d_ + 1 || p.cols() != 1)
      return "expected a " + std::to_string(d_ + 1) + "-vector, got " + std::to_string(p.rows()) + "x" +
             std::to_string(p.cols());
    if (!p.allFinite()) return "not finite (NaN or Inf)";
    const double e = p.norm() - 1.0;
    if (!(std::abs(e) <= tol)) return "not a unit vector: |x| - 1 = " + std::to_string(e);
    return "";
  }
  /// Uniform on the sphere: a normalised Gaussian vector.
  Mat random_point(Rng& rng) const { return project_point(gaussian_matrix(rng, d_ + 1, 1)); }
  Mat random_unit_tangent(const Mat& p, Rng& rng) const {
    const Mat v = project_tangent(p, gaussian_matrix(rng, d_ + 1, 1));
    return v / v.norm();
  }

 private:
  /// H x for the Householder reflection H = I - 2 u u^T / u^T u,
  /// u = p + sign(p_0) e_0, which maps e_0 to -sign(p_0) p; H is symmetric
  /// and orthogonal, so its columns 1..d span T_p orthonormally.
  template <typename T>
  static VecX<T> householder(const MatX<T>& p, const VecX<T>& x) {
    VecX<T> u = p.col(0);
    u(0) += value_of(p(0, 0)) >= 0.0 ? 1.0 : -1.0;
    return x - u * (T(2.0) * u.dot(x) / u.squaredNorm());
  }

  int d_;
};

}  // namespace riembez
