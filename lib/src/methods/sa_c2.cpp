// sa-c2 and sa-c2-printed: the paper's Algorithm 2, a forward C2
// recursion on SO(n) started from Algorithm 1's Z_1^-.
//
// Interpretations (each cites the ERRATA item that forces it):
//  - Z_1^- = Exp_{R_1}(row 1 of X_1), Algorithm 1 in T_{R_1} (lines 1-2;
//    ERRATA 10). Only knot 1 of Algorithm 1 is needed, so only Log_{R_1}(R_k)
//    is computed.
//  - C1 ties: lines 4 and 8 as printed; line 12 uses -3/2 as eq. (4) gives,
//    not the printed -2/3 (ERRATA 9). This is the only fix in the "printed"
//    variant.
//  - Vectors living at different points (ERRATA 12): each tangent vector is
//    moved to the base point of the step (paper::carry): on SO(n) by left
//    trivialisation, H at X -> Z^+ X^T H at Z^+, so that the step is
//    Exp_{Z^+}(Z^+ xi) = Z^+ exp(xi) for the algebra sum xi; on other
//    symmetric spaces (and with option transport: parallel) by parallel
//    transport. In the left-trivialised form, with
//        v1 = W^T (d phi_{R_i})_{Z_i^-}[ alpha'(1, Z_{i-1}^+, Z_i^-) ],
//             W = phi_{R_i}(Z_i^-)  (= Z_i^+ at cubic-cubic knots),
//        v2 = (Z_i^-)^T alpha'(0, Z_i^-, R_i) = log((Z_i^-)^T R_i),
//    (alpha'(1, A, B) = B log(A^T B), alpha'(0, A, B) = A log(A^T B),
//    ERRATA 13; Z_0^+ := R_0 at knot 1):
//      printed (lines 6, 9):   Z_2^-     = Z_1^+ exp( (v1 - 4 v2)/3 )
//                              Z_{i+1}^- = Z_i^+ exp( v1 - 2 v2 )
//      corrected (ERRATA 11):  Z_2^-     = Z_1^+ exp( v1/3 + v2 )
//                              Z_{i+1}^- = Z_i^+ exp( v1 + 2 v2 )
//    On flat space (SO(2), R^m) the corrected forms are exactly (15a) as
//    corrected in ERRATA 5 and (15b); the printed ones are
//    b_2^- = (p_0 + b_1^- + p_1)/3 and b_{i+1}^- = b_{i-1}^+.
//  - The moved end point (ERRATA 6): the paper defines the new R_N only
//    through eq. (18), "for i = 1..N-1", without saying which i (ERRATA 10).
//      printed:   R~_N = Exp_{R_1}(q~_N), q~_N the end point moved by the
//                 section-2 C2 construction (corrected (15a), ERRATA 5) on
//                 the data mapped to T_{R_1} (Theorem 2 works in T_{R_1}).
//                 It ignores the manifold recursion, so knot N-1 is not C2
//                 even on curved data that the recursion would otherwise fit.
//      corrected: R~_N from (15c) lifted exactly as lines 6 and 9 are: flat
//                 (15c) reads p_N = b^+_{N-1} + 3 (b^+_{N-2} - b^-_{N-1})
//                 + 9/2 (p_{N-1} - b^-_{N-1}), so
//                 R~_N = Z_{N-1}^+ exp( 3 v1 + 9/2 v2 ) at knot N-1.
//    Either way R~_N is reported as a moved data point; no other point moves.
//  - Non-uniform times (sa-c2 only): each step is the lift of the flat C2
//    condition in physical time, xi = kappa r^2 v1 + (kappa r^2 + c_i) v2
//    with r = h_i / h_{i-1}, kappa the ratio of the degree factors k(k-1)
//    and c_i the physical-time tie ratio (c2_methods.hpp); r = 1 gives the
//    three corrected lines above. The printed lines are not the flat C2
//    condition at any ratio, so sa-c2-printed has no physical-time form and
//    refuses non-uniform times.
// Whether the result is C2 on curved SO(n) is measured, not assumed
// (tests/test_sa_methods.cpp prints the defects knot by knot).
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "riembez/core/error.hpp"
#include "riembez/geometry/so_n.hpp"
#include "riembez/methods/builtin.hpp"
#include "riembez/methods/c2_methods.hpp"
#include "riembez/methods/flat_paper.hpp"
#include "riembez/methods/paper_composite.hpp"

