#pragma once
// Matrix exponential and logarithm on SO(n), scalar-generic (double, Taylor2,
// ceres::Jet). Which algorithm runs where:
//
//  exp of a skew matrix W
//    n = 2      closed form (cos, sin of the angle)
//    n = 3      Rodrigues, R = I + sinc(t) W + (1-cos t)/t^2 W^2, t = |w|,
//               with the series branches of numerics.hpp near t = 0
//    n >= 4     scaling and squaring with the diagonal [8/8] Pade approximant
//               (exactly orthogonal in exact arithmetic for skew W, because
//               r(-x) = 1/r(x)), then one Newton-Schulz re-orthogonalisation.
//               Available for every n as exp_skew_pade, tested against
//               Rodrigues on SO(3).
//  log of a rotation R (principal branch, angles in (-pi, pi))
//    n = 2      atan2
//    n = 3      closed form: theta/sin(theta) series for theta < pi/2, the
//               symmetric part (R + R^T)/2 - cos(theta) I = (1-cos) a a^T for
//               theta >= pi/2, which stays accurate up to the cut locus
//    n >= 4     near the identity (|R - I|_F < kCayleyDirect): Cayley
//               transform C = (R - I)(R + I)^{-1} and log R = 2 atanh(C)
//               (odd series), relatively accurate for tiny rotations;
//               otherwise, for double, the complex Schur form R = U T U^H
//               (T diagonal for the normal matrix R) and log = U diag(i theta) U^H;
//               for other scalar types (Jets, Taylor2), inverse scaling and
//               squaring: k square roots (each the orthogonal polar factor of
//               I + R, by Newton's iteration), then the Cayley series.
//               All three are tested against each other and against the
//               SO(3) closed form.
//
// The cut locus (ERRATA item 14): log is not unique when R has an eigenvalue
// -1. Every log detects a rotation angle within kCutLocusAngleTol of pi and
// throws CutLocusError; it never returns a silently wrong tangent vector.
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "riembez/core/error.hpp"
#include "riembez/core/taylor2.hpp"
#include "riembez/geometry/matrix_functions.hpp"
#include "riembez/geometry/numerics.hpp"

