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

struct Q4 {
  vd w, x, y, z;
};

inline Q4 mul(const Q4& a, const Q4& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
/// conj(a) * b
inline Q4 conj_mul(const Q4& a, const Q4& b) {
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
inline void cos_sinc(vd z, vd& c, vd& s) {
  c = splat(kCoef.cos[kTrig - 1]);
  s = splat(kCoef.sinc[kTrig - 1]);
  for (int k = kTrig - 2; k >= 0; --k) {
    c = c * z + kCoef.cos[k];
    s = s * z + kCoef.sinc[k];
  }
}

/// atan(t)/t from z = t^2 (t <= 0.2).
inline vd atan_over(vd z) {
  vd p = splat(kCoef.atan[kAtan - 1]);
  for (int k = kAtan - 2; k >= 0; --k) p = p * z + kCoef.atan[k];
  return p;
}

/// For r = (w, v) with w >= 0 (any scale): alpha = atan2(|v|, w) and
/// alpha / |v| (-> 1/w at v = 0), by three half-angle steps.
inline void angle_and_ratio(const Q4& r, vd& alpha, vd& ratio) {
  const vd s2 = r.x * r.x + r.y * r.y + r.z * r.z;
  const vd s = vsqrt(s2);
  const vd d0 = r.w + vsqrt(r.w * r.w + s2);  // tan(alpha/2) = s / d0
  const vd t1 = s / d0;
  const vd d1 = 1.0 + vsqrt(1.0 + t1 * t1);  // tan(alpha/4) = t1 / d1
  const vd t2 = t1 / d1;
  const vd d2 = 1.0 + vsqrt(1.0 + t2 * t2);  // tan(alpha/8) = t2 / d2
  const vd t3 = t2 / d2;
  const vd p = atan_over(t3 * t3);
  alpha = 8.0 * t3 * p;
  ratio = 8.0 * p / (d0 * d1 * d2);
}

/// Column-major rotation matrix of q / |q| at out (9 doubles per lane), for
/// the first n lanes.
inline void store_rotation(const Q4& q, int n, double* out) {
  const vd inv = 1.0 / (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  const vd ww = q.w * q.w, xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const vd xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z, wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  const vd two = 2.0 * inv;
  const vd m[9] = {(ww + xx - yy - zz) * inv, (xy + wz) * two, (xz - wy) * two,   // column 0
                   (xy - wz) * two, (ww - xx + yy - zz) * inv, (yz + wx) * two,   // column 1
                   (xz + wy) * two, (yz - wx) * two, (ww - xx - yy + zz) * inv};  // column 2
  for (int l = 0; l < n; ++l)
    for (int e = 0; e < 9; ++e) out[9 * l + e] = m[e][l];
}

}  // namespace

std::size_t bezier(int k, const double* ctrl, const double* half, const std::int32_t* seg, const double* u,
                   std::size_t m, double* out, unsigned char* bad) {
  std::size_t nbad = 0;
  Q4 level[8];
  for (std::size_t p0 = 0; p0 < m; p0 += L) {
    const int n = m - p0 < static_cast<std::size_t>(L) ? static_cast<int>(m - p0) : L;
    std::size_t lane[L];  // the point of each lane (the last one repeated in a short block)
    double ub[L];
    for (int l = 0; l < L; ++l) {
      lane[l] = static_cast<std::size_t>(seg[p0 + static_cast<std::size_t>(l < n ? l : n - 1)]);
      ub[l] = u[p0 + static_cast<std::size_t>(l < n ? l : n - 1)];
    }
    const vd uu = load(ub);
    // First level: level_j = q_j Exp(u h_j), h_j precomputed.
    for (int j = 0; j < k; ++j) {
      double b[8][L];
      for (int l = 0; l < L; ++l) {
        const double* c = ctrl + 4 * static_cast<std::size_t>(k) * lane[l] + 4 * static_cast<std::size_t>(j);
        const double* h = half + 4 * static_cast<std::size_t>(k) * lane[l] + 4 * static_cast<std::size_t>(j);
        for (int e = 0; e < 4; ++e) b[e][l] = c[e], b[4 + e][l] = h[e];
      }
      const Q4 q{load(b[0]), load(b[1]), load(b[2]), load(b[3])};
      const vd a = uu * load(b[7]);
      vd co, si;
      cos_sinc(a * a, co, si);
      const vd f = uu * si;
      level[j] = mul(q, Q4{co, f * load(b[4]), f * load(b[5]), f * load(b[6])});
    }
    // Later levels: level_j = level_j Exp(u Log(level_j* level_{j+1})).
    vm cut = {0, 0, 0, 0};
    for (int mm = k - 1; mm >= 1; --mm) {
      for (int j = 0; j < mm; ++j) {
        Q4 r = conj_mul(level[j], level[j + 1]);
        const vm neg = r.w < 0.0;
        r = {neg ? -r.w : r.w, neg ? -r.x : r.x, neg ? -r.y : r.y, neg ? -r.z : r.z};
        cut |= r.w < 5e-7;  // rotation angle within 1e-6 of pi: the generic path decides
        vd alpha, ratio;
        angle_and_ratio(r, alpha, ratio);
        const vd a = uu * alpha;
        vd co, si;
        cos_sinc(a * a, co, si);
        const vd f = uu * ratio * si;
        level[j] = mul(level[j], Q4{co, f * r.x, f * r.y, f * r.z});
      }
    }
    store_rotation(level[0], n, out + 9 * p0);
    for (int l = 0; l < n; ++l) {
      bad[p0 + static_cast<std::size_t>(l)] = cut[l] ? 1 : 0;
      nbad += cut[l] ? 1 : 0;
    }
  }
  return nbad;
}

std::size_t rotvec(const double* base, const std::int32_t* seg, const double* theta, std::size_t m, double* out,
                   unsigned char* bad) {
  std::size_t nbad = 0;
  for (std::size_t p0 = 0; p0 < m; p0 += L) {
    const int n = m - p0 < static_cast<std::size_t>(L) ? static_cast<int>(m - p0) : L;
    double buf[7][L];
    for (int l = 0; l < L; ++l) {
      const std::size_t pp = p0 + static_cast<std::size_t>(l < n ? l : n - 1);
      const double* q = base + 4 * static_cast<std::size_t>(seg[pp]);
      const double* th = theta + 3 * pp;
      for (int e = 0; e < 4; ++e) buf[e][l] = q[e];
      for (int e = 0; e < 3; ++e) buf[4 + e][l] = 0.5 * th[e];
    }
    const Q4 b{load(buf[0]), load(buf[1]), load(buf[2]), load(buf[3])};
    const vd vx = load(buf[4]), vy = load(buf[5]), vz = load(buf[6]);
    const vd z = vx * vx + vy * vy + vz * vz;
    const vm far = z > 4.0;  // |theta| > 4: outside the series' range
    vd co, si;
    cos_sinc(z, co, si);
    store_rotation(mul(b, Q4{co, si * vx, si * vy, si * vz}), n, out + 9 * p0);
    for (int l = 0; l < n; ++l) {
      bad[p0 + static_cast<std::size_t>(l)] = far[l] ? 1 : 0;
      nbad += far[l] ? 1 : 0;
    }
  }
  return nbad;
}

}  // namespace riembez::so3k::RIEMBEZ_KERNEL_NS
