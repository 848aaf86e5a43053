// sa-c2-exact (ours): the paper's segment structure, C2 at EVERY interior
// knot, EVERY data point interpolated. The manifold version of ERRATA 7.
//
// Unknowns. x_j in so(n) (coordinates, see c2_methods.hpp) with
//   Z_j^- = R_j exp(x_j),  Z_j^+ = R_j exp(c_j x_j),  j = 1..N-1,
// c_j the C1 tie coefficients of ERRATA 9 (-2/3 at knot 1, -3/2 at knot N-1,
// -1 between: the geodesic symmetry R Z^T R = R exp(-x)). In these unknowns
// the ties are linear, and every C1 composite curve of the paper's structure
// whose control points stay inside the injectivity radius is reached.
//
// Accelerations. For a geodesic de Casteljau Bezier curve of degree k on a
// Lie group with bi-invariant metric, with b_0 = I after left translation,
// A = log b_1, B = log(b_1^T b_2): the level-1 curves are exp(uA) and
// b_1 exp(uB); writing each de Casteljau level h = P exp(u L(u)) and using
// h'' = P'' + 2 P' L + P (2 L' + L^2) at u = 0, with
//   L'(0) = dexpinv(A)[B - A]   (d/du log(exp((1-u)A) exp(uB)) at u = 0),
// the quadratic has gamma' = 2A, gamma'' = 4A^2 + 2 L', and the cubic
// gamma' = 3A, gamma'' = 9A^2 + 6 L'. The acceleration in normal coordinates
// at b_0 is xi'' = gamma'' - gamma'^2 (gamma = exp(xi)), hence
//   acc = k (k-1) dexpinv(A)[B - A],   dexpinv(A) = ad_A / (1 - e^{-ad_A}),
// depending on b_0, b_1, b_2 only (the flat value is k(k-1)(b_0 - 2b_1 + b_2)).
// The end acceleration is the same function of the reversed points. Tests
// check it against the exact Taylor2 jets of BezierSpline.
//
// The C2 condition at knot i (r_i = 0, in so(n) at R_i):
//   r_i = f_R G(c_i x_i, B_i^R) - f_L G(x_i, B_i^L),   G(a, B) = dexpinv(a)[B] - a,
//   B_i^R = log( (Z_i^+)^T b ), b = Z_{i+1}^- (i < N-1) or R_N (i = N-1),
//   B_i^L = log( (Z_i^-)^T b' ), b' = Z_{i-1}^+ (i > 1) or R_0 (i = 1),
// f = k(k-1) = 6 for a cubic side and 2 for a quadratic one. r_i depends on
// x_{i-1}, x_i, x_{i+1} only: the Jacobian is block tridiagonal. At a
// cubic-cubic knot r_i/6 = dexpinv(V)[Log_{q+} q_{i+1}^-] -
// dexpinv(-V)[Log_{q-} q_{i-1}^+] - 2V with V = -x_i: exactly the C2
// equation of Bogfjellmo, Modin & Verdier, "A numerical algorithm for
// C2-splines on symmetric spaces", SIAM J. Numer. Anal. 56(4), 2018 (their
// code: bsplinelab, interpolation/riemann.py). Only the end segments differ
// (theirs are cubic with natural or clamped conditions).
//
// Jacobian blocks (right-trivialised Jacobians Jr(v) = (1 - e^{-ad_v})/ad_v,
// Jl(v) = Jr(-v): exp(v + d) = exp(v) exp(Jr(v) d) = exp(Jl(v) d) exp(v)):
//   B = log(exp(-a) E exp(y)):  dB/dy = Jr^{-1}(B) Jr(y),  dB/da = -Jl^{-1}(B) Jr(a),
//   dG/dy = Jr^{-1}(a) Jr^{-1}(B) Jr(y),
//   dG/da = D(a, B) - Jr^{-1}(a) Jl^{-1}(B) Jr(a) - I,  D(a, B) = d/da [Jr^{-1}(a) B].
// SO(3): everything in closed form (Jr^{-1}(a) = I + [a]/2 + k(|a|)[a]^2,
// k = 1/t^2 - (1 + cos t)/(2 t sin t)) on fixed-size 3x3 matrices: the
// group's so::So3ExpJacobians of so_n.hpp. SO(n), n >= 4: f(ad_A) through
// the complex Schur form A = U diag(i theta) U^H (so::ExpJacobians: f acts
// entrywise on U^H Y U by f(i(theta_j - theta_k))), and D by a central
// difference (the only non-analytic piece; error ~1e-10, which leaves
// Newton's convergence quadratic down to that level and linear with rate
// ~1e-10 below it). SO(2), R^m: flat, all operators the identity, D = 0, the
// system is linear and Newton ends after one step (flat reduction: equal to
// flat::c2_exact_controls to rounding).
//
// Convergence: max_i |r_i|_F <= tolerance * max(1, mean acceleration), or,
// at the rounding floor, within 1e3 of that when no step decreases |r|^2
// any more (the line search fails) or an accepted step is of rounding size
// (<= 1e-13 of the largest unknown): past that point Newton only dithers.
//
// Solver. Newton with backtracking on |r|^2 (Armijo 1e-4), the linear system
// by block Thomas elimination (the flat matrix is block diagonally dominant
// with ratio >= 2 at every row: 12 vs 6, 24 vs 10, 24 vs 12, 18 vs 6), with a
// sparse-LU fallback. A trial step is rejected if any log hits the cut locus
// or any |c_j x_j| reaches pi (the curve's geodesics would then not be the
// ones the equations assume). Option: BMV's fixed point
// x_i <- x_i - r_i / diag_i with diag_i the flat diagonal (24 at cubic-cubic
// knots, i.e. their V <- V + residual/4; 12 and 18 at the two end knots), a
// Jacobi iteration with contraction ~1/2 per sweep on flat data.
//
// Non-uniform times (KnotScales, c2_methods.hpp): the same unknowns with
// the physical-time ties c_j = -(k_{j-1} h_j)/(k_j h_{j-1}), and each side's
// acceleration per unit of its local parameter divided by its segment's
// squared duration: r_i = f_R/h_i^2 G(...) - f_L/h_{i-1}^2 G(...). The steps
// are normalised to mean 1 (the solution does not depend on the time unit),
// so the tolerance means what it means for uniform times. On R^m this is
// flat::c2_exact_controls with steps.
//
// Starts (ExactC2Options): sa-c1 (Algorithm 1: O(N^2) logs, since every
// point is mapped into every tangent space; it throws on an exactly
// antipodal pair, and far pairs' logs wrap silently, harmless only because
// their weights decay like (2 - sqrt 3)^|i-k|), or O(N) local starts:
// "window" (the flat exact C2 solve of ERRATA 7 in T_{R_i} on the data
// R_{i-w}..R_{i+w} mapped by Log_{R_i}, cut short where a point is more than
// 2.5 rad away; the influence of the artificial window ends decays like
// (2 - sqrt 3)^w; default w = 4), "catmull-rom", and "zero" (Z_i^- = R_i,
// BMV's initial guess). "auto" (the default): sa-c1 for N <= 100 unless it
// throws or the solver fails from it, then window, then zero.
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <type_traits>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "riembez/core/error.hpp"
#include "riembez/core/interrupt.hpp"
#include "riembez/methods/c2_methods.hpp"
#include "riembez/methods/flat_paper.hpp"
#include "riembez/methods/paper_composite.hpp"
#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/geometry/numerics.hpp"
#include "riembez/geometry/special_orthogonal.hpp"

