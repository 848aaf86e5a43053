#include "riembez/experiments/generators.hpp"

#include <cmath>
#include <sstream>

#include "riembez/core/error.hpp"
#include "riembez/core/random.hpp"
#include "riembez/geometry/so_n.hpp"

namespace riembez {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("generator", what);
}

/// A random direction of the tangent space at the identity (the algebra),
/// with Frobenius norm `norm`.
Mat random_algebra(const Manifold& M, Rng& rng, double norm) {
  const Mat e = M.identity();
  return M.to_algebra(e, M.random_unit_tangent(e, rng)) * norm;
}

}  // namespace

GeneratedData generate_random_walk(const Manifold& M, int N, double sigma, std::uint64_t seed, bool random_start) {
  require(N >= 1, "random-walk needs N >= 1");
  require(std::isfinite(sigma) && sigma >= 0.0, "random-walk needs a finite sigma >= 0");
  Rng rng(seed);
  GeneratedData d;
  d.points.reserve(N + 1);
  d.points.push_back(random_start ? M.random_point(rng) : M.identity());
  for (int k = 0; k < N; ++k) {
    const Mat& p = d.points.back();
    d.points.push_back(M.project_point(M.exp(p, M.random_unit_tangent(p, rng) * sigma)));
  }
  return d;
}

GeneratedData generate_smooth(const Manifold& M, int N, double h, std::uint64_t seed, double speed, double bend) {
  require(N >= 1, "smooth needs N >= 1");
  require(std::isfinite(h) && h > 0.0, "smooth needs a step h > 0");
  Rng rng(seed);
  const Mat A = random_algebra(M, rng, speed);
  const Mat B = random_algebra(M, rng, bend);
  GeneratedData d;
  d.t0 = 0.0;
  d.dt = h;
  if (M.is_flat()) {
    d.truth = [A, B](double t) -> Mat { return A * std::sin(t) + B * (t * t); };
  } else {
    d.truth = [A, B](double t) -> Mat {
      return so::exp_skew(Mat(A * t)) * so::exp_skew(Mat(B * (t * t)));
    };
  }
  for (int k = 0; k <= N; ++k) d.points.push_back(d.truth(k * h));
  return d;
}

GeneratedData generate_paper_fig1() {
  const double w[4][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 1.2}, {1.0, 0.3, 1.2}, {0.9, 1.1, 0.2}};
  GeneratedData d;
  d.t0 = 1.0;
  d.dt = 4.0;
  for (const auto& v : w) d.points.push_back(so::exp_skew(so::hat3(v[0], v[1], v[2])));
  return d;
}

}  // namespace riembez
