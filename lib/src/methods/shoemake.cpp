// shoemake: the quaternion slerp-Bezier of Shoemake, "Animating rotation
// with quaternion curves", SIGGRAPH 1985, SO(3) only.
//
// Construction (Shoemake 1985, section on Bezier curves; REFERENCES.md):
// with Double(p, q) = 2 (p.q) q - p (reflect p through q) and
// Bisect(p, q) = (p + q)/|p + q| (arc midpoint),
//   a_n = Bisect(Double(q_{n-1}, q_n), q_{n+1}),   b_n = Double(a_n, q_n),
// and the cubic on [t_n, t_{n+1}] has control quaternions
//   q_n,  slerp(q_n, a_n, 1/3),  slerp(q_{n+1}, b_{n+1}, 1/3),  q_{n+1},
// evaluated by slerp de Casteljau (three levels). a_n is the tangent
// direction of the Catmull-Rom rule "parallel to q_{n+1} - q_{n-1}": on a
// great circle Double and Bisect are 2x_n - x_{n-1} and (x + y)/2 in the arc
// coordinate, so the inner points are x_n +- (x_{n+1} - x_{n-1})/6, the
// Euclidean Catmull-Rom Bezier (tests: flat-case reduction).
//
// Continuity: C1 at the keys (in units of the uniform parameter u), because
// b_n is the reflection of a_n through q_n: the incoming velocity
// -3 Log_{q_n}(slerp(q_n, b_n, 1/3)) = -Log_{q_n}(b_n) equals the outgoing
// 3 Log_{q_n}(slerp(q_n, a_n, 1/3)) = Log_{q_n}(a_n) (end velocities of
// REFERENCES.md, "Geodesic de Casteljau"). Not C2: nothing ties the second
// derivatives (tests assert a non-zero jump).
//
// Choices made here (not fixed by the paper):
//  - Signs: the keys are flipped so that q_{k-1}.q_k > 0 (align_signs). Then
//    every slerp between keys is the short arc, i.e. the principal SO(3)
//    geodesic, and the curve is the SO(3) geodesic-de-Casteljau Bezier of
//    the control rotations whenever all de Casteljau pairs stay within S^3
//    angle pi/2 (tests: equality with BezierSpline). Double and Bisect are
//    applied to the aligned keys as printed, without further flips.
//  - Ends: phantom keys by geodesic reflection, q_{-1} = Double(q_1, q_0) and
//    q_{N+1} = Double(q_{N-1}, q_N). Then a_0 = Bisect(q_1, q_1) = q_1 and
//    b_N = q_{N-1} exactly: the first and last inner control points are a
//    third of the way along the end chords, and the end velocities are the
//    chord velocities Log_{q_0}(q_1)/dt, Catmull-Rom's linear-extrapolation
//    end condition x_{-1} = 2 x_0 - x_1 in flat space.
//  - The curve is evaluated in quaternions (Shoemake's algorithm, cheap),
//    as a Taylor2Curve for exact jets; batches of points and of jets go
//    through the SO(3) kernel's unflipped slerp de Casteljau, which is held
//    to those.
#include <memory>
#include <sstream>

#include "riembez/core/error.hpp"
#include "riembez/geometry/so3_kernels.hpp"
#include "riembez/methods/so3_methods.hpp"

namespace riembez {
namespace {

using quat::Quaternion;

class ShoemakeCurve : public so3::QuaternionKernelCurve {
 public:
  /// Knots t0 + i dt, or `times` when given (QuaternionKernelCurve::set_knots).
  ShoemakeCurve(double t0, double dt, const std::vector<double>& times,
                std::vector<std::vector<Quaternion<double>>> segments)
      : manifold_(make_special_orthogonal(3)), segments_(std::move(segments)) {
    set_knots(t0, dt, segments_.size(), times);
    // The batch kernel's data: per segment its first three control
    // quaternions and the half logs of the unflipped slerps between them
    // (a segment with an S^3 angle beyond pi/2 there keeps the scalar path).
    for (const auto& seg : segments_) {
      double h[12];
      bool ok = true;
      for (int j = 0; ok && j < 3; ++j) {
        const Quaternion<double> r = conj(seg[j]) * seg[j + 1];
        ok = so3k::half_log(r.w, r.x, r.y, r.z, false, h + 4 * j);
      }
      slot_.push_back(ok ? static_cast<std::int32_t>(half_.size() / 12) : -1);
      if (!ok) continue;
      for (int j = 0; j < 3; ++j) ctrl_.insert(ctrl_.end(), {seg[j].w, seg[j].x, seg[j].y, seg[j].z});
      half_.insert(half_.end(), h, h + 12);
    }
  }
  const Manifold& manifold() const override { return *manifold_; }

