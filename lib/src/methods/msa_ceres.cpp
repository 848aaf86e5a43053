// msa-ceres: the full Riemannian minimum-MSA C1 composite Bezier, and every
// piece of Ceres automatic differentiation in riembez (the residuals of
// msa-ceres and of riemannian-cubic), so that only this file instantiates
// the geometry on ceres::Jet (it is the slow one to compile).
//
// The unknowns are the free control points Z_1^-, ..., Z_{N-1}^- of the
// paper's composite (the ties of ERRATA 9 give the Z^+), on any space of the
// type list. The energy is int |D_t gamma'|^2 dt in the space's metric,
// discretised PER SEGMENT (each residual block
// depends on one segment's control points: block-tridiagonal normal
// equations, cost linear in N). Two discretisations (option
// `discretisation`):
//
//  - "gauss" (default): the EXACT covariant acceleration at the K
//    Gauss-Legendre nodes of each segment, weighted by the Gauss weights.
//    The curve point gamma(u) and its first two u-derivatives come from the
//    templated geodesic de Casteljau evaluated on T2<T>, a second-order
//    forward-mode scalar in u over T = double or ceres::Jet (the parameter
//    derivatives). The residual is the space's covariant_acceleration of
//    that ambient jet in orthonormal coordinates at gamma(u); on SO(n), with
//    omega = gamma^T gamma' (left-trivialised velocity) and a bi-invariant
//    metric, D_t gamma' = gamma omega' and
//        omega' = gamma'^T gamma' + gamma^T gamma''
//    (= xi''(0) of the normal coordinates the metrics use; no log needed).
//    The integrand is smooth on a segment, so the quadrature converges
//    spectrally; on R^m (and SO(2)) it is a polynomial of degree 2 and K >= 2
//    nodes integrate it exactly: the discrete optimum IS the paper's flat
//    C1 MSA optimum.
//  - "fd": the geodesic finite differences of Boumal & Absil (2011) on K+1
//    equally spaced samples of each segment, a_l = [Log_{g_l} g_{l+1} +
//    Log_{g_l} g_{l-1}] / h^2 at the K-1 interior samples, with the
//    trapezoid rule whose knot values are replaced by their neighbours
//    (weights 3/2 there). Not across knots: the C1 composite's acceleration
//    jumps at every knot, and the central stencil at a knot sample measures
//    |(a_- + a_+)/2|^2 instead of (|a_-|^2 + |a_+|^2)/2, an O(h) error per
//    knot. Per segment the energy error is O(h^2).
//
// Why "gauss" is the default: the gain of the full Riemannian optimum over
// sa-c1 is small (on SO(3) random walks ~1e-6 relative at sigma = 0.3 and
// ~2e-4 at sigma = 1), far below the O(h^2) bias of "fd" at any affordable
// K (1e-2 at K = 16). The "fd" optimum then has a HIGHER true msa than
// sa-c1 and the method returns its start; with "gauss" at K = 8 the
// discrete energy equals the msa metric to ~1e-10.
//
// Jacobians: each cost function evaluates its functor on ceres::Jet with the
// Jet lanes seeded along the TANGENT directions B e_k of the blocks (the
// columns of the manifold's PlusJacobian B: first-order exact for
// Plus(X, delta)), i.e. it differentiates in the manifold's local
// coordinates directly (dim lanes per block instead of the ambient size),
// and returns the ambient Jacobian J_local C, C the left inverse of B
// (MinusJacobian; P^T on SO(n)); Ceres multiplies by B again and, as C B = I,
// recovers J_local exactly. Directions are processed kLanes at a time.
#include "riembez/geometry/jet_support.hpp"  // first: value_of for ceres::Jet

#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <sstream>

#include <ceres/cost_function.h>
#include <ceres/problem.h>

#include "riembez/core/error.hpp"
#include "riembez/methods/ceres_methods.hpp"
#include "riembez/methods/flat_paper.hpp"
#include "riembez/methods/paper_composite.hpp"
#include "riembez/metrics/metrics.hpp"
#include "riembez/geometry/geometries.hpp"
#include "riembez/geometry/manifold_model.hpp"

