#pragma once
// The SO(3)-only methods of DESIGN.md's table, and their cores for direct
// use (non-uniform times, quaternion control points):
//
//   shoemake         Shoemake 1985 slerp-Bezier, Bisect/Double control
//                    points a third of the way along (shoemake.cpp). C1;
//                    on non-uniform times the three-point (Bessel)
//                    tangent, C1 in physical time.
//   squad            Shoemake 1987 spherical quadrangle interpolation
//                    (squad.cpp). C1; on non-uniform times the inner
//                    points that make it C1 in physical time.
//   rotation-spline  the cubic-in-rotation-vector spline with solved angular
//                    rates of scipy.spatial.transform.RotationSpline
//                    (rotation_spline.cpp). C2 once its fixed point has
//                    converged.
//
// All three take rotation matrices and give rotation matrices, on uniform
// or any strictly increasing times; n != 3 is a MethodError ("shoemake
// works on SO(3) only, got SO(4)"). The lead registers the factories in
// lib/src/methods/registry.cpp.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "riembez/curves/curve.hpp"
#include "riembez/curves/knots.hpp"
#include "riembez/methods/builtin.hpp"  // the factories
#include "riembez/methods/method.hpp"
#include "riembez/geometry/quaternion.hpp"

namespace riembez {


namespace so3 {

/// Throws MethodError "<method> works on SO(3) only, got <manifold>" unless
/// M is SO(3).
void require_so3(const Manifold& M, const std::string& method);

/// The quaternion curves of shoemake and squad, on uniform knots t0 + i dt
/// or on any strictly increasing knots: their batches of points and jets go
/// through an SO(3) kernel (so3k::slerp_bezier_jets, squad_jets). A subclass
/// fills the knots (set_knots), per segment i, slot_[i] (its place in the
/// kernel's arrays ctrl_ and half_, or -1: its own scalar path), and runs the
/// kernel in kernel(). Points the kernel marks bad and segments without a
/// slot go to evaluate(t) (order 0) or jet(t, side), the subclass's scalar
/// paths, which must not call the batch.
///
/// Segment i is parametrised by u = (t - t_i)/h_i (h_i = step(i)). On
/// uniform knots the kernel gets du/dt = 1/dt, as it always has; on
/// non-uniform ones it gets du/dt = 1 (derivatives in u) and each point's
/// velocity and covariant acceleration are scaled by 1/h_i and 1/h_i^2
/// (u is affine in t), as BezierSpline does on its non-uniform knots.
class QuaternionKernelCurve : public Taylor2Curve {
 public:
  double t_begin() const override { return knots_.front(); }
  double t_end() const override { return knots_.back(); }
  std::vector<double> breakpoints() const override { return knots_; }
  using Curve::evaluate_batch;
  void evaluate_batch(const double* ts, std::size_t m, double* out) const override;
  void jet_batch(const double* ts, std::size_t m, int order, Side side, double* value, double* velocity,
                 double* acceleration) const override;

 protected:
  /// The kernel on slots seg[0..n) at u[0..n), with du/dt = dudt, the
  /// outputs and bad flags of so3k::slerp_bezier_jets.
  virtual std::size_t kernel(const std::int32_t* seg, const double* u, std::size_t n, double dudt, int order,
                             double* value, double* velocity, double* acceleration, unsigned char* bad) const = 0;

  /// Knots of `segments` segments: t0 + i dt when `times` is empty, else
  /// `times` (segments + 1 strictly increasing values, validated by the
  /// method) with steps h_i = t_{i+1} - t_i.
  void set_knots(double t0, double dt, std::size_t segments, const std::vector<double>& times);
  /// h_i: dt on uniform knots.
  double step(std::size_t i) const { return steps_.empty() ? dt_ : steps_[i]; }

