// The C2 system of sa-c2-exact on any geometry of the type list (the Lie
// groups SO(n) and R^m keep their closed-form system in sa_c2_exact.cpp).
//
// Unknowns x_j in R^dim, orthonormal coordinates of T_{R_j}:
//   Z_j^- = Exp_{R_j}(B_j x_j),  Z_j^+ = Exp_{R_j}(c_j B_j x_j)
// (B_j the coordinate basis at R_j, c_j the C1 tie coefficients; for c = -1
// that is the geodesic symmetry of Z_j^-). The residual at knot i is the jump
// of the covariant acceleration there, in coordinates of T_{R_i}:
//   r_i = C_i (acc_R - acc_L),  acc = xi''(u) of xi = Log_{R_i}(beta(u)),
// each side's segment beta evaluated by geodesic de Casteljau at its end
// (u = 0 on the right, u = 1 on the left), per unit of the local parameter
// u: the same units as the Lie system's k(k-1) dexpinv terms. Exact: the
// curve is run on Taylor2 (d/du to second order) through the scalar-generic
// geometry. r_i depends on x_{i-1}, x_i, x_{i+1}, so the Jacobian is block
// tridiagonal; its blocks are exact too: the same computation on
// Taylor2T<ceres::Jet>, the Jet's variables a chunk of the 3 dim directions
// (forward mode, kChunk directions per pass). With `values` false only the
// blocks are computed: Newton asks for the Jacobian at the iterate whose
// residual the line search has just evaluated.
//
// The geometry is found by iterating the type list (the runtime Manifold
// has double and Taylor2 overloads only): a new manifold of the list gets
// this solve with no change here.
#include <cmath>
#include <vector>

#include "riembez/core/error.hpp"
#include "riembez/geometry/geometries.hpp"
#include "riembez/geometry/jet_support.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/methods/c2_methods.hpp"
#include "riembez/methods/paper_composite.hpp"

