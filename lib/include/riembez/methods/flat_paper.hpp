#pragma once
/// @file
/// The Euclidean (R^m) part of Samir & Adouani, "Bezier curves and C2
/// interpolation in Riemannian symmetric spaces", GSI 2019, section 2, with
/// the corrections of /work/shared/paper/ERRATA.md items 1-7.
///
/// Why a separate flat module: section 3 (SO(n)) reduces every step to this
/// Euclidean construction in a tangent space (Algorithm 1 needs one row of
/// D = A^{-1} C, Algorithm 2 is the flat recursion (15a)-(15c) pushed through
/// Exp/Log). Having the flat case exact and tested first lets the manifold
/// code be checked against it on flat SO(2).
///
/// Conventions (all functions):
///  - Data P is (N+1) x m, row k = p_k, k = 0..N, knots t_k = k. A uniform
///    time scaling t0 + k dt changes neither the Bezier control points nor the
///    MSA minimiser, so only unit spacing is implemented.
///  - Segment [0,1] is the quadratic (p_0, b_1^-, p_1); segment [i-1,i],
///    i = 2..N-1, is the cubic (p_{i-1}, b_{i-1}^+, b_i^-, p_i); segment
///    [N-1,N] is the quadratic (p_{N-1}, b_{N-1}^+, p_N).
///  - Bminus, Bplus are (N-1) x m, row j-1 = b_j^-, b_j^+, j = 1..N-1.
///
/// Minimum size: N >= 3 (at least 4 points, m >= 1) for EVERY function. The
/// segment structure needs it: the C1 ties (2) and (4) assume that knot 1 joins
/// a quadratic to a CUBIC and knot N-1 a cubic to a quadratic. With N = 2 both
/// segments are quadratics, knot 1 is a quadratic-quadratic junction, and its
/// C1 tie would be b_1^+ = 2 p_1 - b_1^-, contradicting both (2) and (4); the
/// paper's construction does not exist there. N = 3 is legal and special: it
/// has ONE cubic (p_1, b_1^+, b_2^-, p_2), no cubic-cubic knot, tie (3) is
/// never used, and both interior knots are quadratic-cubic junctions, so the
/// last row of A, C and of the C2 system combines the "row 2" and "row N-1"
/// rules (see msa_matrix_C, c2_exact_matrix).
///
/// Errors: riembez::MethodError for sizes (N < 3, m = 0, mismatched Bminus /
/// Bplus, knot or row index out of range, t outside [0,N]), for any
/// non-finite input, and when the paper's forward recursion (ERRATA 6)
/// overflows to inf instead of returning a silently meaningless curve.
#include <vector>

#include <Eigen/Dense>

