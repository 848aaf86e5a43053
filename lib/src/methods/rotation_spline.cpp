// rotation-spline: the C2 attitude spline of scipy.spatial.transform.
// RotationSpline (scipy/spatial/transform/_rotation_spline.py, after N.
// Mayorov's note "Smooth Attitude Interpolation", linked from its docstring),
// written from the algorithm, for arbitrary strictly increasing times. SO(3)
// only.
//
// The curve. On [t_i, t_{i+1}], h_i = t_{i+1} - t_i,
//   R(t) = R_i exp(hat(theta_i(tau))),  tau = t - t_i,
// theta_i a cubic vector polynomial with theta_i(0) = 0 and theta_i(h_i) =
// r_i = log(R_i^T R_{i+1}) (principal rotation vector), so R interpolates.
// The body angular rate (R^T R' = hat(w)) is w = J_r(theta) theta', J_r the
// right Jacobian of exp, and theta' = A(theta) w with A = J_r^{-1}. Hermite
// data theta_i'(0) = w_i (J_r(0) = I) and theta_i'(h_i) = A(r_i) w_{i+1}
// make w continuous for any knot rates w_0..w_N.
//
// C2. The body angular acceleration is w' = J_r(theta) theta'' + q(theta,
// theta') with q the quadratic term (d/dt J_r(theta)) theta'
// (angular_acceleration_quadratic_term). Equal accelerations at knot j,
// with the Hermite second derivatives theta''(0) = 6r/h^2 - 4w_i/h - 2v_i/h
// and theta''(h) = -6r/h^2 + 2w_i/h + 4v_i/h (v_i = A(r_i) w_{i+1}), and
// J_r(r) A(r) = I, J_r(r) r = r, give for j = 1..N-1
//   2 J_r(r_{j-1})/h_{j-1} w_{j-1} + 4 (1/h_{j-1} + 1/h_j) w_j + 2 A(r_j)/h_j w_{j+1}
//     = 6 (r_{j-1}/h_{j-1}^2 + r_j/h_j^2) - q(r_{j-1}, A(r_{j-1}) w_j),
// block tridiagonal in w with 3x3 blocks; the right side depends on w_j only
// through q. scipy's choices, kept here so that the curves agree:
//  - Ends clamped to the chord rates w_0 = r_0/h_0, w_N = r_{N-1}/h_{N-1}.
//  - Fixed point: start from w_j = r_{j-1}/h_{j-1} (the chord rate of the
//    segment ending at knot j), evaluate q with the current w, solve the
//    linear system, repeat; stop when EVERY component of the change
//    satisfies |w_new - w| < 1e-9 (1 + |w_new|) (absolute-plus-relative, not
//    a norm), or after 10 solves, whichever comes first. scipy then uses the
//    last solve silently, converged or not; we record which (iterations(),
//    converged(); the method's status and notes say it). The last solve's
//    right side used the previous w, so C2 holds to the size of that change.
//    The rate of this fixed point degrades with the angle between samples:
//    for steps up to ~1 rad it needs 6-9 solves, for Haar-random data (steps
//    near pi) 25-40, so scipy's cap leaves C2 defects of 1e-3 relative there.
//    The option max_iterations raises the cap.
//  - N = 1 (two rotations): no system; the curve is the geodesic.
// scipy's small-angle series for the q coefficient (t - ... )/t^5 has
// 1/12604 where the Maclaurin coefficient is 1/1260 (a typo); it only acts
// for |theta| < 1e-4, where its effect is below 1e-27, so it does not show.
//
// Solver. The matrix does not change between iterations: factor it once
// (block LU, O(N)) and re-solve. No pivoting is needed: |J_r(r)|_2 =
// max(1, |sinc(|r|/2)|) = 1 and |A(r)|_2 = 1/sinc(|r|/2) <= pi/2 for |r| <= pi,
// so each block row has |L_j| + |U_j| <= 2/h_{j-1} + pi/h_j < 4/h_{j-1} + 4/h_j,
// the diagonal: strict block diagonal dominance, under which block Gaussian
// elimination is stable and every pivot block S_j is invertible (and well
// conditioned, so its explicit 3x3 inverse is as good as an LU solve).
//
// Speed (issue 6: N = 2 * 10^4 in a few ms, N = 10^6 within 1 GiB). All per
// knot work is fixed-size (Vector3d, Matrix3d, quaternions), nothing is
// allocated per point:
//  - inputs checked by the manifold's check_point (3x3 fixed-size for SO(3),
//    tolerance 1e-9), once: the method skips the constructor's check
//    (RotationSplineSettings::check_rotations) since Method::solve did it;
//  - r_i from unit quaternions (Shepperd, as scipy does): q_i* q_{i+1} with
//    w >= 0, then 2 atan2(|v|, w) v/|v|; its |v| and w are sin and cos of
//    |r_i|/2, which give every coefficient of J_r, A and q without another
//    trigonometric call (rotvec_coefficients). Each segment's coefficients
//    are computed once: r_i does not change between iterations;
//  - the factorisation stores per row P_j = S_j^{-1}, M_j = P_j L_j and
//    C_j = P_j U_j, so a solve is y_j = P_j rhs_j - M_j y_{j-1} forward and
//    w_j = y_j - C_j w_{j+1} backward: mat-vecs only; the right side is
//    formed inside the forward sweep and the stopping rule is checked inside
//    the backward sweep;
//  - the curve keeps per knot a time, a unit quaternion and a rate, per
//    segment the three cubic coefficients (136 bytes per point).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/LU>

