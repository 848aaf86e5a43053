#pragma once
// Batch SO(3) kernels on unit quaternions (issue 6): the inner loops of
// BezierSpline::evaluate_batch and RotationSplineCurve::evaluate_batch,
// four points at a time.
//
// Every transcendental function is a fixed polynomial on a bounded range, so
// the loops are straight-line arithmetic that the compiler vectorises (the
// AVX2 + FMA build is picked at run time where the CPU has it, see
// so3_kernels.cpp):
//  - exp: (cos a, sin(a)/a v), a = |v|, from the Maclaurin series of cos a
//    and sin(a)/a in a^2, 12 terms each, for a <= 2 (first neglected term
//    below 3e-17 there; the callers keep a <= pi/2 or flag the point);
//  - log: the angle a = atan2(s, w) of a unit quaternion (w, v), s = |v|,
//    w >= 0 (a in [0, pi/2]), by three half-angle steps
//    tan(a/2) = s/(w + |(w, v)|), tan(a/4) = t/(1 + sqrt(1 + t^2)), ... to
//    tan(a/8) <= tan(pi/16) ~ 0.199, then 11 terms of the atan series; a/s
//    is formed as a product of bounded factors, so nothing is divided by a
//    small number near the identity. The steps run on the squares of the
//    tangents (only s^2 enters, never s), so a^2 and a/s are smooth in the
//    quaternion and their derivatives exist where s = 0.
//  - jets: the same code on second-order Taylor numbers over the lanes
//    (forward mode in t), then the body rate w = 2 vec(q* q') and its
//    derivative w' = 2 vec(q* q''); the velocity is R hat(w) and the
//    covariant acceleration of the bi-invariant metric R hat(w').
// Tests hold the kernels to the scalar paths (std::sin, std::atan2) to 1e-13
// on every ISA (So3Kernels.* in tests/test_so3_kernels.cpp).
#include <cstddef>
#include <cstdint>

namespace riembez::so3k {

/// Composite geodesic Bezier curves on S^3 covering SO(3), every segment of
/// the same degree k (1 <= k <= 7). Segment s's first k control quaternions
/// q_0..q_{k-1} (w, x, y, z) are at ctrl + 4 k s (q_k is not needed: the
/// first level is q_j Exp(u h_j)), and the halves of its first-level
/// rotation vectors h_j = log(q_j* q_{j+1}) with their norms (x, y, z, |h|)
/// at half + 4 k s, |h_j| < pi/2. Point p: segment seg[p], local parameter u[p]
/// in [0, 1]. Writes the rotation matrix of the de Casteljau point,
/// column-major, at out + 9 p, and bad[p] = 1 where a later-level pair is
/// within 1e-6 rad of the cut locus (out is then meaningless and the caller
/// must use its generic path), else 0. Returns the number of bad points.
std::size_t bezier(int k, const double* ctrl, const double* half, const std::int32_t* seg, const double* u,
                   std::size_t m, double* out, unsigned char* bad);

/// Rotations base[seg[p]] * Exp(theta[p]): base quaternions (w, x, y, z) at
/// base + 4 seg[p], rotation vectors theta at theta + 3 p. Writes the
/// rotation matrix at out + 9 p. Points with |theta| > 4 (beyond the range of
/// the series) get bad[p] = 1 and must be redone by the caller; returns how
/// many.
std::size_t rotvec(const double* base, const std::int32_t* seg, const double* theta, std::size_t m, double* out,
                   unsigned char* bad);

/// The same curves with exact derivatives in t, where u(t) has derivative
/// dudt (1/dt for knots dt apart): the rotation at value + 9 p, and for
/// order >= 1 the velocity R hat(w) at velocity + 9 p, for order 2 the
/// covariant acceleration R hat(w') at acceleration + 9 p (column-major; the
/// vectors of CurveJet). bad[p] as for bezier().
std::size_t bezier_jets(int k, const double* ctrl, const double* half, const std::int32_t* seg, const double* u,
                        double dudt, std::size_t m, int order, double* value, double* velocity, double* acceleration,
                        unsigned char* bad);

/// Shoemake's slerp de Casteljau on S^3, as printed (quat::de_casteljau: no
/// sign flips, so a pair with a negative dot product takes the long arc):
/// the layout of bezier(), with the first-level half logs of the unflipped
/// products q_j* q_{j+1} (|h_j| < pi/2). order 0 writes only the rotations,
/// 1 and 2 the derivatives as bezier_jets. bad[p] = 1 where a later-level
/// pair has w < 5e-7 (S^3 angle beyond pi/2 - 5e-7: the long arc, outside
/// the series' range): the caller's generic path decides there.
std::size_t slerp_bezier_jets(int k, const double* ctrl, const double* half, const std::int32_t* seg,
                              const double* u, double dudt, std::size_t m, int order, double* value,
                              double* velocity, double* acceleration, unsigned char* bad);

/// Squad, slerp(slerp(q_i, q_{i+1}, u), slerp(s_i, s_{i+1}, u), 2u(1-u)) with
/// unflipped slerps: per segment i, the quaternions q_i, s_i at ctrl + 8 i and
/// the half logs (x, y, z, |h|) of q_i* q_{i+1} and s_i* s_{i+1} at
/// half + 8 i (each |h| < pi/2). Outputs and bad[p] as slerp_bezier_jets.
std::size_t squad_jets(const double* ctrl, const double* half, const std::int32_t* seg, const double* u, double dudt,
                       std::size_t m, int order, double* value, double* velocity, double* acceleration,
                       unsigned char* bad);

/// rotvec() with derivatives: theta[p](t) and its first two derivatives in t
/// at theta + 9 p (theta, theta', theta''); outputs as for bezier_jets.
std::size_t rotvec_jets(const double* base, const std::int32_t* seg, const double* theta, std::size_t m, int order,
                        double* value, double* velocity, double* acceleration, unsigned char* bad);

/// The kernels' first-level data: the half rotation vector (x, y, z) and its
/// norm of the quaternion r = (w, x, y, z), atan2(|v|, w) v / |v|, well
/// conditioned at every angle. short_arc: the sign of r is first chosen so
/// that w >= 0 (the SO(3) geodesic); else r is taken as it is (Shoemake's
/// S^3 slerp). Returns false, writing nothing, when w < 5e-7 after that
/// choice: an SO(3) rotation within 1e-6 rad of angle pi, or an S^3 angle
/// beyond pi/2 (the kernels' series stop there).
bool half_log(double w, double x, double y, double z, bool short_arc, double out[4]);

/// Which build of the kernels runs. Avx2 is used by default where the CPU
/// has AVX2 and FMA; tests switch to Generic to check both.
enum class Isa { Generic, Avx2 };
Isa active_isa();
/// Returns false (and changes nothing) if `isa` is not available here.
bool set_isa(Isa isa);
const char* isa_name(Isa isa);

}  // namespace riembez::so3k
