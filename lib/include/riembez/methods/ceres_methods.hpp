#pragma once
/// @file
/// The two Ceres-based methods and the ceres::Manifolds they use, on every
/// space of the type list.
///
///  - `msa-ceres` (msa_ceres.cpp): the full Riemannian minimum mean square
///    acceleration C1 composite Bezier. The paper's segment structure
///    (quadratic first and last segment, cubics inside) and C1 ties
///    (ERRATA 9); the free control points Z_1^-, ..., Z_{N-1}^- are optimised
///    by Levenberg-Marquardt on a product of copies of the space (one
///    parameter block each),
///    minimising the discretised covariant acceleration of the curve itself
///    (by default exact at Gauss-Legendre nodes), started from `sa-c1`
///    (paper Algorithm 1); never returns a curve of higher msa than its start.
///  - `riemannian-cubic` (riemannian_cubic.cpp): the yardstick. A discrete
///    Riemannian cubic spline: the curve on a fine grid of K points per
///    segment, the data points fixed exactly (constant parameter blocks),
///    minimising the same discrete acceleration; its Solution.curve is a
///    C2 piecewise quintic Hermite in normal coordinates through the grid.
///
/// Discrete acceleration (Boumal & Absil 2011): on a grid g_0, ..., g_M
/// with step h,
///     a_j = [ Log_{g_j} g_{j+1} + Log_{g_j} g_{j-1} ] / h^2   in T_{g_j},
/// whose norm is the covariant acceleration's to O(h^2). On SO(n) it is
/// computed left-trivialised, a_j = [ l_j - l_{j-1} ] / h^2 with
/// l_j = log(g_j^T g_{j+1}) (the same vector, as log(X^T) = -log(X) for the
/// principal log); on R^m, a_j = (x_{j+1} - 2 x_j + x_{j-1}) / h^2. The
/// residual of sample j is sqrt(w_j h) times the orthonormal coordinates of
/// a_j at g_j (Manifold::to_coordinates; on SO(n) SpecialOrthogonal::vee of
/// the algebra element), so that sum |r_j|^2 = sum_j w_j h |a_j|^2
/// approximates int |D_t gamma'|^2 dt in the space's metric.
///
/// msa-ceres integrates per segment (each residual depends on one segment's
/// control points: block-tridiagonal normal equations), by default with the
/// EXACT covariant acceleration at K Gauss-Legendre nodes (second-order
/// forward-mode in u through the de Casteljau, then the space's
/// covariant_acceleration of that ambient jet; exact on flat spaces,
/// spectrally accurate on curved ones), optionally ("fd") with the geodesic finite
/// differences above on K+1 samples per segment, not across the knots where
/// the C1 composite's acceleration jumps (see msa_ceres.cpp for why "gauss"
/// is the default: the O(h^2) bias of "fd" exceeds the gain over sa-c1).
/// riemannian-cubic sums the finite differences over every interior grid
/// point, knots included, w = 1 (the standard global Boumal-Absil energy);
/// its continuous limit is C2, so the knot stencils are accurate, and its
/// natural end conditions (zero end acceleration) make the missing end terms
/// O(h^3).
///
/// Options (Options in method.hpp):
///   msa-ceres:        discretisation ("gauss" (default) or "fd"),
///                     samples_per_segment (K >= 2: Gauss nodes, default 8;
///                     "fd" intervals, default 16), start ("sa-c1"
///                     (default; the local start if sa-c1 hits the cut
///                     locus) or "local" (Catmull-Rom-like controls)),
///                     max_iterations (200), function_tolerance (1e-12),
///                     gradient_tolerance (1e-12), parameter_tolerance
///                     (1e-10), num_threads (1).
///   riemannian-cubic: points_per_segment (K, default 32, >= 2),
///                     start ("sa-c1" (default; sampled, falls back to
///                     geodesic when sa-c1 fails) or "geodesic"), and the
///                     same solver options with defaults max_iterations 200,
///                     function_tolerance 1e-13, gradient_tolerance 1e-14,
///                     parameter_tolerance 1e-12.
/// Both report Solution.trace (one IterationRecord per Ceres iteration,
/// iteration 0 = the start: cost = the discrete energy, i.e. 2 x Ceres'
/// cost, gradient_norm = 2 x Ceres' gradient norm, step_norm, elapsed_s).
/// Solution.extra:
///   msa-ceres:        msa_discrete (of the returned curve), msa_discrete_start,
///                     msa_start and msa_final (the msa metric of the start
///                     and of the returned curve), msa_ratio_to_start (their
///                     ratio: msa(msa-ceres) / msa(sa-c1) when
///                     start_is_sa_c1 = 1), msa_optimised (the optimised
///                     curve's msa, also when it was rejected), iterations,
///                     converged, returned_start, start_is_sa_c1,
///                     samples_per_segment. Status "ok" when Ceres
///                     converged (a worse optimum returns the start, with
///                     returned_start = 1 and a note); "not_converged" when
///                     Ceres failed or hit its iteration cap.
///   riemannian-cubic: msa_discrete, msa_discrete_start, iterations,
///                     converged, start_is_sa_c1, points_per_segment. Status
///                     "not_converged" unless Ceres reports CONVERGENCE.
///
/// Accuracy of the yardstick (tests/test_ceres_methods.cpp): with K points
/// per segment the discrete energy converges at O(K^-2) (1.3e-3 relative
/// below the limit at K = 32) and the msa metric of its curve at ~O(K^-3)
/// (6e-5 above it at K = 32); on R^m and SO(2) both tend to the natural
/// cubic spline's energy. Raise points_per_segment when ratios closer to 1
/// than ~1e-4 matter.
///
/// Cost: linear in N (sparse normal equations; measured exponent ~1.0 for
/// N = 10..640 on SO(3)). On SO(n), n >= 4, the Jets go through the Pade
/// exp and the Cayley / inverse-scaling-and-squaring log on dynamic-size
/// matrices: ~15x (n = 4) and ~50x (n = 5) the SO(3) time per Jacobian; on
/// SPD(n) and Gr(n,k) through the Pade exp and the inverse scaling and
/// squaring log on Jets as well.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <ceres/manifold.h>

