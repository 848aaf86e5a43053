// The SO(3)-only methods: shoemake, squad, rotation-spline (so3_methods.hpp).
//  - quaternion helpers: matrix round trips (all Shepperd branches, angle pi),
//    log/exp, slerp, sign alignment and its cut-locus error;
//  - every method interpolates to 1e-12 and is C1 at the keys to 1e-9;
//    continuity class stated and checked: shoemake and squad have a non-zero
//    C2 jump on random data, rotation-spline is C2 to 1e-8 relative (after
//    its fixed point converged; scipy's 10-solve cap is shown to fall short
//    on Haar-random data);
//  - flat-case reductions (rotations about one fixed axis) to the Euclidean
//    formulas on the angles: Catmull-Rom Bezier, quadrangle blend of lerps,
//    clamped cubic spline with chord end slopes; values AND exact jets;
//  - non-uniform times: the same reductions in physical time (shoemake's
//    three-point tangent, squad's C1 inner points), also past the step
//    ratio where a plain Bisect would pick the wrong midpoint; shoemake's
//    tangent is exact on quadratic angles, squad's is the chord;
//  - shoemake equals the SO(3) geodesic de Casteljau Bezier of its control
//    rotations (uniform and non-uniform knots); squad equals its
//    rotation-matrix formula;
//  - n != 3 (and R^3) is a MethodError naming the method and the manifold.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>

#include "riembez/core/error.hpp"
#include "riembez/curves/bezier.hpp"
#include "riembez/geometry/special_orthogonal.hpp"
#include "riembez/methods/so3_methods.hpp"
#include "riembez/metrics/metrics.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

using quat::Quaternion;
using Vec3 = Eigen::Vector3d;

const ManifoldPtr& so3m() {
  static const ManifoldPtr M = make_special_orthogonal(3);
  return M;
}

Mat rotation(const Vec3& rotvec) { return so::exp_skew(Mat(so::hat3(rotvec(0), rotvec(1), rotvec(2)))); }

Vec3 random_unit(Rng& rng) {
  Vec3 v(rng.normal(), rng.normal(), rng.normal());
  return v / v.norm();
}

/// R_{k+1} = R_k exp(hat(a_k n_k)), a_k uniform in [0, max_angle], n_k uniform.
std::vector<Mat> random_steps(int N, double max_angle, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Mat> R{so3m()->random_point(rng)};
  for (int k = 0; k < N; ++k) {
    const double a = max_angle * rng.uniform();
    R.push_back(R.back() * rotation(a * random_unit(rng)));
  }
  return R;
}

/// Strictly increasing times with gaps uniform in [0.2, 1.7].
std::vector<double> random_times(int N, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> t{-0.3};
  for (int k = 0; k < N; ++k) t.push_back(t.back() + 0.2 + 1.5 * rng.uniform());
  return t;
}

InterpolationProblem so3_problem(std::vector<Mat> points, double t0 = 0.5, double dt = 0.7) {
  InterpolationProblem p;
  p.manifold = so3m();
  p.points = std::move(points);
  p.t0 = t0;
  p.dt = dt;
  return p;
}

using Factory = std::function<std::unique_ptr<Method>()>;
struct Named {
  std::string name;
  Factory make;
};
const std::vector<Named>& all_methods() {
  static const std::vector<Named> m = {
      {"shoemake", make_shoemake}, {"squad", make_squad}, {"rotation-spline", make_rotation_spline}};
  return m;
}

double max_velocity_jump(const Curve& c) {
  double m = 0.0;
  for (const KnotDefect& k : knot_defects(c)) m = std::max(m, k.velocity_jump);
  return m;
}
/// Max acceleration jump over the interior knots, and the mean acceleration
/// norm there (the scale of the relative C2 defect).
std::pair<double, double> acceleration_jump(const Curve& c) {
  double m = 0.0, mean = 0.0;
  const std::vector<KnotDefect> d = knot_defects(c);
  for (const KnotDefect& k : d) {
    m = std::max(m, k.acceleration_jump);
    mean += 0.5 * (k.acceleration_left + k.acceleration_right);
  }
  return {m, mean / static_cast<double>(d.size())};
}

// ------------------------------------------------------------ quaternions -

TEST(Quaternion, MatrixRoundTripOnEveryShepperdBranchAndAtPi) {
  Rng rng(7);
  std::vector<Mat> Rs;
  for (int k = 0; k < 200; ++k) Rs.push_back(so3m()->random_point(rng));
  // Angle pi about each axis and a generic one (w = 0: branches x, y, z), and
  // near-identity rotations (branch w).
  for (const Vec3& a : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(Vec3(1, 2, -2) / 3.0)}) {
    Rs.push_back(rotation(so::kPi * a));
    Rs.push_back(rotation((so::kPi - 1e-8) * a));
    Rs.push_back(rotation(1e-12 * a));
  }
  for (const Mat& R : Rs) {
    const Quaternion<double> q = quat::from_rotation(R);
    EXPECT_GE(q.w, 0.0);
    EXPECT_NEAR(quat::dot(q, q), 1.0, 1e-15);
    EXPECT_MAT_NEAR(quat::to_rotation(q), R, 2e-15);
  }
  // Products: to_rotation(p q) = R_p R_q.
  const Quaternion<double> p = quat::from_rotation(Rs[0]), q = quat::from_rotation(Rs[1]);
  EXPECT_MAT_NEAR(quat::to_rotation(Quaternion<double>(p * q)), Rs[0] * Rs[1], 1e-14);
  EXPECT_MAT_NEAR(quat::to_rotation(Quaternion<double>(conj(p) * q)), Rs[0].transpose() * Rs[1], 1e-14);
}

TEST(Quaternion, LogIsHalfTheRotationVectorAndInvertsExp) {
  Rng rng(8);
  for (double angle : {0.0, 1e-9, 0.3, 0.9, 1.2, 2.0, 3.0, so::kPi - 1e-7}) {
    const Vec3 r = angle * random_unit(rng);
    const Quaternion<double> q = quat::from_rotation(rotation(r));
    EXPECT_LE((quat::log_unit(q) - 0.5 * r).norm(), 1e-14 * std::max(1.0, angle)) << "angle " << angle;
    const Quaternion<double> e = quat::exp_pure(Vec3(0.5 * r));
    EXPECT_MAT_NEAR(quat::to_rotation(e), rotation(r), 1e-14);
  }
  // Shoemake's unflipped slerp follows the long arc for p.q < 0: at u = 1 it
  // still lands on q, and half-way it is the S^3 midpoint of that arc.
  const Quaternion<double> p = quat::exp_pure(Vec3(0.1, 0.0, 0.0));
  const Quaternion<double> q = -quat::exp_pure(Vec3(0.4, 0.0, 0.0));
  const Quaternion<double> e = quat::slerp(p, q, 1.0);
  EXPECT_NEAR(e.w, q.w, 1e-15);
  EXPECT_NEAR(e.x, q.x, 1e-15);
  // p at S^3 angle 0.1, q at 0.4 + pi in the (w, x) plane: the S^3 arc
  // between them has length pi - 0.3 and runs through negative angles; its
  // rotations turn by 2 pi - 0.6 about x, not the principal 0.6.
  const Quaternion<double> mid = quat::slerp(p, q, 0.5);
  EXPECT_NEAR(mid.w, std::cos(0.1 - 0.5 * (so::kPi - 0.3)), 1e-15);
  EXPECT_NEAR(mid.x, std::sin(0.1 - 0.5 * (so::kPi - 0.3)), 1e-15);
}

