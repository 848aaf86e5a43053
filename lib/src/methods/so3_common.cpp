// The shared pieces of the SO(3)-only methods (so3_methods.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "riembez/core/error.hpp"
#include "riembez/methods/so3_methods.hpp"
#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/geometry/special_orthogonal.hpp"

namespace riembez {

namespace so3 {

void require_so3(const Manifold& M, const std::string& method) {
  if (!(M.is<SpecialOrthogonal>() && M.rows() == 3))
    throw MethodError(method + " works on SO(3) only, got " + M.name());
}

void QuaternionKernelCurve::set_knots(double t0, double dt, std::size_t segments, const std::vector<double>& times) {
  dt_ = dt;
  knots_.clear();
  steps_.clear();
  if (times.empty()) {
    for (std::size_t i = 0; i <= segments; ++i) knots_.push_back(t0 + dt * static_cast<double>(i));
    return;
  }
  if (times.size() != segments + 1) throw MethodError("QuaternionKernelCurve: need one time per key");
  knots_ = times;
  for (std::size_t i = 0; i < segments; ++i) steps_.push_back(times[i + 1] - times[i]);
}

void QuaternionKernelCurve::evaluate_batch(const double* ts, std::size_t m, double* out) const {
  jet_batch(ts, m, 0, Side::Right, out, nullptr, nullptr);
}

void QuaternionKernelCurve::jet_batch(const double* ts, std::size_t m, int order, Side side, double* value,
                                      double* velocity, double* acceleration) const {
  constexpr std::size_t kChunk = 256;
  const auto scalar = [&](std::size_t k) {
    if (order == 0) {
      const Mat R = evaluate(ts[k]);
      std::copy(R.data(), R.data() + 9, value + 9 * k);
    } else {
      store_jet(jet(ts[k], side), k, order, value, velocity, acceleration);
    }
  };
  // Uniform knots: the kernel differentiates in t itself (du/dt = 1/dt).
  // Non-uniform: in u, then each point is scaled by its own 1/h_i.
  const bool uniform = steps_.empty();
  std::int32_t seg[kChunk];
  double u[kChunk], inv_h[kChunk];
  std::size_t where[kChunk];
  unsigned char bad[kChunk];
  std::vector<double> buf(27 * kChunk);
  double *bv = buf.data(), *bd = bv + 9 * kChunk, *bdd = bd + 9 * kChunk;
  for (std::size_t c0 = 0; c0 < m; c0 += kChunk) {
    const std::size_t c1 = std::min(m, c0 + kChunk);
    std::size_t n = 0;
    for (std::size_t k = c0; k < c1; ++k) {
      const auto [i, tau] = knots::locate_piece(knots_, ts[k], side);
      const std::size_t si = static_cast<std::size_t>(i);
      const std::int32_t s = slot_[si];
      if (s < 0) {
        scalar(k);
        continue;
      }
      seg[n] = s;
      u[n] = tau / step(si);
      inv_h[n] = 1.0 / step(si);
      where[n++] = k;
    }
    if (n == 0) continue;
    kernel(seg, u, n, uniform ? 1.0 / dt_ : 1.0, order, bv, bd, bdd, bad);
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t k = where[j];
      if (bad[j]) {
        scalar(k);
        continue;
      }
      std::copy(bv + 9 * j, bv + 9 * (j + 1), value + 9 * k);
      if (order >= 1) std::copy(bd + 9 * j, bd + 9 * (j + 1), velocity + 9 * k);
      if (order >= 2) std::copy(bdd + 9 * j, bdd + 9 * (j + 1), acceleration + 9 * k);
      if (!uniform && order >= 1) {
        // u = (t - t_i)/h_i is affine in t: d/dt = (1/h_i) d/du, and the
        // covariant acceleration takes the square.
        const double s = inv_h[j];
        for (std::size_t e = 0; e < 9; ++e) velocity[9 * k + e] *= s;
        if (order >= 2)
          for (std::size_t e = 0; e < 9; ++e) acceleration[9 * k + e] *= s * s;
      }
    }
  }
}

}  // namespace so3
}  // namespace riembez