  Mat evaluate(double t) const override {
    const auto [i, tau] = knots::locate_piece(knots_, t, Side::Right);
    return quat::to_rotation(quat::de_casteljau(segments_[i], tau / step(static_cast<std::size_t>(i))));
  }

 protected:
  std::size_t kernel(const std::int32_t* seg, const double* u, std::size_t n, double dudt, int order,
                     double* value, double* velocity, double* acceleration, unsigned char* bad) const override {
    return so3k::slerp_bezier_jets(3, ctrl_.data(), half_.data(), seg, u, dudt, n, order, value, velocity,
                                   acceleration, bad);
  }
  MatT2 evaluate_t2(const Taylor2& t, Side side) const override {
    const int i = knots::locate_piece(knots_, t.v, side).first;
    // u(t) = (t - t_i)/h_i: the derivatives are in t, not in u.
    const Taylor2 u = (t - Taylor2(knots_[i])) * Taylor2(1.0 / step(static_cast<std::size_t>(i)));
    std::vector<Quaternion<Taylor2>> ctrl;
    for (const auto& c : segments_[i]) ctrl.push_back(c.cast<Taylor2>());
    return quat::to_rotation(quat::de_casteljau(ctrl, u));
  }

 private:
  ManifoldPtr manifold_;
  std::vector<std::vector<Quaternion<double>>> segments_;
};

class Shoemake : public Method {
 public:
  std::string name() const override { return "shoemake"; }
  std::string description() const override {
    return "Shoemake 1985 quaternion slerp-Bezier: Bisect/Double (Catmull-Rom) control points a third of the way "
           "along, slerp de Casteljau; C1; ends by reflected phantom keys; SO(3) only";
  }
  int min_N() const override { return 1; }
  void check_manifold(const Manifold& M) const override { so3::require_so3(M, name()); }

 protected:
  Solution build(const InterpolationProblem& p) const override {
    const auto segments = so3::shoemake_control_quaternions(p.points);
    Solution s;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      s.control_points.emplace_back("a" + std::to_string(i), quat::to_rotation(segments[i][1]));
      s.control_points.emplace_back("b" + std::to_string(i + 1), quat::to_rotation(segments[i][2]));
    }
    s.curve = std::make_shared<ShoemakeCurve>(p.t0, p.dt, p.times, segments);
    s.notes.push_back(
        "control points a_i, b_{i+1} of segment i are slerp(q_i, a_i, 1/3) and slerp(q_{i+1}, b_{i+1}, 1/3)");
    s.notes.push_back("ends: phantom keys by reflection, a_0 = q_1 and b_N = q_{N-1} (end velocity = end chord)");
    s.notes.push_back("C1 at the keys, not C2");
    return s;
  }
};

}  // namespace

namespace so3 {

std::vector<std::vector<Quaternion<double>>> shoemake_control_quaternions(const std::vector<Mat>& rotations) {
  const int N = static_cast<int>(rotations.size()) - 1;
  if (N < 1) throw MethodError("shoemake needs at least 2 rotations");
  const std::vector<Quaternion<double>> q = quat::aligned_quaternions(rotations);
  // a_n for n = 0..N-1 (outgoing) and b_n for n = 1..N (incoming).
  std::vector<Quaternion<double>> a(N + 1), b(N + 1);
  a[0] = q[1];      // phantom q_{-1} = Double(q_1, q_0): Double(q_{-1}, q_0) = q_1
  b[N] = q[N - 1];  // phantom q_{N+1} = Double(q_{N-1}, q_N), likewise
  for (int n = 1; n <= N - 1; ++n) {
    try {
      a[n] = quat::bisect(quat::double_q(q[n - 1], q[n]), q[n + 1]);
    } catch (const MethodError& e) {
      std::ostringstream os;
      os << "shoemake: at key " << n << ": " << e.what();
      throw MethodError(os.str());
    }
    b[n] = quat::double_q(a[n], q[n]);
  }
  const double third = 1.0 / 3.0;
  std::vector<std::vector<Quaternion<double>>> seg(N);
  for (int i = 0; i < N; ++i)
    seg[i] = {q[i], quat::slerp(q[i], a[i], third), quat::slerp(q[i + 1], b[i + 1], third), q[i + 1]};
  return seg;
}

}  // namespace so3

std::unique_ptr<Method> make_shoemake() { return std::make_unique<Shoemake>(); }

}  // namespace riembez