namespace riembez {
namespace c2 {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kSqrt2 = 1.41421356237309504880;
/// A control vector c_j x_j this close to angle pi is rejected (the geodesic
/// from R_j to Z_j^+ would be the other one, or not unique).
constexpr double kAngleMargin = 1e-8;
/// The window start maps no point further than this from R_i (rad).
constexpr double kWindowMaxAngle = 2.5;

// ---------------------------------------------------------------------------
// SO(3) in closed form on fixed-size matrices (the fast path).
// ---------------------------------------------------------------------------
namespace so3f {
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;
using so::hat;
using so::vee;

/// The principal log, with the cut-locus threshold of so::log_so3_closed:
/// below pi/2 the axis from the skew part, with
/// theta / sin(theta) = atan2(s, c) / s (relatively accurate down to s = 0,
/// where it is 1, and well-conditioned up to pi/2); above, the axis from the
/// symmetric part, which stays accurate up to the cut locus. Double only, so
/// atan2 needs no smooth series (the library's version, also run on Jets and
/// Taylor2, uses an asin series below pi/3 and this axis branch above).
inline V3 log(const M3& R) {
  const V3 v = vee(R);  // sin(theta) * axis
  const double s = v.norm();
  const double c = 0.5 * (R.trace() - 1.0);
  if (c > 0.0) return s == 0.0 ? v : V3(v * (std::atan2(s, c) / s));
  const double theta = std::atan2(s, c);
  if (so::kPi - theta < so::kCutLocusAngleTol) so::throw_cut_locus(theta, R);
  M3 B = 0.5 * (R + R.transpose());
  B.diagonal().array() -= c;
  int j = 0;
  for (int i = 1; i < 3; ++i)
    if (B(i, i) > B(j, j)) j = i;
  V3 a = B.col(j) / std::sqrt(B(j, j) * (1.0 - c));
  if (a.dot(v) < 0.0) a = -a;
  return a * theta;
}

}  // namespace so3f

// ---------------------------------------------------------------------------
// Lie backends: the operations the C2 system needs, on coordinates.
// ---------------------------------------------------------------------------

/// SO(3), fixed size, closed forms.
struct So3Lie {
  using Vec = Eigen::Vector3d;
  using Blk = Eigen::Matrix3d;
  using Pt = Eigen::Matrix3d;

  int dim() const { return 3; }
  Vec zero() const { return Vec::Zero(); }
  Blk identity() const { return Blk::Identity(); }
  Blk zero_block() const { return Blk::Zero(); }
  Pt point(const Mat& m) const { return m; }
  Mat to_mat(const Pt& p) const { return p; }
  Vec vee(const Mat& xi) const { return so::vee(Blk(xi)); }
  Mat hat(const Vec& x) const { return so::hat(x); }
  Pt exp_at(const Pt& P, const Vec& x) const { return P * so::exp3(x); }
  Vec log_between(const Pt& P, const Pt& Q) const {
    try {
      return so3f::log(P.transpose() * Q);
    } catch (const CutLocusError& e) {
      throw CutLocusError(e.what(), Mat(P), Mat(Q));
    }
  }
  double frob(const Vec& x) const { return kSqrt2 * x.norm(); }
  double angle(const Vec& x) const { return x.norm(); }
  using J = so::So3ExpJacobians<double>;
  Vec right_jacobian_inverse_times(const Vec& a, const Vec& w) const { return J(a).right_jacobian_inverse_times(w); }
  Vec right_jacobian_times(const Vec& a, const Vec& w) const { return J(a).right_jacobian_times(w); }
  Blk right_jacobian(const Vec& v) const { return J(v).right_jacobian(); }
  Blk right_jacobian_inverse(const Vec& v) const { return J(v).right_jacobian_inverse(); }
  Blk left_jacobian_inverse(const Vec& v) const { return J(v).left_jacobian_inverse(); }
  Blk right_jacobian_inverse_derivative(const Vec& a, const Vec& b) const {
    return J(a).right_jacobian_inverse_derivative(b);
  }
};

/// Any Manifold through the runtime interface: R^m and SO(2) (flat), SO(n)
/// with f(ad) through the complex Schur form.
class GenericLie {
 public:
  using Vec = Eigen::VectorXd;
  using Blk = Eigen::MatrixXd;
  using Pt = Mat;

  explicit GenericLie(const Manifold& M) : M_(M) {
    if (M.is<Euclidean>()) {
      kind_ = Kind::Rm;
      n_ = M.rows();
      d_ = n_;
    } else if (M.is<SpecialOrthogonal>()) {
      n_ = M.rows();
      d_ = n_ * (n_ - 1) / 2;
      kind_ = n_ == 2 ? Kind::So2 : Kind::SOn;
    } else {
      throw MethodError("sa-c2-exact: the Lie-group Newton solve runs on SO(n) and R^m, not " + M.name());
    }
  }

  int dim() const { return d_; }
  Vec zero() const { return Vec::Zero(d_); }
  Blk identity() const { return Blk::Identity(d_, d_); }
  Blk zero_block() const { return Blk::Zero(d_, d_); }
  Pt point(const Mat& m) const { return m; }
  Mat to_mat(const Pt& p) const { return p; }

  Vec vee(const Mat& xi) const {
    if (kind_ == Kind::Rm) return xi.col(0);
    if (n_ == 3) return so::vee3(xi);
    Vec x(d_);
    int p = 0;
    for (int j = 0; j < n_; ++j)
      for (int k = j + 1; k < n_; ++k) x(p++) = 0.5 * (xi(k, j) - xi(j, k));
    return x;
  }
  Mat hat(const Vec& x) const {
    if (kind_ == Kind::Rm) return x;
    if (n_ == 3) return so::hat3(x(0), x(1), x(2));
    Mat X = Mat::Zero(n_, n_);
    int p = 0;
    for (int j = 0; j < n_; ++j)
      for (int k = j + 1; k < n_; ++k) {
        X(k, j) = x(p);
        X(j, k) = -x(p);
        ++p;
      }
    return X;
  }

  Pt exp_at(const Pt& P, const Vec& x) const { return M_.exp(P, M_.from_algebra(P, hat(x))); }
  Vec log_between(const Pt& P, const Pt& Q) const { return vee(M_.to_algebra(P, M_.log(P, Q))); }
  double frob(const Vec& x) const { return kind_ == Kind::Rm ? x.norm() : kSqrt2 * x.norm(); }
  /// Largest rotation angle of exp(hat(x)) (0 on R^m: no injectivity limit).
  double angle(const Vec& x) const {
    if (kind_ == Kind::Rm) return 0.0;
    if (kind_ == Kind::So2) return std::abs(x(0));
    const Mat X = hat(x);
    Eigen::SelfAdjointEigenSolver<Mat> es(Mat(X.transpose() * X), Eigen::EigenvaluesOnly);
    return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
  }

  Vec right_jacobian_inverse_times(const Vec& a, const Vec& w) const {
    if (flat()) return w;
    return vee(so::ExpJacobians(hat(a)).right_jacobian_inverse_times(hat(w)));
  }
  Vec right_jacobian_times(const Vec& a, const Vec& w) const {
    if (flat()) return w;
    return vee(so::ExpJacobians(hat(a)).right_jacobian_times(hat(w)));
  }
  Blk right_jacobian(const Vec& v) const {
    return op_matrix(v, [](const so::ExpJacobians& J, const Mat& Y) { return J.right_jacobian_times(Y); });
  }
  Blk right_jacobian_inverse(const Vec& v) const {
    return op_matrix(v, [](const so::ExpJacobians& J, const Mat& Y) { return J.right_jacobian_inverse_times(Y); });
  }
  Blk left_jacobian_inverse(const Vec& v) const {
    return op_matrix(v, [](const so::ExpJacobians& J, const Mat& Y) { return J.left_jacobian_inverse_times(Y); });
  }
  /// d/da [Jr^{-1}(a) b] by central differences (step 1e-5 (1 + |a|):
  /// truncation and rounding both ~1e-10).
  Blk right_jacobian_inverse_derivative(const Vec& a, const Vec& b) const {
    if (flat()) return zero_block();
    Blk D(d_, d_);
    const double h = 1e-5 * (1.0 + a.norm());
    for (int p = 0; p < d_; ++p) {
      Vec ap = a, am = a;
      ap(p) += h;
      am(p) -= h;
      D.col(p) = (right_jacobian_inverse_times(ap, b) - right_jacobian_inverse_times(am, b)) / (2.0 * h);
    }
    return D;
  }

 private:
  enum class Kind { Rm, So2, SOn };

  bool flat() const { return kind_ != Kind::SOn; }

  /// The d x d matrix of Y -> op(Y) in coordinates, from one Schur form.
  template <class Op>
  Blk op_matrix(const Vec& v, Op op) const {
    if (flat()) return identity();
    const so::ExpJacobians J(hat(v));
    Blk out(d_, d_);
    for (int p = 0; p < d_; ++p) out.col(p) = vee(op(J, hat(Vec::Unit(d_, p))));
    return out;
  }

