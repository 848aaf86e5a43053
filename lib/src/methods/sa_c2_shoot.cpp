// sa-c2-shoot (ours): the paper's forward recursion (Algorithm 2 as
// corrected in ERRATA 11, read by left trivialisation, ERRATA 12: the same
// step as sa-c2: c2::algorithm2_forward of sa_c2.cpp) with Z_1^- no longer taken from
// Algorithm 1 but chosen so that the moved end point R~_N of the lifted
// (15c) lands on the data point R_N: a shooting method on
//     min_xi  f(xi) = d( R~_N(Z_1^- = Exp_{R_1}(R_1 xi)), R_N )^2,  xi in so(n),
// solved with NLopt (default LN_BOBYQA, derivative free; any NLopt algorithm
// by name, e.g. LN_NELDERMEAD, LN_SBPLX, or LD_LBFGS / LD_SLSQP with a
// central-difference gradient). f is d-dimensional (d = dim so(n)) and zero at
// a solution; NLopt stops at f <= tolerance^2 (stopval).
//
// Starts: xi_0 = log(R_1^T Z_1^-) of Algorithm 1 (sa-c1's Z_1^-; option
// start=sa-c2-exact takes the Z_1^- of our exact C2 solution instead, a
// near-solution), then seeded random perturbations of xi_0 of growing size.
// Non-uniform times: the recursion's physical-time steps (sa_c2.cpp) and
// starts (Algorithm 1, or the exact C2 solve, in physical time); on R^m a
// converged shot is then sa-c2-exact's curve (tests/test_times.cpp).
// Every trial runs the recursion with algorithm2_forward's
// injectivity check: a trial whose steps pass angle pi is infeasible (the
// curve would silently stop being C2 there), not a solution. The initial trust
// radius is scaled by the measured sensitivity S = |d R~_N / d xi| at xi_0
// (a central difference): R~_N depends on xi through N - 2 steps of a
// recursion that amplifies by about 2 + sqrt(3) each (ERRATA 6), so S grows
// like 3.73^N and a unit trust radius would be absurd beyond a few knots.
//
// Where it must fail, and why (recorded by tests/test_c2_methods.cpp as a
// curve over N, not hidden). Two limits, both set by the 2 + sqrt(3) growth:
//  - Feasibility. Only the Z_1^- whose recursion stays inside the
//    injectivity radius at every knot give a C2 curve; they form an island of
//    radius ~ pi (2 + sqrt 3)^-N around the solution (outside it the
//    objective is a flat penalty, 2 n pi^2 + 1, above any squared distance
//    on SO(n), and NLopt has nothing to follow). A start at distance delta
//    from the solution works only while delta < pi 3.73^-N: Algorithm 1's
//    Z_1^- (delta ~ 0.1) to N ~ 4, sa-c2-exact's (delta ~ 1e-3, the
//    first-order error of the paper's degree-changing steps) to N ~ 7.
//  - Precision. xi is known to ~1e-16 |xi|, so the attainable d(R~_N, R_N)
//    is ~1e-16 |xi| S with S ~ 3.73^N: below 1e-10 only up to N ~ 13.
// Measured on SO(3) random walks (sigma 0.3 / 1.0, one seed per N, N = 3..40,
// tolerance 1e-10): last success at N = 4 / 4 from sa-c1's Z_1^-, 7 / 6 from
// sa-c2-exact's, and 12 / 11 with continuation (sigma 1.0 with misses at
// N = 8 and 12), which then meets the precision floor at N = 13-15
// (d = 2e-10 .. 4e-9). Every N >= 16 fails with every start.
//
// Output: the recursion's curve at the best xi found, with R~_N reported as
// the moved data point (interp_err_last = shoot_residual); status "ok" if
// d(R~_N, R_N) <= tolerance, else "not_converged" with the residual in the
// notes. extra: shoot_residual, evaluations, starts_used, sensitivity (at the
// best xi), nlopt_result (of the last run). Every objective evaluation is a
// trace record (cost = f, step_norm = |xi - xi_0|_F).
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <nlopt.hpp>

