// End-to-end tests of the `riembez` program (RIEMBEZ_CLI): exit codes, error
// messages naming file and line, no output on rejected input, and the exact
// curve CSV / summary JSON formats of DESIGN.md on a small SO(3) data set.
// Every test runs in a fresh mkdtemp directory; data are fixed.
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include "riembez/core/error.hpp"
#include "riembez/geometry/manifold.hpp"
#include "riembez/geometry/so_n.hpp"
#include "riembez/methods/method.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

std::string g17(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string data_line(const Mat& R, std::optional<double> t = std::nullopt) {
  std::string s = t ? g17(*t) : "";
  for (int i = 0; i < R.rows(); ++i)
    for (int j = 0; j < R.cols(); ++j) s += (s.empty() ? "" : ",") + g17(R(i, j));
  return s + "\n";
}

Mat rot(double angle, const Eigen::Vector3d& axis) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

/// R_k = exp(t_k A) exp(t_k^2 B) for fixed skew A, B, t_k = 0.5 k: samples of
/// a smooth curve that is not a geodesic (a nontrivial interpolation).
std::vector<Mat> smooth_data(int count = 5) {
  const Eigen::Vector3d a(0.2, -0.1, 0.3), b(0.0, 0.4, 0.1);
  std::vector<Mat> R;
  for (int k = 0; k < count; ++k) {
    const double t = 0.5 * k;
    R.push_back(rot(t * a.norm(), a) * rot(t * t * b.norm(), b));
  }
  return R;
}

/// R_k = exp(t_k A), t_k = 0.5 k: samples of a geodesic (constant angular
/// velocity, common in practice); every interpolant should reproduce it.
std::vector<Mat> geodesic_data(int count = 5) {
  const Eigen::Vector3d a(0.2, -0.1, 0.3);
  std::vector<Mat> R;
  for (int k = 0; k < count; ++k) R.push_back(rot(0.5 * k * a.norm(), a));
  return R;
}

std::string header() { return "t,m11,m12,m13,m21,m22,m23,m31,m32,m33\n"; }

struct RunResult {
  int code = -1;
  std::string out, err;
};

class Cli : public ::testing::Test {
 protected:
  static constexpr int kTimeoutSeconds = 60;
  void SetUp() override {
    tmp = std::make_unique<testing::TempDir>("riembez-test-cli");
    root = tmp->path();
    fs::create_directories(root / "in");
    fs::create_directories(root / "out");
    fs::create_directories(root / "log");
    input = (root / "in" / "data.csv").string();
    curve = (root / "out" / "curve.csv").string();
    summary = (root / "out" / "summary.json").string();
  }
  void TearDown() override { tmp.reset(); }

  /// Runs the program under coreutils `timeout`, so that a hang fails the
  /// test (exit code 124) instead of blocking the suite.
  RunResult run(const std::string& args) {
    const std::string out = (root / "log" / "stdout").string(), err = (root / "log" / "stderr").string();
    const std::string cmd = "timeout -k 5 " + std::to_string(kTimeoutSeconds) + " " + quote(RIEMBEZ_CLI) + " " +
                            args + " > " + quote(out) + " 2> " + quote(err);
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (r.code == 124) ADD_FAILURE() << "timed out after " << kTimeoutSeconds << " s: " << cmd;
    r.out = read_file(out);
    r.err = read_file(err);
    return r;
  }
  /// Runs a bash command line (pipes, <(...)) under the same timeout.
  RunResult run_bash(const std::string& script) {
    const std::string out = (root / "log" / "stdout").string(), err = (root / "log" / "stderr").string();
    const std::string cmd = "timeout -k 5 " + std::to_string(kTimeoutSeconds) + " bash -c " + quote(script) + " > " +
                            quote(out) + " 2> " + quote(err);
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (r.code == 124) ADD_FAILURE() << "timed out after " << kTimeoutSeconds << " s: " << cmd;
    r.out = read_file(out);
    r.err = read_file(err);
    return r;
  }
  RunResult interpolate(const std::string& method, const std::string& extra = "") {
    return run("interpolate --method " + quote(method) + " --input " + quote(input) + " --output " + quote(curve) +
               " --json " + quote(summary) + " " + extra);
  }
  std::vector<std::string> outputs() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(root / "out")) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  std::unique_ptr<testing::TempDir> tmp;
  fs::path root;
  std::string input, curve, summary;
};

// ------------------------------------------------------------ bad input ----

struct BadInput {
  const char* name;
  std::string text;   // the data file
  int line;           // the line the message must name (0: none)
  std::string problem;
  std::string extra = "";
};