  const Manifold& M_;
  Kind kind_ = Kind::Rm;
  int n_ = 0, d_ = 0;
};

template <class F>
auto with_lie(const Manifold& M, LieBackend backend, F&& f) {
  if (backend == LieBackend::Auto && M.is<SpecialOrthogonal>() && M.rows() == 3) return f(So3Lie{});
  return f(GenericLie(M));
}

/// Any other geometry (S^d, SPD(n), Gr(n,k), H^d, ...): coordinates in the
/// orthonormal basis of T_{R_j}, Z = Exp_R(B x). Its system is
/// GenericC2System (exact Jacobians by Taylor2T<Jet>, sa_c2_exact_generic.cpp).
class GeoCoords {
 public:
  using Vec = Eigen::VectorXd;
  using Blk = Eigen::MatrixXd;
  using Pt = Mat;
  explicit GeoCoords(const Manifold& M) : M_(M), d_(M.dim()) {}
  const Manifold& manifold() const { return M_; }
  int dim() const { return d_; }
  Vec zero() const { return Vec::Zero(d_); }
  Blk identity() const { return Blk::Identity(d_, d_); }
  Blk zero_block() const { return Blk::Zero(d_, d_); }
  Pt point(const Mat& m) const { return m; }
  Mat to_mat(const Pt& p) const { return p; }
  Pt exp_at(const Pt& P, const Vec& x) const { return M_.exp(P, M_.from_coordinates(P, x)); }
  Vec log_between(const Pt& P, const Pt& Q) const { return M_.to_coordinates(P, M_.log(P, Q)); }
  double frob(const Vec& x) const { return x.norm(); }
  /// |x| in units where the injectivity radius is pi (an upper bound of the
  /// injectivity fraction times pi on Gr, exact on S^d); 0 on Hadamard spaces.
  double angle(const Vec& x) const {
    const double r = M_.injectivity_radius();
    return std::isfinite(r) ? x.norm() * so::kPi / r : 0.0;
  }

 private:
  const Manifold& M_;
  int d_;
};

// ---------------------------------------------------------------------------
// The square C2 system.
// ---------------------------------------------------------------------------

template <class L>
class PaperC2System {
 public:
  using Vec = typename L::Vec;
  using Blk = typename L::Blk;
  using Pt = typename L::Pt;

  struct Eval {
    std::vector<Vec> r;
    std::vector<Blk> lower, diag, upper;  ///< dr_i/dx_{i-1}, dr_i/dx_i, dr_i/dx_{i+1}
    double rmax = 0.0;                    ///< max_i |r_i|_F
    double sumsq = 0.0;                   ///< sum_i |r_i|^2 (coordinates)
    double acc_scale = 0.0;               ///< mean one-sided acceleration norm (Frobenius)
    // Scratch reused between evaluations (no per-evaluation allocation: at
    // N = 10^4 the allocations and page faults cost more than the algebra).
    std::vector<Pt> zm, zp;

    /// Swaps the values (residuals, control points, norms) with o but not the
    /// Jacobian buffers: the solver evaluates Jacobians in one Eval only, so
    /// only one set of them is ever allocated (at N = 10^6 a second set is
    /// 360 MB; issue 6).
    void swap_values(Eval& o) {
      r.swap(o.r);
      zm.swap(o.zm);
      zp.swap(o.zp);
      std::swap(rmax, o.rmax);
      std::swap(sumsq, o.sumsq);
      std::swap(acc_scale, o.acc_scale);
    }
  };

  PaperC2System(const L& lie, const std::vector<Mat>& R, const KnotScales& sc = {})
      : lie_(lie), N_(static_cast<int>(R.size()) - 1), sc_(sc) {
    for (const Mat& m : R) R_.push_back(lie.point(m));
    for (int j = 1; j <= N_ - 1; ++j) c_.push_back(sc.uniform() ? paper::c1_tie_coefficient(j, N_) : sc.tie[j - 1]);
  }

  int N() const { return N_; }
  int unknowns() const { return N_ - 1; }
  const Pt& R(int k) const { return R_[k]; }
  double tie(int j) const { return c_[j - 1]; }
  /// k(k-1) of the segment on the right of knot i, and on its left, over
  /// that segment's squared (normalised) duration.
  double f_right(int i) const { return (i == N_ - 1 ? 2.0 : 6.0) * (sc_.uniform() ? 1.0 : sc_.right[i - 1]); }
  double f_left(int i) const { return (i == 1 ? 2.0 : 6.0) * (sc_.uniform() ? 1.0 : sc_.left[i - 1]); }
  /// The flat diagonal of dr_i/dx_i (BMV's fixed-point scaling).
  double flat_diagonal(int i) const { return -2.0 * tie(i) * f_right(i) + 2.0 * f_left(i); }

  /// False if some |c_j x_j| is within kAngleMargin of pi; CutLocusError if a
  /// log between consecutive control points is not unique.
  bool evaluate(const std::vector<Vec>& x, bool jacobian, Eval& out) const {
    const int n = unknowns();
    for (int j = 1; j <= n; ++j) {
      const double ang = lie_.angle(x[j - 1]) * std::max(1.0, std::abs(tie(j)));
      if (!(ang < so::kPi - kAngleMargin)) return false;
    }
    std::vector<Pt>& zm = out.zm;
    std::vector<Pt>& zp = out.zp;
    zm.resize(n);
    zp.resize(n);
    out.r.resize(n);
    if (jacobian) {
      out.lower.resize(n);
      out.diag.resize(n);
      out.upper.resize(n);
      out.lower[0] = lie_.zero_block();
      out.upper[n - 1] = lie_.zero_block();
    }
    for (int j = 1; j <= n; ++j) {
      const Vec xp = tie(j) * x[j - 1];
      zm[j - 1] = lie_.exp_at(R_[j], x[j - 1]);
      zp[j - 1] = lie_.exp_at(R_[j], xp);
    }
    // Jr(x_j) and Jr(c_j x_j), each used by two knots, rolled along i rather
    // than stored (memory at N = 10^6, issue 6): jm = Jr(x_{i-1}),
    // jp = Jr(c_i x_{i-1}), jp_prev = Jr(c_{i-1} x_{i-2}).
    Blk jm, jp, jp_prev;
    if (jacobian) {
      jm = lie_.right_jacobian(x[0]);
      jp = lie_.right_jacobian(Vec(tie(1) * x[0]));
    }
    out.rmax = out.sumsq = out.acc_scale = 0.0;
    const Blk I = lie_.identity();
    for (int i = 1; i <= n; ++i) {
      const Vec& xi = x[i - 1];
      // Right side: (R_i, Z_i^+, Z_{i+1}^- or R_N).
      const Vec aR = tie(i) * xi;
      const bool right_cubic = i + 1 <= n;
      const Vec BR = lie_.log_between(zp[i - 1], right_cubic ? zm[i] : R_[N_]);
      const Vec GR = lie_.right_jacobian_inverse_times(aR, BR) - aR;
      // Left side: (R_i, Z_i^-, Z_{i-1}^+ or R_0), reversed.
      const bool left_cubic = i >= 2;
      const Vec BL = lie_.log_between(zm[i - 1], left_cubic ? zp[i - 2] : R_[0]);
      const Vec GL = lie_.right_jacobian_inverse_times(xi, BL) - xi;
      const double fR = f_right(i), fL = f_left(i);
      out.r[i - 1] = fR * GR - fL * GL;
      const double rn = lie_.frob(out.r[i - 1]);
      out.rmax = numerics::max_or_nan(out.rmax, rn);
      out.sumsq += out.r[i - 1].squaredNorm();
      out.acc_scale += 0.5 * (fR * lie_.frob(GR) + fL * lie_.frob(GL));
      if (!jacobian) continue;
      const Blk JiaR = lie_.right_jacobian_inverse(aR), JiaL = lie_.right_jacobian_inverse(xi);
      const Blk dGR = lie_.right_jacobian_inverse_derivative(aR, BR) - JiaR * lie_.left_jacobian_inverse(BR) * jp - I;
      const Blk dGL = lie_.right_jacobian_inverse_derivative(xi, BL) - JiaL * lie_.left_jacobian_inverse(BL) * jm - I;
      out.diag[i - 1] = (fR * tie(i)) * dGR - fL * dGL;
      const Blk jm_next = right_cubic ? lie_.right_jacobian(x[i]) : jm;
      if (right_cubic) out.upper[i - 1] = fR * (JiaR * lie_.right_jacobian_inverse(BR) * jm_next);
      if (left_cubic) out.lower[i - 1] = (-fL * tie(i - 1)) * (JiaL * lie_.right_jacobian_inverse(BL) * jp_prev);
      if (right_cubic) {
        jp_prev = jp;
        jm = jm_next;
        jp = lie_.right_jacobian(Vec(tie(i + 1) * x[i]));
      }
    }
    out.acc_scale /= n;
    return true;
  }

