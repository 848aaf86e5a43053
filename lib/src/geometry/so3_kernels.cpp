// Run-time choice between the kernel builds (so3_kernels_impl.inc).
#include "riembez/geometry/so3_kernels.hpp"

#include <atomic>
#include <cmath>

namespace riembez::so3k {

#define RIEMBEZ_KERNEL_DECLS                                                                                   \
  std::size_t bezier(int k, const double* ctrl, const double* half, const std::int32_t* seg, const double* u, \
                     std::size_t m, double* out, unsigned char* bad);                                          \
  std::size_t rotvec(const double* base, const std::int32_t* seg, const double* theta, std::size_t m,         \
                     double* out, unsigned char* bad);                                                         \
  std::size_t bezier_jets(int k, const double* ctrl, const double* half, const std::int32_t* seg,              \
                          const double* u, double dudt, std::size_t m, int order, double* value,               \
                          double* velocity, double* acceleration, unsigned char* bad);                         \
  std::size_t rotvec_jets(const double* base, const std::int32_t* seg, const double* theta, std::size_t m,    \
                          int order, double* value, double* velocity, double* acceleration, unsigned char* bad); \
  std::size_t slerp_bezier_jets(int k, const double* ctrl, const double* half, const std::int32_t* seg,        \
                                const double* u, double dudt, std::size_t m, int order, double* value,         \
                                double* velocity, double* acceleration, unsigned char* bad);                   \
  std::size_t squad_jets(const double* ctrl, const double* half, const std::int32_t* seg, const double* u,     \
                         double dudt, std::size_t m, int order, double* value, double* velocity,               \
                         double* acceleration, unsigned char* bad);
namespace generic {
RIEMBEZ_KERNEL_DECLS
}
#if defined(RIEMBEZ_HAVE_AVX2_KERNELS)
namespace avx2 {
RIEMBEZ_KERNEL_DECLS
}
#endif
#undef RIEMBEZ_KERNEL_DECLS

namespace {
bool avx2_available() {
#if defined(RIEMBEZ_HAVE_AVX2_KERNELS)
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}
std::atomic<Isa>& current() {
  static std::atomic<Isa> isa{avx2_available() ? Isa::Avx2 : Isa::Generic};
  return isa;
}
}  // namespace

bool half_log(double w, double x, double y, double z, bool short_arc, double out[4]) {
  if (short_arc && w < 0.0) w = -w, x = -x, y = -y, z = -z;
  if (w < 5e-7) return false;
  const double s = std::sqrt(x * x + y * y + z * z);
  const double alpha = std::atan2(s, w);
  const double f = s < 1e-8 ? 1.0 / w : alpha / s;  // atan2(s,w)/s = (1 - s^2/3 ...)/w
  out[0] = f * x, out[1] = f * y, out[2] = f * z, out[3] = s < 1e-8 ? s / w : alpha;
  return true;
}

Isa active_isa() { return current().load(std::memory_order_relaxed); }

bool set_isa(Isa isa) {
  if (isa == Isa::Avx2 && !avx2_available()) return false;
  current().store(isa, std::memory_order_relaxed);
  return true;
}

const char* isa_name(Isa isa) { return isa == Isa::Avx2 ? "avx2+fma" : "generic"; }

std::size_t bezier(int k, const double* ctrl, const double* half, const std::int32_t* seg, const double* u,
                   std::size_t m, double* out, unsigned char* bad) {
#if defined(RIEMBEZ_HAVE_AVX2_KERNELS)
  if (active_isa() == Isa::Avx2) return avx2::bezier(k, ctrl, half, seg, u, m, out, bad);
#endif
  return generic::bezier(k, ctrl, half, seg, u, m, out, bad);
}

std::size_t rotvec(const double* base, const std::int32_t* seg, const double* theta, std::size_t m, double* out,
                   unsigned char* bad) {
#if defined(RIEMBEZ_HAVE_AVX2_KERNELS)
  if (active_isa() == Isa::Avx2) return avx2::rotvec(base, seg, theta, m, out, bad);
#endif
  return generic::rotvec(base, seg, theta, m, out, bad);
}

std::size_t bezier_jets(int k, const double* ctrl, const double* half, const std::int32_t* seg, const double* u,
                        double dudt, std::size_t m, int order, double* value, double* velocity, double* acceleration,
                        unsigned char* bad) {
#if defined(RIEMBEZ_HAVE_AVX2_KERNELS)
  if (active_isa() == Isa::Avx2)
    return avx2::bezier_jets(k, ctrl, half, seg, u, dudt, m, order, value, velocity, acceleration, bad);
#endif
  return generic::bezier_jets(k, ctrl, half, seg, u, dudt, m, order, value, velocity, acceleration, bad);
}

std::size_t rotvec_jets(const double* base, const std::int32_t* seg, const double* theta, std::size_t m, int order,
                        double* value, double* velocity, double* acceleration, unsigned char* bad) {
#if defined(RIEMBEZ_HAVE_AVX2_KERNELS)
  if (active_isa() == Isa::Avx2) return avx2::rotvec_jets(base, seg, theta, m, order, value, velocity, acceleration, bad);
#endif
  return generic::rotvec_jets(base, seg, theta, m, order, value, velocity, acceleration, bad);
}

std::size_t slerp_bezier_jets(int k, const double* ctrl, const double* half, const std::int32_t* seg,
                              const double* u, double dudt, std::size_t m, int order, double* value,
                              double* velocity, double* acceleration, unsigned char* bad) {
#if defined(RIEMBEZ_HAVE_AVX2_KERNELS)
  if (active_isa() == Isa::Avx2)
    return avx2::slerp_bezier_jets(k, ctrl, half, seg, u, dudt, m, order, value, velocity, acceleration, bad);
#endif
  return generic::slerp_bezier_jets(k, ctrl, half, seg, u, dudt, m, order, value, velocity, acceleration, bad);
}

std::size_t squad_jets(const double* ctrl, const double* half, const std::int32_t* seg, const double* u, double dudt,
                       std::size_t m, int order, double* value, double* velocity, double* acceleration,
                       unsigned char* bad) {
#if defined(RIEMBEZ_HAVE_AVX2_KERNELS)
  if (active_isa() == Isa::Avx2)
    return avx2::squad_jets(ctrl, half, seg, u, dudt, m, order, value, velocity, acceleration, bad);
#endif
  return generic::squad_jets(ctrl, half, seg, u, dudt, m, order, value, velocity, acceleration, bad);
}

}  // namespace riembez::so3k