TEST(Quaternion, AlignSignsMakesConsecutiveDotsPositiveAndRejectsPiSteps) {
  const std::vector<Mat> R = random_steps(30, 3.0, 9);
  std::vector<Quaternion<double>> q = quat::aligned_quaternions(R);
  for (std::size_t k = 1; k < q.size(); ++k) EXPECT_GT(quat::dot(q[k - 1], q[k]), 0.0);
  for (std::size_t k = 0; k < q.size(); ++k) EXPECT_MAT_NEAR(quat::to_rotation(q[k]), R[k], 2e-15);

  std::vector<Mat> bad = {Mat::Identity(3, 3), rotation(Vec3(0.0, so::kPi, 0.0))};
  EXPECT_THROW(quat::aligned_quaternions(bad), CutLocusError);
  for (const Named& m : all_methods()) EXPECT_THROW(m.make()->solve(so3_problem(bad)), CutLocusError) << m.name;
}

// ---------------------------------------------------------- all methods ---

TEST(So3Methods, RejectOtherManifoldsWithAClearMessage) {
  Rng rng(10);
  for (const Named& m : all_methods()) {
    for (const char* spec : {"SO(2)", "SO(4)", "R^3"}) {
      InterpolationProblem p;
      p.manifold = make_manifold(spec);
      for (int k = 0; k < 4; ++k) p.points.push_back(p.manifold->random_point(rng));
      try {
        m.make()->solve(p);
        ADD_FAILURE() << m.name << " accepted " << spec;
      } catch (const MethodError& e) {
        EXPECT_EQ(std::string(e.what()), m.name + " works on SO(3) only, got " + p.manifold->name());
      }
    }
  }
}

TEST(So3Methods, InterpolateEveryPointAndAreC1AtTheKeys) {
  for (const Named& m : all_methods()) {
    for (double max_angle : {0.3, 1.0, 2.0}) {
      for (int N : {1, 2, 3, 12}) {
        const InterpolationProblem p = so3_problem(random_steps(N, max_angle, 100 + N));
        const Solution s = m.make()->solve(p);
        ASSERT_TRUE(s.curve);
        EXPECT_DOUBLE_EQ(s.curve->t_begin(), p.t0);
        EXPECT_NEAR(s.curve->t_end(), p.time(N), 1e-14);
        for (double e : interpolation_errors(*s.curve, p))
          EXPECT_LE(e, 1e-12) << m.name << " N " << N << " max angle " << max_angle;
        EXPECT_LE(max_velocity_jump(*s.curve), 1e-9) << m.name << " N " << N << " max angle " << max_angle;
      }
    }
  }
}

TEST(Squad, BetweenTheKeysItIsShoemakesFormulaWrittenWithSO3Geodesics) {
  // Off the keys, against the formula evaluated here independently, with
  // rotation matrices and SO(3)'s geodesic and log only (no quaternions):
  //   S_i = R_i Exp(-(Log_{R_i} R_{i+1} + Log_{R_i} R_{i-1}) / 4), S_0 = R_0, S_N = R_N,
  //   Squad(u) = Geo(Geo(R_i, R_{i+1}, u), Geo(S_i, S_{i+1}, u), 2u(1-u)).
  // Steps below 1 rad keep every slerp the minimising geodesic.
  const ManifoldPtr M = so3m();
  const InterpolationProblem p = so3_problem(random_steps(12, 1.0, 21));
  const std::vector<Mat>& R = p.points;
  const int N = p.N();
  std::vector<Mat> S(R.size());
  S[0] = R[0];
  S[static_cast<std::size_t>(N)] = R[static_cast<std::size_t>(N)];
  for (int i = 1; i < N; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    S[k] = M->exp(R[k], -0.25 * (M->log(R[k], R[k + 1]) + M->log(R[k], R[k - 1])));
  }
  const Solution s = make_squad()->solve(p);
  for (int i = 0; i < N; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    for (double u : {0.2, 0.5, 0.85}) {
      const Mat want = M->geodesic(M->geodesic(R[k], R[k + 1], u), M->geodesic(S[k], S[k + 1], u), 2.0 * u * (1.0 - u));
      EXPECT_MAT_NEAR(s.curve->evaluate(p.time(i) + u * p.dt), want, 1e-12) << "segment " << i << " u " << u;
    }
  }
}

TEST(So3Methods, TwoPointsGiveTheGeodesic) {
  const std::vector<Mat> R = random_steps(1, 2.5, 11);
  const InterpolationProblem p = so3_problem(R, 1.0, 2.0);
  for (const Named& m : all_methods()) {
    const Solution s = m.make()->solve(p);
    for (double u : {0.0, 0.25, 0.5, 0.9, 1.0}) {
      EXPECT_MAT_NEAR(s.curve->evaluate(1.0 + 2.0 * u), so3m()->geodesic(R[0], R[1], u), 1e-14) << m.name;
      EXPECT_LE(s.curve->jet(1.0 + 2.0 * u, Side::Right).acceleration.norm(), 1e-13) << m.name;
    }
  }
}

TEST(So3Methods, ContinuityClassShoemakeAndSquadC1NotC2RotationSplineC2) {
  const InterpolationProblem p = so3_problem(random_steps(15, 1.2, 12));
  for (const Named& m : all_methods()) {
    const Solution s = m.make()->solve(p);
    const auto [jump, scale] = acceleration_jump(*s.curve);
    const double rel = jump / scale;
    std::printf("%-16s c1 jump %.2e  c2 jump %.3e (relative %.3e)\n", m.name.c_str(), max_velocity_jump(*s.curve),
                jump, rel);
    if (m.name == "rotation-spline") {
      EXPECT_EQ(s.status, "ok");
      EXPECT_LE(rel, 1e-8);
    } else {
      // Generic data: the second derivatives at the keys are not tied at all,
      // so the jump is of the order of the accelerations themselves.
      EXPECT_GE(rel, 1e-2) << m.name << " is claimed C1, not C2";
    }
  }
}

// ----------------------------------------------------- flat-case reductions -

