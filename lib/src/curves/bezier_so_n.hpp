#pragma once
// Exact jets (value, velocity, covariant acceleration) of geodesic de
// Casteljau segments on SO(n), 4 <= n <= 8, in double arithmetic on
// fixed-size matrices: the fast path of BezierSpline::jet there (the generic
// path runs the de Casteljau on Taylor2 matrices through the scalar-generic
// log, ~0.1-0.7 ms per jet). The algorithm is described in bezier_so_n.cpp.
#include <cstddef>
#include <memory>
#include <vector>

namespace riembez::detail {

class SoNBezierJets {
 public:
  virtual ~SoNBezierJets() = default;

  /// nullptr unless 4 <= n <= 8. points: every control point, n * n doubles
  /// each, column-major; segment i's control points are points[offset[i]]
  /// .. points[offset[i + 1]] inclusive (consecutive segments share the end
  /// point, stored once): BezierSpline's points_ / offset_. The first
  /// de Casteljau level (its logs and their Schur forms) is computed here,
  /// once per segment; a segment with a leg near the cut locus or of degree
  /// above kMaxDegree is kept but every jet() on it returns false.
  static std::unique_ptr<SoNBezierJets> make(int n, const std::vector<double>& points,
                                             const std::vector<std::size_t>& offset);

  /// Segment i at local parameter u in [0, 1], dudt = 1/dt: writes the value
  /// (n * n), for order >= 1 the velocity and for order 2 the acceleration
  /// (ambient n x n, column-major) of CurveJet: with c the value and
  /// xi(s) = c log(c^T gamma(t + s)), velocity = xi'(0), acceleration =
  /// xi''(0), derivatives in t. Pointers of orders not asked for may be null.
  /// No heap allocation. Returns false, with the outputs meaningless, where
  /// the caller must use the generic path: a pair of some de Casteljau level
  /// within kCutLocusMargin of the cut locus (the log there is too
  /// ill-conditioned to promise agreement with any other algorithm; the
  /// generic path then answers or throws CutLocusError), a segment that
  /// make() rejected, or a failed Schur decomposition.
  virtual bool jet(int i, double u, double dudt, int order, double* value, double* velocity,
                   double* acceleration) const = 0;

  /// Rotation angles within this of pi send the point to the generic path.
  static constexpr double kCutLocusMargin = 1e-6;
  /// Highest segment degree with a fast path (BezierSpline uses 1..5).
  static constexpr int kMaxDegree = 7;
};

}  // namespace riembez::detail
