#pragma once
// Metrics of an interpolating curve (DESIGN.md "Metrics"; exact definitions).
// They take any Curve, so every method is measured the same way.
#include <map>
#include <string>
#include <vector>

#include "riembez/curves/curve.hpp"
#include "riembez/methods/method.hpp"

namespace riembez {

/// The one-sided jets at one interior breakpoint and their jumps.
struct KnotDefect {
  double t = 0.0;
  double velocity_jump = 0.0;      ///< |xi'(0+) - xi'(0-)|_F
  double acceleration_jump = 0.0;  ///< |xi''(0+) - xi''(0-)|_F
  double acceleration_left = 0.0;  ///< |xi''(0-)|_F
  double acceleration_right = 0.0; ///< |xi''(0+)|_F
};

/// Defects at every interior breakpoint of the curve, in order.
std::vector<KnotDefect> knot_defects(const Curve& curve);

/// d(gamma(t_i), R_i) for i = 0..N, with the ORIGINAL data of the problem.
std::vector<double> interpolation_errors(const Curve& curve, const InterpolationProblem& problem);

/// Every metric that applies, by its DESIGN.md name: interp_err_max,
/// interp_err_last, c1_defect_max, c2_defect_max, c2_defect_rel (c2_defect_max
/// divided by the mean one-sided acceleration norm at the interior knots).
std::map<std::string, double> compute_metrics(const Curve& curve, const InterpolationProblem& problem);

}  // namespace riembez