#include "riembez/core/error.hpp"
#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/geometry/special_orthogonal.hpp"
#include "riembez/methods/c2_methods.hpp"
#include "riembez/methods/paper_composite.hpp"

namespace riembez {
namespace c2 {
namespace {

using Clock = std::chrono::steady_clock;

/// One shooting problem: data R (R_0..R_K), objective and book-keeping.
/// Trace and evaluation counts are shared by the stages of a continuation.
struct Shooter {
  Shooter(const Manifold& manifold, const std::vector<Mat>& points, std::string name,
          std::vector<IterationRecord>& shared_trace, int& shared_evaluations, Clock::time_point start)
      : M(manifold), R(points), who(std::move(name)), trace(shared_trace), evaluations(shared_evaluations),
        t_start(start) {
    // Above any squared distance on SO(n): 2 sum_j theta_j^2 <= n pi^2. R^m
    // has no cut locus (the recursion never fails there) and no bound.
    // Other compact spaces: dim * r_inj^2 bounds every squared distance.
    if (M.is<SpecialOrthogonal>())
      penalty = 2.0 * M.rows() * so::kPi * so::kPi + 1.0;
    else if (std::isfinite(M.injectivity_radius()))
      penalty = M.dim() * M.injectivity_radius() * M.injectivity_radius() + 1.0;
    else
      penalty = std::numeric_limits<double>::infinity();
  }

  const Manifold& M;
  const std::vector<Mat>& R;
  std::string who;
  std::vector<IterationRecord>& trace;
  int& evaluations;
  Clock::time_point t_start;
  std::vector<double> steps;  ///< segment durations of non-uniform times (empty: uniform)
  Eigen::VectorXd xi0;  ///< the start of this stage (trace step_norm is |xi - xi0|)
  double penalty = 0.0;
  double best_f = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_xi;
  std::string last_error;

