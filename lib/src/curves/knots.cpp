// The knot locators of knots.hpp.
#include "riembez/curves/knots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "riembez/core/error.hpp"

namespace riembez::knots {

int segment_at_knot(int knot, Side side, int segments) {
  return std::clamp(side == Side::Left ? knot - 1 : knot, 0, segments - 1);
}

std::pair<int, double> locate_uniform(double t0, double dt, int segments, double t, Side side,
                                      const std::string& who) {
  const double t_end = t0 + dt * static_cast<double>(segments);
  if (!(t >= t0 - 1e-12 * std::max(1.0, std::abs(t0)) && t <= t_end + 1e-12 * std::max(1.0, std::abs(t_end))))
    throw OutOfRangeError(t, t0, t_end, who);
  const double x = (t - t0) / dt;
  const double r = std::round(x);
  if (std::abs(x - r) <= 1e-12 * std::max(1.0, std::abs(x))) {
    const int i = segment_at_knot(static_cast<int>(r), side, segments);
    return {i, static_cast<double>(static_cast<int>(r) - i)};
  }
  const int i = std::clamp(static_cast<int>(std::floor(x)), 0, segments - 1);
  return {i, x - i};
}

double piece_tolerance(double a, double b) {
  return 1e-12 * (b - a) + 4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(a), std::abs(b));
}

std::pair<int, double> locate_piece(const std::vector<double>& knots, double t, Side side) {
  const int S = static_cast<int>(knots.size()) - 1;
  if (S < 1) throw MethodError("locate_piece: need at least two knots");
  const double a = knots.front(), b = knots.back();
  const double tol = piece_tolerance(a, b);
  if (!(t >= a - tol && t <= b + tol)) throw OutOfRangeError(t, a, b);
  int i = static_cast<int>(std::upper_bound(knots.begin(), knots.end(), t) - knots.begin()) - 1;
  i = std::clamp(i, 0, S - 1);
  int knot = -1;
  if (std::abs(t - knots[i]) <= tol) knot = i;
  else if (std::abs(t - knots[i + 1]) <= tol) knot = i + 1;
  if (knot >= 0) i = segment_at_knot(knot, side, S);
  return {i, t - knots[i]};
}

std::pair<int, double> locate_unit(const std::vector<double>& knots, double t, Side side) {
  const auto [i, tau] = locate_piece(knots, t, side);
  const double a = knots[static_cast<std::size_t>(i)], b = knots[static_cast<std::size_t>(i) + 1];
  const double tol = piece_tolerance(knots.front(), knots.back());
  if (std::abs(tau) <= tol) return {i, 0.0};
  if (std::abs(t - b) <= tol) return {i, 1.0};
  return {i, std::clamp(tau / (b - a), 0.0, 1.0)};
}

}  // namespace riembez::knots

namespace riembez {

namespace {
std::string out_of_range_message(double t, double a, double b, const std::string& who) {
  std::ostringstream os;
  os.precision(17);
  os << (who.empty() ? "" : who + ": ") << "t = " << t << " is outside [" << a << ", " << b << "]";
  return os.str();
}
}  // namespace

OutOfRangeError::OutOfRangeError(double t, double t_begin, double t_end, const std::string& who)
    : MethodError(out_of_range_message(t, t_begin, t_end, who)), t_(t), t_begin_(t_begin), t_end_(t_end) {}

}  // namespace riembez