namespace riembez {
namespace {

// ------------------------------------------------- T2: d/du to 2nd order ----

/// Second-order forward-mode differentiation in one variable u over a
/// scalar S (double or ceres::Jet): core/taylor2.hpp's Taylor2T.
template <typename S>
using T2 = Taylor2T<S>;

// ------------------------------------------------------------ geometry ----

/// The geometry class of a problem's points as a type: Geo<S> for any
/// scalar S. Cost functions are templates on it, found once by iterating the
/// type list (geometries.hpp), so every space of the list gets both methods.
template <template <typename> class Geo>
struct GeoTag {
  template <typename S>
  using type = Geo<S>;
  /// M's geometry object. Through Geo itself, not the alias `type`: an
  /// alias template is a template-template argument of its own to clang
  /// (to GCC it is Geo), so M.as<Tag::template type>() was a null pointer
  /// in clang builds (UBSan: member call on null pointer, found by
  /// fuzz_interpolate on msa-ceres).
  static const Geo<double>* of(const Manifold& M) { return M.as<Geo>(); }
};

template <class F, template <typename> class... Geo>
auto visit_geometry(const Manifold& M, F&& f, GeometryList<Geo...>) {
  using R = decltype(f(GeoTag<SpecialOrthogonal>{}));
  R out{};
  const bool found = ((M.is<Geo>() ? (out = f(GeoTag<Geo>{}), true) : false) || ...);
  if (!found) throw MethodError("the Ceres methods: " + M.name() + " is not a geometry of the type list");
  return out;
}
template <class F>
auto visit_geometry(const Manifold& M, F&& f) {
  return visit_geometry(M, std::forward<F>(f), Geometries{});
}

/// SO(n) keeps its left-trivialised forms (the fast path, and the curves of
/// every earlier release bit for bit): first de Casteljau level R exp(u W),
/// acceleration omega' = gamma'^T gamma' + gamma^T gamma'' (with omega =
/// gamma^T gamma' and a bi-invariant metric, D_t gamma' = gamma omega'),
/// residual coordinates vee. Every other space uses its own Exp, Log,
/// covariant acceleration and orthonormal coordinates (on R^m these are the
/// same operations as before, so its results do not move either).
template <class Tag>
constexpr bool kSO = std::is_same_v<typename Tag::template type<double>, SpecialOrthogonal<double>>;

/// Shape of the point blocks of one problem.
struct BlockShape {
  std::vector<int> sizes;  ///< the geometry's size parameters
  int rows = 0, cols = 0;  ///< shape of a point matrix
  int dim = 0;             ///< tangent dimension
  int ambient() const { return rows * cols; }
};

BlockShape block_shape(const Manifold& M) {
  BlockShape g;
  g.sizes = visit_geometry(M, [&](auto tag) {
    using Tag = decltype(tag);
    return Tag::of(M)->sizes();
  });
  g.rows = M.rows();
  g.cols = M.cols();
  g.dim = M.dim();
  return g;
}

/// The C1 tie Z^+ = Exp_R(c Log_R Z^-), the geodesic symmetry for c = -1:
/// the same operations as paper::c1_plus on the runtime manifold.
template <class Geo>
typename Geo::Point c1_plus_t(const Geo& G, const typename Geo::Point& R, const typename Geo::Point& Zminus,
                              double c) {
  using T = typename Geo::Scalar;
  if (c == -1.0) return G.symmetry(R, Zminus);
  return G.exp(R, G.log(R, Zminus) * T(c));
}

/// Geodesic de Casteljau on a scalar-generic geometry: beta(u; b_0..b_k) =
/// geodesic from beta(u; b_0..b_{k-1}) to beta(u; b_1..b_k) at u. The same
/// recursion as riembez::de_casteljau.
template <class Geo>
typename Geo::Point de_casteljau_t(const Geo& G, std::vector<typename Geo::Point> level,
                                   const typename Geo::Scalar& u) {
  for (std::size_t k = level.size() - 1; k >= 1; --k)
    for (std::size_t j = 0; j < k; ++j) level[j] = G.geodesic(level[j], level[j + 1], u);
  return level[0];
}

/// The first-level increment from b_j to b_{j+1} (log(b_j^T b_{j+1}) in the
/// algebra on SO(n), Log_{b_j} b_{j+1} elsewhere) and the point at u times
/// it: it does not depend on u and is computed once.
template <class Tag, class Geo>
MatX<typename Geo::Scalar> first_increment(const Geo& G, const typename Geo::Point& a, const typename Geo::Point& b) {
  if constexpr (kSO<Tag>) {
    return G.log_algebra(a, b);
  } else {
    return G.log(a, b);
  }
}
template <class Tag, class Geo>
typename Geo::Point along_increment(const Geo& G, const typename Geo::Point& a, const MatX<typename Geo::Scalar>& w) {
  if constexpr (kSO<Tag>) {
    return matfun::mul(a, so::exp_skew(w));
  } else {
    return G.exp(a, w);
  }
}

/// The same curve evaluated at many u, with the first level's increments
/// computed once (or given, e.g. computed over a simpler scalar and lifted).
template <class Tag, class Geo>
class BezierSampler {
 public:
  using Point = typename Geo::Point;
  using T = typename Geo::Scalar;
  BezierSampler(const Geo& G, std::vector<Point> control) : G_(G), c_(std::move(control)) {
    for (std::size_t j = 0; j + 1 < c_.size(); ++j) L0_.push_back(first_increment<Tag>(G_, c_[j], c_[j + 1]));
  }
  BezierSampler(const Geo& G, std::vector<Point> control, std::vector<MatX<T>> increments)
      : G_(G), c_(std::move(control)), L0_(std::move(increments)) {}
  Point operator()(const T& u) const {
    std::vector<Point> level(c_.size() - 1);
    for (std::size_t j = 0; j < level.size(); ++j) level[j] = along_increment<Tag>(G_, c_[j], MatX<T>(L0_[j] * u));
    if (level.size() == 1) return level[0];
    return de_casteljau_t(G_, std::move(level), u);
  }