std::vector<BadInput> bad_inputs() {
  const auto R = smooth_data();
  auto with_time = [&](const std::string& bad) {
    return header() + data_line(R[0], 0) + data_line(R[1], 0.5) + bad + data_line(R[3], 1.5) + data_line(R[4], 2);
  };
  const Mat I = Mat::Identity(3, 3);
  const Mat Rx = (Mat(3, 3) << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();
  return {
      {"MalformedNumber", with_time("1,1,0x,0,0,1,0,0,0,1\n"), 4, "field 3 is not a number: '0x'"},
      {"WrongRowLength", with_time("1,1,0,0,0,1,0,0,0\n"), 4, "expected 10 fields"},
      {"NotOrthogonal", with_time("1,1,0,0,0,1.01,0,0,0,1\n"), 4, "|R^T R - I|_F"},
      {"DetMinusOne", with_time("1,-1,0,0,0,1,0,0,0,1\n"), 4, "det R = -1"},
      {"NaN", with_time("1,1,0,0,0,nan,0,0,0,1\n"), 4, "field 6 is NaN"},
      {"Inf", with_time("1,1,0,0,0,1,0,0,0,inf\n"), 4, "field 10 is +Inf"},
      {"StepRatioAboveTheCap", with_time(data_line(R[2], 0.5 + 1e-8)), 4, "a ratio above the cap"},
      {"DecreasingTimes", with_time(data_line(R[2], 0.4)), 4, "strictly increasing"},
      {"ConsecutiveCutLocus", data_line(I) + data_line(rot(0.2, Eigen::Vector3d(0, 0, 1))) + "\n" + data_line(Rx) + data_line(I), 4,
       "lines 2 and 4"},
      {"CannotInferN", "1,0,0,0,1,0,0\n", 1, "cannot infer n"},
      {"TooFewPoints", header() + data_line(R[0], 0) + data_line(R[1], 1) + data_line(R[2], 2), 0,
       "'sa-c1' needs at least 4 data points"},
      {"TimeColumnAndDt", with_time(data_line(R[2], 1.0)), 2, "time column", "--dt 0.5"},
      {"QuatNotUnit", "1,0,0,0\n0.9,0,0,0\n", 2, "norm", "--format quat"},
  };
}

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

class CliBadInput : public Cli, public ::testing::WithParamInterface<BadInput> {};

TEST_P(CliBadInput, ExitsTwoNamesFileAndLineWritesNothing) {
  const BadInput& c = GetParam();
  write_file(input, c.text);
  const RunResult r = interpolate("sa-c1", c.extra);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, StartsWith("riembez: error: "));
  EXPECT_THAT(r.err, HasSubstr(c.line > 0 ? input + ":" + std::to_string(c.line) + ": " : input + ": ")) << r.err;
  EXPECT_THAT(r.err, HasSubstr(c.problem)) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one message line: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(outputs().empty()) << "no output file (not even a temporary) on rejected input";
}

INSTANTIATE_TEST_SUITE_P(All, CliBadInput, ::testing::ValuesIn(bad_inputs()),
                         [](const ::testing::TestParamInfo<BadInput>& info) { return std::string(info.param.name); });

TEST_F(Cli, RejectedInputLeavesExistingOutputsUntouched) {
  write_file(curve, "old curve\n");
  write_file(summary, "old summary\n");
  const auto R = smooth_data();
  write_file(input, data_line(R[0]) + data_line(R[1]) + "1,0,0,0,1,0,0,0,-1\n" + data_line(R[3]) + data_line(R[4]));
  const RunResult r = interpolate("sa-c1");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(input + ":3: "));
  EXPECT_EQ(read_file(curve), "old curve\n");
  EXPECT_EQ(read_file(summary), "old summary\n");
  EXPECT_EQ(outputs(), (std::vector<std::string>{"curve.csv", "summary.json"}));
}

TEST_F(Cli, UnknownMethod) {
  write_file(input, data_line(Mat::Identity(3, 3)));
  const RunResult r = interpolate("no-such-method");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, AllOf(HasSubstr("'no-such-method'"), HasSubstr("unknown method"), HasSubstr("sa-c1")));
  EXPECT_TRUE(outputs().empty());
}

TEST_F(Cli, MethodOptionsArePassedAndUnknownKeysRefused) {
  const auto R = smooth_data(6);
  std::string text;
  for (const Mat& m : R) text += data_line(m);
  write_file(input, text);
  // A key the method reads reaches it (window = 0 is the method's own refusal).
  RunResult r = interpolate("sa-c1-local", "--option window=0");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, AllOf(HasSubstr("option 'window'"), HasSubstr(">= 1")));
  EXPECT_TRUE(outputs().empty());
  r = interpolate("sa-c1-local", "--option window=2");
  EXPECT_EQ(r.code, 0) << r.err;
  fs::remove(curve);
  fs::remove(summary);
  // A misspelt key: exit 2, the key and the known keys named, nothing written.
  r = interpolate("sa-c1-local", "--option windw=2");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, AllOf(StartsWith("riembez: error: --option: "), HasSubstr("unknown option 'windw' of sa-c1-local"),
                           HasSubstr("known: window")));
  EXPECT_TRUE(outputs().empty());
  r = interpolate("sa-c1", "--option window=2");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("sa-c1 (it has no options but parametrisation)"));
  r = interpolate("sa-c1-local", "--option window");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("expected KEY=VALUE"));
  r = interpolate("sa-c1-local", "--option window=2 --option window=3");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("given twice"));
  EXPECT_TRUE(outputs().empty());
}

TEST_F(Cli, MissingInputFile) {
  const RunResult r = interpolate("sa-c1");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, AllOf(HasSubstr(input + ": "), HasSubstr("No such file")));
  EXPECT_TRUE(outputs().empty());
}

TEST_F(Cli, BadUsageExitsTwo) {
  const auto R = smooth_data();
  std::string text;
  for (const Mat& m : R) text += data_line(m);
  write_file(input, text);
  for (const std::string& args : {
           std::string("interpolate --method sa-c1 --input ") + quote(input),  // no --output
           std::string("interpolate --method sa-c1 --input ") + quote(input) + " --output " + quote(curve) + " --samples 1",
           std::string("interpolate --method sa-c1 --input ") + quote(input) + " --output " + quote(curve) + " --format euler",
           std::string("interpolate --method sa-c1 --input ") + quote(input) + " --output " + quote(curve) + " --dt 0",
           std::string("interpolate --method sa-c1 --input ") + quote(input) + " --output " + quote(curve) + " --dt x",
           std::string("interpolate --method sa-c1 --input ") + quote(input) + " --output " + quote(curve) + " --json " +
               quote(curve),
           std::string("no-such-subcommand"),
           std::string(""),
       }) {
    const RunResult r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
  }
  EXPECT_TRUE(outputs().empty());
  const std::string missing_dir = (root / "out" / "nope" / "curve.csv").string();
  const RunResult r = run("interpolate -m sa-c1 -i " + quote(input) + " -o " + quote(missing_dir));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr(missing_dir));
}

// ------------------------------------------------------------- success -----

