#pragma once
// Numerically safe scalar helpers shared by every manifold (STYLE lesson 2).
// They take the SQUARED angle x2 = theta^2: a function of theta^2 is smooth at
// 0, whereas theta = sqrt(x2) has an infinite derivative there, which would
// poison Jet and Taylor2 derivatives at the identity.
//
// Branch threshold (derived): below kSeriesThresholdSq = 1 (|theta| < 1) each
// function is summed from its Maclaurin series in x2 with kSeriesTerms = 11
// terms, i.e. up to theta^20. The first neglected term is at most
// 1/23! ~ 4e-23 (value) and its second derivative in theta at most
// 22*21/23! ~ 2e-20, far below double rounding, so value, first and second
// derivative are all exact to rounding on the series side. Above the
// threshold the closed forms divide by theta^2 >= 1, so there is no
// cancellation to amplify. tests/test_numerics.cpp checks both sides of the
// threshold against each other and against finite differences.
#include <cmath>

#include "riembez/core/taylor2.hpp"

namespace riembez::numerics {

inline constexpr double kSeriesThresholdSq = 1.0;
inline constexpr int kSeriesTerms = 11;

/// sum_k c_k x2^k by Horner, where c_k = sign_k / denom_k is given by `coef`.
template <typename S, typename Coef>
S horner_series(const S& x2, Coef coef) {
  S acc = S(coef(kSeriesTerms - 1));
  for (int k = kSeriesTerms - 2; k >= 0; --k) acc = acc * x2 + S(coef(k));
  return acc;
}

namespace detail {
// 1/(m)! for m up to 26, as doubles.
inline double inv_factorial(int m) {
  double f = 1.0;
  for (int i = 2; i <= m; ++i) f *= i;
  return 1.0 / f;
}
}  // namespace detail

/// sin(theta)/theta as a function of x2 = theta^2.
template <typename S>
S sinc_sq(const S& x2) {
  using std::sin;
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq) {
    return horner_series(x2, [](int k) { return (k % 2 ? -1.0 : 1.0) * detail::inv_factorial(2 * k + 1); });
  }
  const S t = sqrt(x2);
  return sin(t) / t;
}

/// (1 - cos(theta)) / theta^2 as a function of x2 = theta^2.
template <typename S>
S one_minus_cos_over_sq(const S& x2) {
  using std::cos;
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq) {
    return horner_series(x2, [](int k) { return (k % 2 ? -1.0 : 1.0) * detail::inv_factorial(2 * k + 2); });
  }
  const S t = sqrt(x2);
  return (S(1.0) - cos(t)) / x2;
}

/// (theta - sin(theta)) / theta^3 as a function of x2 = theta^2.
template <typename S>
S theta_minus_sin_over_cube(const S& x2) {
  using std::sin;
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq) {
    return horner_series(x2, [](int k) { return (k % 2 ? -1.0 : 1.0) * detail::inv_factorial(2 * k + 3); });
  }
  const S t = sqrt(x2);
  return (t - sin(t)) / (x2 * t);
}

/// cos(theta) as a function of x2 (smooth at 0 for derivatives).
template <typename S>
S cos_sq(const S& x2) {
  using std::cos;
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq) {
    return horner_series(x2, [](int k) { return (k % 2 ? -1.0 : 1.0) * detail::inv_factorial(2 * k); });
  }
  return cos(sqrt(x2));
}

namespace detail {
/// sum_k sign^k (2k)! / (4^k (k!)^2 (2k+1)) s2^k: asin(s)/s (sign +1) or
/// asinh(s)/s (sign -1). With 30 terms the truncation at s2 = 1/4 is below
/// 0.25^30/61 ~ 1e-20.
template <typename S>
S arcsine_series(const S& s2, double sign) {
  constexpr int terms = 30;
  double coef[terms];
  double c = 1.0;  // (2k)! / (4^k (k!)^2)
  for (int k = 0; k < terms; ++k) {
    coef[k] = c / (2 * k + 1);
    c *= sign * (2.0 * k + 1.0) / (2.0 * k + 2.0);
  }
  S acc = S(coef[terms - 1]);
  for (int k = terms - 2; k >= 0; --k) acc = acc * s2 + S(coef[k]);
  return acc;
}
}  // namespace detail

/// asin(s)/s as a function of s2 = s^2, by its series for s2 <= 1/4, else
/// the closed form.
template <typename S>
S asin_over_arg_sq(const S& s2) {
  using std::asin;
  using std::sqrt;
  if (value_of(s2) <= 0.25) return detail::arcsine_series(s2, 1.0);
  const S s = sqrt(s2);
  return asin(s) / s;
}

/// cosh(theta) as a function of x2 = theta^2 (hyperbolic space).
template <typename S>
S cosh_sq(const S& x2) {
  using std::cosh;
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq) return horner_series(x2, [](int k) { return detail::inv_factorial(2 * k); });
  return cosh(sqrt(x2));
}

/// sinh(theta)/theta as a function of x2 = theta^2.
template <typename S>
S sinhc_sq(const S& x2) {
  using std::sinh;
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq)
    return horner_series(x2, [](int k) { return detail::inv_factorial(2 * k + 1); });
  const S t = sqrt(x2);
  return sinh(t) / t;
}

/// asinh(s)/s as a function of s2 = s^2: the arcsine series with
/// alternating signs for s2 <= 1/4, else the closed form (s >= 1/2: no small
/// divisor).
template <typename S>
S asinh_over_arg_sq(const S& s2) {
  using std::asinh;
  using std::sqrt;
  if (value_of(s2) <= 0.25) return detail::arcsine_series(s2, -1.0);
  const S s = sqrt(s2);
  return asinh(s) / s;
}

}  // namespace riembez::numerics
