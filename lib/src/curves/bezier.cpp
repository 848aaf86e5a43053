#include "riembez/curves/bezier.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "riembez/core/error.hpp"
#include "bezier_so_n.hpp"
#include "riembez/geometry/so3_kernels.hpp"
#include "riembez/geometry/quaternion.hpp"
#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/geometry/special_orthogonal.hpp"

namespace riembez {

Mat de_casteljau(const Manifold& M, const std::vector<Mat>& control, double u) {
  if (control.size() < 2) throw MethodError("de Casteljau needs at least 2 control points");
  std::vector<Mat> level = control;
  for (std::size_t k = level.size() - 1; k >= 1; --k)
    for (std::size_t j = 0; j < k; ++j) level[j] = M.geodesic(level[j], level[j + 1], u);
  return level[0];
}

MatT2 de_casteljau(const Manifold& M, const std::vector<MatT2>& control, const Taylor2& u) {
  if (control.size() < 2) throw MethodError("de Casteljau needs at least 2 control points");
  std::vector<MatT2> level = control;
  for (std::size_t k = level.size() - 1; k >= 1; --k)
    for (std::size_t j = 0; j < k; ++j) level[j] = M.geodesic(level[j], level[j + 1], u);
  return level[0];
}

// ---------------------------------------------------------------------------
// The SO(3) path (issue 6). The geodesic A exp(u log(A^T B)) is, on unit
// quaternions a, b with a.b >= 0, a exp(u h), h = log(a* b) (half the
// rotation vector of A^T B). The first de Casteljau level has fixed end
// points, so its h are computed here once; the later levels need one
// quaternion log each, which the kernel (so3_kernels.hpp) computes four
// points at a time. Where a pair is within 1e-6 rad of the cut locus (the
// generic path's principal log is then ill-conditioned or undefined) the
// generic path is used, so behaviour there (CutLocusError) is unchanged.
// ---------------------------------------------------------------------------

namespace {
using Q = quat::Quaternion<double>;
constexpr int kMaxKernelDegree = 7;
constexpr std::size_t kChunk = 256;  // points per kernel call

}  // namespace

BezierSpline::BezierSpline(ManifoldPtr manifold, double t0, double dt, std::vector<std::vector<Mat>> segments)
    : manifold_(std::move(manifold)), t0_(t0), dt_(dt), rows_(manifold_->rows()), cols_(manifold_->cols()) {
  init(segment_degrees(segments),
       [&](int i, int j) { return segments[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]; });
}

BezierSpline::BezierSpline(ManifoldPtr manifold, double t0, double dt, const std::vector<int>& degrees,
                           const ControlPointFn& control)
    : manifold_(std::move(manifold)), t0_(t0), dt_(dt), rows_(manifold_->rows()), cols_(manifold_->cols()) {
  init(degrees, control);
}

BezierSpline::BezierSpline(ManifoldPtr manifold, std::vector<double> knot_times, const std::vector<int>& degrees,
                           const ControlPointFn& control)
    : manifold_(std::move(manifold)), rows_(manifold_->rows()), cols_(manifold_->cols()) {
  if (knot_times.size() != degrees.size() + 1)
    throw MethodError("BezierSpline: " + std::to_string(knot_times.size()) + " knot times for " +
                      std::to_string(degrees.size()) + " segments");
  for (std::size_t i = 0; i < knot_times.size(); ++i)
    if (!std::isfinite(knot_times[i]) || (i > 0 && !(knot_times[i] > knot_times[i - 1])))
      throw MethodError("BezierSpline: the knot times must be finite and strictly increasing (knot " +
                        std::to_string(i) + ")");
  t0_ = knot_times.front();
  dt_ = (knot_times.back() - knot_times.front()) / static_cast<double>(degrees.size());
  knots_ = std::move(knot_times);
  init(degrees, control);
}

BezierSpline::BezierSpline(ManifoldPtr manifold, std::vector<double> knot_times,
                           std::vector<std::vector<Mat>> segments)
    : BezierSpline(std::move(manifold), std::move(knot_times), segment_degrees(segments),
                   [&](int i, int j) { return segments[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]; }) {}

std::vector<int> BezierSpline::segment_degrees(const std::vector<std::vector<Mat>>& segments) {
  std::vector<int> degrees;
  for (const auto& seg : segments) {
    if (seg.size() < 2) throw MethodError("BezierSpline: segment with fewer than 2 control points");
    degrees.push_back(static_cast<int>(seg.size()) - 1);
  }
  return degrees;
}

void BezierSpline::init(const std::vector<int>& degrees, const ControlPointFn& control) {
  if (!(dt_ > 0.0) || !std::isfinite(dt_) || !std::isfinite(t0_))
    throw MethodError("BezierSpline: need finite t0 and dt > 0");
  if (degrees.empty()) throw MethodError("BezierSpline: no segments");
  const std::size_t p = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
  const bool so3 = manifold_->is<SpecialOrthogonal>() && rows_ == 3;
  // Exact sizes first, so that nothing is reallocated (peak memory, issue 6).
  std::size_t count = 1;  // the shared end points are stored once
  std::vector<std::size_t> of_degree(kMaxKernelDegree + 1, 0);
  for (int k : degrees) {
    if (k < 1) throw MethodError("BezierSpline: segment with fewer than 2 control points");
    count += static_cast<std::size_t>(k);
    if (k <= kMaxKernelDegree) ++of_degree[static_cast<std::size_t>(k)];
  }
  points_.reserve(count * p);
  offset_.reserve(degrees.size() + 1);
  offset_.push_back(0);
  if (so3) {
    so3_.resize(kMaxKernelDegree + 1);
    for (std::size_t k = 1; k < so3_.size(); ++k) {
      so3_[k].ctrl.reserve(4 * k * of_degree[k]);
      so3_[k].half.reserve(4 * k * of_degree[k]);
    }
    so3_slot_.reserve(degrees.size());
  }
  std::vector<Mat> seg;
  std::vector<Q> q;
  for (std::size_t i = 0; i < degrees.size(); ++i) {
    const int k = degrees[i];
    seg.clear();
    for (int j = 0; j <= k; ++j) {
      seg.push_back(control(static_cast<int>(i), j));
      if (seg.back().rows() != rows_ || seg.back().cols() != cols_)
        throw MethodError("BezierSpline: a control point of segment " + std::to_string(i) + " has the wrong shape");
    }
    if (i > 0 && (seg.front() - control_point(offset_.back())).norm() > 1e-12) {
      std::ostringstream os;
      os << "BezierSpline: segment " << i << " does not start where segment " << i - 1 << " ends";
      throw MethodError(os.str());
    }
    for (std::size_t j = i > 0 ? 1 : 0; j < seg.size(); ++j) points_.insert(points_.end(), seg[j].data(), seg[j].data() + p);
    offset_.push_back(offset_.back() + static_cast<std::size_t>(k));
    if (!so3) continue;
    std::int32_t slot = -1;
    if (k <= kMaxKernelDegree) {
      q.clear();
      for (const Mat& R : seg) q.push_back(quat::from_rotation(R));
      double h[4 * kMaxKernelDegree];
      bool ok = true;
      for (int j = 0; ok && j < k; ++j) {
        const Q r = conj(q[j]) * q[j + 1];
        ok = so3k::half_log(r.w, r.x, r.y, r.z, true, h + 4 * j);
      }
      if (ok) {
        So3Degree& d = so3_[static_cast<std::size_t>(k)];
        slot = static_cast<std::int32_t>(d.half.size() / (4 * static_cast<std::size_t>(k)));
        for (int j = 0; j < k; ++j) d.ctrl.insert(d.ctrl.end(), {q[j].w, q[j].x, q[j].y, q[j].z});
        d.half.insert(d.half.end(), h, h + 4 * k);
      }
    }
    so3_slot_.push_back(slot);
  }
  if (manifold_->is<SpecialOrthogonal>()) son_ = detail::SoNBezierJets::make(rows_, points_, offset_);
}

Mat BezierSpline::control_point(std::size_t index) const {
  const std::size_t p = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
  return Eigen::Map<const Mat>(points_.data() + index * p, rows_, cols_);
}

std::vector<Mat> BezierSpline::control_points(int i) const {
  std::vector<Mat> c;
  for (std::size_t k = offset_[static_cast<std::size_t>(i)]; k <= offset_[static_cast<std::size_t>(i) + 1]; ++k)
    c.push_back(control_point(k));
  return c;
}

Mat BezierSpline::evaluate_generic(int i, double u) const { return de_casteljau(*manifold_, control_points(i), u); }

std::pair<int, double> BezierSpline::locate(double t, Side side) const {
  if (knots_.empty()) return knots::locate_uniform(t0_, dt_, segment_count(), t, side, "BezierSpline");
  return knots::locate_unit(knots_, t, side);
}

double BezierSpline::inverse_step(int i) const {
  return knots_.empty() ? 1.0 / dt_ : 1.0 / (knots_[static_cast<std::size_t>(i) + 1] - knots_[static_cast<std::size_t>(i)]);
}

double BezierSpline::knot(int i) const { return knots_.empty() ? t0_ + dt_ * i : knots_[static_cast<std::size_t>(i)]; }

double BezierSpline::t_end() const {
  return knots_.empty() ? t0_ + dt_ * static_cast<double>(segment_count()) : knots_.back();
}

Mat BezierSpline::evaluate(double t) const {
  Mat out(rows_, cols_);
  evaluate_batch(&t, 1, out.data());
  return out;
}

void BezierSpline::evaluate_batch(const double* ts, std::size_t m, double* out) const {
  batch(ts, m, 0, Side::Right, out, nullptr, nullptr);
}

void BezierSpline::jet_batch(const double* ts, std::size_t m, int order, Side side, double* value, double* velocity,
                             double* acceleration) const {
  batch(ts, m, order, side, value, velocity, acceleration);
}

void BezierSpline::batch(const double* ts, std::size_t m, int order, Side side, double* value, double* velocity,
                         double* acceleration) const {
  const std::size_t p = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
  // A point the fast path does not take: the generic de Casteljau (values)
  // or the Taylor2 jet.
  auto generic = [&](std::size_t k, int i, double u) {
    if (order == 0) {
      const Mat v = evaluate_generic(i, u);
      std::copy(v.data(), v.data() + p, value + k * p);
      return;
    }
    store_jet(jet(ts[k], side), k, order, value, velocity, acceleration);
  };
  // At a knot the value is the stored control point, exactly.
  auto knot_value = [&](std::size_t k, int i, double u) {
    const std::size_t c = u == 0.0 ? offset_[static_cast<std::size_t>(i)] : offset_[static_cast<std::size_t>(i) + 1];
    std::copy(points_.data() + c * p, points_.data() + (c + 1) * p, value + k * p);
  };
  if (so3_.empty()) {
    for (std::size_t k = 0; k < m; ++k) {
      const auto [i, u] = locate(ts[k], side);
      if (order == 0 && (u == 0.0 || u == 1.0)) {
        knot_value(k, i, u);
      } else if (order >= 1 && son_ &&
                 son_->jet(i, u, inverse_step(i), order, value + k * p, velocity + k * p,
                           order >= 2 ? acceleration + k * p : nullptr)) {
        if (u == 0.0 || u == 1.0) knot_value(k, i, u);
      } else {
        generic(k, i, u);
      }
    }
    return;
  }
  if (m == 1 && order == 0) {  // evaluate(t): no scratch allocation
    const auto [i, u] = locate(ts[0], side);
    const std::size_t si = static_cast<std::size_t>(i);
    if (u == 0.0 || u == 1.0) {
      knot_value(0, i, u);
      return;
    }
    unsigned char bad1 = 1;
    if (const std::int32_t slot = so3_slot_[si]; slot >= 0) {
      const std::size_t deg = static_cast<std::size_t>(degree(i));
      so3k::bezier(static_cast<int>(deg), so3_[deg].ctrl.data(), so3_[deg].half.data(), &slot, &u, 1, value, &bad1);
    }
    if (bad1) generic(0, i, u);
    return;
  }
  // SO(3): chunks of kChunk points, bucketed by segment degree, each bucket
  // through the kernel; end points copied (values) or through the kernel
  // with the stored value (jets); the rest generic.
  struct Bucket {
    std::vector<std::int32_t> slot;
    std::vector<double> u;
    std::vector<std::size_t> where;
  };
  std::vector<Bucket> bucket(so3_.size());
  std::vector<double> buf(27 * kChunk);  // values, velocities, accelerations
  double* bv = buf.data();
  double* bd = bv + 9 * kChunk;
  double* bdd = bd + 9 * kChunk;
  std::vector<unsigned char> bad(kChunk);
  for (std::size_t c0 = 0; c0 < m; c0 += kChunk) {
    const std::size_t c1 = std::min(m, c0 + kChunk);
    for (Bucket& b : bucket) b.slot.clear(), b.u.clear(), b.where.clear();
    for (std::size_t k = c0; k < c1; ++k) {
      const auto [i, u] = locate(ts[k], side);
      const std::size_t si = static_cast<std::size_t>(i);
      if (order == 0 && (u == 0.0 || u == 1.0)) {
        knot_value(k, i, u);
      } else if (so3_slot_[si] < 0) {
        generic(k, i, u);
      } else {
        Bucket& b = bucket[static_cast<std::size_t>(degree(i))];
        b.slot.push_back(so3_slot_[si]);
        b.u.push_back(u);
        b.where.push_back(k);
      }
    }
    for (std::size_t deg = 1; deg < bucket.size(); ++deg) {
      const Bucket& b = bucket[deg];
      if (b.where.empty()) continue;
      const std::size_t n = b.where.size();
      const int kd = static_cast<int>(deg);
      if (order == 0) {
        so3k::bezier(kd, so3_[deg].ctrl.data(), so3_[deg].half.data(), b.slot.data(), b.u.data(), n, bv, bad.data());
      } else {
        // Non-uniform knots: derivatives in u, scaled per point below.
        so3k::bezier_jets(kd, so3_[deg].ctrl.data(), so3_[deg].half.data(), b.slot.data(), b.u.data(),
                          knots_.empty() ? 1.0 / dt_ : 1.0, n, order, bv, bd, bdd, bad.data());
      }
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t k = b.where[j];
        if (bad[j]) {
          const auto [i, u] = locate(ts[k], side);
          generic(k, i, u);
          continue;
        }
        std::copy(bv + 9 * j, bv + 9 * (j + 1), value + 9 * k);
        if (order >= 1) std::copy(bd + 9 * j, bd + 9 * (j + 1), velocity + 9 * k);
        if (order >= 2) std::copy(bdd + 9 * j, bdd + 9 * (j + 1), acceleration + 9 * k);
        if (order >= 1 && !knots_.empty()) {
          // u = (t - t_i) / h_i is affine in t: d/dt = (1/h_i) d/du, and the
          // covariant acceleration takes the square.
          const double s = inverse_step(locate(ts[k], side).first);
          for (int e = 0; e < 9; ++e) velocity[9 * k + static_cast<std::size_t>(e)] *= s;
          if (order >= 2)
            for (int e = 0; e < 9; ++e) acceleration[9 * k + static_cast<std::size_t>(e)] *= s * s;
        }
        if (order >= 1 && (b.u[j] == 0.0 || b.u[j] == 1.0)) {
          const auto [i, u] = locate(ts[k], side);
          knot_value(k, i, u);
        }
      }
    }
  }
}