 private:
  const Geo& G_;
  std::vector<Point> c_;
  std::vector<MatX<T>> L0_;
};

/// out[0..dim) = scale x the orthonormal coordinates of the covariant
/// acceleration of a curve with value g and u-derivatives g1, g2 at g.
template <class Tag, class Geo>
void acceleration_residual(const Geo& G, const MatX<typename Geo::Scalar>& g, const MatX<typename Geo::Scalar>& g1,
                           const MatX<typename Geo::Scalar>& g2, double scale, typename Geo::Scalar* out) {
  using T = typename Geo::Scalar;
  VecX<T> c;
  if constexpr (kSO<Tag>) {
    c = Geo::vee(MatX<T>(matfun::mul(g1.transpose(), g1) + matfun::mul(g.transpose(), g2)), scale);
  } else {
    c = G.to_coordinates(g, G.covariant_acceleration(g, g1, g2)) * T(scale);
  }
  for (Eigen::Index k = 0; k < c.size(); ++k) out[k] = c(k);
}

/// out[0..dim) = scale x the coordinates at g_1 of the geodesic second
/// difference Log_{g_1} g_2 + Log_{g_1} g_0 (on SO(n) in the algebra,
/// log(g_1^T g_2) - log(g_0^T g_1), the same by log(X^T) = -log(X)).
template <class Tag, class Geo>
void second_difference_residual(const Geo& G, const typename Geo::Point& g0, const typename Geo::Point& g1,
                                const typename Geo::Point& g2, double scale, typename Geo::Scalar* out) {
  using T = typename Geo::Scalar;
  VecX<T> c;
  if constexpr (kSO<Tag>) {
    c = Geo::vee(MatX<T>(G.log_algebra(g1, g2) - G.log_algebra(g0, g1)), scale);
  } else {
    c = G.to_coordinates(g1, MatX<T>(G.log(g1, g2) + G.log(g1, g0))) * T(scale);
  }
  for (Eigen::Index k = 0; k < c.size(); ++k) out[k] = c(k);
}

/// The same on a non-uniform grid (steps h_a before g1, h_b after): the
/// edge from g0 weighted by scale_a, the edge to g2 by scale_b. Equal scales
/// take the form above (bit for bit).
template <class Tag, class Geo>
void second_difference_residual(const Geo& G, const typename Geo::Point& g0, const typename Geo::Point& g1,
                                const typename Geo::Point& g2, double scale_a, double scale_b,
                                typename Geo::Scalar* out) {
  if (scale_a == scale_b) return second_difference_residual<Tag>(G, g0, g1, g2, scale_a, out);
  using T = typename Geo::Scalar;
  VecX<T> c;
  if constexpr (kSO<Tag>) {
    c = Geo::vee(MatX<T>(G.log_algebra(g1, g2) * T(scale_b) - G.log_algebra(g0, g1) * T(scale_a)), 1.0);
  } else {
    c = G.to_coordinates(g1, MatX<T>(G.log(g1, g2) * T(scale_b) + G.log(g1, g0) * T(scale_a)));
  }
  for (Eigen::Index k = 0; k < c.size(); ++k) out[k] = c(k);
}

// ---------------------------------------------------------- residuals -----

/// One segment of the composite (ceres_methods.hpp, make_segment_cost).
struct SegmentSpec {
  enum Kind { kFirst, kCubic, kLast } kind = kCubic;
  ceres_detail::MsaDiscretisation mode = ceres_detail::MsaDiscretisation::Gauss;
  Mat Ra, Rb;          ///< R_s, R_{s+1}
  double tie = -1.0;   ///< tie coefficient of the Z^+ at knot s (kCubic, kLast)
  int K = 8;           ///< Gauss nodes, or finite-difference intervals, per segment
  double dt = 1.0;     ///< the segment's duration
  std::vector<double> nodes, weights;  ///< Gauss-Legendre on [0, 1] (mode Gauss)
  int samples() const { return mode == ceres_detail::MsaDiscretisation::Gauss ? K : K - 1; }
  int num_residuals(const BlockShape& g) const { return samples() * g.dim; }
};

/// Weight of interior sample l (1..K-1) of a segment in mode "fd": the
/// trapezoid rule with the knot values replaced by their neighbours.
double segment_weight(int l, int K) { return 1.0 + (l == 1 ? 0.5 : 0.0) + (l == K - 1 ? 0.5 : 0.0); }

/// Gauss-Legendre nodes and weights on [0, 1] (Newton on the Legendre
/// recurrence; nodes and weights to rounding).
void gauss_legendre(int Q, std::vector<double>& x, std::vector<double>& w) {
  x.assign(Q, 0.0);
  w.assign(Q, 0.0);
  for (int i = 0; i < Q; ++i) {
    double z = std::cos(so::kPi * (i + 0.75) / (Q + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;  // P_0, P_1
      for (int k = 2; k <= Q; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = Q * (z * p1 - p0) / (z * z - 1.0);  // P_Q'(z) from P_Q = p1, P_{Q-1} = p0
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[Q - 1 - i] = 0.5 * (1.0 + z);
    w[Q - 1 - i] = 1.0 / ((1.0 - z * z) * dp * dp);  // 2 / ((1 - z^2) P'^2) on [-1,1], halved
  }
}

template <typename T>
MatX<T2<T>> lift(const MatX<T>& m) {
  MatX<T2<T>> out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.size(); ++i) out(i) = T2<T>::lift(m(i));
  return out;
}
/// Part k (0: value, 1: first, 2: second derivative) of a T2 matrix.
template <typename T>
MatX<T> t2_part(const MatX<T2<T>>& m, int k) {
  MatX<T> out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.size(); ++i) out(i) = k == 0 ? m(i).v : k == 1 ? m(i).d : m(i).dd;
  return out;
}

template <class Tag>
struct SegmentFunctor {
  BlockShape shape;
  SegmentSpec spec;

  template <typename T>
  bool operator()(const std::vector<MatX<T>>& Z, T* r) const {
    using Geo = typename Tag::template type<T>;
    const Geo G(shape.sizes);
    const MatX<T> Ra = spec.Ra.cast<T>(), Rb = spec.Rb.cast<T>();
    std::vector<MatX<T>> ctrl;
    switch (spec.kind) {
      case SegmentSpec::kFirst: ctrl = {Ra, Z[0], Rb}; break;
      case SegmentSpec::kCubic: ctrl = {Ra, c1_plus_t(G, Ra, Z[0], spec.tie), Z[1], Rb}; break;
      case SegmentSpec::kLast: ctrl = {Ra, c1_plus_t(G, Ra, Z[0], spec.tie), Rb}; break;
    }
    const int K = spec.K;
    const double dt = spec.dt;
    if (spec.mode == ceres_detail::MsaDiscretisation::Gauss) {
      // Exact acceleration at the Gauss nodes: de Casteljau on T2<T>.
      using G2 = typename Tag::template type<T2<T>>;
      const G2 geo2(shape.sizes);
      std::vector<MatX<T2<T>>> c2, L0;  // the first increments on T (they do not depend on u), lifted
      for (std::size_t j = 0; j < ctrl.size(); ++j) c2.push_back(lift(ctrl[j]));
      for (std::size_t j = 0; j + 1 < ctrl.size(); ++j)
        L0.push_back(lift(MatX<T>(first_increment<Tag>(G, ctrl[j], ctrl[j + 1]))));
      const BezierSampler<Tag, G2> curve(geo2, std::move(c2), std::move(L0));
      for (int q = 0; q < K; ++q) {
        const MatX<T2<T>> g = curve(T2<T>(T(spec.nodes[q]), T(1.0), T(0.0)));
        // Per unit u; d/dt = (1/dt) d/du.
        const double scale = std::sqrt(spec.weights[q] * dt) / (dt * dt);
        acceleration_residual<Tag>(G, t2_part(g, 0), t2_part(g, 1), t2_part(g, 2), scale, r + q * shape.dim);
      }
      return true;
    }
    // Geodesic finite differences on K + 1 equally spaced samples.
    const BezierSampler<Tag, Geo> curve(G, std::move(ctrl));
    std::vector<MatX<T>> g(K + 1);
    g[0] = Ra;
    g[K] = Rb;
    for (int l = 1; l < K; ++l) g[l] = curve(T(static_cast<double>(l) / K));
    const double h = dt / K;
    for (int l = 1; l < K; ++l) {
      const double scale = std::sqrt(segment_weight(l, K) * h) / (h * h);
      second_difference_residual<Tag>(G, g[l - 1], g[l], g[l + 1], scale, r + (l - 1) * shape.dim);
    }
    return true;
  }
};

/// riemannian-cubic's residual at g_1 from g_0, g_1, g_2: the scaled
/// coordinates of the geodesic second difference.
template <class Tag>
struct StencilFunctor {
  BlockShape shape;
  double scale_a = 1.0, scale_b = 1.0;  ///< the edges from g_{j-1} and to g_{j+1}
  template <typename T>
  bool operator()(const std::vector<MatX<T>>& X, T* r) const {
    using Geo = typename Tag::template type<T>;
    const Geo G(shape.sizes);
    second_difference_residual<Tag>(G, X[0], X[1], X[2], scale_a, scale_b, r);
    return true;
  }
};

// ------------------------------------------- local-coordinate autodiff -----

constexpr int kLanes = 6;
using JetL = ceres::Jet<double, kLanes>;

/// Residuals of f at the points X and, for every block b with want[b], the
/// Jacobian in the local coordinates of that block (num_residuals x dim):
/// the Jet lanes are seeded along the frame's tangent directions B e_k.
template <class F>
bool evaluate_local(const F& f, const BlockShape& g, const std::vector<Mat>& X,
                    const std::vector<TangentFrame>& frames, const std::vector<bool>& want, int num_residuals,
                    double* residuals, std::vector<Mat>* jac_local) {
  std::vector<std::pair<int, int>> dirs;  // (block, k)
  for (std::size_t b = 0; b < X.size(); ++b)
    if (want[b])
      for (int k = 0; k < g.dim; ++k) dirs.emplace_back(static_cast<int>(b), k);
  if (dirs.empty()) {
    if (!f(X, residuals)) return false;
    for (int i = 0; i < num_residuals; ++i)
      if (!std::isfinite(residuals[i])) return false;
    return true;
  }
  jac_local->assign(X.size(), Mat());
  for (std::size_t b = 0; b < X.size(); ++b)
    if (want[b]) (*jac_local)[b] = Mat::Zero(num_residuals, g.dim);
  std::vector<JetL> r(num_residuals);
  for (std::size_t start = 0; start < dirs.size(); start += kLanes) {
    std::vector<MatX<JetL>> XJ(X.size());
    for (std::size_t b = 0; b < X.size(); ++b) XJ[b] = X[b].cast<JetL>();
    const std::size_t lanes = std::min<std::size_t>(kLanes, dirs.size() - start);
    for (std::size_t lane = 0; lane < lanes; ++lane) {
      const auto [b, k] = dirs[start + lane];
      const Mat& B = frames[b].B;
      for (Eigen::Index i = 0; i < B.rows(); ++i) XJ[b](i).v[lane] = B(i, k);
    }
    if (!f(XJ, r.data())) return false;
    for (int i = 0; i < num_residuals; ++i) {
      if (!ceres::isfinite(r[i])) return false;
      if (start == 0) residuals[i] = r[i].a;
      for (std::size_t lane = 0; lane < lanes; ++lane) {
        const auto [b, k] = dirs[start + lane];
        (*jac_local)[b](i, k) = r[i].v[lane];
      }
    }
  }
  return true;
}

/// Writes the ambient Jacobian J_local C(X) (row-major) that Ceres expects:
/// Ceres multiplies it by the PlusJacobian B(X), and C B = I gives J_local
/// back exactly.
void write_ambient_jacobian(const TangentFrame& frame, const Mat& J_local, double* out) {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMajor>(out, J_local.rows(), frame.C.cols()) = J_local * frame.C;
}

std::vector<Mat> map_blocks(const BlockShape& g, double const* const* parameters, int count) {
  std::vector<Mat> X;
  X.reserve(count);
  for (int b = 0; b < count; ++b) X.emplace_back(Eigen::Map<const Mat>(parameters[b], g.rows, g.cols));
  return X;
}

// ------------------------------------------------ failures inside Ceres ---

/// What went wrong in one cost function's evaluations. Ceres hears only
/// "false" (the point is outside the domain: at a trial step it rejects the
/// step and shrinks the trust region). No exception may cross Ceres (in a
/// worker thread it would terminate the process), so the cost function keeps
/// it, and the code that ran the solve reads it afterwards (check_evaluations):
/// a CutLocusError is the expected failure of a trial step across the cut
/// locus, anything else is a bug and is rethrown as it was thrown.
class EvaluationLog {
 public:
  template <class F>
  bool run(F&& f) const noexcept {
    try {
      return f();
    } catch (const CutLocusError&) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (cut_locus_count_++ == 0) first_cut_locus_ = std::current_exception();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!internal_) internal_ = std::current_exception();
    }
    return false;
  }
  std::exception_ptr internal() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return internal_;
  }
  std::exception_ptr first_cut_locus() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return first_cut_locus_;
  }

 private:
  mutable std::mutex mutex_;
  mutable int cut_locus_count_ = 0;
  mutable std::exception_ptr first_cut_locus_, internal_;
};

