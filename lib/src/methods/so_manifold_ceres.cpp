// SO(n) as a ceres::Manifold (see ceres_methods.hpp for the conventions):
// column-major n x n ambient blocks, right perturbation R exp(hat(delta)),
// hat/vee in a Frobenius-orthonormal basis of so(n), analytic Jacobians at
// delta = 0. No automatic differentiation here.
#include <cmath>
#include <sstream>

#include <ceres/iteration_callback.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "riembez/core/error.hpp"
#include "riembez/geometry/so_n.hpp"
#include "riembez/methods/ceres_methods.hpp"
#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/geometry/special_orthogonal.hpp"

namespace riembez {

namespace {
constexpr double kInvSqrt2 = 0.70710678118654752440084436210484903928;
}

SpecialOrthogonalManifold::SpecialOrthogonalManifold(int n) : n_(n) {
  if (n < 2) throw MethodError("SpecialOrthogonalManifold: need n >= 2, got " + std::to_string(n));
}

std::pair<int, int> SpecialOrthogonalManifold::pair_of(int n, int k) {
  for (int i = 0; i < n; ++i) {
    const int row = n - 1 - i;  // pairs (i, i+1..n-1)
    if (k < row) return {i, i + 1 + k};
    k -= row;
  }
  throw MethodError("SpecialOrthogonalManifold: basis index out of range");
}

Mat SpecialOrthogonalManifold::hat(int n, const Eigen::VectorXd& delta) {
  Mat W = Mat::Zero(n, n);
  int k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j, ++k) {
      W(j, i) = delta(k) * kInvSqrt2;
      W(i, j) = -delta(k) * kInvSqrt2;
    }
  return W;
}

Eigen::VectorXd SpecialOrthogonalManifold::vee(const Mat& W) {
  const int n = static_cast<int>(W.rows());
  Eigen::VectorXd v(n * (n - 1) / 2);
  int k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j, ++k) v(k) = (W(j, i) - W(i, j)) * kInvSqrt2;
  return v;
}

Mat SpecialOrthogonalManifold::tangent_basis(const Mat& R) {
  const int n = static_cast<int>(R.rows());
  const int d = n * (n - 1) / 2;
  Mat P = Mat::Zero(n * n, d);
  int k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j, ++k) {
      // R E_k = (R e_j e_i^T - R e_i e_j^T) / sqrt 2: column i of the result
      // is R(:, j)/sqrt 2, column j is -R(:, i)/sqrt 2.
      for (int r = 0; r < n; ++r) {
        P(r + n * i, k) = R(r, j) * kInvSqrt2;
        P(r + n * j, k) = -R(r, i) * kInvSqrt2;
      }
    }
  return P;
}

bool SpecialOrthogonalManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Mat> R(x, n_, n_);
  const Eigen::Map<const Eigen::VectorXd> d(delta, TangentSize());
  Eigen::Map<Mat> out(x_plus_delta, n_, n_);
  out = R * so::exp_skew(hat(n_, d));
  return out.allFinite();
}

bool SpecialOrthogonalManifold::PlusJacobian(const double* x, double* jacobian) const {
  const Eigen::Map<const Mat> R(x, n_, n_);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMajor>(jacobian, AmbientSize(), TangentSize()) = tangent_basis(R);
  return true;
}

bool SpecialOrthogonalManifold::RightMultiplyByPlusJacobian(const double* x, int num_rows,
                                                            const double* ambient_matrix,
                                                            double* tangent_matrix) const {
  // (num_rows x n^2) * P, both row-major, without forming P: entry k of a
  // row A is <A, R E_k> = (sum_r A(r, i) R(r, j) - A(r, j) R(r, i)) / sqrt 2,
  // where A(r, c) = row[r + n c].
  const Eigen::Map<const Mat> R(x, n_, n_);
  const int amb = AmbientSize(), tan = TangentSize();
  for (int row = 0; row < num_rows; ++row) {
    const Eigen::Map<const Mat> A(ambient_matrix + static_cast<std::ptrdiff_t>(row) * amb, n_, n_);
    const Mat G = A.transpose() * R;  // G(c, c') = sum_r A(r, c) R(r, c')
    double* out = tangent_matrix + static_cast<std::ptrdiff_t>(row) * tan;
    int k = 0;
    for (int i = 0; i < n_; ++i)
      for (int j = i + 1; j < n_; ++j, ++k) out[k] = (G(i, j) - G(j, i)) * kInvSqrt2;
  }
  return true;
}

bool SpecialOrthogonalManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Eigen::Map<const Mat> R2(y, n_, n_), R1(x, n_, n_);
  try {
    const Mat W = so::log_rotation(Mat(R1.transpose() * R2));
    Eigen::Map<Eigen::VectorXd>(y_minus_x, TangentSize()) = vee(W);
  } catch (const Error&) {
    return false;  // cut locus: the difference is not unique
  }
  return Eigen::Map<Eigen::VectorXd>(y_minus_x, TangentSize()).allFinite();
}

