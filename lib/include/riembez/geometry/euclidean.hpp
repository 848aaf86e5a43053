#pragma once
// Euclidean R^m, the flat check: points and tangent vectors are m x 1
// matrices, Exp_p(v) = p + v, Log_p(q) = q - p, the geodesic symmetry is
// s_p(q) = 2p - q with differential -id. Every method must reduce to its
// Euclidean formula here exactly.
#include <string>

#include "riembez/geometry/so_n.hpp"

namespace riembez {

template <typename S>
class Euclidean {
 public:
  using Scalar = S;
  using Point = MatX<S>;
  using Tangent = MatX<S>;

  explicit Euclidean(int m) : m_(m) {}
  int n() const { return m_; }
  int dim() const { return m_; }
  int rows() const { return m_; }
  int cols() const { return 1; }
  std::string name() const { return "R^" + std::to_string(m_); }
  static constexpr bool kFlat = true;

  Point identity() const { return Point::Zero(m_, 1); }
  Point exp(const Point& p, const Tangent& v) const { return p + v; }
  Tangent log(const Point& p, const Point& q) const { return q - p; }
  MatX<S> log_algebra(const Point& p, const Point& q) const { return q - p; }
  Point geodesic(const Point& a, const Point& b, const S& t) const { return a + (b - a) * t; }
  S inner(const Point&, const Tangent& u, const Tangent& v) const { return (u.transpose() * v)(0, 0); }
  S distance(const Point& a, const Point& b) const {
    using std::sqrt;
    return sqrt((b - a).squaredNorm());
  }
  Point symmetry(const Point& p, const Point& q) const { return p * S(2.0) - q; }
  Tangent dsymmetry(const Point&, const Point&, const Tangent& v) const { return -v; }
  Tangent project_tangent(const Point&, const MatX<S>& x) const { return x; }
  MatX<S> to_algebra(const Point&, const Tangent& v) const { return v; }
  Tangent from_algebra(const Point&, const MatX<S>& v) const { return v; }

 private:
  int m_;
};

}  // namespace riembez