 private:
  const L& lie_;
  int N_;
  KnotScales sc_;
  std::vector<Pt> R_;
  std::vector<double> c_;
};

/// The same system on a geometry without the Lie structure: residuals and
/// exact Jacobian blocks from generic_c2_evaluate (c2_methods.hpp).
class GenericC2System {
 public:
  struct Eval {
    std::vector<Eigen::VectorXd> r;
    std::vector<Eigen::MatrixXd> lower, diag, upper;
    double rmax = 0.0, sumsq = 0.0, acc_scale = 0.0;
    void swap_values(Eval& o) {
      r.swap(o.r);
      std::swap(rmax, o.rmax);
      std::swap(sumsq, o.sumsq);
      std::swap(acc_scale, o.acc_scale);
    }
  };
  GenericC2System(const GeoCoords& g, const std::vector<Mat>& R, const KnotScales& sc = {})
      : g_(g), R_(R), N_(static_cast<int>(R.size()) - 1), sc_(sc) {}
  int unknowns() const { return N_ - 1; }
  double tie(int j) const { return sc_.uniform() ? paper::c1_tie_coefficient(j, N_) : sc_.tie[j - 1]; }
  double f_right(int i) const { return (i == N_ - 1 ? 2.0 : 6.0) * (sc_.uniform() ? 1.0 : sc_.right[i - 1]); }
  double f_left(int i) const { return (i == 1 ? 2.0 : 6.0) * (sc_.uniform() ? 1.0 : sc_.left[i - 1]); }
  double flat_diagonal(int i) const { return -2.0 * tie(i) * f_right(i) + 2.0 * f_left(i); }
  /// False if some c_j B_j x_j reaches the injectivity radius (within the
  /// margin); CutLocusError if a log of the curve is not unique.
  bool evaluate(const std::vector<Eigen::VectorXd>& x, bool jacobian, Eval& out) const {
    const Manifold& M = g_.manifold();
    if (jacobian && last_ok_ && x == last_x_) {
      // Newton asks for the Jacobian at the iterate the line search has just
      // accepted: its residual (bit for bit what a new pass would give) and
      // its injectivity check are known, only the blocks are computed.
      GenericC2Eval e;
      generic_c2_evaluate(M, R_, x, true, e, false, sc_);
      out.lower = std::move(e.lower);
      out.diag = std::move(e.diag);
      out.upper = std::move(e.upper);
      out.r = last_.r;
      out.rmax = last_.rmax;
      out.sumsq = last_.sumsq;
      out.acc_scale = last_.acc_scale;
      return true;
    }
    last_ok_ = false;
    for (int j = 1; j <= unknowns(); ++j) {
      const Mat v = M.from_coordinates(R_[static_cast<std::size_t>(j)], x[static_cast<std::size_t>(j - 1)]);
      const double f = M.injectivity_fraction(R_[static_cast<std::size_t>(j)], v) * std::max(1.0, std::abs(tie(j)));
      if (!(f < 1.0 - kAngleMargin / so::kPi)) return false;
    }
    GenericC2Eval e;
    generic_c2_evaluate(M, R_, x, jacobian, e, true, sc_);
    for (const Eigen::VectorXd& r : e.r)
      if (!r.allFinite()) return false;
    last_x_ = x;
    last_.r = e.r;
    last_.rmax = e.rmax;
    last_.sumsq = e.sumsq;
    last_.acc_scale = e.acc_scale;
    last_ok_ = true;
    out.r = std::move(e.r);
    if (jacobian) {
      out.lower = std::move(e.lower);
      out.diag = std::move(e.diag);
      out.upper = std::move(e.upper);
    }
    out.rmax = e.rmax;
    out.sumsq = e.sumsq;
    out.acc_scale = e.acc_scale;
    return true;
  }

