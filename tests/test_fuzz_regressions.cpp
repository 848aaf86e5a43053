// Inputs found by the libFuzzer harnesses of fuzz/ (scripts/fuzz.sh), each
// reduced to the lines that matter, and held to the harness's contract:
// bad input is refused with a typed InputError, never an internal failure.
#include <sys/stat.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "riembez/core/error.hpp"
#include "riembez/curves/curve.hpp"
#include "riembez/experiments/config.hpp"
#include "riembez/experiments/io.hpp"
#include "riembez/geometry/manifold.hpp"
#include "riembez/methods/method.hpp"
#include "riembez/metrics/metrics.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

using ::testing::HasSubstr;

struct CliResult {
  int code;
  std::string output;  // stdout and stderr
};

/// Runs `prefix` then the CLI with `args` (a /bin/sh command line; the
/// temporary paths need no quoting) and returns its exit code and output.
/// A regression that reads without end must fail the test, not exhaust the
/// machine: the run is limited to 60 s and, outside the sanitizer builds
/// (ASan reserves terabytes of address space at start), to 4 GiB of it.
CliResult run_cli(const std::string& args, const testing::TempDir& tmp, const std::string& prefix = "") {
#if defined(__SANITIZE_ADDRESS__)
  const bool sanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  const bool sanitized = true;
#else
  const bool sanitized = false;
#endif
#else
  const bool sanitized = false;
#endif
  const std::string log = tmp / "cli.log";
  const std::string cmd = std::string(sanitized ? "" : "ulimit -v 4194304; ") + prefix + "timeout -k 5 60 " +
                          RIEMBEZ_CLI + " " + args + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  CliResult r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, testing::slurp(log)};
  if (r.code == 124) ADD_FAILURE() << "timed out after 60 s: " << cmd;
  return r;
}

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

// Found by fuzz_config: a config whose text is not UTF-8 (here a Latin-1
// e-acute in the description) parsed, and resolved_config_json then threw
// nlohmann's type_error 316, so `riembez run` called bad input an internal
// failure (exit 1). The tree builder refuses it, naming the line and byte.
TEST(FuzzRegressions, ConfigWithInvalidUtf8IsAnInputError) {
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
    EXPECT_THAT(e.problem(), HasSubstr("not valid UTF-8: byte 18 of the line (0xE9"));
  }
  // The same bytes in a comment: nothing reaches the JSON, but the file is
  // still not UTF-8 text, and the check does not depend on where they are.
  const std::string plain = "name: x\nmethods: [sa-c1]\ngenerator: random-walk\ngrid: {N: [4], sigma: [0.5]}\n";
  EXPECT_NO_THROW((void)experiments::parse_config("# cafe\n" + plain, "comment.yaml"));
  try {
    (void)experiments::parse_config("# caf\xe9\n" + plain, "comment.yaml");
    FAIL() << "expected an InputError for a comment that is not UTF-8";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "comment.yaml:1");
  }
  // Well-formed UTF-8 (2, 3 and 4 bytes) is taken as it is; a UTF-8
  // encoded surrogate (ED A0 80) and an overlong '/' (C0 AF) are not UTF-8.
  const std::string good = "name: x\nmethods: [sa-c1]\ndescription: \"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"\n"
                           "generator: random-walk\ngrid: {N: [4], sigma: [0.5]}\n";
  EXPECT_NO_THROW((void)experiments::resolved_config_json(experiments::parse_config(good, "good.yaml")));
  for (const std::string& bad : {std::string("\xed\xa0\x80"), std::string("\xc0\xaf")}) {
    std::string t = text;
    t.replace(t.find('\xe9'), 1, bad);
    EXPECT_THROW((void)experiments::parse_config(t, "bad.yaml"), InputError) << "bytes of " << bad.size();
  }
  // A YAML escape of a lone surrogate would decode to bytes a JSON writer
  // refuses; yaml-cpp refuses it itself ("invalid unicode").
  std::string escaped = text;
  escaped.replace(escaped.find('\xe9'), 1, "\\ud800");
  try {
    (void)experiments::resolved_config_json(experiments::parse_config(escaped, "escape.yaml"));
    FAIL() << "expected an InputError for the escape of a lone surrogate";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "escape.yaml:3");
  }

  // Through the CLI: exit 2, the file and line on stderr, nothing written.
  testing::TempDir tmp("riembez-test-fuzz-regressions");
  const std::string cfg = tmp.write("latin1.yaml", text);
  const CliResult r = run_cli("run " + cfg + " --out " + (tmp / "out"), tmp);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(cfg + ":3: not valid UTF-8"));
  EXPECT_FALSE(std::filesystem::exists(tmp / "out"));
}

