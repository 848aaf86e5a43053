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
#include <array>
#include <cmath>
#include <limits>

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
constexpr double inv_factorial(int m) {
  double f = 1.0;
  for (int i = 2; i <= m; ++i) f *= i;
  return 1.0 / f;
}
/// The series' coefficients sign^k / (2k + Offset)!, k < kSeriesTerms,
/// computed at compile time (the same doubles inv_factorial gives at run
/// time: IEEE arithmetic either way). Alternating: sign = -1, else +1.
template <int Offset, bool Alternating>
struct InvFactorialSeries {
  double c[kSeriesTerms];
  constexpr InvFactorialSeries() : c() {
    for (int k = 0; k < kSeriesTerms; ++k) c[k] = (Alternating && k % 2 ? -1.0 : 1.0) * inv_factorial(2 * k + Offset);
  }
};
template <int Offset, bool Alternating>
inline constexpr InvFactorialSeries<Offset, Alternating> kInvFactorialSeries{};
/// kInvFactorialSeries<Offset, Alternating>.c[k] as a Horner coefficient.
template <int Offset, bool Alternating>
constexpr double series_coefficient(int k) {
  return kInvFactorialSeries<Offset, Alternating>.c[k];
}
}  // namespace detail

/// sin(theta)/theta as a function of x2 = theta^2.
template <typename S>
S sinc_sq(const S& x2) {
  using std::sin;
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq) {
    return horner_series(x2, detail::series_coefficient<1, true>);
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
    return horner_series(x2, detail::series_coefficient<2, true>);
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
    return horner_series(x2, detail::series_coefficient<3, true>);
  }
  const S t = sqrt(x2);
  return (t - sin(t)) / (x2 * t);
}

/// The same two functions from the half-angle sine and cosine s = sin(t/2),
/// c = cos(t/2) (a unit quaternion's |vector part| and scalar part), with no
/// trigonometric call: the series below the threshold, else
/// 1 - cos t = 2 s^2 and sin t = 2 s c. The SO(3) Jacobians of exp
/// (so_n.hpp) take their coefficients from these, so that callers holding a
/// quaternion and callers holding an angle share one closed form.
template <typename S>
S one_minus_cos_over_sq(const S& x2, const S& sin_half, const S&) {
  if (value_of(x2) < kSeriesThresholdSq) return one_minus_cos_over_sq(x2);
  return S(2.0) * sin_half * sin_half / x2;
}
template <typename S>
S theta_minus_sin_over_cube(const S& x2, const S& sin_half, const S& cos_half) {
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq) return theta_minus_sin_over_cube(x2);
  const S t = sqrt(x2);
  return (t - S(2.0) * sin_half * cos_half) / (x2 * t);
}

namespace detail {
/// |B_{2k+2}| / (2k+2)!, k = 0..11: the Maclaurin coefficients (in x2) of
/// (1 - (t/2) cot(t/2)) / t^2 (from x cot x = sum_n (-1)^n B_2n (2x)^2n / (2n)!;
/// every term is positive). One more than kSeriesTerms, so that the
/// derivative series also has kSeriesTerms terms.
inline constexpr double kHalfCotCoefficients[kSeriesTerms + 1] = {
    1.0 / 12.0,
    1.0 / 720.0,
    1.0 / 30240.0,
    1.0 / 1209600.0,
    1.0 / 47900160.0,
    691.0 / 1307674368000.0,
    7.0 / (6.0 * 87178291200.0),
    3617.0 / (510.0 * 20922789888000.0),
    43867.0 / (798.0 * 6402373705728000.0),
    174611.0 / (330.0 * 2432902008176640000.0),
    854513.0 / (138.0 * 1124000727777607680000.0),
    236364091.0 / (2730.0 * 620448401733239439360000.0)};
}  // namespace detail

/// (1 - (t/2) cot(t/2)) / t^2 = 1/t^2 - (1 + cos t) / (2 t sin t) as a
/// function of x2 = t^2: the coefficient of [w]^2 in the inverse right
/// Jacobian of exp on SO(3) (so_n.hpp). Series: the terms fall like
/// (t / 2 pi)^2, so with kSeriesTerms terms the truncation at t = 1 is
/// ~2 (2 pi)^-24 ~ 1e-19, relatively 2e-18. Closed form above t = 1 from
/// the half angle, k = (1 - (t/2) c/s) / t^2: the cancellation in
/// 1 - (t/2) cot(t/2) costs at most 1/(12 k t^2) ~ 12 ulps at t = 1 and
/// less above. Singular at t = 2 pi (J_r is singular there); the callers stay
/// below pi.
template <typename S>
S one_minus_half_cot_half_over_sq(const S& x2, const S& sin_half, const S& cos_half) {
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq) return horner_series(x2, [](int k) { return detail::kHalfCotCoefficients[k]; });
  return (S(1.0) - S(0.5) * sqrt(x2) * cos_half / sin_half) / x2;
}
template <typename S>
S one_minus_half_cot_half_over_sq(const S& x2) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq) return one_minus_half_cot_half_over_sq(x2, S(0.0), S(1.0));
  const S h = sqrt(x2) * S(0.5);
  return one_minus_half_cot_half_over_sq(x2, sin(h), cos(h));
}
/// Its derivative in x2. Series: kSeriesTerms terms of sum k c_k x2^(k-1)
/// (truncation ~1e-18 relative at t = 1). Closed form above t = 1,
/// (1/(2t)) (-2/t^3 + (t / sin^2(t/2) + 2 cot(t/2)) / (4 t^2)): the
/// cancellation between the two terms costs up to ~700 ulps at t = 1,
/// 1.5e-13 relative. Only Newton Jacobians use it (through the derivative of
/// J_r^{-1}), where that changes the convergence rate, not the solution.
template <typename S>
S one_minus_half_cot_half_over_sq_derivative(const S& x2) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq)
    return horner_series(x2, [](int k) { return (k + 1) * detail::kHalfCotCoefficients[k + 1]; });
  const S t = sqrt(x2), h = t * S(0.5);
  const S sh = sin(h), cot = cos(h) / sh;
  const S dk_dt = S(-2.0) / (x2 * t) + (t / (sh * sh) + S(2.0) * cot) / (S(4.0) * x2);
  return dk_dt / (S(2.0) * t);
}

