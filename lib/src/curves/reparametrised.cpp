#include "riembez/curves/reparametrised.hpp"

#include <algorithm>
#include <cmath>

#include "riembez/core/error.hpp"

namespace riembez {

UnitKnotCurve::UnitKnotCurve(std::shared_ptr<const Curve> base, std::vector<double> times)
    : base_(std::move(base)), times_(std::move(times)) {
  if (!base_) throw Error("UnitKnotCurve: no curve");
  const double N = static_cast<double>(times_.size()) - 1.0;
  // To rounding: a grid curve's end is h M with h = 1 / K, M = N K.
  if (times_.size() < 2 || std::abs(base_->t_begin()) > 1e-12 * N || std::abs(base_->t_end() - N) > 1e-12 * N)
    throw MethodError("UnitKnotCurve: the curve must live on [0, N] for N + 1 times");
  for (std::size_t i = 1; i < times_.size(); ++i)
    if (!(times_[i] > times_[i - 1])) throw MethodError("UnitKnotCurve: the times must be strictly increasing");
}

std::pair<double, double> UnitKnotCurve::unit_time(double t, Side side) const {
  const auto [i, tau] = knots::locate_piece(times_, t, side);
  const double h = times_[static_cast<std::size_t>(i) + 1] - times_[static_cast<std::size_t>(i)];
  const double tol = knots::piece_tolerance(times_.front(), times_.back());
  // Exactly the unit knot at a data knot, so that the base takes its knot
  // rule (and its side) there.
  double u = static_cast<double>(i) + std::clamp(tau / h, 0.0, 1.0);
  if (std::abs(tau) <= tol) u = static_cast<double>(i);
  else if (std::abs(tau - h) <= tol) u = static_cast<double>(i) + 1.0;
  return {u, 1.0 / h};
}

Mat UnitKnotCurve::evaluate(double t) const { return base_->evaluate(unit_time(t, Side::Right).first); }

void UnitKnotCurve::evaluate_batch(const double* ts, std::size_t m, double* out) const {
  std::vector<double> us(m);
  for (std::size_t k = 0; k < m; ++k) us[k] = unit_time(ts[k], Side::Right).first;
  base_->evaluate_batch(us.data(), m, out);
}

void UnitKnotCurve::jet_batch(const double* ts, std::size_t m, int order, Side side, double* value, double* velocity,
                              double* acceleration) const {
  std::vector<double> us(m), scale(m);
  for (std::size_t k = 0; k < m; ++k) std::tie(us[k], scale[k]) = unit_time(ts[k], side);
  base_->jet_batch(us.data(), m, order, side, value, velocity, acceleration);
  const std::size_t p = static_cast<std::size_t>(manifold().rows()) * static_cast<std::size_t>(manifold().cols());
  for (std::size_t k = 0; k < m; ++k) {
    if (order >= 1)
      for (std::size_t e = 0; e < p; ++e) velocity[k * p + e] *= scale[k];
    if (order >= 2)
      for (std::size_t e = 0; e < p; ++e) acceleration[k * p + e] *= scale[k] * scale[k];
  }
}

CurveJet UnitKnotCurve::jet(double t, Side side) const {
  const auto [u, s] = unit_time(t, side);
  CurveJet j = base_->jet(u, side);
  j.velocity *= s;
  j.acceleration *= s * s;
  return j;
}

}  // namespace riembez
