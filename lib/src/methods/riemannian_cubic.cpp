// riemannian-cubic: the yardstick of every energy table (msa_ratio divides
// by its msa). A discrete Riemannian cubic spline in the sense of Boumal &
// Absil (2011): the curve sampled on a fine grid g_0..g_M, M = N K, step
// h = dt / K, with g_{iK} = R_i held fixed (constant parameter blocks), and
// the other grid points minimising the discrete covariant acceleration
//     E_h = sum_{j=1}^{M-1} h |a_j|_F^2,  a_j = [log(g_j^T g_{j+1}) + log(g_j^T g_{j-1})] / h^2,
// by Levenberg-Marquardt with SPARSE_NORMAL_CHOLESKY on SuiteSparse (the
// Jacobian is block-banded: each residual touches three consecutive grid
// points). Its minimiser converges to the Riemannian cubic spline with
// natural end conditions (the continuous minimiser of int |D_t gamma'|^2
// through the data); on flat spaces that is the natural cubic spline, and in
// R^m the discrete minimiser is exactly a piecewise cubic on each data
// segment (its fourth differences vanish), so the Hermite curve below
// reproduces it.
//
// Non-uniform times: data segment i is cut into K intervals of its own step
// h_i / K, and at a data knot between steps h_a and h_b the acceleration is
// the non-uniform second difference 2/(h_a + h_b) (Log g_{j+1} / h_b +
// Log g_{j-1} / h_a), weighted by (h_a + h_b)/2: the discretised energy
// int |D_t gamma'|^2 dt in physical time, whose minimiser converges to the
// natural cubic spline in physical time (tests/test_times.cpp, against
// sa-c2-exact with natural ends). The Hermite curve's stencils use each
// block's own step.
//
// The residuals and their Jacobians (ceres::Jet) are in msa_ceres.cpp, the
// one file with Ceres automatic differentiation; this file has none.
//
// Solution.curve: the grid alone has no exact jets, and the metrics must
// measure every method the same way, so the curve is a C2 piecewise QUINTIC
// Hermite in normal coordinates through the grid (make_grid_hermite_curve),
// a Taylor2Curve with exact jets. Its velocities and accelerations come from
// 6-point finite differences inside each data segment (the discrete spline
// is smooth there; across a data knot it is only C2), averaged at the knots.
// Why quintic and not cubic: the discrete minimiser has one-sided
// velocities at a data knot that differ by O(h^2) (on R^m its pieces are two
// cubics whose difference is c x (x^2 - 1) around the knot) while their
// accelerations agree; a C1 cubic Hermite must average the velocity there,
// which leaves an O(h) acceleration jump at the neighbouring grid points
// (c2_defect_max ~ 5% of the mean acceleration at K = 32). The quintic
// Hermite carries the accelerations too and is C2 to rounding everywhere,
// with the same O(h^2) energy.
#include <algorithm>
#include <cmath>

#include <ceres/problem.h>

#include "riembez/core/error.hpp"
#include "riembez/curves/knots.hpp"
#include "riembez/geometry/so_n.hpp"
#include "riembez/methods/ceres_methods.hpp"
#include "riembez/methods/flat_paper.hpp"
#include "riembez/methods/paper_composite.hpp"
#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/geometry/special_orthogonal.hpp"

