#include "riembez/curves/extrapolation.hpp"

#include <algorithm>

#include "riembez/core/error.hpp"

namespace riembez {

Extrapolation parse_extrapolation(const std::string& text, const std::string& where) {
  if (text == "error") return Extrapolation::Error;
  if (text == "clamp") return Extrapolation::Clamp;
  if (text == "geodesic") return Extrapolation::Geodesic;
  throw InputError(where, "expected error, clamp or geodesic, got '" + text + "'");
}

std::string to_string(Extrapolation e) {
  switch (e) {
    case Extrapolation::Error: return "error";
    case Extrapolation::Clamp: return "clamp";
    case Extrapolation::Geodesic: return "geodesic";
  }
  return "?";
}

ExtrapolatedCurve::ExtrapolatedCurve(std::shared_ptr<const Curve> base, Extrapolation policy)
    : base_(std::move(base)), policy_(policy) {
  if (!base_) throw Error("ExtrapolatedCurve: no curve");
  tol_ = knots::piece_tolerance(base_->t_begin(), base_->t_end());
  if (policy_ != Extrapolation::Error) {
    start_ = base_->jet(base_->t_begin(), Side::Right);
    end_ = base_->jet(base_->t_end(), Side::Left);
    // The values the curve itself gives there (a composite returns its end
    // points exactly; a jet's value may carry the jet path's rounding).
    start_.value = base_->evaluate(base_->t_begin());
    end_.value = base_->evaluate(base_->t_end());
  }
}

int ExtrapolatedCurve::where(double t) const {
  const double a = base_->t_begin(), b = base_->t_end();
  if (t >= a - tol_ && t <= b + tol_) return 0;
  if (policy_ == Extrapolation::Error) throw OutOfRangeError(t, a, b);
  if (t < a) return -1;
  if (t > b) return 1;
  throw OutOfRangeError(t, a, b);  // NaN
}

CurveJet ExtrapolatedCurve::outside(double t, int side) const {
  const CurveJet& e = side < 0 ? start_ : end_;
  const Manifold& M = base_->manifold();
  if (policy_ == Extrapolation::Clamp)
    return {e.value, Mat::Zero(e.value.rows(), e.value.cols()), Mat::Zero(e.value.rows(), e.value.cols())};
  // Exp_c(tau v) on a Taylor2 tau: its jet in normal coordinates at the point.
  const double tau = t - (side < 0 ? base_->t_begin() : base_->t_end());
  const MatT2 c = to_taylor2(e.value);
  MatT2 v = to_taylor2(e.velocity);
  const Taylor2 s = Taylor2::variable(tau);
  for (Eigen::Index j = 0; j < v.cols(); ++j)
    for (Eigen::Index i = 0; i < v.rows(); ++i) v(i, j) = v(i, j) * s;
  const MatT2 g = M.exp(c, v);
  const Mat value = taylor2_part(g, 0);
  const MatT2 xi = M.log(to_taylor2(value), g);
  return {value, taylor2_part(xi, 1), taylor2_part(xi, 2)};
}

Mat ExtrapolatedCurve::evaluate(double t) const {
  const int w = where(t);
  if (w == 0) return base_->evaluate(std::clamp(t, base_->t_begin(), base_->t_end()));
  return outside(t, w).value;
}

void ExtrapolatedCurve::evaluate_batch(const double* ts, std::size_t m, double* out) const {
  jet_batch(ts, m, 0, Side::Right, out, nullptr, nullptr);
}

void ExtrapolatedCurve::jet_batch(const double* ts, std::size_t m, int order, Side side, double* value,
                                  double* velocity, double* acceleration) const {
  // Runs of times inside the span go to the wrapped curve's batch path in
  // one call each; the rest are the policy's.
  const std::size_t p = static_cast<std::size_t>(manifold().rows()) * static_cast<std::size_t>(manifold().cols());
  std::vector<double> run;
  std::size_t k = 0;
  while (k < m) {
    const int w = where(ts[k]);
    if (w != 0) {
      store_jet(outside(ts[k], w), k, order, value, velocity, acceleration);
      ++k;
      continue;
    }
    std::size_t e = k;
    run.clear();
    while (e < m && where(ts[e]) == 0) run.push_back(std::clamp(ts[e++], base_->t_begin(), base_->t_end()));
    const auto at = [&](double* a) { return a ? a + k * p : nullptr; };
    if (order == 0)
      base_->evaluate_batch(run.data(), run.size(), value + k * p);
    else
      base_->jet_batch(run.data(), run.size(), order, side, value + k * p, at(velocity), at(acceleration));
    k = e;
  }
}

CurveJet ExtrapolatedCurve::jet(double t, Side side) const {
  const int w = where(t);
  if (w == 0) return base_->jet(std::clamp(t, base_->t_begin(), base_->t_end()), side);
  return outside(t, w);
}

}  // namespace riembez
