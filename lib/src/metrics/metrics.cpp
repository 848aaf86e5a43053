#include "riembez/metrics/metrics.hpp"

#include <algorithm>

namespace riembez {

std::vector<KnotDefect> knot_defects(const Curve& curve) {
  const std::vector<double> b = curve.breakpoints();
  std::vector<KnotDefect> out;
  for (std::size_t i = 1; i + 1 < b.size(); ++i) {
    const CurveJet l = curve.jet(b[i], Side::Left);
    const CurveJet r = curve.jet(b[i], Side::Right);
    KnotDefect d;
    d.t = b[i];
    // Both jets are centred at (numerically) the same point gamma(t_i); the
    // ambient vectors are compared directly.
    d.velocity_jump = (r.velocity - l.velocity).norm();
    d.acceleration_jump = (r.acceleration - l.acceleration).norm();
    d.acceleration_left = l.acceleration.norm();
    d.acceleration_right = r.acceleration.norm();
    out.push_back(d);
  }
  return out;
}

std::vector<double> interpolation_errors(const Curve& curve, const InterpolationProblem& problem) {
  std::vector<double> e;
  for (int i = 0; i <= problem.N(); ++i)
    e.push_back(problem.manifold->distance(curve.evaluate(problem.time(i)), problem.points[i]));
  return e;
}

std::map<std::string, double> compute_metrics(const Curve& curve, const InterpolationProblem& problem) {
  std::map<std::string, double> m;
  const std::vector<double> e = interpolation_errors(curve, problem);
  m["interp_err_max"] = *std::max_element(e.begin(), e.end());
  m["interp_err_last"] = e.back();
  const std::vector<KnotDefect> d = knot_defects(curve);
  double c1 = 0.0, c2 = 0.0, acc = 0.0;
  for (const KnotDefect& k : d) {
    c1 = std::max(c1, k.velocity_jump);
    c2 = std::max(c2, k.acceleration_jump);
    acc += 0.5 * (k.acceleration_left + k.acceleration_right);
  }
  m["c1_defect_max"] = c1;
  m["c2_defect_max"] = c2;
  const double mean_acc = d.empty() ? 0.0 : acc / static_cast<double>(d.size());
  m["c2_defect_rel"] = mean_acc > 0.0 ? c2 / mean_acc : 0.0;
  return m;
}

}  // namespace riembez