/// Angles about a fixed axis: phi_k = 0.4 k - 1 + noise, increments < pi.
struct FlatData {
  Vec3 axis;
  std::vector<double> phi;
  std::vector<Mat> R;
};
FlatData flat_data(int N, std::uint64_t seed) {
  Rng rng(seed);
  FlatData d;
  d.axis = random_unit(rng);
  for (int k = 0; k <= N; ++k) {
    d.phi.push_back(0.4 * k - 1.0 + 0.6 * (rng.uniform() - 0.5) + (k % 3 == 0 ? 0.5 : 0.0));
    d.R.push_back(rotation(d.phi.back() * d.axis));
  }
  return d;
}

/// A Euclidean angle function on piece i with its first two t-derivatives.
using FlatEval = std::function<std::array<double, 3>(double t, int piece)>;

/// Compares the curve with R(t) = exp(phi(t) hat(axis)) in value, velocity
/// R hat(axis) phi' and acceleration R hat(axis) phi'' (the exact jets).
void expect_flat_equal(const Curve& c, const Vec3& axis, const FlatEval& phi, const std::string& what) {
  const Mat K = so::hat3(axis(0), axis(1), axis(2));
  const std::vector<double> b = c.breakpoints();
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
    for (double f : {0.0, 0.13, 0.5, 0.71, 1.0}) {
      const double t = b[i] + f * (b[i + 1] - b[i]);
      const Side side = f == 1.0 ? Side::Left : Side::Right;  // stay on piece i
      const std::array<double, 3> e = phi(t, static_cast<int>(i));
      const Mat R = rotation(e[0] * axis);
      EXPECT_MAT_NEAR(c.evaluate(t), R, 1e-12) << what << " t " << t;
      const CurveJet j = c.jet(t, side);
      EXPECT_MAT_NEAR(j.velocity, Mat(R * K * e[1]), 1e-12) << what << " velocity, t " << t;
      EXPECT_MAT_NEAR(j.acceleration, Mat(R * K * e[2]), 1e-11) << what << " acceleration, t " << t;
    }
  }
}

/// Cubic Bernstein value and u-derivatives.
std::array<double, 3> cubic_bezier(double p0, double p1, double p2, double p3, double u) {
  const double v = 1.0 - u;
  return {v * v * v * p0 + 3 * v * v * u * p1 + 3 * v * u * u * p2 + u * u * u * p3,
          3 * (v * v * (p1 - p0) + 2 * v * u * (p2 - p1) + u * u * (p3 - p2)),
          6 * (v * (p2 - 2 * p1 + p0) + u * (p3 - 2 * p2 + p1))};
}

TEST(FlatReduction, ShoemakeIsTheCatmullRomBezierOnTheAngles) {
  for (int N : {1, 2, 5, 9}) {
    const FlatData d = flat_data(N, 20 + N);
    const double t0 = -1.0, dt = 0.6;
    const Solution s = make_shoemake()->solve(so3_problem(d.R, t0, dt));
    // Phantom angles 2 phi_0 - phi_1 and 2 phi_N - phi_{N-1}; Bezier points
    // phi_i + (phi_{i+1} - phi_{i-1})/6 and phi_{i+1} - (phi_{i+2} - phi_i)/6.
    auto ph = [&](int k) {
      if (k < 0) return 2 * d.phi[0] - d.phi[1];
      if (k > N) return 2 * d.phi[N] - d.phi[N - 1];
      return d.phi[k];
    };
    const FlatEval phi = [&](double t, int i) {
      const double u = (t - (t0 + i * dt)) / dt;
      const auto b = cubic_bezier(ph(i), ph(i) + (ph(i + 1) - ph(i - 1)) / 6, ph(i + 1) - (ph(i + 2) - ph(i)) / 6,
                                  ph(i + 1), u);
      return std::array<double, 3>{b[0], b[1] / dt, b[2] / (dt * dt)};
    };
    expect_flat_equal(*s.curve, d.axis, phi, "shoemake N " + std::to_string(N));
  }
}

TEST(FlatReduction, SquadIsTheQuadrangleBlendOfLerpsOnTheAngles) {
  for (int N : {1, 2, 5, 9}) {
    const FlatData d = flat_data(N, 30 + N);
    const double t0 = 2.0, dt = 1.3;
    const Solution s = make_squad()->solve(so3_problem(d.R, t0, dt));
    std::vector<double> sv(N + 1);
    sv[0] = d.phi[0];
    sv[N] = d.phi[N];
    for (int i = 1; i < N; ++i) sv[i] = d.phi[i] - (d.phi[i + 1] - 2 * d.phi[i] + d.phi[i - 1]) / 4;
    const FlatEval phi = [&](double t, int i) {
      const double u = (t - (t0 + i * dt)) / dt;
      // f = A + h (B - A), A, B the lerps, h = 2u(1-u).
      const double A = d.phi[i] + u * (d.phi[i + 1] - d.phi[i]), A1 = d.phi[i + 1] - d.phi[i];
      const double B = sv[i] + u * (sv[i + 1] - sv[i]), B1 = sv[i + 1] - sv[i];
      const double h = 2 * u * (1 - u), h1 = 2 - 4 * u, h2 = -4;
      const double f = A + h * (B - A), f1 = A1 + h1 * (B - A) + h * (B1 - A1), f2 = h2 * (B - A) + 2 * h1 * (B1 - A1);
      return std::array<double, 3>{f, f1 / dt, f2 / (dt * dt)};
    };
    expect_flat_equal(*s.curve, d.axis, phi, "squad N " + std::to_string(N));
  }
}

// Non-uniform times: the same reductions in physical time. Rotations about
// one axis are a flat SO(3), so the curves must be the Euclidean
// non-uniform formulas on the angles, written here from their definitions.

/// The largest value, velocity and acceleration differences between the
/// curve and R(t) = exp(phi(t) hat(axis)) with its exact jets (as
/// expect_flat_equal samples it), relative to max(1, |expected|) and, for
/// the derivatives, to 1/h and 1/h^2 of the segment: the curves compute in
/// u = (t - t_i)/h on unit quaternions, where rounding is of size eps, and
/// d/dt = (1/h) d/du scales it up on a short step.
struct FlatDefect {
  double value = 0.0, velocity = 0.0, acceleration = 0.0;
};
FlatDefect flat_defect(const Curve& c, const Vec3& axis, const FlatEval& phi) {
  const Mat K = so::hat3(axis(0), axis(1), axis(2));
  const std::vector<double> b = c.breakpoints();
  FlatDefect d;
  const auto rel = [](const Mat& got, const Mat& want, double floor) {
    return (got - want).norm() / std::max({1.0, floor, want.norm()});
  };
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
    const double h = b[i + 1] - b[i];
    for (double f : {0.0, 0.13, 0.5, 0.71, 1.0}) {
      const double t = f == 1.0 ? b[i + 1] : b[i] + f * h;
      const Side side = f == 1.0 ? Side::Left : Side::Right;  // stay on piece i
      const std::array<double, 3> e = phi(t, static_cast<int>(i));
      const Mat R = rotation(e[0] * axis);
      const CurveJet j = c.jet(t, side);
      d.value = std::max({d.value, rel(c.evaluate(t), R, 1.0), rel(j.value, R, 1.0)});
      d.velocity = std::max(d.velocity, rel(j.velocity, Mat(R * K * e[1]), 1.0 / h));
      d.acceleration = std::max(d.acceleration, rel(j.acceleration, Mat(R * K * e[2]), 1.0 / (h * h)));
    }
  }
  return d;
}

