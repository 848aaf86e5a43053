// Peak memory of building and evaluating one long SO(3) curve (issue 6:
// N = 10^6 within 1 GiB), one method per process so that each peak is its
// own. Run by scripts/bench.sh:
//   bench_memory METHOD N EVALS
// generates the random walk of bench_riembez (R_0 = I, sigma = 0.5, seed 1,
// t_k = k) with N + 1 points, builds METHOD, evaluates it at EVALS sorted
// times with evaluate_batch (chunks of 4096 points), computes the curve's
// metrics (compute_metrics: interpolation errors, C1/C2 jumps at every knot,
// msa), and prints one JSON line: method, N, evals, generate_s, build_s,
// eval_ns_per_point, metrics_s, the peak
// resident set size of the whole process (getrusage: data, curve and
// everything else) in MiB, and a checksum of the values.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "riembez/core/error.hpp"
#include "riembez/experiments/generators.hpp"
#include "riembez/experiments/io.hpp"
#include "riembez/metrics/metrics.hpp"
#include "riembez/methods/method.hpp"

int main(int argc, char** argv) {
  using namespace riembez;
  using clock = std::chrono::steady_clock;
  if (argc != 4) {
    std::fprintf(stderr, "usage: bench_memory METHOD N EVALS\n");
    return 2;
  }
  try {
    const std::string method = argv[1];
    const int N = std::stoi(argv[2]);
    const long evals = std::stol(argv[3]);
    if (N < 2 || evals < 1) throw InputError("bench_memory", "need N >= 2 and EVALS >= 1");
    const Method& m = MethodRegistry::builtin().get(method);
    auto t0 = clock::now();
    InterpolationProblem p;
    p.manifold = make_special_orthogonal(3);
    {
      GeneratedData d = generate_random_walk(*p.manifold, N, 0.5, 1);
      p.points = std::move(d.points);
      p.t0 = d.t0;
      p.dt = d.dt;
    }
    auto t1 = clock::now();
    const Solution s = m.solve(p);
    auto t2 = clock::now();
    if (!s.curve) throw MethodError(method + ": no curve (status " + s.status + ")");
    const std::vector<double> ts = io::sample_times(s.curve->t_begin(), s.curve->t_end(), static_cast<int>(evals));
    std::vector<double> out(9 * 4096);
    double checksum = 0.0;
    auto t3 = clock::now();
    for (std::size_t c0 = 0; c0 < ts.size(); c0 += 4096) {
      const std::size_t n = std::min<std::size_t>(4096, ts.size() - c0);
      s.curve->evaluate_batch(ts.data() + c0, n, out.data());
      for (std::size_t k = 0; k < n; ++k) checksum += out[9 * k];
    }
    auto t4 = clock::now();
    MetricOptions options;
    options.eval_samples = 0;
    const auto metrics = compute_metrics(*s.curve, p, options);
    checksum += metrics.at("msa");
    auto t5 = clock::now();
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    const double secs = std::chrono::duration<double>(t4 - t3).count();
    std::printf(
        "{\"method\": \"%s\", \"N\": %d, \"evals\": %ld, \"generate_s\": %.4g, \"build_s\": %.4g, "
        "\"eval_ns_per_point\": %.4g, \"metrics_s\": %.4g, \"peak_rss_mib\": %.1f, \"status\": \"%s\", \"checksum\": %.17g}\n",
        method.c_str(), N, evals, std::chrono::duration<double>(t1 - t0).count(),
        std::chrono::duration<double>(t2 - t1).count(), 1e9 * secs / static_cast<double>(ts.size()),
        std::chrono::duration<double>(t5 - t4).count(), static_cast<double>(ru.ru_maxrss) / 1024.0, s.status.c_str(), checksum);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_memory: %s\n", e.what());
    return 1;
  }
}
