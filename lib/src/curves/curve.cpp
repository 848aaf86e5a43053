#include "riembez/curves/curve.hpp"

#include <algorithm>
#include <string>

#include "riembez/core/error.hpp"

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

void Curve::jet_batch(const double* ts, std::size_t m, int order, Side side, double* value, double* velocity,
                      double* acceleration) const {
  if (order == 0) {
    evaluate_batch(ts, m, value);
    return;
  }
  for (std::size_t k = 0; k < m; ++k) store_jet(jet(ts[k], side), k, order, value, velocity, acceleration);
}

void store_jet(const CurveJet& j, std::size_t k, int order, double* value, double* velocity, double* acceleration) {
  const std::size_t p = static_cast<std::size_t>(j.value.size());
  std::copy(j.value.data(), j.value.data() + p, value + k * p);
  if (order >= 1) std::copy(j.velocity.data(), j.velocity.data() + p, velocity + k * p);
  if (order >= 2) std::copy(j.acceleration.data(), j.acceleration.data() + p, acceleration + k * p);
}

CurveSamples Curve::evaluate_batch(const std::vector<double>& ts, int order, Side side) const {
  if (order < 0 || order > 2)
    throw InputError("derivative order", "must be 0, 1 or 2, got " + std::to_string(order));
  CurveSamples s;
  s.rows = manifold().rows();
  s.cols = manifold().cols();
  s.order = order;
  s.times = ts;
  const std::size_t n = ts.size() * s.stride();
  s.value.resize(n);
  if (order >= 1) s.velocity.resize(n);
  if (order >= 2) s.acceleration.resize(n);
  jet_batch(ts.data(), ts.size(), order, side, s.value.data(), order >= 1 ? s.velocity.data() : nullptr,
            order >= 2 ? s.acceleration.data() : nullptr);
  return s;
}

void so3_body_rates(const CurveSamples& s, double* rates, double* accelerations) {
  if (s.rows != 3 || s.cols != 3) throw InputError("angular rates", "are defined on SO(3) only");
  if (rates && s.order < 1) throw InputError("angular rates", "need samples of order >= 1");
  if (accelerations && s.order < 2) throw InputError("angular accelerations", "need samples of order 2");
  // vee of R^T X for a tangent vector X at R: (R^T X)(2,1) etc. of the skew
  // part, from the columns of R and X without forming the product.
  const auto vee_rt = [](const double* R, const double* X, double* w) {
    const auto dot = [&](int a, int b) {  // column a of R . column b of X = (R^T X)(a, b)
      return R[3 * a] * X[3 * b] + R[3 * a + 1] * X[3 * b + 1] + R[3 * a + 2] * X[3 * b + 2];
    };
    w[0] = 0.5 * (dot(2, 1) - dot(1, 2));
    w[1] = 0.5 * (dot(0, 2) - dot(2, 0));
    w[2] = 0.5 * (dot(1, 0) - dot(0, 1));
  };
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double* R = s.value.data() + 9 * k;
    if (rates) vee_rt(R, s.velocity.data() + 9 * k, rates + 3 * k);
    if (accelerations) vee_rt(R, s.acceleration.data() + 9 * k, accelerations + 3 * k);
  }
}

}  // namespace riembez
