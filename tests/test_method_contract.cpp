// The method contract: every registered method, on every space it claims
// (check_manifold), interpolates its data at the knots, agrees between knots
// with an independent evaluation of its own control points, is C1, is C2
// where it claims C2; and the general methods reduce to their flat formulas
// on the one-dimensional spaces S^1, SO(2) and SPD(1), which are isometric
// to (a piece of) R^1.
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "riembez/core/error.hpp"
#include "riembez/curves/bezier.hpp"
#include "riembez/experiments/generators.hpp"
#include "riembez/metrics/metrics.hpp"
#include "riembez/methods/method.hpp"
#include "riembez/methods/paper_composite.hpp"

namespace riembez {
namespace {

const std::vector<std::string> kSpaces = {"R^3", "SO(2)", "SO(3)", "SO(4)", "S^1",     "S^2",
                                          "S^3", "SPD(1)", "SPD(2)", "SPD(3)", "Gr(4,2)", "H^2"};
/// Methods whose curve is C2 at every knot by construction.
const std::set<std::string> kClaimsC2 = {"sa-c2-exact", "popiel-noakes", "riemannian-cubic", "rotation-spline"};
/// Forward recursions (perturbations grow by 2 + sqrt 3 per knot): a typed
/// error (CutLocusError, or an SPD matrix that lost definiteness) is an
/// allowed outcome, counted.
const std::set<std::string> kMayReachCutLocus = {"sa-c2-shoot", "popiel-noakes"};
/// The paper's composite structure, labelled Z1-, Z1+, ... (paper::fill_solution).
const std::set<std::string> kPaperComposite = {"sa-c1",      "sa-c1-local", "sa-c2-printed", "sa-c2",
                                               "sa-c2-exact", "sa-c2-shoot", "msa-ceres"};

InterpolationProblem walk(const std::string& spec, int N, double sigma, std::uint64_t seed) {
  InterpolationProblem p;
  p.manifold = make_manifold(spec);
  p.points = generate_random_walk(*p.manifold, N, sigma, seed, true).points;
  p.t0 = 0.5;
  p.dt = 0.75;
  return p;
}

/// Z^- and Z^+ (indexed j - 1) from a solution's labelled control points.
void paper_controls(const Solution& s, std::vector<Mat>& zm, std::vector<Mat>& zp) {
  for (const auto& [label, m] : s.control_points) (label.back() == '-' ? zm : zp).push_back(m);
}

/// The checks of one solution (the contract, minus the solve).
void check_solution(const std::string& name, const InterpolationProblem& p, const Solution& s) {
  const Manifold& M = *p.manifold;
  const Curve& c = *s.curve;
  std::set<int> moved;
  for (const MovedPoint& m : s.moved_points) moved.insert(m.index);
  // A moved end point on a Hadamard space: the paper's recursion has blown
  // the control points up there (SPD matrices of condition ~1e12, where
  // de Casteljau is accurate to ~1e-4 in any evaluation order and the
  // jets' Cholesky factors can fail). Only the data points are checked.
  const bool blown_up = !s.moved_points.empty() && !std::isfinite(M.injectivity_radius());
  if (blown_up) {
    for (int i = 0; i < p.N(); ++i) EXPECT_LE(M.distance(c.evaluate(p.time(i)), p.points[i]), 1e-9) << i;
    return;
  }
  // At the knots: the curve, and both one-sided jets, pass through the
  // data (the moved end point of the paper's Algorithm 2 excepted).
  for (int i = 0; i <= p.N(); ++i) {
    if (moved.count(i)) continue;
    EXPECT_LE(M.distance(c.evaluate(p.time(i)), p.points[i]), 1e-12) << "knot " << i;
    if (i > 0) {
      EXPECT_LE(M.distance(c.jet(p.time(i), Side::Left).value, p.points[i]), 1e-12) << "knot " << i;
    }
    if (i < p.N()) {
      EXPECT_LE(M.distance(c.jet(p.time(i), Side::Right).value, p.points[i]), 1e-12) << "knot " << i;
    }
  }
  double vmax = 0.0, amax = 0.0;
  for (int i = 0; i <= p.N(); ++i) {
    const CurveJet j = c.jet(p.time(i), i == 0 ? Side::Right : Side::Left);
    vmax = std::max(vmax, M.norm(j.value, j.velocity));
    amax = std::max(amax, M.norm(j.value, j.acceleration));
  }
  // Between the knots: the paper's composite curves against de Casteljau
  // on segments rebuilt from the labelled control points and the data.
  if (kPaperComposite.count(name)) {
    std::vector<Mat> zm, zp, R = p.points;
    paper_controls(s, zm, zp);
    ASSERT_EQ(zm.size(), static_cast<std::size_t>(p.N() - 1));
    for (const MovedPoint& m : s.moved_points) R[static_cast<std::size_t>(m.index)] = m.moved;
    const auto segs = paper::composite_segments(R, zm, zp);
    for (int a = 0; a < p.N(); ++a)
      for (double u : {0.13, 0.5, 0.91}) {
        // At the local parameter the curve itself derives from t.
        const double t = p.time(a) + u * p.dt;
        const Mat ref = de_casteljau(M, segs[static_cast<std::size_t>(a)], (t - p.t0) / p.dt - a);
        EXPECT_LE(M.distance(c.evaluate(t), ref), 1e-12 * (1.0 + vmax)) << "segment " << a << " u " << u;
      }
  }
  // The paper's Algorithm 2 loses C1 where a tie wraps past the
  // injectivity radius, and says so in a note (sa_c2.cpp): measured, not
  // a contract violation.
  bool wrapped = false;
  for (const std::string& n : s.notes) wrapped = wrapped || n.find("leaves the injectivity radius") != std::string::npos;
  for (const KnotDefect& k : knot_defects(c)) {
    if (!wrapped) {
      EXPECT_LE(k.velocity_jump, 1e-9 * (1.0 + vmax)) << "C1 at t = " << k.t;
    }
    if (kClaimsC2.count(name)) {
      EXPECT_LE(k.acceleration_jump, 1e-8 * (1.0 + amax)) << "C2 at t = " << k.t;
    }
  }
}

TEST(MethodContract, EveryMethodOnEverySpaceItClaims) {
  int ran = 0, general_ran = 0, recursion_ran = 0, recursion_failed = 0;
  for (const std::string& name : MethodRegistry::builtin().names()) {
    const Method& method = MethodRegistry::builtin().get(name);
    for (const std::string& spec : kSpaces) {
      // The forward recursions survive only a few knots: N = 4 for them.
      const InterpolationProblem p = walk(spec, kMayReachCutLocus.count(name) ? 4 : 6, 0.2, 42);
      try {
        method.check_manifold(*p.manifold);
      } catch (const MethodError&) {
        continue;  // not claimed
      }
      SCOPED_TRACE(name + " on " + spec);
      Solution s;
      if (kMayReachCutLocus.count(name)) {
        try {
          s = method.solve(p);
          ++recursion_ran;
        } catch (const Error&) {  // typed: the cut locus, or SPD matrices that lost definiteness
          ++recursion_failed;
          continue;
        }
      } else {
        ASSERT_NO_THROW(s = method.solve(p));
      }
      ASSERT_TRUE(s.curve);
      EXPECT_EQ(s.status, "ok");
      ++ran;
      if (kPaperComposite.count(name)) ++general_ran;
      try {
        check_solution(name, p, s);
      } catch (const Error& e) {
        ADD_FAILURE() << "the solution could not be checked: " << e.what();
      }
    }
  }
  // Every general method on every space, plus the SO(3)-only ones there.
  EXPECT_GE(general_ran, 5 * static_cast<int>(kSpaces.size()));
  EXPECT_GE(ran, 60);
  EXPECT_GE(recursion_ran, recursion_failed) << "the forward recursions failed on most spaces";
}

/// The angle of a point of a one-dimensional space, continued from `near`.
double angle_of(const std::string& spec, const Mat& p, double near) {
  double a;
  if (spec == "SPD(1)") return std::log(p(0, 0));
  if (spec == "S^1")
    a = std::atan2(p(1, 0), p(0, 0));
  else
    a = std::atan2(p(1, 0), p(0, 0));  // SO(2): [[c, -s], [s, c]]
  while (a - near > M_PI) a -= 2 * M_PI;
  while (a - near < -M_PI) a += 2 * M_PI;
  return a;
}

Mat point_of(const std::string& spec, double theta) {
  if (spec == "SPD(1)") return Mat::Constant(1, 1, std::exp(theta));
  if (spec == "S^1") {
    Mat p(2, 1);
    p << std::cos(theta), std::sin(theta);
    return p;
  }
  Mat R(2, 2);
  R << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  return R;
}

TEST(MethodContract, OneDimensionalSpacesReduceToTheFlatFormulas) {
  // S^1 (unit circle, arc length), SO(2) with the Frobenius metric (angle
  // times sqrt 2, a constant factor that no method's construction sees) and
  // SPD(1) (log) are flat: every general method must give the R^1 curve of
  // the angles (logs). Spans below pi keep every Log principal.
  Rng rng(9);
  std::vector<double> theta = {0.1};
  for (int k = 0; k < 6; ++k) theta.push_back(theta.back() + 0.25 * (rng.uniform() - 0.3));
  int compared = 0;
  for (const char* name : {"sa-c1", "sa-c1-local", "sa-c2-printed", "sa-c2", "sa-c2-exact", "popiel-noakes",
                           "msa-ceres", "riemannian-cubic"}) {
    const Method& method = MethodRegistry::builtin().get(name);
    // popiel-noakes' control legs grow by 2 + sqrt 3 per knot: on N = 6 they
    // pass pi, where S^1 and SO(2) (only locally isometric to R^1) take the
    // other arc. N = 4 keeps them below.
    const std::size_t count = std::string(name) == "popiel-noakes" ? 5 : theta.size();
    InterpolationProblem fp;
    fp.manifold = make_manifold("R^1");
    for (std::size_t k = 0; k < count; ++k) fp.points.push_back(Mat::Constant(1, 1, theta[k]));
    // popiel-noakes' default start differs between groups and other spaces.
    if (std::string(name) == "popiel-noakes") fp.options.set("start", "natural-chord");
    // The Ceres optimisers solve the same problem in isometric coordinates,
    // but Ceres' stopping rules see ambient norms (|x| differs between the
    // spaces): tight tolerances make both runs reach the optimum itself.
    const bool optimiser = std::string(name) == "msa-ceres" || std::string(name) == "riemannian-cubic";
    if (optimiser) {
      fp.options.set("function_tolerance", "1e-16");
      fp.options.set("parameter_tolerance", "1e-16");
      fp.options.set("gradient_tolerance", "1e-16");
    }
    const Solution ref = method.solve(fp);
    for (const char* spec : {"S^1", "SO(2)", "SPD(1)"}) {
      SCOPED_TRACE(std::string(name) + " on " + spec);
      InterpolationProblem p = fp;
      p.manifold = make_manifold(spec);
      p.points.clear();
      for (std::size_t k = 0; k < count; ++k) p.points.push_back(point_of(spec, theta[k]));
      const Solution s = method.solve(p);
      for (int k = 0; k <= 60; ++k) {
        const double t = p.t0 + (p.N() * p.dt) * k / 60.0;
        const double want = ref.curve->evaluate(t)(0, 0);
        EXPECT_NEAR(angle_of(spec, s.curve->evaluate(t), want), want, optimiser ? 1e-10 : 1e-12) << "t = " << t;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 24);
}

}  // namespace
}  // namespace riembez
