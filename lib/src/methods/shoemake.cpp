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
// Continuity: C1 at the keys, because b_n is the reflection of a_n through
// q_n: in the uniform parameter u the incoming velocity
// -3 Log_{q_n}(slerp(q_n, b_n, 1/3)) = -Log_{q_n}(b_n) equals the outgoing
// 3 Log_{q_n}(slerp(q_n, a_n, 1/3)) = Log_{q_n}(a_n) (end velocities of
// REFERENCES.md, "Geodesic de Casteljau"). Not C2: nothing ties the second
// derivatives (tests assert a non-zero jump).
//
// Non-uniform times (segment n on [t_n, t_{n+1}], u = (t - t_n)/h_n,
// H = h_{n-1} + h_n): the three-point (Bessel) tangent, built with the same
// two operations. On irregular knots the chord tangent of Catmull-Rom,
// (x_{n+1} - x_{n-1})/H, is only first-order accurate; the derivative at t_n
// of the parabola through the three keys,
//   m = [(h_{n-1}/h_n)(x_{n+1} - x_n) + (h_n/h_{n-1})(x_n - x_{n-1})] / H,
// is second order (exact on quadratic data). On S^3, with D =
// Double(q_{n-1}, q_n) (Log_{q_n} D = -Log_{q_n} q_{n-1}):
//   P+ = slerp(q_n, q_{n+1}, h_{n-1}/h_n),   P- = slerp(q_n, D, h_n/h_{n-1})
// (slerp beyond fraction 1 goes on along the geodesic), a_n = Bisect(P-, P+),
// b_n = Double(a_n, q_n), and the inner control points
//   a_n' = slerp(q_n, a_n, (2/3) h_n/H),   b_n' = slerp(q_n, b_n, (2/3) h_{n-1}/H).
// On a great circle a_n = x_n + m H/2, so a_n' = x_n + h_n m/3 and
// b_n' = x_n - h_{n-1} m/3: the Hermite cubic with tangent m in t (tests:
// flat reduction, and the exact tangent on quadratic data). Exactly C1 in
// physical time on SO(3): the outgoing velocity 3 Log_{q_n}(a_n')/h_n =
// 2 Log_{q_n}(a_n)/H equals the incoming -3 Log_{q_n}(b_n')/h_{n-1} =
// -2 Log_{q_n}(b_n)/H because Log_{q_n} b_n = -Log_{q_n} a_n. On equal steps
// P+ = q_{n+1}, P- = D and both fractions are 1/3: the uniform curve above,
// which a key with equal steps on both sides takes as printed, bit for bit.
//
// Bisect takes the midpoint of the short arc between P- and P+. For a step
// ratio far from 1 the two can be more than pi apart along their arc
// (P+ = q_n exp((h_{n-1}/h_n) L+) reaches far out behind a long step), and
// the short arc's midpoint is then -a_n: the sign is taken nearer the flat
// midpoint q_n exp(((h_{n-1}/h_n) L+ - (h_n/h_{n-1}) L-)/2), L+- =
// Log_{q_n} q_{n+-1} (the same point as Bisect's whenever P- and P+ are less
// than pi apart, e.g. on equal steps; the curve is C1 with either sign). A
// midpoint a full half turn of S^3 from q_n or beyond is out of slerp's
// reach (its principal log); the method notes such keys.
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
//    chord velocities Log_{q_0}(q_1)/h_0 and -Log_{q_N}(q_{N-1})/h_{N-1},
//    Catmull-Rom's linear-extrapolation end condition x_{-1} = 2 x_0 - x_1 in
//    flat space. On non-uniform times the ends need no step: the phantom is
//    reflected in time as well (t_{-1} = t_0 - h_0), and the three-point rule
//    with h_{-1} = h_0 is the uniform one, giving the same a_0 = q_1 and
//    fraction 1/3 (a phantom at any other time would bend the end tangent
//    off the chord, since x_0 - x_{-1} = x_1 - x_0 whatever its time).
//  - The curve is evaluated in quaternions (Shoemake's algorithm, cheap),
//    as a Taylor2Curve for exact jets; batches of points and of jets go
//    through the SO(3) kernel's unflipped slerp de Casteljau, which is held
//    to those (on non-uniform knots its derivatives in u are scaled per
//    point, QuaternionKernelCurve).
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
           "along, slerp de Casteljau; on non-uniform times the three-point (Bessel) tangent; C1 in physical time; "
           "ends by reflected phantom keys; SO(3) only";
  }
  int min_N() const override { return 1; }
  void check_manifold(const Manifold& M) const override { so3::require_so3(M, name()); }
  bool nonuniform_times() const override { return true; }

 protected:
  Solution build(const InterpolationProblem& p) const override {
    std::vector<int> half_turns;
    const auto segments = so3::shoemake_control_quaternions(p.points, p.nonuniform_steps(), &half_turns);
    Solution s;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      s.control_points.emplace_back("a" + std::to_string(i), quat::to_rotation(segments[i][1]));
      s.control_points.emplace_back("b" + std::to_string(i + 1), quat::to_rotation(segments[i][2]));
    }
    s.curve = std::make_shared<ShoemakeCurve>(p.t0, p.dt, p.times, segments);
    if (p.uniform_times()) {
      s.notes.push_back(
          "control points a_i, b_{i+1} of segment i are slerp(q_i, a_i, 1/3) and slerp(q_{i+1}, b_{i+1}, 1/3)");
    } else {
      s.notes.push_back(
          "non-uniform times: a_n = Bisect(slerp(q_n, Double(q_{n-1}, q_n), h_n/h_{n-1}), slerp(q_n, q_{n+1}, "
          "h_{n-1}/h_n)), the three-point (Bessel) tangent; control points slerp(q_n, a_n, 2 h_n/(3 H)) and "
          "slerp(q_n, b_n, 2 h_{n-1}/(3 H)), H = h_{n-1} + h_n");
      for (int n : half_turns)
        s.notes.push_back("the three-point midpoint a_" + std::to_string(n) +
                          " lies past a half turn of S^3 from q_" + std::to_string(n) +
                          " (a long step beside a short one that turns far): the tangent there is not the "
                          "three-point one; the curve is still C1");
    }
    s.notes.push_back("ends: phantom keys by reflection, a_0 = q_1 and b_N = q_{N-1} (end velocity = end chord)");
    s.notes.push_back("C1 at the keys, not C2");
    return s;
  }
};

}  // namespace