 private:
  const GeoCoords& g_;
  const std::vector<Mat>& R_;
  int N_;
  KnotScales sc_;
  // The last point evaluated successfully and its residual (a cache: the
  // system is logically const).
  mutable std::vector<Eigen::VectorXd> last_x_;
  mutable GenericC2Eval last_;
  mutable bool last_ok_ = false;
};

template <class L>
struct SystemOf {
  using type = PaperC2System<L>;
};
template <>
struct SystemOf<GeoCoords> {
  using type = GenericC2System;
};

/// Solves the block-tridiagonal J delta = rhs by block Thomas elimination;
/// falls back to a sparse LU if a pivot block is singular, the result is not
/// finite, or (Thomas does not pivot across blocks, so a small pivot block
/// can amplify rounding) the relative residual |J delta - rhs| / |rhs|
/// exceeds kThomasResidualTol. Returns false if both fail.
constexpr double kThomasResidualTol = 1e-9;

/// The periodic system's two corner blocks (none elsewhere): a cyclic
/// system goes straight to the sparse LU.
template <class E>
bool is_cyclic(const E& e) {
  if constexpr (std::is_base_of_v<CubicEndsEval, E>) return e.corner_upper.size() > 0;
  (void)e;
  return false;
}
template <class E, class Put>
void put_corners(const E& e, int n, Put&& put) {
  if constexpr (std::is_base_of_v<CubicEndsEval, E>) {
    if (e.corner_upper.size() == 0) return;
    put(0, n - 1, e.corner_upper);
    put(n - 1, 0, e.corner_lower);
  }
  (void)e, (void)n, (void)put;
}

template <class L, class E>
bool block_tridiagonal_solve(const L& lie, const E& e,
                             const std::vector<typename L::Vec>& rhs, std::vector<typename L::Vec>& delta) {
  using Vec = typename L::Vec;
  using Blk = typename L::Blk;
  const int n = static_cast<int>(rhs.size());
  std::vector<Blk> upper_scaled(n);  // D'_i^{-1} U_i
  std::vector<Vec> g(n);
  bool ok = !is_cyclic(e);
  for (int i = 0; i < n && ok; ++i) {
    Blk Dp = e.diag[i];
    Vec gi = rhs[i];
    if (i > 0) {
      Dp -= e.lower[i] * upper_scaled[i - 1];
      gi -= e.lower[i] * g[i - 1];
    }
    const Eigen::PartialPivLU<Blk> piv(Dp);  // used for this row only: not stored (memory at large N)
    const double det = piv.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-300) ok = false;
    if (!ok) break;
    if (i + 1 < n) upper_scaled[i] = piv.solve(e.upper[i]);
    g[i] = piv.solve(gi);
  }
  if (ok) {
    delta.assign(n, lie.zero());
    delta[n - 1] = g[n - 1];
    for (int i = n - 2; i >= 0; --i) delta[i] = g[i] - upper_scaled[i] * delta[i + 1];
    for (const Vec& v : delta)
      if (!v.allFinite()) ok = false;
    if (ok) {
      double res2 = 0.0, rhs2 = 0.0;
      for (int i = 0; i < n; ++i) {
        Vec ri = e.diag[i] * delta[i] - rhs[i];
        if (i > 0) ri += e.lower[i] * delta[i - 1];
        if (i + 1 < n) ri += e.upper[i] * delta[i + 1];
        res2 += ri.squaredNorm();
        rhs2 += rhs[i].squaredNorm();
      }
      if (std::sqrt(res2) <= kThomasResidualTol * std::sqrt(rhs2)) return true;
    }
  }
  // Fallback: assemble and factorise.
  const int d = lie.dim();
  std::vector<Eigen::Triplet<double>> trip;
  auto put = [&](int bi, int bj, const Blk& B) {
    for (int c = 0; c < d; ++c)
      for (int r = 0; r < d; ++r)
        if (B(r, c) != 0.0) trip.emplace_back(bi * d + r, bj * d + c, B(r, c));
  };
  for (int i = 0; i < n; ++i) {
    put(i, i, e.diag[i]);
    if (i > 0) put(i, i - 1, e.lower[i]);
    if (i + 1 < n) put(i, i + 1, e.upper[i]);
  }
  put_corners(e, n, put);
  Eigen::SparseMatrix<double> J(n * d, n * d);
  J.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(J);
  if (lu.info() != Eigen::Success) return false;
  Eigen::VectorXd b(n * d);
  for (int i = 0; i < n; ++i) b.segment(i * d, d) = rhs[i];
  const Eigen::VectorXd s = lu.solve(b);
  if (lu.info() != Eigen::Success || !s.allFinite()) return false;
  delta.assign(n, lie.zero());
  for (int i = 0; i < n; ++i) delta[i] = s.segment(i * d, d);
  return true;
}

template <class L>
std::vector<typename L::Vec> coordinates_of(const L& lie, const std::vector<Mat>& R, const std::vector<Mat>& Zminus) {
  std::vector<typename L::Vec> x;
  for (std::size_t j = 1; j + 1 < R.size(); ++j) x.push_back(lie.log_between(lie.point(R[j]), lie.point(Zminus[j - 1])));
  return x;
}

template <class L>
std::vector<Mat> zminus_of(const L& lie, const std::vector<Mat>& R, const std::vector<typename L::Vec>& x) {
  std::vector<Mat> Z;
  for (std::size_t j = 1; j + 1 < R.size(); ++j) Z.push_back(lie.to_mat(lie.exp_at(lie.point(R[j]), x[j - 1])));
  return Z;
}

struct SolverOutcome {
  bool converged = false;
  bool evaluated = false;  ///< the start could be evaluated (else rmax, start_rmax are +inf)
  int iterations = 0;
  int evaluations = 0;
  double rmax = std::numeric_limits<double>::infinity(), start_rmax = std::numeric_limits<double>::infinity();
  double tol = 0.0;
  std::string message;
};

template <class L, class Sys>
SolverOutcome run_solver(const L& lie, const Sys& sys, std::vector<typename L::Vec>& x,
                         const ExactC2Options& opt, std::vector<IterationRecord>& trace, Clock::time_point t_start) {
  using Vec = typename L::Vec;
  using Eval = typename Sys::Eval;
  const bool newton = opt.solver == C2Solver::Newton;
  const int max_it = opt.max_iterations > 0 ? opt.max_iterations : (newton ? 50 : 2000);
  const int n = sys.unknowns();
  SolverOutcome out;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t_start).count(); };
  auto try_eval = [&](const std::vector<Vec>& xx, bool jac, Eval& e) {
    ++out.evaluations;
    try {
      return sys.evaluate(xx, jac, e);
    } catch (const CutLocusError&) {
      return false;
    }
  };
  Eval cur, trial;
  std::vector<Vec> xn = x, rhs(n), delta;
  // Line-search trials evaluate the residual only; the Jacobian is built once
  // per accepted iterate (when the iteration goes on from it).
  if (!try_eval(x, false, cur)) {
    out.message = "the start is outside the injectivity radius (a control point is a distance pi from its knot or "
                  "from its neighbour)";
    return out;
  }
  out.evaluated = true;
  out.start_rmax = cur.rmax;
  // The fixed point is not monotone: keep its best iterate (by max |r_i|_F).
  // Newton's accepted iterates decrease |r|^2, so its last one is kept.
  std::vector<Vec> best_x;
  double best_rmax = cur.rmax;
  double step_norm = 0.0;
  for (int it = 0;; ++it) {
    interruption_point();
    out.tol = opt.tolerance * std::max(1.0, cur.acc_scale);
    out.rmax = cur.rmax;
    trace.push_back({it, cur.rmax, 0.0, step_norm, elapsed()});
    if (cur.rmax <= out.tol) {
      out.converged = true;
      break;
    }
    if (it >= max_it) {
      std::ostringstream os;
      os << "no convergence in " << max_it << (newton ? " Newton steps" : " fixed-point sweeps")
         << ": max |r_i|_F = " << cur.rmax << " > " << out.tol;
      out.message = os.str();
      break;
    }
    if (newton) {
      if (!try_eval(x, true, cur)) {  // the same point as before: cannot fail, but be safe
        out.message = "the Jacobian could not be evaluated at an accepted iterate";
        break;
      }
      for (int i = 0; i < n; ++i) rhs[i] = -cur.r[i];
      if (!block_tridiagonal_solve(lie, cur, rhs, delta)) {
        out.message = "the Newton system is singular";
        break;
      }
      bool accepted = false;
      double t = 1.0;
      for (int ls = 0; ls < 40; ++ls, t *= 0.5) {
        for (int i = 0; i < n; ++i) xn[i] = x[i] + t * delta[i];
        if (try_eval(xn, false, trial) &&
            (trial.sumsq <= (1.0 - 1e-4 * t) * cur.sumsq || trial.rmax <= out.tol)) {
          accepted = true;
          break;
        }
      }
      if (!accepted) {
        // At the rounding floor no step decreases |r|: accept convergence
        // within a factor 1e3 of the tolerance, else report the stall.
        if (cur.rmax <= 1e3 * out.tol) {
          out.converged = true;
        } else {
          std::ostringstream os;
          os << "the line search failed at max |r_i|_F = " << cur.rmax;
          out.message = os.str();
        }
        break;
      }
      step_norm = 0.0;
      double x_norm = 0.0;
      for (int i = 0; i < n; ++i) {
        step_norm = std::max(step_norm, lie.frob(Vec(t * delta[i])));
        x_norm = std::max(x_norm, lie.frob(xn[i]));
      }
      std::swap(x, xn);
      cur.swap_values(trial);  // cur's Jacobian is rebuilt at the new x before it is used
      // At the rounding floor: a step of rounding size that leaves the
      // residual within 1e3 of the tolerance. Newton then only dithers (the
      // max over N knots of the residual's rounding grows with N, and each
      // further iteration costs a Jacobian), so it stops here, converged.
      if (step_norm <= 1e-13 * std::max(1.0, x_norm) && cur.rmax <= 1e3 * out.tol && !(cur.rmax <= out.tol)) {
        out.rmax = cur.rmax;
        out.converged = true;
        out.iterations = it + 1;
        trace.push_back({it + 1, cur.rmax, 0.0, step_norm, elapsed()});
        break;
      }
    } else {
      step_norm = 0.0;
      for (int i = 0; i < n; ++i) {
        const Vec dx = cur.r[i] / sys.flat_diagonal(i + 1);
        xn[i] = x[i] - dx;
        step_norm = std::max(step_norm, lie.frob(dx));
      }
      Eval& next = trial;
      if (!try_eval(xn, false, next) || !std::isfinite(next.rmax)) {
        std::ostringstream os;
        os << "the fixed point left the injectivity radius at sweep " << it + 1 << " (max |r_i|_F was " << cur.rmax
           << ")";
        out.message = os.str();
        break;
      }
      if (!(next.rmax < 1e6 * std::max(1.0, out.start_rmax))) {
        std::ostringstream os;
        os << "the fixed point diverges (max |r_i|_F = " << next.rmax << " at sweep " << it + 1 << ")";
        out.message = os.str();
        break;
      }
      // Before x moves on: remember it if it is the best so far and the next
      // one is worse.
      if (next.rmax > cur.rmax && cur.rmax <= best_rmax) {
        best_x = x;
        best_rmax = cur.rmax;
      }
      std::swap(x, xn);
      cur.swap_values(next);
      if (cur.rmax <= best_rmax) {
        best_x.clear();  // the current iterate is the best
        best_rmax = cur.rmax;
      }
    }
    ++out.iterations;
  }
  if (!out.converged && !best_x.empty() && best_rmax < cur.rmax) {
    x = std::move(best_x);
    out.rmax = best_rmax;
    std::ostringstream os;
    os << "; returned the best iterate (max |r_i|_F = " << best_rmax << ")";
    out.message += os.str();
  }
  return out;
}

// ---------------------------------------------------------------------------
// Starts
// ---------------------------------------------------------------------------

/// The start velocity at knot i from its neighbours' logs: their central
/// difference for uniform times, the three-point derivative of the
/// parabola through them for steps hl = h_{i-1}, hr = h_i otherwise, as the
/// coordinates x_i (the left segment ends with velocity -k_L x_i / h_{i-1},
/// ERRATA 9).
template <class L>
typename L::Vec three_point_coordinates(const typename L::Vec& to_next, const typename L::Vec& to_prev, int i,
                                        const std::vector<double>& steps) {
  const double kL = i == 1 ? 2.0 : 3.0;
  if (steps.empty()) return -(0.5 * (to_next - to_prev)) / kL;
  const double hl = steps[i - 1], hr = steps[i];
  const typename L::Vec v = flat::three_point_velocity<typename L::Vec>(to_next, to_prev, hl, hr);
  return -(v * hl) / kL;
}

template <class L>
std::vector<typename L::Vec> catmull_rom_coordinates(const L& lie, const std::vector<Mat>& R,
                                                     const std::vector<double>& steps = {}) {
  const int N = static_cast<int>(R.size()) - 1;
  std::vector<typename L::Vec> x;
  for (int i = 1; i <= N - 1; ++i) {
    const auto Ri = lie.point(R[i]);
    x.push_back(three_point_coordinates<L>(lie.log_between(Ri, lie.point(R[i + 1])),
                                           lie.log_between(Ri, lie.point(R[i - 1])), i, steps));
  }
  return x;
}