// Found by fuzz_config: yaml-cpp decodes the double-quoted escapes \_ and
// \N to the single bytes 0xA0 and 0x85 (Latin-1, not the UTF-8 of U+00A0
// and U+0085), so a UTF-8 config made a value that is not UTF-8, and
// writing the resolved JSON threw nlohmann::json's type_error 316: not an
// InputError (exit 1 instead of 2). Values are checked after decoding.
TEST(FuzzRegressions, YamlEscapesThatDecodeToNonUtf8AreAnInputError) {
  for (const char* esc : {"\\_", "\\N"}) {
    SCOPED_TRACE(esc);
    const std::string text = std::string("name: x\nmethods: [sa-c1]\ndescription: \"a") + esc +
                             "b\"\ngenerator: random-walk\ngrid: {N: [4], sigma: [0.5]}\n";
    try {
      const experiments::SweepConfig config = experiments::parse_config(text, "escape.yaml");
      (void)experiments::resolved_config_json(config);
      (void)experiments::config_hash(config);
      FAIL() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "escape.yaml:3");
      EXPECT_THAT(e.problem(), HasSubstr("not valid UTF-8 once YAML's escapes are decoded"));
    }
  }
  // The fuzzer's input itself (a key's value decoded the same way).
  const std::string found = testing::slurp(std::string(RIEMBEZ_SOURCE_DIR) +
                                           "/fuzz/findings/config-yaml-escape-not-utf8-untyped");
  EXPECT_THROW((void)experiments::resolved_config_json(experiments::parse_config(found, "found.yaml")), InputError);
  // Escapes that yaml-cpp decodes to UTF-8 stay accepted.
  const std::string ok = "name: x\nmethods: [sa-c1]\ndescription: \"caf\\u00e9 \\x41\"\ngenerator: random-walk\n"
                         "grid: {N: [4], sigma: [0.5]}\n";
  EXPECT_NO_THROW((void)experiments::resolved_config_json(experiments::parse_config(ok, "ok.yaml")));
}

