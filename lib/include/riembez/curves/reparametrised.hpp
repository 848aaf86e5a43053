#pragma once
/// @file
/// A curve built on unit knots 0, 1, ..., N shown on the data's times: each
/// segment [i, i + 1] mapped affinely onto [t_i, t_{i+1}], u(t) = i +
/// (t - t_i) / h_i. This is how interpolators that only know uniform knots
/// (manint, uniform Squad) are commonly used on irregular data; its
/// velocity is the unit-knot velocity over h_i, so at a knot it jumps by
/// the step ratio h_i / h_{i-1}, and its acceleration by the squared ratio.
/// The method option `parametrisation: unit` builds any method this way
/// (Method::solve), to be compared with the physical-time constructions.
#include <memory>
#include <vector>

#include "riembez/curves/curve.hpp"

namespace riembez {

class UnitKnotCurve : public Curve {
 public:
  /// base on [0, N]; times t_0 < ... < t_N (N + 1 values).
  UnitKnotCurve(std::shared_ptr<const Curve> base, std::vector<double> times);

  const Manifold& manifold() const override { return base_->manifold(); }
  double t_begin() const override { return times_.front(); }
  double t_end() const override { return times_.back(); }
  Mat evaluate(double t) const override;
  using Curve::evaluate_batch;
  void evaluate_batch(const double* ts, std::size_t m, double* out) const override;
  void jet_batch(const double* ts, std::size_t m, int order, Side side, double* value, double* velocity,
                 double* acceleration) const override;
  CurveJet jet(double t, Side side) const override;
  std::vector<double> breakpoints() const override { return times_; }
  std::vector<int> piece_degrees() const override { return base_->piece_degrees(); }

 private:
  /// The unit-knot parameter of t and 1 / h of its segment.
  std::pair<double, double> unit_time(double t, Side side) const;

  std::shared_ptr<const Curve> base_;
  std::vector<double> times_;
};

}  // namespace riembez