namespace so3 {

std::vector<std::vector<Quaternion<double>>> shoemake_control_quaternions(const std::vector<Mat>& rotations,
                                                                           const std::vector<double>& steps,
                                                                           std::vector<int>* half_turn_keys) {
  const int N = static_cast<int>(rotations.size()) - 1;
  if (N < 1) throw MethodError("shoemake needs at least 2 rotations");
  if (!steps.empty() && static_cast<int>(steps.size()) != N) throw MethodError("shoemake: need one step per segment");
  if (half_turn_keys) half_turn_keys->clear();
  const std::vector<Quaternion<double>> q = quat::aligned_quaternions(rotations);
  // a_n for n = 0..N-1 (outgoing) and b_n for n = 1..N (incoming), and the
  // fractions of the way to them of the inner control points.
  const double third = 1.0 / 3.0;
  std::vector<Quaternion<double>> a(N + 1), b(N + 1);
  std::vector<double> fa(N + 1, third), fb(N + 1, third);
  a[0] = q[1];      // phantom q_{-1} = Double(q_1, q_0): Double(q_{-1}, q_0) = q_1
  b[N] = q[N - 1];  // phantom q_{N+1} = Double(q_{N-1}, q_N), likewise
  for (int n = 1; n <= N - 1; ++n) {
    try {
      if (steps.empty() || steps[n - 1] == steps[n]) {
        // Equal steps: Shoemake's construction as printed (bit for bit).
        a[n] = quat::bisect(quat::double_q(q[n - 1], q[n]), q[n + 1]);
      } else {
        // The three-point tangent (file comment): P+ and P- are q_{n+1} and
        // Double(q_{n-1}, q_n) moved along their geodesics from q_n to where
        // each chord's rate, held for the other step, ends.
        const double hl = steps[n - 1], hr = steps[n], H = hl + hr;
        const Quaternion<double> Pp = quat::slerp(q[n], q[n + 1], hl / hr);
        const Quaternion<double> Pm = quat::slerp(q[n], quat::double_q(q[n - 1], q[n]), hr / hl);
        a[n] = quat::bisect(Pm, Pp);
        // (P- + P+)/|P- + P+| is the midpoint of the short arc between them;
        // the midpoint meant is the one along the arc through q_n, which for
        // a step ratio far from 1 can be more than a quarter turn of S^3 from
        // each: take the sign nearer the flat midpoint q_n exp(l),
        // l = (hl/hr L+ - hr/hl L-)/2 (the same point whenever P- and P+
        // are less than pi apart along their arc, as on equal steps).
        const quat::Vec3<double> lp = quat::log_unit(Quaternion<double>(conj(q[n]) * q[n + 1]));
        const quat::Vec3<double> lm = quat::log_unit(Quaternion<double>(conj(q[n]) * q[n - 1]));
        const quat::Vec3<double> l = 0.5 * ((hl / hr) * lp - (hr / hl) * lm);
        if (quat::dot(a[n], q[n] * quat::exp_pure(l)) < 0.0) a[n] = -a[n];
        // slerp(q_n, a_n, .) follows the principal log of q_n* a_n, an S^3
        // angle of at most pi: a midpoint farther out is not represented.
        if (half_turn_keys && l.norm() >= so::kPi) half_turn_keys->push_back(n);
        fa[n] = 2.0 * hr / (3.0 * H);
        fb[n] = 2.0 * hl / (3.0 * H);
      }
    } catch (const MethodError& e) {
      std::ostringstream os;
      os << "shoemake: at key " << n << ": " << e.what();
      throw MethodError(os.str());
    }
    b[n] = quat::double_q(a[n], q[n]);
  }
  std::vector<std::vector<Quaternion<double>>> seg(N);
  for (int i = 0; i < N; ++i)
    seg[i] = {q[i], quat::slerp(q[i], a[i], fa[i]), quat::slerp(q[i + 1], b[i + 1], fb[i + 1]), q[i + 1]};
  return seg;
}

}  // namespace so3

std::unique_ptr<Method> make_shoemake() { return std::make_unique<Shoemake>(); }

}  // namespace riembez
