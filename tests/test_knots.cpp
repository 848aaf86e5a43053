// The knot locators (riembez/curves/knots.hpp): the segment and local
// coordinate of a time, at knots from either side, at the ends, within
// rounding of a knot and of the span, and outside it.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "riembez/core/error.hpp"
#include "riembez/curves/knots.hpp"

namespace riembez {
namespace {

using knots::locate_piece;
using knots::locate_uniform;

void expect_at(std::pair<int, double> got, int segment, double local) {
  EXPECT_EQ(got.first, segment);
  EXPECT_EQ(got.second, local);
}

TEST(KnotsUniform, InteriorKnotsEndsAndSides) {
  // Knots 2, 2.5, 3, 3.5, 4 (dt = 0.5, four segments); u in grid units.
  const double t0 = 2.0, dt = 0.5;
  const int S = 4;
  expect_at(locate_uniform(t0, dt, S, 2.3, Side::Right, "t"), 0, (2.3 - 2.0) / 0.5);
  expect_at(locate_uniform(t0, dt, S, 2.3, Side::Left, "t"), 0, (2.3 - 2.0) / 0.5);
  // An interior knot: Left ends the segment before it, Right starts the next.
  expect_at(locate_uniform(t0, dt, S, 3.0, Side::Left, "t"), 1, 1.0);
  expect_at(locate_uniform(t0, dt, S, 3.0, Side::Right, "t"), 2, 0.0);
  // The ends have one segment whatever the side; t == t_N is the last
  // segment at u = 1 (also from the right).
  expect_at(locate_uniform(t0, dt, S, 2.0, Side::Left, "t"), 0, 0.0);
  expect_at(locate_uniform(t0, dt, S, 2.0, Side::Right, "t"), 0, 0.0);
  expect_at(locate_uniform(t0, dt, S, 4.0, Side::Left, "t"), 3, 1.0);
  expect_at(locate_uniform(t0, dt, S, 4.0, Side::Right, "t"), 3, 1.0);
}

TEST(KnotsUniform, SnapsWithinRoundingOfAKnotAndOfTheSpan) {
  const double t0 = 2.0, dt = 0.5;
  const int S = 4;
  // 1e-13 from a knot is the knot, exactly (u = 0 or 1, so curves return
  // their stored knot point); 1e-9 from it is not.
  expect_at(locate_uniform(t0, dt, S, 3.0 + 1e-13, Side::Right, "t"), 2, 0.0);
  expect_at(locate_uniform(t0, dt, S, 3.0 - 1e-13, Side::Left, "t"), 1, 1.0);
  const auto off = locate_uniform(t0, dt, S, 3.0 + 1e-9, Side::Left, "t");
  EXPECT_EQ(off.first, 2);
  EXPECT_GT(off.second, 0.0);
  // A rounding error outside the span is its end; more is an error naming
  // the caller.
  expect_at(locate_uniform(t0, dt, S, 4.0 + 1e-13, Side::Right, "t"), 3, 1.0);
  expect_at(locate_uniform(t0, dt, S, 2.0 - 1e-13, Side::Left, "t"), 0, 0.0);
  EXPECT_THROW(locate_uniform(t0, dt, S, 4.0 + 1e-9, Side::Right, "t"), MethodError);
  EXPECT_THROW(locate_uniform(t0, dt, S, 2.0 - 1e-9, Side::Right, "t"), MethodError);
  EXPECT_THROW(locate_uniform(t0, dt, S, std::nan(""), Side::Right, "t"), MethodError);
  try {
    locate_uniform(t0, dt, S, 5.0, Side::Right, "BezierSpline");
    ADD_FAILURE() << "no error";
  } catch (const MethodError& e) {
    EXPECT_EQ(std::string(e.what()), "BezierSpline: t = 5 is outside [2, 4]");
  }
}

TEST(KnotsUniform, RelativeSnappingOnLongGrids) {
  // On a grid of 10^6 segments x reaches 10^6: a knot is within 1e-12 x of
  // an integer, so x = 999999.9999 (1e-4 off the grid) is not snapped.
  const int S = 1000000;
  expect_at(locate_uniform(0.0, 1.0, S, 999999.9999, Side::Right, "t"), 999999, 999999.9999 - 999999.0);
  expect_at(locate_uniform(0.0, 1.0, S, 500000.0 + 1e-7, Side::Left, "t"), 499999, 1.0);
}

TEST(KnotsPiece, NonUniformKnotsSidesAndUnclampedOffsets) {
  const std::vector<double> k = {0.0, 0.5, 2.0, 2.25};
  expect_at(locate_piece(k, 1.0, Side::Right), 1, 0.5);
  expect_at(locate_piece(k, 2.0, Side::Left), 1, 1.5);
  expect_at(locate_piece(k, 2.0, Side::Right), 2, 0.0);
  expect_at(locate_piece(k, 0.0, Side::Left), 0, 0.0);
  expect_at(locate_piece(k, 2.25, Side::Right), 2, 0.25);
  expect_at(locate_piece(k, 2.25, Side::Left), 2, 0.25);
  // tau = t - t_i is not clamped: a time a rounding error past t_S keeps it.
  const double past = 2.25 + 1e-13;
  expect_at(locate_piece(k, past, Side::Right), 2, past - 2.0);
  EXPECT_THROW(locate_piece(k, 2.25 + 1e-9, Side::Right), MethodError);
  EXPECT_THROW(locate_piece(k, -1e-9, Side::Left), MethodError);
  EXPECT_THROW(locate_piece(std::vector<double>{1.0}, 1.0, Side::Left), MethodError);
}

TEST(KnotsPiece, ToleranceScalesWithTheTimesThemselves) {
  // Times near 1e9 s carry absolute rounding of ~1e-7: a time 2e-7 from a
  // knot is that knot (the span alone would give 2e-12).
  const std::vector<double> k = {1e9, 1e9 + 1.0, 1e9 + 2.0};
  EXPECT_NEAR(knots::piece_tolerance(k.front(), k.back()),
              2e-12 + 4.0 * std::numeric_limits<double>::epsilon() * (1e9 + 2.0), 1e-20);
  const double t = 1e9 + 1.0 + 2.384185791015625e-07;  // two ulps above the knot
  EXPECT_EQ(locate_piece(k, t, Side::Left).first, 0);
  EXPECT_EQ(locate_piece(k, t, Side::Right).first, 1);
  EXPECT_EQ(locate_piece(k, t, Side::Right).second, t - k[1]);
}

}  // namespace
}  // namespace riembez
