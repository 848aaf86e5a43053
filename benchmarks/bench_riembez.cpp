// Construction and evaluation benchmarks of the interpolation methods on
// SO(3) random walks (issue 6), run by scripts/bench.sh, which also times
// scipy's RotationSpline on the same data in the same run and writes the
// ratios to results/bench/bench.csv.
//
//   BM_Construct/<method>/N   Method::solve on N + 1 points (seconds per build)
//   BM_Evaluate/<method>      evaluate_batch() at kEvalTimes sorted times on
//                             the N = kEvalN curve, chunks of 4096 (items =
//                             points: ns per point)
//   BM_EvaluateOne/<method>   evaluate(t) one call per time (the same times)
//   BM_Jets/<method>/<order>  jet_batch() of that order (1: values and
//                             velocities, 2: and covariant accelerations) at
//                             the same times, chunks of 4096 (ns per point)
//   BM_JetGeneric/<method>    jet(t) per time (the generic Taylor2 path, the
//                             reference the fast paths are held to) at
//                             kGenericTimes of those times
//   BM_Metrics/<method>       compute_metrics of the N = kEvalN curve
//                             (interpolation errors, C1/C2 jumps, msa; no
//                             timing of evaluation)
//   BM_ReadCsv/N              io::read_data_csv of the N + 1 points written
//                             as a data CSV (t,m11..m33, 17 digits; the
//                             format `riembez interpolate --input` reads) to
//                             a temporary file once (seconds per read; freeing
//                             the DataSet is not timed)
//
// Data: R_0 = I, steps of sigma = 0.5 (Frobenius, 0.354 rad), seed 1, t_k = k.
// With RIEMBEZ_BENCH_DATA=FILE the N = kEvalN data are also written to FILE
// (t,m11..m33, 17 digits) for the scipy script.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "riembez/experiments/generators.hpp"
#include "riembez/experiments/io.hpp"
#include "riembez/metrics/metrics.hpp"
#include "riembez/methods/method.hpp"

namespace {

using namespace riembez;

constexpr int kEvalN = 20000;
constexpr int kEvalTimes = 1000000;
constexpr int kGenericTimes = 20000;
constexpr double kSigma = 0.5;
constexpr int kReadN = 1000000;

const InterpolationProblem& problem(int N) {
  static std::map<int, InterpolationProblem> cache;
  auto it = cache.find(N);
  if (it == cache.end()) {
    InterpolationProblem p;
    p.manifold = make_special_orthogonal(3);
    const GeneratedData d = generate_random_walk(*p.manifold, N, kSigma, 1);
    p.points = d.points;
    p.t0 = d.t0;
    p.dt = d.dt;
    it = cache.emplace(N, std::move(p)).first;
  }
  return it->second;
}

/// The data as a data CSV: header t,m11..m33, then t_k and R_k row-major.
void write_data_csv(const std::string& path, const InterpolationProblem& p) {
  std::ofstream out(path);
  out << "t,m11,m12,m13,m21,m22,m23,m31,m32,m33\n";
  std::string row;
  for (std::size_t k = 0; k < p.points.size(); ++k) {
    row = io::format_double(p.t0 + p.dt * static_cast<double>(k));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) row += ',' + io::format_double(p.points[k](i, j));
    out << row << '\n';
  }
  if (!out.flush()) throw std::runtime_error("bench_riembez: cannot write " + path);
}

/// A data CSV of N + 1 points in the temporary directory, removed at exit.
class TempDataCsv {
 public:
  explicit TempDataCsv(int N)
      : path_((std::filesystem::temp_directory_path() /
               ("riembez-bench-read-" + std::to_string(::getpid()) + ".csv"))
                  .string()) {
    write_data_csv(path_, problem(N));
  }
  ~TempDataCsv() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

void BM_ReadCsv(benchmark::State& state) {
  static const TempDataCsv file(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    io::DataSet d = io::read_data_csv(file.path());
    benchmark::DoNotOptimize(d.points.data());
    state.PauseTiming();
    d = io::DataSet();
    state.ResumeTiming();
  }
  state.counters["N"] = static_cast<double>(state.range(0));
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(file.path()));
}

void BM_Construct(benchmark::State& state, const std::string& method) {
  const Method& m = MethodRegistry::builtin().get(method);
  const InterpolationProblem& p = problem(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    Solution s = m.solve(p);
    benchmark::DoNotOptimize(s.curve);
  }
  state.counters["N"] = static_cast<double>(state.range(0));
}

