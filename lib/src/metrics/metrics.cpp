#include "riembez/metrics/metrics.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "riembez/core/error.hpp"

namespace riembez {

std::vector<KnotDefect> knot_defects(const Curve& curve) {
  const std::vector<double> b = curve.breakpoints();
  const std::vector<int> degrees = curve.piece_degrees();
  if (!degrees.empty() && degrees.size() + 1 != b.size())
    throw MethodError("knot_defects: the curve reports " + std::to_string(degrees.size()) + " piece degrees for " +
                      std::to_string(b.size() - 1) + " pieces");
  std::vector<KnotDefect> out;
  for (std::size_t i = 1; i + 1 < b.size(); ++i) {
    const CurveJet l = curve.jet(b[i], Side::Left);
    CurveJet r = curve.jet(b[i], Side::Right);
    const Manifold& M = curve.manifold();
    // Both jets are centred at gamma(t_i), the same point to rounding, but
    // possibly in another representation (two bases of one plane on Gr):
    // the right jet's vectors are moved to the left one's point (a
    // zero-length transport, the identity up to rounding elsewhere), and all
    // norms are taken in the metric at that point.
    r.velocity = M.transport(r.value, l.value, r.velocity);
    r.acceleration = M.transport(r.value, l.value, r.acceleration);
    KnotDefect d;
    d.t = b[i];
    d.velocity_jump = M.norm(l.value, Mat(r.velocity - l.velocity));
    d.acceleration_jump = M.norm(l.value, Mat(r.acceleration - l.acceleration));
    d.acceleration_left = M.norm(l.value, l.acceleration);
    d.acceleration_right = M.norm(l.value, r.acceleration);
    if (!degrees.empty()) {
      d.degree_left = degrees[i - 1];
      d.degree_right = degrees[i];
    }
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

namespace {

// 8-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr double kGLx[kMsaGaussPoints] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                          -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                          0.7966664774136267,  0.9602898564975363};
constexpr double kGLw[kMsaGaussPoints] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                          0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                          0.2223810344533745, 0.1012285362903763};

constexpr int kMaxDepth = 12;
constexpr double kNoiseFactor = 100.0;

struct Quad {
  double sq = 0.0;     // int |a|^2
  double abs = 0.0;    // int |a|
  double point = 0.0;  // max |gamma|_F at the nodes (the ambient size of the points)
};

Quad gauss(const Curve& c, double a, double b, int& evals) {
  Quad q;
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  for (int k = 0; k < kMsaGaussPoints; ++k) {
    const CurveJet j = c.jet(mid + half * kGLx[k], Side::Right);
    const double n = c.manifold().norm(j.value, j.acceleration);
    q.sq += kGLw[k] * n * n;
    q.abs += kGLw[k] * n;
    q.point = std::max(q.point, j.value.norm());
  }
  evals += kMsaGaussPoints;
  q.sq *= half;
  q.abs *= half;
  return q;
}

Quad adaptive(const Curve& c, double a, double b, const Quad& whole, double abs_tol, int depth, int& evals,
              double& err, int budget) {
  const double m = 0.5 * (a + b);
  const Quad l = gauss(c, a, m, evals), r = gauss(c, m, b, evals);
  const double diff = std::abs(l.sq + r.sq - whole.sq);
  if (diff <= abs_tol || depth >= kMaxDepth || evals >= budget) {
    err += diff;
    return {l.sq + r.sq, l.abs + r.abs};
  }
  const Quad ql = adaptive(c, a, m, l, 0.5 * abs_tol, depth + 1, evals, err, budget);
  const Quad qr = adaptive(c, m, b, r, 0.5 * abs_tol, depth + 1, evals, err, budget);
  return {ql.sq + qr.sq, ql.abs + qr.abs};
}

}  // namespace

MsaResult mean_square_acceleration(const Curve& curve, double rel_tol) {
  const std::vector<double> b = curve.breakpoints();
  MsaResult res;
  // First pass: one Gauss rule per piece gives the scale for the absolute
  // tolerance; then each piece is refined to its share of it.
  std::vector<Quad> first(b.size() - 1);
  double total = 0.0, noise = 0.0;
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
    first[i] = gauss(curve, b[i], b[i + 1], res.evaluations);
    total += first[i].sq;
    // An acceleration is a second difference of point coordinates over a
    // piece of length h, so it carries rounding noise of about
    // eps |gamma|_F / h^2 (measured: 5 eps |gamma|_F on sa-c1's lines in R^2
    // at h = 1); kNoiseFactor keeps a margin above that.
    const double h = b[i + 1] - b[i];
    const double a_noise = kNoiseFactor * std::numeric_limits<double>::epsilon() * first[i].point / (h * h);
    noise += h * a_noise * a_noise;
  }
  // Absolute floors: without one, a geodesic (msa = 0, the computed
  // integrand pure rounding) would be bisected to the depth limit and the
  // evaluation budget, and then refused. Jets of rotation matrices carry
  // noise of ~1e-13, i.e. ~1e-26 in |a|^2 (the fixed floor); points far from
  // the origin of R^n (a line through 10^3 was refused) carry noise in
  // proportion to their coordinates (the scaled floor).
  const double span = curve.t_end() - curve.t_begin();
  const double abs_tol = std::max({rel_tol * total, 1e-20 * span, noise}) / static_cast<double>(first.size());
  double err = 0.0, sum_abs = 0.0;
  const int budget = kMsaEvaluationBudget + 32 * static_cast<int>(first.size());
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
    const Quad q = adaptive(curve, b[i], b[i + 1], first[i], abs_tol, 0, res.evaluations, err, budget);
    res.value += q.sq;
    sum_abs += q.abs;
  }
  res.error_estimate = err;
  res.mean_acceleration = sum_abs / (curve.t_end() - curve.t_begin());
  if (!std::isfinite(res.value)) throw MethodError("msa: the acceleration is not finite along the curve");
  if (res.evaluations >= budget && !(err <= 1e-6 * res.value)) {
    std::ostringstream os;
    os << "msa: the acceleration is too rough to integrate within " << budget << " evaluations (estimate "
       << res.value << ", error estimate " << err << ")";
    throw MethodError(os.str());
  }
  return res;
}

