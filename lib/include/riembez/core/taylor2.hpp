#pragma once
// Taylor2: second-order forward-mode differentiation in ONE variable s.
// A value f is stored as (f(0), f'(0), f''(0)), over a scalar S: double
// (Taylor2, what the curves use) or ceres::Jet (Taylor2T<Jet>, which gives
// the derivatives of those jets with respect to the Jet's variables: the
// Jacobians of sa-c2-exact and the Ceres energies). All arithmetic and the
// elementary functions propagate the first two derivatives exactly (up to
// rounding), so evaluating any scalar-generic riembez routine on Taylor2
// gives the exact first and second derivative of its result. The curves use
// it for exact one-sided derivatives (DESIGN.md, metric definitions).
//
// Comparisons look at the value only (like ceres::Jet): branches in the
// generic geometry are taken on values, and each branch is itself smooth.
#include <cmath>
#include <type_traits>
#include <limits>
#include <ostream>

#include <Eigen/Core>

namespace riembez {

template <typename S>
struct Taylor2T {
  S v = S(0.0);   ///< f(0)
  S d = S(0.0);   ///< f'(0)
  S dd = S(0.0);  ///< f''(0)

  constexpr Taylor2T() = default;
  constexpr Taylor2T(double value) : v(S(value)) {}  // NOLINT: implicit from constants
  template <typename U = S, std::enable_if_t<!std::is_same_v<U, double>, int> = 0>
  Taylor2T(const S& value) : v(value) {}  // NOLINT: implicit from the scalar
  constexpr Taylor2T(const S& value, const S& d1, const S& d2) : v(value), d(d1), dd(d2) {}

  /// The independent variable s, evaluated at s = value.
  static constexpr Taylor2T variable(double value) { return {S(value), S(1.0), S(0.0)}; }
  /// A constant.
  static Taylor2T lift(const S& value) { return {value, S(0.0), S(0.0)}; }

  Taylor2T& operator+=(const Taylor2T& o) { v += o.v; d += o.d; dd += o.dd; return *this; }
  Taylor2T& operator-=(const Taylor2T& o) { v -= o.v; d -= o.d; dd -= o.dd; return *this; }
  Taylor2T& operator*=(const Taylor2T& o) { return *this = *this * o; }
  Taylor2T& operator/=(const Taylor2T& o) { return *this = *this / o; }

