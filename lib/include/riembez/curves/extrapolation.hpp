#pragma once
/// @file
/// What a curve is outside its data span [t_0, t_N]: an explicit policy
/// rather than whatever the last piece's formula happens to give (scipy's
/// RotationSpline extrapolates silently, its Slerp raises).
///
///  - Error (the default everywhere): OutOfRangeError, a typed error naming
///    t and the span. The CLI maps it to exit 2.
///  - Clamp: the end value held; velocity and acceleration zero.
///  - Geodesic: the geodesic leaving the end with the end's one-sided
///    velocity, gamma(t) = Exp_{gamma(t_N)}((t - t_N) gamma'(t_N-)) (and the
///    same backwards from t_0 with gamma'(t_0+)): C1 at the ends, zero
///    covariant acceleration outside.
/// Inside the span (to the knots' snapping tolerance) the curve is the
/// wrapped one, unchanged.
#include <memory>
#include <string>

#include "riembez/curves/curve.hpp"

namespace riembez {

enum class Extrapolation { Error, Clamp, Geodesic };

/// "error", "clamp" or "geodesic"; InputError naming `where` otherwise.
Extrapolation parse_extrapolation(const std::string& text, const std::string& where = "extrapolation");
std::string to_string(Extrapolation e);

/// A curve with an extrapolation policy around another one.
class ExtrapolatedCurve : public Curve {
 public:
  ExtrapolatedCurve(std::shared_ptr<const Curve> base, Extrapolation policy);

  const Manifold& manifold() const override { return base_->manifold(); }
  /// The data span (the wrapped curve's); the policy covers every t beyond.
  double t_begin() const override { return base_->t_begin(); }
  double t_end() const override { return base_->t_end(); }
  Mat evaluate(double t) const override;
  using Curve::evaluate_batch;
  void evaluate_batch(const double* ts, std::size_t m, double* out) const override;
  void jet_batch(const double* ts, std::size_t m, int order, Side side, double* value, double* velocity,
                 double* acceleration) const override;
  CurveJet jet(double t, Side side) const override;
  std::vector<double> breakpoints() const override { return base_->breakpoints(); }
  std::vector<int> piece_degrees() const override { return base_->piece_degrees(); }

  Extrapolation policy() const { return policy_; }
  const Curve& base() const { return *base_; }

 private:
  /// -1 before the span, +1 after it, 0 inside (to the snapping tolerance);
  /// throws OutOfRangeError for the Error policy outside.
  int where(double t) const;
  /// The policy's jet at t outside the span (side -1 or +1).
  CurveJet outside(double t, int side) const;

  std::shared_ptr<const Curve> base_;
  Extrapolation policy_;
  double tol_;
  CurveJet start_, end_;  ///< one-sided jets at t_0 (from the right) and t_N (from the left)
};

}  // namespace riembez
