// The ceres::Manifolds of ceres_methods.hpp: SO(n) with analytic
// Jacobians (column-major n x n ambient blocks, right perturbation
// R exp(hat(delta)), hat/vee those of SpecialOrthogonal), and any other
// space through its runtime Manifold. No automatic differentiation here.
#include <cmath>
#include <sstream>

#include <ceres/iteration_callback.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "riembez/core/error.hpp"
#include "riembez/core/interrupt.hpp"
#include "riembez/geometry/so_n.hpp"
#include "riembez/methods/ceres_methods.hpp"
#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/geometry/special_orthogonal.hpp"

namespace riembez {

namespace {
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using SO = SpecialOrthogonal<double>;
}  // namespace

SpecialOrthogonalManifold::SpecialOrthogonalManifold(int n) : n_(n) {
  if (n < 2) throw MethodError("SpecialOrthogonalManifold: need n >= 2, got " + std::to_string(n));
}

Mat SpecialOrthogonalManifold::tangent_basis(const Mat& R) {
  const int n = static_cast<int>(R.rows());
  const int d = n * (n - 1) / 2;
  Mat P(n * n, d);
  for (int k = 0; k < d; ++k) {
    // R E_k: E_k has one entry +-1/sqrt 2 per nonzero column, so the product
    // is exact (a column of R, scaled).
    const Mat RE = R * SO::hat(n, Eigen::VectorXd::Unit(d, k));
    P.col(k) = Eigen::Map<const Eigen::VectorXd>(RE.data(), n * n);
  }
  return P;
}

bool SpecialOrthogonalManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Mat> R(x, n_, n_);
  const Eigen::Map<const Eigen::VectorXd> d(delta, TangentSize());
  Eigen::Map<Mat> out(x_plus_delta, n_, n_);
  out = R * so::exp_skew(SO::hat(n_, d));
  return out.allFinite();
}

bool SpecialOrthogonalManifold::PlusJacobian(const double* x, double* jacobian) const {
  const Eigen::Map<const Mat> R(x, n_, n_);
  Eigen::Map<RowMajor>(jacobian, AmbientSize(), TangentSize()) = tangent_basis(R);
  return true;
}

bool SpecialOrthogonalManifold::RightMultiplyByPlusJacobian(const double* x, int num_rows,
                                                            const double* ambient_matrix,
                                                            double* tangent_matrix) const {
  // (num_rows x n^2) * P, both row-major, without forming P: entry k of a
  // row A is <A, R E_k>_F = vee(R^T A)_k = vee(G^T)_k with G = A^T R.
  const Eigen::Map<const Mat> R(x, n_, n_);
  const int amb = AmbientSize(), tan = TangentSize();
  for (int row = 0; row < num_rows; ++row) {
    const Eigen::Map<const Mat> A(ambient_matrix + static_cast<std::ptrdiff_t>(row) * amb, n_, n_);
    const Mat G = A.transpose() * R;
    Eigen::Map<Eigen::VectorXd>(tangent_matrix + static_cast<std::ptrdiff_t>(row) * tan, tan) =
        SO::vee(Mat(G.transpose()));
  }
  return true;
}

bool SpecialOrthogonalManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Eigen::Map<const Mat> R2(y, n_, n_), R1(x, n_, n_);
  try {
    const Mat W = so::log_rotation(Mat(R1.transpose() * R2));
    Eigen::Map<Eigen::VectorXd>(y_minus_x, TangentSize()) = SO::vee(W);
  } catch (const CutLocusError&) {
    return false;  // cut locus: the difference is not unique
  }
  return Eigen::Map<Eigen::VectorXd>(y_minus_x, TangentSize()).allFinite();
}

bool SpecialOrthogonalManifold::MinusJacobian(const double* x, double* jacobian) const {
  const Eigen::Map<const Mat> R(x, n_, n_);
  Eigen::Map<RowMajor>(jacobian, TangentSize(), AmbientSize()) = tangent_basis(R).transpose();
  return true;
}

bool GeometryManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Mat> X(x, M_.rows(), M_.cols());
  const Eigen::Map<const Eigen::VectorXd> d(delta, TangentSize());
  Eigen::Map<Mat> out(x_plus_delta, M_.rows(), M_.cols());
  try {
    const Mat P(X);
    out = M_.exp(P, M_.from_coordinates(P, d));
  } catch (const InvalidPointError&) {
    return false;  // e.g. an SPD step so long that the result is not positive definite in doubles
  }
  return out.allFinite();
}

bool GeometryManifold::PlusJacobian(const double* x, double* jacobian) const {
  const Mat X = Eigen::Map<const Mat>(x, M_.rows(), M_.cols());
  Eigen::Map<RowMajor>(jacobian, AmbientSize(), TangentSize()) = tangent_frame(M_, X).B;
  return true;
}

bool GeometryManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Mat Y = Eigen::Map<const Mat>(y, M_.rows(), M_.cols());
  const Mat X = Eigen::Map<const Mat>(x, M_.rows(), M_.cols());
  Eigen::Map<Eigen::VectorXd> out(y_minus_x, TangentSize());
  try {
    out = M_.to_coordinates(X, M_.log(X, Y));
  } catch (const CutLocusError&) {
    return false;
  } catch (const InvalidPointError&) {
    return false;
  }
  return out.allFinite();
}

bool GeometryManifold::MinusJacobian(const double* x, double* jacobian) const {
  const Mat X = Eigen::Map<const Mat>(x, M_.rows(), M_.cols());
  Eigen::Map<RowMajor>(jacobian, TangentSize(), AmbientSize()) = tangent_frame(M_, X).C;
  return true;
}

std::unique_ptr<ceres::Manifold> make_ceres_manifold(const Manifold& M) {
  if (M.is<SpecialOrthogonal>()) return std::make_unique<SpecialOrthogonalManifold>(M.rows());
  if (M.is<Euclidean>())
    return std::make_unique<ceres::EuclideanManifold<ceres::DYNAMIC>>(M.rows());
  return std::make_unique<GeometryManifold>(M);
}

TangentFrame ceres_tangent_frame(const Manifold& M, const Mat& X) {
  if (M.is<SpecialOrthogonal>()) {
    Mat P = SpecialOrthogonalManifold::tangent_basis(X);
    Mat C = P.transpose();
    return {std::move(P), std::move(C)};
  }
  if (M.is<Euclidean>()) {
    const Mat I = Mat::Identity(M.rows(), M.rows());
    return {I, I};
  }
  return tangent_frame(M, X);
}

namespace ceres_detail {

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
/// Aborts the solve when this thread's interrupt hook says stop
/// (core/interrupt.hpp); solve_least_squares then throws Interrupted, since
/// an exception must not cross Ceres.
class InterruptCallback final : public ceres::IterationCallback {
 public:
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return interrupt_requested() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }
};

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
  InterruptCallback interrupt;
  opt.callbacks.push_back(&interrupt);
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  interruption_point();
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
