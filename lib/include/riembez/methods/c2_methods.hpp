#pragma once
/// @file
/// Three C2 constructions on the data of Samir & Adouani (GSI 2019) and the
/// pieces they share:
///
///  - `sa-c2-exact` (ours, sa_c2_exact.cpp): the paper's segment structure
///    (quadratic first and last segment, cubics inside, the C1 ties of
///    ERRATA 9) with C2 imposed at EVERY interior knot and EVERY data point
///    kept: N-1 unknown control points Z_i^- and N-1 C2 conditions in so(n),
///    one square nonlinear system solved globally by Newton's method with an
///    analytic block-tridiagonal Jacobian (or, as an option, by the
///    fixed-point iteration of Bogfjellmo, Modin & Verdier 2018). It is the
///    manifold version of ERRATA 7 and reduces to flat::c2_exact_controls on
///    SO(2) and R^m.
///  - `sa-c2-shoot` (sa_c2_shoot.cpp): the paper's forward recursion
///    (Algorithm 2 as corrected, c2::algorithm2_forward, sa_c2.cpp) with Z_1^- chosen
///    by NLopt so that the moved end point lands on R_N.
///  - `popiel-noakes` (popiel_noakes.cpp): the all-cubic forward C2 recursion
///    of Popiel & Noakes (J. Approx. Theory 148, 2007) with the exact
///    differential of the geodesic symmetry.
///
/// The key formula (derived in sa_c2_exact.cpp, checked against the exact
/// Taylor2 jets of BezierSpline in tests/test_c2_methods.cpp): on a Lie group
/// with a bi-invariant metric, the geodesic de Casteljau Bezier curve of
/// degree k with control points b_0, b_1, b_2, ... has, at u = 0, in normal
/// coordinates centred at b_0 and left-trivialised there, the acceleration
///     k (k-1) dexpinv(A)[B - A],   A = log(b_0^T b_1),  B = log(b_1^T b_2),
/// where dexpinv(A) = ad_A / (1 - exp(-ad_A)) = I + ad_A/2 + ad_A^2/12 - ...
/// (the inverse of the right-trivialised differential of exp). On flat spaces
/// it is k (k-1) (b_0 - 2 b_1 + b_2). The C2 condition at a cubic-cubic knot
/// written with it is exactly the one of Bogfjellmo, Modin & Verdier (their
/// V_i = -Log_{R_i} Z_i^-).
///
/// Method options (InterpolationProblem::options; every value is checked and
/// a bad one is an InputError naming the key):
///   sa-c2-exact:   start = auto | sa-c1 | window | catmull-rom | zero,
///                  solver = newton | fixed-point (alias bmv), backend = auto |
///                  generic, window (>= 2, default 4), sa_c1_max_N (100),
///                  max_iterations (0 = 50 Newton / 2000 fixed point),
///                  tolerance (1e-13, relative to the mean acceleration;
///                  at the rounding floor within 1e3 of it, sa_c2_exact.cpp).
///                  extra: iterations, residual_evaluations, c2_residual_max,
///                  start_residual_max; trace: one record per iteration.
///   sa-c2-shoot:   algorithm (NLopt name, default LN_BOBYQA), starts (4),
///                  max_evaluations (per start, 1500), tolerance (1e-10, on
///                  d(R~_N, R_N)), seed (1), start = sa-c1 | sa-c2-exact,
///                  continuation = 0 | 1. extra: shoot_residual,
///                  shoot_residual_start, evaluations, starts_used,
///                  sensitivity, nlopt_result [, continuation_stalled_at];
///                  trace: one record per objective evaluation.
///   popiel-noakes: start = three-point | natural-chord. extra:
///                  growth_per_knot, max_control_leg.
///
/// Algebra coordinates used by every Jacobian below: SO(3) the usual
/// w = vee(W) (so |W|_F = sqrt(2) |w|, ERRATA 8); SO(2) the angle; SO(n),
/// n >= 4, W(k, j) for the pairs j < k in lexicographic order (again
/// |W|_F = sqrt(2) |x|); R^m the vector itself.
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "riembez/methods/builtin.hpp"  // the factories
#include "riembez/methods/method.hpp"
#include "riembez/methods/paper_composite.hpp"