/// cos(theta) as a function of x2 (smooth at 0 for derivatives).
template <typename S>
S cos_sq(const S& x2) {
  using std::cos;
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq) {
    return horner_series(x2, detail::series_coefficient<0, true>);
  }
  return cos(sqrt(x2));
}

namespace detail {
/// The coefficients sign^k (2k)! / (4^k (k!)^2 (2k+1)) of arcsine_series.
/// With 30 terms the truncation at s2 = 1/4 is below 0.25^30/61 ~ 1e-20.
struct ArcsineCoefficients {
  static constexpr int kTerms = 30;
  double c[kTerms];
};
constexpr ArcsineCoefficients arcsine_coefficients(double sign) {
  ArcsineCoefficients out{};
  double c = 1.0;  // (2k)! / (4^k (k!)^2)
  for (int k = 0; k < ArcsineCoefficients::kTerms; ++k) {
    out.c[k] = c / (2 * k + 1);
    c *= sign * (2.0 * k + 1.0) / (2.0 * k + 2.0);
  }
  return out;
}
// At compile time (IEEE arithmetic there too: the same doubles as computed
// at run time), not in every call: the logs of SO(3) and S^3 call the
// series in their inner loops.
inline constexpr ArcsineCoefficients kArcsineCoefficients = arcsine_coefficients(1.0);
inline constexpr ArcsineCoefficients kArcsinhCoefficients = arcsine_coefficients(-1.0);

/// Terms of arcsine_series that a derivative-carrying scalar needs at
/// |s2| = x <= 1/4: the coefficients fall like k^-1.5 / 3.5, so the tail
/// after K terms of the j-th derivative is about K^(j-1.5) x^(K-j); K is the
/// smallest (at least 4, for the derivatives at 0) with K^1.5 x^(K-3) <=
/// 1e-17, which covers the third derivatives that Taylor2 over a Jet
/// carries. At most all 30 (x near 1/4, the double case's count). On
/// Taylor2 and Jets each term is a product of derivative parts: the
/// tangent-space logs of S^d sum 12-23 terms instead of 30 at typical
/// distances.
inline int arcsine_terms(double x) {
  constexpr int all = ArcsineCoefficients::kTerms;
  // limit[K]: the largest x with K^1.5 x^(K-3) <= 1e-17, computed once.
  static const std::array<double, all> limit = [] {
    std::array<double, all> l{};
    for (int K = 4; K < all; ++K) l[K] = std::pow(1e-17 / std::pow(K, 1.5), 1.0 / (K - 3));
    return l;
  }();
  for (int K = 4; K < all; ++K)
    if (x <= limit[K]) return K;
  return all;
}

/// sum_k sign^k (2k)! / (4^k (k!)^2 (2k+1)) s2^k: asin(s)/s (sign +1) or
/// asinh(s)/s (sign -1). Doubles sum all 30 terms (cheap, and the values of
/// every earlier release); other scalars the arcsine_terms they need.
template <typename S>
S arcsine_series(const S& s2, double sign) {
  using std::abs;
  const double* coef = (sign > 0 ? kArcsineCoefficients : kArcsinhCoefficients).c;
  int terms = ArcsineCoefficients::kTerms;
  if constexpr (!std::is_same_v<S, double>) terms = arcsine_terms(abs(value_of(s2)));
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
  if (value_of(x2) < kSeriesThresholdSq) return horner_series(x2, detail::series_coefficient<0, false>);
  return cosh(sqrt(x2));
}

/// sinh(theta)/theta as a function of x2 = theta^2.
template <typename S>
S sinhc_sq(const S& x2) {
  using std::sinh;
  using std::sqrt;
  if (value_of(x2) < kSeriesThresholdSq)
    return horner_series(x2, detail::series_coefficient<1, false>);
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

/// The larger of a and b, and NaN when either is NaN. std::max and
/// std::max_element compare with <, which is false for NaN: a NaN residual,
/// defect or error after the first element would be dropped, and a broken
/// result would report a finite maximum (a converged solve, a clean metric).
inline double max_or_nan(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<double>::quiet_NaN();
  return a < b ? b : a;
}

}  // namespace riembez::numerics