namespace riembez {
namespace {

/// Finite-difference weights (Fornberg 1988): c[k][q] with
/// f^(k)(0) ~ sum_q c[k][q] f(o_q) (unit spacing), k = 0..2; exact for
/// polynomials of degree offsets.size() - 1.
std::vector<std::vector<double>> fd_weights(const std::vector<int>& o) {
  const int n = static_cast<int>(o.size()) - 1, m = 2;
  std::vector<std::vector<double>> c(m + 1, std::vector<double>(n + 1, 0.0));
  double c1 = 1.0, c4 = o[0];
  c[0][0] = 1.0;
  for (int i = 1; i <= n; ++i) {
    const int mn = std::min(i, m);
    double c2 = 1.0;
    const double c5 = c4;
    c4 = o[i];
    for (int j = 0; j < i; ++j) {
      const double c3 = o[i] - o[j];
      c2 *= c3;
      if (j == i - 1) {
        for (int k = mn; k >= 1; --k) c[k][i] = c1 * (k * c[k - 1][i - 1] - c5 * c[k][i - 1]) / c2;
        c[0][i] = -c1 * c5 * c[0][i - 1] / c2;
      }
      for (int k = mn; k >= 1; --k) c[k][j] = (c4 * c[k][j] - k * c[k - 1][j]) / c3;
      c[0][j] = c4 * c[0][j] / c3;
    }
    c1 = c2;
  }
  return c;
}

/// Quintic Hermite basis on [0, 1]: value, first and second derivative at
/// 0 (b0, b1, b2) and at 1 (b5, b4, b3), each 1 for its own datum and 0 for
/// the other five.
template <typename S>
void quintic_basis(const S& x, S out[6]) {
  const S x2 = x * x, x3 = x2 * x, x4 = x3 * x, x5 = x4 * x;
  out[0] = 1.0 - 10.0 * x3 + 15.0 * x4 - 6.0 * x5;
  out[1] = x - 6.0 * x3 + 8.0 * x4 - 3.0 * x5;
  out[2] = 0.5 * (x2 - 3.0 * x3 + 3.0 * x4 - x5);
  out[3] = 0.5 * (x3 - 2.0 * x4 + x5);
  out[4] = -4.0 * x3 + 7.0 * x4 - 3.0 * x5;
  out[5] = 10.0 * x3 - 15.0 * x4 + 6.0 * x5;
}

class GridHermiteCurve final : public Taylor2Curve {
 public:
  /// Uniform grid t0 + j h, or (data_times given) block b from data_times[b]
  /// to data_times[b + 1] at its own step.
  GridHermiteCurve(ManifoldPtr M, double t0, double h, int per_block, std::vector<Mat> grid,
                   const std::vector<double>& data_times = {})
      : M_(std::move(M)), t0_(t0), h_(h), g_(std::move(grid)) {
    if (!M_) throw MethodError("grid curve: no manifold");
    const int Mg = static_cast<int>(g_.size()) - 1;
    if (Mg < 1) throw MethodError("grid curve: need at least 2 grid points");
    if (per_block < 1 || Mg % per_block != 0) throw MethodError("grid curve: per_block must divide the grid");
    if (!data_times.empty()) {
      if (static_cast<int>(data_times.size()) != Mg / per_block + 1)
        throw MethodError("grid curve: need one data time per block end");
      for (int b = 0; b + 1 < static_cast<int>(data_times.size()); ++b) {
        const double hb = (data_times[b + 1] - data_times[b]) / per_block;
        if (!(hb > 0.0) || !std::isfinite(hb)) throw MethodError("grid curve: the data times must increase");
        for (int l = 0; l < per_block; ++l) {
          times_.push_back(l == 0 ? data_times[b] : data_times[b] + hb * l);
          steps_.push_back(hb);
        }
      }
      times_.push_back(data_times.back());
      t0_ = times_.front();
    } else if (!(h_ > 0.0) || !std::isfinite(h_) || !std::isfinite(t0_)) {
      throw MethodError("grid curve: need h > 0");
    }
    so_ = M_->is<SpecialOrthogonal>();
    // Velocity and covariant acceleration at every grid point (per unit
    // time; in the algebra at g_j on SO(n), as ambient tangent vectors at
    // g_j elsewhere): derivatives at 0 of the normal coordinates
    // xi(o) = Log_{g_j} g_{j+o}, from a 6-point stencil (exact for
    // quintics) inside a block, averaged over the two blocks at a block end.
    std::vector<Mat> v(Mg + 1), a(Mg + 1);
    const int P = std::min(6, per_block + 1);
    const int nblocks = Mg / per_block;
    for (int j = 0; j <= Mg; ++j) {
      Mat vs = Mat::Zero(alg_rows(), alg_cols()), as = vs;
      const int bj = j / per_block;
      std::vector<int> blocks;
      if (j % per_block != 0) {
        blocks.push_back(bj);
      } else {  // a data knot: both neighbouring blocks (one at the ends)
        if (bj >= 1) blocks.push_back(bj - 1);
        if (bj < nblocks) blocks.push_back(bj);
      }
      for (int b : blocks) {
        const int lo = b * per_block, hi = lo + per_block;  // the block's grid indices
        const int first = std::clamp(j - (P - 1) / 2, lo, hi - (P - 1));
        std::vector<int> off;
        for (int q = 0; q < P; ++q) off.push_back(first + q - j);
        const std::vector<std::vector<double>> w = fd_weights(off);
        const double hb = step(lo);  // the block's own step
        for (int q = 0; q < P; ++q) {
          if (off[q] == 0) continue;  // xi(0) = 0
          const Mat xi = log_alg(g_[j], g_[j + off[q]]);
          vs += (w[1][q] / hb) * xi;
          as += (w[2][q] / (hb * hb)) * xi;
        }
      }
      v[j] = vs / static_cast<double>(blocks.size());
      a[j] = as / static_cast<double>(blocks.size());
    }
    // Hermite data per interval, in the algebra at g_j, scaled to the local
    // parameter s = (t - t_j) / h.
    D_.resize(Mg);
    V_.resize(Mg);
    A_.resize(Mg);
    E_.resize(Mg);
    F_.resize(Mg);
    for (int j = 0; j < Mg; ++j) {
      const double hj = step(j);
      D_[j] = log_alg(g_[j], g_[j + 1]);
      V_[j] = hj * v[j];
      A_[j] = (hj * hj) * a[j];
      // The curve near g_{j+1} is Exp_{g_{j+1}}(s v + s^2 a / 2 + O(s^3))
      // (normal coordinates there); its normal coordinates at g_j,
      // differentiated twice exactly, give the Hermite data at s = 1, so
      // the two intervals share the 2-jet at g_{j+1}.
      const Taylor2 s = Taylor2::variable(0.0);
      const MatT2 eta = to_taylor2(v[j + 1]) * s + to_taylor2(a[j + 1]) * (0.5 * s * s);
      MatT2 xi;
      if (so_) {
        const MatT2 X = to_taylor2(Mat(g_[j].transpose() * g_[j + 1])) * so::exp_skew(eta);
        xi = so::log_rotation(X);
      } else {
        xi = M_->log(to_taylor2(g_[j]), M_->exp(to_taylor2(g_[j + 1]), eta));
      }
      E_[j] = hj * taylor2_part(xi, 1);
      F_[j] = (hj * hj) * taylor2_part(xi, 2);
    }
  }