namespace riembez {


namespace c2 {

// ---------------------------------------------------------------------------
// Lie-algebra helpers (sa_c2_exact.cpp). Arguments and results are algebra
// elements in the manifold's matrix shape (skew n x n for SO(n), m x 1 for
// R^m), i.e. left-trivialised tangent vectors.
// ---------------------------------------------------------------------------

/// dexpinv(A)[W] = ad_A / (1 - exp(-ad_A)) W: if exp(X) = exp(A) exp(s W)
/// then X = A + s dexpinv(A)[W] + O(s^2). Identity on flat manifolds.
/// SO(3) in closed form; SO(n), n >= 4, through the complex Schur form of A.
Mat dexpinv(const Manifold& M, const Mat& A, const Mat& W);
/// Its inverse dexp(A)[W] = (1 - exp(-ad_A)) / ad_A W: exp(A + s W) =
/// exp(A) exp(s dexp(A)[W]) + O(s^2).
Mat dexp(const Manifold& M, const Mat& A, const Mat& W);

/// Coordinates of an algebra element (see the file comment) and back.
Eigen::VectorXd algebra_coordinates(const Manifold& M, const Mat& xi);
Mat algebra_from_coordinates(const Manifold& M, const Eigen::VectorXd& x);

/// The acceleration at u = 0 of the degree-`degree` geodesic Bezier curve
/// whose first three control points are b0, b1, b2, as an ambient vector at
/// b0 (the CurveJet convention): b0 k(k-1) dexpinv(A)[B - A] (file comment).
/// The acceleration at u = 1 is the same function of the reversed points.
Mat bezier_start_acceleration(const Manifold& M, const Mat& b0, const Mat& b1, const Mat& b2, int degree);

// ---------------------------------------------------------------------------
// The square C2 system of the paper's segment structure (sa-c2-exact)
// ---------------------------------------------------------------------------

/// r_i = acceleration(t_i+) - acceleration(t_i-), i = 1..N-1 (index i-1), in
/// the algebra at R_i, for the composite curve of paper_composite.hpp with
/// the given Z^- and Z^+ from the C1 ties. Zero iff the curve is C2.
/// MethodError unless N >= 3 and Zminus has N - 1 entries.
std::vector<Mat> paper_c2_residuals(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zminus);

/// Which implementation of the Lie-group operations to use: Auto picks the
/// closed-form fixed-size SO(3) path on SO(3); Generic forces the runtime
/// path (complex Schur for SO(n)) everywhere, e.g. to cross-check the two.
enum class LieBackend { Auto, Generic };

/// The residuals stacked ((N-1) d, algebra coordinates) and their Jacobian
/// with respect to x_j, where Z_j^- = R_j exp(x_j) (dense, for tests; the
/// solver keeps the block-tridiagonal blocks). Analytic, except for one term
/// on SO(n), n >= 4 (the derivative of dexpinv(A) in A), which is a central
/// difference.
struct C2Linearisation {
  Eigen::VectorXd residual;
  Eigen::MatrixXd jacobian;
};
C2Linearisation paper_c2_linearisation(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zminus,
                                       LieBackend backend = LieBackend::Auto);

enum class C2Start {
  Auto,        ///< sa-c1 if N <= sa_c1_max_N and it succeeds (no cut locus, solver converges), else Window, else Zero
  SaC1,        ///< the paper's Algorithm 1 (C1 MSA, O(N^2) logs)
  Window,      ///< flat exact C2 (ERRATA 7) in each T_{R_i} on a window of neighbours, O(N window) logs
  CatmullRom,  ///< velocity (Log_{R_i} R_{i+1} - Log_{R_i} R_{i-1}) / 2 at each knot, 2 logs per knot
  Zero,        ///< Z_i^- = R_i (zero velocities), the initial guess of Bogfjellmo, Modin & Verdier's code
};
enum class C2Solver {
  Newton,      ///< Newton with backtracking on |r|^2, block-tridiagonal solve
  FixedPoint,  ///< Bogfjellmo, Modin & Verdier's x <- x - r / (flat diagonal), i.e. V <- V + residual/4
};

/// The physical-time factors of the C2 system for segment durations
/// h_0..h_{N-1} (empty: uniform times, the paper's ties and unit factors).
/// The steps are divided by their mean first: the system's solution does
/// not change with a common time scale, and its residuals keep the size of
/// the uniform system's (the tolerance is the same). Knot i's condition is
///   acc_right(i) / h_i^2 = acc_left(i) / h_{i-1}^2
/// (accelerations per unit of the local parameter), and the C1 ties are
/// the physical-time ones (paper::c1_tie_coefficient with steps).
struct KnotScales {
  KnotScales() = default;
  KnotScales(int N, const std::vector<double>& steps);
  bool uniform() const { return steps.empty(); }
  std::vector<double> steps;  ///< normalised h_s (empty: uniform)
  std::vector<double> tie;    ///< c_j, index j - 1
  /// 1 / h_i^2 and 1 / h_{i-1}^2 of knot i, index i - 1 (1 when uniform).
  std::vector<double> right, left;
};

struct ExactC2Options {
  /// Segment durations for non-uniform times (InterpolationProblem::
  /// nonuniform_steps); empty: uniform.
  std::vector<double> steps;
  C2Start start = C2Start::Auto;
  C2Solver solver = C2Solver::Newton;
  LieBackend backend = LieBackend::Auto;
  int window = 4;          ///< neighbours on each side for C2Start::Window
  int sa_c1_max_N = 100;   ///< C2Start::Auto uses sa-c1 only up to this N
  int max_iterations = 0;  ///< 0: 50 for Newton, 2000 for the fixed point
  /// Converged when max_i |r_i|_F <= tolerance * max(1, mean one-sided
  /// acceleration norm).
  double tolerance = 1e-13;
};

struct ExactC2Result {
  std::vector<Mat> Zminus, Zplus;  ///< indexed j - 1
  bool converged = false;
  bool evaluated = false;        ///< the start could be evaluated; if not, Zminus is the start and
                                 ///< residual_max = start_residual_max = +inf
  int iterations = 0;            ///< Newton steps (or fixed-point sweeps) taken
  int residual_evaluations = 0;  ///< including line-search trials and Jacobian builds
  double residual_max = std::numeric_limits<double>::infinity();  ///< max_i |r_i|_F of the returned Zminus
  double start_residual_max = std::numeric_limits<double>::infinity();
  double tolerance_abs = 0.0;  ///< the absolute threshold used
  std::string start_used;      ///< "sa-c1", "window", "catmull-rom", "zero"
  std::vector<IterationRecord> trace;
  std::vector<std::string> notes;
};

/// Solves the square C2 system. Throws MethodError for N < 3, CutLocusError
/// if the START cannot be formed (consecutive data points a distance pi
/// apart). A solver that stalls returns converged = false with its best
/// iterate (still a C1 interpolant): Newton's last accepted iterate (each
/// decreases |r|^2), the fixed point's iterate of least max |r_i|_F; with
/// C2Start::Auto, the best of all the starts tried.
ExactC2Result solve_paper_c2(const Manifold& M, const std::vector<Mat>& R, const ExactC2Options& options = {});

/// The C2 system of the paper's composite curve on a geometry without the
/// Lie structure (sa_c2_exact_generic.cpp): residuals r_i (coordinates of
/// the acceleration jump at R_i) and, with `jacobian`, the exact blocks
/// dr_i/dx_{i-1}, dr_i/dx_i, dr_i/dx_{i+1}, for Z_j^- = Exp_{R_j}(B_j x_j) in
/// the orthonormal coordinates of T_{R_j}. CutLocusError if a log of the
/// curve is not unique. With `values` false only the blocks are written
/// (r, rmax, sumsq and acc_scale are left as they were): the residual's own
/// pass is about a third of the cost, and Newton already has it.
struct GenericC2Eval {
  std::vector<Eigen::VectorXd> r;
  std::vector<Eigen::MatrixXd> lower, diag, upper;
  double rmax = 0.0, sumsq = 0.0, acc_scale = 0.0;
};
void generic_c2_evaluate(const Manifold& M, const std::vector<Mat>& R, const std::vector<Eigen::VectorXd>& x,
                         bool jacobian, GenericC2Eval& out, bool values = true, const KnotScales& scales = {});

/// End conditions other than the paper's: every segment a cubic,
/// (R_s, Z_s^+, Z_{s+1}^-, R_{s+1}), with the physical-time C1 ties
/// Log_{R_j} Z_j^+ = -(h_j / h_{j-1}) Log_{R_j} Z_j^- at the interior knots.
///  - Natural: unknowns at knots 0..N (Z_0^+ = Exp_{R_0}(B_0 x_0), Z_N^- =
///    Exp_{R_N}(B_N x_N)); rows: zero acceleration at t_0, C2 at knots
///    1..N-1, zero acceleration at t_N.
///  - Clamped: Z_0^+ = Exp_{R_0}(h_0 v_0 / 3), Z_N^- = Exp_{R_N}(-h_{N-1} v_N / 3)
///    from the given end velocities; unknowns and rows at knots 1..N-1.
///  - Periodic: R_N is R_0; unknowns at knots 1..N (knot N's Z_N^- sits at
///    R_0), Z_0^+ tied to it across the seam with -h_0 / h_{N-1}; rows: C2
///    at knots 1..N, knot N the seam. The Jacobian is block tridiagonal
///    with two corner blocks.
/// Rows are accelerations per unit of the normalised time (KnotScales).
struct CubicEnds {
  EndKind kind = EndKind::Natural;
  KnotScales scales;           ///< normalised steps (never empty here: uniform times give ones)
  Mat start_vector, end_vector;  ///< Clamped: Log_{R_0} Z_0^+ and Log_{R_N} Z_N^- (ambient)
  int unknowns(int N) const { return kind == EndKind::Natural ? N + 1 : kind == EndKind::Clamped ? N - 1 : N; }
  /// The knot of unknown u, and the unknown of knot j (-1: none).
  int knot_of(int u) const { return kind == EndKind::Natural ? u : u + 1; }
  int unknown_of(int j, int N) const;
};
struct CubicEndsEval {
  std::vector<Eigen::VectorXd> r;
  std::vector<Eigen::MatrixXd> lower, diag, upper;
  Eigen::MatrixXd corner_upper, corner_lower;  ///< periodic: d r_0 / d x_{n-1}, d r_{n-1} / d x_0
  double rmax = 0.0, sumsq = 0.0, acc_scale = 0.0;
};
/// Residuals (and with `jacobian` the blocks) of the all-cubic system, on
/// any geometry of the type list, Lie groups included (coordinates of
/// tangent_frame at each knot). CutLocusError if a log is not unique.
void cubic_ends_evaluate(const Manifold& M, const std::vector<Mat>& R, const CubicEnds& ends,
                         const std::vector<Eigen::VectorXd>& x, bool jacobian, CubicEndsEval& out);

/// The all-cubic C2 interpolant with natural, clamped or periodic ends
/// (CubicEnds), by Newton from three-point velocities. raw_steps: the
/// segment durations in physical time (dt each for uniform times), which
/// clamped velocities are measured in. Periodic data: the last point is
/// replaced by the first (they agree to validate_problem's 1e-9).
struct CubicEndsResult {
  std::vector<std::vector<Mat>> segments;  ///< (R_s, Z_s^+, Z_{s+1}^-, R_{s+1})
  bool converged = false, evaluated = false;
  int iterations = 0;
  double residual_max = std::numeric_limits<double>::infinity();
  double start_residual_max = std::numeric_limits<double>::infinity();
  double tolerance_abs = 0.0;
  std::vector<IterationRecord> trace;
  std::vector<std::string> notes;
};
CubicEndsResult solve_cubic_ends(const Manifold& M, const std::vector<Mat>& R, const EndConditions& ends,
                                 const std::vector<double>& raw_steps, const ExactC2Options& options = {});

/// The two O(N) starts, as Z^- (indexed j - 1).
std::vector<Mat> window_start(const Manifold& M, const std::vector<Mat>& R, int window,
                              const std::vector<double>& steps = {});
std::vector<Mat> catmull_rom_start(const Manifold& M, const std::vector<Mat>& R, const std::vector<double>& steps = {});

/// Largest rotation angle of exp(xi) for xi in the algebra (SO(n): the
/// spectral norm of the skew matrix; 0 on R^m, which has no cut locus).
double algebra_angle(const Manifold& M, const Mat& xi);

/// Coordinates of a vector v at p (Lie groups: of the algebra element
/// p^-1 v, as algebra_coordinates; else Manifold::to_coordinates), and back.
Eigen::VectorXd coordinates_of_vector(const Manifold& M, const Mat& p, const Mat& v);
Mat vector_from_coordinates(const Manifold& M, const Mat& p, const Eigen::VectorXd& x);

/// `steps` unless they are all equal (then empty): a forward recursion
/// amplifies rounding by 2 + sqrt 3 per knot, so times given one by one at
/// a common step must take the uniform formulas, not their physical-time
/// forms at ratio 1 (equal in exact arithmetic, not in rounding).
inline std::vector<double> unless_equal(const std::vector<double>& steps) {
  for (double h : steps)
    if (h != steps.front()) return steps;
  return {};
}

// ---------------------------------------------------------------------------
// The paper's Algorithm 2 (sa_c2.cpp)
// ---------------------------------------------------------------------------
// The forward recursion of lines 3-12 from a GIVEN Z_1^-: sa-c2 and
// sa-c2-printed run it from Algorithm 1's Z_1^-, sa-c2-shoot from each of
// its trial Z_1^- (ERRATA 11 for the corrected steps, left trivialisation of
// ERRATA 12 by default, the lifted (15c) end point).

struct Algorithm2Controls {
  std::vector<Mat> Zminus, Zplus;  ///< indexed j - 1, j = 1..N-1
  /// R~_N = Z_{N-1}^+ exp(3 v1 + 9/2 v2), re-projected (the corrected
  /// variant only; the printed one's end point is eq. (18), sa_c2.cpp).
  Mat moved_end;
  /// With Algorithm2Wraps::Record: what left the injectivity radius, e.g.
  /// "the C1 tie at knot 3", "the step to Z_4^-", in recursion order.
  std::vector<std::string> wrapped;
};
/// What the recursion does with a vector handed to Exp (a step, a C1 tie, the
/// lifted (15c)) that leaves the injectivity radius: past it the segment's
/// geodesic is not the one the step assumed and the curve silently stops
/// being C2 (ERRATA 12, 14).
enum class Algorithm2Wraps {
  Ignore,  ///< run on
  Throw,   ///< CutLocusError as soon as a vector has rotation angle >= pi (the C1 ties with
           ///< coefficient -1 are the geodesic symmetry and never checked); shooting treats the
           ///< trial as infeasible
  Record,  ///< run on, and list every tie and step whose Exp does not round-trip through Log
           ///< (sa-c2 reports them in its notes)
};
struct Algorithm2Options {
  bool printed = false;  ///< lines 6 and 9 as printed (only the line-12 tie fixed); no moved_end
  Algorithm2Wraps wraps = Algorithm2Wraps::Ignore;
  /// How vectors at different points are combined (paper::vector_reading;
  /// by default the manifold's default).
  std::optional<paper::VectorReading> reading;
  /// Segment durations of non-uniform times (empty: uniform). The corrected
  /// steps are then the physical-time lifts of flat_paper.hpp: at knot i,
  /// joining degrees k_{i-1} | k_i with r = h_i / h_{i-1},
  ///   xi = kappa r^2 v1 + (kappa r^2 + c_i) v2,
  /// kappa = k_{i-1}(k_{i-1}-1) / (k_i(k_i-1)), c_i the C1 tie ratio
  /// (-paper::c1_tie_coefficient). The printed variant has no such form.
  std::vector<double> steps;
};
/// Lines 3-12 of Algorithm 2 from Z_1^-, and (corrected variant) the moved
/// end point. CutLocusError (message naming `who` and the knot) when a log
/// is not unique, and as `options.wraps` says.
Algorithm2Controls algorithm2_forward(const Manifold& M, const std::vector<Mat>& R, const Mat& Z1minus,
                                      const Algorithm2Options& options, const std::string& who);

// ---------------------------------------------------------------------------
// Popiel & Noakes 2007 (popiel_noakes.cpp)
// ---------------------------------------------------------------------------

/// One step of the recursion at the junction P, from the previous cubic's
/// last two inner control points a (= its b_1) and b (= its b_2):
///   next_0 = s_P(b),
///   next_1 = Exp_{next_0}( -ds_P(b)[Log_b a] - 2 Log_{next_0} P ),
/// returned as (next_0, next_1). Throws CutLocusError if a log is not unique
/// or the step vector is longer than the injectivity radius (the geodesic
/// from next_0 to next_1 would then not be the one the step assumed).
std::pair<Mat, Mat> popiel_noakes_step(const Manifold& M, const Mat& P, const Mat& a, const Mat& b);
/// The step for a step ratio r = h_i / h_{i-1} other than 1 (non-uniform
/// times), with Rprev the previous knot: next_0 = Exp_P(-r Log_P b) (the C1
/// tie in physical time) and next_1 the exact solution of the C2 condition
/// in physical time, acc_next(0) = r^2 acc_prev(1) per unit of each
/// segment's parameter (cubic_third_control). CutLocusError as above;
/// MethodError if Newton fails.
std::pair<Mat, Mat> popiel_noakes_step(const Manifold& M, const Mat& Rprev, const Mat& P, const Mat& a, const Mat& b,
                                       double ratio);

/// The covariant acceleration at u = u0 (0 or 1) of the geodesic de
/// Casteljau curve with control points `ctrl` (at least 3), per unit of its
/// parameter, ambient at its end point there; any geometry of the type list
/// (exact: Taylor2 through the scalar-generic geometry).
Mat bezier_end_acceleration(const Manifold& M, const std::vector<Mat>& ctrl, double u0);

/// The third control point c of a cubic (P, Zplus, c, .) whose acceleration
/// at u = 0 (bezier_end_acceleration, ambient at P) is `target`: Newton on
/// the coordinates of Log_P c from `guess` (a vector at P), with the exact
/// Jacobian and backtracking on |residual|, until |residual| <= tolerance
/// max(1, |target|) (at most 30 steps; converged = false if it stalls). The step of a forward C2 recursion whose ties are not the
/// geodesic symmetry (non-uniform times). CutLocusError if a log is not
/// unique.
struct ForwardStep {
  Mat point;
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;
};
ForwardStep cubic_third_control(const Manifold& M, const Mat& P, const Mat& Zplus, const Mat& target,
                                const Mat& guess, double tolerance = 1e-12);

/// All-cubic controls: segment i (i = 0..N-1) is (R_i, plus[i], minus[i+1], R_{i+1});
/// plus has N entries, minus has N + 1 (minus[0] unused, empty).
struct PopielNoakesControls {
  std::vector<Mat> plus, minus;
};
/// The recursion from a given first segment (R_0, a0, b1, R_1); `steps`:
/// the segment durations of non-uniform times (empty: uniform).
PopielNoakesControls popiel_noakes_forward(const Manifold& M, const std::vector<Mat>& R, const Mat& a0, const Mat& b1,
                                           const std::vector<double>& steps = {});

enum class PnStart {
  ThreePoint,    ///< velocity and acceleration at t_0 of the parabola through R_0, R_1, R_2 in T_{R_0}
  NaturalChord,  ///< velocity Log_{R_0} R_1, zero acceleration at t_0
};
/// The first segment's inner control points (a0, b1) for an end condition.
std::pair<Mat, Mat> popiel_noakes_first_segment(const Manifold& M, const std::vector<Mat>& R, PnStart start,
                                                const std::vector<double>& steps = {});

}  // namespace c2
}  // namespace riembez