namespace riembez {
namespace c2 {
namespace {

// 6 = 3 dim on the 2-dimensional spaces (S^2, H^2): one pass per knot
// instead of two. Each pass repeats the whole value computation (every
// geodesic and log on Taylor2T) next to its derivative lanes, so fewer,
// wider passes are cheaper: ceil(3 dim / 6) passes of 7 doubles per Jet
// against ceil(3 dim / 4) of 5 (S^2: 7 against 10, Gr(4,2): 14 against 15,
// SPD(3): 21 against 25). The lanes are independent, so the blocks do not
// depend on the chunk.
constexpr int kChunk = 6;
using J = ceres::Jet<double, kChunk>;
using T2J = Taylor2T<J>;
using T2D = Taylor2;

using Frame = TangentFrame;

template <typename S>
MatX<S> lift(const Mat& m) {
  MatX<S> out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.size(); ++i) out.data()[i] = S(m.data()[i]);
  return out;
}

/// The end acceleration (per unit u, ambient at `at`) of the de Casteljau
/// curve with control points `ctrl`, at u = u0 (0 or 1), over scalar T (the
/// Taylor2 of S).
template <typename Geo, typename S>
MatX<S> end_acceleration(const Geo& g, const std::vector<MatX<S>>& ctrl, const MatX<S>& at, double u0) {
  using T = Taylor2T<S>;
  std::vector<MatX<T>> level;
  level.reserve(ctrl.size());
  for (const MatX<S>& c : ctrl) {
    MatX<T> m(c.rows(), c.cols());
    for (Eigen::Index i = 0; i < c.size(); ++i) m.data()[i] = T::lift(c.data()[i]);
    level.push_back(std::move(m));
  }
  const T u(S(u0), S(1.0), S(0.0));
  for (std::size_t k = level.size() - 1; k >= 1; --k)
    for (std::size_t j = 0; j < k; ++j) level[j] = g.geodesic(level[j], level[j + 1], u);
  MatX<T> c(at.rows(), at.cols());
  for (Eigen::Index i = 0; i < at.size(); ++i) c.data()[i] = T::lift(at.data()[i]);
  const MatX<T> xi = g.log(c, level[0]);
  MatX<S> acc(xi.rows(), xi.cols());
  for (Eigen::Index i = 0; i < xi.size(); ++i) acc.data()[i] = xi.data()[i].dd;
  return acc;
}

/// The residual at knot i over scalar S, from the coordinate vectors
/// x_{i-1}, x_i, x_{i+1} (as S), also returning the two one-sided
/// acceleration norms (values).
template <typename S, typename GeoS, typename GeoT>
Eigen::Matrix<S, Eigen::Dynamic, 1> knot_residual(const GeoS& g, const GeoT& gt, const Manifold& M, const std::vector<Mat>& R,
                                                  const std::vector<Frame>& F, int i,
                                                  const std::vector<Eigen::Matrix<S, Eigen::Dynamic, 1>>& xs,
                                                  double* accR_norm, double* accL_norm) {
  const int N = static_cast<int>(R.size()) - 1;
  auto point = [&](int k) { return lift<S>(R[static_cast<std::size_t>(k)]); };
  // x for knot j in {i-1, i, i+1}: xs[j - i + 1].
  auto vec = [&](int j, double c) {
    const Eigen::Matrix<S, Eigen::Dynamic, 1> amb = lift<S>(F[static_cast<std::size_t>(j)].B) * xs[j - i + 1];
    MatX<S> v(M.rows(), M.cols());
    for (Eigen::Index k = 0; k < v.size(); ++k) v.data()[k] = amb(k) * S(c);
    return v;
  };
  auto zminus = [&](int j) { return g.exp(point(j), vec(j, 1.0)); };
  auto zplus = [&](int j) { return g.exp(point(j), vec(j, paper::c1_tie_coefficient(j, N))); };
  const MatX<S> Ri = point(i);
  // Right: (R_i, Z_i^+, Z_{i+1}^-, R_{i+1}) or (R_{N-1}, Z_{N-1}^+, R_N).
  std::vector<MatX<S>> right = {Ri, zplus(i)};
  if (i + 1 <= N - 1) right.push_back(zminus(i + 1));
  right.push_back(point(i + 1));
  // Left: (R_{i-1}, Z_{i-1}^+, Z_i^-, R_i) or (R_0, Z_1^-, R_1).
  std::vector<MatX<S>> left = {point(i - 1)};
  if (i >= 2) left.push_back(zplus(i - 1));
  left.push_back(zminus(i));
  left.push_back(Ri);
  const MatX<S> aR = end_acceleration(gt, right, Ri, 0.0);
  const MatX<S> aL = end_acceleration(gt, left, Ri, 1.0);
  const Mat& C = F[static_cast<std::size_t>(i)].C;
  Eigen::Matrix<S, Eigen::Dynamic, 1> r(C.rows());
  Eigen::VectorXd cR(C.rows()), cL(C.rows());
  for (Eigen::Index k = 0; k < C.rows(); ++k) {
    S acc = S(0.0);
    double vr = 0.0, vl = 0.0;
    for (Eigen::Index a = 0; a < C.cols(); ++a) {
      acc += S(C(k, a)) * (aR.data()[a] - aL.data()[a]);
      vr += C(k, a) * value_of(aR.data()[a]);
      vl += C(k, a) * value_of(aL.data()[a]);
    }
    r(k) = acc;
    cR(k) = vr;
    cL(k) = vl;
  }
  if (accR_norm) *accR_norm = cR.norm();
  if (accL_norm) *accL_norm = cL.norm();
  return r;
}

template <template <typename> class Geo>
bool evaluate_on(const Manifold& M, const std::vector<Mat>& R, const std::vector<Eigen::VectorXd>& x, bool values,
                 bool jacobian, GenericC2Eval& out) {
  const auto* model = dynamic_cast<const ManifoldModel<Geo>*>(&M);
  if (!model) return false;
  const std::vector<int> sizes = model->geometry().sizes();
  const Geo<double> gd(sizes);
  const Geo<Taylor2> gdt(sizes);
  const Geo<J> gj(sizes);
  const Geo<Taylor2T<J>> gjt(sizes);
  const int N = static_cast<int>(R.size()) - 1, n = N - 1, d = M.dim();
  std::vector<Frame> F(R.size());
  for (int j = 1; j <= n; ++j) F[static_cast<std::size_t>(j)] = tangent_frame(M, R[static_cast<std::size_t>(j)]);
  if (values) out.r.assign(static_cast<std::size_t>(n), Eigen::VectorXd::Zero(d));
  if (jacobian) {
    out.lower.assign(static_cast<std::size_t>(n), Eigen::MatrixXd::Zero(d, d));
    out.diag = out.lower;
    out.upper = out.lower;
  }
  if (values) out.rmax = out.sumsq = out.acc_scale = 0.0;
  for (int i = 1; i <= n; ++i) {
    auto coords = [&](int j) -> Eigen::VectorXd {
      return j >= 1 && j <= n ? x[static_cast<std::size_t>(j - 1)] : Eigen::VectorXd::Zero(d);
    };
    if (values) {
      std::vector<Eigen::VectorXd> xs = {coords(i - 1), coords(i), coords(i + 1)};
      double nr = 0.0, nl = 0.0;
      const Eigen::VectorXd r = knot_residual<double>(gd, gdt, M, R, F, i, xs, &nr, &nl);
      out.r[static_cast<std::size_t>(i - 1)] = r;
      out.rmax = std::max(out.rmax, r.norm());
      out.sumsq += r.squaredNorm();
      out.acc_scale += 0.5 * (nr + nl);
    }
    if (!jacobian) continue;
    // Directions: block b (0: x_{i-1}, 1: x_i, 2: x_{i+1}), component k.
    std::vector<std::pair<int, int>> dirs;
    for (int b = 0; b < 3; ++b) {
      const int j = i - 1 + b;
      if (j < 1 || j > n) continue;
      for (int k = 0; k < d; ++k) dirs.emplace_back(b, k);
    }
    for (std::size_t c0 = 0; c0 < dirs.size(); c0 += kChunk) {
      std::vector<Eigen::Matrix<J, Eigen::Dynamic, 1>> xs(3);
      for (int b = 0; b < 3; ++b) {
        const Eigen::VectorXd v = coords(i - 1 + b);
        xs[static_cast<std::size_t>(b)].resize(d);
        for (int k = 0; k < d; ++k) xs[static_cast<std::size_t>(b)](k) = J(v(k));
      }
      for (std::size_t c = c0; c < std::min(dirs.size(), c0 + kChunk); ++c)
        xs[static_cast<std::size_t>(dirs[c].first)](dirs[c].second).v(static_cast<int>(c - c0)) = 1.0;
      const Eigen::Matrix<J, Eigen::Dynamic, 1> r = knot_residual<J>(gj, gjt, M, R, F, i, xs, nullptr, nullptr);
      for (std::size_t c = c0; c < std::min(dirs.size(), c0 + kChunk); ++c) {
        const int b = dirs[c].first, k = dirs[c].second;
        Eigen::MatrixXd& blk = b == 0 ? out.lower[static_cast<std::size_t>(i - 1)]
                               : b == 1 ? out.diag[static_cast<std::size_t>(i - 1)]
                                        : out.upper[static_cast<std::size_t>(i - 1)];
        for (int row = 0; row < d; ++row) blk(row, k) = r(row).v(static_cast<int>(c - c0));
      }
    }
  }
  if (values) out.acc_scale /= std::max(1, n);
  return true;
}

template <template <typename> class... Geo>
bool evaluate_list(const Manifold& M, const std::vector<Mat>& R, const std::vector<Eigen::VectorXd>& x, bool values,
                   bool jacobian, GenericC2Eval& out, GeometryList<Geo...>) {
  return (evaluate_on<Geo>(M, R, x, values, jacobian, out) || ...);
}

}  // namespace

void generic_c2_evaluate(const Manifold& M, const std::vector<Mat>& R, const std::vector<Eigen::VectorXd>& x,
                         bool jacobian, GenericC2Eval& out, bool values) {
  if (x.size() + 2 != R.size()) throw MethodError("generic_c2_evaluate: need N - 1 coordinate vectors");
  if (!values && !jacobian) throw MethodError("generic_c2_evaluate: nothing to evaluate");
  if (!evaluate_list(M, R, x, values, jacobian, out, Geometries{}))
    throw MethodError("generic_c2_evaluate: " + M.name() + " is not a geometry of the type list");
}

}  // namespace c2
}  // namespace riembez