struct CurveCsv {
  std::string header;
  std::vector<double> t;
  std::vector<Mat> m;
};

CurveCsv parse_curve(const std::string& text) {
  CurveCsv c;
  std::istringstream in(text);
  std::getline(in, c.header);
  for (std::string l; std::getline(in, l);) {
    std::vector<double> v;
    std::stringstream ss(l);
    for (std::string f; std::getline(ss, f, ',');) {
      char* end = nullptr;
      v.push_back(std::strtod(f.c_str(), &end));
      EXPECT_EQ(*end, '\0') << "not a number: '" << f << "'";
      EXPECT_EQ(f, g17(v.back())) << "17 significant digits";
    }
    EXPECT_EQ(v.size(), 10u) << l;
    if (v.size() != 10u) continue;
    c.t.push_back(v[0]);
    Mat M(3, 3);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) M(i, j) = v[static_cast<std::size_t>(1 + 3 * i + j)];
    c.m.push_back(M);
  }
  return c;
}

TEST_F(Cli, InterpolatesSo3DataWithSaC1) {
  const auto R = smooth_data(5);
  std::string text = header();
  for (int k = 0; k < 5; ++k) text += data_line(R[static_cast<std::size_t>(k)], 0.5 * k);
  write_file(input, text);
  write_file(curve, "stale\n");  // replaced on success
  const RunResult r = interpolate("sa-c1", "--samples 9");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(outputs(), (std::vector<std::string>{"curve.csv", "summary.json"}));

  const CurveCsv c = parse_curve(read_file(curve));
  EXPECT_EQ(c.header, "t,m11,m12,m13,m21,m22,m23,m31,m32,m33");
  ASSERT_EQ(c.t.size(), 9u);
  EXPECT_EQ(c.t.front(), 0.0);
  EXPECT_EQ(c.t.back(), 2.0);
  for (std::size_t j = 0; j < 9; ++j) {
    EXPECT_NEAR(c.t[j], 0.25 * static_cast<double>(j), 1e-15);
    EXPECT_LE((c.m[j].transpose() * c.m[j] - Mat::Identity(3, 3)).norm(), 1e-12) << "row " << j;
    EXPECT_GT(c.m[j].determinant(), 0.0);
    if (j % 2 == 0) {
      EXPECT_MAT_NEAR(c.m[j], R[j / 2], 1e-12);  // knot t_i = 0.5 i is sample 2 i
    }
  }
  // Between knots the curve is not a data point (the test can fail).
  EXPECT_GT((c.m[1] - R[0]).norm(), 1e-3);

  const nlohmann::json j = nlohmann::json::parse(read_file(summary));
  for (const char* key : {"method", "manifold", "n", "N", "t0", "dt", "status", "error", "control_points",
                          "moved_points", "construct_s", "metrics"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["method"], "sa-c1");
  EXPECT_EQ(j["manifold"], "SO(3)");
  EXPECT_EQ(j["n"], 3);
  EXPECT_EQ(j["N"], 4);
  EXPECT_EQ(j["t0"], 0.0);
  EXPECT_EQ(j["dt"], 0.5);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_TRUE(j["error"].is_null());
  EXPECT_EQ(j["samples"], 9);
  EXPECT_EQ(j["control_points"].size(), 6u) << "Z1-, Z1+, ..., Z3-, Z3+";
  EXPECT_EQ(j["control_points"][0]["label"], "Z1-");
  EXPECT_EQ(j["control_points"][0]["matrix"].size(), 3u);
  EXPECT_EQ(j["control_points"][0]["matrix"][0].size(), 3u);
  EXPECT_TRUE(j["moved_points"].is_array());
  EXPECT_TRUE(j["moved_points"].empty()) << "sa-c1 interpolates every point";
  EXPECT_GE(j["construct_s"].get<double>(), 0.0);
  ASSERT_TRUE(j["metrics"].contains("interp_err_max"));
  ASSERT_TRUE(j["metrics"].contains("interp_err_last"));
  EXPECT_LT(j["metrics"]["interp_err_max"].get<double>(), 1e-12);
  EXPECT_LT(j["metrics"]["interp_err_last"].get<double>(), 1e-12);

  // The samples between the knots (odd j, mid-segment) are the geodesic de
  // Casteljau of the summary's control points, evaluated here with
  // SO(3)'s geodesic only (not the curve classes the program used).
  std::vector<Mat> Z;
  for (const auto& cp : j["control_points"]) {
    Mat m(3, 3);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) m(r, k) = cp["matrix"][r][k].get<double>();
    Z.push_back(m);
  }
  const ManifoldPtr M = make_special_orthogonal(3);
  const auto casteljau = [&](std::vector<Mat> b) {
    for (std::size_t r = b.size() - 1; r > 0; --r)
      for (std::size_t i = 0; i < r; ++i) b[i] = M->geodesic(b[i], b[i + 1], 0.5);
    return b[0];
  };
  // Z = Z1-, Z1+, Z2-, Z2+, Z3-, Z3+; segments (R0 Z1- R1), (R1 Z1+ Z2- R2), (R2 Z2+ Z3- R3), (R3 Z3+ R4).
  const std::vector<std::vector<Mat>> segments = {
      {R[0], Z[0], R[1]}, {R[1], Z[1], Z[2], R[2]}, {R[2], Z[3], Z[4], R[3]}, {R[3], Z[5], R[4]}};
  for (std::size_t a = 0; a < 4; ++a) EXPECT_MAT_NEAR(c.m[2 * a + 1], casteljau(segments[a]), 1e-13) << "segment " << a;
}

