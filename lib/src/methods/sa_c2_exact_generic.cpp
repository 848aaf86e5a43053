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
#include <array>
#include <cmath>
#include <vector>

#include "riembez/core/error.hpp"
#include "riembez/geometry/geometries.hpp"
#include "riembez/geometry/jet_support.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/geometry/numerics.hpp"
#include "riembez/methods/c2_methods.hpp"
#include "riembez/methods/paper_composite.hpp"

namespace riembez {
namespace c2 {
namespace {

// The Jacobian is built per segment, not per knot: segment j's controls
// (R_j, Z_j^+, Z_{j+1}^-, R_{j+1}) depend on x_j and x_{j+1} only, and its
// two end accelerations are knot j's right side and knot j+1's left side.
// So each Jet carries 2 dim directions (one pass of 4 on S^2 and H^2), not
// the 3 dim of a knot's residual, and each control point is built once per
// pass instead of twice: about 1.4x less work than the knot-wise passes.
// The lanes are independent, so the blocks do not depend on the chunking.
constexpr int kChunk = 4;
using J = ceres::Jet<double, kChunk>;
using T2J = Taylor2T<J>;
using T2D = Taylor2;

using Frame = TangentFrame;

/// c_j: the physical-time tie when the steps are given.
double tie_of(const KnotScales& sc, int j, int N) {
  return sc.uniform() ? paper::c1_tie_coefficient(j, N) : sc.tie[static_cast<std::size_t>(j - 1)];
}

template <typename S>
MatX<S> lift(const Mat& m) {
  MatX<S> out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.size(); ++i) out.data()[i] = S(m.data()[i]);
  return out;
}

template <typename S>
MatX<Taylor2T<S>> lift_t2(const MatX<S>& m) {
  MatX<Taylor2T<S>> out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.size(); ++i) out.data()[i] = Taylor2T<S>::lift(m.data()[i]);
  return out;
}

/// The covariant acceleration (per unit u^2, ambient at the end point) of
/// the de Casteljau curve with control points `ctrl` at u = u0 (0 or 1),
/// over S: the second derivative of Log_{beta(u0)} beta(u) at u0 (normal
/// coordinates at the end point, whose Christoffel symbols vanish there),
/// every level on the Taylor2 of S through the geometry gt.
template <typename GeoT, typename S>
MatX<S> end_acceleration(const GeoT& gt, const std::vector<MatX<S>>& ctrl, double u0) {
  using T = Taylor2T<S>;
  std::vector<MatX<T>> level;
  level.reserve(ctrl.size());
  for (const MatX<S>& c : ctrl) level.push_back(lift_t2(c));
  const T u(S(u0), S(1.0), S(0.0));
  for (std::size_t k = level.size() - 1; k >= 1; --k)
    for (std::size_t j = 0; j < k; ++j) level[j] = gt.geodesic(level[j], level[j + 1], u);
  const MatX<T> xi = gt.log(lift_t2(u0 == 0.0 ? ctrl.front() : ctrl.back()), level[0]);
  MatX<S> acc(xi.rows(), xi.cols());
  for (Eigen::Index i = 0; i < xi.size(); ++i) acc.data()[i] = xi.data()[i].dd;
  return acc;
}

/// The end accelerations of segment j (R_j to R_{j+1}) over S, from x_j and
/// x_{j+1} (as S; ignored outside 1..N-1): a0 at u = 0 in T_{R_j} (knot j's
/// right side, for j >= 1) and a1 at u = 1 in T_{R_{j+1}} (knot j+1's left
/// side, for j + 1 <= N - 1).
template <typename S, typename GeoS, typename GeoT>
void segment_accelerations(const GeoS& g, const GeoT& gt, const Manifold& M, const std::vector<Mat>& R,
                           const std::vector<Frame>& F, int j, const Eigen::Matrix<S, Eigen::Dynamic, 1>& xj,
                           const Eigen::Matrix<S, Eigen::Dynamic, 1>& xj1, const KnotScales& sc, MatX<S>& a0,
                           MatX<S>& a1) {
  const int N = static_cast<int>(R.size()) - 1;
  auto point = [&](int k) { return lift<S>(R[static_cast<std::size_t>(k)]); };
  auto vec = [&](int k, const Eigen::Matrix<S, Eigen::Dynamic, 1>& xk, double c) {
    const Eigen::Matrix<S, Eigen::Dynamic, 1> amb = lift<S>(F[static_cast<std::size_t>(k)].B) * xk;
    MatX<S> v(M.rows(), M.cols());
    for (Eigen::Index q = 0; q < v.size(); ++q) v.data()[q] = amb(q) * S(c);
    return v;
  };
  std::vector<MatX<S>> ctrl = {point(j)};
  if (j >= 1) ctrl.push_back(g.exp(ctrl.front(), vec(j, xj, tie_of(sc, j, N))));
  if (j + 1 <= N - 1) ctrl.push_back(g.exp(point(j + 1), vec(j + 1, xj1, 1.0)));
  ctrl.push_back(point(j + 1));
  if (j >= 1) a0 = end_acceleration(gt, ctrl, 0.0);
  if (j + 1 <= N - 1) a1 = end_acceleration(gt, ctrl, 1.0);
}

template <template <typename> class Geo>
bool evaluate_on(const Manifold& M, const std::vector<Mat>& R, const std::vector<Eigen::VectorXd>& x, bool values,
                 bool jacobian, GenericC2Eval& out, const KnotScales& sc) {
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
  if (values) {
    // Segment by segment, as the Jacobian below: each segment's control
    // points are built once for both of its end accelerations.
    const auto coords = [&](int j) -> Eigen::VectorXd {
      return j >= 1 && j <= n ? x[static_cast<std::size_t>(j - 1)] : Eigen::VectorXd::Zero(d);
    };
    std::vector<Mat> A0(static_cast<std::size_t>(N)), A1(static_cast<std::size_t>(N));
    for (int sg = 0; sg < N; ++sg)
      segment_accelerations<double>(gd, gdt, M, R, F, sg, coords(sg), coords(sg + 1), sc, A0[static_cast<std::size_t>(sg)],
                                    A1[static_cast<std::size_t>(sg)]);
    out.rmax = out.sumsq = out.acc_scale = 0.0;
    for (int i = 1; i <= n; ++i) {
      // Per unit time: the right segment's u-acceleration over h_i^2, the
      // left's over h_{i-1}^2.
      const double wR = sc.uniform() ? 1.0 : sc.right[static_cast<std::size_t>(i - 1)];
      const double wL = sc.uniform() ? 1.0 : sc.left[static_cast<std::size_t>(i - 1)];
      const Mat& C = F[static_cast<std::size_t>(i)].C;
      const auto amb = [&](const Mat& a) { return Eigen::Map<const Eigen::VectorXd>(a.data(), a.size()); };
      const Eigen::VectorXd cR = wR * (C * amb(A0[static_cast<std::size_t>(i)]));
      const Eigen::VectorXd cL = wL * (C * amb(A1[static_cast<std::size_t>(i - 1)]));
      Eigen::VectorXd& r = out.r[static_cast<std::size_t>(i - 1)];
      r = cR - cL;
      out.rmax = numerics::max_or_nan(out.rmax, r.norm());
      out.sumsq += r.squaredNorm();
      out.acc_scale += 0.5 * (cR.norm() + cL.norm());
    }
  }
  if (jacobian) {
    // dA[s][b]: derivative of segment s's end acceleration at u = 0 (A0) or
    // u = 1 (A1), ambient x d, with respect to x_s (b = 0) or x_{s+1} (b = 1).
    const int amb = M.rows() * M.cols();
    const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(amb, d);
    std::vector<std::array<Eigen::MatrixXd, 2>> dA0(static_cast<std::size_t>(N), {zero, zero}), dA1 = dA0;
    for (int sg = 0; sg < N; ++sg) {
      std::vector<std::pair<int, int>> dirs;  // (block b, component k)
      for (int b = 0; b < 2; ++b) {
        const int j = sg + b;
        if (j < 1 || j > n) continue;
        for (int k = 0; k < d; ++k) dirs.emplace_back(b, k);
      }
      for (std::size_t c0 = 0; c0 < dirs.size(); c0 += kChunk) {
        std::array<Eigen::Matrix<J, Eigen::Dynamic, 1>, 2> xs;
        for (int b = 0; b < 2; ++b) {
          const int j = sg + b;
          xs[static_cast<std::size_t>(b)].resize(d);
          for (int k = 0; k < d; ++k)
            xs[static_cast<std::size_t>(b)](k) = J(j >= 1 && j <= n ? x[static_cast<std::size_t>(j - 1)](k) : 0.0);
        }
        const std::size_t c1 = std::min(dirs.size(), c0 + kChunk);
        for (std::size_t c = c0; c < c1; ++c)
          xs[static_cast<std::size_t>(dirs[c].first)](dirs[c].second).v(static_cast<int>(c - c0)) = 1.0;
        MatX<J> a0, a1;
        segment_accelerations<J>(gj, gjt, M, R, F, sg, xs[0], xs[1], sc, a0, a1);
        for (std::size_t c = c0; c < c1; ++c) {
          const int b = dirs[c].first, k = dirs[c].second, lane = static_cast<int>(c - c0);
          for (int q = 0; q < amb; ++q) {
            if (a0.size() > 0) dA0[static_cast<std::size_t>(sg)][static_cast<std::size_t>(b)](q, k) = a0.data()[q].v(lane);
            if (a1.size() > 0) dA1[static_cast<std::size_t>(sg)][static_cast<std::size_t>(b)](q, k) = a1.data()[q].v(lane);
          }
        }
      }
    }
    // r_i = C_i (A0 of segment i - A1 of segment i - 1).
    for (int i = 1; i <= n; ++i) {
      const Mat& C = F[static_cast<std::size_t>(i)].C;
      const auto& right = dA0[static_cast<std::size_t>(i)];
      const auto& left = dA1[static_cast<std::size_t>(i - 1)];
      const double wR = sc.uniform() ? 1.0 : sc.right[static_cast<std::size_t>(i - 1)];
      const double wL = sc.uniform() ? 1.0 : sc.left[static_cast<std::size_t>(i - 1)];
      out.lower[static_cast<std::size_t>(i - 1)] = -wL * (C * left[0]);
      out.diag[static_cast<std::size_t>(i - 1)] = C * (wR * right[0] - wL * left[1]);
      out.upper[static_cast<std::size_t>(i - 1)] = wR * (C * right[1]);
    }
  }
  if (values) out.acc_scale /= std::max(1, n);
  return true;
}

// ---- all-cubic segments with natural, clamped or periodic ends ----

/// Segment s's inner vectors over S: plus = Log_{R_s} Z_s^+, minus =
/// Log_{R_{s+1}} Z_{s+1}^- (ambient), from the unknowns xa (of plus's knot)
/// and xb (of minus's knot); fixed vectors where the ends fix them.
template <typename S, typename GeoS, typename GeoT>
void cubic_segment_accelerations(const GeoS& g, const GeoT& gt, const Manifold& M, const std::vector<Mat>& R,
                                 const std::vector<Frame>& F, const CubicEnds& e, int s,
                                 const Eigen::Matrix<S, Eigen::Dynamic, 1>& xa,
                                 const Eigen::Matrix<S, Eigen::Dynamic, 1>& xb, MatX<S>& a0, MatX<S>& a1) {
  const int N = static_cast<int>(R.size()) - 1;
  const auto amb = [&](int j, const Eigen::Matrix<S, Eigen::Dynamic, 1>& x, double c) {
    const Eigen::Matrix<S, Eigen::Dynamic, 1> v = lift<S>(F[static_cast<std::size_t>(j)].B) * x;
    MatX<S> m(M.rows(), M.cols());
    for (Eigen::Index q = 0; q < m.size(); ++q) m.data()[q] = v(q) * S(c);
    return m;
  };
  const auto fixed = [&](const Mat& v) { return lift<S>(v); };
  const std::vector<double>& h = e.scales.steps;
  MatX<S> plus, minus;
  if (s >= 1) plus = amb(s, xa, -h[s] / h[s - 1]);
  else if (e.kind == EndKind::Natural) plus = amb(0, xa, 1.0);
  else if (e.kind == EndKind::Clamped) plus = fixed(e.start_vector);
  else plus = amb(N, xa, -h[0] / h[N - 1]);  // periodic: tied to Z_N^- across the seam (R_N = R_0)
  if (s + 1 <= N - 1 || e.kind != EndKind::Clamped) minus = amb(s + 1, xb, 1.0);
  else minus = fixed(e.end_vector);
  const MatX<S> Rs = lift<S>(R[static_cast<std::size_t>(s)]), Rs1 = lift<S>(R[static_cast<std::size_t>(s) + 1]);
  const std::vector<MatX<S>> ctrl = {Rs, g.exp(Rs, plus), g.exp(Rs1, minus), Rs1};
  a0 = end_acceleration(gt, ctrl, 0.0);
  a1 = end_acceleration(gt, ctrl, 1.0);
}

template <template <typename> class Geo>
bool cubic_evaluate_on(const Manifold& M, const std::vector<Mat>& R, const CubicEnds& e,
                       const std::vector<Eigen::VectorXd>& x, bool jacobian, CubicEndsEval& out) {
  const auto* model = dynamic_cast<const ManifoldModel<Geo>*>(&M);
  if (!model) return false;
  const std::vector<int> sizes = model->geometry().sizes();
  const Geo<double> gd(sizes);
  const Geo<Taylor2> gdt(sizes);
  const Geo<J> gj(sizes);
  const Geo<Taylor2T<J>> gjt(sizes);
  const int N = static_cast<int>(R.size()) - 1, n = e.unknowns(N), d = M.dim();
  const std::vector<double>& h = e.scales.steps;
  std::vector<Frame> F(R.size());
  for (int j = 0; j <= N; ++j) F[static_cast<std::size_t>(j)] = tangent_frame(M, R[static_cast<std::size_t>(j)]);
  // The unknown whose vector segment s's plus (b = 0) and minus (b = 1) use.
  const auto owner = [&](int s, int b) {
    if (b == 1) return e.unknown_of(s + 1, N);
    return s == 0 && e.kind == EndKind::Periodic ? e.unknown_of(N, N) : e.unknown_of(s, N);
  };
  const auto coords = [&](int u) { return u >= 0 ? x[static_cast<std::size_t>(u)] : Eigen::VectorXd::Zero(d); };
  // Rows: (knot, right segment or -1, left segment or -1).
  struct Row {
    int knot, right, left;
  };
  std::vector<Row> rows;
  if (e.kind == EndKind::Natural) rows.push_back({0, 0, -1});
  for (int j = 1; j <= N - 1; ++j) rows.push_back({j, j, j - 1});
  if (e.kind == EndKind::Natural) rows.push_back({N, -1, N - 1});
  if (e.kind == EndKind::Periodic) rows.push_back({N, 0, N - 1});
  const auto w = [&](int s) { return 1.0 / (h[static_cast<std::size_t>(s)] * h[static_cast<std::size_t>(s)]); };

  std::vector<Mat> A0(static_cast<std::size_t>(N)), A1(static_cast<std::size_t>(N));
  for (int s = 0; s < N; ++s) {
    MatX<double> a0, a1;
    cubic_segment_accelerations<double>(gd, gdt, M, R, F, e, s, coords(owner(s, 0)), coords(owner(s, 1)), a0, a1);
    A0[static_cast<std::size_t>(s)] = a0 * w(s);
    A1[static_cast<std::size_t>(s)] = a1 * w(s);
  }
  out.r.assign(static_cast<std::size_t>(n), Eigen::VectorXd::Zero(d));
  out.rmax = out.sumsq = out.acc_scale = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& rw = rows[k];
    const Mat& C = F[static_cast<std::size_t>(rw.knot)].C;
    Eigen::VectorXd ar = Eigen::VectorXd::Zero(d), al = Eigen::VectorXd::Zero(d);
    if (rw.right >= 0) ar = C * Eigen::Map<const Eigen::VectorXd>(A0[static_cast<std::size_t>(rw.right)].data(), C.cols());
    if (rw.left >= 0) al = C * Eigen::Map<const Eigen::VectorXd>(A1[static_cast<std::size_t>(rw.left)].data(), C.cols());
    out.r[k] = ar - al;
    out.rmax = numerics::max_or_nan(out.rmax, out.r[k].norm());
    out.sumsq += out.r[k].squaredNorm();
    out.acc_scale += 0.5 * (ar.norm() + al.norm());
  }
  out.acc_scale /= std::max<std::size_t>(1, rows.size());
  if (!jacobian) return true;

  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(d, d);
  out.lower.assign(static_cast<std::size_t>(n), zero);
  out.diag = out.upper = out.lower;
  // Corner blocks only where the seam couples the first and last rows.
  if (e.kind == EndKind::Periodic) out.corner_upper = out.corner_lower = zero;
  else out.corner_upper.resize(0, 0), out.corner_lower.resize(0, 0);
  const auto add = [&](int row, int col, const Eigen::MatrixXd& B) {
    if (col < 0) return;
    if (col == row) out.diag[static_cast<std::size_t>(row)] += B;
    else if (col == row - 1) out.lower[static_cast<std::size_t>(row)] += B;
    else if (col == row + 1) out.upper[static_cast<std::size_t>(row)] += B;
    else if (row == 0 && col == n - 1 && e.kind == EndKind::Periodic) out.corner_upper += B;
    else if (row == n - 1 && col == 0 && e.kind == EndKind::Periodic) out.corner_lower += B;
    else throw Error("cubic_ends_evaluate: a Jacobian block outside the band");
  };
  const int amb = M.rows() * M.cols();
  // dA[s][b]: d(segment s's end acceleration, ambient) / d(its b-th unknown).
  std::vector<std::array<Eigen::MatrixXd, 2>> dA0(static_cast<std::size_t>(N)), dA1 = dA0;
  for (int s = 0; s < N; ++s) {
    std::vector<std::pair<int, int>> dirs;
    for (int b = 0; b < 2; ++b)
      if (owner(s, b) >= 0)
        for (int k = 0; k < d; ++k) dirs.emplace_back(b, k);
    for (int b = 0; b < 2; ++b) dA0[s][b] = dA1[s][b] = Eigen::MatrixXd::Zero(amb, d);
    for (std::size_t c0 = 0; c0 < dirs.size(); c0 += kChunk) {
      std::array<Eigen::Matrix<J, Eigen::Dynamic, 1>, 2> xs;
      for (int b = 0; b < 2; ++b) {
        const Eigen::VectorXd v = coords(owner(s, b));
        xs[static_cast<std::size_t>(b)].resize(d);
        for (int k = 0; k < d; ++k) xs[static_cast<std::size_t>(b)](k) = J(v(k));
      }
      const std::size_t c1 = std::min(dirs.size(), c0 + kChunk);
      for (std::size_t c = c0; c < c1; ++c)
        xs[static_cast<std::size_t>(dirs[c].first)](dirs[c].second).v(static_cast<int>(c - c0)) = 1.0;
      MatX<J> a0, a1;
      cubic_segment_accelerations<J>(gj, gjt, M, R, F, e, s, xs[0], xs[1], a0, a1);
      for (std::size_t c = c0; c < c1; ++c) {
        const int b = dirs[c].first, k = dirs[c].second, lane = static_cast<int>(c - c0);
        for (int q = 0; q < amb; ++q) {
          dA0[s][b](q, k) = a0.data()[q].v(lane) * w(s);
          dA1[s][b](q, k) = a1.data()[q].v(lane) * w(s);
        }
      }
    }
  }
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& rw = rows[k];
    const Mat& C = F[static_cast<std::size_t>(rw.knot)].C;
    const int row = static_cast<int>(k);
    for (int b = 0; b < 2; ++b) {
      if (rw.right >= 0) add(row, owner(rw.right, b), C * dA0[rw.right][b]);
      if (rw.left >= 0) add(row, owner(rw.left, b), -(C * dA1[rw.left][b]));
    }
  }
  return true;
}