  const Manifold& manifold() const override { return *M_; }
  double t_begin() const override { return t0_; }
  double t_end() const override { return times_.empty() ? t0_ + h_ * intervals() : times_.back(); }
  std::vector<double> breakpoints() const override {
    if (!times_.empty()) return times_;
    std::vector<double> b;
    for (int j = 0; j <= intervals(); ++j) b.push_back(t0_ + h_ * j);
    return b;
  }
  Mat evaluate(double t) const override {
    const auto [j, s] = locate(t, Side::Right);
    if (s == 0.0) return g_[j];
    double c[6];
    quintic_basis(s, c);
    const Mat H = c[1] * V_[j] + c[2] * A_[j] + c[3] * F_[j] + c[4] * E_[j] + c[5] * D_[j];
    return so_ ? Mat(g_[j] * so::exp_skew(H)) : M_->exp(g_[j], H);
  }

 protected:
  MatT2 evaluate_t2(const Taylor2& t, Side side) const override {
    const auto [j, s0] = locate(t.v, side);
    const Taylor2 s(s0, t.d / step(j), t.dd / step(j));
    Taylor2 c[6];
    quintic_basis(s, c);
    const MatT2 H = to_taylor2(V_[j]) * c[1] + to_taylor2(A_[j]) * c[2] + to_taylor2(F_[j]) * c[3] +
                    to_taylor2(E_[j]) * c[4] + to_taylor2(D_[j]) * c[5];
    return so_ ? MatT2(to_taylor2(g_[j]) * so::exp_skew(H)) : M_->exp(to_taylor2(g_[j]), H);
  }

 private:
  int intervals() const { return static_cast<int>(g_.size()) - 1; }
  int alg_rows() const { return M_->rows(); }
  int alg_cols() const { return M_->cols(); }
  /// Normal coordinates of y at x: in the algebra on SO(n), Log_x y elsewhere.
  Mat log_alg(const Mat& x, const Mat& y) const { return so_ ? M_->to_algebra(x, M_->log(x, y)) : M_->log(x, y); }

  /// Interval index and local parameter s in [0, 1]; at a grid time, side
  /// picks the interval. No extrapolation.
  std::pair<int, double> locate(double t, Side side) const {
    if (!times_.empty()) return knots::locate_unit(times_, t, side);
    return knots::locate_uniform(t0_, h_, intervals(), t, side, "riemannian-cubic curve");
  }
  /// The step of grid interval j.
  double step(int j) const { return times_.empty() ? h_ : steps_[static_cast<std::size_t>(j)]; }