namespace riembez {
namespace {

class SaC2 : public Method {
 public:
  explicit SaC2(bool printed) : printed_(printed) {}
  std::string name() const override { return printed_ ? "sa-c2-printed" : "sa-c2"; }
  std::string description() const override {
    return printed_ ? "paper Algorithm 2 as printed (only the line-12 tie fixed): forward recursion, end point from "
                      "eq. (18) in T_{R_1}"
                    : "paper Algorithm 2 corrected (ERRATA 11): forward C2 recursion, last data point moved by the "
                      "lifted (15c)";
  }
  int min_N() const override { return 3; }
  std::vector<std::string> option_keys() const override { return {"transport"}; }
  // The printed lines 6 and 9 have no physical-time reading: they are not
  // the flat C2 condition at any step ratio, so there is nothing to scale
  // (parametrisation: unit runs them on the index, as the paper would).
  bool nonuniform_times() const override { return !printed_; }

 protected:
  Solution build(const InterpolationProblem& p) const override {
    const Manifold& M = *p.manifold;
    const std::vector<Mat>& R = p.points;
    const int N = p.N();
    c2::Algorithm2Options options;
    options.printed = printed_;
    options.wraps = c2::Algorithm2Wraps::Record;
    options.reading = paper::vector_reading(M, p.options);
    options.steps = c2::unless_equal(p.nonuniform_steps());
    const c2::Algorithm2Controls z =
        c2::algorithm2_forward(M, R, paper::algorithm1_control(M, R, 1, nullptr, options.steps), options, name());

    std::vector<Mat> Rt = R;
    if (printed_) {
      // Eq. (18) at i = 1: the section-2 construction in T_{R_1}.
      const int rows = R[0].rows(), cols = R[0].cols();
      Eigen::MatrixXd Q(N + 1, rows * cols);
      for (int k = 0; k <= N; ++k)
        Q.row(k) = k == 1 ? Eigen::RowVectorXd::Zero(rows * cols) : paper::flatten(paper::data_log(M, R, 1, k, name()));
      const flat::PaperC2 c2 = flat::c2_paper(Q);
      Rt[N] = M.exp(R[1], paper::from_frame(M, R[1], paper::unflatten(c2.moved_pN, rows, cols)));
      // Re-projected: a product of exps, kept exactly on the manifold.
      Rt[N] = M.project_point(Rt[N]);
    } else {
      Rt[N] = z.moved_end;  // the lifted (15c), re-projected
    }

    // The moved end point must be measurable. The forward recursion grows
    // geometrically, and far out (SPD(3) entries near 1e18 with eigenvalues
    // at the floor) its distance to R_N is not finite in double: that is a
    // failure of the method, not an ok curve whose interpolation error is
    // NaN (found by fuzz_interpolate). Both orders, as the metrics measure
    // from the curve's point.
    for (const double d : {M.distance(Rt[N], R[N]), M.distance(R[N], Rt[N])})
      if (!std::isfinite(d))
        throw InvalidPointError(name() + ": the moved end point is too far from R_" + std::to_string(N) +
                                " to measure (its distance is " + std::to_string(d) +
                                " in double): the forward recursion diverged");

    Solution s;
    paper::fill_solution(s, p, Rt, z.Zminus, z.Zplus);
    s.moved_points.push_back({N, R[N], Rt[N]});
    for (const std::string& w : z.wrapped)
      s.notes.push_back(w + " leaves the injectivity radius (on SO(n): a rotation angle beyond pi): the curve does not follow "
                            "it there (a C1 tie: the curve is not even C1 at that knot)");
    return s;
  }