#include "riembez/core/error.hpp"
#include "riembez/core/interrupt.hpp"
#include "riembez/geometry/so3_kernels.hpp"
#include "riembez/methods/so3_methods.hpp"

namespace riembez {
namespace so3 {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// The right Jacobian J_r and its inverse A = J_r^{-1} are the group's
// (so_n.hpp: so::So3ExpJacobians, with numerics.hpp's series thresholds);
// only the quadratic term of the angular acceleration is the spline's own.

namespace {

/// The Maclaurin coefficients (in t^2, numerics::kSeriesTerms of them) of
/// g1 and g2, tabulated once: the solver evaluates them per segment.
///   g1 = sum_{n>=1} (-1)^(n+1) 2n t^(2n-2)/(2n+2)!, g2 = sum_{n>=1} (-1)^n 2n t^(2n-2)/(2n+3)!.
struct SeriesTables {
  double g1[numerics::kSeriesTerms], g2[numerics::kSeriesTerms];
  SeriesTables() {
    for (int k = 0; k < numerics::kSeriesTerms; ++k) {
      g1[k] = (k % 2 ? -1.0 : 1.0) * 2.0 * (k + 1) * numerics::detail::inv_factorial(2 * k + 4);
      g2[k] = (k % 2 ? 1.0 : -1.0) * 2.0 * (k + 1) * numerics::detail::inv_factorial(2 * k + 5);
    }
  }
};

const SeriesTables& series_tables() {
  static const SeriesTables tables;
  return tables;
}

inline double horner(const double* c, double x) {
  double acc = c[numerics::kSeriesTerms - 1];
  for (int k = numerics::kSeriesTerms - 2; k >= 0; --k) acc = acc * x + c[k];
  return acc;
}

}  // namespace

RotvecCoefficients rotvec_coefficients(const Vector3d& theta, double sin_half, double cos_half) {
  // J_r = I - a(t) W + b(t) W^2, a = (1 - cos t)/t^2, b = (t - sin t)/t^3,
  // t = |theta|, t' = theta.theta'/t. With c = theta x theta' ([theta']theta' = 0):
  //   (d/dt J_r) theta' = (theta.theta') (g1 c + g2 theta x c) + b theta' x c,
  //   g1 = -a'(t)/t = (2(1 - cos t) - t sin t)/t^4,
  //   g2 =  b'(t)/t = (3 sin t - t cos t - 2t)/t^5.
  // Series (from those of a and b) below numerics' threshold t^2 = 1 with its
  // kSeriesTerms terms; above, the numerators are >= 1/12 resp. 1/60 of t^4,
  // t^5: no cancellation. On the closed-form side sin t = 2 s c and
  // 1 - cos t = 2 s^2 (s, c = sin, cos of t/2).
  RotvecCoefficients out(theta, sin_half, cos_half);
  const double t2 = theta.squaredNorm();
  if (t2 < numerics::kSeriesThresholdSq) {
    const SeriesTables& T = series_tables();
    out.g1 = horner(T.g1, t2);
    out.g2 = horner(T.g2, t2);
  } else {
    const double s = sin_half, c = cos_half;
    const double t = std::sqrt(t2), sin_t = 2.0 * s * c, one_minus_cos = 2.0 * s * s;
    out.g1 = (2.0 * one_minus_cos - t * sin_t) / (t2 * t2);
    // 3 sin t - t cos t - 2t = 3 sin t + t (1 - cos t) - 3t.
    out.g2 = (3.0 * sin_t + t * one_minus_cos - 3.0 * t) / (t2 * t2 * t);
  }
  return out;
}

Vector3d angular_acceleration_quadratic_term(const RotvecCoefficients& c, const Vector3d& theta_dot) {
  const Vector3d& theta = c.w;
  const Vector3d cp = theta.cross(theta_dot);
  return theta.dot(theta_dot) * (c.g1 * cp + c.g2 * theta.cross(cp)) + c.b * theta_dot.cross(cp);
}

Vector3d angular_acceleration_quadratic_term(const Vector3d& theta, const Vector3d& theta_dot) {
  const double half = 0.5 * theta.norm();
  return angular_acceleration_quadratic_term(rotvec_coefficients(theta, std::sin(half), std::cos(half)), theta_dot);
}

Vector3d rotation_vector_between(const quat::Quaternion<double>& p, const quat::Quaternion<double>& q,
                                 double* sin_half, double* cos_half) {
  quat::Quaternion<double> d = conj(p) * q;  // R_p^T R_q
  if (d.w < 0.0) d = -d;
  const Vector3d v = d.vec();
  const double s = v.norm();
  // Half the angle: atan2 is well-conditioned at every angle (no asin near
  // pi/2, no acos near 0). pi - angle = 2 atan2(w, s).
  const double half = std::atan2(s, d.w);
  if (so::kPi - 2.0 * half < so::kCutLocusAngleTol) so::throw_cut_locus(2.0 * half, quat::to_rotation(d));
  if (sin_half != nullptr) *sin_half = s;
  if (cos_half != nullptr) *cos_half = d.w;
  // s = 0: v = 0 and the factor does not matter (w = 1 then).
  return s > 0.0 ? Vector3d(v * (2.0 * half / s)) : Vector3d(2.0 * v);
}

namespace {

/// One block row j of the factored block-tridiagonal system (unknown w_j at
/// index j - 1): P = S_j^{-1} (S_j the pivot block), M = P L_j, C = P U_j
/// (zero where L_j or U_j is absent), b0 the constant part of the right side.
struct FactoredRow {
  Matrix3d P, M, C;
  Vector3d b0;
};

}  // namespace

RotationSplineCurve::RotationSplineCurve(std::vector<double> times, const std::vector<Mat>& rotations,
                                         const RotationSplineSettings& settings)
    : manifold_(make_special_orthogonal(3)), times_(std::move(times)) {
  const int N = static_cast<int>(times_.size()) - 1;
  if (times_.size() != rotations.size()) {
    std::ostringstream os;
    os << "rotation spline: " << times_.size() << " times but " << rotations.size() << " rotations";
    throw MethodError(os.str());
  }
  if (N < 1) throw MethodError("rotation spline: need at least 2 rotations");
  if (settings.max_iterations < 1 || !(settings.tolerance >= 0.0))
    throw MethodError("rotation spline: need max_iterations >= 1 and tolerance >= 0");
  quat4_.resize(4 * static_cast<std::size_t>(N + 1));
  for (int i = 0; i <= N; ++i) {
    if (!std::isfinite(times_[i])) throw MethodError("rotation spline: time " + std::to_string(i) + " is not finite");
    if (i > 0 && !(times_[i] > times_[i - 1])) {
      std::ostringstream os;
      os.precision(17);
      os << "rotation spline: times must be strictly increasing, got t_" << i - 1 << " = " << times_[i - 1]
         << " and t_" << i << " = " << times_[i];
      throw MethodError(os.str());
    }
    if (settings.check_rotations) {
      const std::string why = manifold_->check_point(rotations[i], 1e-9);
      if (!why.empty())
        throw MethodError("rotation spline: rotation " + std::to_string(i) + " is not in SO(3): " + why);
    }
    const quat::Quaternion<double> q = quat::from_rotation(rotations[i]);
    const std::size_t at = 4 * static_cast<std::size_t>(i);
    quat4_[at] = q.w, quat4_[at + 1] = q.x, quat4_[at + 2] = q.y, quat4_[at + 3] = q.z;
  }

  // Per segment: h_i, r_i and the coefficients of J_r(r_i), A(r_i), q(r_i, .).
  std::vector<double> h(N);
  std::vector<Vector3d> r(N);
  std::vector<RotvecCoefficients> coef;
  coef.reserve(N);
  for (int i = 0; i < N; ++i) {
    h[i] = times_[i + 1] - times_[i];
    double s = 0.0, c = 1.0;
    try {
      r[i] = rotation_vector_between(knot_quaternion(i), knot_quaternion(i + 1), &s, &c);
    } catch (const CutLocusError& e) {
      std::ostringstream os;
      os << "rotation spline: rotations " << i << " and " << i + 1 << " are a rotation by pi apart: " << e.what();
      throw CutLocusError(os.str(), rotations[i], rotations[i + 1]);
    }
    coef.push_back(rotvec_coefficients(r[i], s, c));
  }

  rates_.assign(N + 1, Vector3d::Zero());
  rates_[0] = r[0] / h[0];
  rates_[N] = r[N - 1] / h[N - 1];

  if (N >= 2) {
    // Unknowns w_1..w_{N-1}, row j at index j - 1. Row j:
    //   L_j w_{j-1} + d_j w_j + U_j w_{j+1} = b0_j - q(r_{j-1}, A(r_{j-1}) w_j),
    // L_j = 2/h_{j-1} J_r(r_{j-1}), U_j = 2/h_j A(r_j), d_j = 4 (1/h_{j-1} + 1/h_j).
    // Block Thomas: S_1 = d_1 I, S_j = d_j I - L_j C_{j-1}, C_j = S_j^{-1} U_j.
    const int m = N - 1;
    std::vector<FactoredRow> rows(m);
    Matrix3d C_prev = Matrix3d::Zero();
    for (int j = 1; j <= N - 1; ++j) {
      FactoredRow& row = rows[j - 1];
      const double d = 4.0 * (1.0 / h[j - 1] + 1.0 / h[j]);
      row.b0 = 6.0 * (r[j - 1] / (h[j - 1] * h[j - 1]) + r[j] / (h[j] * h[j]));
      Matrix3d S = d * Matrix3d::Identity();
      Matrix3d L;
      if (j > 1) {
        L = (2.0 / h[j - 1]) * coef[j - 1].right_jacobian();
        S -= L * C_prev;
      } else {
        row.b0 -= (2.0 / h[0]) * coef[0].right_jacobian_times(rates_[0]);  // w_0 known (clamped)
      }
      row.P = S.inverse();
      if (j > 1) {
        row.M.noalias() = row.P * L;
      } else {
        row.M.setZero();
      }
      if (j < N - 1) {
        row.C.noalias() = row.P * ((2.0 / h[j]) * coef[j].right_jacobian_inverse());
      } else {
        row.C.setZero();
        row.b0 -= (2.0 / h[j]) * coef[j].right_jacobian_inverse_times(rates_[N]);  // w_N known (clamped)
      }
      C_prev = row.C;
    }

    for (int j = 1; j <= N - 1; ++j) rates_[j] = r[j - 1] / h[j - 1];  // scipy's starting guess
    converged_ = false;
    std::vector<Vector3d> y(m);
    const double tol = settings.tolerance;
    for (int it = 1; it <= settings.max_iterations; ++it) {
      interruption_point();
      // Forward sweep, forming the right side from the current rates.
      Vector3d y_prev = Vector3d::Zero();
      for (int j = 1; j <= N - 1; ++j) {
        const FactoredRow& row = rows[j - 1];
        const Vector3d rhs =
            row.b0 -
            angular_acceleration_quadratic_term(coef[j - 1], coef[j - 1].right_jacobian_inverse_times(rates_[j]));
        y_prev = row.P * rhs - row.M * y_prev;
        y[j - 1] = y_prev;
      }
      // Backward sweep, checking the stopping rule and updating the rates.
      bool all_below = true;
      double change = 0.0;
      Vector3d next = Vector3d::Zero();
      for (int j = N - 1; j >= 1; --j) {
        next = y[j - 1] - rows[j - 1].C * next;
        for (int c = 0; c < 3; ++c) {
          const double delta = std::abs(next(c) - rates_[j](c));
          const double scale = 1.0 + std::abs(next(c));
          if (!(delta < tol * scale)) all_below = false;
          change = std::max(change, delta / scale);
        }
        rates_[j] = next;
      }
      iterations_ = it;
      last_change_ = change;
      if (all_below) {
        converged_ = true;
        break;
      }
    }
  }

  // Hermite cubic per segment: theta(0) = 0, theta(h) = r, theta'(0) = w_i,
  // theta'(h) = v_i = A(r_i) w_{i+1}.
  c1_.resize(N);
  c2_.resize(N);
  c3_.resize(N);
  for (int i = 0; i < N; ++i) {
    const Vector3d v = coef[i].right_jacobian_inverse_times(rates_[i + 1]);
    c1_[i] = rates_[i];
    c2_[i] = (3.0 * r[i] - 2.0 * h[i] * rates_[i] - h[i] * v) / (h[i] * h[i]);
    c3_[i] = (-2.0 * r[i] + h[i] * rates_[i] + h[i] * v) / (h[i] * h[i] * h[i]);
  }
}

Eigen::Vector3d RotationSplineCurve::segment_rotvec(int i, double tau) const {
  if (i < 0 || i >= static_cast<int>(c1_.size())) throw MethodError("rotation spline: no segment " + std::to_string(i));
  return ((c3_[i] * tau + c2_[i]) * tau + c1_[i]) * tau;
}

Mat RotationSplineCurve::evaluate(double t) const {
  Mat out(3, 3);
  evaluate_batch(&t, 1, out.data());
  return out;
}

void RotationSplineCurve::evaluate_batch(const double* ts, std::size_t m, double* out) const {
  batch(ts, m, 0, Side::Right, out, nullptr, nullptr);
}

void RotationSplineCurve::jet_batch(const double* ts, std::size_t m, int order, Side side, double* value,
                                    double* velocity, double* acceleration) const {
  batch(ts, m, order, side, value, velocity, acceleration);
}

void RotationSplineCurve::batch(const double* ts, std::size_t m, int order, Side side, double* value,
                                double* velocity, double* acceleration) const {
  constexpr std::size_t kChunk = 256;
  const int S = static_cast<int>(times_.size()) - 1;
  const std::size_t per = order == 0 ? 3 : 9;  // theta, or theta, theta', theta''
  // A time farther than locate_piece's tolerance from both ends of the
  // current segment is inside it, with no snapping: no lookup needed.
  const double tol = knots::piece_tolerance(times_.front(), times_.back());
  std::int32_t seg[kChunk];
  double theta[9 * kChunk];
  unsigned char bad[kChunk];
  int i = 0;
  for (std::size_t c0 = 0; c0 < m; c0 += kChunk) {
    const std::size_t n = std::min(kChunk, m - c0);
    for (std::size_t k = 0; k < n; ++k) {
      const double t = ts[c0 + k];
      double tau;
      if (t > times_[static_cast<std::size_t>(i)] + tol && t < times_[static_cast<std::size_t>(i) + 1] - tol) {
        tau = t - times_[static_cast<std::size_t>(i)];
      } else {
        const auto located = knots::locate_piece(times_, t, side);
        i = located.first;
        tau = located.second;
      }
      const std::size_t si = static_cast<std::size_t>(std::min(i, S - 1));
      seg[k] = static_cast<std::int32_t>(si);
      double* th = theta + per * k;
      for (int c = 0; c < 3; ++c) {
        const double a1 = c1_[si](c), a2 = c2_[si](c), a3 = c3_[si](c);
        th[c] = ((a3 * tau + a2) * tau + a1) * tau;
        if (order == 0) continue;
        th[3 + c] = (3.0 * a3 * tau + 2.0 * a2) * tau + a1;
        th[6 + c] = 6.0 * a3 * tau + 2.0 * a2;
      }
    }
    const std::size_t nbad =
        order == 0 ? so3k::rotvec(quat4_.data(), seg, theta, n, value + 9 * c0, bad)
                   : so3k::rotvec_jets(quat4_.data(), seg, theta, n, order, value + 9 * c0,
                                       velocity + 9 * c0, order >= 2 ? acceleration + 9 * c0 : nullptr, bad);
    if (nbad == 0) continue;
    for (std::size_t k = 0; k < n; ++k) {
      if (!bad[k]) continue;  // |theta| > 4: the closed form (the kernel's series stop at 4)
      if (order == 0) {
        const Vector3d th(theta[3 * k], theta[3 * k + 1], theta[3 * k + 2]);
        const Mat R =
            quat::to_rotation(knot_quaternion(static_cast<std::size_t>(seg[k])) * quat::exp_pure(Vector3d(0.5 * th)));
        std::copy(R.data(), R.data() + 9, value + 9 * (c0 + k));
        continue;
      }
      store_jet(jet(ts[c0 + k], side), c0 + k, order, value, velocity, acceleration);
    }
  }
}

MatT2 RotationSplineCurve::evaluate_t2(const Taylor2& t, Side side) const {
  const int i = knots::locate_piece(times_, t.v, side).first;
  const Taylor2 tau = t - Taylor2(times_[i]);
  quat::Vec3<Taylor2> half;
  for (int c = 0; c < 3; ++c)
    half(c) = ((Taylor2(c3_[i](c)) * tau + Taylor2(c2_[i](c))) * tau + Taylor2(c1_[i](c))) * tau * Taylor2(0.5);
  return quat::to_rotation(knot_quaternion(static_cast<std::size_t>(i)).cast<Taylor2>() * quat::exp_pure(half));
}

Eigen::Vector3d RotationSplineCurve::angular_rate(double t, Side side) const {
  const CurveJet j = jet(t, side);
  return so::vee3(Mat(j.value.transpose() * j.velocity));
}

Eigen::Vector3d RotationSplineCurve::angular_acceleration(double t, Side side) const {
  const CurveJet j = jet(t, side);
  return so::vee3(Mat(j.value.transpose() * j.acceleration));
}

}  // namespace so3

namespace {

class RotationSplineMethod : public Method {
 public:
  std::string name() const override { return "rotation-spline"; }
  std::string description() const override {
    return "scipy RotationSpline: rotation vector cubic per interval, body rates solved for C2 (block-tridiagonal, "
           "fixed point, at most max_iterations = 10 solves, tolerance 1e-9), ends clamped to the chord rates; "
           "SO(3) only";
  }
  int min_N() const override { return 1; }
  std::vector<std::string> option_keys() const override { return {"max_iterations", "tolerance"}; }
  void check_manifold(const Manifold& M) const override { so3::require_so3(M, name()); }
  bool nonuniform_times() const override { return true; }

