// popiel-noakes: C2 interpolation by a forward recursion of geodesic cubic
// Bezier segments, after T. Popiel and L. Noakes, "Bezier curves and C2
// interpolation in Riemannian manifolds", J. Approx. Theory 148(2), 111-127
// (2007). The paper's reference [10]; the step in the form recorded in
// ../shared/REFERENCES.md (as in the history of bsplinelab).
//
// Structure: all-cubic, segment i = (R_i, Z_i^+, Z_{i+1}^-, R_{i+1}),
// i = 0..N-1. At each interior knot P = R_i, from the previous segment's
// inner points a = Z_{i-1}^+, b = Z_i^-:
//   Z_i^+     = s_P(b)                                         (C1)
//   Z_{i+1}^- = Exp_{Z_i^+}( -ds_P(b)[Log_b a] - 2 Log_{Z_i^+} P )  (C2)
// with s_P the geodesic symmetry and ds_P its exact differential (on SO(n),
// s_P(Q) = P Q^T P, ds_P(Q)[H] = P H^T P). On flat space the second line is
// (15b): b_{i+1}^- = b_{i-1}^+ + 4 p_i - 4 b_i^-.
//
// Why it is exactly C2 on SO(n) (bi-invariant metric), using the end
// acceleration formula of sa_c2_exact.cpp (acc = 6 dexpinv(A)[B - A]):
// put P = I, b = exp(A'), B' = log(b^T a); then Z_i^+ = exp(-A') and the C2
// condition reads B = log((Z_i^+)^T Z_{i+1}^-) = Ad_{exp A'} B' - 2 A'
// (because dexp(-A') dexpinv(A') = e^{ad_A'}); the step above gives, left-
// trivialised at Z_i^+, exactly exp(A') B' exp(-A') - 2 A'. The same
// algebra shows that the CORRECTED Algorithm 2 line 9 of the paper, read by
// left trivialisation (sa_c2.cpp, ERRATA 11-12), is this very step: v1 =
// Ad_{exp A'} B', v2 = -A', v1 + 2 v2 = the same vector. The two differ only
// where the paper changes degree (line 6 at knot 1 and the lifted (15c) at
// knot N-1), and those steps are C2 only to first order (tests compare the
// steps knot by knot).
//
// End conditions (the free data of a forward recursion is the first
// segment; nothing is imposed at t_N):
//   three-point (default): Z_0^+, Z_1^- give the velocity v and acceleration
//       alpha at t_0 of the parabola through Log_{R_0} R_0 = 0, Log_{R_0} R_1,
//       Log_{R_0} R_2 (u = 0, 1, 2): v = 2 Q_1 - Q_2 / 2, alpha = Q_2 - 2 Q_1;
//       Z_0^+ = R_0 exp(v/3), Z_1^- = Z_0^+ exp(v/3 + dexp(v/3)[alpha/6]),
//       which makes the cubic's velocity v and acceleration alpha exactly.
//   natural-chord: velocity Log_{R_0} R_1, zero acceleration at t_0 (the
//       first two control points a third and two thirds along the geodesic
//       from R_0 in that direction).
// Non-uniform times: with r = h_i / h_{i-1} the C1 tie in physical time is
// Z_i^+ = Exp_{R_i}(-r Log_{R_i} Z_i^-), no longer the geodesic symmetry, and
// the C2 condition reads acc_i(0) = r^2 acc_{i-1}(1) per unit of each
// segment's parameter. No closed form carries it, so Z_{i+1}^- is solved by
// Newton with the exact Jacobian (cubic_third_control), from the flat step;
// the curve is C2 in physical time to the solver's tolerance on every space.
// The three-point start takes the parabola through R_0, R_1, R_2 at their
// times. Equal steps keep the uniform step (the symmetry), bit for bit.
// Every data point is interpolated: the recursion never moves a data point
// (contrast the paper's construction, which moves R_N). What it cannot
// control is the control polygon: a perturbation of the first segment grows
// by 2 + sqrt(3) per knot (the root of the flat three-term recursion), so
// the curve's control points and accelerations blow up with N until a step
// leaves the injectivity radius; that is reported as a CutLocusError naming
// the knot, never as a silently wrong curve. Solution.extra records the
// measured growth ("growth_per_knot", from a run with the first segment
// perturbed by 1e-9) and the largest control leg |Log_{R_i} Z_i^+-|_F.
#include <cmath>
#include <sstream>
#include <tuple>