  double dt_ = 1.0;
  std::vector<double> knots_;
  std::vector<double> steps_;  ///< h_0..h_{N-1} on non-uniform knots; empty: uniform (dt_)
  std::vector<double> ctrl_, half_;
  std::vector<std::int32_t> slot_;
};

// ------------------------------------------------------------- shoemake ---

/// Shoemake's (1985) cubic control quaternions, segment i = {q_i, a_i', b_{i+1}', q_{i+1}}
/// for i = 0..N-1, with q the sign-aligned keys, a_n = Bisect(Double(q_{n-1}, q_n), q_{n+1}),
/// b_n = Double(a_n, q_n), a_n' = slerp(q_n, a_n, 1/3), b_n' = slerp(q_n, b_n, 1/3),
/// and the phantom keys q_{-1} = Double(q_1, q_0), q_{N+1} = Double(q_{N-1}, q_N)
/// (so a_0 = q_1 and b_N = q_{N-1}: the end tangents are the end chords).
///
/// `steps` h_0..h_{N-1} (empty: uniform) give the physical-time form, C1 in
/// t (shoemake.cpp): at an interior key with h_{n-1} != h_n the three-point
/// (Bessel) tangent, a_n = Bisect(P-, P+) with P+ = slerp(q_n, q_{n+1},
/// h_{n-1}/h_n), P- = slerp(q_n, Double(q_{n-1}, q_n), h_n/h_{n-1}) (the
/// midpoint along the arc through q_n), and a_n' = slerp(q_n, a_n, 2 h_n /
/// (3 H)), b_n' = slerp(q_n, b_n, 2 h_{n-1} / (3 H)), H = h_{n-1} + h_n; a key
/// with equal steps on both sides and the ends are built as above.
/// half_turn_keys (if given) receives the keys whose midpoint a_n is, to
/// first order, at least pi from q_n on S^3, where slerp's principal log
/// cannot follow it (the tangent there is then not the three-point one).
std::vector<std::vector<quat::Quaternion<double>>> shoemake_control_quaternions(
    const std::vector<Mat>& rotations, const std::vector<double>& steps = {},
    std::vector<int>* half_turn_keys = nullptr);

// ---------------------------------------------------------------- squad ---

/// Shoemake's (1987) inner quaternions s_i = q_i exp(-(log(q_i* q_{i+1}) + log(q_i* q_{i-1}))/4)
/// of the sign-aligned keys; s_0 = q_0 and s_N = q_N (see squad.cpp).
/// `steps` h_0..h_{N-1} (empty: uniform) give the physical-time form:
/// s_i = q_i exp(-(h_i L- + h_{i-1} L+) / (2 (h_{i-1} + h_i))), L+- =
/// log(q_i* q_{i+-1}), the only inner point with which Squad is C1 in t
/// (its key velocity is the chord (L+ - L-)/(h_{i-1} + h_i)); a key with
/// equal steps on both sides gets the uniform formula.
std::vector<quat::Quaternion<double>> squad_inner_quaternions(const std::vector<quat::Quaternion<double>>& q,
                                                              const std::vector<double>& steps = {});

// ------------------------------------------------------ rotation-spline ---

/// scipy's solver parameters (RotationSpline.MAX_ITER and .TOL): at most 10
/// re-solves of the linear system, stop when every component of the change
/// of the interior rates satisfies |delta| < tol (1 + |new rate|).
struct RotationSplineSettings {
  int max_iterations = 10;
  double tolerance = 1e-9;
  /// Check every rotation with the manifold's check_point (tolerance 1e-9).
  /// The method turns it off: Method::solve has made that same check.
  bool check_rotations = true;
};

/// The C2 rotation spline of scipy.spatial.transform.RotationSpline on
/// arbitrary strictly increasing times (rotation_spline.cpp explains the
/// algorithm). On [t_i, t_{i+1}], R(t) = R_i exp(hat(theta_i(t - t_i))) with
/// theta_i a cubic vector polynomial, theta_i(0) = 0, theta_i(h_i) = r_i =
/// log(R_i^T R_{i+1}), theta_i'(0) = w_i and theta_i'(h_i) = A(r_i) w_{i+1},
/// w_i the body angular rate at t_i.
///
/// Storage (O(N), compact: N = 10^6 fits well inside 1 GiB): per knot the
/// time, the unit quaternion of R_i (Shepperd, w >= 0) and the rate w_i; per
/// segment the three vector coefficients of theta_i. evaluate(t) and
/// evaluate_batch are q_i exp(theta_i(tau)/2) as a rotation matrix, by the
/// batch kernel (riembez/geometry/so3_kernels.hpp).
class RotationSplineCurve : public Taylor2Curve {
 public:
  /// times: t_0 < ... < t_N (N >= 1); rotations: N + 1 rotation matrices.
  /// Throws MethodError on bad sizes or times, CutLocusError if consecutive
  /// rotations are a rotation by pi apart.
  RotationSplineCurve(std::vector<double> times, const std::vector<Mat>& rotations,
                      const RotationSplineSettings& settings = {});

  const Manifold& manifold() const override { return *manifold_; }
  double t_begin() const override { return times_.front(); }
  double t_end() const override { return times_.back(); }
  Mat evaluate(double t) const override;
  using Curve::evaluate_batch;
  /// q_i Exp(theta_i(tau)) by so3k::rotvec, four points at a time;
  /// evaluate(t) is this at one time. Increasing times find their segment
  /// by walking forward.
  void evaluate_batch(const double* ts, std::size_t m, double* out) const override;
  /// The same with derivatives (so3k::rotvec_jets on theta and its
  /// derivatives); the Taylor2 jet() where the kernel declines a point.
  void jet_batch(const double* ts, std::size_t m, int order, Side side, double* value, double* velocity,
                 double* acceleration) const override;
  std::vector<double> breakpoints() const override { return times_; }

