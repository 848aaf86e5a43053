#include "riembez/curves/curve.hpp"

#include <algorithm>

namespace riembez {

void Curve::evaluate_batch(const double* ts, std::size_t m, double* out) const {
  const std::size_t p = static_cast<std::size_t>(manifold().rows()) * static_cast<std::size_t>(manifold().cols());
  for (std::size_t k = 0; k < m; ++k) {
    const Mat v = evaluate(ts[k]);
    std::copy(v.data(), v.data() + p, out + k * p);
  }
}

std::vector<Mat> Curve::evaluate_batch(const std::vector<double>& ts) const {
  const int r = manifold().rows(), c = manifold().cols();
  std::vector<double> flat(ts.size() * static_cast<std::size_t>(r) * static_cast<std::size_t>(c));
  evaluate_batch(ts.data(), ts.size(), flat.data());
  std::vector<Mat> out;
  out.reserve(ts.size());
  for (std::size_t k = 0; k < ts.size(); ++k)
    out.push_back(Eigen::Map<const Mat>(flat.data() + k * static_cast<std::size_t>(r * c), r, c));
  return out;
}

}  // namespace riembez