bool SpecialOrthogonalManifold::MinusJacobian(const double* x, double* jacobian) const {
  const Eigen::Map<const Mat> R(x, n_, n_);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMajor>(jacobian, TangentSize(), AmbientSize()) = tangent_basis(R).transpose();
  return true;
}

std::unique_ptr<ceres::Manifold> make_ceres_manifold(const Manifold& M) {
  if (M.is<SpecialOrthogonal>()) return std::make_unique<SpecialOrthogonalManifold>(M.rows());
  if (M.is<Euclidean>())
    return std::make_unique<ceres::EuclideanManifold<ceres::DYNAMIC>>(M.rows());
  throw MethodError("no ceres::Manifold for " + M.name() + " (SO(n) and R^m only)");
}

namespace ceres_detail {

int tangent_dim(const Manifold& M) { return M.dim(); }

SolverSettings read_solver_settings(const Options& o, const SolverSettings& d) {
  SolverSettings s;
  s.max_iterations = o.get_int("max_iterations", d.max_iterations);
  s.function_tolerance = o.get_double("function_tolerance", d.function_tolerance);
  s.gradient_tolerance = o.get_double("gradient_tolerance", d.gradient_tolerance);
  s.parameter_tolerance = o.get_double("parameter_tolerance", d.parameter_tolerance);
  s.num_threads = o.get_int("num_threads", d.num_threads);
  if (s.max_iterations < 0) throw InputError("option 'max_iterations'", "must be >= 0");
  if (s.num_threads < 1) throw InputError("option 'num_threads'", "must be >= 1");
  for (const auto& [key, v] : {std::pair<const char*, double>{"function_tolerance", s.function_tolerance},
                               {"gradient_tolerance", s.gradient_tolerance},
                               {"parameter_tolerance", s.parameter_tolerance}})
    if (!(v >= 0.0)) throw InputError(std::string("option '") + key + "'", "must be >= 0");
  return s;
}

namespace {
/// Records every Ceres iteration (iteration 0 is the starting point).
class TraceCallback final : public ceres::IterationCallback {
 public:
  explicit TraceCallback(std::vector<IterationRecord>* trace) : trace_(trace) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    IterationRecord r;
    r.iteration = s.iteration;
    r.cost = 2.0 * s.cost;  // the discrete energy sum |r|^2
    r.gradient_norm = 2.0 * s.gradient_norm;
    r.step_norm = s.step_norm;
    r.elapsed_s = s.cumulative_time_in_seconds;
    trace_->push_back(r);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  std::vector<IterationRecord>* trace_;
};
}  // namespace

SolveReport solve_least_squares(ceres::Problem& problem, const SolverSettings& settings,
                                std::vector<IterationRecord>* trace) {
  ceres::Solver::Options opt;
  opt.minimizer_type = ceres::TRUST_REGION;
  opt.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  opt.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  SolveReport rep;
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    opt.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    rep.linear_solver = "SPARSE_NORMAL_CHOLESKY (SUITE_SPARSE)";
  } else {
    opt.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    rep.linear_solver = "SPARSE_NORMAL_CHOLESKY (EIGEN_SPARSE; Ceres was built without SuiteSparse)";
  }
  opt.max_num_iterations = settings.max_iterations;
  opt.function_tolerance = settings.function_tolerance;
  opt.gradient_tolerance = settings.gradient_tolerance;
  opt.parameter_tolerance = settings.parameter_tolerance;
  opt.num_threads = settings.num_threads;
  opt.logging_type = ceres::SILENT;
  opt.minimizer_progress_to_stdout = false;
  std::unique_ptr<TraceCallback> cb;
  if (trace) {
    cb = std::make_unique<TraceCallback>(trace);
    opt.callbacks.push_back(cb.get());
  }
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  rep.usable = summary.termination_type == ceres::CONVERGENCE || summary.termination_type == ceres::NO_CONVERGENCE;
  rep.converged = summary.termination_type == ceres::CONVERGENCE;
  rep.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  rep.initial_energy = 2.0 * summary.initial_cost;
  rep.final_energy = 2.0 * summary.final_cost;
  rep.message = summary.message;
  return rep;
}

void record_start_energy(const SolveReport& rep, Solution& sol) {
  if (std::isfinite(rep.initial_energy) && rep.initial_energy >= 0.0)
    sol.extra["msa_discrete_start"] = rep.initial_energy;
  else
    sol.notes.push_back("the discrete energy of the start is unknown (Ceres did not evaluate it)");
}

}  // namespace ceres_detail

}  // namespace riembez
