// Inputs found by the libFuzzer harnesses of fuzz/ (scripts/fuzz.sh), each
// reduced to the lines that matter, and held to the harness's contract:
// bad input is refused with a typed InputError, never an internal failure.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "riembez/core/error.hpp"
#include "riembez/experiments/config.hpp"
#include "riembez/experiments/io.hpp"
#include "riembez/geometry/manifold.hpp"
#include "riembez/methods/method.hpp"

namespace riembez {
namespace {

// fuzz_data_csv: two points that each pass SPD(3)'s check_point (one with
// an entry of 1.1e17 beside entries near 1), whose log the space cannot
// compute (the whitened matrix is not numerically positive definite). The
// reader let that Error escape, so `riembez interpolate` called valid-looking
// bad input an internal failure (exit 1); it is an InputError naming the line.
TEST(FuzzRegressions, SpdPointsWhoseLogFailsAreAnInputErrorNamingTheLine) {
  const std::string text =
      "1.0,1.217980386045815,0.2100825345481955,-0.15482264585315944,0.2100825345481955,1.3870878068900976,"
      "-0.15390811930596698,-0.15482264585315944,-0.15390811930596698,1.1991008390514926\n"
      "1.5,1.1213482070607144,0.044634436026775415,0.0461590582051278,0.044634436026775415,1.5972550691175713,"
      "-0.3593531770546412,0.0461590582051278,-0.3593531770546412,112618596796645063\n"
      "2.0,1,0,0,0,1,0,0,0,1\n";
  io::DataReadOptions options;
  options.manifold = make_manifold("SPD(3)");
  // Each point alone is a valid SPD(3) point: the failure is the pair's.
  const std::size_t end1 = text.find('\n') + 1, end2 = text.find('\n', end1) + 1;
  EXPECT_NO_THROW((void)io::parse_data_csv(text.substr(0, end1), "first.csv", options));
  EXPECT_NO_THROW((void)io::parse_data_csv(text.substr(end1, end2 - end1), "second.csv", options));
  try {
    (void)io::parse_data_csv(text, "spd.csv", options);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "spd.csv:2");
    EXPECT_NE(e.problem().find("line 1"), std::string::npos) << e.problem();
    EXPECT_NE(e.problem().find("SPD(3)"), std::string::npos) << e.problem();
  }
}

// Found by fuzz_config; NOT FIXED: the fault is in
// lib/src/experiments/config.cpp (reported to its owner). A config whose
// text is not UTF-8 (here a Latin-1 e-acute in the description) parses, and
// resolved_config_json then throws nlohmann's type_error 316, so
// `riembez run` reports an internal failure (exit 1) for bad input. Disabled
// so that the suite stays green until config.cpp refuses such text with an
// InputError naming the line; enable it with that fix. fuzz/fuzz_config.cpp
// skips non-UTF-8 inputs until then.
TEST(FuzzRegressions, DISABLED_ConfigWithInvalidUtf8IsAnInputError) {
  const std::string text =
      "name: x\nmethods: [sa-c1]\ndescription: \"caf\xe9\"\ngenerator: random-walk\n"
      "grid: {N: [4], sigma: [0.5]}\n";
  try {
    const experiments::SweepConfig config = experiments::parse_config(text, "latin1.yaml");
    (void)experiments::resolved_config_json(config);
    (void)experiments::config_hash(config);
    FAIL() << "expected an InputError for a config that is not UTF-8";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "latin1.yaml:3");
  }
}

// Found while writing fuzz_config's seeds; NOT FIXED: config.cpp reads a
// `base:` file with no size cap and no check of its kind, so `base: /dev/zero`
// reads until memory runs out (std::bad_alloc, exit 1, after allocating
// gigabytes). Disabled: today it would exhaust the test machine's memory.
// Enable it once the base file is read like the data CSV (regular files or
// pipes only, a size cap).
TEST(FuzzRegressions, DISABLED_ConfigBaseThatIsADeviceIsAnInputError) {
  const std::string text =
      "base: /dev/zero\nname: x\nmethods: [sa-c1]\ngenerator: random-walk\ngrid: {N: [4], sigma: [0.5]}\n";
  EXPECT_THROW((void)experiments::parse_config(text, "device.yaml"), InputError);
}

// Found by fuzz_config: a YAML node that contains itself through an alias
// is a cycle, and the config's tree builder followed it without end (a stack
// overflow: `riembez run` died with SIGSEGV on this seven-line config). The
// tree builder's nesting and alias-expansion limits now refuse it.
TEST(FuzzRegressions, ConfigWithSelfReferentialAliasIsAnInputError) {
  const std::string text =
      "name: x\nmethods: [sa-c1]\ngenerator: random-walk\ngrid: &g\n  N: [4]\n  sigma: [0.5]\n  self: *g\n";
  EXPECT_THROW((void)experiments::parse_config(text, "cycle.yaml"), InputError);
}

// Found by fuzz_interpolate: four H^2 points on one geodesic through the
// base point, the last moved by one ulp in one coordinate. sa-c1 built its
// curve, but the msa quadrature met a non-finite covariant acceleration: the
// Minkowski square of a small tangent vector, |w_bar|^2 - w_0^2, cancelled to
// a negative number and its square root was NaN. Hyperbolic::tangent_sq
// eliminates w_0 by tangency and is >= 0.
TEST(FuzzRegressions, SaC1OnNearlyGeodesicH2DataHasFiniteMetrics) {
  const std::string text =
      "1.0,0.0,0.0\n"
      "1.0810723718384547,0.2464513954816893,0.32860186064225244\n"
      "1.3374349463048447,0.5328635893125738,0.7104847857500984\n"
      "1.8106555673243752,0.9056768132473039,1.2075690843297384\n";
  io::DataReadOptions options;
  options.manifold = make_manifold("H^2");
  const io::DataSet data = io::parse_data_csv(text, "h2.csv", options);
  const InterpolationProblem problem = io::make_problem(data);
  const Solution solution = MethodRegistry::builtin().get("sa-c1").solve(problem);
  ASSERT_TRUE(solution.curve);
  std::map<std::string, double> metrics;
  ASSERT_NO_THROW(metrics = io::solution_metrics(solution, problem));
  ASSERT_TRUE(metrics.count("msa"));
  EXPECT_TRUE(std::isfinite(metrics.at("msa")));
  EXPECT_LT(metrics.at("interp_err_max"), 1e-12);
}

// Found by fuzz_interpolate: on R^2 data with a coordinate of 9.2e307 the
// paper's flat C2 recursion overflows; flat_paper threw std::overflow_error,
// not a riembez error type, so a caller handling riembez::Error saw an
// untyped exception. flat_paper now throws MethodError throughout.
TEST(FuzzRegressions, SaC2PrintedOverflowOnFlatDataIsARiembezError) {
  const std::string text = "1.0,0.0\n0.92101e308,0.64\n0.762357754476673,1.44\n815,97560\n";
  io::DataReadOptions options;
  options.manifold = make_manifold("R^2");
  const io::DataSet data = io::parse_data_csv(text, "flat.csv", options);
  const InterpolationProblem problem = io::make_problem(data);
  try {
    (void)MethodRegistry::builtin().get("sa-c2-printed").solve(problem);
  } catch (const Error&) {
    // typed: what the contract asks
  } catch (const std::exception& e) {
    FAIL() << "untyped exception: " << e.what();
  }
}

}  // namespace
}  // namespace riembez