template <class L>
std::vector<typename L::Vec> window_coordinates(const L& lie, const std::vector<Mat>& R, int w,
                                                const std::vector<double>& steps = {}) {
  using Vec = typename L::Vec;
  const int N = static_cast<int>(R.size()) - 1;
  const int d = lie.dim();
  std::vector<Vec> x;
  for (int i = 1; i <= N - 1; ++i) {
    const auto Ri = lie.point(R[i]);
    std::vector<Vec> left, right;  // Log_{R_i} R_{i-1}, R_{i-2}, ... and R_{i+1}, ...
    auto grow = [&](std::vector<Vec>& side, int step) {
      for (int k = i + step; std::abs(k - i) <= w && k >= 0 && k <= N; k += step) {
        try {
          const Vec q = lie.log_between(Ri, lie.point(R[k]));
          if (lie.angle(q) > kWindowMaxAngle) break;
          side.push_back(q);
        } catch (const CutLocusError&) {
          break;
        }
      }
    };
    grow(left, -1);
    grow(right, +1);
    const int lo = i - static_cast<int>(left.size()), hi = i + static_cast<int>(right.size());
    if (left.empty() || right.empty() || hi - lo < flat::kMinSegments) {
      x.push_back(three_point_coordinates<L>(lie.log_between(Ri, lie.point(R[i + 1])),
                                             lie.log_between(Ri, lie.point(R[i - 1])), i, steps));
      continue;
    }
    Eigen::MatrixXd P(hi - lo + 1, d);
    for (int k = lo; k <= hi; ++k) {
      if (k < i) P.row(k - lo) = left[i - k - 1].transpose();
      else if (k > i) P.row(k - lo) = right[k - i - 1].transpose();
      else P.row(k - lo).setZero();
    }
    // The window's own segments: a quadratic at each artificial end, as in
    // the full system, with the data's durations.
    const Eigen::MatrixXd B =
        steps.empty() ? flat::c2_exact_controls(P)
                      : flat::c2_exact_controls(P, std::vector<double>(steps.begin() + lo, steps.begin() + hi));
    x.push_back(Vec(B.row(i - lo - 1).transpose()));
  }
  return x;
}

template <class L>
ExactC2Result solve_with(const Manifold& M, const L& lie, const std::vector<Mat>& R, const ExactC2Options& opt) {
  using Vec = typename L::Vec;
  const auto t_start = Clock::now();
  const int N = static_cast<int>(R.size()) - 1;
  if (N < flat::kMinSegments)
    throw MethodError("sa-c2-exact: need N >= 3 (at least 4 data points), got N = " + std::to_string(N));
  const KnotScales scales(N, opt.steps);
  const typename SystemOf<L>::type sys(lie, R, scales);

  auto attempt = [&](const std::string& start_name, std::vector<Vec> x) {
    ExactC2Result r;
    r.start_used = start_name;
    const SolverOutcome o = run_solver(lie, sys, x, opt, r.trace, t_start);
    r.converged = o.converged;
    r.evaluated = o.evaluated;
    r.iterations = o.iterations;
    r.residual_evaluations = o.evaluations;
    r.residual_max = o.rmax;
    r.start_residual_max = o.start_rmax;
    r.tolerance_abs = o.tol;
    if (!o.message.empty()) r.notes.push_back("start " + start_name + ": " + o.message);
    r.Zminus = zminus_of(lie, R, x);
    return r;
  };

  // Auto: the first converged attempt, else the best of all attempts (the
  // smallest final max |r_i|_F; +inf for a start that could not be evaluated).
  auto better = [](const ExactC2Result& a, const ExactC2Result& b) {
    return (a.converged && !b.converged) || (a.converged == b.converged && a.residual_max < b.residual_max);
  };
  std::vector<std::string> earlier;
  ExactC2Result sa_c1_result;
  bool have_sa_c1_result = false;
  if (opt.start == C2Start::SaC1 || (opt.start == C2Start::Auto && N <= opt.sa_c1_max_N)) {
    std::vector<Vec> x;
    bool have = false;
    try {
      std::vector<Mat> z;
      for (int i = 1; i <= N - 1; ++i) z.push_back(paper::algorithm1_control(M, R, i, nullptr, opt.steps));
      x = coordinates_of(lie, R, z);
      have = true;
    } catch (const CutLocusError& e) {
      if (opt.start == C2Start::SaC1) throw;
      earlier.push_back(std::string("start sa-c1 impossible, using window: ") + e.what());
    }
    if (have) {
      ExactC2Result r = attempt("sa-c1", std::move(x));
      if (r.converged || opt.start == C2Start::SaC1) {
        r.Zplus = paper::c1_plus_from_minus(M, R, r.Zminus, opt.steps);
        return r;
      }
      std::ostringstream os;
      os << "start sa-c1 did not converge (" << r.iterations << " iterations, max |r_i|_F = " << r.residual_max
         << "); restarted from window";
      earlier.push_back(os.str());
      for (const std::string& note : r.notes) earlier.push_back(note);
      r.notes.clear();  // kept in `earlier`
      sa_c1_result = std::move(r);
      have_sa_c1_result = true;
    }
  }
  const std::vector<Vec> zero(static_cast<std::size_t>(N - 1), lie.zero());
  ExactC2Result res;
  bool have_res = false;
  try {
    res = opt.start == C2Start::CatmullRom ? attempt("catmull-rom", catmull_rom_coordinates(lie, R, opt.steps))
          : opt.start == C2Start::Zero     ? attempt("zero", zero)
                                           : attempt("window", window_coordinates(lie, R, opt.window, opt.steps));
    have_res = true;
  } catch (const CutLocusError& e) {
    if (opt.start != C2Start::Auto) throw;
    earlier.push_back(std::string("start window impossible, using zero: ") + e.what());
  }
  if (opt.start == C2Start::Auto && !(have_res && res.converged)) {
    // Last resort: near-antipodal consecutive data (steps close to pi) can
    // leave the window start (which then degrades to Catmull-Rom) in the
    // basin of a non-zero local minimum of |r|^2 where Newton stalls; the
    // zero start (BMV's) has been seen to escape it (tests: steady spin).
    if (have_res) {
      std::ostringstream os;
      os << "start window did not converge (" << res.iterations << " iterations, max |r_i|_F = " << res.residual_max
         << "); restarted from zero";
      earlier.push_back(os.str());
      for (const std::string& note : res.notes) earlier.push_back(note);
      res.notes.clear();
    }
    ExactC2Result second = attempt("zero", zero);
    for (const std::string& note : second.notes) earlier.push_back(note);
    second.notes.clear();
    if (!have_res || better(second, res)) res = std::move(second);
    if (have_sa_c1_result && better(sa_c1_result, res)) res = std::move(sa_c1_result);
    if (!res.converged) earlier.push_back("no start converged: returned the best attempt (start " + res.start_used + ")");
  }
  res.notes.insert(res.notes.begin(), earlier.begin(), earlier.end());
  res.Zplus = paper::c1_plus_from_minus(M, R, res.Zminus, opt.steps);
  return res;
}

// ---------------------------------------------------------------------------
// Natural, clamped and periodic ends: every segment cubic (CubicEnds)
// ---------------------------------------------------------------------------

/// The all-cubic system for run_solver, on any manifold (coordinates of
/// tangent_frame at each knot, exact Jacobians: cubic_ends_evaluate).
class CubicEndsSystem {
 public:
  struct Eval : CubicEndsEval {
    void swap_values(Eval& o) {
      r.swap(o.r);
      std::swap(rmax, o.rmax);
      std::swap(sumsq, o.sumsq);
      std::swap(acc_scale, o.acc_scale);
    }
  };
  CubicEndsSystem(const Manifold& M, const std::vector<Mat>& R, const CubicEnds& e) : M_(M), R_(R), e_(e) {}
  int N() const { return static_cast<int>(R_.size()) - 1; }
  int unknowns() const { return e_.unknowns(N()); }
  double flat_diagonal(int) const { return 1.0; }  // the fixed point is refused for these ends
  bool evaluate(const std::vector<Eigen::VectorXd>& x, bool jacobian, Eval& out) const {
    const std::vector<double>& h = e_.scales.steps;
    for (int u = 0; u < unknowns(); ++u) {
      const int j = e_.knot_of(u);
      // The largest multiple of this unknown's vector that a control point uses.
      double c = 1.0;
      if (j >= 1 && j <= N() - 1) c = std::max(1.0, h[j] / h[j - 1]);
      if (j == N() && e_.kind == EndKind::Periodic) c = std::max(1.0, h[0] / h[N() - 1]);
      const Mat v = M_.from_coordinates(R_[static_cast<std::size_t>(j)], x[static_cast<std::size_t>(u)]);
      if (!(M_.injectivity_fraction(R_[static_cast<std::size_t>(j)], v) * c < 1.0 - kAngleMargin / so::kPi))
        return false;
    }
    cubic_ends_evaluate(M_, R_, e_, x, jacobian, out);
    for (const Eigen::VectorXd& r : out.r)
      if (!r.allFinite()) return false;
    return true;
  }