  friend Taylor2T operator+(const Taylor2T& a, const Taylor2T& b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
  friend Taylor2T operator-(const Taylor2T& a, const Taylor2T& b) { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
  friend Taylor2T operator-(const Taylor2T& a) { return {-a.v, -a.d, -a.dd}; }
  friend Taylor2T operator+(const Taylor2T& a) { return a; }
  friend Taylor2T operator*(const Taylor2T& a, const Taylor2T& b) {
    return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * (a.d * b.d) + a.v * b.dd};
  }
  friend Taylor2T operator/(const Taylor2T& a, const Taylor2T& b) {
    const S w = a.v / b.v;
    const S w1 = (a.d - w * b.d) / b.v;
    const S w2 = (a.dd - 2.0 * (w1 * b.d) - w * b.dd) / b.v;
    return {w, w1, w2};
  }

  friend bool operator<(const Taylor2T& a, const Taylor2T& b) { return a.v < b.v; }
  friend bool operator>(const Taylor2T& a, const Taylor2T& b) { return a.v > b.v; }
  friend bool operator<=(const Taylor2T& a, const Taylor2T& b) { return a.v <= b.v; }
  friend bool operator>=(const Taylor2T& a, const Taylor2T& b) { return a.v >= b.v; }
  friend bool operator==(const Taylor2T& a, const Taylor2T& b) { return a.v == b.v; }
  friend bool operator!=(const Taylor2T& a, const Taylor2T& b) { return a.v != b.v; }

  friend std::ostream& operator<<(std::ostream& os, const Taylor2T& a) {
    return os << "[" << a.v << "; " << a.d << ", " << a.dd << "]";
  }
};

using Taylor2 = Taylor2T<double>;

namespace taylor2_detail {
/// f(a) given f(a.v), f'(a.v), f''(a.v): the chain rule to second order.
template <typename S>
Taylor2T<S> chain(const Taylor2T<S>& a, const S& f0, const S& f1, const S& f2) {
  return {f0, f1 * a.d, f2 * a.d * a.d + f1 * a.dd};
}
}  // namespace taylor2_detail

template <typename S>
Taylor2T<S> sqrt(const Taylor2T<S>& a) {
  using std::sqrt;
  const S s = sqrt(a.v);
  return taylor2_detail::chain(a, s, S(0.5 / s), S(-0.25 / (s * a.v)));
}
template <typename S>
Taylor2T<S> sin(const Taylor2T<S>& a) {
  using std::cos;
  using std::sin;
  const S s = sin(a.v), c = cos(a.v);
  return taylor2_detail::chain(a, s, c, S(-s));
}
template <typename S>
Taylor2T<S> cos(const Taylor2T<S>& a) {
  using std::cos;
  using std::sin;
  const S s = sin(a.v), c = cos(a.v);
  return taylor2_detail::chain(a, c, S(-s), S(-c));
}
template <typename S>
Taylor2T<S> exp(const Taylor2T<S>& a) {
  using std::exp;
  const S e = exp(a.v);
  return taylor2_detail::chain(a, e, e, e);
}
template <typename S>
Taylor2T<S> log(const Taylor2T<S>& a) {
  using std::log;
  return taylor2_detail::chain(a, S(log(a.v)), S(1.0 / a.v), S(-1.0 / (a.v * a.v)));
}
template <typename S>
Taylor2T<S> sinh(const Taylor2T<S>& a) {
  using std::cosh;
  using std::sinh;
  const S s = sinh(a.v), c = cosh(a.v);
  return taylor2_detail::chain(a, s, c, s);
}
template <typename S>
Taylor2T<S> cosh(const Taylor2T<S>& a) {
  using std::cosh;
  using std::sinh;
  const S s = sinh(a.v), c = cosh(a.v);
  return taylor2_detail::chain(a, c, s, c);
}
template <typename S>
Taylor2T<S> asinh(const Taylor2T<S>& a) {
  using std::log;
  using std::sqrt;
  const S q = 1.0 + a.v * a.v;
  const S f1 = 1.0 / sqrt(q);
  S f0;
  if constexpr (std::is_same_v<S, double>) {
    f0 = std::asinh(a.v);
  } else {
    f0 = log(a.v + sqrt(q));  // used only for |a| >= 1/2 (numerics.hpp), where it is accurate
  }
  return taylor2_detail::chain(a, f0, f1, S(-a.v * f1 / q));
}
template <typename S>
Taylor2T<S> abs(const Taylor2T<S>& a) {
  return a.v < 0.0 ? -a : a;
}
template <typename S>
Taylor2T<S> atan2(const Taylor2T<S>& y, const Taylor2T<S>& x) {
  // theta = atan2(y, x); theta' = (x y' - y x') / r2, differentiate again.
  using std::atan2;
  const S r2 = x.v * x.v + y.v * y.v;
  const S num1 = x.v * y.d - y.v * x.d;
  const S t1 = num1 / r2;
  const S num2 = x.v * y.dd - y.v * x.dd;  // (x y' - y x')' = x y'' - y x''
  const S r2d = 2.0 * (x.v * x.d + y.v * y.d);
  const S t2 = (num2 - t1 * r2d) / r2;
  return {S(atan2(y.v, x.v)), t1, t2};
}
template <typename S>
Taylor2T<S> asin(const Taylor2T<S>& a) {
  using std::asin;
  using std::sqrt;
  const S q = 1.0 - a.v * a.v;
  const S f1 = 1.0 / sqrt(q);
  return taylor2_detail::chain(a, S(asin(a.v)), f1, S(a.v * f1 / q));
}
template <typename S>
bool isfinite(const Taylor2T<S>& a) {
  using std::isfinite;
  return isfinite(a.v) && isfinite(a.d) && isfinite(a.dd);
}

/// The value part of a scalar: identity for double, .v for Taylor2. A class
/// template (not overloads) so that a specialisation declared later, such as
/// the one for ceres::Jet in geometry/jet_support.hpp, is found when the
/// generic geometry is instantiated.
template <typename S>
struct ScalarValue {
  static double get(const S& x) { return static_cast<double>(x); }
};
template <typename S>
struct ScalarValue<Taylor2T<S>> {
  static double get(const Taylor2T<S>& x) { return ScalarValue<S>::get(x.v); }
};
template <typename S>
double value_of(const S& x) {
  return ScalarValue<S>::get(x);
}

/// How many infinitesimal factors a product of a scalar type can hold
/// before it vanishes: 0 for double, 1 for a first-order Jet (its lanes
/// multiply to zero), 2 more for each Taylor2 level (s^3 = 0), so 3 for
/// Taylor2 over a Jet. Matrix functions that expand in the derivative parts
/// exactly (matfun::symmetric_function_jets) stop at this order. Declared
/// only: each scalar type states it (ceres::Jet in geometry/jet_support.hpp),
/// and using a type that does not is a compile error, not a wrong series.
template <typename S>
struct InfinitesimalOrder;
template <>
struct InfinitesimalOrder<double> {
  static constexpr int value = 0;
};
template <typename S>
struct InfinitesimalOrder<Taylor2T<S>> {
  static constexpr int value = 2 + InfinitesimalOrder<S>::value;
};

}  // namespace riembez

namespace Eigen {
template <typename S>
struct NumTraits<riembez::Taylor2T<S>> : NumTraits<double> {
  using Real = riembez::Taylor2T<S>;
  using NonInteger = riembez::Taylor2T<S>;
  using Nested = riembez::Taylor2T<S>;
  using Literal = riembez::Taylor2T<S>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 3 * NumTraits<S>::ReadCost,
    AddCost = 3 * NumTraits<S>::AddCost,
    MulCost = 9 * NumTraits<S>::MulCost
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(-std::numeric_limits<double>::max()); }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
};
}  // namespace Eigen