TEST_F(Cli, JetsFileHasBothSidesOfEveryKnot) {
  const auto R = smooth_data(5);
  std::string text = header();
  for (int k = 0; k < 5; ++k) text += data_line(R[static_cast<std::size_t>(k)], 0.5 * k);
  write_file(input, text);
  const std::string jets = (root / "out" / "jets.csv").string();
  const RunResult r = interpolate("sa-c1", "--samples 9 --jets " + quote(jets));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(outputs(), (std::vector<std::string>{"curve.csv", "jets.csv", "summary.json"}));
  std::istringstream in(read_file(jets));
  std::string l;
  ASSERT_TRUE(std::getline(in, l));
  EXPECT_EQ(l, "t,side,speed,acceleration");
  int rows = 0, left = 0;
  double max_jump = 0.0, prev_t = -1.0, prev_a = 0.0;
  while (std::getline(in, l)) {
    ++rows;
    const auto c1 = l.find(','), c2 = l.find(',', c1 + 1), c3 = l.find(',', c2 + 1);
    const double t = std::stod(l.substr(0, c1)), a = std::stod(l.substr(c3 + 1));
    if (l.substr(c1 + 1, c2 - c1 - 1) == "-") ++left;
    if (t == prev_t) max_jump = std::max(max_jump, std::abs(a - prev_a));
    prev_t = t, prev_a = a;
  }
  EXPECT_EQ(rows, 9 + 3);  // 9 samples, the 3 interior knots twice
  EXPECT_EQ(left, 3 + 1);  // each interior knot's left limit, and t_end
  EXPECT_GT(max_jump, 1e-3) << "sa-c1 is C1, not C2: its acceleration jumps at knots";
  const RunResult same = interpolate("sa-c1", "--jets " + quote(curve));
  EXPECT_EQ(same.code, 2);
}

TEST_F(Cli, GeodesicDataAreReproducedQuickly) {
  // Zero acceleration everywhere: every metric must still finish (msa = 0 is
  // a legitimate value, not a reason to refine forever).
  const auto R = geodesic_data(5);
  std::string text = header();
  for (int k = 0; k < 5; ++k) text += data_line(R[static_cast<std::size_t>(k)], 0.5 * k);
  write_file(input, text);
  for (const char* method : {"sa-c1", "sa-c2"}) {
    const RunResult r = interpolate(method, "--samples 17");
    ASSERT_EQ(r.code, 0) << method << ": " << r.err;
    const CurveCsv c = parse_curve(read_file(curve));
    ASSERT_EQ(c.t.size(), 17u);
    for (std::size_t j = 0; j < 17; ++j) {
      const Eigen::Vector3d a(0.2, -0.1, 0.3);
      EXPECT_MAT_NEAR(c.m[j], rot(c.t[j] * a.norm(), a), 1e-12) << method << " must reproduce the geodesic";
    }
    const nlohmann::json j = nlohmann::json::parse(read_file(summary));
    EXPECT_LT(j["metrics"]["interp_err_max"].get<double>(), 1e-12) << method;
  }
}

TEST_F(Cli, TimesFromOptionsAndDefaultSampleCount) {
  const auto R = smooth_data(5);
  std::string text;
  for (const Mat& m : R) text += data_line(m);
  write_file(input, text);
  const RunResult r = run("interpolate -m sa-c1 -i " + quote(input) + " -o " + quote(curve) + " --t0 1 --dt 0.25");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(outputs(), std::vector<std::string>{"curve.csv"});
  const CurveCsv c = parse_curve(read_file(curve));
  ASSERT_EQ(c.t.size(), 101u) << "default K for N = 4: 25 samples per segment";
  EXPECT_EQ(c.t.front(), 1.0);
  EXPECT_EQ(c.t.back(), 2.0);
  for (int i = 0; i <= 4; ++i) EXPECT_MAT_NEAR(c.m[static_cast<std::size_t>(25 * i)], R[static_cast<std::size_t>(i)], 1e-12);
}

TEST_F(Cli, QuaternionInput) {
  std::string text = "t,w,x,y,z\n";
  for (int k = 0; k < 5; ++k) {
    const Eigen::Matrix3d Rk = smooth_data()[static_cast<std::size_t>(k)];
    const Eigen::Quaterniond q(Rk);
    const double s = k == 2 ? -1.0 : 1.0;  // -q is the same rotation
    text += g17(10.0 + 2.0 * k) + "," + g17(s * q.w()) + "," + g17(s * q.x()) + "," + g17(s * q.y()) + "," +
            g17(s * q.z()) + "\n";
  }
  write_file(input, text);
  const RunResult r = interpolate("sa-c1", "--format quat --samples 5");
  ASSERT_EQ(r.code, 0) << r.err;
  const CurveCsv c = parse_curve(read_file(curve));
  ASSERT_EQ(c.t.size(), 5u);
  EXPECT_EQ(c.t.front(), 10.0);
  EXPECT_EQ(c.t.back(), 18.0);
  EXPECT_MAT_NEAR(c.m[2], smooth_data()[2], 1e-12);
  const nlohmann::json j = nlohmann::json::parse(read_file(summary));
  EXPECT_EQ(j["t0"], 10.0);
  EXPECT_EQ(j["dt"], 2.0);
}

TEST_F(Cli, MethodFailureOnValidDataExitsOneAndRecordsTheError) {
  // Quarter turns about z: consecutive points are fine (pi/2 apart), but
  // sa-c1 maps every point into every tangent space and R_1, R_3 are pi
  // apart: a CutLocusError deep inside the method, an internal failure.
  std::string text;
  for (int k = 0; k < 4; ++k) text += data_line(rot(0.5 * so::kPi * k, Eigen::Vector3d(0, 0, 1)));
  write_file(input, text);
  const RunResult r = interpolate("sa-c1");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_THAT(r.err, AllOf(StartsWith("riembez: internal failure: "), HasSubstr("cut locus")));
  EXPECT_EQ(outputs(), std::vector<std::string>{"summary.json"}) << "no curve";
  const nlohmann::json j = nlohmann::json::parse(read_file(summary));
  EXPECT_EQ(j["status"], "error");
  EXPECT_THAT(j["error"].get<std::string>(), HasSubstr("cut locus"));
  EXPECT_EQ(j["N"], 3);
  EXPECT_TRUE(j["control_points"].empty());
}