/// A cost function that runs its evaluations through an EvaluationLog.
class LoggedCost : public ceres::CostFunction {
 public:
  const EvaluationLog& evaluation_log() const { return log_; }

 protected:
  EvaluationLog log_;
};

/// After a Ceres solve or evaluation: rethrows the first bug a cost function
/// kept; returns the first CutLocusError one kept (null if none).
std::exception_ptr check_evaluations(const ceres::Problem& problem) {
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  std::exception_ptr cut_locus;
  for (const ceres::ResidualBlockId id : ids) {
    const auto* cost = dynamic_cast<const LoggedCost*>(problem.GetCostFunctionForResidualBlock(id));
    if (!cost) continue;
    if (const std::exception_ptr bug = cost->evaluation_log().internal()) std::rethrow_exception(bug);
    if (!cut_locus) cut_locus = cost->evaluation_log().first_cut_locus();
  }
  return cut_locus;
}

/// Rethrows a kept CutLocusError with `context` in front of its message.
[[noreturn]] void rethrow_cut_locus(const std::exception_ptr& e, const std::string& context) {
  try {
    std::rethrow_exception(e);
  } catch (const CutLocusError& c) {
    throw CutLocusError(context + c.what(), c.a(), c.b());
  }
}

/// A cost function whose residuals are f of its point blocks, with exact
/// Jacobians by evaluate_local. Holds a reference to the Manifold (for the
/// tangent frames): it must outlive the cost function.
template <class F>
class LocalJetCost final : public LoggedCost {
 public:
  LocalJetCost(F f, const Manifold& M, const BlockShape& g, int num_blocks, int num_residuals)
      : f_(std::move(f)), M_(M), g_(g) {
    for (int b = 0; b < num_blocks; ++b) mutable_parameter_block_sizes()->push_back(g.ambient());
    set_num_residuals(num_residuals);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    return log_.run([&] {
      const int nb = static_cast<int>(parameter_block_sizes().size());
      const std::vector<Mat> X = map_blocks(g_, parameters, nb);
      std::vector<bool> want(nb, false);
      std::vector<TangentFrame> frames(nb);
      for (int b = 0; b < nb; ++b) {
        want[b] = jacobians != nullptr && jacobians[b] != nullptr;
        if (want[b]) frames[b] = ceres_tangent_frame(M_, X[b]);
      }
      std::vector<Mat> J;
      if (!evaluate_local(f_, g_, X, frames, want, num_residuals(), residuals, &J)) return false;
      for (int b = 0; b < nb; ++b)
        if (want[b]) write_ambient_jacobian(frames[b], J[b], jacobians[b]);
      return true;
    });
  }