 private:
  bool printed_;
};

}  // namespace

namespace c2 {

// The one forward loop of Algorithm 2, for sa-c2, sa-c2-printed and
// sa-c2-shoot. The two injectivity policies differ on purpose: shooting
// needs a cheap, conservative feasibility test that rejects a trial before
// it is used (the rotation angle of every vector, Throw), while sa-c2 must
// build the curve the paper's algorithm builds whatever happens and then say
// where it went wrong (Record: an Exp that Log does not invert, the exact
// symptom, on every tie and step).
Algorithm2Controls algorithm2_forward(const Manifold& M, const std::vector<Mat>& R, const Mat& Z1minus,
                                      const Algorithm2Options& options, const std::string& who) {
  const int N = static_cast<int>(R.size()) - 1;
  if (N < 3) throw MethodError(who + ": Algorithm 2 needs N >= 3");
  const paper::VectorReading reading = options.reading ? *options.reading : paper::vector_reading(M, Options());
  const bool printed = options.printed;
  Algorithm2Controls out;
  // The pair (v1, v2) at knot i (1-based), from the previous segment's
  // control points a = Z_{i-1}^+ (or R_0) and b = Z_i^-, at `base`.
  auto knot_vectors = [&](int i, const Mat& a, const Mat& b, const Mat& base) {
    try {
      return paper::recursion_vectors(M, reading, R[i], a, b, base);
    } catch (const CutLocusError& e) {
      std::ostringstream os;
      os << who << ": the recursion reached the cut locus at knot " << i
         << " (its control points have drifted a distance pi apart; see ERRATA 6 and 12): " << e.what();
      throw CutLocusError(os.str(), e.a(), e.b());
    }
  };
  // Record: Exp_p(v) past the injectivity radius (a rotation angle of v
  // beyond pi) makes the curve's next segment start along the principal
  // Log_p of the new point, which is not v, so the tie or step that produced
  // it is not what the curve does. On SO(n) a wrapped C1 tie shows as a
  // velocity jump of exactly 2 (or 3) times 2 pi sqrt 2 at that knot.
  auto record_wrap = [&](const Mat& base, const Mat& v, const std::string& what) {
    if (options.wraps != Algorithm2Wraps::Record || std::isinf(M.injectivity_radius())) return;
    try {
      const Mat back = M.log(base, M.exp(base, v));
      if ((back - v).norm() <= 1e-8 * (1.0 + v.norm())) return;
    } catch (const CutLocusError&) {
    }
    out.wrapped.push_back(what);
  };
  // Throw: refuse a vector the curve's geodesics would not reproduce (beyond
  // the injectivity radius; on SO(n) a rotation angle >= pi).
  auto refuse_wrap = [&](const Mat& base, const Mat& v, int knot, const char* what) {
    if (options.wraps != Algorithm2Wraps::Throw) return;
    const double f = M.injectivity_fraction(base, v);
    if (!(f < 1.0 - so::kCutLocusAngleTol / so::kPi)) {
      std::ostringstream os;
      os << who << ": the recursion left the injectivity radius at knot " << knot << ": " << what << " reaches "
         << f << " of it (on SO(n): rotation angle " << f * so::kPi << " >= pi; ERRATA 6, 12)";
      throw CutLocusError(os.str(), base, M.exp(base, v));
    }
  };
  const std::vector<double> steps = unless_equal(options.steps);
  if (!steps.empty() && (printed || static_cast<int>(steps.size()) != N))
    throw MethodError(who + ": non-uniform steps need the corrected recursion and one step per segment");
  // The corrected step at knot i on non-uniform times (uniform times keep
  // the paper's coefficients as written, bit for bit): the lift of the flat
  // C2 condition in physical time
  //   k_{i-1}(k_{i-1}-1) (a - 2b + p) / h_{i-1}^2 = k_i(k_i-1) (p - 2b^+ + c) / h_i^2
  // solved for c with b^+ - p = c_i (p - b), v1 = a - b, v2 = p - b.
  auto combine = [&](int i, const Mat& v1, const Mat& v2) {
    const double kl = i == 1 ? 2.0 : 3.0, kr = i == N - 1 ? 2.0 : 3.0;
    const double r = steps[static_cast<std::size_t>(i)] / steps[static_cast<std::size_t>(i - 1)];
    const double w = kl * (kl - 1.0) / (kr * (kr - 1.0)) * r * r;
    return Mat(w * v1 + (w - paper::c1_tie_coefficient(i, N, steps)) * v2);
  };
  auto tie = [&](int j, const Mat& zminus) {
    const double c = paper::c1_tie_coefficient(j, N, steps);
    if (options.wraps == Algorithm2Wraps::Record) {
      record_wrap(R[j], Mat(M.log(R[j], zminus) * c), "the C1 tie at knot " + std::to_string(j));
    } else if (options.wraps == Algorithm2Wraps::Throw && c != -1.0) {
      // Through the frame at R_j, as the steps (the vector is the same).
      const Mat v = paper::from_frame(M, R[j], paper::to_frame(M, R[j], Mat(M.log(R[j], zminus) * c)));
      refuse_wrap(R[j], v, j, "the C1 tie");
    }
    return paper::c1_plus(M, R[j], zminus, j, N, steps);
  };
  // A step from `base` along xi (in the frame at base, paper::to_frame).
  auto step = [&](const Mat& xi, const Mat& base, int knot, const char* what, int next) {
    const Mat v = paper::from_frame(M, base, xi);
    refuse_wrap(base, v, knot, what);
    if (next > 0) record_wrap(base, v, "the step to Z_" + std::to_string(next) + "^-");
    return v;
  };

  std::vector<Mat>& Zm = out.Zminus;
  std::vector<Mat>& Zp = out.Zplus;
  Zm.resize(N - 1);
  Zp.resize(N - 1);
  Zm[0] = Z1minus;
  Zp[0] = tie(1, Zm[0]);
  {
    const auto [v1, v2] = knot_vectors(1, R[0], Zm[0], Zp[0]);
    const Mat xi = printed ? Mat((v1 - 4.0 * v2) / 3.0) : steps.empty() ? Mat(v1 / 3.0 + v2) : combine(1, v1, v2);  // line 6
    Zm[1] = M.exp(Zp[0], step(xi, Zp[0], 1, "the step", 2));
  }
  for (int i = 2; i <= N - 2; ++i) {
    Zp[i - 1] = tie(i, Zm[i - 1]);  // line 8
    const auto [v1, v2] = knot_vectors(i, Zp[i - 2], Zm[i - 1], Zp[i - 1]);
    const Mat xi = printed ? Mat(v1 - 2.0 * v2) : steps.empty() ? Mat(v1 + 2.0 * v2) : combine(i, v1, v2);  // line 9
    Zm[i] = M.exp(Zp[i - 1], step(xi, Zp[i - 1], i, "the step", i + 1));
  }
  Zp[N - 2] = tie(N - 1, Zm[N - 2]);  // line 12, with -3/2 (ERRATA 9)
  if (!printed) {
    const auto [v1, v2] = knot_vectors(N - 1, Zp[N - 3], Zm[N - 2], Zp[N - 2]);
    const Mat v = step(steps.empty() ? Mat(3.0 * v1 + 4.5 * v2) : combine(N - 1, v1, v2), Zp[N - 2], N - 1,
                       "the lifted (15c)", 0);
    out.moved_end = M.project_point(M.exp(Zp[N - 2], v));
  }
  return out;
}

}  // namespace c2

std::unique_ptr<Method> make_sa_c2_printed() { return std::make_unique<SaC2>(true); }
std::unique_ptr<Method> make_sa_c2() { return std::make_unique<SaC2>(false); }

}  // namespace riembez
