#pragma once
// Shared test helpers: seeded data, matchers that print expected, actual and
// the difference norm.
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "riembez/core/random.hpp"
#include "riembez/geometry/manifold.hpp"

namespace riembez::testing {

inline ::testing::AssertionResult MatNear(const char* a_expr, const char* b_expr, const char* tol_expr,
                                          const Mat& a, const Mat& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure() << a_expr << " and " << b_expr << " differ in shape: " << a.rows() << "x"
                                         << a.cols() << " vs " << b.rows() << "x" << b.cols();
  const double d = (a - b).norm();
  if (d <= tol && std::isfinite(d)) return ::testing::AssertionSuccess();
  std::ostringstream os;
  os << "|" << a_expr << " - " << b_expr << "|_F = " << d << " > " << tol_expr << " = " << tol << "\n"
     << a_expr << " =\n"
     << a << "\n"
     << b_expr << " =\n"
     << b;
  return ::testing::AssertionFailure() << os.str();
}

#define EXPECT_MAT_NEAR(a, b, tol) EXPECT_PRED_FORMAT3(::riembez::testing::MatNear, a, b, tol)
#define ASSERT_MAT_NEAR(a, b, tol) ASSERT_PRED_FORMAT3(::riembez::testing::MatNear, a, b, tol)

/// A random walk R_{k+1} = Exp_{R_k}(sigma * unit tangent), consecutive points exactly sigma apart.
inline std::vector<Mat> random_walk(const Manifold& M, int N, double sigma, std::uint64_t seed, bool random_start = true) {
  Rng rng(seed);
  std::vector<Mat> pts;
  pts.push_back(random_start ? M.random_point(rng) : M.identity());
  for (int k = 0; k < N; ++k) pts.push_back(M.exp(pts.back(), M.random_unit_tangent(pts.back(), rng) * sigma));
  return pts;
}

}  // namespace riembez::testing
