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

std::pair<int, double> locate_piece(const std::vector<double>& knots, double t, Side side) {
  const int S = static_cast<int>(knots.size()) - 1;
  if (S < 1) throw MethodError("locate_piece: need at least two knots");
  const double a = knots.front(), b = knots.back();
  // Knot snapping tolerance: 1e-12 of the span plus a few ulps of the times
  // themselves (times like 1e9 s carry absolute rounding of ~1e-7).
  const double tol =
      1e-12 * (b - a) + 4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(a), std::abs(b));
  if (!(t >= a - tol && t <= b + tol)) {
    std::ostringstream os;
    os.precision(17);
    os << "t = " << t << " is outside [" << a << ", " << b << "]";
    throw MethodError(os.str());
  }
  int i = static_cast<int>(std::upper_bound(knots.begin(), knots.end(), t) - knots.begin()) - 1;
  i = std::clamp(i, 0, S - 1);
  int knot = -1;
  if (std::abs(t - knots[i]) <= tol) knot = i;
  else if (std::abs(t - knots[i + 1]) <= tol) knot = i + 1;
  if (knot >= 0) i = std::clamp(side == Side::Left ? knot - 1 : knot, 0, S - 1);
  return {i, t - knots[i]};
}

}  // namespace so3
}  // namespace riembez
