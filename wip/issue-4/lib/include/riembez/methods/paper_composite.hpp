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
#include <string>
#include <utility>
#include <vector>

#include "riembez/curves/bezier.hpp"
#include "riembez/methods/method.hpp"

namespace riembez::paper {

/// The C1 tie coefficient c_j (Z_j^+ = Exp_{R_j}(c_j Log_{R_j} Z_j^-)).
double c1_tie_coefficient(int j, int N);

/// Z_j^+ from Z_j^- by the C1 tie at knot j.
Mat c1_plus(const Manifold& M, const Mat& Rj, const Mat& Zminus_j, int j, int N);

/// All Z^+ from all Z^-.
std::vector<Mat> c1_plus_from_minus(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zminus);

/// The segments of the composite curve. R may differ from the data (moved
/// end point).
std::vector<std::vector<Mat>> composite_segments(const std::vector<Mat>& R, const std::vector<Mat>& Zminus,
                                                 const std::vector<Mat>& Zplus);

/// Fills solution.curve and solution.control_points.
void fill_solution(Solution& solution, const InterpolationProblem& problem, const std::vector<Mat>& R,
                   const std::vector<Mat>& Zminus, const std::vector<Mat>& Zplus);

/// Flattens an n x n (or m x 1) matrix to a row vector, and back.
Eigen::RowVectorXd flatten(const Mat& m);
Mat unflatten(const Eigen::RowVectorXd& v, int rows, int cols);

/// Log_{R_i}(R_k) in the algebra (left-trivialised), with a cut-locus error
/// that names the data indices i and k (ERRATA 14, Theorem 1's hypothesis).
Mat data_log_algebra(const Manifold& M, const std::vector<Mat>& R, int i, int k, const std::string& who);

/// Algorithm 1 at one knot i (1..N-1): Z_i^- = Exp_{R_i}(sum_k D_ik Log_{R_i} R_k),
/// D = A^{-1} C the Euclidean MSA weights (ERRATA 3, 10).
Mat algorithm1_control(const Manifold& M, const std::vector<Mat>& R, int i);

/// The left-trivialised pair (v1, v2) of Algorithm 2 lines 6 and 9 at knot i
/// (1-based), from the previous segment's control points a = Z_{i-1}^+ (R_0
/// at knot 1) and b = Z_i^- (ERRATA 12, 13):
///   v1 = W^T (d phi_{R_i})_b [ alpha'(1, a, b) ],  W = phi_{R_i}(b),
///   v2 = b^T alpha'(0, b, R_i) = log(b^T R_i).
/// A CutLocusError is rethrown naming `who` and the knot.
std::pair<Mat, Mat> algorithm2_knot_vectors(const Manifold& M, const Mat& Ri, const Mat& a, const Mat& b, int i,
                                            const std::string& who);

/// Control points of Algorithm 2's forward recursion (lines 3-12), started
/// from a given Z_1^- (sa-c2 and sa-c2-printed start from Algorithm 1's;
/// sa-c2-shoot chooses it). `printed` selects the steps as printed (lines 6,
/// 9) or as corrected (ERRATA 11): see sa_c2.cpp for both forms.
struct Algorithm2Controls {
  std::vector<Mat> Zminus, Zplus;  ///< indexed j - 1, j = 1..N-1
  /// The moved end point R~_N from the lifted (15c) at knot N-1,
  ///   R~_N = Z_{N-1}^+ exp(3 v1 + 9/2 v2),
  /// re-projected onto the manifold; empty unless `lifted_end`.
  Mat moved_end;
};
/// `check_injectivity` (off for sa-c2 and sa-c2-printed, which reproduce the
/// paper and let the tests measure what happens): throw a CutLocusError as
/// soon as a vector handed to Exp (a step xi, a C1 tie c Log_{R_j} Z_j^-, or
/// the lifted (15c)) has a rotation angle >= pi. Past that the segment's
/// geodesic is no longer the one the step assumed, so the curve silently
/// stops being C2 (ERRATA 12, 14); sa-c2-shoot must not shoot through it.
Algorithm2Controls algorithm2_forward(const Manifold& M, const std::vector<Mat>& R, const Mat& Z1minus, bool printed,
                                      bool lifted_end, const std::string& who, bool check_injectivity = false);

/// Largest rotation angle of exp(xi) for xi in the algebra (SO(n): the
/// spectral norm of the skew matrix; 0 on flat R^m, which has no cut locus).
double algebra_angle(const Manifold& M, const Mat& xi);

}  // namespace riembez::paper
