#pragma once
// The paper's composite Bezier structure on a manifold (section 3):
//   [t_0, t_1]          quadratic (R_0, Z_1^-, R_1)
//   [t_{i-1}, t_i]      cubic     (R_{i-1}, Z_{i-1}^+, Z_i^-, R_i), i = 2..N-1
//   [t_{N-1}, t_N]      quadratic (R_{N-1}, Z_{N-1}^+, R_N)
// with the C1 ties of ERRATA 9 (eqs. (2)-(4) on the manifold):
//   Z_1^+     = Exp_{R_1}(-2/3 Log_{R_1} Z_1^-)
//   Z_i^+     = Exp_{R_i}(-Log_{R_i} Z_i^-)           (geodesic symmetry)
//   Z_{N-1}^+ = Exp_{R_{N-1}}(-3/2 Log_{R_{N-1}} Z_{N-1}^-)   (the paper's
//               Algorithm 2 line 12 prints -2/3 here; eq. (4) gives -3/2)
// Vectors Zminus / Zplus are indexed j - 1 for j = 1..N-1.
#include <memory>
#include <vector>

#include "riembez/curves/bezier.hpp"
#include "riembez/methods/method.hpp"

namespace riembez::paper {

// `steps`: the segment durations h_0..h_{N-1} of non-uniform times
// (InterpolationProblem::nonuniform_steps); empty for uniform times. The
// ties and weights are then the physical-time ones of flat_paper.hpp.

/// The C1 tie coefficient c_j (Z_j^+ = Exp_{R_j}(c_j Log_{R_j} Z_j^-)):
/// -(k_{j-1} h_j) / (k_j h_{j-1}) for degrees k and steps h.
double c1_tie_coefficient(int j, int N, const std::vector<double>& steps = {});

/// Z_j^+ from Z_j^- by the C1 tie at knot j.
Mat c1_plus(const Manifold& M, const Mat& Rj, const Mat& Zminus_j, int j, int N,
            const std::vector<double>& steps = {});

/// All Z^+ from all Z^-.
std::vector<Mat> c1_plus_from_minus(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zminus,
                                    const std::vector<double>& steps = {});

/// The first knot j whose tied control point Z_j^+ = Exp_{R_j}(c_j Log_{R_j} Z_j^-)
/// reaches the cut locus of R_j (-1: none). Past it the exponential wraps:
/// the segment leaves along another geodesic and the curve is not C1 there.
/// Long steps next to short ones (ties scaled by the step ratio) cause it.
int wrapped_tie(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zminus,
                const std::vector<double>& steps = {});
/// "" or the note a method records for wrapped_tie's knot j.
std::string wrapped_tie_note(int j);

/// The segments of the composite curve. R may differ from the data (moved
/// end point).
std::vector<std::vector<Mat>> composite_segments(const std::vector<Mat>& R, const std::vector<Mat>& Zminus,
                                                 const std::vector<Mat>& Zplus);

/// Fills solution.curve and solution.control_points (the curve reads its
/// inner control points from the latter).
void fill_solution(Solution& solution, const InterpolationProblem& problem, const std::vector<Mat>& R,
                   const std::vector<Mat>& Zminus, const std::vector<Mat>& Zplus);
/// The same, freeing Zminus and Zplus once copied (peak memory at large N).
void fill_solution(Solution& solution, const InterpolationProblem& problem, const std::vector<Mat>& R,
                   std::vector<Mat>&& Zminus, std::vector<Mat>&& Zplus);

/// Flattens an n x n (or m x 1) matrix to a row vector, and back.
Eigen::RowVectorXd flatten(const Mat& m);
Mat unflatten(const Eigen::RowVectorXd& v, int rows, int cols);

/// The frame the paper's vectors are added in: on a Lie group the algebra
/// (v at p -> p^-1 v), elsewhere the ambient tangent space at p itself.
/// Keeping the algebra on groups keeps the SO(n) results bit for bit what
/// they were (the forward recursions amplify any rounding change by
/// 2 + sqrt 3 per knot).
Mat to_frame(const Manifold& M, const Mat& p, const Mat& v);
Mat from_frame(const Manifold& M, const Mat& p, const Mat& xi);

/// Log_{R_i}(R_k) in the frame at R_i, with a cut-locus error that names the
/// data indices i and k (ERRATA 14, Theorem 1's hypothesis). With `length`,
/// |Log_{R_i} R_k| (the distance: the log is the principal one) is stored there.
Mat data_log(const Manifold& M, const std::vector<Mat>& R, int i, int k, const std::string& who,
             double* length = nullptr);

/// How the paper's sums of vectors that live at different points are read
/// (ERRATA 12). On a Lie group the default is the left trivialisation
/// (H at X -> X^T H in the algebra, applied at the new base Y as Y X^T H),
/// the reading the SO(n) results use; on other spaces (and on request,
/// option `transport: parallel`, on groups too) each vector is moved to the
/// base by parallel transport along the minimising geodesic.
enum class VectorReading { LeftTrivialisation, ParallelTransport };
/// From the option `transport` ("left" or "parallel"); InputError for
/// "left" on a space without a group structure or an unknown value.
VectorReading vector_reading(const Manifold& M, const Options& options);
/// The vector v at `from` moved to `to` under `reading`.
Mat carry(const Manifold& M, VectorReading reading, const Mat& from, const Mat& v, const Mat& to);

/// The two vectors of Algorithm 2's step at knot i, both moved to `base`
/// (the point the step is applied at) and given in the frame there (apply
/// the step as Exp_base(from_frame(base, combination))): with a, b the
/// previous segment's last two inner control points (Z_{i-1}^+ or R_0, and
/// Z_i^-),
///   v1 = (d phi_{R_i})_b [alpha'(1, a, b)]  at W = phi_{R_i}(b),
///   v2 = alpha'(0, b, R_i) = Log_b R_i       at b.
std::pair<Mat, Mat> recursion_vectors(const Manifold& M, VectorReading reading, const Mat& Ri, const Mat& a,
                                      const Mat& b, const Mat& base);

/// Theorem 1 assumes the data close enough for the tangent-space solves to
/// mean something: no two points it maps into one T_{R_i} more than pi/2
/// apart (distance in the manifold's metric). Algorithm 1 runs regardless;
/// this records, over the solves it is passed to, where the assumption broke.
struct FarPairs {
  static constexpr double kDistance = 1.5707963267948966;  ///< pi/2
  int solves = 0;          ///< tangent-space solves with at least one far pair
  int pairs = 0;           ///< (i, k) pairs with d(R_i, R_k) > pi/2 and a nonzero weight
  double max_distance = 0.0;
  int max_i = -1, max_k = -1;
  /// "" when no pair was far, else the note sa-c1 records.
  std::string note(int total_solves) const;
};

/// Algorithm 1 at one knot i (1..N-1): Z_i^- = Exp_{R_i}(sum_k D_ik Log_{R_i} R_k),
/// D = A^{-1} C the Euclidean MSA weights (ERRATA 3, 10). With `far`, the
/// pairs (R_i, R_k) used more than pi/2 apart are added to it.
Mat algorithm1_control(const Manifold& M, const std::vector<Mat>& R, int i, FarPairs* far = nullptr,
                       const std::vector<double>& steps = {});

/// Algorithm 1's solve in T_{R_i} for natural ends (all segments cubic): the
/// velocity at knot i (0..N), sum_k w_k Log_{R_i} R_k with the weights of
/// flat::natural_velocity_weights (`steps`: the segment durations, never
/// empty), a tangent vector at R_i per unit time.
Mat algorithm1_natural_velocity(const Manifold& M, const std::vector<Mat>& R, int i, const std::vector<double>& steps,
                                FarPairs* far = nullptr);

/// The same with the weights of flat::msa_weights_window: only the 2h + 3
/// points R_k with |k - i| <= h + 1 are mapped into T_{R_i} (sa-c1-local).
/// O(h) logs per knot instead of O(N); equal to algorithm1_control up to the
/// neglected weights (< 1e-17 relative at h = flat::kMsaWindowHalfWidth).
Mat algorithm1_control_local(const Manifold& M, const std::vector<Mat>& R, int i, int half_width,
                             FarPairs* far = nullptr, const std::vector<double>& steps = {});

/// algorithm1_control_local at every knot, Z_1^- .. Z_{N-1}^- in order, with
/// the work the knots share done once: the interior windows' weights
/// (flat::WeightWindows) and, on SO(3) with half widths up to 128, the log
/// of each pair of points (Log_{R_k} R_i is -Log_{R_i} R_k in the algebra),
/// in unit quaternions.
/// Equal to the knot-by-knot calls to round-off; the same pair is named if
/// one is on the cut locus, and `far` is kept the same way.
std::vector<Mat> algorithm1_controls_local(const Manifold& M, const std::vector<Mat>& R, int half_width,
                                           FarPairs* far = nullptr, const std::vector<double>& steps = {});

}  // namespace riembez::paper