/// Shoemake on knots t, flat: per segment the Hermite cubic (Bezier points
/// phi_i + h_i m_i/3 and phi_{i+1} - h_i m_{i+1}/3) with the three-point
/// (Bessel) tangent m_n = [(h_{n-1}/h_n) (phi_{n+1} - phi_n) +
/// (h_n/h_{n-1}) (phi_n - phi_{n-1})] / (h_{n-1} + h_n) inside and the chord
/// slopes at the ends.
FlatEval shoemake_flat(const std::vector<double>& t, const std::vector<double>& phi) {
  const int N = static_cast<int>(t.size()) - 1;
  std::vector<double> h(N), m(N + 1);
  for (int i = 0; i < N; ++i) h[i] = t[i + 1] - t[i];
  m[0] = (phi[1] - phi[0]) / h[0];
  m[N] = (phi[N] - phi[N - 1]) / h[N - 1];
  for (int n = 1; n < N; ++n)
    m[n] = ((h[n - 1] / h[n]) * (phi[n + 1] - phi[n]) + (h[n] / h[n - 1]) * (phi[n] - phi[n - 1])) / (h[n - 1] + h[n]);
  return [t, phi, h, m](double s, int i) {
    const auto b = cubic_bezier(phi[i], phi[i] + h[i] * m[i] / 3, phi[i + 1] - h[i] * m[i + 1] / 3, phi[i + 1],
                                (s - t[i]) / h[i]);
    return std::array<double, 3>{b[0], b[1] / h[i], b[2] / (h[i] * h[i])};
  };
}

/// Squad on knots t, flat: the quadrangle blend with the inner angles
/// sigma_i = phi_i - (h_i (phi_{i-1} - phi_i) + h_{i-1} (phi_{i+1} - phi_i)) / (2 H),
/// H = h_{i-1} + h_i (twice the quaternion offset e_i of squad.cpp, angles
/// being twice S^3 arcs), sigma_0 = phi_0, sigma_N = phi_N.
FlatEval squad_flat(const std::vector<double>& t, const std::vector<double>& phi) {
  const int N = static_cast<int>(t.size()) - 1;
  std::vector<double> h(N), sv(N + 1);
  for (int i = 0; i < N; ++i) h[i] = t[i + 1] - t[i];
  sv[0] = phi[0];
  sv[N] = phi[N];
  for (int i = 1; i < N; ++i)
    sv[i] = phi[i] - (h[i] * (phi[i - 1] - phi[i]) + h[i - 1] * (phi[i + 1] - phi[i])) / (2 * (h[i - 1] + h[i]));
  return [t, phi, h, sv](double s, int i) {
    const double u = (s - t[i]) / h[i];
    const double A = phi[i] + u * (phi[i + 1] - phi[i]), A1 = phi[i + 1] - phi[i];
    const double B = sv[i] + u * (sv[i + 1] - sv[i]), B1 = sv[i + 1] - sv[i];
    const double g = 2 * u * (1 - u), g1 = 2 - 4 * u, g2 = -4;
    const double f = A + g * (B - A), f1 = A1 + g1 * (B - A) + g * (B1 - A1), f2 = g2 * (B - A) + 2 * g1 * (B1 - A1);
    return std::array<double, 3>{f, f1 / h[i], f2 / (h[i] * h[i])};
  };
}

InterpolationProblem so3_problem_at(std::vector<Mat> points, std::vector<double> times) {
  InterpolationProblem p = so3_problem(std::move(points));
  p.times = std::move(times);
  return p;
}

TEST(FlatReduction, NonUniformShoemakeAndSquadAreTheirEuclideanFormulasInPhysicalTime) {
  struct Case {
    std::vector<double> t, phi;
    std::string what;
  };
  std::vector<Case> cases;
  for (int N : {1, 2, 5, 9}) {
    const FlatData d = flat_data(N, 70 + N);
    cases.push_back({random_times(N, 80 + N), d.phi, "random steps, N " + std::to_string(N)});
  }
  // A gap 20 times its neighbours and a step 20 times shorter: at key 3,
  // P+ = slerp(q_3, q_4, 20) lies 20 * 0.21 = 4.2 rad of S^3 out, more than
  // pi from P- (0.2 rad out): the short-arc Bisect alone would give -a_3.
  cases.push_back({{0.0, 0.7, 1.4, 15.4, 16.1, 16.135, 16.835},
                   {0.1, 0.55, 1.0, 2.8, 3.22, 3.245, 3.7},
                   "gap and short step"});
  for (const Case& c : cases) {
    const Vec3 axis = Vec3(0.3, -0.5, 0.8).normalized();
    std::vector<Mat> R;
    for (double a : c.phi) R.push_back(rotation(a * axis));
    const Solution sh = make_shoemake()->solve(so3_problem_at(R, c.t));
    const Solution sq = make_squad()->solve(so3_problem_at(R, c.t));
    const FlatDefect a = flat_defect(*sh.curve, axis, shoemake_flat(c.t, c.phi));
    const FlatDefect b = flat_defect(*sq.curve, axis, squad_flat(c.t, c.phi));
    std::printf("flat, %-22s shoemake %.1e %.1e %.1e   squad %.1e %.1e %.1e (value, velocity, acceleration)\n",
                c.what.c_str(), a.value, a.velocity, a.acceleration, b.value, b.velocity, b.acceleration);
    EXPECT_LE(a.value, 1e-13) << "shoemake, " << c.what;
    EXPECT_LE(a.velocity, 1e-13) << "shoemake, " << c.what;
    EXPECT_LE(a.acceleration, 1e-12) << "shoemake, " << c.what;
    EXPECT_LE(b.value, 1e-13) << "squad, " << c.what;
    EXPECT_LE(b.velocity, 1e-13) << "squad, " << c.what;
    EXPECT_LE(b.acceleration, 1e-12) << "squad, " << c.what;
  }
}

