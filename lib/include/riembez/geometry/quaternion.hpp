#pragma once
// Unit quaternions for SO(3): the SO(3)-only methods (shoemake, squad,
// rotation-spline) and the SO(3) path of BezierSpline take rotation matrices
// at their interfaces and work on quaternions inside.
//
// Conventions.
//  - q = (w, x, y, z) = w + x i + y j + z k, Hamilton product; q acts on
//    vectors by v -> q v q*, so to_rotation(p * q) = to_rotation(p) *
//    to_rotation(q) and to_rotation(conj(p) * q) = R_p^T R_q.
//  - q and -q give the same rotation (S^3 -> SO(3) is a double cover). The
//    covering map is a local isometry up to a factor 2: the rotation angle is
//    twice the S^3 angle, and log(q) = (theta/2) * axis is half the rotation
//    vector. A geodesic on S^3 between p and q with p.q > 0 (S^3 angle below
//    pi/2) maps onto the principal SO(3) geodesic between their rotations
//    (angle below pi).
//  - slerp(p, q, u) = p exp(u log(p* q)) is Shoemake's (1985) slerp
//    sin((1-u) W)/sin W p + sin(u W)/sin W q, cos W = p.q, WITHOUT a sign
//    flip: for p.q < 0 (W > pi/2) its rotations turn the long way round, by
//    2W > pi, as the formula does. The methods make consecutive keys have
//    positive dot products instead (align_signs), so that every slerp
//    between keys is the principal SO(3) geodesic.
//
// Everything is scalar-generic (double, Taylor2, ceres::Jet): the curves
// evaluate the same formula on Taylor2 times to get exact jets. The branches
// are taken on values and each branch is smooth; there is no sqrt of a
// quantity that vanishes at the identity (STYLE lesson 2).
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "riembez/core/taylor2.hpp"
#include "riembez/geometry/numerics.hpp"
#include "riembez/geometry/so_n.hpp"

namespace riembez::quat {

template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;

template <typename S>
struct Quaternion {
  S w{1.0}, x{0.0}, y{0.0}, z{0.0};

  Quaternion() = default;
  Quaternion(const S& w_, const S& x_, const S& y_, const S& z_) : w(w_), x(x_), y(y_), z(z_) {}
  /// The pure quaternion (0, v).
  static Quaternion pure(const Vec3<S>& v) { return {S(0.0), v(0), v(1), v(2)}; }