namespace riembez::flat {

/// Smallest N (number of segments; N+1 data points) any function accepts.
inline constexpr int kMinSegments = 3;

// ---------------------------------------------------------------------------
// C1 structure
// ---------------------------------------------------------------------------

/// C1 ties, eqs. (2)-(4) (ERRATA 1): equal one-sided velocities at every
/// interior knot. Velocities: quadratic end 2(b2-b1), start 2(b1-b0); cubic
/// end 3(b3-b2), start 3(b1-b0). Hence
///   b_1^+     = 5/3 p_1 - 2/3 b_1^-          (quadratic | cubic, (2))
///   b_i^+     = 2 p_i - b_i^-, i = 2..N-2    (cubic | cubic, (3))
///   b_{N-1}^+ = 5/2 p_{N-1} - 3/2 b_{N-1}^-  (cubic | quadratic, (4)).
/// N >= 3. Returns Bplus, (N-1) x m.
Eigen::MatrixXd c1_plus_from_minus(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus);

// ---------------------------------------------------------------------------
// Minimum mean square acceleration (MSA), eqs. (5)-(14)
// ---------------------------------------------------------------------------

/// The paper's A, eqs. (7)-(10), dense (N-1) x (N-1), N >= 3. Scaling: the
/// energy (5) with the C1 ties substituted is, per coordinate,
/// E(y) = 2 y^T A y - 4 y^T C p + const, so the Hessian of E in
/// y = (b_1^-, ..., b_{N-1}^-) is 4A and grad E = 0 is A Y = C P.
/// Rows: [16 6], [6 36 9], [9 36 9] ..., [9 36]; A is symmetric and strictly
/// diagonally dominant (diagonal vs off-diagonal row sums: 16 > 6, 36 > 15,
/// 36 > 18, 36 > 9), hence SPD and nonsingular.
/// For N = 3: [[16 6], [6 36]].
Eigen::MatrixXd msa_matrix_A(int N);

/// The CORRECT C of the normal equations A Y = C P (ERRATA 3; the printed
/// (11)-(14) repeat A), dense (N-1) x (N+1), columns p_0..p_N, same scaling as
/// msa_matrix_A. Non-zero entries, row r (1-based):
///   r = 1: p_0: 4, p_1: 18;   r = 2: p_1: 15, p_2: 36;
///   r = 3..N-2: p_{r-1}: 18, p_r: 36;   r = N-1: p_{N-2}: 18, p_{N-1}: 33, p_N: -6.
/// For N = 3 the single last row is BOTH "row 2" and "row N-1"; its entries are
/// p_1: 15 (the b_1^+ tie), p_2: 33, p_3: -6. N >= 3.
Eigen::MatrixXd msa_matrix_C(int N);

/// The C1 MSA optimum of eq. (5) (ERRATA 2 corrected energy): Y = A^{-1} C P,
/// returned as Bminus ((N-1) x m). Solved as a tridiagonal system by the
/// Thomas algorithm in O(N m) (stable without pivoting because A is strictly
/// diagonally dominant); no dense matrix is formed. N >= 3.
Eigen::MatrixXd c1_msa_controls(const Eigen::MatrixXd& P);

/// Row i (1-based, 1..N-1) of D = A^{-1} C as a length N+1 vector of weights,
/// so that b_i^- = sum_k D_ik p_k. O(N): A is symmetric, so row i of A^{-1} is
/// the solution z of A z = e_i (one tridiagonal solve), and D_i = C^T z with C
/// banded. Used by the SO(n) Algorithm 1, which needs only
/// Y_i = sum_k D_ik Q_k in the tangent space at R_i (ERRATA 10). The weights
/// sum to 1 (eq. (6)): constant data is reproduced. N >= 3.
Eigen::VectorXd msa_weights_row(int N, int i);

/// The weights of row i of D = A^{-1} C restricted to a window: the entries of
/// A^{-1} decay like rho^|r-i|, rho = 2 - sqrt 3 = 0.268 (the roots of
/// 9 x^2 + 36 x + 9, A's interior rows), so the truncated system (rows and
/// columns i-h..i+h of A, clipped to 1..N-1) gives row i of A^{-1} to
/// O(rho^(2h)) relative, and D_ik for |k - i| <= h + 1 (zero outside). O(h),
/// independent of N. weights(j) is the weight of p_{k_begin + j}.
struct WeightWindow {
  int k_begin = 0;
  Eigen::VectorXd weights;
};
WeightWindow msa_weights_window(int N, int i, int half_width);

/// msa_weights_window(N, i, half_width) for many rows i of one N. A window
/// whose rows i-h..i+h are all interior (3..N-2) meets the same bands
/// [9 36 9] and C rows (18, 36, 0) wherever it lies, so its weights do not
/// depend on i: they are solved once and reused (only k_begin moves), bit for
/// bit what msa_weights_window returns. The windows near the ends are solved
/// each time.
class WeightWindows {
 public:
  WeightWindows(int N, int half_width) : N_(N), h_(half_width) {}
  /// Non-uniform steps (empty: uniform): every window is solved, with
  /// msa_weights_window(steps, i, half_width).
  WeightWindows(int N, int half_width, std::vector<double> steps) : N_(N), h_(half_width), steps_(std::move(steps)) {}
  /// Valid until the next call.
  const WeightWindow& operator()(int i);