  Mat z1(const Eigen::VectorXd& xi) const {
    return M.exp(R[1], vector_from_coordinates(M, R[1], xi));
  }
  /// R~_N for this xi; CutLocusError when the recursion breaks down or leaves
  /// the injectivity radius.
  Mat end_point(const Eigen::VectorXd& xi) const {
    return algorithm2_forward(M, R, z1(xi), {false, Algorithm2Wraps::Throw, std::nullopt, steps}, who).moved_end;
  }
  double objective(const Eigen::VectorXd& xi) {
    double f = penalty;
    try {
      const double d = M.distance(end_point(xi), R.back());
      f = d * d;
    } catch (const CutLocusError& e) {
      last_error = e.what();
    }
    ++evaluations;
    if (f < best_f) {
      best_f = f;
      best_xi = xi;
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - t_start).count();
    trace.push_back({evaluations, f, 0.0, M.norm(R[1], vector_from_coordinates(M, R[1], Eigen::VectorXd(xi - xi0))), elapsed});
    return f;
  }
  /// max_k d(R~_N(xi + h e_k), R~_N(xi - h e_k)) / 2h; 0 if unavailable.
  double sensitivity(const Eigen::VectorXd& xi) const {
    const double h = 1e-7 * (1.0 + xi.norm());
    double s = 0.0;
    for (Eigen::Index k = 0; k < xi.size(); ++k) {
      Eigen::VectorXd xp = xi, xm = xi;
      xp(k) += h;
      xm(k) -= h;
      try {
        s = std::max(s, M.distance(end_point(xp), end_point(xm)) / (2.0 * h));
      } catch (const CutLocusError&) {
        return 0.0;
      }
    }
    return s;
  }
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  auto* sh = static_cast<Shooter*>(data);
  const Eigen::VectorXd xi = Eigen::Map<const Eigen::VectorXd>(x, n);
  const double f = sh->objective(xi);
  if (grad != nullptr) {
    // Central differences (only for the LD_* algorithms).
    const double h = 1e-8 * (1.0 + xi.norm());
    for (unsigned k = 0; k < n; ++k) {
      Eigen::VectorXd xp = xi, xm = xi;
      xp(k) += h;
      xm(k) -= h;
      grad[k] = (sh->objective(xp) - sh->objective(xm)) / (2.0 * h);
    }
  }
  return f;
}

nlopt::algorithm parse_algorithm(const std::string& name) {
  const int a = static_cast<int>(nlopt_algorithm_from_string(name.c_str()));
  if (a < 0 || a >= NLOPT_NUM_ALGORITHMS)
    throw InputError("option 'algorithm'", "unknown NLopt algorithm '" + name + "' (e.g. LN_BOBYQA, LN_NELDERMEAD, "
                                                                             "LN_SBPLX, LD_LBFGS)");
  return static_cast<nlopt::algorithm>(a);
}

struct ShootSettings {
  nlopt::algorithm algorithm = nlopt::LN_BOBYQA;
  int starts = 4;
  int max_evaluations = 1500;
  double tolerance = 1e-10;
  std::uint64_t seed = 1;
};

struct StageResult {
  double f0 = 0.0, S0 = 0.0;
  int starts_used = 0;
  nlopt::result last = nlopt::FAILURE;
};

/// Minimises sh's objective from sh.xi0: `starts` NLopt runs, the first from
/// xi0, the others from seeded random perturbations of growing size
/// step * 10^s, capped at kMaxPerturbation (xi is a rotation vector: a
/// larger jump only lands in another, aliased, part of the ball of radius pi,
/// or outside it).
constexpr double kMaxPerturbation = so::kPi / 2;

StageResult run_stage(Shooter& sh, const ShootSettings& set) {
  StageResult out;
  const int d = static_cast<int>(sh.xi0.size());
  nlopt::algorithm alg = set.algorithm;
  // BOBYQA needs d >= 2 (its quadratic model); use the subplex method on
  // SO(2) and R^1.
  if (d == 1 && alg == nlopt::LN_BOBYQA) alg = nlopt::LN_SBPLX;
  out.f0 = sh.objective(sh.xi0);
  out.S0 = sh.sensitivity(sh.xi0);
  // Trust radius: the step that would move R~_N by its current error,
  // bounded to [1e-15, 0.3] (|xi| is a rotation angle).
  double step = 0.1;
  if (out.S0 > 0.0 && out.f0 < sh.penalty) step = std::sqrt(out.f0) / out.S0;
  step = std::min(0.3, std::max(step, 1e-15 * (1.0 + sh.xi0.norm())));
  const double tol2 = set.tolerance * set.tolerance;
  Rng rng(set.seed);
  for (int s = 0; s < set.starts && !(sh.best_f <= tol2); ++s) {
    ++out.starts_used;
    Eigen::VectorXd x0 = sh.xi0;
    if (s > 0) {
      Eigen::VectorXd u(d);
      for (int k = 0; k < d; ++k) u(k) = rng.normal();
      x0 += u.normalized() * std::min(kMaxPerturbation, step * std::pow(10.0, s));
    }
    nlopt::opt opt(alg, static_cast<unsigned>(d));
    opt.set_min_objective(nlopt_objective, &sh);
    opt.set_stopval(tol2);
    opt.set_maxeval(set.max_evaluations);
    opt.set_xtol_rel(1e-16);
    opt.set_initial_step(std::vector<double>(d, step));
    std::vector<double> x(x0.data(), x0.data() + d);
    double fmin = 0.0;
    try {
      out.last = opt.optimize(x, fmin);
    } catch (const nlopt::roundoff_limited&) {
      out.last = nlopt::ROUNDOFF_LIMITED;
    } catch (const std::invalid_argument& e) {
      // The algorithm and its settings are the user's choice (options
      // 'algorithm', 'max_evaluations', 'tolerance'): bad input, CLI exit 2.
      throw InputError("option 'algorithm'", sh.who + ": NLopt rejected algorithm " +
                                                 nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(alg)) +
                                                 " with these settings (e.g. a global algorithm needs bounds; use a "
                                                 "local derivative-free one such as LN_BOBYQA): " + e.what());
    } catch (const std::runtime_error&) {
      out.last = nlopt::FAILURE;
    }
  }
  return out;
}

/// The start xi_0 for data R: Algorithm 1's Z_1^- or sa-c2-exact's.
Eigen::VectorXd start_coordinates(const Manifold& M, const std::vector<Mat>& R, const std::string& start,
                                  const std::vector<double>& steps) {
  ExactC2Options exact;
  exact.steps = steps;
  const Mat z1 =
      start == "sa-c1" ? paper::algorithm1_control(M, R, 1, nullptr, steps) : solve_paper_c2(M, R, exact).Zminus[0];
  return coordinates_of_vector(M, R[1], M.log(R[1], z1));
}

class SaC2Shoot : public Method {
 public:
  std::string name() const override { return "sa-c2-shoot"; }
  std::string description() const override {
    return "ours: the paper's corrected forward recursion with Z_1^- chosen by NLopt (shooting) so that the moved "
           "end point lands on R_N";
  }
  int min_N() const override { return 3; }
  std::vector<std::string> option_keys() const override {
    return {"algorithm", "starts", "max_evaluations", "tolerance", "seed", "start", "continuation"};
  }
  bool nonuniform_times() const override { return true; }

