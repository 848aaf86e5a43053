#pragma once
/// @file
/// Knot lookup: the segment of a piecewise curve that holds a time t, and
/// where in it t lies. Every piecewise curve of the library finds its piece
/// here, so that all of them treat a knot, the end points and a time a
/// rounding error outside the span the same way:
///
///  - t within the snapping tolerance of a knot t_k IS that knot: Side::Left
///    takes the segment that ends there (k - 1), Side::Right the one that
///    starts there (k); at t_0 and t_S the only segment is taken whatever the
///    side, so t == t_S with Side::Right is the last segment at its end.
///  - Otherwise the segment i with t_i < t < t_{i+1}.
///  - t outside [t_0, t_S] by more than the tolerance is a MethodError (no
///    extrapolation).
///
/// Two layouts: uniform knots t_i = t0 + i dt (the composite Bezier curves
/// and the flat formulas), where the local parameter u = (t - t0)/dt - i is
/// returned in grid units, and explicit increasing knots (the SO(3)-only
/// curves, any times), where the offset tau = t - t_i is returned in time
/// units, not clamped, so that a t a rounding error outside the segment stays
/// exact. The tolerances differ with the layout and are stated below.
#include <string>
#include <utility>
#include <vector>

namespace riembez {

/// Which one-sided limit to take at a breakpoint.
enum class Side { Left, Right };

namespace knots {

/// The segment a knot belongs to from `side` (the rule above), clamped to
/// the segments 0..segments-1.
int segment_at_knot(int knot, Side side, int segments);

/// Uniform knots t0 + i dt, i = 0..segments (dt > 0): the segment i and
/// u = x - i, x = (t - t0)/dt, u in [0, 1] (exactly 0 or 1 at a knot). A knot
/// is an x within 1e-12 max(1, |x|) of an integer (relative: x reaches N K
/// on fine grids, and a looser tolerance would move a time genuinely off the
/// grid onto it). The span is [t0, t_S] widened by 1e-12 max(1, |end|) at
/// each end; beyond it a MethodError "<who>: t = ... is outside [t0, t_S]".
std::pair<int, double> locate_uniform(double t0, double dt, int segments, double t, Side side,
                                      const std::string& who);

/// The snapping tolerance of locate_piece on knots spanning [a, b]: 1e-12 of
/// the span plus a few ulps of the times themselves (times like 1e9 s carry
/// absolute rounding of ~1e-7). A time farther than this from both knots of
/// a segment is strictly inside it (fast paths walk segments with it).
double piece_tolerance(double a, double b);

/// Strictly increasing knots t_0 < ... < t_S (S >= 1): the segment i and
/// tau = t - t_i. A knot is a t within piece_tolerance of it; outside the
/// span by more than that, a MethodError "t = ... is outside [t_0, t_S]".
std::pair<int, double> locate_piece(const std::vector<double>& knots, double t, Side side);

/// Strictly increasing knots, as locate_piece, but with the local parameter
/// u = (t - t_i) / (t_{i+1} - t_i) in [0, 1], exactly 0 or 1 at a knot (the
/// composite Bezier curves on non-uniform knots).
std::pair<int, double> locate_unit(const std::vector<double>& knots, double t, Side side);

}  // namespace knots
}  // namespace riembez