namespace riembez {

namespace so {

/// A rotation whose angle is within this of pi is treated as on the cut
/// locus. Derivation: the angle is read off eigenvalues or matrix entries with
/// absolute error ~ n * eps ~ 1e-15, so below ~1e-13 the sign of the rotation
/// (and with it the log) is undetermined; 1e-10 keeps a margin of 1e3 and
/// still lets data at pi - 1e-8 round-trip.
inline constexpr double kCutLocusAngleTol = 1e-10;
/// Below this |R - I|_F the Cayley series is used directly (theta < pi/8:
/// |R - I|_2 = 2 sin(theta/2) <= 0.39, and Frobenius >= spectral).
inline constexpr double kCayleyDirect = 0.39;
/// Number of odd Cayley-series terms: |tan(theta/2)| <= tan(pi/16) = 0.199,
/// and 0.199^29 / 29 < 1e-21.
inline constexpr int kCayleyTerms = 15;
inline constexpr double kPi = 3.14159265358979323846264338327950288;

template <typename S>
MatX<S> skew_part(const MatX<S>& X) {
  return (X - X.transpose()) * S(0.5);
}

/// so(3) hat and vee. Note the Frobenius norm: |hat(w)|_F^2 = 2 |w|^2 (ERRATA 8).
template <typename S>
MatX<S> hat3(const S& x, const S& y, const S& z) {
  MatX<S> W(3, 3);
  W << S(0.0), -z, y, z, S(0.0), -x, -y, x, S(0.0);
  return W;
}
template <typename S>
Eigen::Matrix<S, 3, 1> vee3(const MatX<S>& W) {
  return Eigen::Matrix<S, 3, 1>((W(2, 1) - W(1, 2)) * S(0.5), (W(0, 2) - W(2, 0)) * S(0.5),
                                (W(1, 0) - W(0, 1)) * S(0.5));
}

[[noreturn]] inline void throw_cut_locus(double angle, const Mat& R) {
  throw CutLocusError("log is not unique: rotation angle " + std::to_string(angle) +
                          " is within " + std::to_string(kCutLocusAngleTol) +
                          " of pi (the points are on each other's cut locus)",
                      R, Mat::Identity(R.rows(), R.cols()));
}

// ---------------------------------------------------------------- exp -----

template <typename S>
MatX<S> exp_skew_so2(const MatX<S>& W) {
  using std::cos;
  using std::sin;
  const S t = (W(1, 0) - W(0, 1)) * S(0.5);
  MatX<S> R(2, 2);
  const S c = cos(t), s = sin(t);
  R << c, -s, s, c;
  return R;
}

template <typename S>
MatX<S> exp_skew_rodrigues(const MatX<S>& W) {
  const Eigen::Matrix<S, 3, 1> w = vee3(W);
  const S t2 = w.squaredNorm();
  const MatX<S> Ws = hat3(w(0), w(1), w(2));
  return MatX<S>::Identity(3, 3) + Ws * numerics::sinc_sq(t2) + (Ws * Ws) * numerics::one_minus_cos_over_sq(t2);
}

/// One Newton-Schulz step towards the orthogonal polar factor:
/// X (3I - X^T X)/2; squares the orthogonality defect.
template <typename S>
MatX<S> reorthogonalise_step(const MatX<S>& X) {
  const Eigen::Index n = X.rows();
  return matfun::mul(X, MatX<S>::Identity(n, n) * S(3.0) - matfun::mul(X.transpose(), X)) * S(0.5);
}

/// The [8/8] Pade scaling-and-squaring exponential, then one Newton-Schulz
/// step back onto SO(n).
template <typename S>
MatX<S> exp_skew_pade(const MatX<S>& W) {
  return reorthogonalise_step(matfun::expm_pade(W));
}

/// exp of a skew-symmetric n x n matrix (the input is skew-symmetrised first).
template <typename S>
MatX<S> exp_skew(const MatX<S>& Win) {
  const MatX<S> W = skew_part(Win);
  switch (W.rows()) {
    case 2: return exp_skew_so2(W);
    case 3: return exp_skew_rodrigues(W);
    default: return exp_skew_pade(W);
  }
}

// ---------------------------------------------------------------- log -----

template <typename S>
MatX<S> log_so2(const MatX<S>& R) {
  using std::atan2;
  const S t = atan2((R(1, 0) - R(0, 1)) * S(0.5), (R(0, 0) + R(1, 1)) * S(0.5));
  if (kPi - std::abs(value_of(t)) < kCutLocusAngleTol) throw_cut_locus(value_of(t), value_of(R));
  MatX<S> W(2, 2);
  W << S(0.0), -t, t, S(0.0);
  return W;
}

template <typename S>
MatX<S> log_so3_closed(const MatX<S>& R) {
  using std::atan2;
  using std::sqrt;
  const Eigen::Matrix<S, 3, 1> v = vee3(R);  // sin(theta) * axis
  const S s2 = v.squaredNorm();
  const S c = (R.trace() - S(1.0)) * S(0.5);  // cos(theta)
  if (value_of(c) > 0.5) {
    // theta < pi/3: theta = asin(|v|), w = v * theta / sin(theta), a smooth
    // function of s2 = |v|^2 (no sqrt at the identity). Only up to pi/3:
    // asin is ill-conditioned as cos(theta) -> 0 (the k-th derivative of
    // theta(s2) grows like 1/cos^(2k-1)(theta)), so near pi/2 the values lose
    // ~eps/cos and the Jet / Taylor2 derivatives far more; here cos >= 1/2.
    const Eigen::Matrix<S, 3, 1> w = v * numerics::asin_over_arg_sq(s2);
    return hat3(w(0), w(1), w(2));
  }
  // theta >= pi/3: theta = atan2(|v|, c), well-conditioned at any angle, and
  // the axis from the symmetric part with divisor
  // sqrt(B(j, j) (1 - c)) = (1 - c) |a_j| >= (1/2) / sqrt(3): no small
  // divisor for doubles, Taylor2 or ceres::Jet (sqrt(s2) is smooth since
  // s2 > 0 away from the cut locus).
  const S theta = atan2(sqrt(s2), c);
  if (kPi - value_of(theta) < kCutLocusAngleTol) throw_cut_locus(value_of(theta), value_of(R));
  // B = (R + R^T)/2 - cos(theta) I = (1 - cos theta) a a^T: the axis from the
  // largest column, its sign from v = sin(theta) a (sin(theta) > 0 here).
  MatX<S> B = (R + R.transpose()) * S(0.5);
  for (int i = 0; i < 3; ++i) B(i, i) -= c;
  int j = 0;
  for (int i = 1; i < 3; ++i)
    if (value_of(B(i, i)) > value_of(B(j, j))) j = i;
  Eigen::Matrix<S, 3, 1> a = B.col(j) / sqrt(B(j, j) * (S(1.0) - c));
  if (value_of(a.dot(v)) < 0.0) a = -a;
  const Eigen::Matrix<S, 3, 1> w = a * theta;
  return hat3(w(0), w(1), w(2));
}

/// 2 atanh(C) = 2 (C + C^3/3 + C^5/5 + ...) for the skew Cayley transform C
/// of a rotation within pi/8 of the identity.
template <typename S>
MatX<S> log_cayley_series(const MatX<S>& R) {
  const Eigen::Index n = R.rows();
  const MatX<S> I = MatX<S>::Identity(n, n);
  const MatX<S> C = skew_part(MatX<S>((R + I).transpose().partialPivLu().solve((R - I).transpose()).transpose()));
  return skew_part(matfun::gregory_series(C, kCayleyTerms));
}

/// The orthogonal polar factor of I + R, which for a rotation R with all
/// angles in (-pi, pi) is its principal square root: I + R has eigenvalues
/// 2 cos(theta/2) e^{i theta/2} with positive moduli. Scaled Newton iteration
/// X <- (g X + X^{-T}/g)/2 with g from the value part (Higham's 1,inf-norm
/// scaling); runs two extra steps after the value converges so that
/// derivative parts (Jets, Taylor2) converge too.
template <typename S>
MatX<S> sqrt_rotation(const MatX<S>& R) {
  const Eigen::Index n = R.rows();
  const double tol = 1e-14 * std::sqrt(static_cast<double>(n));
  MatX<S> X = R + MatX<S>::Identity(n, n);
  double change = 1.0;
  int extra = 0;
  for (int it = 0; it < 100 && extra < 2; ++it) {
    const MatX<S> Xinv = X.partialPivLu().inverse();
    double g = 1.0;
    if (change > 1e-2) {  // scale only far from convergence (Higham 2008, sec. 8.6)
      const Mat xv = value_of(X), xiv = value_of(Xinv);
      auto n1 = [](const Mat& m) { return m.cwiseAbs().colwise().sum().maxCoeff(); };
      auto ninf = [](const Mat& m) { return m.cwiseAbs().rowwise().sum().maxCoeff(); };
      g = std::sqrt(std::sqrt((n1(xiv) * ninf(xiv)) / (n1(xv) * ninf(xv))));
    }
    const MatX<S> Xn = (X * S(g) + Xinv.transpose() * S(1.0 / g)) * S(0.5);
    change = (value_of(Xn) - value_of(X)).norm();
    X = Xn;
    if (change < tol) ++extra;
  }
  return X;
}

/// Rotation angles of R in [0, pi] (one per complex-conjugate pair, n/2 of
/// them), from the complex Schur form; used for the cut-locus check of every
/// n >= 4 log.
inline Eigen::VectorXd rotation_angles(const Mat& R) {
  Eigen::ComplexSchur<Mat> schur(R);
  const Eigen::Index n = R.rows();
  Eigen::VectorXd ang(n);
  for (Eigen::Index k = 0; k < n; ++k) ang(k) = std::abs(std::arg(schur.matrixT()(k, k)));
  return ang;
}

/// log by the complex Schur form (double only, any n >= 2).
inline Mat log_schur(const Mat& R) {
  const Eigen::Index n = R.rows();
  Eigen::ComplexSchur<Mat> schur(R);
  const Eigen::MatrixXcd& U = schur.matrixU();
  Eigen::VectorXcd d(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double theta = std::arg(schur.matrixT()(k, k));
    if (kPi - std::abs(theta) < kCutLocusAngleTol) throw_cut_locus(std::abs(theta), R);
    d(k) = std::complex<double>(0.0, theta);
  }
  const Mat L = (U * d.asDiagonal() * U.adjoint()).real();
  return skew_part(L);
}

/// log by inverse scaling and squaring (any scalar type, any n >= 2).
template <typename S>
MatX<S> log_iss(const MatX<S>& R) {
  const Eigen::Index n = R.rows();
  {
    const Eigen::VectorXd ang = rotation_angles(value_of(R));
    const double amax = ang.maxCoeff();
    if (kPi - amax < kCutLocusAngleTol) throw_cut_locus(amax, value_of(R));
  }
  MatX<S> X = R;
  int k = 0;
  while ((value_of(X) - Mat::Identity(n, n)).norm() >= kCayleyDirect && k < 60) {
    X = sqrt_rotation(X);
    ++k;
  }
  return log_cayley_series(X) * S(std::ldexp(1.0, k));
}

/// Principal log of a rotation matrix, as a skew-symmetric matrix.
template <typename S>
MatX<S> log_rotation(const MatX<S>& R) {
  const Eigen::Index n = R.rows();
  switch (n) {
    case 2: return log_so2(R);
    case 3: return log_so3_closed(R);
    default: break;
  }
  if ((value_of(R) - Mat::Identity(n, n)).norm() < kCayleyDirect) return log_cayley_series(R);
  if constexpr (std::is_same_v<S, double>) {
    return log_schur(R);
  } else {
    return log_iss(R);
  }
}

// ------------------------------------------------ Jacobians of exp -----
//
// One naming scheme, after the right Jacobian J_r of exp:
//   exp(w + d) = exp(w) exp(J_r(w) d) + O(d^2),   J_r(w) = (1 - e^{-ad_w}) / ad_w,
//   J_l(w) = J_r(-w):  exp(w + d) = exp(J_l(w) d) exp(w) + O(d^2),
//   J_r^{-1}(w) = ad_w / (1 - e^{-ad_w}) = dexpinv(w):
//     log(exp(w) exp(s x)) = w + s J_r^{-1}(w) x + O(s^2).
// `_times` applies an operator to a vector without forming the matrix.
// SO(3) in closed form (So3ExpJacobians), scalar-generic on fixed-size 3-vectors, with the
// coefficients (and series thresholds) of numerics.hpp; SO(n), n >= 4, by
// the complex Schur form (ExpJacobians, double).

template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Mat3 = Eigen::Matrix<S, 3, 3>;

/// hat and vee on fixed-size 3-vectors and 3 x 3 matrices (hat3 and vee3
/// work on dynamic-size matrices).
template <typename S>
Mat3<S> hat(const Vec3<S>& w) {
  Mat3<S> W;
  W << S(0.0), -w(2), w(1), w(2), S(0.0), -w(0), -w(1), w(0), S(0.0);
  return W;
}
template <typename S>
Vec3<S> vee(const Mat3<S>& W) {
  return Vec3<S>((W(2, 1) - W(1, 2)) * S(0.5), (W(0, 2) - W(2, 0)) * S(0.5), (W(1, 0) - W(0, 1)) * S(0.5));
}
/// Rodrigues on a fixed-size rotation vector, with exp_skew_rodrigues's
/// coefficients (the fast path of the SO(3)-only solvers).
template <typename S>
Mat3<S> exp3(const Vec3<S>& w) {
  const S t2 = w.squaredNorm();
  const Mat3<S> W = hat(w);
  return Mat3<S>::Identity() + W * numerics::sinc_sq(t2) + (W * W) * numerics::one_minus_cos_over_sq(t2);
}

/// The Jacobians of exp at w on SO(3). Their scalar coefficients depend on
/// t^2 = |w|^2 only and are computed once, at construction:
///   J_r(w) = I - a [w] + b [w]^2,  J_r^{-1}(w) = I + [w]/2 + k [w]^2,
///   J_l^{-1}(w) = J_r^{-1}(-w) = I - [w]/2 + k [w]^2,
/// a = (1 - cos t)/t^2, b = (t - sin t)/t^3, k = (1 - (t/2) cot(t/2))/t^2
/// (numerics.hpp: series below t = 1, closed forms from the half angle above).
template <typename S>
struct So3ExpJacobians {
  Vec3<S> w;
  S a{0.0}, b{0.0}, k{0.0};

