#pragma once
// The Curve interface: anything that can be evaluated at t. Metrics take any
// Curve, so every method is measured the same way.
#include <cstddef>
#include <vector>

#include "riembez/curves/knots.hpp"
#include "riembez/geometry/manifold.hpp"

namespace riembez {

/// Value and exact derivatives of a curve at t, in normal coordinates
/// centred at c = gamma(t): xi(s) = Log_c(gamma(t + s)) (for SO(n) this is
/// c log(c^T gamma(t+s)), the ambient form of DESIGN.md's definition; the
/// norms agree). For a bi-invariant metric xi'(0) is the velocity and
/// xi''(0) the covariant acceleration, both as ambient vectors at c.
struct CurveJet {
  Mat value;
  Mat velocity;
  Mat acceleration;
};

/// Values and derivatives at many times (Curve::evaluate_batch with an
/// order): point k's value at value.data() + k P, P = rows * cols, column-major
/// as Eigen stores a Mat, and likewise its velocity (order >= 1) and covariant
/// acceleration (order 2), the vectors of CurveJet. Arrays of orders not asked
/// for are empty.
struct CurveSamples {
  int rows = 0, cols = 0, order = 0;
  std::vector<double> times;
  std::vector<double> value, velocity, acceleration;

  std::size_t size() const { return times.size(); }
  std::size_t stride() const { return static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols); }
  Eigen::Map<const Mat> value_at(std::size_t k) const { return {value.data() + k * stride(), rows, cols}; }
  Eigen::Map<const Mat> velocity_at(std::size_t k) const { return {velocity.data() + k * stride(), rows, cols}; }
  Eigen::Map<const Mat> acceleration_at(std::size_t k) const {
    return {acceleration.data() + k * stride(), rows, cols};
  }
};

class Curve {
 public:
  virtual ~Curve() = default;
  virtual const Manifold& manifold() const = 0;
  virtual double t_begin() const = 0;
  virtual double t_end() const = 0;
  virtual Mat evaluate(double t) const = 0;
  /// Batch evaluation: the values at ts[0..m) written to out, point k at
  /// out + k p (p = rows * cols of the manifold's point matrix, column-major,
  /// as Eigen stores a Mat). Equal to evaluate(ts[k]) up to round-off (the
  /// tests hold every override to 1e-13). Any order of times is allowed;
  /// increasing times are the fast case (pieces are found by walking
  /// forward). Same errors as evaluate(); on an error, out may be partly
  /// written. The default calls evaluate() per time; curves with a faster
  /// path (the SO(3) Bezier and rotation-spline kernels) override it.
  virtual void evaluate_batch(const double* ts, std::size_t m, double* out) const;
  /// The same, as matrices.
  std::vector<Mat> evaluate_batch(const std::vector<double>& ts) const;
  /// Values and exact derivatives at many times: order 0 (values), 1 (and
  /// velocities) or 2 (and covariant accelerations), as CurveJet defines
  /// them, derivatives per unit time. At a breakpoint `side` picks the
  /// one-sided limit (the value is the same from both sides). Equal to
  /// jet(t, side) per time up to round-off (the fast paths are held to it to
  /// 1e-12 relative). Throws InputError for an order outside 0..2.
  CurveSamples evaluate_batch(const std::vector<double>& ts, int order, Side side = Side::Right) const;
  /// The same into caller arrays of m P doubles each (velocity may be null
  /// for order 0, acceleration for order < 2). The default is evaluate_batch
  /// for order 0 and jet() per time otherwise; curves with a fast path (the
  /// SO(3) kernels) override it. On an error the arrays may be partly
  /// written.
  virtual void jet_batch(const double* ts, std::size_t m, int order, Side side, double* value, double* velocity,
                         double* acceleration) const;
  /// One-sided exact derivatives; at a point inside a smooth piece both sides
  /// agree.
  virtual CurveJet jet(double t, Side side) const = 0;
  /// Where the curve may be non-smooth (the knots), in increasing order.
  virtual std::vector<double> breakpoints() const = 0;
  /// The Bezier degree of each piece between consecutive breakpoints (one
  /// per piece), or empty when the pieces are not Bezier segments. The
  /// metrics use it to tell the knots of a composite apart: the paper's C2
  /// claim is about knots between two cubics, and its quadratic end pieces
  /// meet cubics at knots 1 and N-1 by another rule.
  virtual std::vector<int> piece_degrees() const { return {}; }
};

/// A curve defined by one scalar-generic formula: subclasses implement
/// evaluate_t2 (the point at a Taylor2 time, exact derivatives propagated),
/// and get evaluate() and exact jets for free. Override evaluate() too when a
/// faster double path exists.
class Taylor2Curve : public Curve {
 public:
  Mat evaluate(double t) const override;
  CurveJet jet(double t, Side side) const override;

 protected:
  /// The point at time t (t.v in [t_begin, t_end]); at a breakpoint, `side`
  /// selects the piece.
  virtual MatT2 evaluate_t2(const Taylor2& t, Side side) const = 0;
};

/// Writes jet j as sample k of jet_batch's arrays (value; velocity for
/// order >= 1; acceleration for order 2), P = rows * cols doubles each: the
/// fallback of every fast path.
void store_jet(const CurveJet& j, std::size_t k, int order, double* value, double* velocity, double* acceleration);

/// SO(3) only: the body angular rate w (R^T R' = hat(w)) and the body angular
/// acceleration w' at each sample, 3 numbers per point (rates needs order >= 1,
/// accelerations order 2; either may be null). This is the convention of
/// scipy's RotationSpline(t, 1) and (t, 2). For the bi-invariant metric the
/// covariant acceleration is R hat(w'), so w' = vee(R^T a). The spatial
/// rate is R w (and the spatial acceleration R w', the same rotation).
void so3_body_rates(const CurveSamples& samples, double* rates, double* accelerations);

/// Helpers to move between double and Taylor2 matrices.
MatT2 to_taylor2(const Mat& m);
Mat taylor2_part(const MatT2& m, int order);  ///< 0: value, 1: first, 2: second derivative

}  // namespace riembez