MatT2 to_taylor2(const Mat& m) {
  MatT2 out(m.rows(), m.cols());
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) out(i, j) = Taylor2(m(i, j));
  return out;
}

Mat taylor2_part(const MatT2& m, int order) {
  Mat out(m.rows(), m.cols());
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      out(i, j) = order == 0 ? m(i, j).v : order == 1 ? m(i, j).d : m(i, j).dd;
  return out;
}

namespace {
/// Normal coordinates at the value: xi(s) = Log_c(gamma(t+s)), c = gamma(t).
CurveJet jet_from_taylor2(const Manifold& M, const MatT2& g) {
  const Mat c = taylor2_part(g, 0);
  const MatT2 xi = M.log(to_taylor2(c), g);
  return {c, taylor2_part(xi, 1), taylor2_part(xi, 2)};
}
}  // namespace

Mat Taylor2Curve::evaluate(double t) const { return taylor2_part(evaluate_t2(Taylor2(t), Side::Right), 0); }

CurveJet Taylor2Curve::jet(double t, Side side) const {
  return jet_from_taylor2(manifold(), evaluate_t2(Taylor2::variable(t), side));
}

CurveJet BezierSpline::jet(double t, Side side) const {
  const auto [i, u] = locate(t, side);
  std::vector<MatT2> ctrl;
  for (const Mat& c : control_points(i)) ctrl.push_back(to_taylor2(c));
  // u(s) = u + s / h_i: derivatives in t, not in the local parameter.
  const Taylor2 us(u, inverse_step(i), 0.0);
  return jet_from_taylor2(*manifold_, de_casteljau(*manifold_, ctrl, us));
}

std::vector<double> BezierSpline::breakpoints() const {
  std::vector<double> b;
  for (int i = 0; i <= segment_count(); ++i) b.push_back(knot(i));
  return b;
}

std::vector<int> BezierSpline::piece_degrees() const {
  std::vector<int> d;
  for (int i = 0; i < segment_count(); ++i) d.push_back(degree(i));
  return d;
}

}  // namespace riembez