 private:
  F f_;
  const Manifold& M_;
  BlockShape g_;
};

/// The edge increment vee(log(A^T B)) of an SO(n) grid, dim residuals.
struct EdgeFunctor {
  BlockShape shape;
  template <typename T>
  bool operator()(const std::vector<MatX<T>>& X, T* r) const {
    const SpecialOrthogonal<T> G(shape.sizes);
    const VecX<T> c = SpecialOrthogonal<T>::vee(G.log_algebra(X[0], X[1]));
    for (Eigen::Index k = 0; k < c.size(); ++k) r[k] = c(k);
    return true;
  }
};

/// The edge increment e = vee(log(A^T B)) of an SO(n) grid and, for each
/// block b with want[b], its Jacobian in the local coordinates of that block
/// (dim x dim): analytic (so::log_increment_jacobians) for n >= 4, where
/// the Jets through the matrix log cost ~ten times more; on Jets otherwise
/// (and if the Schur form fails), the reference the analytic form is tested
/// against.
bool edge_increment(const BlockShape& g, const Mat& A, const Mat& B, const TangentFrame& FA,
                    const TangentFrame& FB, bool want_a, bool want_b, double* e, std::vector<Mat>* J,
                    bool analytic) {
  if (analytic && g.rows >= 4) {
    const SpecialOrthogonal<double> G(g.sizes);
    const Mat L = G.log_algebra(A, B);
    const Eigen::VectorXd c = SpecialOrthogonal<double>::vee(L);
    for (int i = 0; i < g.dim; ++i) e[i] = c(i);
    if (!c.allFinite()) return false;
    if (!want_a && !want_b) return true;
    J->assign(2, Mat());
    Mat DA, DB;
    if (so::log_increment_jacobians(L, &DA, &DB)) {
      if (want_a) (*J)[0] = std::move(DA);
      if (want_b) (*J)[1] = std::move(DB);
      return (!want_a || (*J)[0].allFinite()) && (!want_b || (*J)[1].allFinite());
    }
  }
  const EdgeFunctor f{g};
  return evaluate_local(f, g, {A, B}, {FA, FB}, {want_a, want_b}, g.dim, e, J);
}

/// riemannian-cubic's residual on SO(n) at g_j from g_{j-1}, g_j, g_{j+1}:
/// sqrt(w h) vee(e_j - e_{j-1}) / h^2 with the two edge increments each
/// differentiated once (2 blocks each) instead of the whole stencil (3).
class GridAccelerationCost final : public LoggedCost {
 public:
  GridAccelerationCost(const Manifold& M, const BlockShape& g, double scale_a, double scale_b, bool analytic)
      : M_(M), g_(g), scale_a_(scale_a), scale_b_(scale_b), analytic_(analytic) {
    for (int b = 0; b < 3; ++b) mutable_parameter_block_sizes()->push_back(g.ambient());
    set_num_residuals(g.dim);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    return log_.run([&] {
      const std::vector<Mat> X = map_blocks(g_, parameters, 3);
      auto want = [&](int b) { return jacobians != nullptr && jacobians[b] != nullptr; };
      std::vector<TangentFrame> F(3);
      for (int b = 0; b < 3; ++b)
        if (want(b)) F[b] = ceres_tangent_frame(M_, X[b]);
      std::vector<double> ea(g_.dim), eb(g_.dim);
      std::vector<Mat> Ja, Jb;
      if (!edge_increment(g_, X[0], X[1], F[0], F[1], want(0), want(1), ea.data(), &Ja, analytic_)) return false;
      if (!edge_increment(g_, X[1], X[2], F[1], F[2], want(1), want(2), eb.data(), &Jb, analytic_)) return false;
      const double sa = scale_a_, sb = scale_b_;
      if (sa == sb)
        for (int i = 0; i < g_.dim; ++i) residuals[i] = sa * (eb[i] - ea[i]);
      else
        for (int i = 0; i < g_.dim; ++i) residuals[i] = sb * eb[i] - sa * ea[i];
      if (want(0)) write_ambient_jacobian(F[0], Mat(-sa * Ja[0]), jacobians[0]);
      if (want(1)) write_ambient_jacobian(F[1], Mat(sa == sb ? Mat(sa * (Jb[0] - Ja[1])) : Mat(sb * Jb[0] - sa * Ja[1])), jacobians[1]);
      if (want(2)) write_ambient_jacobian(F[2], Mat(sb * Jb[1]), jacobians[2]);
      return true;
    });
  }

 private:
  const Manifold& M_;
  BlockShape g_;
  double scale_a_, scale_b_;
  bool analytic_;
};

SegmentSpec segment_spec(const std::vector<Mat>& R, int s, int K, const ceres_detail::SegmentSteps& steps,
                         ceres_detail::MsaDiscretisation mode) {
  const int N = static_cast<int>(R.size()) - 1;
  if (N < 3) throw MethodError("msa-ceres: the composite needs N >= 3");
  if (s < 0 || s > N - 1) throw MethodError("msa-ceres: segment index out of range");
  if (K < 2) throw MethodError("msa-ceres: need at least 2 samples per segment");
  SegmentSpec spec;
  spec.kind = s == 0 ? SegmentSpec::kFirst : s == N - 1 ? SegmentSpec::kLast : SegmentSpec::kCubic;
  spec.mode = mode;
  spec.Ra = R[s];
  spec.Rb = R[s + 1];
  if (!steps.h.empty() && static_cast<int>(steps.h.size()) != N)
    throw MethodError("msa-ceres: " + std::to_string(steps.h.size()) + " steps for N = " + std::to_string(N));
  spec.tie = s == 0 ? 0.0 : paper::c1_tie_coefficient(s, N, steps.h);
  spec.K = K;
  spec.dt = steps.of(s);
  if (mode == ceres_detail::MsaDiscretisation::Gauss) gauss_legendre(K, spec.nodes, spec.weights);
  return spec;
}

}  // namespace

