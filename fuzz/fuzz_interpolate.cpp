// libFuzzer harness: `riembez interpolate` end to end on small inputs, in
// process: read the data, pick a method, solve, sample the curve and its
// jets, compute the metrics.
//
// Input: byte 0 picks the method (of the registry's list), byte 1 the space (low four bits)
// (none: SO(n) from the row length, or one named spec) and the format; the
// rest is the data CSV. Small caps (N <= 5, n <= 3; below) keep every
// input well under libFuzzer's -timeout=1.
// Contract: a solution, or a typed riembez error (riembez::Error and its
// subclasses); for a solution with status `ok`, every metric and every
// sampled value finite. An untyped exception, a NaN in an `ok` result, a
// crash or a hang is a finding.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "riembez/experiments/io.hpp"
#include "riembez/geometry/manifold.hpp"
#include "riembez/methods/method.hpp"
#include "riembez/metrics/metrics.hpp"

namespace {

using namespace riembez;

// Caps that keep a valid input well under 1 s in the instrumented build
// (ASan, UBSan and coverage make the Taylor2 jets of the metrics 10-50x
// slower than in Release), measured on the seeds: N <= 5 in general; N <= 3
// for msa-ceres (a Ceres solve per input; its minimum is 3) and on SPD(3)
// and Gr(4,2) (generic matrix exp and log in every jet); N <= 2 for
// riemannian-cubic (32 points per segment). SO(4) is left to the reader's
// harness and the stress sweep: sa-c1 alone takes about 0.8 s there at its
// minimum N = 3, so the points have n <= 3 (max_n below).
int max_N(const Method& method, const Manifold& M) {
  if (method.name() == "riemannian-cubic") return 2;
  if (method.name() == "msa-ceres") return 3;
  if (M.rows() * M.cols() >= 8 && M.name() != "SO(3)") return 3;
  return 5;
}

const std::vector<ManifoldPtr>& spaces() {
  static const std::vector<ManifoldPtr> all = [] {
    std::vector<ManifoldPtr> v{nullptr};
    for (const char* spec : {"SO(3)", "SO(2)", "R^3", "R^2", "S^2", "SPD(3)", "Gr(4,2)", "H^2"})
      v.push_back(make_manifold(spec));
    return v;
  }();
  return all;
}

const std::vector<std::string>& methods() {
  static const std::vector<std::string> names = MethodRegistry::builtin().names();
  return names;
}

void run(const Method& method, const io::DataSet& data) {
  const InterpolationProblem problem = io::make_problem(data);
  try {
    validate_problem(method, problem);
  } catch (const MethodError&) {
    return;  // the CLI's exit 2
  }
  const Solution solution = method.solve(problem);
  fuzz::require(solution.curve != nullptr, method.name() + " returned no curve");
  const Curve& curve = *solution.curve;
  const int K = 2 * data.N() + 1;  // every knot and every midpoint
  const std::string csv = io::curve_csv(curve, K);
  (void)io::jets_csv(curve, K);
  MetricOptions options;
  options.eval_samples = 0;  // timings are not part of the contract
  // A loose msa tolerance: the contract is about finiteness, not accuracy,
  // and each bisection level of the msa quadrature doubles its jets.
  options.msa_rel_tol = 1e-3;
  const std::map<std::string, double> metrics = compute_metrics(curve, problem, options);
  if (solution.status != "ok") return;
  for (const auto& [name, value] : metrics)
    fuzz::require(std::isfinite(value), method.name() + ": metric " + name + " is not finite in an ok result");
  for (double t : io::sample_times(curve.t_begin(), curve.t_end(), K))
    fuzz::require(curve.evaluate(t).allFinite(), method.name() + ": a non-finite curve value in an ok result");
  for (const auto& [label, m] : solution.control_points)
    fuzz::require(m.allFinite(), method.name() + ": control point " + label + " not finite in an ok result");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const Method& method = MethodRegistry::builtin().get(methods()[data[0] % methods().size()]);
  io::DataReadOptions options;
  options.manifold = spaces()[(data[1] & 0x0f) % spaces().size()];
  if (data[1] & 0x80) options.format = io::DataFormat::Quaternion;
  options.max_n = 3;
  options.max_input_bytes = 4096;
  const std::string text(reinterpret_cast<const char*>(data + 2), size - 2);
  try {
    const io::DataSet d = io::parse_data_csv(text, "fuzz.csv", options);
    if (d.N() > max_N(method, *d.manifold)) return 0;
    io::check_data_for_method(d, method);
    run(method, d);
  } catch (const Error&) {
    // a typed riembez error: InputError (bad data), CutLocusError,
    // MethodError, InvalidPointError, Error
  } catch (const std::exception& e) {
    fuzz::contract_broken(method.name() + " threw an untyped exception: " + e.what());
  }
  return 0;
}
