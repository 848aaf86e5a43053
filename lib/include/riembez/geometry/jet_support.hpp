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
}  // namespace riembez