// ------------------------------------------------------ ceres_detail -----

namespace ceres_detail {

namespace {
/// Ceres CHECK-fails (aborts the process) on a parameter block whose Plus
/// Jacobian is not finite, so non-finite points never reach a Problem: they
/// appear where a geometry's numerics give out on the data (H^2 walks far
/// from the origin).
void require_finite(const std::vector<Mat>& X, const std::string& what) {
  for (std::size_t j = 0; j < X.size(); ++j)
    if (!X[j].allFinite())
      throw MethodError(what + " " + std::to_string(j + 1) + " of " + std::to_string(X.size()) +
                        " is not finite (the geometry's numerics failed on these data)");
}
}  // namespace

void check_solve(const ceres::Problem& problem, const SolveReport& rep, const std::string& method) {
  const std::exception_ptr cut_locus = check_evaluations(problem);
  if (!rep.usable && cut_locus)
    rethrow_cut_locus(cut_locus, method + ": Ceres failed (" + rep.message + ") on the cut locus: ");
}

std::vector<int> segment_blocks(int s, int N) {
  if (s == 0) return {0};
  if (s == N - 1) return {N - 2};
  return {s - 1, s};
}

ceres::CostFunction* make_segment_cost(const Manifold& M, const std::vector<Mat>& R, int s, int K,
                                       const SegmentSteps& dt,
                                       MsaDiscretisation mode) {
  const BlockShape g = block_shape(M);
  const SegmentSpec spec = segment_spec(R, s, K, dt, mode);
  const int N = static_cast<int>(R.size()) - 1;
  const int blocks = static_cast<int>(segment_blocks(s, N).size());
  return visit_geometry(M, [&](auto tag) -> ceres::CostFunction* {
    using F = SegmentFunctor<decltype(tag)>;
    return new LocalJetCost<F>(F{g, spec}, M, g, blocks, spec.num_residuals(g));
  });
}

ceres::CostFunction* make_grid_acceleration_cost(const Manifold& M, double h_a, double h_b, double weight,
                                                 bool analytic) {
  const BlockShape g = block_shape(M);
  // a_j = 2/(h_a + h_b) (Log g_{j+1} / h_b + Log g_{j-1} / h_a), weighted by
  // the dual cell (h_a + h_b)/2: uniform, sqrt(w h)/h^2 on both edges.
  double sa, sb;
  if (h_a == h_b) {
    sa = sb = std::sqrt(weight * h_a) / (h_a * h_a);
  } else {
    const double c = std::sqrt(weight * 0.5 * (h_a + h_b)) * 2.0 / (h_a + h_b);
    sa = c / h_a;
    sb = c / h_b;
  }
  if (M.is<SpecialOrthogonal>()) return new GridAccelerationCost(M, g, sa, sb, analytic);
  return visit_geometry(M, [&](auto tag) -> ceres::CostFunction* {
    using F = StencilFunctor<decltype(tag)>;
    return new LocalJetCost<F>(F{g, sa, sb}, M, g, 3, g.dim);
  });
}

double composite_discrete_energy(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zminus,
                                 int K, const SegmentSteps& dt, MsaDiscretisation mode) {
  const BlockShape g = block_shape(M);
  const int N = static_cast<int>(R.size()) - 1;
  if (static_cast<int>(Zminus.size()) != N - 1) throw MethodError("composite_discrete_energy: need N-1 controls");
  return visit_geometry(M, [&](auto tag) {
    double E = 0.0;
    for (int s = 0; s < N; ++s) {
      const SegmentFunctor<decltype(tag)> f{g, segment_spec(R, s, K, dt, mode)};
      std::vector<Mat> Z;
      for (int b : segment_blocks(s, N)) Z.push_back(Zminus[b]);
      std::vector<double> r(f.spec.num_residuals(g));
      f(Z, r.data());
      for (double x : r) E += x * x;
    }
    return E;
  });
}

double composite_discrete_energy_gradient(const Manifold& M, const std::vector<Mat>& R,
                                          const std::vector<Mat>& Zminus, int K, const SegmentSteps& dt,
                                          MsaDiscretisation mode,
                                          Eigen::VectorXd* gradient) {
  const int N = static_cast<int>(R.size()) - 1;
  require_finite(Zminus, "composite_discrete_energy_gradient: control point");
  std::vector<Mat> Z = Zminus;
  auto manifold = make_ceres_manifold(M);
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (Mat& z : Z) problem.AddParameterBlock(z.data(), static_cast<int>(z.size()), manifold.get());
  for (int s = 0; s < N; ++s) {
    std::vector<double*> blocks;
    for (int b : segment_blocks(s, N)) blocks.push_back(Z[b].data());
    problem.AddResidualBlock(make_segment_cost(M, R, s, K, dt, mode), nullptr, blocks);
  }
  ceres::Problem::EvaluateOptions eo;
  for (Mat& z : Z) eo.parameter_blocks.push_back(z.data());
  double cost = 0.0;
  std::vector<double> grad;
  const bool evaluated = problem.Evaluate(eo, &cost, nullptr, gradient ? &grad : nullptr, nullptr);
  const std::exception_ptr cut_locus = check_evaluations(problem);
  if (!evaluated) {
    if (cut_locus) rethrow_cut_locus(cut_locus, "composite_discrete_energy_gradient: ");
    throw MethodError("composite_discrete_energy_gradient: evaluation failed");
  }
  if (gradient)
    *gradient = 2.0 * Eigen::Map<const Eigen::VectorXd>(grad.data(), static_cast<Eigen::Index>(grad.size()));
  return 2.0 * cost;
}

std::vector<Mat> optimise_composite(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zstart,
                                    int K, const SegmentSteps& dt, MsaDiscretisation mode,
                                    const SolverSettings& settings,
                                    std::vector<IterationRecord>* trace, SolveReport* report) {
  const int N = static_cast<int>(R.size()) - 1;
  if (static_cast<int>(Zstart.size()) != N - 1) throw MethodError("optimise_composite: need N-1 controls");
  // One SO(n) (or R^m) block per Z_i^-, one residual block per segment.
  require_finite(Zstart, "msa-ceres: the start control point");
  std::vector<Mat> Z = Zstart;
  auto manifold = make_ceres_manifold(M);
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (Mat& z : Z) problem.AddParameterBlock(z.data(), static_cast<int>(z.size()), manifold.get());
  for (int s = 0; s < N; ++s) {
    std::vector<double*> blocks;
    for (int b : segment_blocks(s, N)) blocks.push_back(Z[b].data());
    problem.AddResidualBlock(make_segment_cost(M, R, s, K, dt, mode), nullptr, blocks);
  }
  const SolveReport rep = solve_least_squares(problem, settings, trace);
  // A bug inside a cost function is rethrown here. A cut locus at a trial
  // step is routine (the step is rejected); one that made Ceres fail (at the
  // start, or with no step left) is the failure of the solve.
  check_solve(problem, rep, "msa-ceres");
  if (report) *report = rep;
  for (Mat& z : Z) z = M.project_point(z);  // remove the rounding drift of the many Plus steps
  return Z;
}

double grid_discrete_energy(const Manifold& M, const std::vector<Mat>& grid, double h, Eigen::VectorXd* gradient) {
  return grid_discrete_energy(M, grid, std::vector<double>(grid.size() > 1 ? grid.size() - 1 : 0, h), gradient);
}

double grid_discrete_energy(const Manifold& M, const std::vector<Mat>& grid, const std::vector<double>& steps,
                            Eigen::VectorXd* gradient) {
  const int Mg = static_cast<int>(grid.size()) - 1;
  if (Mg < 2) return 0.0;
  if (static_cast<int>(steps.size()) != Mg) throw MethodError("grid_discrete_energy: need one step per interval");
  require_finite(grid, "grid_discrete_energy: grid point");
  std::vector<Mat> G = grid;
  auto manifold = make_ceres_manifold(M);
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (Mat& x : G) problem.AddParameterBlock(x.data(), static_cast<int>(x.size()), manifold.get());
  for (int j = 1; j < Mg; ++j)
    problem.AddResidualBlock(make_grid_acceleration_cost(M, steps[j - 1], steps[j], 1.0), nullptr, G[j - 1].data(),
                             G[j].data(), G[j + 1].data());
  ceres::Problem::EvaluateOptions eo;
  for (Mat& x : G) eo.parameter_blocks.push_back(x.data());
  double cost = 0.0;
  std::vector<double> grad;
  const bool evaluated = problem.Evaluate(eo, &cost, nullptr, gradient ? &grad : nullptr, nullptr);
  const std::exception_ptr cut_locus = check_evaluations(problem);
  if (!evaluated) {
    if (cut_locus) rethrow_cut_locus(cut_locus, "grid_discrete_energy: ");
    throw MethodError("grid_discrete_energy: evaluation failed");
  }
  if (gradient)
    *gradient = 2.0 * Eigen::Map<const Eigen::VectorXd>(grad.data(), static_cast<Eigen::Index>(grad.size()));
  return 2.0 * cost;
}

}  // namespace ceres_detail