TEST(NonUniformTangents, ShoemakeIsExactOnQuadraticAnglesAndSquadTakesTheChord) {
  // phi(t) = 0.3 + 0.4 t + 0.05 t^2 about a fixed axis, at irregular times:
  // the three-point tangent of a parabola is its derivative (Bessel), the
  // chord (phi_{n+1} - phi_{n-1}) / H is off by 0.05 (h_n - h_{n-1}).
  const int N = 9;
  const std::vector<double> t = random_times(N, 91);
  const Vec3 axis = Vec3(-0.2, 0.9, 0.4).normalized();
  const Mat K = so::hat3(axis(0), axis(1), axis(2));
  std::vector<double> phi;
  std::vector<Mat> R;
  for (double s : t) {
    phi.push_back(0.3 + 0.4 * s + 0.05 * s * s);
    R.push_back(rotation(phi.back() * axis));
  }
  const Solution sh = make_shoemake()->solve(so3_problem_at(R, t));
  const Solution sq = make_squad()->solve(so3_problem_at(R, t));
  double worst_exact = 0.0, worst_chord = 0.0, chord_error = 0.0;
  for (int n = 1; n < N; ++n) {
    const double exact = 0.4 + 0.1 * t[n], chord = (phi[n + 1] - phi[n - 1]) / (t[n + 1] - t[n - 1]);
    chord_error = std::max(chord_error, std::abs(chord - exact));
    for (Side side : {Side::Left, Side::Right}) {
      worst_exact = std::max(worst_exact, (sh.curve->jet(t[n], side).velocity - R[n] * K * exact).norm());
      worst_chord = std::max(worst_chord, (sq.curve->jet(t[n], side).velocity - R[n] * K * chord).norm());
    }
  }
  std::printf("quadratic angles: shoemake tangent - exact %.1e, squad tangent - chord %.1e; chord - exact up to %.1e\n",
              worst_exact, worst_chord, chord_error);
  EXPECT_LE(worst_exact, 1e-13);
  EXPECT_LE(worst_chord, 1e-13);
  EXPECT_GE(chord_error, 1e-2) << "the steps are too even to tell the tangents apart";
}

/// The clamped cubic spline through (t_k, y_k) with end slopes m0, mN, by the
/// moment (second-derivative) equations, solved densely: an independent
/// route from the rate formulation of the rotation spline.
FlatEval clamped_spline(const std::vector<double>& t, const std::vector<double>& y, double m0, double mN) {
  const int N = static_cast<int>(t.size()) - 1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N + 1, N + 1);
  Eigen::VectorXd b(N + 1);
  auto h = [&](int i) { return t[i + 1] - t[i]; };
  auto sl = [&](int i) { return (y[i + 1] - y[i]) / h(i); };
  A(0, 0) = 2 * h(0);
  A(0, 1) = h(0);
  b(0) = 6 * (sl(0) - m0);
  for (int i = 1; i < N; ++i) {
    A(i, i - 1) = h(i - 1);
    A(i, i) = 2 * (h(i - 1) + h(i));
    A(i, i + 1) = h(i);
    b(i) = 6 * (sl(i) - sl(i - 1));
  }
  A(N, N - 1) = h(N - 1);
  A(N, N) = 2 * h(N - 1);
  b(N) = 6 * (mN - sl(N - 1));
  const Eigen::VectorXd M = A.fullPivLu().solve(b);
  return [t, y, M](double s, int i) {
    const double hi = t[i + 1] - t[i], a = t[i + 1] - s, c = s - t[i];
    const double f = M(i) * a * a * a / (6 * hi) + M(i + 1) * c * c * c / (6 * hi) + (y[i] / hi - M(i) * hi / 6) * a +
                     (y[i + 1] / hi - M(i + 1) * hi / 6) * c;
    const double f1 = -M(i) * a * a / (2 * hi) + M(i + 1) * c * c / (2 * hi) - (y[i] / hi - M(i) * hi / 6) +
                      (y[i + 1] / hi - M(i + 1) * hi / 6);
    const double f2 = M(i) * a / hi + M(i + 1) * c / hi;
    return std::array<double, 3>{f, f1, f2};
  };
}

TEST(FlatReduction, RotationSplineIsTheClampedCubicSplineWithChordEndSlopes) {
  for (int N : {1, 2, 3, 8}) {
    const FlatData d = flat_data(N, 40 + N);
    // Non-uniform times, through the core routine.
    const std::vector<double> t = random_times(N, 50 + N);
    const so3::RotationSplineCurve c(t, d.R);
    const double m0 = (d.phi[1] - d.phi[0]) / (t[1] - t[0]);
    const double mN = (d.phi[N] - d.phi[N - 1]) / (t[N] - t[N - 1]);
    expect_flat_equal(c, d.axis, clamped_spline(t, d.phi, m0, mN), "rotation spline, non-uniform, N " + std::to_string(N));
    EXPECT_TRUE(c.converged());
    // Uniform times, through the method.
    const double t0 = 0.25, dt = 0.8;
    const Solution s = make_rotation_spline()->solve(so3_problem(d.R, t0, dt));
    std::vector<double> tu;
    for (int k = 0; k <= N; ++k) tu.push_back(t0 + k * dt);
    expect_flat_equal(*s.curve, d.axis, clamped_spline(tu, d.phi, (d.phi[1] - d.phi[0]) / dt,
                                                       (d.phi[N] - d.phi[N - 1]) / dt),
                      "rotation-spline method, N " + std::to_string(N));
  }
}

// ---------------------------------------------- shoemake and squad details -

TEST(Shoemake, EqualsTheSO3GeodesicBezierOfItsControlRotations) {
  // With sign-aligned keys every slerp of the construction is a short arc
  // here, so Shoemake's quaternion de Casteljau IS the SO(3) geodesic de
  // Casteljau (principal logs) of the control rotations: values and jets.
  for (double max_angle : {0.5, 1.5, 2.5}) {
    const int N = 8;
    const InterpolationProblem p = so3_problem(random_steps(N, max_angle, 60), 1.0, 0.5);
    const Solution s = make_shoemake()->solve(p);
    ASSERT_EQ(static_cast<int>(s.control_points.size()), 2 * N);
    std::vector<std::vector<Mat>> segments;
    for (int i = 0; i < N; ++i) {
      EXPECT_EQ(s.control_points[2 * i].first, "a" + std::to_string(i));
      EXPECT_EQ(s.control_points[2 * i + 1].first, "b" + std::to_string(i + 1));
      segments.push_back({p.points[i], s.control_points[2 * i].second, s.control_points[2 * i + 1].second,
                          p.points[i + 1]});
    }
    const BezierSpline bezier(p.manifold, p.t0, p.dt, segments);
    for (int k = 0; k <= 10 * N; ++k) {
      const double t = p.t0 + p.dt * k / 10.0;
      EXPECT_MAT_NEAR(s.curve->evaluate(t), bezier.evaluate(t), 1e-12) << "t " << t;
      const CurveJet a = s.curve->jet(t, Side::Right), b = bezier.jet(t, Side::Right);
      EXPECT_MAT_NEAR(a.velocity, b.velocity, 1e-11) << "t " << t;
      EXPECT_MAT_NEAR(a.acceleration, b.acceleration, 1e-10) << "t " << t;
    }
    // End handling: the first inner point is a third of the way to R_1.
    EXPECT_MAT_NEAR(s.control_points[0].second, so3m()->geodesic(p.points[0], p.points[1], 1.0 / 3.0), 1e-14);
    EXPECT_MAT_NEAR(s.control_points[s.control_points.size() - 1].second, so3m()->geodesic(p.points[N], p.points[N - 1], 1.0 / 3.0), 1e-14);
  }
}