  ManifoldPtr M_;
  double t0_, h_;
  std::vector<double> times_, steps_;  ///< non-uniform grids only: grid times and interval steps
  std::vector<Mat> g_;
  bool so_ = true;
  std::vector<Mat> D_, V_, A_, E_, F_;
};

class RiemannianCubic : public Method {
 public:
  std::string name() const override { return "riemannian-cubic"; }
  std::string description() const override {
    return "reference: discrete Riemannian cubic spline (K points per segment, data fixed, geodesic finite "
           "differences, Ceres + SuiteSparse), as a C2 quintic Hermite curve through the grid; the energy yardstick";
  }
  int min_N() const override { return 1; }
  std::vector<std::string> option_keys() const override {
    return {"points_per_segment", "start", "max_iterations", "function_tolerance", "gradient_tolerance",
            "parameter_tolerance", "num_threads"};
  }
  void check_manifold(const Manifold& M) const override { (void)make_ceres_manifold(M); }
  bool nonuniform_times() const override { return true; }

 protected:
  Solution build(const InterpolationProblem& p) const override {
    const Manifold& M = *p.manifold;
    const int N = p.N();
    const int K = p.options.get_int("points_per_segment", 32);
    if (K < 2) throw InputError("option 'points_per_segment'", "must be >= 2, got " + std::to_string(K));
    ceres_detail::SolverSettings defaults;
    defaults.function_tolerance = 1e-13;
    defaults.gradient_tolerance = 1e-14;
    defaults.parameter_tolerance = 1e-12;
    const ceres_detail::SolverSettings settings = ceres_detail::read_solver_settings(p.options, defaults);
    const std::string start = p.options.get_string("start", "sa-c1");
    if (start != "sa-c1" && start != "geodesic")
      throw InputError("option 'start'", "expected 'sa-c1' or 'geodesic', got '" + start + "'");

    const int Mg = N * K;
    // Non-uniform times: data segment s is cut into K intervals of its own
    // step h_s / K; grid_time(j) and grid_step(j) (interval j) in physical time.
    // Times given one by one at one common step take the uniform grid.
    bool uniform = true;
    for (int s = 1; s < N && !p.times.empty(); ++s) uniform = uniform && p.step(s) == p.step(0);
    const double t0 = p.time(0), h = p.step(0) / K;
    auto grid_step = [&](int j) { return uniform ? h : p.step(j / K) / K; };
    // (the grid curve's own times: make_grid_hermite_curve with data times)
    auto grid_time = [&](int j) {
      if (uniform) return t0 + h * j;
      if (j == Mg) return p.time(N);
      const int s = j / K, l = j % K;
      return l == 0 ? p.time(s) : p.time(s) + grid_step(j) * l;
    };
    std::vector<double> steps;
    if (!uniform)
      for (int j = 0; j < Mg; ++j) steps.push_back(grid_step(j));
    Solution sol;
    std::vector<Mat> grid(Mg + 1);
    bool from_sa_c1 = false;
    if (start == "sa-c1" && N >= 3) {
      try {
        std::vector<Mat> Z;
        // sa-c1-local's windowed Algorithm 1: sa-c1 to 1e-12, O(N) (issue 6).
        const std::vector<double> data_steps = p.nonuniform_steps();
        for (int i = 1; i <= N - 1; ++i)
          Z.push_back(paper::algorithm1_control_local(M, p.points, i, flat::kMsaWindowHalfWidth, nullptr, data_steps));
        Solution s;
        paper::fill_solution(s, p, p.points, Z, paper::c1_plus_from_minus(M, p.points, Z, data_steps));
        for (int j = 0; j <= Mg; ++j) grid[j] = j % K == 0 ? p.points[j / K] : s.curve->evaluate(grid_time(j));
        // Neighbouring grid points must have a unique log (they are h apart
        // along a smooth curve, so this only fails for a wild start).
        for (int j = 0; j < Mg; ++j) (void)M.log(grid[j], grid[j + 1]);
        from_sa_c1 = true;
      } catch (const Error& e) {
        sol.notes.push_back(std::string("sa-c1 start failed (") + e.what() + "); started from the piecewise geodesic");
      }
    }
    if (!from_sa_c1) {
      for (int s = 0; s < N; ++s)
        for (int l = 0; l < K; ++l)
          grid[s * K + l] = l == 0 ? p.points[s] : M.geodesic(p.points[s], p.points[s + 1], static_cast<double>(l) / K);
      grid[Mg] = p.points[N];
    }

    // Ceres CHECK-fails (aborts the process) on a parameter block whose
    // Plus Jacobian is not finite, so a non-finite start must be refused
    // here. It happens where the geometry's numerics give out, e.g. H^2
    // walks far from the origin (sigma = 3, N = 8), where the geodesic
    // start and sa-c1's curve come out NaN.
    for (int j = 0; j <= Mg; ++j)
      if (!grid[j].allFinite())
        throw MethodError(name() + ": the start grid point " + std::to_string(j) + " of " + std::to_string(Mg) +
                          " is not finite (the geometry's numerics failed on these data)");
    auto manifold = make_ceres_manifold(M);
    ceres::Problem::Options po;
    po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    for (int j = 0; j <= Mg; ++j) {
      problem.AddParameterBlock(grid[j].data(), static_cast<int>(grid[j].size()), manifold.get());
      if (j % K == 0) problem.SetParameterBlockConstant(grid[j].data());  // the data, exactly
    }
    for (int j = 1; j < Mg; ++j)
      problem.AddResidualBlock(ceres_detail::make_grid_acceleration_cost(M, grid_step(j - 1), grid_step(j), 1.0),
                               nullptr, grid[j - 1].data(), grid[j].data(), grid[j + 1].data());
    // Mg = N K >= 2, so there is at least one free grid point.
    const ceres_detail::SolveReport rep = ceres_detail::solve_least_squares(problem, settings, &sol.trace);
    ceres_detail::check_solve(problem, rep, name());
    for (int j = 0; j <= Mg; ++j)
      if (j % K != 0) grid[j] = M.project_point(grid[j]);  // the rounding drift of the Plus steps

    // Ceres' CONVERGENCE covers its function, gradient AND parameter
    // tolerances (the absolute gradient tolerance 1e-14 is rarely the one
    // met): all are "ok". Anything else is not_converged, with Ceres' own
    // termination message in the notes.
    if (!rep.usable) {
      sol.status = "not_converged";
      sol.notes.push_back("Ceres failed: " + rep.message);
    } else if (!rep.converged) {
      sol.status = "not_converged";
      sol.notes.push_back("Ceres did not converge: " + rep.message);
    }
    sol.notes.push_back("linear solver: " + rep.linear_solver);
    const double E = uniform ? ceres_detail::grid_discrete_energy(M, grid, h)
                             : ceres_detail::grid_discrete_energy(M, grid, steps);
    if (!std::isfinite(E)) throw MethodError(name() + ": the discrete energy of the result is not finite");
    sol.extra["msa_discrete"] = E;
    ceres_detail::record_start_energy(rep, sol);
    sol.extra["iterations"] = rep.iterations;
    sol.extra["converged"] = rep.converged ? 1.0 : 0.0;
    sol.extra["start_is_sa_c1"] = from_sa_c1 ? 1.0 : 0.0;
    sol.extra["points_per_segment"] = K;
    sol.curve = uniform ? ceres_detail::make_grid_hermite_curve(p.manifold, t0, h, K, std::move(grid))
                        : ceres_detail::make_grid_hermite_curve(p.manifold, p.times, K, std::move(grid));
    return sol;
  }
};

}  // namespace

namespace ceres_detail {
std::shared_ptr<const Curve> make_grid_hermite_curve(ManifoldPtr M, double t0, double h, int per_block,
                                                     std::vector<Mat> grid) {
  return std::make_shared<GridHermiteCurve>(std::move(M), t0, h, per_block, std::move(grid));
}
std::shared_ptr<const Curve> make_grid_hermite_curve(ManifoldPtr M, const std::vector<double>& data_times,
                                                     int per_block, std::vector<Mat> grid) {
  return std::make_shared<GridHermiteCurve>(std::move(M), 0.0, 1.0, per_block, std::move(grid), data_times);
}
}  // namespace ceres_detail

std::unique_ptr<Method> make_riemannian_cubic() { return std::make_unique<RiemannianCubic>(); }

}  // namespace riembez