  /// Body angular rate w(t) (R^T R' = hat(w)) and its derivative, rad per
  /// unit time: scipy's spline(t, 1) and spline(t, 2). From the exact jets.
  Eigen::Vector3d angular_rate(double t, Side side = Side::Right) const;
  Eigen::Vector3d angular_acceleration(double t, Side side = Side::Right) const;

  /// The solved body rates w_0..w_N at the knots (w_0 = r_0/h_0 and
  /// w_N = r_{N-1}/h_{N-1}, the clamped ends).
  const std::vector<Eigen::Vector3d>& knot_rates() const { return rates_; }
  /// theta_i(tau), the rotation vector of segment i (0 <= i < N) at
  /// tau = t - t_i: R(t_i + tau) = R_i exp(hat(theta_i(tau))).
  Eigen::Vector3d segment_rotvec(int i, double tau) const;
  /// Linear solves done (0 for N = 1), whether the stopping rule was met,
  /// and the last max over components of |delta| / (1 + |w|).
  int iterations() const { return iterations_; }
  bool converged() const { return converged_; }
  double last_relative_change() const { return last_change_; }

 protected:
  MatT2 evaluate_t2(const Taylor2& t, Side side) const override;

 private:
  /// evaluate_batch (order 0) and jet_batch.
  void batch(const double* ts, std::size_t m, int order, Side side, double* value, double* velocity,
             double* acceleration) const;

  ManifoldPtr manifold_;
  std::vector<double> times_;
  /// The unit quaternion of R_i (w >= 0) at quat4_[4 i .. 4 i + 3] as (w, x,
  /// y, z): flat, the layout of so3k::rotvec's base.
  std::vector<double> quat4_;
  quat::Quaternion<double> knot_quaternion(std::size_t i) const {
    return {quat4_[4 * i], quat4_[4 * i + 1], quat4_[4 * i + 2], quat4_[4 * i + 3]};
  }
  std::vector<Eigen::Vector3d> rates_;
  // theta_i(tau) = ((c3 tau + c2) tau + c1) tau.
  std::vector<Eigen::Vector3d> c1_, c2_, c3_;
  int iterations_ = 0;
  bool converged_ = true;
  double last_change_ = 0.0;
};

/// The rotation spline's maps between the body angular rate w (R^T R' =
/// hat(w)) and the derivative of the rotation vector are the right Jacobian
/// of exp and its inverse: w = J_r(theta) theta', theta' = J_r^{-1}(theta) w
/// (so::So3ExpJacobians in so_n.hpp). The body
/// angular acceleration is J_r(theta) theta'' plus the part of
/// d/dt (J_r(theta) theta') quadratic in theta', (d/dt J_r(theta)) theta':
/// with W = hat(theta) and c = theta x theta',
///   quadratic term = (theta.theta') (g1 c + g2 theta x c) + b theta' x c.
/// The spline's solver computes the coefficients once per segment (its
/// rotation vectors are fixed), so that each fixed-point iteration is pure
/// arithmetic: the Jacobians at theta (so::So3ExpJacobians) and g1, g2 of
/// the quadratic term.
struct RotvecCoefficients : so::So3ExpJacobians<double> {
  using so::So3ExpJacobians<double>::So3ExpJacobians;
  double g1 = 0.0, g2 = 0.0;
};
/// At theta, from the half-angle sine and cosine sin(t/2), cos(t/2) (a unit
/// quaternion's |vector part| and scalar part: no trigonometric call), with
/// numerics.hpp's series thresholds.
RotvecCoefficients rotvec_coefficients(const Eigen::Vector3d& theta, double sin_half, double cos_half);
/// The quadratic term, from the coefficients (at their theta) or (computing
/// them) from theta.
Eigen::Vector3d angular_acceleration_quadratic_term(const RotvecCoefficients& c, const Eigen::Vector3d& theta_dot);
Eigen::Vector3d angular_acceleration_quadratic_term(const Eigen::Vector3d& theta, const Eigen::Vector3d& theta_dot);

/// The rotation vector log(R_p^T R_q) of unit quaternions p, q (p* q with
/// its sign made w >= 0, then 2 atan2(|v|, w) v/|v|: well-conditioned at
/// every angle). Also returns that quaternion's |v| and w, i.e. sin and cos
/// of half the angle. Throws CutLocusError (so::throw_cut_locus's message)
/// when the angle is within so::kCutLocusAngleTol of pi.
Eigen::Vector3d rotation_vector_between(const quat::Quaternion<double>& p, const quat::Quaternion<double>& q,
                                        double* sin_half = nullptr, double* cos_half = nullptr);

}  // namespace so3
}  // namespace riembez