#include "riembez/curves/curve.hpp"
#include "riembez/methods/builtin.hpp"  // the factories
#include "riembez/methods/method.hpp"

namespace ceres {
class CostFunction;
class Problem;
}  // namespace ceres

namespace riembez {


/// The ceres::Manifolds (so_manifold_ceres.cpp). Ambient parameterisation:
/// a point's matrix stored COLUMN-MAJOR (x[i + rows j] = X(i, j)), the
/// memory layout of Eigen's default matrices, so a riembez Mat's data() is a
/// parameter block as it stands. Tangent coordinates: the space's own
/// orthonormal coordinates (Manifold::to_coordinates), so the step norms,
/// gradients and residual norms Ceres reports are in the space's metric.

/// SO(n), n >= 2: the fast path. Right perturbation
///     Plus(R, delta) = R exp(hat(delta)),   Minus(R2, R1) = vee(log(R1^T R2)),
/// hat and vee those of SpecialOrthogonal (the basis E_k documented there:
/// Frobenius-orthonormal, so for SO(2) delta = sqrt(2) theta, theta the
/// counter-clockwise angle, and for SO(3) delta = sqrt(2) (w_z, -w_y, w_x)
/// with W = hat3(w)).
///
/// Jacobians at delta = 0 (analytic): PlusJacobian is the n^2 x d matrix P
/// with column k = vec(R E_k) (Ceres layout: row-major); MinusJacobian is
/// P^T (d/dY vee(log(R^T Y)) at Y = R is Y -> <R E_k, Y>_F). P^T P = I for
/// orthogonal R. Minus of a matrix slightly off SO(n) (Ceres' numeric checks
/// perturb the ambient matrix) uses the skew part of the log series, whose
/// derivative at Y = R is the same projection.
class SpecialOrthogonalManifold final : public ceres::Manifold {
 public:
  explicit SpecialOrthogonalManifold(int n);
  int n() const { return n_; }
  int AmbientSize() const override { return n_ * n_; }
  int TangentSize() const override { return n_ * (n_ - 1) / 2; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool RightMultiplyByPlusJacobian(const double* x, int num_rows, const double* ambient_matrix,
                                   double* tangent_matrix) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

  /// P(R): n^2 x d, column k = vec(R E_k) (column-major vec). Orthonormal
  /// columns for orthogonal R.
  static Mat tangent_basis(const Mat& R);

 private:
  int n_;
};

/// Any other space, through its runtime Manifold:
///     Plus(X, delta) = Exp_X(from_coordinates(X, delta)),
///     Minus(Y, X) = to_coordinates(X, Log_X(Y)),
/// PlusJacobian = B(X) and MinusJacobian = C(X) of tangent_frame (exact at
/// delta = 0: d/d delta Exp_X(B delta) = B; C B = I). Minus across the cut
/// locus, and a Plus whose point is not valid, return false (Ceres rejects
/// the step). Holds a reference: the Manifold must outlive it.
class GeometryManifold final : public ceres::Manifold {
 public:
  explicit GeometryManifold(const riembez::Manifold& M) : M_(M) {}
  int AmbientSize() const override { return M_.rows() * M_.cols(); }
  int TangentSize() const override { return M_.dim(); }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

