// The batch SO(3) kernels (see riembez/geometry/so3_kernels.hpp), included
// by so3_kernels_generic.cpp and so3_kernels_avx2.cpp with
// RIEMBEZ_KERNEL_NS set to the ISA's namespace; the AVX2 file is compiled
// with -mavx2 -mfma. Only builtins and GCC vector types are used here, no
// library header with inline functions, so that no AVX2 code can leak into
// the rest of the program through a shared inline definition (ODR).
#include <cstddef>
#include <cstdint>

namespace riembez::so3k::RIEMBEZ_KERNEL_NS {
namespace {

constexpr int L = 4;  // lanes per block
typedef double vd __attribute__((vector_size(32)));
typedef long long vm __attribute__((vector_size(32)));

inline vd splat(double x) { return vd{x, x, x, x}; }
inline vd load(const double* a) { return vd{a[0], a[1], a[2], a[3]}; }
inline vd vsqrt(vd x) {
  vd r{};
  for (int l = 0; l < L; ++l) r[l] = __builtin_sqrt(x[l]);
  return r;
}

/// Second-order Taylor numbers over the lanes: the value and the first two
/// derivatives in t, propagated exactly by the arithmetic below. The jet
/// kernels run the same formulas on T4 that the position kernels run on vd.
/// (The library's Taylor2 cannot be used here: its header pulls in Eigen's
/// inline functions, which must not be compiled with this file's ISA flags.)
struct T4 {
  vd v, d, dd;
};
inline vd value(vd x) { return x; }
inline vd value(const T4& x) { return x.v; }
inline T4 operator+(const T4& a, const T4& b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
inline T4 operator-(const T4& a, const T4& b) { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
inline T4 operator-(const T4& a) { return {-a.v, -a.d, -a.dd}; }
inline T4 operator*(const T4& a, const T4& b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * (a.d * b.d) + a.v * b.dd};
}
// Division and sqrt divide once (vector division is the slowest operation
// here) and multiply by the reciprocal for the derivatives.
inline T4 operator/(const T4& a, const T4& b) {
  const vd inv = 1.0 / b.v;
  const vd w = a.v * inv;
  const vd w1 = (a.d - w * b.d) * inv;
  return {w, w1, (a.dd - 2.0 * (w1 * b.d) - w * b.dd) * inv};
}
// With constants (a vd or a double): no derivative terms to form.
inline T4 operator*(const T4& a, vd c) { return {a.v * c, a.d * c, a.dd * c}; }
inline T4 operator*(vd c, const T4& a) { return a * c; }
inline T4 operator*(const T4& a, double c) { return a * splat(c); }
inline T4 operator*(double c, const T4& a) { return a * splat(c); }
inline T4 operator+(const T4& a, double c) { return {a.v + c, a.d, a.dd}; }
inline T4 operator+(double c, const T4& a) { return a + c; }
inline T4 vsqrt(const T4& x) {
  const vd r = vsqrt(x.v);
  const vd half_inv = 0.5 / r;
  const vd r1 = x.d * half_inv;
  return {r, r1, (x.dd - 2.0 * (r1 * r1)) * half_inv};
}
/// Whether S carries derivatives, and a constant of type S.
template <typename S>
constexpr bool kIsJet = false;
template <>
constexpr bool kIsJet<T4> = true;
template <typename S>
inline S constant(double x) {
  if constexpr (kIsJet<S>) {
    return S{splat(x), splat(0.0), splat(0.0)};
  } else {
    return splat(x);
  }
}
/// mask ? -x : x, lane by lane.
inline vd negate_where(vm mask, vd x) { return mask ? -x : x; }
inline T4 negate_where(vm mask, const T4& x) {
  return {negate_where(mask, x.v), negate_where(mask, x.d), negate_where(mask, x.dd)};
}

template <typename S>
struct Q4 {
  S w, x, y, z;
};

template <typename A, typename B>
inline auto mul(const Q4<A>& a, const Q4<B>& b) {
  using R = decltype(a.w * b.w);
  return Q4<R>{a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
               a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
/// conj(a) * b
template <typename S>
inline Q4<S> conj_mul(const Q4<S>& a, const Q4<S>& b) {
  return {a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z, a.w * b.x - a.x * b.w - a.y * b.z + a.z * b.y,
          a.w * b.y + a.x * b.z - a.y * b.w - a.z * b.x, a.w * b.z - a.x * b.y + a.y * b.x - a.z * b.w};
}

constexpr double inv_factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= i;
  return 1.0 / f;
}
constexpr int kTrig = 12;  // terms of the cos and sinc series
constexpr int kAtan = 11;  // terms of the atan series

/// The series' coefficients, computed at compile time.
struct Coefficients {
  double cos[kTrig], sinc[kTrig], atan[kAtan];
  constexpr Coefficients() : cos(), sinc(), atan() {
    for (int k = 0; k < kTrig; ++k) {
      cos[k] = (k % 2 ? -1.0 : 1.0) * inv_factorial(2 * k);       // cos a = sum cos[k] a^2k
      sinc[k] = (k % 2 ? -1.0 : 1.0) * inv_factorial(2 * k + 1);  // sin(a)/a = sum sinc[k] a^2k
    }
    for (int k = 0; k < kAtan; ++k) atan[k] = (k % 2 ? -1.0 : 1.0) / (2 * k + 1);  // atan(t)/t
  }
};
constexpr Coefficients kCoef{};

/// c = cos a, s = sin(a)/a, from z = a^2 (a <= 2).
template <typename S>
inline void cos_sinc(const S& z, S& c, S& s) {
  c = constant<S>(kCoef.cos[kTrig - 1]);
  s = constant<S>(kCoef.sinc[kTrig - 1]);
  for (int k = kTrig - 2; k >= 0; --k) {
    c = c * z + kCoef.cos[k];
    s = s * z + kCoef.sinc[k];
  }
}

/// atan(t)/t from z = t^2 (t <= 0.2).
template <typename S>
inline S atan_over(const S& z) {
  S p = constant<S>(kCoef.atan[kAtan - 1]);
  for (int k = kAtan - 2; k >= 0; --k) p = p * z + kCoef.atan[k];
  return p;
}

/// On T4: the series' values and z-derivatives on the values (three Horner
/// polynomials on plain lanes, cheaper than the series on Taylor numbers),
/// then the chain rule. cos(sqrt z)' = -sinc/2, so cos needs no series of
/// its own derivatives.
struct DerivativeCoefficients {
  double sinc1[kTrig - 1], sinc2[kTrig - 2], atan1[kAtan - 1], atan2[kAtan - 2];
  constexpr DerivativeCoefficients() : sinc1(), sinc2(), atan1(), atan2() {
    for (int k = 0; k + 1 < kTrig; ++k) sinc1[k] = (k + 1) * kCoef.sinc[k + 1];
    for (int k = 0; k + 2 < kTrig; ++k) sinc2[k] = (k + 2) * (k + 1) * kCoef.sinc[k + 2];
    for (int k = 0; k + 1 < kAtan; ++k) atan1[k] = (k + 1) * kCoef.atan[k + 1];
    for (int k = 0; k + 2 < kAtan; ++k) atan2[k] = (k + 2) * (k + 1) * kCoef.atan[k + 2];
  }
};
constexpr DerivativeCoefficients kDer{};

template <int n>
inline vd horner(const double (&a)[n], vd z) {
  vd p = splat(a[n - 1]);
  for (int k = n - 2; k >= 0; --k) p = p * z + a[k];
  return p;
}
/// f(z(t)) from f(z), f'(z), f''(z) on the value of z.
inline T4 chain(vd f, vd f1, vd f2, const T4& z) { return {f, f1 * z.d, f2 * (z.d * z.d) + f1 * z.dd}; }

inline void cos_sinc(const T4& z, T4& c, T4& s) {
  vd c0, s0;
  cos_sinc(z.v, c0, s0);
  const vd s1 = horner(kDer.sinc1, z.v), s2 = horner(kDer.sinc2, z.v);
  c = chain(c0, -0.5 * s0, -0.5 * s1, z);
  s = chain(s0, s1, s2, z);
}

inline T4 atan_over(const T4& z) {
  return chain(atan_over(z.v), horner(kDer.atan1, z.v), horner(kDer.atan2, z.v), z);
}

/// For r = (w, v) with w >= 0 (any scale): the square of alpha = atan2(|v|, w)
/// and alpha / |v| (-> 1/w at v = 0), by three half-angle steps on the
/// squares tan^2(alpha/2) = |v|^2 / d0^2, tan^2(alpha/4) = tan^2(alpha/2) /
/// d1^2, ... Only |v|^2 enters, never |v|: both results are smooth functions
/// of r, so their derivatives stay finite where v passes through 0 (two
/// equal de Casteljau points).
template <typename S>
inline void angle_sq_and_ratio(const Q4<S>& r, S& alpha_sq, S& ratio) {
  const S s2 = r.x * r.x + r.y * r.y + r.z * r.z;
  const S d0 = r.w + vsqrt(r.w * r.w + s2);  // tan(alpha/2) = |v| / d0
  const S t1 = s2 / (d0 * d0);
  const S d1 = 1.0 + vsqrt(1.0 + t1);  // tan(alpha/4) = tan(alpha/2) / d1
  const S t2 = t1 / (d1 * d1);
  const S d2 = 1.0 + vsqrt(1.0 + t2);  // tan(alpha/8) = tan(alpha/4) / d2
  const S t3 = t2 / (d2 * d2);
  const S p = atan_over(t3);  // atan(tan(alpha/8)) / tan(alpha/8)
  alpha_sq = 64.0 * t3 * (p * p);
  ratio = 8.0 * p / (d0 * d1 * d2);
}

/// The 9 entries (column-major) of the rotation matrix of q / |q|.
inline void rotation_of(const Q4<vd>& q, vd m[9]) {
  const vd inv = 1.0 / (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  const vd ww = q.w * q.w, xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const vd xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z, wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  const vd two = 2.0 * inv;
  m[0] = (ww + xx - yy - zz) * inv, m[1] = (xy + wz) * two, m[2] = (xz - wy) * two;  // column 0
  m[3] = (xy - wz) * two, m[4] = (ww - xx + yy - zz) * inv, m[5] = (yz + wx) * two;  // column 1
  m[6] = (xz + wy) * two, m[7] = (yz - wx) * two, m[8] = (ww - xx - yy + zz) * inv;  // column 2
}

/// 9 entries per lane at out, for the first n lanes.
inline void store9(const vd m[9], int n, double* out) {
  for (int l = 0; l < n; ++l)
    for (int e = 0; e < 9; ++e) out[9 * l + e] = m[e][l];
}

/// R hat(w), column-major: column j is R (w x e_j).
inline void times_hat(const vd R[9], vd wx, vd wy, vd wz, vd out[9]) {
  for (int i = 0; i < 3; ++i) {
    const vd r0 = R[i], r1 = R[3 + i], r2 = R[6 + i];  // row i of R
    out[i] = r1 * wz - r2 * wy;                        // column 0: w x e_0 = (0, w_z, -w_y)
    out[3 + i] = r2 * wx - r0 * wz;                    // column 1: w x e_1 = (-w_z, 0, w_x)
    out[6 + i] = r0 * wy - r1 * wx;                    // column 2: w x e_2 = (w_y, -w_x, 0)
  }
}

/// The outputs of a block: the rotation; for a jet also the velocity
/// R hat(w) and the covariant acceleration R hat(w') (bi-invariant metric)
/// from the body rate w = 2 vec(q* q') / |q|^2 and its derivative
/// w' = 2 vec(q* q'') / |q|^2 (q* q' has no real part on a unit quaternion,
/// and d/dt (q* q') = |q'|^2 + q* q'', whose first term is real).
struct Out {
  int order;
  double *value, *velocity, *acceleration;
};
inline void store(const Q4<vd>& q, int n, const Out& o, std::size_t p0) {
  vd m[9];
  rotation_of(q, m);
  store9(m, n, o.value + 9 * p0);
}
inline void store(const Q4<T4>& q, int n, const Out& o, std::size_t p0) {
  const Q4<vd> v{q.w.v, q.x.v, q.y.v, q.z.v};
  vd m[9];
  rotation_of(v, m);
  store9(m, n, o.value + 9 * p0);
  const vd two = 2.0 / (v.w * v.w + v.x * v.x + v.y * v.y + v.z * v.z);
  vd x[9];
  for (int order = 1; order <= o.order; ++order) {
    const Q4<vd> dq = order == 1 ? Q4<vd>{q.w.d, q.x.d, q.y.d, q.z.d} : Q4<vd>{q.w.dd, q.x.dd, q.y.dd, q.z.dd};
    const Q4<vd> r = conj_mul(v, dq);
    times_hat(m, two * r.x, two * r.y, two * r.z, x);
    store9(x, n, (order == 1 ? o.velocity : o.acceleration) + 9 * p0);
  }
}

/// q Exp(u h) for a fixed pure quaternion h = (hx, hy, hz), |h| = hn: on T4
/// its derivatives in closed form, d/du Exp(u H) = Exp(u H) H with
/// H = (0, h) and H^2 = -|h|^2.
template <typename S>
inline Q4<S> geodesic_from(const Q4<vd>& q, vd hx, vd hy, vd hz, vd hn, const S& uu) {
  const vd u0 = value(uu);
  vd co, si;
  cos_sinc(u0 * u0 * (hn * hn), co, si);
  const vd f = u0 * si;
  const Q4<vd> e{co, f * hx, f * hy, f * hz};  // Exp(u h)
  if constexpr (kIsJet<S>) {
    const vd du = uu.d;
    const Q4<vd> e1 = mul(e, Q4<vd>{splat(0.0), hx * du, hy * du, hz * du});
    const vd c2 = -(hn * hn) * (du * du);
    const Q4<vd> qe = mul(q, e), qe1 = mul(q, e1);
    return {{qe.w, qe1.w, c2 * qe.w}, {qe.x, qe1.x, c2 * qe.x}, {qe.y, qe1.y, c2 * qe.y}, {qe.z, qe1.z, c2 * qe.z}};
  } else {
    return mul(q, e);
  }
}

/// a Exp(t Log(a* b)): with ShortArc the SO(3) geodesic (the sign of a* b
/// chosen so that its w >= 0), else Shoemake's S^3 slerp as printed. Marks
/// in `bad` the lanes where the kernel cannot decide: a* b (after the sign
/// choice) with w < 5e-7, a rotation angle within 1e-6 of pi (SO(3)), or an
/// S^3 angle beyond pi/2 (outside the series' range: the long arc).
template <bool ShortArc, typename S>
inline Q4<S> slerp_step(const Q4<S>& a, const Q4<S>& b, const S& t, vm& bad) {
  Q4<S> r = conj_mul(a, b);
  if constexpr (ShortArc) {
    const vm neg = value(r.w) < 0.0;
    r = {negate_where(neg, r.w), negate_where(neg, r.x), negate_where(neg, r.y), negate_where(neg, r.z)};
  }
  bad |= value(r.w) < 5e-7;
  S alpha_sq, ratio;
  angle_sq_and_ratio(r, alpha_sq, ratio);
  S co, si;
  cos_sinc(t * t * alpha_sq, co, si);
  const S f = t * ratio * si;
  return mul(a, Q4<S>{co, f * r.x, f * r.y, f * r.z});
}

/// The lanes' u: loaded, with derivative dudt on T4. Fills lane[] with each
/// lane's point (the last one repeated in a short block).
template <typename S>
inline S load_u(const std::int32_t* seg, const double* u, double dudt, std::size_t p0, int n, std::size_t lane[L]) {
  double ub[L];
  for (int l = 0; l < L; ++l) {
    lane[l] = static_cast<std::size_t>(seg[p0 + static_cast<std::size_t>(l < n ? l : n - 1)]);
    ub[l] = u[p0 + static_cast<std::size_t>(l < n ? l : n - 1)];
  }
  if constexpr (kIsJet<S>) {
    return S{load(ub), splat(dudt), splat(0.0)};
  } else {
    (void)dudt;
    return load(ub);
  }
}

/// Quaternion j of each lane's segment (stride quaternions per segment) at
/// base, and the half log at half (x, y, z, |h|) likewise: the first level's
/// geodesic q_j Exp(u h_j).
template <typename S>
inline Q4<S> first_level(const double* base, const double* half, std::size_t stride, int j, const std::size_t lane[L],
                         const S& uu) {
  double b[8][L];
  for (int l = 0; l < L; ++l) {
    const double* c = base + 4 * stride * lane[l] + 4 * static_cast<std::size_t>(j);
    const double* h = half + 4 * stride * lane[l] + 4 * static_cast<std::size_t>(j);
    for (int e = 0; e < 4; ++e) b[e][l] = c[e], b[4 + e][l] = h[e];
  }
  const Q4<vd> q{load(b[0]), load(b[1]), load(b[2]), load(b[3])};
  return geodesic_from(q, load(b[4]), load(b[5]), load(b[6]), load(b[7]), uu);
}

inline std::size_t mark_bad(vm cut, int n, std::size_t p0, unsigned char* bad) {
  std::size_t nbad = 0;
  for (int l = 0; l < n; ++l) {
    bad[p0 + static_cast<std::size_t>(l)] = cut[l] ? 1 : 0;
    nbad += cut[l] ? 1 : 0;
  }
  return nbad;
}

/// The composite Bezier kernel on S = vd (points) or T4 (jets); u(t) has
/// derivative dudt.
template <bool ShortArc, typename S>
std::size_t bezier_impl(int k, const double* ctrl, const double* half, const std::int32_t* seg, const double* u,
                        double dudt, std::size_t m, const Out& o, unsigned char* bad) {
  std::size_t nbad = 0;
  Q4<S> level[8];
  for (std::size_t p0 = 0; p0 < m; p0 += L) {
    const int n = m - p0 < static_cast<std::size_t>(L) ? static_cast<int>(m - p0) : L;
    std::size_t lane[L];
    const S uu = load_u<S>(seg, u, dudt, p0, n, lane);
    // First level: level_j = q_j Exp(u h_j), h_j precomputed.
    for (int j = 0; j < k; ++j) level[j] = first_level(ctrl, half, static_cast<std::size_t>(k), j, lane, uu);
    // Later levels: level_j = level_j Exp(u Log(level_j* level_{j+1})).
    vm cut = {0, 0, 0, 0};
    for (int mm = k - 1; mm >= 1; --mm)
      for (int j = 0; j < mm; ++j) level[j] = slerp_step<ShortArc>(level[j], level[j + 1], uu, cut);
    store(level[0], n, o, p0);
    nbad += mark_bad(cut, n, p0, bad);
  }
  return nbad;
}

/// Squad: slerp(slerp(q_i, q_{i+1}, u), slerp(s_i, s_{i+1}, u), 2u(1-u)),
/// Shoemake's unflipped slerps; per segment the quaternions (q_i, s_i) and the
/// half logs of q_i* q_{i+1} and s_i* s_{i+1}.
template <typename S>
std::size_t squad_impl(const double* ctrl, const double* half, const std::int32_t* seg, const double* u, double dudt,
                       std::size_t m, const Out& o, unsigned char* bad) {
  std::size_t nbad = 0;
  for (std::size_t p0 = 0; p0 < m; p0 += L) {
    const int n = m - p0 < static_cast<std::size_t>(L) ? static_cast<int>(m - p0) : L;
    std::size_t lane[L];
    const S uu = load_u<S>(seg, u, dudt, p0, n, lane);
    const Q4<S> a = first_level(ctrl, half, 2, 0, lane, uu), b = first_level(ctrl, half, 2, 1, lane, uu);
    vm cut = {0, 0, 0, 0};
    const S w = 2.0 * uu - 2.0 * (uu * uu);
    store(slerp_step<false>(a, b, w, cut), n, o, p0);
    nbad += mark_bad(cut, n, p0, bad);
  }
  return nbad;
}

/// base[seg[p]] Exp(theta[p]) on S = vd (theta at theta + 3 p) or T4 (theta,
/// theta', theta'' at theta + 9 p).
template <typename S>
std::size_t rotvec_impl(const double* base, const std::int32_t* seg, const double* theta, std::size_t m, const Out& o,
                        unsigned char* bad) {
  constexpr int per = kIsJet<S> ? 9 : 3;
  std::size_t nbad = 0;
  for (std::size_t p0 = 0; p0 < m; p0 += L) {
    const int n = m - p0 < static_cast<std::size_t>(L) ? static_cast<int>(m - p0) : L;
    double buf[4 + per][L];
    for (int l = 0; l < L; ++l) {
      const std::size_t pp = p0 + static_cast<std::size_t>(l < n ? l : n - 1);
      const double* q = base + 4 * static_cast<std::size_t>(seg[pp]);
      const double* th = theta + per * pp;
      for (int e = 0; e < 4; ++e) buf[e][l] = q[e];
      for (int e = 0; e < per; ++e) buf[4 + e][l] = 0.5 * th[e];
    }
    const Q4<vd> b{load(buf[0]), load(buf[1]), load(buf[2]), load(buf[3])};
    S v[3];
    for (int c = 0; c < 3; ++c) {
      if constexpr (kIsJet<S>) {
        v[c] = S{load(buf[4 + c]), load(buf[7 + c]), load(buf[10 + c])};
      } else {
        v[c] = load(buf[4 + c]);
      }
    }
    const S z = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    const vm far = value(z) > 4.0;  // |theta| > 4: outside the series' range
    S co, si;
    cos_sinc(z, co, si);
    store(mul(b, Q4<S>{co, si * v[0], si * v[1], si * v[2]}), n, o, p0);
    for (int l = 0; l < n; ++l) {
      bad[p0 + static_cast<std::size_t>(l)] = far[l] ? 1 : 0;
      nbad += far[l] ? 1 : 0;
    }
  }
  return nbad;
}

}  // namespace

std::size_t bezier(int k, const double* ctrl, const double* half, const std::int32_t* seg, const double* u,
                   std::size_t m, double* out, unsigned char* bad) {
  return bezier_impl<true, vd>(k, ctrl, half, seg, u, 0.0, m, Out{0, out, nullptr, nullptr}, bad);
}

std::size_t bezier_jets(int k, const double* ctrl, const double* half, const std::int32_t* seg, const double* u,
                        double dudt, std::size_t m, int order, double* value, double* velocity, double* acceleration,
                        unsigned char* bad) {
  return bezier_impl<true, T4>(k, ctrl, half, seg, u, dudt, m, Out{order, value, velocity, acceleration}, bad);
}

std::size_t slerp_bezier_jets(int k, const double* ctrl, const double* half, const std::int32_t* seg,
                              const double* u, double dudt, std::size_t m, int order, double* value,
                              double* velocity, double* acceleration, unsigned char* bad) {
  const Out o{order, value, velocity, acceleration};
  return order == 0 ? bezier_impl<false, vd>(k, ctrl, half, seg, u, dudt, m, o, bad)
                    : bezier_impl<false, T4>(k, ctrl, half, seg, u, dudt, m, o, bad);
}

std::size_t squad_jets(const double* ctrl, const double* half, const std::int32_t* seg, const double* u, double dudt,
                       std::size_t m, int order, double* value, double* velocity, double* acceleration,
                       unsigned char* bad) {
  const Out o{order, value, velocity, acceleration};
  return order == 0 ? squad_impl<vd>(ctrl, half, seg, u, dudt, m, o, bad)
                    : squad_impl<T4>(ctrl, half, seg, u, dudt, m, o, bad);
}

std::size_t rotvec(const double* base, const std::int32_t* seg, const double* theta, std::size_t m, double* out,
                   unsigned char* bad) {
  return rotvec_impl<vd>(base, seg, theta, m, Out{0, out, nullptr, nullptr}, bad);
}

std::size_t rotvec_jets(const double* base, const std::int32_t* seg, const double* theta, std::size_t m, int order,
                        double* value, double* velocity, double* acceleration, unsigned char* bad) {
  return rotvec_impl<T4>(base, seg, theta, m, Out{order, value, velocity, acceleration}, bad);
}

}  // namespace riembez::so3k::RIEMBEZ_KERNEL_NS