double truth_error_max(const Curve& curve, const TruthCurve& truth, int per_piece) {
  const std::vector<double> b = curve.breakpoints();
  double worst = 0.0;
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
    for (int k = 0; k <= per_piece; ++k) {
      if (k == 0 && i > 0) continue;
      const double t = b[i] + (b[i + 1] - b[i]) * k / per_piece;
      worst = std::max(worst, curve.manifold().distance(curve.evaluate(t), truth(t)));
    }
  }
  const double t = b.back();
  return std::max(worst, curve.manifold().distance(curve.evaluate(t), truth(t)));
}

std::map<std::string, double> compute_metrics(const Curve& curve, const InterpolationProblem& problem,
                                              const MetricOptions& options, const TruthCurve* truth) {
  std::map<std::string, double> m;
  const std::vector<double> e = interpolation_errors(curve, problem);
  m["interp_err_max"] = *std::max_element(e.begin(), e.end());
  m["interp_err_last"] = e.back();
  double c1 = 0.0, c2 = 0.0;
  // The same maximum split by kind of knot (Bezier splines only): -1 = no
  // knot of that kind, the column does not apply.
  double c2_cubic = -1.0, c2_end = -1.0;
  const bool has_degrees = !curve.piece_degrees().empty();
  for (const KnotDefect& k : knot_defects(curve)) {
    c1 = std::max(c1, k.velocity_jump);
    c2 = std::max(c2, k.acceleration_jump);
    if (!has_degrees) continue;
    double& kind = k.cubic_cubic() ? c2_cubic : c2_end;
    kind = std::max(kind, k.acceleration_jump);
  }
  m["c1_defect_max"] = c1;
  m["c2_defect_max"] = c2;
  const MsaResult msa = mean_square_acceleration(curve, options.msa_rel_tol);
  m["msa"] = msa.value;
  const auto relative = [&](double jump) { return msa.mean_acceleration > 0.0 ? jump / msa.mean_acceleration : 0.0; };
  m["c2_defect_rel"] = relative(c2);
  if (c2_cubic >= 0.0) {
    m["c2_defect_cubic_max"] = c2_cubic;
    m["c2_defect_cubic_rel"] = relative(c2_cubic);
  }
  if (c2_end >= 0.0) m["c2_defect_end_max"] = c2_end;
  if (truth) m["truth_err_max"] = truth_error_max(curve, *truth, options.truth_per_piece);
  if (options.eval_samples > 0) {
    const int K = options.eval_samples;
    const double a = curve.t_begin(), span = curve.t_end() - curve.t_begin();
    double sink = 0.0;
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < K; ++k) sink += curve.evaluate(a + span * (k + 0.5) / K)(0, 0);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    volatile double keep = sink;  // the evaluations must not be optimised away
    (void)keep;
    m["eval_ns"] = 1e9 * s / K;
  }
  return m;
}

}  // namespace riembez