TEST(Shoemake, OnNonUniformTimesEqualsTheSO3GeodesicBezierOnTheSameKnots) {
  // The same with the data's times: BezierSpline's own non-uniform knots
  // (u = (t - t_i)/h_i, its derivatives scaled per segment) against the
  // quaternion curve's, and the C1 tie read off the control rotations:
  // 3 Log_{R_n}(a_n')/h_n = -3 Log_{R_n}(b_n')/h_{n-1}.
  const int N = 8;
  InterpolationProblem p = so3_problem(random_steps(N, 1.0, 62));
  p.times = random_times(N, 63);
  const Solution s = make_shoemake()->solve(p);
  std::vector<std::vector<Mat>> segments;
  for (int i = 0; i < N; ++i)
    segments.push_back({p.points[i], s.control_points[2 * i].second, s.control_points[2 * i + 1].second,
                        p.points[i + 1]});
  const BezierSpline bezier(p.manifold, p.times, segments);
  for (int k = 0; k <= 10 * N; ++k) {
    const double t = p.times.front() + (p.times.back() - p.times.front()) * k / (10.0 * N);
    EXPECT_MAT_NEAR(s.curve->evaluate(t), bezier.evaluate(t), 1e-12) << "t " << t;
    const CurveJet a = s.curve->jet(t, Side::Right), b = bezier.jet(t, Side::Right);
    EXPECT_MAT_NEAR(a.velocity, b.velocity, 1e-11) << "t " << t;
    EXPECT_MAT_NEAR(a.acceleration, b.acceleration, 1e-10) << "t " << t;
  }
  for (int n = 1; n < N; ++n) {
    const Mat out = so3m()->log(p.points[n], s.control_points[2 * n].second) * (3.0 / p.step(n));
    const Mat in = so3m()->log(p.points[n], s.control_points[2 * n - 1].second) * (-3.0 / p.step(n - 1));
    EXPECT_MAT_NEAR(out, in, 1e-13 * (1.0 + out.norm())) << "key " << n;
  }
}

TEST(Squad, EqualsItsRotationMatrixFormula) {
  // s_i = R_i exp(-(log(R_i^T R_{i+1}) + log(R_i^T R_{i-1}))/4): the quaternion
  // logs are half rotation vectors and exp of a half is the rotation of the
  // whole, so the factor 1/4 is the same; and Squad(u) =
  // geodesic(geodesic(R_i, R_{i+1}, u), geodesic(S_i, S_{i+1}, u), 2u(1-u)).
  const int N = 7;
  const InterpolationProblem p = so3_problem(random_steps(N, 1.5, 61), 0.0, 1.0);
  const Solution s = make_squad()->solve(p);
  const SpecialOrthogonal<double> G(3);
  std::vector<Mat> S(N + 1);
  S[0] = p.points[0];
  S[N] = p.points[N];
  for (int i = 1; i < N; ++i)
    S[i] = G.exp(p.points[i], Mat(p.points[i] * (G.log_algebra(p.points[i], p.points[i + 1]) +
                                                   G.log_algebra(p.points[i], p.points[i - 1])) *
                                  -0.25));
  ASSERT_EQ(static_cast<int>(s.control_points.size()), N + 1);
  for (int i = 0; i <= N; ++i) EXPECT_MAT_NEAR(s.control_points[i].second, S[i], 1e-14) << "s_" << i;
  for (int i = 0; i < N; ++i)
    for (double u : {0.1, 0.5, 0.8}) {
      const Mat expected = G.geodesic(G.geodesic(p.points[i], p.points[i + 1], u), G.geodesic(S[i], S[i + 1], u),
                                      2 * u * (1 - u));
      EXPECT_MAT_NEAR(s.curve->evaluate(i + u), expected, 1e-13);
    }
}

// ------------------------------------------------- rotation spline core ----

TEST(RotationSplineCore, NonUniformTimesInterpolateAreC2AndClampTheEnds) {
  for (double max_angle : {0.3, 1.0, 1.5}) {
    const int N = 25;
    const std::vector<double> t = random_times(N, 70);
    const std::vector<Mat> R = random_steps(N, max_angle, 71);
    const so3::RotationSplineCurve c(t, R);
    ASSERT_TRUE(c.converged()) << "max angle " << max_angle << ": " << c.iterations() << " solves";
    std::printf("max step %.1f rad: %d solves, last relative change %.2e\n", max_angle, c.iterations(),
                c.last_relative_change());
    for (int k = 0; k <= N; ++k) {
      EXPECT_LE(so3m()->distance(c.evaluate(t[k]), R[k]), 1e-12);
      // Rates at the knots are the solved w_k, from either side.
      EXPECT_LE((c.angular_rate(t[k], Side::Left) - c.knot_rates()[k]).norm(), 1e-12 * (1 + c.knot_rates()[k].norm()));
      EXPECT_LE((c.angular_rate(t[k], Side::Right) - c.knot_rates()[k]).norm(), 1e-12 * (1 + c.knot_rates()[k].norm()));
    }
    const Vec3 r0 = so::vee3(so::log_rotation(Mat(R[0].transpose() * R[1])));
    const Vec3 rN = so::vee3(so::log_rotation(Mat(R[N - 1].transpose() * R[N])));
    EXPECT_LE((c.knot_rates().front() - r0 / (t[1] - t[0])).norm(), 1e-14);
    EXPECT_LE((c.knot_rates().back() - rN / (t[N] - t[N - 1])).norm(), 1e-14);
    EXPECT_LE(max_velocity_jump(c), 1e-9);
    const auto [jump, scale] = acceleration_jump(c);
    EXPECT_LE(jump / scale, 1e-8) << "max angle " << max_angle;
  }
}

TEST(RotationSplineCore, HelpersMatchTheirDefinitions) {
  // A(theta) J_r(theta) = I, and the quadratic term is d/dt(J_r(theta(t)))
  // theta' by central differences, on both sides of the series thresholds.
  Rng rng(72);
  for (double angle : {1e-6, 0.05, 0.0999, 0.1001, 0.7, 0.999, 1.001, 2.5, 3.1}) {
    const Vec3 th = angle * random_unit(rng), thd(rng.normal(), rng.normal(), rng.normal());
    const so::So3ExpJacobians<double> J(th);
    EXPECT_MAT_NEAR(Mat(J.right_jacobian_inverse() * J.right_jacobian()), Mat::Identity(3, 3), 1e-14);
    const double e = 1e-5;
    const Mat fd = (so::So3ExpJacobians<double>(Vec3(th + e * thd)).right_jacobian() -
                    so::So3ExpJacobians<double>(Vec3(th - e * thd)).right_jacobian()) /
                   (2 * e);
    const Vec3 expected = fd * thd;
    EXPECT_LE((so3::angular_acceleration_quadratic_term(th, thd) - expected).norm(), 1e-9) << "angle " << angle;
    // J_r(theta) is the right Jacobian: exp(hat(theta + e d)) ~ exp(hat(theta)) exp(hat(e J_r d)).
    const double e2 = 1e-7;  // first-order identity: error O(e2^2)
    const Mat lhs = rotation(Vec3(th + e2 * thd));
    const Mat rhs = rotation(th) * rotation(Vec3(e2 * (J.right_jacobian() * thd)));
    EXPECT_MAT_NEAR(lhs, rhs, 1e-12) << "angle " << angle;
  }
}