  Vec3<S> vec() const { return Vec3<S>(x, y, z); }
  /// The same quaternion with another scalar type (constants for Taylor2).
  template <typename T>
  Quaternion<T> cast() const {
    return {T(w), T(x), T(y), T(z)};
  }
};

template <typename S>
Quaternion<S> operator*(const Quaternion<S>& a, const Quaternion<S>& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
template <typename S>
Quaternion<S> operator+(const Quaternion<S>& a, const Quaternion<S>& b) {
  return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
}
template <typename S>
Quaternion<S> operator-(const Quaternion<S>& a, const Quaternion<S>& b) {
  return {a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z};
}
template <typename S>
Quaternion<S> operator-(const Quaternion<S>& a) {
  return {-a.w, -a.x, -a.y, -a.z};
}
template <typename S>
Quaternion<S> operator*(const S& s, const Quaternion<S>& a) {
  return {s * a.w, s * a.x, s * a.y, s * a.z};
}

template <typename S>
Quaternion<S> conj(const Quaternion<S>& a) {
  return {a.w, -a.x, -a.y, -a.z};
}
template <typename S>
S dot(const Quaternion<S>& a, const Quaternion<S>& b) {
  return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}
template <typename S>
Quaternion<S> normalized(const Quaternion<S>& a) {
  using std::sqrt;
  return (S(1.0) / sqrt(dot(a, a))) * a;
}

/// exp of the pure quaternion (0, v): (cos|v|, sin|v|/|v| v), smooth at v = 0.
template <typename S>
Quaternion<S> exp_pure(const Vec3<S>& v) {
  const S a2 = v.squaredNorm();
  const Vec3<S> u = v * numerics::sinc_sq(a2);
  return {numerics::cos_sq(a2), u(0), u(1), u(2)};
}

/// Principal log of a unit quaternion: the vector part of log(q), i.e.
/// (alpha) * axis with alpha = atan2(|v|, w) in [0, pi] (half the rotation
/// angle when w >= 0). For w > 0 and |v|^2 <= 1/4 (alpha <= 30 degrees) it is
/// v * asin(|v|)/|v| by the series of numerics::asin_over_arg_sq, smooth at
/// the identity; otherwise |v| >= 1/2 or w <= 0 and the closed form atan2
/// divides by nothing small. q = -1 (|v| = 0, w < 0) has no unique log:
/// CutLocusError (an S^3 antipode; never reached from aligned keys).
template <typename S>
Vec3<S> log_unit(const Quaternion<S>& q) {
  using std::atan2;
  using std::sqrt;
  const Vec3<S> v = q.vec();
  const S s2 = v.squaredNorm();
  if (value_of(q.w) > 0.0 && value_of(s2) <= 0.25) return v * numerics::asin_over_arg_sq(s2);
  if (value_of(s2) < 1e-30)
    throw CutLocusError("quaternion log: q = -1 has no unique logarithm (antipodal quaternions)",
                        Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(3, 3));
  const S s = sqrt(s2);
  return v * (atan2(s, q.w) / s);
}

/// Shoemake's slerp p exp(u log(p* q)) (no sign flip: see the header comment).
template <typename S>
Quaternion<S> slerp(const Quaternion<S>& p, const Quaternion<S>& q, const S& u) {
  const Vec3<S> l = log_unit(Quaternion<S>(conj(p) * q));
  return p * exp_pure(Vec3<S>(l * u));
}

/// Shoemake (1985): Double(p, q) = 2 (p.q) q - p, the reflection of p through
/// q on S^3 (the geodesic symmetry at q).
template <typename S>
Quaternion<S> double_q(const Quaternion<S>& p, const Quaternion<S>& q) {
  return S(2.0) * dot(p, q) * q - p;
}

/// Shoemake (1985): Bisect(p, q) = (p + q)/|p + q|, the midpoint of the S^3
/// arc (the short one if p.q > 0). Undefined for q = -p (MethodError).
Quaternion<double> bisect(const Quaternion<double>& p, const Quaternion<double>& q);

/// The rotation matrix of a unit quaternion (v -> q v q*).
template <typename S>
MatX<S> to_rotation(const Quaternion<S>& q) {
  const S ww = q.w * q.w, xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const S xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z, wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  MatX<S> R(3, 3);
  R << ww + xx - yy - zz, S(2.0) * (xy - wz), S(2.0) * (xz + wy),  //
      S(2.0) * (xy + wz), ww - xx + yy - zz, S(2.0) * (yz - wx),   //
      S(2.0) * (xz - wy), S(2.0) * (yz + wx), ww - xx - yy + zz;
  return R;
}

/// The unit quaternion of a rotation matrix, with w >= 0 (Shepperd's method:
/// the largest of 4w^2, 4x^2, 4y^2, 4z^2 is taken from the diagonal, the
/// others from off-diagonal sums, so nothing is divided by a small number).
Quaternion<double> from_rotation(const Mat& R);

/// Flips q_k -> -q_k (k = 1..) so that q_{k-1}.q_k >= 0: then the slerp
/// between consecutive keys is the short arc, i.e. the principal SO(3)
/// geodesic between the data rotations. Throws CutLocusError when a
/// consecutive pair is (within so::kCutLocusAngleTol of) a rotation by pi
/// apart (q_{k-1}.q_k ~ 0): no sign choice can make the path unique there.
std::vector<Quaternion<double>> align_signs(const std::vector<Quaternion<double>>& q);

/// Quaternions of rotation matrices, sign-aligned (from_rotation + align_signs).
std::vector<Quaternion<double>> aligned_quaternions(const std::vector<Mat>& rotations);

/// Slerp de Casteljau on S^3 (Shoemake 1985): repeated slerps, any degree.
template <typename S>
Quaternion<S> de_casteljau(std::vector<Quaternion<S>> level, const S& u) {
  for (std::size_t k = level.size() - 1; k >= 1; --k)
    for (std::size_t j = 0; j < k; ++j) level[j] = slerp(level[j], level[j + 1], u);
  return level[0];
}

}  // namespace riembez::quat