 private:
  const riembez::Manifold& M_;
};

/// The ceres::Manifold for points of `M`: SpecialOrthogonalManifold for SO(n),
/// ceres::EuclideanManifold of size m for R^m, GeometryManifold otherwise
/// (holding a reference to M).
std::unique_ptr<ceres::Manifold> make_ceres_manifold(const Manifold& M);

/// The maps between a block's tangent coordinates and its ambient entries
/// that the cost functions use (tangent_frame, or P(R) and P(R)^T on SO(n),
/// bit for bit the Jacobians of the ceres::Manifold above).
TangentFrame ceres_tangent_frame(const Manifold& M, const Mat& X);

/// Pieces shared by the two methods and exposed for the tests. All Ceres
/// automatic differentiation (ceres::Jet through the scalar-generic
/// geometry) is in msa_ceres.cpp, the only slow-to-compile file.
namespace ceres_detail {

/// Solver settings read from the method options (keys max_iterations,
/// function_tolerance, gradient_tolerance, parameter_tolerance, num_threads;
/// InputError naming the key on a bad value).
struct SolverSettings {
  int max_iterations = 200;
  double function_tolerance = 1e-12;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;
  int num_threads = 1;
};
SolverSettings read_solver_settings(const Options& options, const SolverSettings& defaults);

/// What one Ceres solve did. Energies are 2 x Ceres' cost.
struct SolveReport {
  bool usable = false;     ///< Ceres did not fail (CONVERGENCE or NO_CONVERGENCE)
  bool converged = false;  ///< CONVERGENCE
  int iterations = 0;      ///< successful + unsuccessful steps
  double initial_energy = 0.0, final_energy = 0.0;
  std::string message;        ///< Ceres' termination message
  std::string linear_solver;  ///< e.g. "SPARSE_NORMAL_CHOLESKY (SUITE_SPARSE)"
};

/// Levenberg-Marquardt with SPARSE_NORMAL_CHOLESKY on SuiteSparse (Eigen's
/// sparse Cholesky if Ceres was built without SuiteSparse, said in
/// linear_solver), silent; appends one IterationRecord per iteration to
/// `trace` (iteration 0 = the start).
SolveReport solve_least_squares(ceres::Problem& problem, const SolverSettings& settings,
                                std::vector<IterationRecord>* trace);
/// After a solve with the cost functions of this file: rethrows, as it was
/// thrown, the first bug a cost function kept (anything but a cut locus:
/// no exception may cross Ceres, so they keep it); and when Ceres failed
/// with a cut locus among its evaluations, throws that CutLocusError with
/// "<method>: Ceres failed (...) on the cut locus: " in front. A cut locus
/// at a rejected trial step of a usable solve is routine and ignored.
void check_solve(const ceres::Problem& problem, const SolveReport& rep, const std::string& method);
/// sol.extra["msa_discrete_start"] = the report's start energy, or, when
/// Ceres failed before evaluating the start (initial_cost -1), a note that
/// it is unknown.
void record_start_energy(const SolveReport& rep, Solution& sol);

/// The two discretisations of the msa-ceres energy (msa_ceres.cpp).
enum class MsaDiscretisation { Gauss, FiniteDifference };

/// Segment durations: one knot spacing dt (uniform times; a double converts
/// to this) or h_0..h_{N-1} (non-uniform times: each segment's energy and
/// tie in physical time).
struct SegmentSteps {
  SegmentSteps(double spacing = 1.0) : dt(spacing) {}  // NOLINT: implicit, uniform
  explicit SegmentSteps(std::vector<double> steps) : h(std::move(steps)) {}
  double dt = 1.0;
  std::vector<double> h;
  double of(int s) const { return h.empty() ? dt : h[static_cast<std::size_t>(s)]; }
};

/// Residual of msa-ceres for segment s (0..N-1) of the composite built on
/// the data R (N+1 points, N >= 3), knot spacing dt: K * tangent_dim
/// residuals (Gauss) or (K-1) * tangent_dim (finite differences); its
/// parameter blocks are the Z^- the
/// segment depends on, in order: s = 0: Z_1^-; 1 <= s <= N-2: Z_s^-, Z_{s+1}^-;
/// s = N-1: Z_{N-1}^-. Each block is a point in the ambient layout above.
/// Exact Jacobians by ceres::Jet.
ceres::CostFunction* make_segment_cost(const Manifold& M, const std::vector<Mat>& R, int s, int K,
                                       const SegmentSteps& steps, MsaDiscretisation mode = MsaDiscretisation::Gauss);

/// Indices (into Zminus, 0-based: Z_j^- is index j-1) of segment s's blocks.
std::vector<int> segment_blocks(int s, int N);

/// Residual of riemannian-cubic at a grid point: blocks g_{j-1}, g_j, g_{j+1},
/// steps h_a = t_j - t_{j-1} and h_b = t_{j+1} - t_j, residual
/// sqrt(weight (h_a + h_b)/2) vee(a_j) with the non-uniform second difference
/// a_j = 2/(h_a + h_b) (Log_{g_j} g_{j+1} / h_b + Log_{g_j} g_{j-1} / h_a)
/// (uniform: sqrt(weight h) (Log g_{j+1} + Log g_{j-1}) / h^2), tangent_dim
/// entries. Exact Jacobians: on SO(n), n >= 4, analytic
/// (so::log_increment_jacobians) unless `analytic` is false; by ceres::Jet
/// otherwise (the reference the analytic ones are tested against).
ceres::CostFunction* make_grid_acceleration_cost(const Manifold& M, double h_a, double h_b, double weight,
                                                 bool analytic = true);

/// The msa-ceres discrete energy sum_s |r_s|^2 (double evaluation of the
/// same functors as make_segment_cost).
double composite_discrete_energy(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zminus,
                                 int K, const SegmentSteps& steps, MsaDiscretisation mode = MsaDiscretisation::Gauss);

/// The same energy and, if `gradient` is given, its gradient in the tangent
/// coordinates of Zminus (block after block, tangent_dim each) as Ceres
/// computes it (autodiff + manifold), for comparison with finite differences.
double composite_discrete_energy_gradient(const Manifold& M, const std::vector<Mat>& R,
                                          const std::vector<Mat>& Zminus, int K, const SegmentSteps& steps,
                                          MsaDiscretisation mode, Eigen::VectorXd* gradient);

/// The core of msa-ceres: minimises the discrete energy over Zminus from
/// Zstart (Levenberg-Marquardt, solve_least_squares) and returns the
/// optimised controls (re-projected onto the manifold). No fallback here:
/// the method compares the result's msa with its start's.
std::vector<Mat> optimise_composite(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zstart,
                                    int K, const SegmentSteps& steps, MsaDiscretisation mode,
                                    const SolverSettings& settings,
                                    std::vector<IterationRecord>* trace = nullptr, SolveReport* report = nullptr);

/// The riemannian-cubic discrete energy of a grid g_0..g_M, step h:
/// sum_{j=1}^{M-1} h |a_j|_F^2; gradient (optional) with respect to the
/// tangent coordinates of every grid point g_0..g_M (block after block), as
/// Ceres computes it.
double grid_discrete_energy(const Manifold& M, const std::vector<Mat>& grid, double h,
                            Eigen::VectorXd* gradient = nullptr);
/// The same on a non-uniform grid, steps[j] = t_{j+1} - t_j (M values):
/// sum_j (h_{j-1} + h_j)/2 |a_j|_F^2 (make_grid_acceleration_cost).
double grid_discrete_energy(const Manifold& M, const std::vector<Mat>& grid, const std::vector<double>& steps,
                            Eigen::VectorXd* gradient = nullptr);

/// A C2 curve through the grid g_0..g_M at times t0 + j h (riemannian_cubic.cpp):
/// on [t_j, t_{j+1}], gamma = g_j Exp(H(s)) (SO(n); g_j + H on R^m) with H the
/// QUINTIC Hermite in the algebra at g_j matching H(0) = 0, H'(0) = v_j,
/// H''(0) = a_j, H(h) = log(g_j^T g_{j+1}) and the velocity v_{j+1} and
/// covariant acceleration a_{j+1} expressed in the normal coordinates at g_j
/// (exact, through a Taylor2 log). v_j and a_j are the first and second
/// derivatives at 0 of xi(o) = log(g_j^T g_{j+o}), from 6-point finite
/// differences (exact for quintics, O(h^4)) taken inside blocks of
/// `per_block` grid intervals (the data segments: the stencils never
/// straddle a data knot, where the discrete spline is only C2) and averaged
/// at the block ends. Exact jets (Taylor2Curve); C2 to rounding; breakpoints
/// are all grid times.
std::shared_ptr<const Curve> make_grid_hermite_curve(ManifoldPtr M, double t0, double h, int per_block,
                                                     std::vector<Mat> grid);
/// The same on a grid whose blocks have their own steps: block b (data
/// segment b, per_block intervals) runs from data_times[b] to
/// data_times[b + 1] at step (data_times[b + 1] - data_times[b]) / per_block;
/// the stencils of each block use its step.
std::shared_ptr<const Curve> make_grid_hermite_curve(ManifoldPtr M, const std::vector<double>& data_times,
                                                     int per_block, std::vector<Mat> grid);

}  // namespace ceres_detail
}  // namespace riembez