TEST(RotationSplineCore, PrecomputedCoefficientsEqualTheDirectFormulas) {
  // rotvec_coefficients from t^2 and the half-angle sine and cosine of a
  // unit quaternion (as the solver gets them) in J_r x, A x and the
  // quadratic term equal the direct functions (from t^2 alone, trig of t/2)
  // to round-off, on both sides of the series threshold (t = 1), below 1e-4
  // (scipy's own series region) and near pi.
  Rng rng(78);
  std::vector<double> angles = {0.0,    1e-12,  1e-8,   1e-6,   3e-5,   9.9e-5, 1.01e-4, 1e-3,       0.05,
                                0.0999, 0.1001, 0.5,    0.9999, 1.0001, 1.7,    2.5,     3.0,        3.14,
                                so::kPi - 1e-4, so::kPi - 1e-8};
  for (int k = 0; k < 200; ++k) angles.push_back(so::kPi * rng.uniform());
  double worst_jr = 0.0, worst_a = 0.0, worst_q = 0.0;
  for (double angle : angles) {
    const Vec3 th = angle * random_unit(rng), x(rng.normal(), rng.normal(), rng.normal()),
               thd(rng.normal(), rng.normal(), rng.normal());
    const quat::Quaternion<double> q = quat::exp_pure(Vec3(0.5 * th));
    const so3::RotvecCoefficients c = so3::rotvec_coefficients(th, q.vec().norm(), q.w);
    const so::So3ExpJacobians<double> J(th);
    const double e_jr = (c.right_jacobian_times(x) - J.right_jacobian() * x).norm() / x.norm();
    const double e_a = (c.right_jacobian_inverse_times(x) - J.right_jacobian_inverse() * x).norm() / x.norm();
    // The quadratic term is of size |theta| |theta'|^2 (times O(1)).
    const double e_q = (so3::angular_acceleration_quadratic_term(c, thd) -
                        so3::angular_acceleration_quadratic_term(th, thd))
                           .norm() /
                       (std::max(angle, 1e-300) * thd.squaredNorm());
    // The matrix forms (W^2 = theta theta^T - t^2 I), as the factorisation uses them.
    EXPECT_MAT_NEAR(Mat(c.right_jacobian()), Mat(J.right_jacobian()), 1e-15) << "angle " << angle;
    EXPECT_MAT_NEAR(Mat(c.right_jacobian_inverse()), Mat(J.right_jacobian_inverse()), 2e-15) << "angle " << angle;
    worst_jr = std::max(worst_jr, e_jr);
    worst_a = std::max(worst_a, e_a);
    worst_q = std::max(worst_q, e_q);
    EXPECT_LE(e_jr, 1e-15) << "angle " << angle;
    EXPECT_LE(e_a, 2e-15) << "angle " << angle;
    EXPECT_LE(e_q, 1e-14) << "angle " << angle;
    if (angle < 1.0) {
      // Both on the series side: the same formulas, bit for bit up to the
      // order of operations.
      EXPECT_LE(e_q, 1e-16) << "angle " << angle;
    }
  }
  std::printf("coefficient form vs direct: J_r %.1e, A %.1e, quadratic term %.1e (relative)\n", worst_jr, worst_a,
              worst_q);
}

TEST(RotationSplineCore, QuaternionRotationVectorEqualsTheMatrixLog) {
  // rotation_vector_between(q(R_p), q(R_q)) = vee(log(R_p^T R_q)) at every
  // angle (atan2 form; the matrix log switches formulas at pi/3), with the
  // half-angle sine and cosine it returns; pi apart is a CutLocusError with
  // so::log_rotation's message.
  Rng rng(79);
  for (double angle : {0.0, 1e-12, 1e-8, 1e-4, 0.3, 1.0, so::kPi / 3, 2.0, 3.0, so::kPi - 1e-4, so::kPi - 1e-8}) {
    for (int rep = 0; rep < 5; ++rep) {
      const Mat Rp = so3m()->random_point(rng);
      const Mat Rq = Rp * rotation(angle * random_unit(rng));
      double s = -1.0, c = -1.0;
      const Vec3 r = so3::rotation_vector_between(quat::from_rotation(Rp), quat::from_rotation(Rq), &s, &c);
      const Vec3 expected = so::vee3(so::log_rotation(Mat(Rp.transpose() * Rq)));
      EXPECT_LE((r - expected).norm(), 1e-14 * std::max(1.0, angle) + (angle > 3.0 ? 1e-12 : 0.0)) << "angle " << angle;
      EXPECT_NEAR(s, std::sin(0.5 * r.norm()), 1e-15) << "angle " << angle;
      EXPECT_NEAR(c, std::cos(0.5 * r.norm()), 1e-15) << "angle " << angle;
    }
  }
  const Mat I = Mat::Identity(3, 3), half_turn = rotation(Vec3(0.0, so::kPi, 0.0));
  EXPECT_THROW(so3::rotation_vector_between(quat::from_rotation(I), quat::from_rotation(half_turn)), CutLocusError);
  std::string old_message;
  try {
    so::log_rotation(Mat(I.transpose() * half_turn));
  } catch (const CutLocusError& e) {
    old_message = e.what();
  }
  ASSERT_FALSE(old_message.empty());
  try {
    so3::RotationSplineCurve({0.0, 1.0, 2.0}, {I, half_turn, half_turn});
    ADD_FAILURE() << "no CutLocusError";
  } catch (const CutLocusError& e) {
    EXPECT_EQ(std::string(e.what()), "rotation spline: rotations 0 and 1 are a rotation by pi apart: " + old_message);
    EXPECT_MAT_NEAR(e.a(), I, 0.0);
    EXPECT_MAT_NEAR(e.b(), half_turn, 0.0);
  }
}