  /// At w (one sine and one cosine of t/2 on the closed-form side).
  explicit So3ExpJacobians(const Vec3<S>& w_) : w(w_) {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const S t2 = w.squaredNorm();
    if (value_of(t2) < numerics::kSeriesThresholdSq) {
      set(t2, S(0.0), S(1.0));
    } else {
      const S h = sqrt(t2) * S(0.5);
      set(t2, sin(h), cos(h));
    }
  }
  /// At w, from sin(t/2) and cos(t/2) (e.g. a unit quaternion's |vector
  /// part| and scalar part): no trigonometric call.
  So3ExpJacobians(const Vec3<S>& w_, const S& sin_half, const S& cos_half) : w(w_) {
    set(S(w.squaredNorm()), sin_half, cos_half);
  }

  Mat3<S> right_jacobian() const { return identity_plus(S(-a), b); }
  Vec3<S> right_jacobian_times(const Vec3<S>& x) const { return identity_plus_times(S(-a), b, x); }
  Mat3<S> right_jacobian_inverse() const { return identity_plus(S(0.5), k); }
  /// dexpinv(w)[x].
  Vec3<S> right_jacobian_inverse_times(const Vec3<S>& x) const { return identity_plus_times(S(0.5), k, x); }
  Mat3<S> left_jacobian_inverse() const { return identity_plus(S(-0.5), k); }
  /// D(w, x) = d/dw [J_r^{-1}(w) x], the derivative Newton needs through
  /// dexpinv: -[x]/2 + 2 k'(|w|^2) (w x (w x x)) w^T + k ((w.x) I + w x^T - 2 x w^T).
  Mat3<S> right_jacobian_inverse_derivative(const Vec3<S>& x) const {
    const S dk = numerics::one_minus_half_cot_half_over_sq_derivative(S(w.squaredNorm()));
    const Vec3<S> wwx = w.cross(w.cross(x));
    Mat3<S> D = (wwx * (dk * S(2.0))) * w.transpose() + (w * x.transpose() - (x * w.transpose()) * S(2.0)) * k -
                hat(x) * S(0.5);
    const S wx = w.dot(x) * k;
    for (int i = 0; i < 3; ++i) D(i, i) += wx;
    return D;
  }

