#include "riembez/experiments/generators.hpp"

#include <cmath>
#include <sstream>

#include "riembez/core/error.hpp"
#include "riembez/core/random.hpp"
#include "riembez/geometry/euclidean.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/geometry/so_n.hpp"
#include "riembez/geometry/special_orthogonal.hpp"

namespace riembez {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("generator", what);
}

/// A random tangent vector at the base point with norm `norm` (on SO(n) an
/// element of the algebra).
Mat random_base_tangent(const Manifold& M, Rng& rng, double norm) {
  const Mat e = M.identity();
  return M.random_unit_tangent(e, rng) * norm;
}

}  // namespace

std::vector<double> spaced_times(TimeSpacing kind, double amount, int N, std::uint64_t seed) {
  require(N >= 1, "times need N >= 1");
  Rng rng(seed ^ 0x7469'6d65'7300'0000ULL);  // "times": a stream of its own
  std::vector<double> t{0.0};
  for (int s = 0; s < N; ++s) {
    double h = 1.0;
    switch (kind) {
      case TimeSpacing::Uniform: break;
      case TimeSpacing::Jitter: h = 1.0 + amount * (2.0 * rng.uniform() - 1.0); break;
      case TimeSpacing::Gaps: h = s % 5 == 4 ? amount : 1.0; break;
      case TimeSpacing::Geometric: h = std::pow(amount, s); break;
    }
    t.push_back(t.back() + h);
  }
  return t;
}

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
  const Mat A = random_base_tangent(M, rng, speed);
  const Mat B = random_base_tangent(M, rng, bend);
  GeneratedData d;
  d.t0 = 0.0;
  d.dt = h;
  // R^m: A sin t + B t^2; SO(n): exp(t A) exp(t^2 B) (a product of
  // one-parameter subgroups); any other space: Exp_o(A sin t + B t^2), the
  // image of the flat curve under the exponential map at the base point o
  // (smooth, and a geodesic through o when B = 0).
  if (M.is<Euclidean>()) {
    d.truth = [A, B](double t) -> Mat { return A * std::sin(t) + B * (t * t); };
  } else if (M.is<SpecialOrthogonal>()) {
    d.truth = [A, B](double t) -> Mat {
      return so::exp_skew(Mat(A * t)) * so::exp_skew(Mat(B * (t * t)));
    };
  } else {
    // The truth curve refers to M, which outlives it (generators.hpp).
    const Mat o = M.identity();
    d.truth = [A, B, o, &M](double t) -> Mat { return M.exp(o, Mat(A * std::sin(t) + B * (t * t))); };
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
