#pragma once
// Geodesic de Casteljau Bezier curves of any degree (Popiel & Noakes 2007;
// Crouch, Kun & Silva Leite 1999): beta(u; b_0..b_k) is the geodesic from
// beta(u; b_0..b_{k-1}) to beta(u; b_1..b_k), at u. End velocities
// beta'(0) = k Log_{b_0}(b_1), beta'(1) = -k Log_{b_k}(b_{k-1}) (ERRATA 9).
//
// BezierSpline: a composite curve on knots t_0 < ... < t_S, uniform
// (t_i = t0 + i dt) or given one by one, segment i on [t_i, t_{i+1}] with its
// own degree and control points; segment i is evaluated at the local
// parameter u = (t - t_i)/h_i, h_i = t_{i+1} - t_i, so its velocity in t is
// its velocity in u over h_i.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "riembez/curves/curve.hpp"

namespace riembez {

namespace detail {
class SoNBezierJets;
}

/// Geodesic de Casteljau at u (double), any degree >= 1.
Mat de_casteljau(const Manifold& M, const std::vector<Mat>& control, double u);
/// The same on Taylor2 matrices: exact derivatives of the point along u.
MatT2 de_casteljau(const Manifold& M, const std::vector<MatT2>& control, const Taylor2& u);

class BezierSpline : public Curve {
 public:
  /// segments[i] = control points of segment i (first = knot i, last = knot
  /// i+1). Throws MethodError if consecutive segments do not share their end
  /// points (to 1e-12) or dt <= 0. The control points are copied into one
  /// flat array (the constructor below avoids the nested copy).
  BezierSpline(ManifoldPtr manifold, double t0, double dt, std::vector<std::vector<Mat>> segments);
  /// The same without a nested copy of the control points (long curves):
  /// segment i has degree degrees[i] and control point j of it is
  /// control(i, j), j = 0..degrees[i]; control is called once per point
  /// (twice for the shared end points, which are checked).
  using ControlPointFn = std::function<Mat(int segment, int j)>;
  BezierSpline(ManifoldPtr manifold, double t0, double dt, const std::vector<int>& degrees,
               const ControlPointFn& control);
  /// The same on knots t_0 < ... < t_S given one by one (S + 1 finite,
  /// strictly increasing times; MethodError otherwise).
  BezierSpline(ManifoldPtr manifold, std::vector<double> knot_times, const std::vector<int>& degrees,
               const ControlPointFn& control);
  BezierSpline(ManifoldPtr manifold, std::vector<double> knot_times, std::vector<std::vector<Mat>> segments);

  const Manifold& manifold() const override { return *manifold_; }
  ManifoldPtr manifold_ptr() const { return manifold_; }
  double t_begin() const override { return t0_; }
  double t_end() const override;
  Mat evaluate(double t) const override;
  using Curve::evaluate_batch;
  /// On SO(3) the quaternion kernel (riembez/geometry/so3_kernels.hpp), four
  /// points at a time; the generic de Casteljau for segments or points near
  /// the cut locus and on other manifolds. evaluate(t) is this at one time.
  void evaluate_batch(const double* ts, std::size_t m, double* out) const override;
  /// On SO(3) the kernel's jets (so3k::bezier_jets), on SO(4..8) the
  /// fixed-size jets (Daleckii-Krein in each geodesic's Schur basis), the
  /// Taylor2 jet() elsewhere and where a fast path declines a point.
  void jet_batch(const double* ts, std::size_t m, int order, Side side, double* value, double* velocity,
                 double* acceleration) const override;
  /// The generic Taylor2 de Casteljau: the reference for every fast path.
  CurveJet jet(double t, Side side) const override;
  std::vector<double> breakpoints() const override;
  std::vector<int> piece_degrees() const override;

  double t0() const { return t0_; }
  /// The step of uniform knots; the mean step (t_S - t_0) / S otherwise.
  double dt() const { return dt_; }
  bool uniform_knots() const { return knots_.empty(); }
  int segment_count() const { return static_cast<int>(offset_.size()) - 1; }
  /// Degree of segment i (its number of control points - 1).
  int degree(int i) const { return static_cast<int>(offset_[i + 1] - offset_[i]); }
  /// The control points of segment i.
  std::vector<Mat> control_points(int i) const;
  /// Knot time t_i.
  double knot(int i) const;

 private:
  /// Segment index and local parameter for t; at a knot, Side picks the
  /// segment. t outside [t_begin, t_end] is an error (no extrapolation).
  std::pair<int, double> locate(double t, Side side) const;
  Mat control_point(std::size_t index) const;
  /// 1 / h_i: d/dt = (1 / h_i) d/du on segment i.
  double inverse_step(int i) const;
  static std::vector<int> segment_degrees(const std::vector<std::vector<Mat>>& segments);
  /// evaluate_batch (order 0, velocity and acceleration unused) and jet_batch.
  void batch(const double* ts, std::size_t m, int order, Side side, double* value, double* velocity,
             double* acceleration) const;
  /// The generic geodesic de Casteljau of segment i at u (any manifold).
  Mat evaluate_generic(int i, double u) const;
  void init(const std::vector<int>& degrees, const ControlPointFn& control);

  ManifoldPtr manifold_;
  double t0_ = 0.0, dt_ = 1.0;
  /// Non-uniform knots t_0..t_S; empty for uniform knots t0 + i dt.
  std::vector<double> knots_;
  int rows_, cols_;
  /// Control point k (over all segments) at points_[k * rows_ * cols_];
  /// segment i has control points offset_[i] .. offset_[i + 1]: the end
  /// point shared with segment i + 1 is stored once (segment i's; segment
  /// i + 1's own first point agrees with it to 1e-12, checked).
  std::vector<double> points_;
  std::vector<std::size_t> offset_;
  /// SO(3) only (empty elsewhere): per segment degree k, the control
  /// quaternions and first-level half logs of the segments of that degree in
  /// the kernel's layout, and each segment's slot in them (-1: the segment
  /// has a pair near the cut locus or degree > 7; the generic path is used).
  struct So3Degree {
    std::vector<double> ctrl, half;
  };
  std::vector<So3Degree> so3_;
  std::vector<std::int32_t> so3_slot_;
  /// SO(n), 4 <= n <= 8 (null elsewhere): the fixed-size exact jets
  /// (curves/bezier_so_n.hpp), where jet_batch takes them.
  std::shared_ptr<const detail::SoNBezierJets> son_;
};

}  // namespace riembez