#include "riembez/core/error.hpp"
#include "riembez/curves/bezier.hpp"
#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/geometry/so_n.hpp"
#include "riembez/methods/c2_methods.hpp"

namespace riembez {
namespace c2 {
namespace {

/// On a curved Hadamard space, a middle control leg this many times the largest
/// data step is a blown-up recursion (a natural leg is about a third of a
/// step). Compact spaces stop the growth at the cut locus instead.
constexpr double kMaxLegRatio = 20.0;

PnStart parse_start(const std::string& s) {
  if (s == "three-point") return PnStart::ThreePoint;
  if (s == "natural-chord") return PnStart::NaturalChord;
  throw InputError("option 'start'", "expected three-point or natural-chord, got '" + s + "'");
}

class PopielNoakes : public Method {
 public:
  std::string name() const override { return "popiel-noakes"; }
  std::string description() const override {
    return "Popiel & Noakes 2007: all-cubic forward C2 recursion with the exact geodesic-symmetry differential; first "
           "segment from the data, every point interpolated, unstable (2+sqrt(3) per knot)";
  }
  int min_N() const override { return 2; }
  std::vector<std::string> option_keys() const override { return {"start"}; }
  bool nonuniform_times() const override { return true; }

 protected:
  Solution build(const InterpolationProblem& p) const override {
    const Manifold& M = *p.manifold;
    const std::vector<Mat>& R = p.points;
    const int N = p.N();
    // The three-point start inverts the end-acceleration map by dexp, which
    // only a Lie group has: elsewhere the default is the chord start.
    const PnStart start =
        parse_start(p.options.get_string("start", p.manifold->is_lie_group() ? "three-point" : "natural-chord"));
    const std::vector<double> steps = unless_equal(p.nonuniform_steps());
    const auto [a0, b1] = popiel_noakes_first_segment(M, R, start, steps);
    const PopielNoakesControls c = popiel_noakes_forward(M, R, a0, b1, steps);

    std::vector<std::vector<Mat>> segments;
    for (int i = 0; i < N; ++i) segments.push_back({R[i], c.plus[i], c.minus[i + 1], R[i + 1]});
    Solution s;
    if (p.times.empty())
      s.curve = std::make_shared<BezierSpline>(p.manifold, p.t0, p.dt, std::move(segments));
    else
      s.curve = std::make_shared<BezierSpline>(p.manifold, p.times, std::move(segments));
    for (int i = 0; i <= N; ++i) {
      if (i > 0) s.control_points.emplace_back("Z" + std::to_string(i) + "-", c.minus[i]);
      if (i < N) s.control_points.emplace_back("Z" + std::to_string(i) + "+", c.plus[i]);
    }

    double leg = 0.0;
    for (int i = 0; i <= N; ++i) {
      if (i > 0) leg = std::max(leg, M.distance(R[i], c.minus[i]));
      if (i < N) leg = std::max(leg, M.distance(R[i], c.plus[i]));
    }
    s.extra["max_control_leg"] = leg;

    // The instability, measured: rerun with Z_1^- moved by eps and fit the
    // growth of d(Z_k^-, Z_k^-') while it stays in the linear regime.
    if (N >= 3) {
      const double eps = 1e-9;
      Rng rng(12345);
      const Mat dir = M.random_unit_tangent(b1, rng);
      try {
        const PopielNoakesControls q = popiel_noakes_forward(M, R, a0, M.exp(b1, dir * eps), steps);
        int last = 1;
        double dlast = eps;
        for (int k = 2; k <= N; ++k) {
          const double dk = M.distance(c.minus[k], q.minus[k]);
          if (!(dk < 1e-4)) break;
          last = k;
          dlast = dk;
        }
        if (last >= 2) s.extra["growth_per_knot"] = std::pow(dlast / eps, 1.0 / (last - 1));
      } catch (const CutLocusError&) {
        // The perturbed run broke down where the main one did not: no estimate.
      }
    }
    s.notes.push_back(start == PnStart::ThreePoint
                          ? "end condition: first segment with the velocity and acceleration at t_0 of the parabola "
                            "through R_0, R_1, R_2 in T_{R_0}; nothing imposed at t_N"
                          : "end condition: first segment along the geodesic R_0 -> R_1 (velocity Log_{R_0} R_1, zero "
                            "acceleration at t_0); nothing imposed at t_N");
    s.notes.push_back("interpolates every data point (no point is moved); forward recursion: perturbations grow by "
                      "about 2+sqrt(3) = 3.73 per knot, see extra growth_per_knot and max_control_leg");
    return s;
  }
};

}  // namespace

std::pair<Mat, Mat> popiel_noakes_step(const Manifold& M, const Mat& P, const Mat& a, const Mat& b) {
  const Mat next0 = M.symmetry(P, b);
  const Mat V = -M.dsymmetry(P, b, M.log(b, a)) - 2.0 * M.log(next0, P);
  const double f = M.injectivity_fraction(next0, V);
  if (!(f < 1.0 - so::kCutLocusAngleTol / so::kPi)) {
    std::ostringstream os;
    os << "the Popiel-Noakes step vector reaches " << f << " of the injectivity radius (on SO(n): rotation angle "
       << f * so::kPi << " >= pi): beyond it, the geodesic between the new control points is not the one the step "
       << "assumes";
    throw CutLocusError(os.str(), next0, M.exp(next0, V));
  }
  return {next0, M.exp(next0, V)};
}

std::pair<Mat, Mat> popiel_noakes_step(const Manifold& M, const Mat& Rprev, const Mat& P, const Mat& a, const Mat& b,
                                       double ratio) {
  const Mat back = M.log(P, b);
  const Mat tie = -ratio * back;
  const double f = M.injectivity_fraction(P, tie);
  if (!(f < 1.0 - so::kCutLocusAngleTol / so::kPi)) {
    std::ostringstream os;
    os << "the C1 tie -(h_i/h_{i-1}) Log_P Z_i^- reaches " << f << " of the injectivity radius: beyond it, the "
       << "next segment would not leave along the tie";
    throw CutLocusError(os.str(), P, M.exp(P, tie));
  }
  const Mat next0 = M.exp(P, tie);
  // C2 in physical time: the next cubic's acceleration per unit of its
  // parameter is r^2 times the previous one's. The guess is the flat step
  // c = 2 b^+ - p + r^2 (a - 2 b + p) in T_P.
  const Mat target = ratio * ratio * bezier_end_acceleration(M, {Rprev, a, b, P}, 1.0);
  const Mat guess = 2.0 * tie + ratio * ratio * (M.log(P, a) - 2.0 * back);
  const ForwardStep st = cubic_third_control(M, P, next0, target, guess);
  if (!st.converged) {
    std::ostringstream os;
    os << "the C2 condition at the knot could not be met (Newton residual " << st.residual << " after "
       << st.iterations << " steps)";
    throw MethodError(os.str());
  }
  return {next0, st.point};
}

PopielNoakesControls popiel_noakes_forward(const Manifold& M, const std::vector<Mat>& R, const Mat& a0, const Mat& b1,
                                           const std::vector<double>& steps) {
  const int N = static_cast<int>(R.size()) - 1;
  if (N < 1) throw MethodError("popiel_noakes_forward: need at least 2 data points");
  if (!steps.empty() && static_cast<int>(steps.size()) != N)
    throw MethodError("popiel_noakes_forward: need one step per segment");
  PopielNoakesControls c;
  c.plus.resize(N);
  c.minus.resize(N + 1);
  c.plus[0] = a0;
  c.minus[1] = b1;
  // On a compact space the growth ends at the cut locus (checked in the
  // step); on a Hadamard space (SPD, H^d) nothing stops it, and the control
  // points run off until the curve cannot be evaluated (SPD matrices of
  // condition 1e16). A middle leg longer than kMaxLegRatio data steps is
  // reported as that blow-up, not returned as a curve.
  // (R^m is exact linear arithmetic at any size: the flat recursion (15b) is
  // kept as it is.)
  const bool hadamard = !std::isfinite(M.injectivity_radius()) && !M.is<Euclidean>();
  double step = 0.0;
  if (hadamard)
    for (int k = 0; k < N; ++k) step = std::max(step, M.distance(R[k], R[k + 1]));
  for (int i = 1; i <= N - 1; ++i) {
    try {
      // Uniform times keep the geodesic-symmetry step (exactly C2 on SO(n));
      // a step ratio other than 1 needs the exact step by Newton.
      const double ratio = steps.empty() ? 1.0 : steps[static_cast<std::size_t>(i)] / steps[static_cast<std::size_t>(i - 1)];
      std::tie(c.plus[i], c.minus[i + 1]) =
          ratio == 1.0 ? popiel_noakes_step(M, R[i], c.plus[i - 1], c.minus[i])
                       : popiel_noakes_step(M, R[i - 1], R[i], c.plus[i - 1], c.minus[i], ratio);
      const double leg = M.distance(c.plus[i], c.minus[i + 1]);
      if (hadamard && !(leg <= kMaxLegRatio * step)) {
        std::ostringstream os;
        os << "popiel-noakes: the forward recursion has blown up at knot " << i << " of " << N
           << ": the control leg there is " << leg << ", " << leg / step
           << " times the largest data step (perturbations grow by about 2+sqrt(3) per knot)";
        throw MethodError(os.str());
      }
    } catch (const CutLocusError& e) {
      std::ostringstream os;
      os << "popiel-noakes: the forward recursion reached the cut locus at knot " << i << " of " << N
         << " (control points grow by about 2+sqrt(3) per knot): " << e.what();
      throw CutLocusError(os.str(), e.a(), e.b());
    } catch (const MethodError& e) {
      const std::string what = e.what();
      if (what.rfind("popiel-noakes:", 0) == 0) throw;
      std::ostringstream os;
      os << "popiel-noakes: the forward recursion failed at knot " << i << " of " << N << ": " << what;
      throw MethodError(os.str());
    }
  }
  return c;
}

std::pair<Mat, Mat> popiel_noakes_first_segment(const Manifold& M, const std::vector<Mat>& R, PnStart start,
                                                const std::vector<double>& steps) {
  const int N = static_cast<int>(R.size()) - 1;
  if (N < 2) throw MethodError("popiel_noakes_first_segment: need at least 3 data points");
  if (!M.is_lie_group()) {
    // Without a group structure only the chord start is available in closed
    // form: the first two control points a third and two thirds along the
    // geodesic R_0 -> R_1 (the three-point start needs the inverse of the
    // end-acceleration map, which is dexp on a Lie group).
    if (start == PnStart::ThreePoint)
      throw MethodError("popiel-noakes: the three-point start needs a Lie group; on " + M.name() +
                        " use start: natural-chord");
    return {M.geodesic(R[0], R[1], 1.0 / 3.0), M.geodesic(R[0], R[1], 2.0 / 3.0)};
  }
  auto log_alg = [&](int k) {
    try {
      return Mat(M.to_algebra(R[0], M.log(R[0], R[k])));
    } catch (const CutLocusError& e) {
      throw CutLocusError("popiel-noakes: data points 0 and " + std::to_string(k) +
                              " are on each other's cut locus, so the first segment is undefined: " + e.what(),
                          e.a(), e.b());
    }
  };
  const Mat Q1 = log_alg(1);
  Mat v = Q1, alpha = Mat::Zero(Q1.rows(), Q1.cols());
  if (start == PnStart::ThreePoint) {
    const Mat Q2 = log_alg(2);
    if (steps.empty()) {
      alpha = Q2 - 2.0 * Q1;
      v = 2.0 * Q1 - 0.5 * Q2;
    } else {
      // The parabola through 0, Q1, Q2 at t = 0, h0, h0 + h1, its velocity
      // and acceleration at 0 in units of segment 0's parameter (times h0
      // and h0^2); h0 = h1 gives the uniform formulas.
      const double h0 = steps[0], h1 = steps[1], H = h0 + h1;
      v = h0 * (H / (h0 * h1) * Q1 - h0 / (h1 * H) * Q2);
      alpha = 2.0 * h0 * h0 * (Q2 / (h1 * H) - Q1 / (h0 * h1));
    }
  }
  const Mat A = v / 3.0;
  const Mat a0 = M.exp(R[0], M.from_algebra(R[0], A));
  // Acceleration 6 dexpinv(A)[B - A] = alpha  <=>  B = A + dexp(A)[alpha / 6].
  const Mat B = A + dexp(M, A, Mat(alpha / 6.0));
  const Mat b1 = M.exp(a0, M.from_algebra(a0, B));
  return {a0, b1};
}

}  // namespace c2

std::unique_ptr<Method> make_popiel_noakes() { return std::make_unique<c2::PopielNoakes>(); }

}  // namespace riembez
