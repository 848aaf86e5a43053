// Jets (value, velocity, covariant acceleration) of a geodesic cubic Bezier
// segment on SO(n), n = 4, 6, 8: the generic path BezierSpline::jet (the de
// Casteljau on Taylor2 matrices) against the fast path of
// lib/src/curves/bezier_so_n.hpp.
//
//   BM_Jet/generic/<n>/<sigma in mrad>   BezierSpline::jet(t, Side::Right)
//   BM_Jet/fast/<n>/<sigma in mrad>      SoNBezierJets::jet(0, u, 1/dt, 2, ...)
//
// items = jets (items_per_second; the time per jet is its inverse). Data: a
// cubic whose legs are geodesics of length sigma (Frobenius norm of the log,
// as the random walks of bench_riembez.cpp) in random directions from a
// random start, seed 1, dt = 1; 64 times spread over (0, 1).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "curves/bezier_so_n.hpp"
#include "riembez/core/random.hpp"
#include "riembez/curves/bezier.hpp"
#include "riembez/geometry/manifold.hpp"

namespace {

using namespace riembez;

constexpr int kTimes = 64;

struct Cubic {
  ManifoldPtr M;
  std::vector<Mat> ctrl;
  std::vector<double> points;
};

Cubic cubic(int n, double sigma) {
  Cubic c{make_special_orthogonal(n), {}, {}};
  Rng rng(1);
  c.ctrl.push_back(c.M->random_point(rng));
  for (int j = 0; j < 3; ++j) {
    const Mat& b = c.ctrl.back();
    c.ctrl.push_back(c.M->exp(b, Mat(c.M->random_unit_tangent(b, rng) * sigma)));
  }
  for (const Mat& b : c.ctrl) c.points.insert(c.points.end(), b.data(), b.data() + b.size());
  return c;
}

double time_at(int k) { return (k + 0.5) / kTimes; }

void BM_JetGeneric(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Cubic c = cubic(n, 1e-3 * static_cast<double>(state.range(1)));
  const BezierSpline curve(c.M, 0.0, 1.0, {c.ctrl});
  for (auto _ : state)
    for (int k = 0; k < kTimes; ++k) {
      CurveJet j = curve.jet(time_at(k), Side::Right);
      benchmark::DoNotOptimize(j.acceleration.data());
    }
  state.SetItemsProcessed(state.iterations() * kTimes);
}

void BM_JetFast(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Cubic c = cubic(n, 1e-3 * static_cast<double>(state.range(1)));
  const auto fast = detail::SoNBezierJets::make(n, c.points, {0, 3});
  std::vector<double> value(n * n), velocity(n * n), acceleration(n * n);
  for (auto _ : state)
    for (int k = 0; k < kTimes; ++k) {
      if (!fast->jet(0, time_at(k), 1.0, 2, value.data(), velocity.data(), acceleration.data()))
        state.SkipWithError("the fast path refused a point");
      benchmark::DoNotOptimize(acceleration.data());
    }
  state.SetItemsProcessed(state.iterations() * kTimes);
}

void register_all() {
  for (int n : {4, 6, 8})
    for (int sigma_mrad : {10, 500, 2000}) {
      benchmark::RegisterBenchmark("BM_Jet/generic", BM_JetGeneric)->Args({n, sigma_mrad})->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark("BM_Jet/fast", BM_JetFast)->Args({n, sigma_mrad})->Unit(benchmark::kMicrosecond);
    }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