 private:
  const Manifold& M_;
  const std::vector<Mat>& R_;
  const CubicEnds& e_;
};

/// Start: the three-point velocity at every knot (one-sided at natural
/// ends, across the seam for periodic ones), as the unknowns' vectors.
std::vector<Eigen::VectorXd> cubic_ends_start(const Manifold& M, const std::vector<Mat>& R, const CubicEnds& e) {
  const int N = static_cast<int>(R.size()) - 1;
  const std::vector<double>& h = e.scales.steps;
  const auto lg = [&](int i, int k) { return M.to_coordinates(R[static_cast<std::size_t>(i)], M.log(R[i], R[k])); };
  std::vector<Eigen::VectorXd> x;
  for (int u = 0; u < e.unknowns(N); ++u) {
    const int j = e.knot_of(u);
    if (j == 0) {
      x.push_back(lg(0, 1) / 3.0);  // Log Z_0^+ = h_0 v_0 / 3 with the chord velocity
    } else if (j == N && e.kind == EndKind::Natural) {
      x.push_back(lg(N, N - 1) / 3.0);  // Log Z_N^- = -h_{N-1} v_N / 3
    } else if (j == N) {  // periodic: R_N = R_0, neighbours R_{N-1} and R_1
      const Eigen::VectorXd v = flat::three_point_velocity<Eigen::VectorXd>(lg(0, 1), lg(0, N - 1), h[N - 1], h[0]);
      x.push_back(-h[N - 1] * v / 3.0);
    } else {
      const Eigen::VectorXd v = flat::three_point_velocity<Eigen::VectorXd>(lg(j, j + 1), lg(j, j - 1), h[j - 1], h[j]);
      x.push_back(-h[j - 1] * v / 3.0);
    }
  }
  return x;
}

}  // namespace

CubicEndsResult solve_cubic_ends(const Manifold& M, const std::vector<Mat>& data, const EndConditions& ends,
                                 const std::vector<double>& raw_steps, const ExactC2Options& opt) {
  const auto t_start = Clock::now();
  const int N = static_cast<int>(data.size()) - 1;
  if (N < flat::kMinSegments)
    throw MethodError("sa-c2-exact: need N >= 3 (at least 4 data points), got N = " + std::to_string(N));
  if (static_cast<int>(raw_steps.size()) != N) throw MethodError("sa-c2-exact: one step per segment needed");
  if (opt.solver != C2Solver::Newton)
    throw InputError("option 'solver'", "natural, clamped and periodic ends are solved by Newton only");
  std::vector<Mat> R = data;
  if (ends.kind == EndKind::Periodic) R.back() = R.front();  // the seam is one point
  CubicEnds e;
  e.kind = ends.kind;
  e.scales = KnotScales(N, raw_steps);
  if (ends.kind == EndKind::Clamped) {
    // Log_{R_0} Z_0^+ = h_0 v_0 / 3, Log_{R_N} Z_N^- = -h_{N-1} v_N / 3 in
    // physical time (the velocities are per unit time).
    e.start_vector = ends.start_velocity * (raw_steps.front() / 3.0);
    e.end_vector = ends.end_velocity * (-raw_steps.back() / 3.0);
    for (const auto& [p, v] : {std::pair{&R.front(), &e.start_vector}, std::pair{&R.back(), &e.end_vector}})
      if (!(M.injectivity_fraction(*p, *v) < 1.0))
        throw MethodError("sa-c2-exact: a clamped end velocity puts its control point beyond the injectivity radius");
  } else if (ends.kind != EndKind::Natural && ends.kind != EndKind::Periodic) {
    throw MethodError("solve_cubic_ends: ends must be natural, clamped or periodic");
  }
  const CubicEndsSystem sys(M, R, e);
  std::vector<Eigen::VectorXd> x = cubic_ends_start(M, R, e);
  CubicEndsResult res;
  const GeoCoords coords(M);
  const SolverOutcome o = run_solver(coords, sys, x, opt, res.trace, t_start);
  res.converged = o.converged;
  res.evaluated = o.evaluated;
  res.iterations = o.iterations;
  res.residual_max = o.rmax;
  res.start_residual_max = o.start_rmax;
  res.tolerance_abs = o.tol;
  if (!o.message.empty()) res.notes.push_back(o.message);
  // Every segment's control points.
  const std::vector<double>& h = e.scales.steps;
  const auto vec = [&](int u, int j) { return M.from_coordinates(R[static_cast<std::size_t>(j)], x[static_cast<std::size_t>(u)]); };
  for (int s = 0; s < N; ++s) {
    Mat plus, minus;
    if (s >= 1) plus = vec(e.unknown_of(s, N), s) * (-h[s] / h[s - 1]);
    else if (e.kind == EndKind::Natural) plus = vec(0, 0);
    else if (e.kind == EndKind::Clamped) plus = e.start_vector;
    else plus = vec(e.unknown_of(N, N), N) * (-h[0] / h[N - 1]);
    if (s + 1 <= N - 1 || e.kind != EndKind::Clamped) minus = vec(e.unknown_of(s + 1, N), s + 1);
    else minus = e.end_vector;
    res.segments.push_back({R[s], M.exp(R[s], plus), M.exp(R[s + 1], minus), R[s + 1]});
  }
  return res;
}

namespace {

C2Start parse_start(const std::string& s) {
  if (s == "auto") return C2Start::Auto;
  if (s == "sa-c1") return C2Start::SaC1;
  if (s == "window") return C2Start::Window;
  if (s == "catmull-rom") return C2Start::CatmullRom;
  if (s == "zero") return C2Start::Zero;
  throw InputError("option 'start'", "expected auto, sa-c1, window, catmull-rom or zero, got '" + s + "'");
}
C2Solver parse_solver(const std::string& s) {
  if (s == "newton") return C2Solver::Newton;
  if (s == "fixed-point" || s == "bmv") return C2Solver::FixedPoint;
  throw InputError("option 'solver'", "expected newton or fixed-point (bmv), got '" + s + "'");
}
LieBackend parse_backend(const std::string& s) {
  if (s == "auto") return LieBackend::Auto;
  if (s == "generic") return LieBackend::Generic;
  throw InputError("option 'backend'", "expected auto or generic, got '" + s + "'");
}

class SaC2Exact : public Method {
 public:
  std::string name() const override { return "sa-c2-exact"; }
  std::string description() const override {
    return "ours: the paper's segments (quadratic ends, cubics), C2 at every interior knot and every data point "
           "kept, one square nonlinear system solved by Newton (block-tridiagonal analytic Jacobian)";
  }
  int min_N() const override { return flat::kMinSegments; }
  std::vector<std::string> option_keys() const override {
    return {"start", "solver", "backend", "window", "sa_c1_max_N", "max_iterations", "tolerance"};
  }
  bool nonuniform_times() const override { return true; }
  std::vector<EndKind> end_conditions() const override {
    return {EndKind::Paper, EndKind::Natural, EndKind::Clamped, EndKind::Periodic};
  }

 protected:
  Solution build(const InterpolationProblem& p) const override {
    ExactC2Options opt;
    opt.steps = p.nonuniform_steps();
    const Options& o = p.options;
    opt.start = parse_start(o.get_string("start", "auto"));
    opt.solver = parse_solver(o.get_string("solver", "newton"));
    opt.backend = parse_backend(o.get_string("backend", "auto"));
    opt.window = o.get_int("window", opt.window);
    opt.sa_c1_max_N = o.get_int("sa_c1_max_N", opt.sa_c1_max_N);
    opt.max_iterations = o.get_int("max_iterations", opt.max_iterations);
    opt.tolerance = o.get_double("tolerance", opt.tolerance);
    if (opt.window < 2) throw InputError("option 'window'", "must be >= 2, got " + std::to_string(opt.window));
    if (opt.max_iterations < 0) throw InputError("option 'max_iterations'", "must be >= 0");
    if (!(opt.tolerance > 0.0)) throw InputError("option 'tolerance'", "must be > 0");
    if (p.ends.kind != EndKind::Default && p.ends.kind != EndKind::Paper) return build_cubic_ends(p, opt);

    ExactC2Result r = solve_paper_c2(*p.manifold, p.points, opt);
    const std::string wrapped = paper::wrapped_tie_note(paper::wrapped_tie(*p.manifold, p.points, r.Zminus, opt.steps));
    Solution s;
    paper::fill_solution(s, p, p.points, std::move(r.Zminus), std::move(r.Zplus));
    s.status = r.converged ? "ok" : "not_converged";
    s.notes = r.notes;
    if (!wrapped.empty()) s.notes.push_back(wrapped);
    {
      std::ostringstream os;
      os << "start " << r.start_used << ", " << (opt.solver == C2Solver::Newton ? "Newton" : "fixed point (BMV)")
         << ": ";
      if (r.evaluated)
        os << r.iterations << " iterations, max |r_i|_F " << r.start_residual_max << " -> " << r.residual_max
           << " (tolerance " << r.tolerance_abs << ")";
      else
        os << "the start could not be evaluated (outside the injectivity radius); the returned curve is the start, "
              "its C2 residual unknown";
      s.notes.push_back(os.str());
    }
    s.trace = r.trace;
    s.extra["iterations"] = r.iterations;
    s.extra["residual_evaluations"] = r.residual_evaluations;
    if (r.evaluated) {  // no residual to report otherwise (no NaN, no inf in the tables)
      s.extra["c2_residual_max"] = r.residual_max;
      s.extra["start_residual_max"] = r.start_residual_max;
    }
    return s;
  }

