#pragma once
// Hyperbolic space H^d, hyperboloid model: {x in R^{d+1} : <x, x>_M = -1,
// x_0 > 0} with <x, y>_M = -x_0 y_0 + sum_i x_i y_i, whose restriction to
// tangent spaces is the metric. Distance arccosh(-<x, y>_M). A Hadamard
// space: no cut locus. Points and tangent vectors are (d+1) x 1.
//
// Algorithms and why (the sphere's, with hyperbolic functions):
//  exp    cosh|v| p + sinh|v|/|v| v, both as functions of |v|^2.
//  log    w = (q - p) + <p, q - p>_M p (the tangent part of q, from the
//         difference), s = |w|_M = sinh(theta); Log = w asinh(s)/s, a
//         series in s^2 near 0 (smooth at q = p), the closed form beyond.
//         asinh is well conditioned at every distance, arccosh is not near 0.
//  inner  the metric of T_p from the spatial parts only (tangent_inner): for
//         u = v a sum of squares, never the indefinite ambient form.
//  symmetry s_p(q) = -2 <p, q>_M p - q, the same linear map on vectors.
//  transport v + <q, v>_M / (1 - <p, q>_M) (p + q).
//  acceleration the tangential part of gamma'' (Gauss formula of the
//         spacelike hypersurface): gamma'' + <p, gamma''>_M p.
//  coordinates the columns 1..d of the boost that maps e_0 to p.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "riembez/core/random.hpp"
#include "riembez/geometry/matrix_functions.hpp"
#include "riembez/geometry/numerics.hpp"

namespace riembez {

template <typename S>
class Hyperbolic {
 public:
  using Scalar = S;
  using Point = MatX<S>;
  using Tangent = MatX<S>;
  static constexpr const char* kFamily = "H";
  static constexpr bool kPowerSpec = true;
  static constexpr int kSizeCount = 1;
  static constexpr bool kLieGroup = false;
  static std::string size_problem(const std::vector<int>& s) {
    return s[0] >= 1 ? "" : "H^d needs d >= 1, got d = " + std::to_string(s[0]);
  }

  explicit Hyperbolic(const std::vector<int>& s) : d_(s[0]) {}
  std::vector<int> sizes() const { return {d_}; }
  int dim() const { return d_; }
  int rows() const { return d_ + 1; }
  int cols() const { return 1; }
  std::string name() const { return "H^" + std::to_string(d_); }

  Point identity() const {
    Point e = Point::Zero(d_ + 1, 1);
    e(0, 0) = S(1.0);
    return e;
  }
  /// The Minkowski product.
  static S mink(const MatX<S>& a, const MatX<S>& b) { return a.cwiseProduct(b).sum() - S(2.0) * a(0, 0) * b(0, 0); }
  /// The metric of T_p, from the spatial parts of u, v in T_p only. Tangency
  /// gives u_0 = <p_bar, u_bar>/p_0, and p_0^2 = 1 + |p_bar|^2 on the sheet, so
  ///   <u, v>_M = (<u_bar, v_bar> (1 + |p_bar|^2) - <p_bar, u_bar><p_bar, v_bar>) / p_0^2
  ///            = (<u_bar, v_bar> + sum_{i<j} (p_i u_j - p_j u_i)(p_i v_j - p_j v_i)) / p_0^2
  /// (Binet-Cauchy). For u = v the last form is a sum of squares, >= 0 in
  /// floating point for every input, with no cancellation; the others are not:
  ///  - the ambient |u_bar|^2 - u_0^2 of a vector tangent only to rounding
  ///    (a computed acceleration, a log of nearly equal points) has an error
  ///    in u_0 of the order of |u| itself, so for an acceleration that is pure
  ///    rounding (a geodesic) its sign is random, and the norm sqrt of it NaN;
  ///  - the middle form cancels when u_bar is nearly parallel to p_bar far from
  ///    the origin (true value |u_bar|^2, error eps |u_bar|^2 |p_bar|^2).
  /// O(d^2) for the pairs, which is cheap for the d this library runs on.
  S tangent_inner(const Point& p, const Tangent& u, const Tangent& v) const {
    S sum = u.bottomRows(d_).cwiseProduct(v.bottomRows(d_)).sum();
    for (int i = 1; i <= d_; ++i)
      for (int j = i + 1; j <= d_; ++j)
        sum += (p(i, 0) * u(j, 0) - p(j, 0) * u(i, 0)) * (p(i, 0) * v(j, 0) - p(j, 0) * v(i, 0));
    return sum / (p(0, 0) * p(0, 0));
  }
  S tangent_sq(const Point& p, const Tangent& w) const { return tangent_inner(p, w, w); }