 protected:
  Solution build(const InterpolationProblem& p) const override {
    so3::RotationSplineSettings settings;
    settings.check_rotations = false;  // Method::solve has checked every point with check_point(1e-9)
    settings.max_iterations = p.options.get_int("max_iterations", settings.max_iterations);
    settings.tolerance = p.options.get_double("tolerance", settings.tolerance);
    if (settings.max_iterations < 1)
      throw InputError("option 'max_iterations'", "must be >= 1, got " + std::to_string(settings.max_iterations));
    if (!(settings.tolerance >= 0.0)) throw InputError("option 'tolerance'", "must be >= 0");
    auto curve = std::make_shared<so3::RotationSplineCurve>(p.knot_times(), p.points, settings);
    Solution s;
    s.extra["iterations"] = curve->iterations();
    s.extra["converged"] = curve->converged() ? 1.0 : 0.0;
    s.extra["fixed_point_change"] = curve->last_relative_change();
    std::ostringstream os;
    if (p.N() == 1) {
      os << "two rotations: the geodesic (no rate system)";
    } else if (curve->converged()) {
      os << "rate fixed point converged in " << curve->iterations() << " solves";
    } else {
      s.status = "not_converged";
      os << "rate fixed point NOT converged after " << curve->iterations()
         << " solves (scipy's cap; raise option max_iterations): last relative change "
         << curve->last_relative_change() << ", so the curve is C2 only to about that";
    }
    s.notes.push_back(os.str());
    s.notes.push_back("ends clamped to the chord rates w_0 = r_0/h_0, w_N = r_{N-1}/h_{N-1} (scipy)");
    s.curve = std::move(curve);
    return s;
  }
};

}  // namespace

std::unique_ptr<Method> make_rotation_spline() { return std::make_unique<RotationSplineMethod>(); }

}  // namespace riembez
