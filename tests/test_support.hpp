#pragma once
// Shared test helpers: seeded data, matchers that print expected, actual and
// the difference norm.
#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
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

/// A fresh directory under $TMPDIR (or /tmp) named PREFIX-XXXXXX (mkdtemp
/// fills in the X's), removed with everything in it when the object goes.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix) {
    std::string t = (std::getenv("TMPDIR") ? std::string(std::getenv("TMPDIR")) : std::string("/tmp")) + "/" +
                    prefix + "-XXXXXX";
    if (::mkdtemp(t.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + t);
    path_ = t;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }
  /// Writes `text` to the file `name` in the directory; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = *this / name;
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::string path_;
};

/// The whole content of a file ("" if it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// A random walk R_{k+1} = Exp_{R_k}(sigma * unit tangent), consecutive points exactly sigma apart.
inline std::vector<Mat> random_walk(const Manifold& M, int N, double sigma, std::uint64_t seed, bool random_start = true) {
  Rng rng(seed);
  std::vector<Mat> pts;
  pts.push_back(random_start ? M.random_point(rng) : M.identity());
  for (int k = 0; k < N; ++k) pts.push_back(M.exp(pts.back(), M.random_unit_tangent(pts.back(), rng) * sigma));
  return pts;
}

}  // namespace riembez::testing
