// Unit quaternion helpers (geometry/quaternion.hpp).
#include "riembez/geometry/quaternion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "riembez/core/error.hpp"

namespace riembez {
namespace quat {

Quaternion<double> bisect(const Quaternion<double>& p, const Quaternion<double>& q) {
  const Quaternion<double> s = p + q;
  const double n2 = dot(s, s);
  // |p + q|^2 = 2 (1 + p.q): zero only for q = -p, where every great circle
  // through p and q bisects them.
  if (!(n2 > 1e-24)) throw MethodError("Bisect(p, q) is undefined for q = -p (antipodal quaternions)");
  return (1.0 / std::sqrt(n2)) * s;
}

Quaternion<double> from_rotation(const Mat& R) {
  if (R.rows() != 3 || R.cols() != 3) throw MethodError("from_rotation: need a 3 x 3 rotation matrix");
  // 4w^2 = 1 + tr R, 4x^2 = 1 + R00 - R11 - R22, ...; take the largest (it
  // is at least 1/4 of the total 4), then the others from the off-diagonal
  // combinations 4wx = R21 - R12, 4xy = R01 + R10, ... (Shepperd 1978).
  const double tr = R.trace();
  const double d[4] = {1.0 + tr, 1.0 + R(0, 0) - R(1, 1) - R(2, 2), 1.0 - R(0, 0) + R(1, 1) - R(2, 2),
                       1.0 - R(0, 0) - R(1, 1) + R(2, 2)};
  const int k = static_cast<int>(std::max_element(d, d + 4) - d);
  Quaternion<double> q;
  const double f = 0.5 / std::sqrt(d[k]);  // 1 / (4 * component)
  switch (k) {
    case 0:
      q = {0.5 * std::sqrt(d[0]), (R(2, 1) - R(1, 2)) * f, (R(0, 2) - R(2, 0)) * f, (R(1, 0) - R(0, 1)) * f};
      break;
    case 1:
      q = {(R(2, 1) - R(1, 2)) * f, 0.5 * std::sqrt(d[1]), (R(0, 1) + R(1, 0)) * f, (R(0, 2) + R(2, 0)) * f};
      break;
    case 2:
      q = {(R(0, 2) - R(2, 0)) * f, (R(0, 1) + R(1, 0)) * f, 0.5 * std::sqrt(d[2]), (R(1, 2) + R(2, 1)) * f};
      break;
    default:
      q = {(R(1, 0) - R(0, 1)) * f, (R(0, 2) + R(2, 0)) * f, (R(1, 2) + R(2, 1)) * f, 0.5 * std::sqrt(d[3])};
      break;
  }
  if (q.w < 0.0) q = -q;
  return normalized(q);
}

std::vector<Quaternion<double>> align_signs(const std::vector<Quaternion<double>>& q) {
  std::vector<Quaternion<double>> out = q;
  // q_{k-1}.q_k = cos(phi/2), phi the rotation angle between the two
  // rotations: phi within kCutLocusAngleTol of pi means |dot| below
  // sin(kCutLocusAngleTol/2) ~ kCutLocusAngleTol/2.
  const double tol = 0.5 * so::kCutLocusAngleTol;
  for (std::size_t k = 1; k < out.size(); ++k) {
    const double c = dot(out[k - 1], out[k]);
    if (std::abs(c) < tol) {
      std::ostringstream os;
      os << "consecutive rotations " << k - 1 << " and " << k
         << " are a rotation by pi apart (quaternion dot product " << c
         << "): the shortest path between them is not unique";
      throw CutLocusError(os.str(), to_rotation(out[k - 1]), to_rotation(out[k]));
    }
    if (c < 0.0) out[k] = -out[k];
  }
  return out;
}

std::vector<Quaternion<double>> aligned_quaternions(const std::vector<Mat>& rotations) {
  std::vector<Quaternion<double>> q;
  q.reserve(rotations.size());
  for (const Mat& R : rotations) q.push_back(from_rotation(R));
  return align_signs(q);
}

}  // namespace quat

}  // namespace riembez