TEST(RotationSplineCore, SegmentsAreTheHermiteCubicsAndEvaluateIsRiExpTheta) {
  // theta_i(0) = 0, theta_i(h_i) = log(R_i^T R_{i+1}), theta_i'(0) = w_i,
  // theta_i'(h_i) = A(r_i) w_{i+1}; evaluate(t) = R_i exp(hat(theta_i(tau)))
  // (the quaternion path equals the matrix formula), and the jets' values
  // are evaluate().
  const int N = 12;
  const std::vector<double> t = random_times(N, 80);
  const std::vector<Mat> R = random_steps(N, 2.8, 81);
  so3::RotationSplineSettings more;
  more.max_iterations = 100;
  const so3::RotationSplineCurve c(t, R, more);
  for (int i = 0; i < N; ++i) {
    const double h = t[i + 1] - t[i], e = 1e-6 * h;
    const Vec3 r = so::vee3(so::log_rotation(Mat(R[i].transpose() * R[i + 1])));
    EXPECT_EQ(c.segment_rotvec(i, 0.0).norm(), 0.0);
    EXPECT_LE((c.segment_rotvec(i, h) - r).norm(), 1e-13);
    const Vec3 d0 = (c.segment_rotvec(i, e) - c.segment_rotvec(i, -e)) / (2 * e);
    const Vec3 dh = (c.segment_rotvec(i, h + e) - c.segment_rotvec(i, h - e)) / (2 * e);
    const double scale = 1.0 + c.knot_rates()[i].norm() + c.knot_rates()[i + 1].norm();
    EXPECT_LE((d0 - c.knot_rates()[i]).norm(), 1e-7 * scale);
    EXPECT_LE((dh - so::So3ExpJacobians<double>(r).right_jacobian_inverse() * c.knot_rates()[i + 1]).norm(), 1e-7 * scale);
    for (double u : {0.0, 0.3, 0.77, 1.0}) {
      const double tau = u * h, ti = t[i] + tau;
      const Side side = u == 1.0 ? Side::Left : Side::Right;
      const Mat expected = R[i] * rotation(c.segment_rotvec(i, tau));
      if (u < 1.0) {
        EXPECT_MAT_NEAR(c.evaluate(ti), expected, 1e-14) << "segment " << i << " u " << u;
      }
      EXPECT_MAT_NEAR(c.jet(ti, side).value, expected, 1e-14) << "segment " << i << " u " << u;
    }
  }
  EXPECT_THROW(c.segment_rotvec(N, 0.0), MethodError);
  EXPECT_THROW(c.segment_rotvec(-1, 0.0), MethodError);
}

TEST(RotationSplineCore, RejectsNonRotationsWithTheManifoldsMessage) {
  // The constructor's fixed-size check is the manifold's check_point: same
  // tolerance (1e-9), same messages.
  const std::vector<double> t = {0.0, 1.0, 2.0};
  std::vector<Mat> bad;
  Mat skewed = rotation(Vec3(0.1, 0.2, 0.3));
  skewed(0, 1) += 2e-9;
  bad.push_back(skewed);
  Mat nearly = rotation(Vec3(0.1, 0.2, 0.3));
  nearly(0, 1) += 1e-10;  // within the tolerance: accepted
  Mat reflection = Mat::Identity(3, 3);
  reflection(2, 2) = -1.0;
  bad.push_back(reflection);
  Mat nan = Mat::Identity(3, 3);
  nan(1, 2) = std::nan("");
  bad.push_back(nan);
  bad.push_back(Mat::Identity(2, 2));
  bad.push_back(Mat::Identity(3, 4));
  for (const Mat& b : bad) {
    const std::string why = so3m()->check_point(b, 1e-9);
    ASSERT_FALSE(why.empty());
    try {
      so3::RotationSplineCurve(t, {Mat::Identity(3, 3), b, Mat::Identity(3, 3)});
      ADD_FAILURE() << "accepted " << why;
    } catch (const MethodError& e) {
      EXPECT_EQ(std::string(e.what()), "rotation spline: rotation 1 is not in SO(3): " + why);
    }
  }
  EXPECT_TRUE(so3m()->check_point(nearly, 1e-9).empty());
  EXPECT_NO_THROW(so3::RotationSplineCurve(t, {Mat::Identity(3, 3), nearly, Mat::Identity(3, 3)}));
}

TEST(RotationSplineCore, ScipysTenSolvesFallShortOnHaarRandomData) {
  // Independent Haar-random rotations: steps up to nearly pi. The fixed point
  // still converges, but slowly (25-40 solves); scipy's cap of 10 then leaves
  // a visible C2 defect. This is what users of scipy get; the method reports
  // it (status "not_converged") and max_iterations removes it.
  const int N = 49;
  Rng rng(73);
  std::vector<Mat> R;
  for (int k = 0; k <= N; ++k) R.push_back(so3m()->random_point(rng));
  const std::vector<double> t = random_times(N, 74);
  const so3::RotationSplineCurve capped(t, R);
  so3::RotationSplineSettings more;
  more.max_iterations = 200;
  const so3::RotationSplineCurve full(t, R, more);
  const auto [jc, sc] = acceleration_jump(capped);
  const auto [jf, sf] = acceleration_jump(full);
  std::printf("Haar data: scipy cap %d solves, converged %d, c2 rel %.2e; uncapped %d solves, c2 rel %.2e\n",
              capped.iterations(), capped.converged(), jc / sc, full.iterations(), jf / sf);
  EXPECT_FALSE(capped.converged());
  EXPECT_EQ(capped.iterations(), 10);
  EXPECT_GT(jc / sc, 1e-6);
  EXPECT_TRUE(full.converged());
  EXPECT_LE(jf / sf, 1e-8);

  InterpolationProblem p = so3_problem(R);
  EXPECT_EQ(make_rotation_spline()->solve(p).status, "not_converged");
  p.options.set("max_iterations", "200");
  const Solution s = make_rotation_spline()->solve(p);
  EXPECT_EQ(s.status, "ok");
  EXPECT_GT(s.extra.at("iterations"), 10.0);
}

TEST(RotationSplineCore, BuildsAtTwentyThousandPoints) {
  // 2 * 10^4 rotations (scipy: 0.4 s here). The time is printed, not tested
  // (issue 6's benchmarks compare it with scipy in the same run).
  const int N = 20000;
  const std::vector<double> t = random_times(N, 75);
  const std::vector<Mat> R = random_steps(N, 0.5, 76);
  const auto start = std::chrono::steady_clock::now();
  const so3::RotationSplineCurve c(t, R);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("N = %d: built in %.3f s, %d solves\n", N, secs, c.iterations());
  EXPECT_TRUE(c.converged());
  EXPECT_LE(so3m()->distance(c.evaluate(t[N / 2]), R[N / 2]), 1e-12);
}

TEST(RotationSplineCore, RejectsBadInput) {
  const std::vector<Mat> R = random_steps(3, 0.5, 77);
  EXPECT_THROW(so3::RotationSplineCurve({0.0, 1.0, 1.0, 2.0}, R), MethodError);
  EXPECT_THROW(so3::RotationSplineCurve({0.0, 1.0, 2.0}, R), MethodError);
  EXPECT_THROW(so3::RotationSplineCurve({0.0}, {R[0]}), MethodError);
  const so3::RotationSplineCurve c({0.0, 1.0, 2.5, 3.0}, R);
  EXPECT_THROW(c.evaluate(3.1), MethodError);
  EXPECT_THROW(c.evaluate(-0.1), MethodError);
}

}  // namespace
}  // namespace riembez