 private:
  void set(const S& t2, const S& sin_half, const S& cos_half) {
    a = numerics::one_minus_cos_over_sq(t2, sin_half, cos_half);
    b = numerics::theta_minus_sin_over_cube(t2, sin_half, cos_half);
    k = numerics::one_minus_half_cot_half_over_sq(t2, sin_half, cos_half);
  }
  /// I + alpha [w] + beta [w]^2, with [w]^2 = w w^T - |w|^2 I.
  Mat3<S> identity_plus(const S& alpha, const S& beta) const {
    Mat3<S> out = (w * beta) * w.transpose();
    const S d = S(1.0) - beta * w.squaredNorm();
    for (int i = 0; i < 3; ++i) out(i, i) += d;
    const Vec3<S> u = w * alpha;
    out(0, 1) -= u(2);
    out(0, 2) += u(1);
    out(1, 0) += u(2);
    out(1, 2) -= u(0);
    out(2, 0) -= u(1);
    out(2, 1) += u(0);
    return out;
  }
  /// The same applied to x: x + alpha w x x + beta w x (w x x).
  Vec3<S> identity_plus_times(const S& alpha, const S& beta, const Vec3<S>& x) const {
    const Vec3<S> u = w.cross(x);
    return x + u * alpha + w.cross(u) * beta;
  }
};

/// The Jacobians of exp at a skew n x n matrix A, any n (double), through
/// the complex Schur form A = U diag(lambda) U^H of the normal matrix A: ad_A
/// acts on U^H Y U entrywise by lambda_j - lambda_k, so f(ad_A) Y =
/// U (f(lambda_j - lambda_k) (U^H Y U)_jk) U^H. One decomposition serves
/// every operator and every Y (Newton forms d x d blocks column by column).
class ExpJacobians {
 public:
  explicit ExpJacobians(const Mat& A) {
    Eigen::ComplexSchur<Mat> cs(A);
    U_ = cs.matrixU();
    lambda_ = cs.matrixT().diagonal();
  }
  Mat right_jacobian_times(const Mat& Y) const { return apply(Y, f_right); }
  /// dexpinv(A)[Y].
  Mat right_jacobian_inverse_times(const Mat& Y) const { return apply(Y, f_right_inverse); }
  Mat left_jacobian_inverse_times(const Mat& Y) const { return apply(Y, f_left_inverse); }

