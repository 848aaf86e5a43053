// squad: spherical quadrangle interpolation of Shoemake, "Quaternion calculus
// and fast animation", SIGGRAPH 1987 course notes; SO(3) only.
//
// On [t_i, t_{i+1}], u = (t - t_i)/h_i (h_i = dt on uniform knots),
//   Squad(u) = Slerp( Slerp(q_i, q_{i+1}, u), Slerp(s_i, s_{i+1}, u), 2u(1-u) ),
//   s_i = q_i exp(e_i),   e_i = -( log(q_i* q_{i+1}) + log(q_i* q_{i-1}) ) / 4
// on uniform knots. (quaternion log = half the rotation vector.) This is
// Boehm's quadrangle blend of lerps made spherical; in flat space it is
// lerp(lerp(x_i, x_{i+1}, u), lerp(s_i, s_{i+1}, u), 2u(1-u)) with
// s_i = x_i - (x_{i+1} - 2 x_i + x_{i-1})/4 (tests: flat-case reduction).
//
// Continuity: C1 at the keys. At u = 0 the outer weight 2u(1-u) vanishes with
// slope 2, so the body velocity in u is log(q_i* q_{i+1}) + 2 log(q_i* s_i)
// = L+ + 2 e_i with L+- = log(q_i* q_{i+-1}); at u = 1 of the previous
// segment it is -L- - 2 e_i. These are exact on S^3 (log(q_i* s_i) = e_i
// while |e_i| < pi; here |e_i| < pi/4), and depend on s_i alone of the inner
// points. (Shoemake's own argument is known to be incomplete; Kim, Kim &
// Shin 1995 and Dam, Koch & Lillholm 1998 give correct derivations.) Not C2:
// the second derivatives at the keys differ (tests assert it).
//
// Non-uniform times: in physical time the two velocities are
// (L+ + 2 e_i)/h_i and (-L- - 2 e_i)/h_{i-1}; they agree for exactly one e_i,
//   e_i = -(h_i L- + h_{i-1} L+) / (2 H),   H = h_{i-1} + h_i,
// (uniform: -(L+ + L-)/4, the formula above), and the common velocity is
// then (L+ - L-)/H, the chord tangent (in flat space (x_{i+1} - x_{i-1})/H).
// With one inner point per key that tangent is forced: Squad's key velocity
// depends on s_i only through e_i, and C1 fixes e_i. This is why the
// "non-uniform squad" formulas of quaternion libraries disagree: scaling the
// tangents (or the e_i) by step ratios chosen otherwise gives another e_i,
// and then the two sides of a key do not match in t; this one is the unique
// C1 one. A
// more accurate tangent (shoemake's three-point one) would need a second
// inner point per key, i.e. another construction. Keys with equal steps on
// both sides take the uniform formula as printed, bit for bit.
//
// Choices made here:
//  - Signs: keys aligned so that q_{k-1}.q_k > 0 (align_signs); the logs
//    log(q_i* q_{i+-1}) are then principal (w > 0), i.e. s_i is built from
//    the principal SO(3) logs, s_i = R_i exp(-(log(R_i^T R_{i+1}) +
//    log(R_i^T R_{i-1}))/4) as a rotation. Slerps are Shoemake's, unflipped.
//  - Ends: s_0 = q_0 and s_N = q_N. This is what the phantom keys by
//    geodesic reflection (q_{-1} = q_0 (q_0* q_1)*) give: their logs cancel.
//    The end velocities are then the end chords log(q_0* q_1)/h_0 and
//    -log(q_N* q_{N-1})/h_{N-1}. On non-uniform times the ends need no
//    step: with the phantom reflected in time too (h_{-1} = h_0) the formula
//    for e_0 gives 0 again.
//  - Batches go through the SO(3) kernel (squad_jets); on non-uniform knots
//    its derivatives in u are scaled per point (QuaternionKernelCurve).
#include <memory>

#include "riembez/core/error.hpp"
#include "riembez/geometry/so3_kernels.hpp"
#include "riembez/methods/so3_methods.hpp"

namespace riembez {
namespace {

using quat::Quaternion;

class SquadCurve : public so3::QuaternionKernelCurve {
 public:
  /// Knots t0 + i dt, or `times` when given (QuaternionKernelCurve::set_knots).
  SquadCurve(double t0, double dt, const std::vector<double>& times, std::vector<Quaternion<double>> q,
             std::vector<Quaternion<double>> s)
      : manifold_(make_special_orthogonal(3)), q_(std::move(q)), s_(std::move(s)) {
    set_knots(t0, dt, q_.size() - 1, times);
    // The batch kernel's data: per segment q_i, s_i and the half logs of the
    // unflipped slerps q_i -> q_{i+1}, s_i -> s_{i+1} (a segment with an S^3
    // angle beyond pi/2 there keeps the scalar path).
    for (std::size_t i = 0; i + 1 < q_.size(); ++i) {
      double h[8];
      const Quaternion<double> rq = conj(q_[i]) * q_[i + 1], rs = conj(s_[i]) * s_[i + 1];
      const bool ok = so3k::half_log(rq.w, rq.x, rq.y, rq.z, false, h) &&
                      so3k::half_log(rs.w, rs.x, rs.y, rs.z, false, h + 4);
      slot_.push_back(ok ? static_cast<std::int32_t>(half_.size() / 8) : -1);
      if (!ok) continue;
      ctrl_.insert(ctrl_.end(), {q_[i].w, q_[i].x, q_[i].y, q_[i].z, s_[i].w, s_[i].x, s_[i].y, s_[i].z});
      half_.insert(half_.end(), h, h + 8);
    }
  }
  const Manifold& manifold() const override { return *manifold_; }