template <template <typename> class... Geo>
bool cubic_evaluate_list(const Manifold& M, const std::vector<Mat>& R, const CubicEnds& e,
                         const std::vector<Eigen::VectorXd>& x, bool jacobian, CubicEndsEval& out,
                         GeometryList<Geo...>) {
  return (cubic_evaluate_on<Geo>(M, R, e, x, jacobian, out) || ...);
}

template <template <typename> class... Geo>
bool evaluate_list(const Manifold& M, const std::vector<Mat>& R, const std::vector<Eigen::VectorXd>& x, bool values,
                   bool jacobian, GenericC2Eval& out, const KnotScales& sc, GeometryList<Geo...>) {
  return (evaluate_on<Geo>(M, R, x, values, jacobian, out, sc) || ...);
}

// ---- one knot of a forward recursion ----

/// The end acceleration of one de Casteljau curve, in doubles.
template <template <typename> class Geo>
bool end_acceleration_on(const Manifold& M, const std::vector<Mat>& ctrl, double u0, Mat& out) {
  const auto* model = dynamic_cast<const ManifoldModel<Geo>*>(&M);
  if (!model) return false;
  const Geo<Taylor2> gt(model->geometry().sizes());
  out = end_acceleration(gt, ctrl, u0);
  return true;
}