void BM_Evaluate(benchmark::State& state, const std::string& method) {
  const InterpolationProblem& p = problem(kEvalN);
  const Solution s = MethodRegistry::builtin().get(method).solve(p);
  const std::vector<double> ts = io::sample_times(s.curve->t_begin(), s.curve->t_end(), kEvalTimes);
  std::vector<double> out(9 * 4096);
  for (auto _ : state) {
    for (std::size_t c0 = 0; c0 < ts.size(); c0 += 4096) {
      s.curve->evaluate_batch(ts.data() + c0, std::min<std::size_t>(4096, ts.size() - c0), out.data());
      benchmark::DoNotOptimize(out.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(ts.size()));
  state.counters["N"] = kEvalN;
}

void BM_EvaluateOne(benchmark::State& state, const std::string& method) {
  const InterpolationProblem& p = problem(kEvalN);
  const Solution s = MethodRegistry::builtin().get(method).solve(p);
  const std::vector<double> ts = io::sample_times(s.curve->t_begin(), s.curve->t_end(), kEvalTimes);
  for (auto _ : state) {
    for (double t : ts) {
      Mat R = s.curve->evaluate(t);
      benchmark::DoNotOptimize(R.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(ts.size()));
  state.counters["N"] = kEvalN;
}

void BM_Jets(benchmark::State& state, const std::string& method) {
  const InterpolationProblem& p = problem(kEvalN);
  const Solution s = MethodRegistry::builtin().get(method).solve(p);
  const std::vector<double> ts = io::sample_times(s.curve->t_begin(), s.curve->t_end(), kEvalTimes);
  const int order = static_cast<int>(state.range(0));
  std::vector<double> value(9 * 4096), velocity(9 * 4096), acceleration(9 * 4096);
  for (auto _ : state) {
    for (std::size_t c0 = 0; c0 < ts.size(); c0 += 4096) {
      s.curve->jet_batch(ts.data() + c0, std::min<std::size_t>(4096, ts.size() - c0), order, Side::Right,
                         value.data(), velocity.data(), acceleration.data());
      benchmark::DoNotOptimize(acceleration.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(ts.size()));
  state.counters["N"] = kEvalN;
}

void BM_JetGeneric(benchmark::State& state, const std::string& method) {
  const InterpolationProblem& p = problem(kEvalN);
  const Solution s = MethodRegistry::builtin().get(method).solve(p);
  const std::vector<double> ts = io::sample_times(s.curve->t_begin(), s.curve->t_end(), kGenericTimes);
  for (auto _ : state) {
    for (double t : ts) {
      CurveJet j = s.curve->jet(t, Side::Right);
      benchmark::DoNotOptimize(j.acceleration.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(ts.size()));
  state.counters["N"] = kEvalN;
}

void BM_Metrics(benchmark::State& state, const std::string& method) {
  const InterpolationProblem& p = problem(kEvalN);
  const Solution s = MethodRegistry::builtin().get(method).solve(p);
  MetricOptions options;
  options.eval_samples = 0;
  for (auto _ : state) {
    auto m = compute_metrics(*s.curve, p, options);
    benchmark::DoNotOptimize(m);
  }
  state.counters["N"] = kEvalN;
}

void register_all() {
  // sa-c1 maps every point into every tangent space: O(N^2) logs, so it
  // stops at 2000; the Ceres methods at 10^4 (each is ~0.1 s per 100
  // points), the linear ones at 10^5 (issue 6's ranges for the exponents).
  const std::vector<int> linear = {100, 1000, 10000, 20000, 100000};
  const std::vector<std::pair<std::string, std::vector<int>>> construct = {
      {"sa-c1", {100, 300, 1000, 2000}},
      {"sa-c1-local", linear},
      {"sa-c2-exact", linear},
      {"rotation-spline", linear},
      {"msa-ceres", {100, 300, 1000, 3000, 10000}},
      {"riemannian-cubic", {100, 300, 1000, 3000, 10000}},
  };
  for (const auto& [name, Ns] : construct) {
    auto* b = benchmark::RegisterBenchmark(("BM_Construct/" + name).c_str(), BM_Construct, name);
    for (int N : Ns) b->Arg(N);
    b->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
  }
  for (const std::string name : {"sa-c1-local", "sa-c2-exact", "rotation-spline", "shoemake", "squad"}) {
    benchmark::RegisterBenchmark(("BM_Evaluate/" + name).c_str(), BM_Evaluate, name)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(2);
    benchmark::RegisterBenchmark(("BM_EvaluateOne/" + name).c_str(), BM_EvaluateOne, name)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    benchmark::RegisterBenchmark(("BM_Jets/" + name).c_str(), BM_Jets, name)
        ->Arg(1)
        ->Arg(2)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(2);
    benchmark::RegisterBenchmark(("BM_JetGeneric/" + name).c_str(), BM_JetGeneric, name)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    benchmark::RegisterBenchmark(("BM_Metrics/" + name).c_str(), BM_Metrics, name)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
  }
  benchmark::RegisterBenchmark("BM_ReadCsv", BM_ReadCsv)
      ->Arg(kReadN)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(3)
      ->UseRealTime();
}

void write_data_for_scipy() {
  const char* path = std::getenv("RIEMBEZ_BENCH_DATA");
  if (path) write_data_csv(path, problem(kEvalN));
}

}  // namespace

int main(int argc, char** argv) {
  write_data_for_scipy();
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