  Mat evaluate(double t) const override {
    const auto [i, tau] = knots::locate_piece(knots_, t, Side::Right);
    return quat::to_rotation(squad(q_[i], q_[i + 1], s_[i], s_[i + 1], tau / step(static_cast<std::size_t>(i))));
  }

 protected:
  std::size_t kernel(const std::int32_t* seg, const double* u, std::size_t n, double dudt, int order,
                     double* value, double* velocity, double* acceleration, unsigned char* bad) const override {
    return so3k::squad_jets(ctrl_.data(), half_.data(), seg, u, dudt, n, order, value, velocity, acceleration, bad);
  }
  MatT2 evaluate_t2(const Taylor2& t, Side side) const override {
    const int i = knots::locate_piece(knots_, t.v, side).first;
    // u(t) = (t - t_i)/h_i: the derivatives are in t, not in u.
    const Taylor2 u = (t - Taylor2(knots_[i])) * Taylor2(1.0 / step(static_cast<std::size_t>(i)));
    return quat::to_rotation(squad(q_[i].cast<Taylor2>(), q_[i + 1].cast<Taylor2>(), s_[i].cast<Taylor2>(),
                                   s_[i + 1].cast<Taylor2>(), u));
  }

 private:
  template <typename S>
  static Quaternion<S> squad(const Quaternion<S>& q0, const Quaternion<S>& q1, const Quaternion<S>& s0,
                             const Quaternion<S>& s1, const S& u) {
    return quat::slerp(quat::slerp(q0, q1, u), quat::slerp(s0, s1, u), S(S(2.0) * u * (S(1.0) - u)));
  }

  ManifoldPtr manifold_;
  std::vector<Quaternion<double>> q_, s_;
};

class Squad : public Method {
 public:
  std::string name() const override { return "squad"; }
  std::string description() const override {
    return "Shoemake 1987 Squad: Slerp(Slerp(q_i, q_i+1, u), Slerp(s_i, s_i+1, u), 2u(1-u)); non-uniform times: "
           "the inner points that make it C1 in physical time (chord tangent); C1; s_0 = q_0, s_N = q_N; SO(3) only";
  }
  int min_N() const override { return 1; }
  void check_manifold(const Manifold& M) const override { so3::require_so3(M, name()); }
  bool nonuniform_times() const override { return true; }

 protected:
  Solution build(const InterpolationProblem& p) const override {
    std::vector<Quaternion<double>> q = quat::aligned_quaternions(p.points);
    std::vector<Quaternion<double>> s = so3::squad_inner_quaternions(q, p.nonuniform_steps());
    Solution sol;
    for (std::size_t i = 0; i < s.size(); ++i)
      sol.control_points.emplace_back("s" + std::to_string(i), quat::to_rotation(s[i]));
    sol.curve = std::make_shared<SquadCurve>(p.t0, p.dt, p.times, std::move(q), std::move(s));
    if (!p.uniform_times())
      sol.notes.push_back(
          "non-uniform times: s_i = q_i exp(-(h_i L- + h_{i-1} L+)/(2 (h_{i-1} + h_i))), the only inner point that "
          "makes Squad C1 in physical time; its key velocity is the chord (L+ - L-)/(h_{i-1} + h_i)");
    sol.notes.push_back("ends: s_0 = q_0 and s_N = q_N (phantom keys by reflection); end velocity = end chord");
    sol.notes.push_back("C1 at the keys, not C2");
    return sol;
  }
};

}  // namespace

namespace so3 {

std::vector<Quaternion<double>> squad_inner_quaternions(const std::vector<Quaternion<double>>& q,
                                                        const std::vector<double>& steps) {
  const std::size_t n = q.size();
  if (n < 2) throw MethodError("squad needs at least 2 rotations");
  if (!steps.empty() && steps.size() + 1 != n) throw MethodError("squad: need one step per segment");
  std::vector<Quaternion<double>> s(n);
  s.front() = q.front();
  s.back() = q.back();
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const quat::Vec3<double> lp = quat::log_unit(Quaternion<double>(conj(q[i]) * q[i + 1]));
    const quat::Vec3<double> lm = quat::log_unit(Quaternion<double>(conj(q[i]) * q[i - 1]));
    if (steps.empty() || steps[i - 1] == steps[i]) {
      s[i] = q[i] * quat::exp_pure(quat::Vec3<double>(-0.25 * (lp + lm)));  // equal steps: Shoemake's, bit for bit
    } else {
      // e_i = -(h_i L- + h_{i-1} L+) / (2 H): the velocities (L+ + 2 e)/h_i
      // and (-L- - 2 e)/h_{i-1} on either side agree (file comment).
      const double hl = steps[i - 1], hr = steps[i], H2 = 2.0 * (hl + hr);
      s[i] = q[i] * quat::exp_pure(quat::Vec3<double>(-((hr / H2) * lm + (hl / H2) * lp)));
    }
  }
  return s;
}

}  // namespace so3

std::unique_ptr<Method> make_squad() { return std::make_unique<Squad>(); }

}  // namespace riembez