template <template <typename> class... Geo>
bool end_acceleration_list(const Manifold& M, const std::vector<Mat>& ctrl, double u0, Mat& out,
                           GeometryList<Geo...>) {
  return (end_acceleration_on<Geo>(M, ctrl, u0, out) || ...);
}

/// Newton on y, c = Exp_P(B_P y): the start acceleration of the cubic
/// (P, Z, c, c) (the fourth point does not enter it) equal to `target`.
/// The Jacobian is exact (Jet lanes through the same computation).
template <template <typename> class Geo>
bool cubic_third_on(const Manifold& M, const Mat& P, const Mat& Z, const Mat& target, const Mat& guess,
                    double tolerance, ForwardStep& out) {
  const auto* model = dynamic_cast<const ManifoldModel<Geo>*>(&M);
  if (!model) return false;
  const std::vector<int> sizes = model->geometry().sizes();
  const Geo<Taylor2> gdt(sizes);
  const Geo<J> gj(sizes);
  const Geo<Taylor2T<J>> gjt(sizes);
  const int d = M.dim();
  const Frame F = tangent_frame(M, P);
  const Eigen::Map<const Eigen::VectorXd> tgt(target.data(), target.size());
  const Eigen::VectorXd ct = F.C * tgt;
  auto residual = [&](const Eigen::VectorXd& y) {
    const Eigen::VectorXd amb = F.B * y;
    const Mat c = M.exp(P, Eigen::Map<const Mat>(amb.data(), M.rows(), M.cols()));
    const Mat a = end_acceleration(gdt, std::vector<Mat>{P, Z, c, c}, 0.0);
    const Eigen::Map<const Eigen::VectorXd> av(a.data(), a.size());
    return Eigen::VectorXd(F.C * av - ct);
  };
  const Eigen::Map<const Eigen::VectorXd> g0(guess.data(), guess.size());
  Eigen::VectorXd y = F.C * g0;
  Eigen::VectorXd r = residual(y);
  const double scale = std::max(1.0, ct.norm());
  out.iterations = 0;
  for (; out.iterations < 30 && r.norm() > tolerance * scale; ++out.iterations) {
    Eigen::MatrixXd Jm(d, d);
    const MatX<J> Pj = lift<J>(P), Zj = lift<J>(Z);
    for (int c0 = 0; c0 < d; c0 += kChunk) {
      Eigen::Matrix<J, Eigen::Dynamic, 1> yj(d);
      for (int k = 0; k < d; ++k) yj(k) = J(y(k));
      for (int k = c0; k < std::min(d, c0 + kChunk); ++k) yj(k).v(k - c0) = 1.0;
      const Eigen::Matrix<J, Eigen::Dynamic, 1> amb = lift<J>(F.B) * yj;
      MatX<J> v(M.rows(), M.cols());
      for (Eigen::Index q = 0; q < v.size(); ++q) v.data()[q] = amb(q);
      const MatX<J> c = gj.exp(Pj, v);
      const MatX<J> a = end_acceleration(gjt, std::vector<MatX<J>>{Pj, Zj, c, c}, 0.0);
      for (int k = c0; k < std::min(d, c0 + kChunk); ++k)
        for (Eigen::Index row = 0; row < F.C.rows(); ++row) {
          double acc = 0.0;
          for (Eigen::Index q = 0; q < a.size(); ++q) acc += F.C(row, q) * a.data()[q].v(k - c0);
          Jm(row, k) = acc;
        }
    }
    // Backtracking on |r|: far from the solution (a recursion that is
    // blowing up asks for large accelerations) a full step can overshoot.
    const Eigen::VectorXd dy = Jm.partialPivLu().solve(r);
    double step = 1.0;
    Eigen::VectorXd y1, r1;
    for (int halvings = 0; halvings < 20; ++halvings, step *= 0.5) {
      y1 = y - step * dy;
      try {
        r1 = residual(y1);
      } catch (const CutLocusError&) {
        continue;
      }
      if (r1.allFinite() && r1.norm() < r.norm()) break;
    }
    if (!(r1.allFinite() && r1.norm() < r.norm())) break;  // no descent: stalled
    y = y1;
    r = r1;
  }
  const Eigen::VectorXd amb = F.B * y;
  out.point = M.exp(P, Eigen::Map<const Mat>(amb.data(), M.rows(), M.cols()));
  out.residual = r.norm();
  out.converged = r.norm() <= tolerance * scale;
  return true;
}