// ------------------------------------------------------- named spaces -----

std::string numbers_line(const std::vector<double>& v, std::optional<double> t = std::nullopt) {
  std::string s = t ? g17(*t) : "";
  for (double x : v) s += (s.empty() ? "" : ",") + g17(x);
  return s + "\n";
}

/// Splits a CSV text into its header and rows of numbers.
std::pair<std::string, std::vector<std::vector<double>>> read_numbers(const std::string& text) {
  std::istringstream in(text);
  std::string header;
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string l; std::getline(in, l);) {
    std::vector<double> v;
    std::stringstream ss(l);
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::strtod(f.c_str(), nullptr));
    rows.push_back(v);
  }
  return {header, rows};
}

TEST_F(Cli, InterpolatesR3DataNamedWithManifold) {
  // Points of R^3 along a curve that is not a straight line.
  std::vector<std::vector<double>> x;
  for (int k = 0; k < 5; ++k) x.push_back({std::cos(0.7 * k), std::sin(0.7 * k), 0.3 * k * k});
  std::string text = "t,x,y,z\n";
  for (int k = 0; k < 5; ++k) text += numbers_line(x[static_cast<std::size_t>(k)], 1.0 + 0.5 * k);
  write_file(input, text);
  const RunResult r = interpolate("sa-c1", "--manifold 'R^3' --samples 9");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto [header, rows] = read_numbers(read_file(curve));
  EXPECT_EQ(header, "t,x1,x2,x3");
  ASSERT_EQ(rows.size(), 9u);
  for (std::size_t j = 0; j < 9; ++j) {
    ASSERT_EQ(rows[j].size(), 4u);
    EXPECT_NEAR(rows[j][0], 1.0 + 0.25 * static_cast<double>(j), 1e-15);
    if (j % 2 == 0) {
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(rows[j][1 + i], x[j / 2][static_cast<std::size_t>(i)], 1e-12) << j;
    }
  }
  // Between knots the curve is not the chord (a nontrivial interpolant).
  double off = 0.0;
  for (int i = 0; i < 3; ++i) off += std::abs(rows[1][1 + i] - 0.5 * (x[0][i] + x[1][i]));
  EXPECT_GT(off, 1e-3);
  const nlohmann::json j = nlohmann::json::parse(read_file(summary));
  EXPECT_EQ(j["manifold"], "R^3");
  EXPECT_TRUE(j["n"].is_null()) << "n is SO(n)'s";
  EXPECT_EQ(j["N"], 4);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["control_points"][0]["matrix"].size(), 3u) << "3 x 1";
  EXPECT_LT(j["metrics"]["interp_err_max"].get<double>(), 1e-12);
}

TEST_F(Cli, NonUniformTimesAndEvaluationTimesWithAnExtrapolationPolicy) {
  std::vector<std::vector<double>> x;
  const std::vector<double> t{0.0, 0.3, 1.5, 1.7, 3.0, 3.1};
  std::string text = "t,x,y\n";
  for (std::size_t k = 0; k < t.size(); ++k) {
    x.push_back({std::cos(t[k]), std::sin(2.0 * t[k])});
    text += numbers_line(x.back(), t[k]);
  }
  write_file(input, text);
  const std::string at = (root / "in" / "at.csv").string();
  write_file(at, "t\n1.5\n0.3\n\n3.5\n-1\n");

  // Default policy: a time outside [0, 3.1] is bad input naming its line.
  RunResult r = interpolate("sa-c1", "--manifold 'R^2' --at " + quote(at));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("at.csv:5"));
  EXPECT_THAT(r.err, HasSubstr("outside the data's span [0, 3.1000000000000001]"));
  EXPECT_TRUE(outputs().empty());

  // A method without a non-uniform form refuses, naming the ones that have one.
  r = interpolate("sa-c2-printed", "--manifold 'R^2'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("not uniformly spaced"));
  EXPECT_TRUE(outputs().empty());

  r = interpolate("sa-c1", "--manifold 'R^2' --at " + quote(at) + " --extrapolate clamp");
  ASSERT_EQ(r.code, 0) << r.err;
  auto [header, rows] = read_numbers(read_file(curve));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0][0], 1.5);
  EXPECT_NEAR(rows[0][1], x[2][0], 1e-14) << "knots interpolated in physical time";
  EXPECT_NEAR(rows[1][2], x[1][1], 1e-14);
  EXPECT_EQ(rows[2][0], 3.5);
  EXPECT_NEAR(rows[2][1], x[5][0], 1e-14) << "clamped to the last point";
  EXPECT_NEAR(rows[3][2], x[0][1], 1e-14) << "clamped to the first point";
  const nlohmann::json j = nlohmann::json::parse(read_file(summary));
  EXPECT_FALSE(j["uniform_times"].get<bool>());
  EXPECT_TRUE(j["dt"].is_null());

  // Geodesic: on R^2 the line through the end with the end velocity.
  const std::string d = (root / "out" / "d.csv").string();
  r = interpolate("sa-c1", "--manifold 'R^2' --at " + quote(at) + " --extrapolate geodesic --derivatives " + quote(d));
  ASSERT_EQ(r.code, 0) << r.err;
  std::tie(header, rows) = read_numbers(read_file(curve));
  auto [dheader, drows] = read_numbers(read_file(d));
  ASSERT_EQ(drows.size(), 4u);
  for (int i = 0; i < 2; ++i) {
    // drows: t, side (read as 0), v_1, v_2, a_1, a_2.
    EXPECT_NEAR(rows[2][1 + i], x[5][static_cast<std::size_t>(i)] + 0.4 * drows[2][2 + i], 1e-12);
    EXPECT_NEAR(drows[2][4 + i], 0.0, 1e-12) << "no acceleration on the geodesic";
  }
  EXPECT_THAT(interpolate("sa-c1", "--manifold 'R^2' --at " + quote(at) + " --samples 5").err,
              HasSubstr("either --at or --samples"));
  // A method without a non-uniform form runs on unit knots when asked.
  r = interpolate("sa-c2", "--manifold 'R^2' --option parametrisation=unit");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(read_file(summary), HasSubstr("parametrisation unit"));
}