  Point exp(const Point& p, const Tangent& vin) const {
    const Tangent v = project_tangent(p, vin);
    const S t2 = tangent_sq(p, v);
    return project(MatX<S>(p * numerics::cosh_sq(t2) + v * numerics::sinhc_sq(t2)));
  }
  Tangent log(const Point& p, const Point& q) const {
    const MatX<S> d = q - p;
    const Tangent w = d + p * mink(p, d);
    return w * numerics::asinh_over_arg_sq(tangent_sq(p, w));
  }
  Point geodesic(const Point& a, const Point& b, const S& t) const { return exp(a, log(a, b) * t); }
  /// Not mink(u, v): see tangent_inner.
  S inner(const Point& p, const Tangent& u, const Tangent& v) const { return tangent_inner(p, u, v); }
  S distance(const Point& p, const Point& q) const {
    using std::asinh;
    using std::sqrt;
    const MatX<S> d = q - p;
    const Tangent w = d + p * mink(p, d);
    return asinh(sqrt(tangent_sq(p, w)));
  }
  Point symmetry(const Point& p, const Point& q) const { return p * (S(-2.0) * mink(p, q)) - q; }
  Tangent dsymmetry(const Point& p, const Point&, const Tangent& v) const { return p * (S(-2.0) * mink(p, v)) - v; }
  Tangent project_tangent(const Point& p, const MatX<S>& x) const { return x + p * mink(p, x); }
  Tangent transport(const Point& p, const Point& q, const Tangent& v) const {
    return v + (p + q) * (mink(q, v) / (S(1.0) - mink(p, q)));
  }
  Tangent covariant_acceleration(const Point& p, const Tangent&, const MatX<S>& a) const {
    return project_tangent(p, a);
  }
  double injectivity_radius() const { return std::numeric_limits<double>::infinity(); }
  double injectivity_fraction(const Mat&, const Mat&) const { return 0.0; }

  VecX<S> to_coordinates(const Point& p, const Tangent& v) const {
    VecX<S> c(d_);
    for (int i = 0; i < d_; ++i) c(i) = mink(boost_column(p, i + 1), v);
    return c;
  }
  Mat from_coordinates(const Mat& p, const Eigen::VectorXd& c) const {
    Mat v = Mat::Zero(d_ + 1, 1);
    for (int i = 0; i < d_; ++i) v += boost_column(p, i + 1) * c(i);
    return v;
  }

  /// x_0 recomputed from the spatial part: the point of the upper sheet
  /// above (x_1..x_d).
  Mat project_point(const Mat& x) const { return Hyperbolic<double>(std::vector<int>{d_}).project(x); }
  std::string check_point(const Mat& p, double tol) const {
    if (p.rows() != d_ + 1 || p.cols() != 1)
      return "expected a " + std::to_string(d_ + 1) + "-vector, got " + std::to_string(p.rows()) + "x" +
             std::to_string(p.cols());
    if (!p.allFinite()) return "not finite (NaN or Inf)";
    if (!(p(0, 0) > 0.0)) return "x_0 = " + std::to_string(p(0, 0)) + " <= 0 (not the upper sheet)";
    const double e = Hyperbolic<double>::mink(p, p) + 1.0;
    // Relative to x_0^2: the two terms of <x, x>_M are of that size.
    if (!(std::abs(e) <= tol * std::max(1.0, p(0, 0) * p(0, 0))))
      return "off the hyperboloid: <x, x>_M + 1 = " + std::to_string(e);
    return "";
  }
  Mat random_point(Rng& rng) const {
    return exp(identity(), from_coordinates(identity(), gaussian_matrix(rng, d_, 1).col(0)));
  }
  Mat random_unit_tangent(const Mat& p, Rng& rng) const {
    const Eigen::VectorXd c = gaussian_matrix(rng, d_, 1).col(0);
    return from_coordinates(p, c / c.norm());
  }

 private:
  /// x_0 = sqrt(1 + |x_spatial|^2): exactly on the upper sheet.
  MatX<S> project(MatX<S> x) const {
    using std::sqrt;
    const S s2 = x.bottomRows(d_).squaredNorm();
    x(0, 0) = sqrt(S(1.0) + s2);
    return x;
  }
  /// Column j (1..d) of the boost B(p) with B e_0 = p:
  /// (p_j, e_j + p_bar p_j / (1 + p_0)) with p_bar = (p_1..p_d).
  template <typename T>
  static MatX<T> boost_column(const MatX<T>& p, int j) {
    MatX<T> c = p * (p(j, 0) / (1.0 + p(0, 0)));
    c(0, 0) = p(j, 0);
    c(j, 0) += 1.0;
    return c;
  }

  int d_;
};

}  // namespace riembez