template <template <typename> class... Geo>
bool cubic_third_list(const Manifold& M, const Mat& P, const Mat& Z, const Mat& target, const Mat& guess,
                      double tolerance, ForwardStep& out, GeometryList<Geo...>) {
  return (cubic_third_on<Geo>(M, P, Z, target, guess, tolerance, out) || ...);
}

}  // namespace

Mat bezier_end_acceleration(const Manifold& M, const std::vector<Mat>& ctrl, double u0) {
  if (ctrl.size() < 3 || (u0 != 0.0 && u0 != 1.0))
    throw MethodError("bezier_end_acceleration: need at least 3 control points and u0 = 0 or 1");
  Mat out;
  if (!end_acceleration_list(M, ctrl, u0, out, Geometries{}))
    throw MethodError("bezier_end_acceleration: " + M.name() + " is not a geometry of the type list");
  return out;
}

ForwardStep cubic_third_control(const Manifold& M, const Mat& P, const Mat& Zplus, const Mat& target,
                                const Mat& guess, double tolerance) {
  ForwardStep out;
  if (!cubic_third_list(M, P, Zplus, target, guess, tolerance, out, Geometries{}))
    throw MethodError("cubic_third_control: " + M.name() + " is not a geometry of the type list");
  return out;
}

void generic_c2_evaluate(const Manifold& M, const std::vector<Mat>& R, const std::vector<Eigen::VectorXd>& x,
                         bool jacobian, GenericC2Eval& out, bool values, const KnotScales& scales) {
  if (x.size() + 2 != R.size()) throw MethodError("generic_c2_evaluate: need N - 1 coordinate vectors");
  if (!values && !jacobian) throw MethodError("generic_c2_evaluate: nothing to evaluate");
  if (!evaluate_list(M, R, x, values, jacobian, out, scales, Geometries{}))
    throw MethodError("generic_c2_evaluate: " + M.name() + " is not a geometry of the type list");
}

int CubicEnds::unknown_of(int j, int N) const {
  switch (kind) {
    case EndKind::Natural: return j;
    case EndKind::Clamped: return j >= 1 && j <= N - 1 ? j - 1 : -1;
    default: return j >= 1 ? j - 1 : -1;  // periodic: knots 1..N
  }
}

void cubic_ends_evaluate(const Manifold& M, const std::vector<Mat>& R, const CubicEnds& ends,
                         const std::vector<Eigen::VectorXd>& x, bool jacobian, CubicEndsEval& out) {
  const int N = static_cast<int>(R.size()) - 1;
  if (static_cast<int>(x.size()) != ends.unknowns(N) || static_cast<int>(ends.scales.steps.size()) != N)
    throw MethodError("cubic_ends_evaluate: wrong number of unknowns or steps");
  if (!cubic_evaluate_list(M, R, ends, x, jacobian, out, Geometries{}))
    throw MethodError("cubic_ends_evaluate: " + M.name() + " is not a geometry of the type list");
}

}  // namespace c2
}  // namespace riembez