// ------------------------------------------------------------ method -----

namespace {

/// Local C1 start (used only when sa-c1 fails on the cut locus): the
/// Catmull-Rom velocity v_i = (Log_{R_i} R_{i+1} - Log_{R_i} R_{i-1}) / 2 per
/// knot spacing (for steps h: the three-point derivative
/// (h_{i-1}/h_i Log R_{i+1} - h_i/h_{i-1} Log R_{i-1}) / (h_{i-1} + h_i)), and
/// Z_i^- on the segment ending at R_i (quadratic for i = 1, cubic otherwise)
/// with that end velocity.
std::vector<Mat> local_start(const Manifold& M, const std::vector<Mat>& R, const std::vector<double>& steps) {
  const int N = static_cast<int>(R.size()) - 1;
  std::vector<Mat> Z;
  for (int i = 1; i <= N - 1; ++i) {
    const Mat next = paper::data_log(M, R, i, i + 1, "msa-ceres local start");
    const Mat prev = paper::data_log(M, R, i, i - 1, "msa-ceres local start");
    const double hl = steps.empty() ? 1.0 : steps[i - 1], hr = steps.empty() ? 1.0 : steps[i];
    const Mat v = steps.empty() ? Mat((next - prev) * 0.5) : flat::three_point_velocity<Mat>(next, prev, hl, hr);
    const double degree = i == 1 ? 2.0 : 3.0;
    Z.push_back(M.exp(R[i], paper::from_frame(M, R[i], Mat(-v * hl / degree))));
  }
  return Z;
}

class MsaCeres : public Method {
 public:
  std::string name() const override { return "msa-ceres"; }
  std::string description() const override {
    return "full Riemannian MSA: the free control points Z_i^- of the C1 composite Bezier optimised with Ceres "
           "(Levenberg-Marquardt, sparse Cholesky) on M^(N-1), discretised covariant acceleration, started from "
           "sa-c1 (its windowed form, sa-c1-local, equal to 1e-12)";
  }
  int min_N() const override { return 3; }
  std::vector<std::string> option_keys() const override {
    return {"discretisation", "samples_per_segment", "start", "max_iterations", "function_tolerance",
            "gradient_tolerance", "parameter_tolerance", "num_threads"};
  }
  void check_manifold(const Manifold& M) const override { (void)block_shape(M); }
  bool nonuniform_times() const override { return true; }