 private:
  using C = std::complex<double>;
  /// e^z - 1 without cancellation.
  static C em1(C z) {
    const double x = z.real(), y = z.imag(), h = std::sin(0.5 * y);
    return C(std::expm1(x) * std::cos(y) - 2.0 * h * h, std::exp(x) * std::sin(y));
  }
  static C f_right(C z) { return z == C(0.0) ? C(1.0) : -em1(-z) / z; }
  static C f_right_inverse(C z) { return z == C(0.0) ? C(1.0) : -z / em1(-z); }
  static C f_left_inverse(C z) { return z == C(0.0) ? C(1.0) : z / em1(z); }
  template <class F>
  Mat apply(const Mat& Y, F f) const {
    Eigen::MatrixXcd T = U_.adjoint() * Y.cast<C>() * U_;
    for (Eigen::Index k = 0; k < T.cols(); ++k)
      for (Eigen::Index j = 0; j < T.rows(); ++j) T(j, k) *= f(lambda_(j) - lambda_(k));
    return skew_part(Mat((U_ * T * U_.adjoint()).real()));
  }
  Eigen::MatrixXcd U_;
  Eigen::VectorXcd lambda_;
};

/// The derivatives of the increment e(A, B) = vee(log(A^T B)) of SO(n) under
/// right perturbations A exp(hat a), B exp(hat b), in the orthonormal basis
/// E_k of SpecialOrthogonal::vee/hat (pairs (i, j), i < j, lexicographic;
/// E_k(j, i) = +1/sqrt 2): with L = log(A^T B),
///     e(A exp(hat a), B exp(hat b)) = e + D_A a + D_B b + O(|a|^2 + |b|^2),
///     D_B = [J_r^{-1}(L)] = G + ad_L / 2,   D_A = -[J_l^{-1}(L)] = -(G - ad_L / 2),
/// G = [g(ad_L)], g(x) = (x/2) coth(x/2) (the even part of x / (1 - e^{-x})).
/// G comes from the real Schur form L = Q Theta Q^T, Theta block diagonal
/// with blocks theta_a J (J = [[0, -1], [1, 0]]) and zeros: on the block
/// (a, b) of Y' = Q^T Y Q, ad_Theta = theta_a P - theta_b R with P Y = J Y,
/// R Y = Y J (P^2 = R^2 = -1, commuting), so g(ad) is
///     Y'_ab -> gr(theta_a + theta_b) (Y'_ab + J Y'_ab J)/2 + gr(theta_a - theta_b) (Y'_ab - J Y'_ab J)/2,
/// gr(y) = g(i y) = (y/2) cot(y/2), and gr(theta) (or 1) where a block is
/// 1 x 1. Hence G_mk = <W_m, g(ad)(W_k)>_F with W_k = Q^T E_k Q: no matrix
/// function of a d x d matrix, and exact to rounding at any angle short of
/// the cut locus (where gr blows up with the log). Double only (a Schur
/// form); false if the Schur iteration fails. The same matrices as the
/// derivatives of the scalar-generic log on ceres::Jet (tested to 1e-12).
inline bool log_increment_jacobians(const Mat& L, Mat* DA, Mat* DB) {
  const int n = static_cast<int>(L.rows());
  const int d = n * (n - 1) / 2;
  constexpr double kInvSqrt2 = 0.70710678118654752440084436210484903928;
  Eigen::RealSchur<Mat> schur(L);
  if (schur.info() != Eigen::Success) return false;
  const Mat& Q = schur.matrixU();
  const Mat& T = schur.matrixT();
  // Blocks of Theta: start index, size, angle.
  std::vector<int> block_of(n), start, size;
  std::vector<double> angle;
  for (int i = 0; i < n;) {
    const bool pair = i + 1 < n && T(i + 1, i) != 0.0;
    start.push_back(i);
    size.push_back(pair ? 2 : 1);
    angle.push_back(pair ? 0.5 * (T(i + 1, i) - T(i, i + 1)) : 0.0);
    block_of[i] = static_cast<int>(start.size()) - 1;
    if (pair) block_of[i + 1] = block_of[i];
    i += pair ? 2 : 1;
  }
  auto gr = [](double y) { return 1.0 - y * y * numerics::one_minus_half_cot_half_over_sq(y * y); };
  const int nb = static_cast<int>(start.size());
  // Per block pair: the weights of Y and of J Y J.
  Mat wy(nb, nb), wj(nb, nb);
  for (int a = 0; a < nb; ++a)
    for (int b = 0; b < nb; ++b) {
      if (size[a] == 2 && size[b] == 2) {
        const double gs = gr(angle[a] + angle[b]), gd = gr(angle[a] - angle[b]);
        wy(a, b) = 0.5 * (gs + gd);
        wj(a, b) = 0.5 * (gs - gd);
      } else {
        wy(a, b) = gr(angle[a] + angle[b]);  // one angle is zero
        wj(a, b) = 0.0;
      }
    }
  // W_k = Q^T E_k Q, k = (i, j): (q_j q_i^T - q_i q_j^T) / sqrt 2 with q_i the
  // i-th row of Q; V holds them flattened, GV their images under g(ad).
  Mat V(n * n, d), GV(n * n, d);
  int k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j, ++k) {
      Eigen::Map<Mat> W(V.col(k).data(), n, n), GW(GV.col(k).data(), n, n);
      W = (Q.row(j).transpose() * Q.row(i) - Q.row(i).transpose() * Q.row(j)) * kInvSqrt2;
      for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c) {
          const int a = block_of[r], b = block_of[c];
          double jyj = 0.0;
          if (wj(a, b) != 0.0) {
            // (J Y J)_rc on the 2 x 2 block: J Y J = [[-y11, y10], [y01, -y00]].
            const int r0 = start[a], c0 = start[b], ro = r - r0, co = c - c0;
            jyj = (ro == co ? -1.0 : 1.0) * W(r0 + 1 - ro, c0 + 1 - co);
          }
          GW(r, c) = wy(a, b) * W(r, c) + wj(a, b) * jyj;
        }
    }
  const Mat G = V.transpose() * GV;
  // ad_L in the same basis: column k = vee([L, E_k]).
  Mat A(d, d);
  k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j, ++k) {
      Mat E = Mat::Zero(n, n);
      E(j, i) = kInvSqrt2;
      E(i, j) = -kInvSqrt2;
      const Mat C = L * E - E * L;
      int m = 0;
      for (int p = 0; p < n; ++p)
        for (int q = p + 1; q < n; ++q) A(m++, k) = (C(q, p) - C(p, q)) * kInvSqrt2;
    }
  *DB = G + 0.5 * A;
  *DA = 0.5 * A - G;
  return true;
}

}  // namespace so
}  // namespace riembez
