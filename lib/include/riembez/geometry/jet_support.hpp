#pragma once
// Lets ceres::Jet pass through the scalar-generic geometry: value_of() for
// Jets (nested Jets too). Include this before instantiating any riembez
// geometry template on ceres::Jet. Only the translation units that use
// Ceres include it (Ceres autodiff is slow to compile).
#include <ceres/jet.h>

#include "riembez/core/taylor2.hpp"

namespace riembez {
template <typename T, int N>
struct ScalarValue<ceres::Jet<T, N>> {
  static double get(const ceres::Jet<T, N>& x) { return ScalarValue<T>::get(x.a); }
};
template <typename T, int N>
struct InfinitesimalOrder<ceres::Jet<T, N>> {
  static constexpr int value = 1 + InfinitesimalOrder<T>::value;
};
}  // namespace riembez

namespace ceres {
/// asinh for Jets (H^d's log and distance use it): Ceres 2.1 (Debian 12)
/// has none. d asinh(a) = da / sqrt(1 + a^2).
template <typename T, int N>
inline Jet<T, N> asinh(const Jet<T, N>& f) {
  using std::asinh;
  using std::sqrt;
  return Jet<T, N>(asinh(f.a), f.v / sqrt(T(1.0) + f.a * f.a));
}
}  // namespace ceres
