#pragma once
// Metrics of an interpolating curve, exactly as defined in DESIGN.md
// ("Metrics"). They take any Curve, so every method is measured the same
// way. All norms are Frobenius (the paper's metric); d(A, B) = |log(A^T B)|_F.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "riembez/curves/curve.hpp"
#include "riembez/methods/method.hpp"

namespace riembez {

/// The one-sided jets at one interior breakpoint and their jumps.
struct KnotDefect {
  double t = 0.0;
  double velocity_jump = 0.0;       ///< |xi'(0+) - xi'(0-)|_F
  double acceleration_jump = 0.0;   ///< |xi''(0+) - xi''(0-)|_F
  double acceleration_left = 0.0;   ///< |xi''(0-)|_F
  double acceleration_right = 0.0;  ///< |xi''(0+)|_F
  /// Bezier degrees of the pieces left and right of the knot (0 when the
  /// curve does not report them: Curve::piece_degrees is empty).
  int degree_left = 0;
  int degree_right = 0;
  /// Both neighbouring pieces are cubic Bezier segments.
  bool cubic_cubic() const { return degree_left == 3 && degree_right == 3; }
};

/// Defects at every interior breakpoint of the curve, in order.
std::vector<KnotDefect> knot_defects(const Curve& curve);

/// d(gamma(t_i), R_i) for i = 0..N, with the ORIGINAL data of the problem
/// (a method that moves a data point pays for it here).
std::vector<double> interpolation_errors(const Curve& curve, const InterpolationProblem& problem);

/// Result of the mean-square-acceleration integral.
struct MsaResult {
  double value = 0.0;        ///< int |D_t gamma'|_F^2 dt over [t_begin, t_end]
  double error_estimate = 0.0;
  double mean_acceleration = 0.0;  ///< int |D_t gamma'|_F dt / (t_end - t_begin)
  int evaluations = 0;
};

/// msa: composite Gauss-Legendre (kMsaGaussPoints nodes) on every piece
/// between breakpoints, each piece bisected adaptively until two successive
/// levels agree to rel_tol of the running total (default 1e-9, far inside
/// DESIGN.md's 1e-6). The acceleration at each node is xi''(0) centred
/// there (exact, from the curve's jet). At most kMsaEvaluationBudget jets
/// (plus 32 per piece): a curve whose acceleration is too rough to resolve
/// within that (a forward recursion that has blown up) throws MethodError
/// unless the estimate is already within 1e-6 relative, rather than spend
/// minutes on it.
MsaResult mean_square_acceleration(const Curve& curve, double rel_tol = 1e-9);
inline constexpr int kMsaGaussPoints = 8;
inline constexpr int kMsaEvaluationBudget = 200000;

/// A known ground-truth curve t -> point (generator `smooth`).
using TruthCurve = std::function<Mat(double)>;

/// Max over a grid of `per_piece` equally spaced interior points between
/// every pair of consecutive breakpoints (and the breakpoints themselves) of
/// d(gamma(t), truth(t)).
/// With `fraction` f > 0 only the samples in [t_0 + f T, t_N - f T] (T the
/// span) count: truth_err_interior is f = 1/4, the middle half, where the
/// end conditions' boundary layers have decayed (a cubic spline's order
/// there is 4 whatever its ends; at the ends it is the ends' own).
double truth_error_max(const Curve& curve, const TruthCurve& truth, int per_piece = 16, double fraction = 0.0);

struct MetricOptions {
  double msa_rel_tol = 1e-9;
  int truth_per_piece = 16;
  /// Timing of evaluation (eval_ns): this many sorted evaluation times, 0 = skip.
  int eval_samples = 2000;
};

/// Every metric that applies, by its DESIGN.md name:
///   interp_err_max, interp_err_last, c1_defect_max, c2_defect_max,
///   c2_defect_rel (c2_defect_max / the mean acceleration norm along the
///   curve, from the msa integral), msa, truth_err_max and truth_err_interior
///   (if truth is given),
///   eval_ns (if options.eval_samples > 0). On a curve that reports its
///   piece degrees (a Bezier spline), c2_defect_max split by kind of knot:
///   c2_defect_cubic_max over the interior knots between two cubic pieces
///   (and c2_defect_cubic_rel, it divided as c2_defect_rel is), and
///   c2_defect_end_max over the other interior knots (the paper's
///   composites: knots 1 and N-1, where a quadratic end piece meets a
///   cubic); each is left out when the curve has no such knot.
/// construct_s is the Solution's and is added by the caller.
std::map<std::string, double> compute_metrics(const Curve& curve, const InterpolationProblem& problem,
                                              const MetricOptions& options = {},
                                              const TruthCurve* truth = nullptr);

}  // namespace riembez
