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

}  // namespace so3
}  // namespace riembez