 private:
  int N_, h_;
  std::vector<double> steps_;
  WeightWindow interior_, edge_;
  bool have_interior_ = false;
};

/// The half width at which the neglected weights fall below 1e-17 of the
/// largest (rho^32 = 5e-19; 2h + 3 points enter each tangent space).
inline constexpr int kMsaWindowHalfWidth = 32;

/// The MSA energy (5) of the composite curve with Bplus from the C1 ties, in
/// closed form per segment (ERRATA 2): quadratic 4|b0 - 2b1 + b2|^2, cubic
/// 12(|a|^2 + a.b + |b|^2), a = b0 - 2b1 + b2, b = b1 - 2b2 + b3. N >= 3.
double composite_energy(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus);

/// The same energy for arbitrary (not necessarily C1-tied) Bplus, e.g. for a
/// curve whose end point was moved by (15c). N >= 3.
double composite_energy(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus,
                        const Eigen::MatrixXd& Bplus);

// ---------------------------------------------------------------------------
// Evaluation
// ---------------------------------------------------------------------------

/// Value and first and second derivative in t of the composite curve.
struct FlatJet {
  Eigen::RowVectorXd value, d1, d2;
};

/// Evaluates the composite curve at t in [0, N] from the Bernstein formulas.
/// Bplus is used as given (the ties are NOT imposed), so that tests can check
/// the ties rather than assume them. At an interior knot t = k, `right` selects
/// the one-sided limit from segment [k, k+1] (true) or [k-1, k] (false); at
/// t = 0 and t = N only one segment exists and `right` is ignored. N >= 3.
/// Every call validates all of P, Bminus, Bplus (O(N m)), so that a NaN
/// anywhere in the input is reported rather than depending on which segment
/// is sampled.
FlatJet evaluate(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus,
                 const Eigen::MatrixXd& Bplus, double t, bool right);

/// One-sided accelerations at the interior knots 1..N-1 (row k-1 = knot k),
/// from beta_2'' = 2(b0 - 2b1 + b2), cubic beta''(0) = 6(b0 - 2b1 + b2),
/// beta''(1) = 6(b1 - 2b2 + b3).
struct KnotAccelerations {
  Eigen::MatrixXd left, right;
};

/// See KnotAccelerations. Bplus used as given. N >= 3.
KnotAccelerations knot_accelerations(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus,
                                     const Eigen::MatrixXd& Bplus);

// ---------------------------------------------------------------------------
// C2: the paper's construction (15a)-(15c) and the exact alternative
// ---------------------------------------------------------------------------

/// Result of the paper's C2 construction. The curve it describes has data
/// points p_0..p_{N-1} and the NEW end point moved_pN (ERRATA 6).
struct PaperC2 {
  Eigen::MatrixXd Bminus, Bplus;
  Eigen::RowVectorXd moved_pN;
};

/// The paper's section-2 C2 construction: b_1^- = first row of the C1 MSA
/// optimum; then the C2 condition at knot 1,
///   (15a) corrected (ERRATA 5): b_2^- = 1/3 p_0 - 2 b_1^- + 8/3 p_1,
/// the C2 conditions at the cubic-cubic knots i = 2..N-2,
///   (15b): b_{i+1}^- = b_{i-1}^+ + 4 p_i - 4 b_i^-,
/// the C1 ties (2)-(4) for the plus points, and finally the C2 condition at
/// knot N-1 solved for the end point,
///   (15c): p_N = 2 p_{N-1} + 2 b_{N-1}^+ - 6 b_{N-1}^- + 3 b_{N-2}^+.
/// The forward recursion amplifies errors by 2 + sqrt(3) per knot (ERRATA 6),
/// so moved_pN is far from p_N for all but tiny N; this reproduces the paper,
/// it is not a usable interpolant (use c2_exact_controls).
/// `printed_15a = true` uses the printed coefficient -1/2 instead of -2 (for
/// the record: that curve is not C2 at knot 1). N >= 3; throws
/// MethodError if the recursion overflows (N of several hundred).
PaperC2 c2_paper(const Eigen::MatrixXd& P, bool printed_15a = false);

/// The same recursion (with the corrected (15a)) started from a given b_1^-
/// (1 x m), e.g. for shooting on b_1^- so that moved_pN = p_N. Row p_N of P is
/// not used (only checked for finiteness). N >= 3; MethodError as c2_paper.
PaperC2 c2_forward_from(const Eigen::MatrixXd& P, const Eigen::RowVectorXd& b1minus);

/// The square C2 system of ERRATA 7 as a dense (N-1) x (N-1) matrix M (for
/// tests and docs): row k-1 is the C2 condition at knot k written in the
/// unknowns x_j = b_j^-, with the C1 ties substituted:
///   knot 1:             2 x_1 + x_2                 = (p_0 + 8 p_1)/3
///   knot 2 (N >= 4):    2/3 x_1 + 4 x_2 + x_3       = 5/3 p_1 + 4 p_2
///   knot k, 3..N-2:     x_{k-1} + 4 x_k + x_{k+1}   = 2 p_{k-1} + 4 p_k
///   knot N-1 (N >= 4):  x_{N-2} + 3 x_{N-1}         = (6 p_{N-2} + 7 p_{N-1} - p_N)/3
///   knot 2 = N-1 (N = 3): 2 x_1 + 9 x_2             = 5 p_1 + 7 p_2 - p_3.
/// Every row is strictly diagonally dominant (2 > 1, 4 > 5/3, 4 > 2, 3 > 1,
/// 9 > 2), so M is nonsingular (Levy-Desplanques) and the Thomas algorithm
/// needs no pivoting. Each right-hand side's weights sum to the row sum of M
/// (affine invariance). N >= 3.
Eigen::MatrixXd c2_exact_matrix(int N);

/// The right-hand side of the system of c2_exact_matrix, (N-1) x m.
Eigen::MatrixXd c2_exact_rhs(const Eigen::MatrixXd& P);

/// ERRATA 7: keeps every p_k and imposes C2 at all N-1 interior knots; returns
/// Bminus (Bplus from c1_plus_from_minus). One tridiagonal solve, O(N m).
/// N >= 3.
Eigen::MatrixXd c2_exact_controls(const Eigen::MatrixXd& P);

// ---------------------------------------------------------------------------
// Non-uniform times
// ---------------------------------------------------------------------------
//
// Knots t_0 < ... < t_N with steps h_s = t_{s+1} - t_s (`steps`, N values):
// segment s lives on [t_s, t_{s+1}] at local parameter u = (t - t_s)/h_s, so
// its velocity in t is its velocity in u over h_s and its acceleration over
// h_s^2. Everything above is the special case h_s = 1, and a common step
// changes nothing (the ties' ratios are 1; the energy and the C2 rows scale
// by a constant): the uniform functions stay the ones used for uniform data.
//
//  - C1 ties in physical time, knot j joining degrees k_{j-1} | k_j:
//      k_{j-1}/h_{j-1} (p_j - b_j^-) = k_j/h_j (b_j^+ - p_j), so
//      b_j^+ = (1 + c_j) p_j - c_j b_j^-,  c_j = (k_{j-1} h_j) / (k_j h_{j-1}).
//  - MSA energy int_{t_0}^{t_N} |gamma''(t)|^2 dt
//      = sum_s h_s^-3 int_0^1 |beta_s''(u)|^2 du,
//    each term the closed forms of composite_energy. With the ties
//    substituted it is a quadratic form in x = (b_1^-, ..., b_{N-1}^-) whose
//    normal equations A x = C p are tridiagonal in x (x_j enters only the
//    segments j-1 and j), with C's row j on p_{j-1}, p_j, p_{j+1}. A is
//    symmetric positive definite (a sum of squares that is zero only for
//    x = 0 when p = 0: b_1^- sits inside the first quadratic).
//  - C2 in physical time at knot j:
//      beta_{j-1}''(1) / h_{j-1}^2 = beta_j''(0) / h_j^2,
//    also tridiagonal in x. It is not diagonally dominant for every step
//    ratio, so it is solved with partial pivoting.
// The bands are assembled segment by segment from each segment's control
// points written as affine maps of (x_s, x_{s+1}, p_s, p_{s+1}): one rule
// for every row, ends and N = 3 included. Tests hold them to an independent
// dense minimisation of the energy and to the curve's one-sided jets.

/// The velocity at a knot from its neighbours, as vectors there (next =
/// towards the following point, prev = towards the preceding one, steps hl
/// before and hr after): the derivative of the parabola through the three,
/// (hl/hr next - hr/hl prev) / (hl + hr); (next - prev)/2 for unit steps.
/// The starts of the non-uniform solves use it.
template <class V>
V three_point_velocity(const V& next, const V& prev, double hl, double hr) {
  return V((hl / hr * next - hr / hl * prev) / (hl + hr));
}

/// c_j of the C1 tie at knot j (1..N-1) for steps h_0..h_{N-1} (N >= 3).
double c1_tie_ratio(const std::vector<double>& steps, int j);

/// A tridiagonal system with three right-hand-side weights per row: row
/// r = j - 1 reads sub(r) x_{j-1} + diag(r) x_j + sup(r) x_{j+1}
///   = rhs(r, 0) p_{j-1} + rhs(r, 1) p_j + rhs(r, 2) p_{j+1}.
struct StepBands {
  Eigen::VectorXd sub, diag, sup;
  Eigen::MatrixXd rhs;  ///< (N-1) x 3
};

/// The MSA normal equations in physical time (half the energy's Hessian in x
/// and the matching right-hand side). Throws MethodError unless there are at
/// least 3 steps, all finite and > 0.
StepBands msa_step_bands(const std::vector<double>& steps);
/// The C2 conditions in physical time at knots 1..N-1.
StepBands c2_step_bands(const std::vector<double>& steps);

/// The C1 ties in physical time (Bplus from Bminus).
Eigen::MatrixXd c1_plus_from_minus(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus,
                                   const std::vector<double>& steps);
/// The C1 MSA optimum in physical time.
Eigen::MatrixXd c1_msa_controls(const Eigen::MatrixXd& P, const std::vector<double>& steps);
/// Row i (1..N-1) of D = A^{-1} C in physical time: b_i^- = sum_k D_ik p_k.
Eigen::VectorXd msa_weights_row(const std::vector<double>& steps, int i);
/// The windowed row, as msa_weights_window. The decay of A^{-1} depends on
/// the step ratios, so the window widens (doubling) until the weights at its
/// cut ends are below 1e-17 of the largest, or it covers every row.
WeightWindow msa_weights_window(const std::vector<double>& steps, int i, int half_width);
/// The exact C2 interpolant in physical time (Bminus; Bplus from the ties).
Eigen::MatrixXd c2_exact_controls(const Eigen::MatrixXd& P, const std::vector<double>& steps);
/// The velocity at knot i (0..N) of the natural cubic spline through
/// p_0..p_N at the knots of `steps` (all segments cubic, zero acceleration
/// at t_0 and t_N), as weights: m_i = sum_k w_k p_k, per unit time. It is
/// also the minimiser of int |gamma''|^2 dt over the C1 piecewise cubics
/// through the data with free ends (the natural spline is one of them), so
/// it is Algorithm 1's tangent-space solve for natural ends. One
/// tridiagonal solve (the C2 conditions divided by h_{r-1} h_r are
/// symmetric), O(N). The weights sum to 0 (constants have no velocity).
Eigen::VectorXd natural_velocity_weights(const std::vector<double>& steps, int i);
/// int_{t_0}^{t_N} |gamma''(t)|^2 dt of the composite curve with the given
/// Bminus and Bplus.
double composite_energy(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus, const Eigen::MatrixXd& Bplus,
                        const std::vector<double>& steps);

}  // namespace riembez::flat
