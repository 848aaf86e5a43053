#pragma once
// Taylor2: second-order forward-mode differentiation in ONE variable s.
// A value f is stored as (f(0), f'(0), f''(0)). All arithmetic and the
// elementary functions propagate the first two derivatives exactly (up to
// rounding), so evaluating any scalar-generic riembez routine on Taylor2
// gives the exact first and second derivative of its result. The curves use
// it for exact one-sided derivatives (DESIGN.md, metric definitions).
//
// Comparisons look at the value only (like ceres::Jet): branches in the
// generic geometry are taken on values, and each branch is itself smooth.
#include <cmath>
#include <limits>
#include <ostream>

#include <Eigen/Core>

namespace riembez {

struct Taylor2 {
  double v = 0.0;   ///< f(0)
  double d = 0.0;   ///< f'(0)
  double dd = 0.0;  ///< f''(0)

  constexpr Taylor2() = default;
  constexpr Taylor2(double value) : v(value) {}  // NOLINT: implicit from constants
  constexpr Taylor2(double value, double d1, double d2) : v(value), d(d1), dd(d2) {}

  /// The independent variable s, evaluated at s = value.
  static constexpr Taylor2 variable(double value) { return {value, 1.0, 0.0}; }

  Taylor2& operator+=(const Taylor2& o) { v += o.v; d += o.d; dd += o.dd; return *this; }
  Taylor2& operator-=(const Taylor2& o) { v -= o.v; d -= o.d; dd -= o.dd; return *this; }
  Taylor2& operator*=(const Taylor2& o) { return *this = *this * o; }
  Taylor2& operator/=(const Taylor2& o) { return *this = *this / o; }

  friend Taylor2 operator+(const Taylor2& a, const Taylor2& b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
  friend Taylor2 operator-(const Taylor2& a, const Taylor2& b) { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
  friend Taylor2 operator-(const Taylor2& a) { return {-a.v, -a.d, -a.dd}; }
  friend Taylor2 operator+(const Taylor2& a) { return a; }
  friend Taylor2 operator*(const Taylor2& a, const Taylor2& b) {
    return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd};
  }
  friend Taylor2 operator/(const Taylor2& a, const Taylor2& b) {
    const double w = a.v / b.v;
    const double w1 = (a.d - w * b.d) / b.v;
    const double w2 = (a.dd - 2.0 * w1 * b.d - w * b.dd) / b.v;
    return {w, w1, w2};
  }

  friend bool operator<(const Taylor2& a, const Taylor2& b) { return a.v < b.v; }
  friend bool operator>(const Taylor2& a, const Taylor2& b) { return a.v > b.v; }
  friend bool operator<=(const Taylor2& a, const Taylor2& b) { return a.v <= b.v; }
  friend bool operator>=(const Taylor2& a, const Taylor2& b) { return a.v >= b.v; }
  friend bool operator==(const Taylor2& a, const Taylor2& b) { return a.v == b.v; }
  friend bool operator!=(const Taylor2& a, const Taylor2& b) { return a.v != b.v; }

  friend std::ostream& operator<<(std::ostream& os, const Taylor2& a) {
    return os << "[" << a.v << "; " << a.d << ", " << a.dd << "]";
  }
};

namespace taylor2_detail {
/// f(a) given f(a.v), f'(a.v), f''(a.v): the chain rule to second order.
inline Taylor2 chain(const Taylor2& a, double f0, double f1, double f2) {
  return {f0, f1 * a.d, f2 * a.d * a.d + f1 * a.dd};
}
}  // namespace taylor2_detail

inline Taylor2 sqrt(const Taylor2& a) {
  const double s = std::sqrt(a.v);
  return taylor2_detail::chain(a, s, 0.5 / s, -0.25 / (s * a.v));
}
inline Taylor2 sin(const Taylor2& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return taylor2_detail::chain(a, s, c, -s);
}
inline Taylor2 cos(const Taylor2& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return taylor2_detail::chain(a, c, -s, -c);
}
inline Taylor2 exp(const Taylor2& a) {
  const double e = std::exp(a.v);
  return taylor2_detail::chain(a, e, e, e);
}
inline Taylor2 log(const Taylor2& a) {
  return taylor2_detail::chain(a, std::log(a.v), 1.0 / a.v, -1.0 / (a.v * a.v));
}
inline Taylor2 abs(const Taylor2& a) { return a.v < 0.0 ? -a : a; }
inline Taylor2 atan2(const Taylor2& y, const Taylor2& x) {
  // theta = atan2(y, x); theta' = (x y' - y x') / r2, differentiate again.
  const double r2 = x.v * x.v + y.v * y.v;
  const double num1 = x.v * y.d - y.v * x.d;
  const double t1 = num1 / r2;
  const double num2 = x.v * y.dd - y.v * x.dd;  // (x y' - y x')' = x y'' - y x''
  const double r2d = 2.0 * (x.v * x.d + y.v * y.d);
  const double t2 = (num2 - t1 * r2d) / r2;
  return {std::atan2(y.v, x.v), t1, t2};
}
inline Taylor2 asin(const Taylor2& a) {
  const double q = 1.0 - a.v * a.v;
  const double f1 = 1.0 / std::sqrt(q);
  return taylor2_detail::chain(a, std::asin(a.v), f1, a.v * f1 / q);
}
inline Taylor2 sinh(const Taylor2& a) {
  const double s = std::sinh(a.v), c = std::cosh(a.v);
  return taylor2_detail::chain(a, s, c, s);
}
inline Taylor2 cosh(const Taylor2& a) {
  const double s = std::sinh(a.v), c = std::cosh(a.v);
  return taylor2_detail::chain(a, c, s, c);
}
inline Taylor2 asinh(const Taylor2& a) {
  const double q = 1.0 + a.v * a.v;
  const double f1 = 1.0 / std::sqrt(q);
  return taylor2_detail::chain(a, std::asinh(a.v), f1, -a.v * f1 / q);
}
inline bool isfinite(const Taylor2& a) {
  return std::isfinite(a.v) && std::isfinite(a.d) && std::isfinite(a.dd);
}

/// The value part of a scalar: identity for double, .v for Taylor2. A class
/// template (not overloads) so that a specialisation declared later, such as
/// the one for ceres::Jet in geometry/jet_support.hpp, is found when the
/// generic geometry is instantiated.
template <typename S>
struct ScalarValue {
  static double get(const S& x) { return static_cast<double>(x); }
};
template <>
struct ScalarValue<Taylor2> {
  static double get(const Taylor2& x) { return x.v; }
};
template <typename S>
double value_of(const S& x) {
  return ScalarValue<S>::get(x);
}

}  // namespace riembez

namespace Eigen {
template <>
struct NumTraits<riembez::Taylor2> : NumTraits<double> {
  using Real = riembez::Taylor2;
  using NonInteger = riembez::Taylor2;
  using Nested = riembez::Taylor2;
  using Literal = riembez::Taylor2;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 3,
    AddCost = 3,
    MulCost = 9
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(-std::numeric_limits<double>::max()); }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
};
}  // namespace Eigen
