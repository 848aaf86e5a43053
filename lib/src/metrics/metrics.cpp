#include "riembez/metrics/metrics.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "riembez/core/error.hpp"
#include "riembez/geometry/numerics.hpp"

namespace riembez {
using numerics::max_or_nan;

std::vector<KnotDefect> knot_defects(const Curve& curve) {
  const std::vector<double> b = curve.breakpoints();
  const std::vector<int> degrees = curve.piece_degrees();
  if (!degrees.empty() && degrees.size() + 1 != b.size())
    throw MethodError("knot_defects: the curve reports " + std::to_string(degrees.size()) + " piece degrees for " +
                      std::to_string(b.size() - 1) + " pieces");
  std::vector<KnotDefect> out;
  if (b.size() < 3) return out;
  out.reserve(b.size() - 2);
  const Manifold& M = curve.manifold();
  const std::size_t P = static_cast<std::size_t>(M.rows()) * static_cast<std::size_t>(M.cols());
  // Knots in chunks: the jets' scratch stays small and is reused.
  constexpr std::size_t kChunk = 512;
  std::vector<double> lv(kChunk * P), la(kChunk * P), lp(kChunk * P), rv(kChunk * P), ra(kChunk * P),
      rp(kChunk * P), diff(P);
  const auto norm_at = [&](const double* p, const double* v) {
    double n;
    M.norms(p, v, 1, &n);
    return n;
  };
  for (std::size_t k0 = 1; k0 + 1 < b.size(); k0 += kChunk) {
    const std::size_t n = std::min(kChunk, b.size() - 1 - k0);
    curve.jet_batch(b.data() + k0, n, 2, Side::Left, lp.data(), lv.data(), la.data());
    curve.jet_batch(b.data() + k0, n, 2, Side::Right, rp.data(), rv.data(), ra.data());
    for (std::size_t j = 0; j < n; ++j) {
      const double* pl = lp.data() + j * P;
      const double* pr = rp.data() + j * P;
      const double* vl = lv.data() + j * P;
      const double* al = la.data() + j * P;
      const double* vr = rv.data() + j * P;
      const double* ar = ra.data() + j * P;
      // Both jets are centred at gamma(t_i), the same point to rounding, but
      // possibly in another representation (two bases of one plane on Gr):
      // then the right jet's vectors are moved to the left one's point (a
      // zero-length transport). Between two representations that agree to
      // 1e-12 the transport would move the vectors by that relative amount
      // times their size, below the rounding they already carry: nothing is
      // moved. All norms are taken in the metric at the left point.
      double gap = 0.0, size = 0.0;
      for (std::size_t e = 0; e < P; ++e) gap += (pl[e] - pr[e]) * (pl[e] - pr[e]), size += pl[e] * pl[e];
      Mat moved_v, moved_a;
      if (gap > 1e-24 * std::max(1.0, size)) {
        const Mat ml = Eigen::Map<const Mat>(pl, M.rows(), M.cols()), mr = Eigen::Map<const Mat>(pr, M.rows(), M.cols());
        moved_v = M.transport(mr, ml, Mat(Eigen::Map<const Mat>(vr, M.rows(), M.cols())));
        moved_a = M.transport(mr, ml, Mat(Eigen::Map<const Mat>(ar, M.rows(), M.cols())));
        vr = moved_v.data();
        ar = moved_a.data();
      }
      KnotDefect d;
      d.t = b[k0 + j];
      for (std::size_t e = 0; e < P; ++e) diff[e] = vr[e] - vl[e];
      d.velocity_jump = norm_at(pl, diff.data());
      for (std::size_t e = 0; e < P; ++e) diff[e] = ar[e] - al[e];
      d.acceleration_jump = norm_at(pl, diff.data());
      d.acceleration_left = norm_at(pl, al);
      d.acceleration_right = norm_at(pl, ar);
      if (!degrees.empty()) {
        d.degree_left = degrees[k0 + j - 1];
        d.degree_right = degrees[k0 + j];
      }
      out.push_back(d);
    }
  }
  return out;
}

std::vector<double> interpolation_errors(const Curve& curve, const InterpolationProblem& problem) {
  const Manifold& M = curve.manifold();
  const std::size_t P = static_cast<std::size_t>(M.rows()) * static_cast<std::size_t>(M.cols());
  constexpr std::size_t kChunk = 1024;  // the values in batches, scratch reused
  const std::size_t count = static_cast<std::size_t>(problem.N()) + 1;
  std::vector<double> ts(kChunk), values(kChunk * P), e;
  e.reserve(count);
  for (std::size_t i0 = 0; i0 < count; i0 += kChunk) {
    const std::size_t n = std::min(kChunk, count - i0);
    for (std::size_t j = 0; j < n; ++j) ts[j] = problem.time(static_cast<int>(i0 + j));
    curve.evaluate_batch(ts.data(), n, values.data());
    for (std::size_t j = 0; j < n; ++j)
      e.push_back(problem.manifold->distance(Eigen::Map<const Mat>(values.data() + j * P, M.rows(), M.cols()),
                                             problem.points[i0 + j]));
  }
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

/// The Gauss rule on each interval [a_j, b_j], the jets of all nodes in
/// batches (jet_batch: the curves' fast paths). Adds the evaluations to
/// `evals`.
std::vector<Quad> gauss(const Curve& c, const std::vector<std::pair<double, double>>& intervals, int& evals) {
  // Intervals per jet_batch call: the scratch (3 x 8 kBatch points) stays
  // small enough to be reused from the heap rather than mapped afresh.
  constexpr std::size_t kBatch = 64;
  const Manifold& M = c.manifold();
  const std::size_t P = static_cast<std::size_t>(M.rows()) * static_cast<std::size_t>(M.cols());
  std::vector<Quad> out(intervals.size());
  std::vector<double> ts, value, velocity, acceleration, norms;
  for (std::size_t i0 = 0; i0 < intervals.size(); i0 += kBatch) {
    const std::size_t n = std::min(kBatch, intervals.size() - i0);
    ts.clear();
    for (std::size_t j = 0; j < n; ++j) {
      const auto [a, b] = intervals[i0 + j];
      const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
      for (int k = 0; k < kMsaGaussPoints; ++k) ts.push_back(mid + half * kGLx[k]);
    }
    const std::size_t m = ts.size();
    value.resize(m * P);
    acceleration.resize(m * P);
    velocity.resize(m * P);  // not needed, but jet_batch writes it with the acceleration
    norms.resize(m);
    c.jet_batch(ts.data(), m, 2, Side::Right, value.data(), velocity.data(), acceleration.data());
    M.norms(value.data(), acceleration.data(), m, norms.data());
    for (std::size_t j = 0; j < n; ++j) {
      Quad& q = out[i0 + j];
      for (int k = 0; k < kMsaGaussPoints; ++k) {
        const std::size_t p = j * kMsaGaussPoints + static_cast<std::size_t>(k);
        const double a = norms[p];
        q.sq += kGLw[k] * a * a;
        q.abs += kGLw[k] * a;
        double g = 0.0;
        for (std::size_t e = 0; e < P; ++e) g += value[p * P + e] * value[p * P + e];
        q.point = max_or_nan(q.point, std::sqrt(g));
      }
      const double half = 0.5 * (intervals[i0 + j].second - intervals[i0 + j].first);
      q.sq *= half;
      q.abs *= half;
    }
  }
  evals += static_cast<int>(intervals.size()) * kMsaGaussPoints;
  return out;
}

/// The adaptive bisection of pieces [b_i, b_{i+1}], i in [first, last):
/// each interval is split in two and both halves integrated; the interval is
/// kept when the halves agree with it to its tolerance (or at the depth limit
/// or when the evaluation budget is spent), else each half is refined to half
/// the tolerance. The halves of one level of all pieces are integrated
/// together (one batch of jets per level); the sums are then formed over the
/// tree in the order of a depth-first recursion.
struct Node {
  double a, b;
  Quad whole;
  double tol;
  int depth;
  Quad left, right;
  int child = -1;  // index of the left child; the right one follows it
};

void sum_tree(const std::vector<Node>& nodes, int i, Quad& q, double& err) {
  const Node& n = nodes[static_cast<std::size_t>(i)];
  if (n.child < 0) {
    err += std::abs(n.left.sq + n.right.sq - n.whole.sq);
    q = {n.left.sq + n.right.sq, n.left.abs + n.right.abs};
    return;
  }
  Quad l, r;
  sum_tree(nodes, n.child, l, err);
  sum_tree(nodes, n.child + 1, r, err);
  q = {l.sq + r.sq, l.abs + r.abs};
}

}  // namespace

MsaResult mean_square_acceleration(const Curve& curve, double rel_tol) {
  const std::vector<double> b = curve.breakpoints();
  MsaResult res;
  // First pass: one Gauss rule per piece gives the scale for the absolute
  // tolerance; then each piece is refined to its share of it.
  std::vector<std::pair<double, double>> pieces;
  for (std::size_t i = 0; i + 1 < b.size(); ++i) pieces.emplace_back(b[i], b[i + 1]);
  const std::vector<Quad> first = gauss(curve, pieces, res.evaluations);
  double total = 0.0, noise = 0.0;
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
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
  // Pieces in blocks, so that the trees (and the jets of one level) stay
  // small on long curves.
  constexpr std::size_t kBlock = 1024;
  std::vector<Node> nodes;
  std::vector<int> level, next;
  std::vector<std::pair<double, double>> halves;
  for (std::size_t i0 = 0; i0 < pieces.size(); i0 += kBlock) {
    const std::size_t n = std::min(kBlock, pieces.size() - i0);
    nodes.clear();
    level.clear();
    for (std::size_t j = 0; j < n; ++j) {
      nodes.push_back({pieces[i0 + j].first, pieces[i0 + j].second, first[i0 + j], abs_tol, 0, {}, {}, -1});
      level.push_back(static_cast<int>(j));
    }
    while (!level.empty()) {
      halves.clear();
      for (int i : level) {
        const Node& nd = nodes[static_cast<std::size_t>(i)];
        const double m = 0.5 * (nd.a + nd.b);
        halves.emplace_back(nd.a, m);
        halves.emplace_back(m, nd.b);
      }
      const int before = res.evaluations;
      const std::vector<Quad> q = gauss(curve, halves, res.evaluations);
      next.clear();
      for (std::size_t j = 0; j < level.size(); ++j) {
        Node& nd = nodes[static_cast<std::size_t>(level[j])];
        nd.left = q[2 * j];
        nd.right = q[2 * j + 1];
        const int evals = before + 2 * kMsaGaussPoints * static_cast<int>(j + 1);
        const double diff = std::abs(nd.left.sq + nd.right.sq - nd.whole.sq);
        if (diff <= nd.tol || nd.depth >= kMaxDepth || evals >= budget) continue;
        nd.child = static_cast<int>(nodes.size());
        const double m = 0.5 * (nd.a + nd.b);
        const Node l{nd.a, m, nd.left, 0.5 * nd.tol, nd.depth + 1, {}, {}, -1};
        const Node r{m, nd.b, nd.right, 0.5 * nd.tol, nd.depth + 1, {}, {}, -1};
        nodes.push_back(l);  // invalidates nd
        nodes.push_back(r);
        next.push_back(static_cast<int>(nodes.size()) - 2);
        next.push_back(static_cast<int>(nodes.size()) - 1);
      }
      level.swap(next);
    }
    for (std::size_t j = 0; j < n; ++j) {
      Quad q;
      sum_tree(nodes, static_cast<int>(j), q, err);
      res.value += q.sq;
      sum_abs += q.abs;
    }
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

double truth_error_max(const Curve& curve, const TruthCurve& truth, int per_piece, double fraction) {
  const std::vector<double> b = curve.breakpoints();
  const double span = b.back() - b.front();
  const double lo = b.front() + fraction * span, hi = b.back() - fraction * span;
  double worst = 0.0;
  const auto sample = [&](double t) {
    if (t < lo || t > hi) return;
    worst = max_or_nan(worst, curve.manifold().distance(curve.evaluate(t), truth(t)));
  };
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
    for (int k = 0; k <= per_piece; ++k) {
      if (k == 0 && i > 0) continue;
      sample(b[i] + (b[i + 1] - b[i]) * k / per_piece);
    }
  }
  sample(b.back());
  return worst;
}

std::map<std::string, double> compute_metrics(const Curve& curve, const InterpolationProblem& problem,
                                              const MetricOptions& options, const TruthCurve* truth) {
  std::map<std::string, double> m;
  const std::vector<double> e = interpolation_errors(curve, problem);
  double interp = 0.0;
  for (const double x : e) interp = max_or_nan(interp, x);
  m["interp_err_max"] = interp;
  m["interp_err_last"] = e.back();
  double c1 = 0.0, c2 = 0.0;
  // The same maximum split by kind of knot (Bezier splines only): -1 = no
  // knot of that kind, the column does not apply.
  double c2_cubic = -1.0, c2_end = -1.0;
  const bool has_degrees = !curve.piece_degrees().empty();
  for (const KnotDefect& k : knot_defects(curve)) {
    c1 = max_or_nan(c1, k.velocity_jump);
    c2 = max_or_nan(c2, k.acceleration_jump);
    if (!has_degrees) continue;
    double& kind = k.cubic_cubic() ? c2_cubic : c2_end;
    kind = max_or_nan(kind, k.acceleration_jump);
  }
  m["c1_defect_max"] = c1;
  m["c2_defect_max"] = c2;
  const MsaResult msa = mean_square_acceleration(curve, options.msa_rel_tol);
  m["msa"] = msa.value;
  const auto relative = [&](double jump) {
    if (std::isnan(jump) || std::isnan(msa.mean_acceleration)) return std::numeric_limits<double>::quiet_NaN();
    return msa.mean_acceleration > 0.0 ? jump / msa.mean_acceleration : 0.0;
  };
  m["c2_defect_rel"] = relative(c2);
  // NaN counts as present: a NaN defect must reach its column.
  if (!(c2_cubic < 0.0)) {
    m["c2_defect_cubic_max"] = c2_cubic;
    m["c2_defect_cubic_rel"] = relative(c2_cubic);
  }
  if (!(c2_end < 0.0)) m["c2_defect_end_max"] = c2_end;
  if (truth) {
    m["truth_err_max"] = truth_error_max(curve, *truth, options.truth_per_piece);
    m["truth_err_interior"] = truth_error_max(curve, *truth, options.truth_per_piece, 0.25);
  }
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