TEST_F(Cli, EndConditionsAreCheckedBeforeAnyOutput) {
  std::string text;
  for (int k = 0; k < 6; ++k) text += numbers_line({std::cos(0.6 * k), std::sin(0.9 * k)});
  write_file(input, text);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"-m sa-c1-local --ends natural", "cannot honour ends 'natural'"},
      {"-m sa-c2-exact --ends clamped", "need --end-velocities"},
      {"-m sa-c2-exact --ends clamped --end-velocities 1,2,3", "expected 2 x 2 = 4 numbers"},
      {"-m sa-c2-exact --ends clamped --end-velocities 1,2,x,4", "field 3 is not a finite number"},
      {"-m sa-c2-exact --end-velocities 1,2,3,4", "needs --ends clamped"},
      {"-m sa-c2-exact --ends periodic", "repeat the first"},
      {"-m sa-c2-exact --ends free", "--ends"},
  };
  for (const auto& [args, message] : bad) {
    const RunResult r = run("interpolate " + args + " --manifold 'R^2' --input " + quote(input) + " --output " +
                            quote(curve));
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(message)) << args;
    EXPECT_TRUE(outputs().empty()) << args;
  }
  const RunResult ok = run("interpolate -m sa-c2-exact --ends clamped --end-velocities 1,0,0,1 --manifold 'R^2' --input " +
                           quote(input) + " --output " + quote(curve) + " --json " + quote(summary));
  ASSERT_EQ(ok.code, 0) << ok.err;
  const nlohmann::json j = nlohmann::json::parse(read_file(summary));
  EXPECT_EQ(j["control_points"][0]["label"], "Z0+");
  EXPECT_EQ(j["ends"], "clamped");
  EXPECT_LT(j["metrics"]["c2_defect_max"].get<double>(), 1e-10);
}

TEST_F(Cli, So3NamedEqualsTheDefault) {
  const auto R = smooth_data(5);
  std::string text = header();
  for (int k = 0; k < 5; ++k) text += data_line(R[static_cast<std::size_t>(k)], 0.5 * k);
  write_file(input, text);
  ASSERT_EQ(interpolate("sa-c2-exact", "--samples 21").code, 0);
  const std::string curve_default = read_file(curve);
  const nlohmann::json json_default = nlohmann::json::parse(read_file(summary));
  const RunResult r = interpolate("sa-c2-exact", "--samples 21 --manifold 'SO(3)'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_file(curve), curve_default) << "bit-identical curve";
  nlohmann::json json_named = nlohmann::json::parse(read_file(summary));
  EXPECT_EQ(json_named["manifold"], "SO(3)");
  EXPECT_EQ(json_named["n"], 3);
  for (nlohmann::json* j : {&json_named, const_cast<nlohmann::json*>(&json_default)}) {
    (*j)["construct_s"] = nullptr;  // timings differ between runs
    (*j)["metrics"].erase("construct_s");
    (*j)["metrics"].erase("eval_ns");
  }
  EXPECT_EQ(json_named, json_default);
}

TEST_F(Cli, NamedSpaceBadInputExitsTwoAndWritesNothing) {
  struct Case {
    std::string spec, text;
    int line;
    std::string problem;
  };
  const std::vector<Case> cases = {
      {"R^3", "x,y,z\n1,2,3\n1,2\n", 3, "wrong number of fields"},
      {"R^3", "x,y,z\n1,2\n", 2, "expected 3 or 4 fields for R^3, got 2"},
      {"R^3", "1,2,3\n1,nan,3\n", 2, "field 2 is NaN"},
      {"SO(3)", "1,0,0,0,1,0,0,0,1\n1,0,0,0,1.01,0,0,0,1\n", 2, "not a point of SO(3)"},
      {"SO(3)", "1,0,0,0\n", 1, "expected 9 or 10 fields for SO(3), got 4"},
      {"SO(3)", "1,0,0,0,1,0,0,0,1\n1,0,0,0,-1,0,0,0,-1\n", 2, "cut locus"},
  };
  for (const Case& c : cases) {
    write_file(input, c.text);
    const RunResult r = interpolate("sa-c1", "--manifold " + quote(c.spec));
    EXPECT_EQ(r.code, 2) << c.spec << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(input + ":" + std::to_string(c.line) + ": ")) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.problem)) << r.err;
    EXPECT_TRUE(outputs().empty()) << c.spec << " " << c.problem;
  }
}

TEST_F(Cli, UnknownManifoldExitsTwo) {
  write_file(input, data_line(Mat::Identity(3, 3)));
  for (const std::string spec : {"Q(3)", "SO(x)", "R^", ""}) {
    const RunResult r = interpolate("sa-c1", "--manifold " + quote(spec));
    EXPECT_EQ(r.code, 2) << spec << ": " << r.err;
    EXPECT_THAT(r.err, AllOf(StartsWith("riembez: error: --manifold: "), HasSubstr(spec))) << r.err;
    EXPECT_TRUE(outputs().empty());
  }
  const RunResult r = interpolate("sa-c1", "--manifold 'R^4' --format quat");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--format: quaternions are SO(3) data"));
}

// The spaces of the geometry redesign, end to end; each case skips until
// make_manifold knows its space. SO(3) runs today, so the test is known to work.
struct SpaceBadInput {
  const char* name;
  const char* spec;
  std::vector<double> good, bad;  // row-major point matrices
};