 protected:
  Solution build(const InterpolationProblem& p) const override {
    const Manifold& M = *p.manifold;
    const std::vector<Mat>& R = p.points;
    const int N = p.N();
    const Options& o = p.options;
    const std::string alg_name = o.get_string("algorithm", "LN_BOBYQA");
    nlopt::algorithm alg = parse_algorithm(alg_name);
    const int starts = o.get_int("starts", 4);
    const int max_evals = o.get_int("max_evaluations", 1500);
    const double tol = o.get_double("tolerance", 1e-10);
    const std::uint64_t seed = static_cast<std::uint64_t>(o.get_int("seed", 1));
    if (starts < 1) throw InputError("option 'starts'", "must be >= 1");
    if (max_evals < 10) throw InputError("option 'max_evaluations'", "must be >= 10");
    if (!(tol > 0.0)) throw InputError("option 'tolerance'", "must be > 0");

    const std::string start = o.get_string("start", "sa-c1");
    if (start != "sa-c1" && start != "sa-c2-exact")
      throw InputError("option 'start'", "expected sa-c1 or sa-c2-exact, got '" + start + "'");
    const bool continuation = o.get_int("continuation", 0) != 0;
    const ShootSettings set{alg, starts, max_evals, tol, seed};

    std::vector<IterationRecord> trace;
    int evaluations = 0;
    const auto t_start = Clock::now();
    // Continuation in N: shoot on R_0..R_K for K = 3, 4, ..., N, each stage
    // from the previous stage's Z_1^-. Adding a data point moves the
    // solution's Z_1^- by ~(2 - sqrt 3)^K (the decay of the stable C2
    // system), while the island of Z_1^- whose recursion stays inside the
    // injectivity radius shrinks like (2 + sqrt 3)^-K: the same rate, so each
    // stage starts inside its island. A stage that fails ends the
    // continuation: the last stage (K = N) is then shot from its best Z_1^-.
    const std::vector<double> steps = unless_equal(p.nonuniform_steps());
    // The first K steps of non-uniform times (empty stays empty).
    auto steps_to = [&](int K) {
      return steps.empty() ? steps : std::vector<double>(steps.begin(), steps.begin() + K);
    };
    Eigen::VectorXd xi = continuation
                             ? start_coordinates(M, std::vector<Mat>(R.begin(), R.begin() + 4), start, steps_to(3))
                             : start_coordinates(M, R, start, steps);
    int stalled_at = -1;
    std::vector<Mat> prefix;
    if (continuation) {
      for (int K = 3; K < N; ++K) {
        prefix.assign(R.begin(), R.begin() + K + 1);
        Shooter stage(M, prefix, name(), trace, evaluations, t_start);
        stage.steps = steps_to(K);
        stage.xi0 = xi;
        (void)run_stage(stage, set);
        if (stage.best_f < stage.penalty) xi = stage.best_xi;
        if (!(stage.best_f <= tol * tol)) {
          stalled_at = K;
          break;
        }
      }
    }
    Shooter sh(M, R, name(), trace, evaluations, t_start);
    sh.steps = steps;
    sh.xi0 = xi;
    const StageResult st = run_stage(sh, set);

    if (!(sh.best_f < sh.penalty)) {
      std::ostringstream os;
      os << name() << ": the forward recursion left the injectivity radius for every one of the " << evaluations
         << " trial Z_1^- (N = " << N << "; ERRATA 6 and 12): " << sh.last_error;
      throw CutLocusError(os.str(), R[1], sh.z1(sh.xi0));
    }
    const Algorithm2Controls z =
        algorithm2_forward(M, R, sh.z1(sh.best_xi), {false, Algorithm2Wraps::Throw, std::nullopt, steps}, name());
    const double residual = std::sqrt(sh.best_f);
    std::vector<Mat> Rt = R;
    Rt[N] = z.moved_end;

    Solution sol;
    paper::fill_solution(sol, p, Rt, z.Zminus, z.Zplus);
    sol.moved_points.push_back({N, R[N], Rt[N]});
    sol.status = residual <= tol ? "ok" : "not_converged";
    {
      std::ostringstream os;
      os << "shooting (" << nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(alg))
         << "): d(R~_N, R_N) = " << residual << " (start " << std::sqrt(st.f0) << ", tolerance " << tol << ") after "
         << evaluations << " evaluations; last stage " << st.starts_used << " start(s) around "
         << (continuation ? "the continuation's" : start + "'s") << " Z_1^-, sensitivity |dR~_N/dxi| ~ " << st.S0
         << " there (0: the recursion breaks down there)";
      sol.notes.push_back(os.str());
      if (!(M.is<Euclidean>() || M.dim() == 1))  // curved (every 1-dimensional space is flat)
        sol.notes.push_back(
            "C2 exactly only at the cubic-cubic knots 2..N-2: at knots 1 and N-1 (where the degree changes: "
            "Algorithm 2's line 6 and the lifted (15c)) the curve is C2 only to first order on this curved space "
            "(exactly only on a flat one); shooting fixes the end point, not these two defects (sa-c2-exact has "
            "none)");
      if (continuation && stalled_at > 0)
        sol.notes.push_back("continuation stalled at N = " + std::to_string(stalled_at));
      if (residual > tol && !sh.last_error.empty())
        sol.notes.push_back("some trial Z_1^- broke the recursion: " + sh.last_error);
    }
    sol.trace = std::move(trace);
    sol.extra["shoot_residual"] = residual;
    sol.extra["shoot_residual_start"] = std::sqrt(st.f0);
    sol.extra["evaluations"] = evaluations;
    sol.extra["starts_used"] = st.starts_used;
    sol.extra["sensitivity"] = sh.sensitivity(sh.best_xi);
    sol.extra["nlopt_result"] = static_cast<double>(st.last);
    if (continuation) sol.extra["continuation_stalled_at"] = stalled_at;
    return sol;
  }
};

}  // namespace

double algebra_angle(const Manifold& M, const Mat& xi) {
  return M.injectivity_fraction(M.identity(), xi) * so::kPi;
}

Eigen::VectorXd coordinates_of_vector(const Manifold& M, const Mat& p, const Mat& v) {
  if (M.is_lie_group()) return algebra_coordinates(M, M.to_algebra(p, v));
  return M.to_coordinates(p, v);
}

Mat vector_from_coordinates(const Manifold& M, const Mat& p, const Eigen::VectorXd& x) {
  if (M.is_lie_group()) return M.from_algebra(p, algebra_from_coordinates(M, x));
  return M.from_coordinates(p, x);
}

}  // namespace c2

std::unique_ptr<Method> make_sa_c2_shoot() { return std::make_unique<c2::SaC2Shoot>(); }

}  // namespace riembez