 protected:
  Solution build(const InterpolationProblem& p) const override {
    const Manifold& M = *p.manifold;
    const int N = p.N();
    // Each segment's energy and tie in physical time.
    const std::vector<double> h = p.nonuniform_steps();
    const ceres_detail::SegmentSteps steps = h.empty() ? ceres_detail::SegmentSteps(p.dt) : ceres_detail::SegmentSteps(h);
    const std::string disc = p.options.get_string("discretisation", "gauss");
    if (disc != "gauss" && disc != "fd")
      throw InputError("option 'discretisation'", "expected 'gauss' or 'fd', got '" + disc + "'");
    const ceres_detail::MsaDiscretisation mode =
        disc == "gauss" ? ceres_detail::MsaDiscretisation::Gauss : ceres_detail::MsaDiscretisation::FiniteDifference;
    const int K = p.options.get_int("samples_per_segment", disc == "gauss" ? 8 : 16);
    if (K < 2) throw InputError("option 'samples_per_segment'", "must be >= 2, got " + std::to_string(K));
    ceres_detail::SolverSettings defaults;  // 200 iterations, 1e-12, 1e-12, 1e-10, 1 thread
    const ceres_detail::SolverSettings settings = ceres_detail::read_solver_settings(p.options, defaults);
    const std::string start_kind = p.options.get_string("start", "sa-c1");
    if (start_kind != "sa-c1" && start_kind != "local")
      throw InputError("option 'start'", "expected 'sa-c1' or 'local', got '" + start_kind + "'");

    Solution sol;
    // The start: paper Algorithm 1 (sa-c1); the local start if it fails.
    std::vector<Mat> Z0;
    bool from_sa_c1 = start_kind == "sa-c1";
    if (from_sa_c1) {
      try {
        // sa-c1-local's windowed Algorithm 1: sa-c1 to 1e-12, O(N) (issue 6).
        for (int i = 1; i <= N - 1; ++i)
          Z0.push_back(paper::algorithm1_control_local(M, p.points, i, flat::kMsaWindowHalfWidth, nullptr, h));
      } catch (const CutLocusError& e) {
        from_sa_c1 = false;
        Z0.clear();
        sol.notes.push_back(std::string("sa-c1 failed (") + e.what() +
                            "); started from the local Catmull-Rom controls");
      }
    }
    if (!from_sa_c1) Z0 = local_start(M, p.points, h);
    Solution start;
    paper::fill_solution(start, p, p.points, Z0, paper::c1_plus_from_minus(M, p.points, Z0, h));

    ceres_detail::SolveReport rep;
    std::vector<Mat> Z = ceres_detail::optimise_composite(M, p.points, Z0, K, steps, mode, settings, &sol.trace, &rep);

    // Statuses: "ok" when Ceres converged and the method returns the better
    // of its optimum and its start (the start only when the optimum's true
    // msa is higher: returned_start = 1, with a note); "not_converged" when
    // Ceres failed, hit its iteration cap, or gave controls whose curve
    // cannot be measured. A failure is never reported as "ok".
    constexpr double kMsaOrderTol = 1e-9;
    const double msa_start = mean_square_acceleration(*start.curve, kMsaOrderTol).value;
    double msa_final = msa_start;
    bool use_result = rep.usable;
    if (use_result) {
      try {
        paper::fill_solution(sol, p, p.points, Z, paper::c1_plus_from_minus(M, p.points, Z, h));
        msa_final = mean_square_acceleration(*sol.curve, kMsaOrderTol).value;
        sol.extra["msa_optimised"] = msa_final;
      } catch (const CutLocusError& e) {
        use_result = false;
        sol.status = "not_converged";
        sol.notes.push_back(std::string("the optimised curve could not be measured: ") + e.what() +
                            "; returned the start");
      } catch (const MethodError& e) {
        use_result = false;
        sol.status = "not_converged";
        sol.notes.push_back(std::string("the optimised curve could not be measured: ") + e.what() +
                            "; returned the start");
      }
    } else {
      sol.status = "not_converged";
      sol.notes.push_back("Ceres failed: " + rep.message + "; returned the start");
    }
    if (use_result) {
      if (const int j = paper::wrapped_tie(M, p.points, Z, h); j >= 0) {
        use_result = false;
        sol.status = "not_converged";
        sol.notes.push_back("the optimised controls put Z_" + std::to_string(j) +
                            "^+ past the cut locus of R_" + std::to_string(j) +
                            " (the C1 tie wraps: the curve would not be C1): returned the start");
      }
    }
    // The start is returned only when the optimum's msa is higher by more
    // than the msa quadrature's own accuracy (its rel_tol, 1e-9): two values
    // that agree within it cannot be ordered, and deciding on their rounding
    // made the choice differ between builds of the same code.
    if (use_result && !(msa_final <= msa_start * (1.0 + kMsaOrderTol))) {
      use_result = false;
      std::ostringstream os;
      os.precision(17);
      os << "the optimised curve has a higher msa (" << msa_final << ") than its start (" << msa_start
         << "; the discrete energy fell from " << rep.initial_energy << " to " << rep.final_energy
         << "): returned the start (the discretisation error exceeds the gain; raise samples_per_segment)";
      sol.notes.push_back(os.str());
    }
    if (!use_result) {
      Z = Z0;
      sol.curve = start.curve;
      sol.control_points = start.control_points;
      msa_final = msa_start;
      if (const int j = paper::wrapped_tie(M, p.points, Z, h); j >= 0) {
        sol.status = "not_converged";
        sol.notes.push_back("the start's Z_" + std::to_string(j) + "^+ is past the cut locus of R_" +
                            std::to_string(j) + " too: the returned curve is not C1 there");
      }
    }
    if (!rep.converged && rep.usable) {
      sol.status = "not_converged";
      sol.notes.push_back("Ceres did not converge: " + rep.message);
    }
    sol.notes.push_back("linear solver: " + rep.linear_solver);

    const double E = ceres_detail::composite_discrete_energy(M, p.points, Z, K, steps, mode);
    if (!std::isfinite(E)) throw MethodError(name() + ": the discrete energy of the returned controls is not finite");
    sol.extra["msa_discrete"] = E;
    ceres_detail::record_start_energy(rep, sol);
    sol.extra["msa_start"] = msa_start;
    sol.extra["msa_final"] = msa_final;
    sol.extra["msa_ratio_to_start"] = msa_start > 0.0 ? msa_final / msa_start : 1.0;
    sol.extra["iterations"] = rep.iterations;
    sol.extra["converged"] = rep.converged ? 1.0 : 0.0;
    sol.extra["returned_start"] = use_result ? 0.0 : 1.0;
    sol.extra["start_is_sa_c1"] = from_sa_c1 ? 1.0 : 0.0;
    sol.extra["samples_per_segment"] = K;
    return sol;
  }
};

}  // namespace

std::unique_ptr<Method> make_msa_ceres() { return std::make_unique<MsaCeres>(); }

}  // namespace riembez