void PrintTo(const SpaceBadInput& c, std::ostream* os) { *os << c.name; }

std::vector<SpaceBadInput> space_bad_inputs() {
  const double c = std::cos(0.3), s = std::sin(0.3), ch = std::cosh(0.4), sh = std::sinh(0.4);
  return {
      {"So3NotOrthogonal", "SO(3)", {1, 0, 0, 0, c, -s, 0, s, c}, {1, 0, 0, 0, 1, 1e-6, 0, 0, 1}},
      {"SphereNotUnit", "S^2", {c, s, 0}, {1, 1e-4, 0}},
      {"SpdNotSymmetric", "SPD(3)", {2, 0.5, 0, 0.5, 1, 0.1, 0, 0.1, 3}, {2, 0.5, 0, 0.4, 1, 0.1, 0, 0.1, 3}},
      {"SpdNotPositiveDefinite", "SPD(3)", {2, 0.5, 0, 0.5, 1, 0.1, 0, 0.1, 3}, {1, 2, 0, 2, 1, 0, 0, 0, 1}},
      {"GrassmannNotOrthonormal", "Gr(4,2)", {c, 0, 0, 1, s, 0, 0, 0}, {1, 0.1, 0, 1, 0, 0, 0, 0}},
      {"HyperbolicOffTheHyperboloid", "H^2", {ch, sh, 0}, {ch + 1e-4, sh, 0}},
      {"HyperbolicLowerSheet", "H^2", {ch, sh, 0}, {-ch, sh, 0}},
  };
}

class CliSpaceBadInput : public Cli, public ::testing::WithParamInterface<SpaceBadInput> {};

TEST_P(CliSpaceBadInput, BadPointAndWrongFieldCountExitTwoNamingTheLine) {
  const SpaceBadInput& c = GetParam();
  try {
    (void)make_manifold(c.spec);
  } catch (const InputError&) {
    GTEST_SKIP() << "make_manifold does not know " << c.spec << " yet";
  }
  std::vector<double> short_point = c.good;
  short_point.pop_back();
  const std::string D = std::to_string(c.good.size()), D1 = std::to_string(c.good.size() + 1);
  const std::vector<std::pair<std::string, std::string>> texts = {
      {"header\n" + numbers_line(c.good, 0) + numbers_line(c.good, 1) + numbers_line(c.bad, 2), "4: not a point of " + std::string(c.spec)},
      {"header\n" + numbers_line(short_point), "2: expected " + D + " or " + D1 + " fields for " + c.spec},
      {numbers_line(c.good) + numbers_line(short_point), "2: wrong number of fields"},
  };
  for (const auto& [text, problem] : texts) {
    write_file(input, text);
    const RunResult r = interpolate("sa-c1", "--manifold " + quote(c.spec));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(input + ":" + problem)) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(outputs().empty());
  }
}

INSTANTIATE_TEST_SUITE_P(All, CliSpaceBadInput, ::testing::ValuesIn(space_bad_inputs()),
                         [](const ::testing::TestParamInfo<SpaceBadInput>& info) { return std::string(info.param.name); });

// ------------------------------------------------------- hostile input -----

TEST_F(Cli, StandardInputAndProcessSubstitution) {
  const auto R = smooth_data(5);
  std::string text = header();
  for (int k = 0; k < 5; ++k) text += data_line(R[static_cast<std::size_t>(k)], 0.5 * k);
  write_file(input, text);
  ASSERT_EQ(interpolate("sa-c1", "--samples 9").code, 0);
  const std::string expected = read_file(curve);
  fs::remove(curve);
  fs::remove(summary);
  const std::string cli = quote(RIEMBEZ_CLI);
  for (const std::string& how : {
           "cat " + quote(input) + " | " + cli + " interpolate -m sa-c1 -i - -o " + quote(curve) + " -K 9",
           cli + " interpolate -m sa-c1 -i - -o " + quote(curve) + " -K 9 < " + quote(input),
           cli + " interpolate -m sa-c1 -i <(cat " + quote(input) + ") -o " + quote(curve) + " -K 9",
       }) {
    const RunResult r = run_bash(how);
    EXPECT_EQ(r.code, 0) << how << "\n" << r.err;
    EXPECT_EQ(read_file(curve), expected) << how;
    fs::remove(curve);
  }
  // A bad line read from a pipe is named as standard input's.
  const RunResult r = run_bash("printf '1,0,0,0,1,0,0,0,1\\n1,0\\n' | " + cli + " interpolate -m sa-c1 -i - -o " + quote(curve));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("<stdin>:2: "));
  EXPECT_TRUE(outputs().empty());
}

TEST_F(Cli, UnboundedAndOversizedInputStopAtTheCap) {
  const std::string cli = quote(RIEMBEZ_CLI), out = " -o " + quote(curve);
  // A device, not a file: refused without reading.
  RunResult r = run(std::string("interpolate -m sa-c1 -i /dev/zero") + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("/dev/zero: cannot read the data file: it is a character device"));
  // Zeros through a pipe: not text.
  r = run_bash("head -c 100000000 /dev/zero | " + cli + " interpolate -m sa-c1 -i -" + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("<stdin>:1: a NUL byte"));
  // An endless stream of valid points: cut off at the cap.
  r = run_bash("yes 1,0,0,0,1,0,0,0,1 | " + cli + " interpolate -m sa-c1 -i - --max-input-bytes 1000000" + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, AllOf(HasSubstr("<stdin>: more than 1000000 bytes of input"), HasSubstr("--max-input-bytes")));
  // A regular file over the cap: refused before reading; a pipe exactly at the cap is fine.
  std::string text;
  for (const Mat& m : smooth_data(5)) text += data_line(m);
  write_file(input, text);
  r = interpolate("sa-c1", "--max-input-bytes " + std::to_string(text.size() - 1));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr(input + ": the file has " + std::to_string(text.size()) + " bytes"));
  EXPECT_TRUE(outputs().empty());
  r = run_bash("cat " + quote(input) + " | " + cli + " interpolate -m sa-c1 -i - --max-input-bytes " +
               std::to_string(text.size()) + out);
  EXPECT_EQ(r.code, 0) << r.err;
  fs::remove(curve);
  r = run_bash("cat " + quote(input) + " | " + cli + " interpolate -m sa-c1 -i - --max-input-bytes " +
               std::to_string(text.size() - 1) + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(outputs().empty());
}