// Found while writing fuzz_config's seeds: a `base:` file (and the data file
// of a `generator: {kind: file}`) was read with no size cap and no check of
// its kind, so `base: /dev/zero` read until memory ran out (std::bad_alloc,
// exit 1, after allocating gigabytes), and a FIFO with no writer blocked
// forever. Every file a config names must be a regular file within the
// input cap; the config named on the command line may also be a pipe.
TEST(FuzzRegressions, ConfigBaseThatIsADeviceIsAnInputError) {
  testing::TempDir tmp("riembez-test-fuzz-regressions");
  const std::string rest = "name: x\nmethods: [sa-c1]\ngenerator: random-walk\ngrid: {N: [4], sigma: [0.5]}\n";
  // In process, only what cannot exhaust the machine if the check were lost:
  // a directory (which read as an empty config before).
  std::filesystem::create_directories(tmp / "dir");
  try {
    (void)experiments::parse_config("base: " + (tmp / "dir") + "\n" + rest, "dir.yaml");
    FAIL() << "expected an InputError for a base that is a directory";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "dir.yaml:1");
    EXPECT_THAT(e.problem(), HasSubstr("it is a directory, not a regular file"));
  }

  // The others through the CLI, each under run_cli's time and memory limits.
  const std::string fifo = tmp / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // One byte over the default cap of 1 GiB, sparse: no disk, and refused
  // from its size before a byte is read.
  const std::string big = tmp / "big.yaml";
  { std::ofstream(big) << "name: big\n"; }
  std::filesystem::resize_file(big, io::kDefaultMaxInputBytes + 1);
  struct Case {
    std::string name, text, message;
  };
  const std::vector<Case> cases = {
      {"base-device", "base: /dev/zero\n" + rest,
       ":1: cannot read the base config '/dev/zero': it is a character device, not a regular file"},
      {"base-fifo", "base: " + fifo + "\n" + rest,
       ":1: cannot read the base config '" + fifo + "': it is a pipe, not a regular file"},
      {"base-too-big", "base: " + big + "\n" + rest,
       ":1: the base config '" + big + "' has 1073741825 bytes, more than the input cap of 1073741824"},
      {"data-device",
       "name: x\nmethods: [sa-c1]\ngenerator: {kind: file, path: /dev/zero}\n",
       ":3: generator.path: cannot read the data file '/dev/zero': it is a character device, not a regular file"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string cfg = tmp.write(c.name + ".yaml", c.text);
    const std::string out = tmp / ("out-" + c.name);
    const CliResult r = run_cli("run " + cfg + " --out " + out, tmp);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr(cfg + c.message));
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  // The config itself may come through a pipe, as <(...) gives it.
  const std::string cfg = tmp.write("piped.yaml", "name: piped\nmethods: [sa-c1]\ngenerator: paper-fig1\n");
  const CliResult piped = run_cli("run /dev/stdin --quiet --out " + (tmp / "piped") + " < " + cfg, tmp);
  EXPECT_EQ(piped.code, 0) << piped.output;
  EXPECT_TRUE(std::filesystem::exists(tmp / "piped/table.csv"));
  const CliResult fifo_config =
      run_cli("run " + fifo + " --quiet --out " + (tmp / "from-fifo"), tmp, "cat " + cfg + " > " + fifo + " & ");
  EXPECT_EQ(fifo_config.code, 0) << fifo_config.output;
  EXPECT_TRUE(std::filesystem::exists(tmp / "from-fifo/table.csv"));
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

// Found by fuzz_interpolate: the neighbour of the input above with the
// other last digits in two coordinates (the four points are again on one
// geodesic to rounding). `riembez interpolate` exited 1 after 0.6 s, "msa: the
// acceleration is not finite along the curve": along a geodesic the computed
// covariant acceleration is rounding, of size 1e-16 in every ambient
// direction, so tangent only to rounding, and H^d's inner product was the
// ambient Minkowski form, whose square of such a vector is negative about one
// time in two (580 of 20001 samples of this curve); its square root was NaN,
// and the msa bisected the NaN to its depth limit before refusing. The input
// of the test above passed only because no Gauss node hit such a sample. The
// inner product is now the metric of T_p in spatial coordinates, a sum of
// squares. The same shape of data on S^2 and SPD(2) (exact geodesics, the
// last point moved by one ulp) never failed: their inner products are sums
// of squares already; they are checked here so that it stays so.
TEST(FuzzRegressions, SaC1OnNearlyGeodesicDataHasAFiniteAccelerationNorm) {
  struct Case {
    std::string spec, text;
  };
  const std::vector<Case> cases = {
      {"H^2",
       "1.0,0.0,0.0\n"
       "1.0810723718384547,0.2464513954816892,0.32860186064225244\n"
       "1.3374349463048447,0.5328635893125738,0.7104847857500984\n"
       "1.8106555673243752,0.9056768132473038,1.2075690843297384\n"},
      {"S^2",
       "1.0,0.0,0.0\n"
       "0.9191023971657747,0.23641125622246825,0.31521500829662435\n"
       "0.689498432951747,0.4345723046220855,0.5794297394961141\n"
       "0.348336927970217,0.5624216376175598,0.7498955168234133\n"},
      {"SPD(2)",
       "1.0,0.0,0.0,1.0\n"
       "1.3853765915035627,0.17591646547890064,0.17591646547890064,0.8711038222739347\n"
       "1.9502149031126184,0.39695205881410456,0.39695205881410456,0.7897684720068481\n"
       "2.771612478324759,0.6888613683723227,0.6888613683723227,0.7578007378277603\n"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.spec);
    io::DataReadOptions options;
    options.manifold = make_manifold(c.spec);
    const io::DataSet data = io::parse_data_csv(c.text, "geodesic.csv", options);
    const InterpolationProblem problem = io::make_problem(data);
    const Solution solution = MethodRegistry::builtin().get("sa-c1").solve(problem);
    ASSERT_TRUE(solution.curve);
    const Curve& curve = *solution.curve;
    // Every sample, not only the quadrature's nodes: the norm of the
    // acceleration is a number everywhere.
    int not_finite = 0;
    const int K = 2000;
    for (int k = 0; k <= K; ++k) {
      const double t = curve.t_begin() + (curve.t_end() - curve.t_begin()) * k / K;
      const CurveJet j = curve.jet(t, Side::Right);
      if (!std::isfinite(curve.manifold().norm(j.value, j.acceleration))) ++not_finite;
    }
    EXPECT_EQ(not_finite, 0) << "of " << K + 1 << " samples";
    std::map<std::string, double> metrics;
    ASSERT_NO_THROW(metrics = io::solution_metrics(solution, problem));
    // A geodesic: the msa is zero to rounding (observed <= 3e-29), and the
    // curve interpolates.
    EXPECT_LT(metrics.at("msa"), 1e-24);
    EXPECT_LT(metrics.at("interp_err_max"), 1e-12);
  }
  // Through the CLI, as the fuzzer's input reached it: exit 0, status ok.
  testing::TempDir tmp("riembez-test-fuzz-regressions");
  const std::string in = tmp.write("h2.csv", cases[0].text);
  const CliResult r = run_cli("interpolate --manifold 'H^2' --method sa-c1 -i " + in + " -o " + (tmp / "curve.csv") +
                                  " --json " + (tmp / "summary.json"),
                              tmp);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(testing::slurp(tmp / "summary.json"), HasSubstr("\"status\": \"ok\""));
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

// Found by fuzz_interpolate (slow units, 1.6 s each instrumented):
// riemannian-cubic through two R^2 points 8 * 10^6 apart is a straight
// line, so its acceleration is pure rounding, and that rounding grows with
// the coordinates (about eps |gamma| / h^2). The msa quadrature's absolute
// floor was sized for rotation matrices, so it bisected the noise to its
// depth limit and evaluation budget and then refused the curve: `riembez
// interpolate` exited 1 (internal failure) on every method for data on a
// line through points of size 10^3 or more. The floor now scales with the
// points' size: such a line's msa is zero to rounding, found quickly.
TEST(FuzzRegressions, MsaOfALineFarFromTheOriginIsZeroToRoundingAndQuick) {
  io::DataReadOptions options;
  options.manifold = make_manifold("R^2");
  struct Case {
    std::string text;
    std::vector<std::string> methods;  // empty: every method that runs on R^2
  };
  const std::vector<Case> cases = {
      {"8118655,-0\n55,-0\n", {"riemannian-cubic"}},
      {"8000,3000\n9000,5000\n10000,7000\n11000,9000\n12000,11000\n13000,13000\n", {}},
  };
  int solved = 0;
  for (const Case& c : cases) {
    const io::DataSet data = io::parse_data_csv(c.text, "line.csv", options);
    const InterpolationProblem problem = io::make_problem(data);
    const std::vector<std::string> names = c.methods.empty() ? MethodRegistry::builtin().names() : c.methods;
    for (const std::string& name : names) {
      const Method& method = MethodRegistry::builtin().get(name);
      try {
        method.check_manifold(*problem.manifold);
      } catch (const MethodError&) {
        continue;  // SO(3) only
      }
      SCOPED_TRACE(name + " on " + c.text);
      const Solution solution = method.solve(problem);
      ASSERT_TRUE(solution.curve);
      MsaResult msa;
      ASSERT_NO_THROW(msa = mean_square_acceleration(*solution.curve));
      // Observed: at most 1.2e-12 (the pair) and 1.5e-18 (the line); the
      // speeds are 8 * 10^6 and 2236, so these are rounding. The paper's
      // printed recursion does not reproduce a line (its msa is 1.46e9):
      // only its quadrature is checked.
      if (name != "sa-c2-printed") {
        EXPECT_LT(msa.value, 1e-9);
      }
      // Bisecting the noise took the whole budget of 2 * 10^5 evaluations.
      EXPECT_LT(msa.evaluations, 20000);
      ++solved;
    }
  }
  EXPECT_GE(solved, 10);  // the pair, and the nine methods that run on R^2
}

}  // namespace
}  // namespace riembez