 private:
  /// Natural, clamped or periodic ends: all cubic segments (solve_cubic_ends).
  Solution build_cubic_ends(const InterpolationProblem& p, const ExactC2Options& opt) const {
    std::vector<double> steps = p.nonuniform_steps();
    if (steps.empty()) steps.assign(static_cast<std::size_t>(p.N()), p.dt);
    CubicEndsResult r = solve_cubic_ends(*p.manifold, p.points, p.ends, steps, opt);
    Solution s;
    for (std::size_t i = 0; i < r.segments.size(); ++i) {
      s.control_points.emplace_back("Z" + std::to_string(i) + "+", r.segments[i][1]);
      s.control_points.emplace_back("Z" + std::to_string(i + 1) + "-", r.segments[i][2]);
    }
    if (p.uniform_times())
      s.curve = std::make_shared<BezierSpline>(p.manifold, p.t0, p.dt, std::move(r.segments));
    else
      s.curve = std::make_shared<BezierSpline>(p.manifold, p.times, std::move(r.segments));
    s.status = r.converged ? "ok" : "not_converged";
    s.notes = r.notes;
    std::ostringstream os;
    os << to_string(p.ends.kind) << " ends (every segment cubic), Newton: ";
    if (r.evaluated)
      os << r.iterations << " iterations, max |r_i|_F " << r.start_residual_max << " -> " << r.residual_max
         << " (tolerance " << r.tolerance_abs << ")";
    else
      os << "the start could not be evaluated (outside the injectivity radius)";
    s.notes.push_back(os.str());
    s.trace = r.trace;
    s.extra["iterations"] = r.iterations;
    if (r.evaluated) {
      s.extra["c2_residual_max"] = r.residual_max;
      s.extra["start_residual_max"] = r.start_residual_max;
    }
    return s;
  }
};

}  // namespace

// ---------------------------------------------------------------------------
// Public pieces
// ---------------------------------------------------------------------------

Eigen::VectorXd algebra_coordinates(const Manifold& M, const Mat& xi) {
  return with_lie(M, LieBackend::Generic, [&](const auto& lie) { return Eigen::VectorXd(lie.vee(xi)); });
}

Mat algebra_from_coordinates(const Manifold& M, const Eigen::VectorXd& x) {
  return with_lie(M, LieBackend::Generic, [&](const auto& lie) { return lie.hat(x); });
}

Mat dexpinv(const Manifold& M, const Mat& A, const Mat& W) {
  return with_lie(M, LieBackend::Auto, [&](const auto& lie) {
    using Vec = typename std::decay_t<decltype(lie)>::Vec;
    return lie.hat(lie.right_jacobian_inverse_times(Vec(lie.vee(A)), Vec(lie.vee(W))));
  });
}

Mat dexp(const Manifold& M, const Mat& A, const Mat& W) {
  return with_lie(M, LieBackend::Auto, [&](const auto& lie) {
    using Vec = typename std::decay_t<decltype(lie)>::Vec;
    return lie.hat(lie.right_jacobian_times(Vec(lie.vee(A)), Vec(lie.vee(W))));
  });
}

Mat bezier_start_acceleration(const Manifold& M, const Mat& b0, const Mat& b1, const Mat& b2, int degree) {
  if (degree < 2) throw MethodError("bezier_start_acceleration: degree must be >= 2");
  const Mat A = M.to_algebra(b0, M.log(b0, b1));
  const Mat B = M.to_algebra(b1, M.log(b1, b2));
  return M.from_algebra(b0, dexpinv(M, A, Mat(B - A)) * static_cast<double>(degree * (degree - 1)));
}

std::vector<Mat> paper_c2_residuals(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zminus) {
  if (static_cast<int>(R.size()) - 1 < flat::kMinSegments || Zminus.size() + 2 != R.size())
    throw MethodError("paper_c2_residuals: need N >= 3 and N - 1 control points");
  return with_lie(M, LieBackend::Auto, [&](const auto& lie) {
    using L = std::decay_t<decltype(lie)>;
    const PaperC2System<L> sys(lie, R);
    typename PaperC2System<L>::Eval e;
    if (!sys.evaluate(coordinates_of(lie, R, Zminus), false, e))
      throw MethodError("paper_c2_residuals: a control point is a distance pi from its knot");
    std::vector<Mat> out;
    for (const auto& r : e.r) out.push_back(lie.hat(r));
    return out;
  });
}

C2Linearisation paper_c2_linearisation(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zminus,
                                       LieBackend backend) {
  if (static_cast<int>(R.size()) - 1 < flat::kMinSegments || Zminus.size() + 2 != R.size())
    throw MethodError("paper_c2_linearisation: need N >= 3 and N - 1 control points");
  return with_lie(M, backend, [&](const auto& lie) {
    using L = std::decay_t<decltype(lie)>;
    const PaperC2System<L> sys(lie, R);
    typename PaperC2System<L>::Eval e;
    if (!sys.evaluate(coordinates_of(lie, R, Zminus), true, e))
      throw MethodError("paper_c2_linearisation: a control point is a distance pi from its knot");
    const int n = sys.unknowns(), d = lie.dim();
    C2Linearisation out{Eigen::VectorXd(n * d), Eigen::MatrixXd::Zero(n * d, n * d)};
    for (int i = 0; i < n; ++i) {
      out.residual.segment(i * d, d) = e.r[i];
      out.jacobian.block(i * d, i * d, d, d) = e.diag[i];
      if (i > 0) out.jacobian.block(i * d, (i - 1) * d, d, d) = e.lower[i];
      if (i + 1 < n) out.jacobian.block(i * d, (i + 1) * d, d, d) = e.upper[i];
    }
    return out;
  });
}

ExactC2Result solve_paper_c2(const Manifold& M, const std::vector<Mat>& R, const ExactC2Options& options) {
  if (!M.is_lie_group()) return solve_with(M, GeoCoords(M), R, options);
  return with_lie(M, options.backend, [&](const auto& lie) { return solve_with(M, lie, R, options); });
}

std::vector<Mat> window_start(const Manifold& M, const std::vector<Mat>& R, int window,
                              const std::vector<double>& steps) {
  if (!M.is_lie_group()) return zminus_of(GeoCoords(M), R, window_coordinates(GeoCoords(M), R, window, steps));
  return with_lie(M, LieBackend::Auto,
                  [&](const auto& lie) { return zminus_of(lie, R, window_coordinates(lie, R, window, steps)); });
}

std::vector<Mat> catmull_rom_start(const Manifold& M, const std::vector<Mat>& R, const std::vector<double>& steps) {
  if (!M.is_lie_group()) return zminus_of(GeoCoords(M), R, catmull_rom_coordinates(GeoCoords(M), R, steps));
  return with_lie(M, LieBackend::Auto,
                  [&](const auto& lie) { return zminus_of(lie, R, catmull_rom_coordinates(lie, R, steps)); });
}

KnotScales::KnotScales(int N, const std::vector<double>& h) {
  if (h.empty()) return;
  if (static_cast<int>(h.size()) != N)
    throw MethodError("sa-c2-exact: " + std::to_string(h.size()) + " steps for N = " + std::to_string(N));
  double mean = 0.0;
  for (double v : h) mean += v / N;
  for (double v : h) steps.push_back(v / mean);
  for (int j = 1; j <= N - 1; ++j) {
    tie.push_back(paper::c1_tie_coefficient(j, N, steps));
    right.push_back(1.0 / (steps[j] * steps[j]));
    left.push_back(1.0 / (steps[j - 1] * steps[j - 1]));
  }
}

}  // namespace c2

std::unique_ptr<Method> make_sa_c2_exact() { return std::make_unique<c2::SaC2Exact>(); }

}  // namespace riembez