TEST_F(Cli, DirectoryAndSizeCapOptions) {
  RunResult r = run("interpolate -m sa-c1 -i " + quote((root / "in").string()) + " -o " + quote(curve));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("it is a directory"));
  // 65 x 65 fields: above the default --max-n of 64, accepted with --max-n 65.
  std::string text;
  for (int k = 0; k < 4; ++k) text += data_line(Mat::Identity(65, 65));
  write_file(input, text);
  r = interpolate("sa-c1");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, AllOf(HasSubstr(input + ":1: 4225 fields imply SO(65)"), HasSubstr("--max-n")));
  EXPECT_TRUE(outputs().empty());
  // Three points are too few for sa-c1: that message shows the reader accepted
  // them (running a method on SO(65) would take long).
  write_file(input, text.substr(0, text.size() / 4 * 3));
  r = interpolate("sa-c1", "--max-n 65");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr(input + ": method 'sa-c1' needs at least 4 data points")) << r.err;
  for (const char* bad : {"--max-n 0", "--max-n x", "--max-input-bytes 0", "--max-input-bytes -5"})
    EXPECT_EQ(interpolate("sa-c1", bad).code, 2) << bad;
}

TEST_F(Cli, LoneCrLineEndsAndOverflowingTimes) {
  const auto R = smooth_data(5);
  std::string text = header();
  for (int k = 0; k < 5; ++k) {
    std::string l = data_line(R[static_cast<std::size_t>(k)], 0.5 * k);
    l.back() = '\r';
    text += l;
  }
  write_file(input, text);
  RunResult r = interpolate("sa-c1", "--samples 9");
  EXPECT_EQ(r.code, 0) << r.err;
  fs::remove(curve);
  fs::remove(summary);
  text.insert(text.rfind('\r', text.size() - 2) + 1, "1,2,3\r");  // a short line 6
  write_file(input, text);
  r = interpolate("sa-c1");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr(input + ":6: wrong number of fields")) << r.err;
  write_file(input, data_line(R[0], -1e308) + data_line(R[1], 0) + data_line(R[2], 1e308) + data_line(R[3], 1.5e308));
  r = interpolate("sa-c1");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr(input + ":4: the times span")) << r.err;
  EXPECT_TRUE(outputs().empty());
}

TEST_F(Cli, OutputNamesUpToNameMaxWork) {
  std::string text;
  for (const Mat& m : smooth_data(5)) text += data_line(m);
  write_file(input, text);
  const std::string name = std::string(251, 'c') + ".csv";  // 255 bytes
  const std::string path = (root / "out" / name).string();
  RunResult r = run("interpolate -m sa-c1 -i " + quote(input) + " -o " + quote(path) + " -K 5");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(outputs(), std::vector<std::string>{name});
  const std::string too_long = (root / "out" / (std::string(252, 'c') + ".csv")).string();
  r = run("interpolate -m sa-c1 -i " + quote(input) + " -o " + quote(too_long));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("more than the 255"));
  EXPECT_EQ(outputs(), std::vector<std::string>{name});
}

// ------------------------------------------------------- other commands ----

TEST_F(Cli, MethodsListsEveryRegisteredMethod) {
  const RunResult r = run("methods");
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> names;
  std::istringstream in(r.out);
  for (std::string l; std::getline(in, l);) {
    std::istringstream ls(l);
    std::string name, rest;
    ls >> name;
    std::getline(ls, rest);
    EXPECT_FALSE(rest.empty()) << "a description after the name: " << l;
    names.push_back(name);
  }
  EXPECT_EQ(names, MethodRegistry::builtin().names());
  EXPECT_THAT(r.out, HasSubstr(MethodRegistry::builtin().get("sa-c1").description()));
  // The spaces each method claims: whole families, or the sizes claimed.
  auto line_of = [&](const std::string& name) {
    std::istringstream in2(r.out);
    for (std::string l; std::getline(in2, l);)
      if (l.rfind(name + " ", 0) == 0) return l;
    return std::string();
  };
  EXPECT_THAT(line_of("sa-c2-exact"), HasSubstr("[spaces: SO(n), R^m, S^d, SPD(n), Gr(n,k), H^d]"));
  EXPECT_THAT(line_of("msa-ceres"), HasSubstr("[spaces: SO(n), R^m, S^d, SPD(n), Gr(n,k), H^d]"));
  EXPECT_THAT(line_of("rotation-spline"), HasSubstr("[spaces: SO(3)]"));
  // Which methods take non-uniform times.
  for (const std::string& name : MethodRegistry::builtin().names())
    EXPECT_THAT(line_of(name), HasSubstr(MethodRegistry::builtin().get(name).nonuniform_times()
                                             ? "[times: any increasing]"
                                             : "[times: uniform]"))
        << name;
  EXPECT_THAT(line_of("rotation-spline"), HasSubstr("[times: any increasing]"));
}

TEST_F(Cli, VersionAndHelp) {
  RunResult r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, StartsWith("riembez "));
  r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, AllOf(HasSubstr("interpolate"), HasSubstr("methods")));
  r = run("interpolate --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, AllOf(HasSubstr("--samples"), HasSubstr("--format"), HasSubstr("--json")));
}

}  // namespace
}  // namespace riembez
