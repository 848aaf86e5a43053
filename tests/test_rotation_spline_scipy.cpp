// rotation-spline against scipy itself: scripts/scipy_rotation_spline.py runs
// scipy.spatial.transform.RotationSpline (RIEMBEZ_PYTHON, /usr/bin/python3
// here) on the same data, and the rotations, body angular rates (scipy's
// order 1) and angular accelerations (order 2) must agree to 1e-9 at 1000
// evaluation times; the number of fixed-point solves must be the same.
// Our rates and accelerations come from the curve's exact Taylor2 jets, not
// from scipy's closed forms, so this also checks the jets.
//
// Data: the docstring example (times 0, 10, 20, 40; Euler angles in degrees,
// both the extrinsic 'xyz' of REFERENCES.md and the intrinsic 'XYZ' the
// docstring of scipy 1.10 uses), 50 random rotations with non-uniform times
// (random steps up to 1.2 rad; and steps up to 0.5 rad on time scales 1e-6
// and 1e3, which pin down scipy's stopping rule), 50 Haar-random
// rotations with non-uniform times (scipy stops its fixed point unconverged
// after 10 solves; we must reproduce that curve too), and a uniform-time
// problem through the Method.
// The interpreter is the first of RIEMBEZ_PYTHON (CMake's) and
// /usr/bin/python3 that can import scipy, so the comparison runs under plain
// ctest whenever Debian's python3-scipy is installed, whatever CMake found.
// If neither can, the tests are skipped, saying so (failed instead when
// RIEMBEZ_REQUIRE_SCIPY=1).
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "riembez/core/error.hpp"
#include "riembez/methods/so3_methods.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

namespace fs = std::filesystem;
using Vec3 = Eigen::Vector3d;

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string g17(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct ScipyRow {
  double t = 0.0;
  Mat R;
  Vec3 rate, acc;
};

struct ScipyResult {
  bool skipped = false;
  std::string why;
  std::vector<ScipyRow> rows;
  int solves = -1;
};

/// The first interpreter that can import scipy, or "" (checked once).
const std::string& scipy_python() {
  static const std::string found = [] {
    for (const std::string& candidate : {std::string(RIEMBEZ_PYTHON), std::string("/usr/bin/python3")}) {
      if (candidate.empty()) continue;
      const std::string cmd = "timeout -k 5 60 " + quote(candidate) + " -c 'import scipy' > /dev/null 2>&1";
      const int status = std::system(cmd.c_str());
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return candidate;
    }
    return std::string();
  }();
  return found;
}

/// Runs the script on (times, rotations), evaluated at eval_times.
ScipyResult run_scipy(const std::vector<double>& times, const std::vector<Mat>& rotations,
                      const std::vector<double>& eval_times) {
  ScipyResult res;
  const std::string python = scipy_python();
  if (python.empty()) {
    res.skipped = true;
    res.why = std::string("neither RIEMBEZ_PYTHON ('") + RIEMBEZ_PYTHON + "') nor /usr/bin/python3 can import scipy";
    return res;
  }
  const testing::TempDir tmp("riembez-test-scipy");  // removed on every exit
  const fs::path dir = tmp.path();
  {
    std::ofstream d(dir / "data.csv");
    d << "t,m11,m12,m13,m21,m22,m23,m31,m32,m33\n";
    for (std::size_t k = 0; k < times.size(); ++k) {
      d << g17(times[k]);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) d << "," << g17(rotations[k](i, j));
      d << "\n";
    }
    std::ofstream e(dir / "times.csv");
    e << "t\n";
    for (double t : eval_times) e << g17(t) << "\n";
  }
  const std::string script = std::string(RIEMBEZ_SOURCE_DIR) + "/scripts/scipy_rotation_spline.py";
  const std::string cmd = "timeout -k 5 120 " + quote(python) + " " + quote(script) + " --data " +
                          quote((dir / "data.csv").string()) + " --times " + quote((dir / "times.csv").string()) +
                          " --out " + quote((dir / "out.csv").string()) + " > " + quote((dir / "stdout").string()) +
                          " 2> " + quote((dir / "stderr").string());
  const int status = std::system(cmd.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const std::string err = slurp(dir / "stderr"), out = slurp(dir / "stdout");
  if (code == 3) {
    res.skipped = true;
    res.why = "scipy is not available to " + python + ": " + err;
  } else if (code != 0) {
    throw Error("scipy_rotation_spline.py failed (exit " + std::to_string(code) + "): " + err);
  } else {
    std::ifstream f(dir / "out.csv");
    std::string line;
    std::getline(f, line);  // header
    while (std::getline(f, line)) {
      std::vector<double> v;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
      if (v.size() != 16) throw Error("bad line in scipy output: " + line);
      ScipyRow r;
      r.t = v[0];
      r.R = Mat(3, 3);
      for (int i = 0; i < 9; ++i) r.R(i / 3, i % 3) = v[1 + i];
      r.rate = Vec3(v[10], v[11], v[12]);
      r.acc = Vec3(v[13], v[14], v[15]);
      res.rows.push_back(r);
    }
    const auto pos = out.find("\"solves\": ");
    if (pos != std::string::npos) {
      const std::string rest = out.substr(pos + 10);
      if (rest.rfind("null", 0) != 0) res.solves = std::stoi(rest);
    }
    std::printf("scipy: %s", out.c_str());
  }
  return res;
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> t;
  for (int k = 0; k < n; ++k) t.push_back(k == n - 1 ? b : a + (b - a) * k / (n - 1));
  return t;
}

/// Compares our curve with scipy at 1000 times. Rates and accelerations are
/// compared relative to their largest norm over the grid (the docstring
/// example has rates ~ 0.05 rad/s, the random data ~ 1 rad/s).
void compare_with_scipy(const so3::RotationSplineCurve& c, const std::vector<double>& times,
                        const std::vector<Mat>& rotations, const std::string& what) {
  const std::vector<double> eval = linspace(times.front(), times.back(), 1000);
  const ScipyResult s = run_scipy(times, rotations, eval);
  if (s.skipped) {
    // RIEMBEZ_REQUIRE_SCIPY=1 (e.g. on a machine that must run the
    // comparison): a missing scipy is a failure, not a skip.
    const char* req = std::getenv("RIEMBEZ_REQUIRE_SCIPY");
    if (req != nullptr && std::string(req) == "1") FAIL() << "RIEMBEZ_REQUIRE_SCIPY=1 but " << s.why;
    GTEST_SKIP() << s.why;
  }
  ASSERT_EQ(s.rows.size(), eval.size());
  double rate_scale = 0.0, acc_scale = 0.0;
  for (const ScipyRow& r : s.rows) {
    rate_scale = std::max(rate_scale, r.rate.norm());
    acc_scale = std::max(acc_scale, r.acc.norm());
  }
  double dR = 0.0, dw = 0.0, da = 0.0;
  // The batch path (the SO(3) kernel's jets) as well as the Taylor2 jets.
  const CurveSamples batch = c.evaluate_batch(eval, 2);
  std::vector<double> bw(3 * eval.size()), ba(3 * eval.size());
  so3_body_rates(batch, bw.data(), ba.data());
  for (std::size_t k = 0; k < eval.size(); ++k) {
    const ScipyRow& r = s.rows[k];
    ASSERT_EQ(r.t, eval[k]);
    dR = std::max(dR, (c.evaluate(r.t) - r.R).norm());
    dR = std::max(dR, (batch.value_at(k) - r.R).norm());
    dw = std::max(dw, (c.angular_rate(r.t) - r.rate).norm());
    da = std::max(da, (c.angular_acceleration(r.t) - r.acc).norm());
    dw = std::max(dw, (Vec3(bw[3 * k], bw[3 * k + 1], bw[3 * k + 2]) - r.rate).norm());
    da = std::max(da, (Vec3(ba[3 * k], ba[3 * k + 1], ba[3 * k + 2]) - r.acc).norm());
  }
  std::printf("%s: %d solves (scipy %d), converged %d; max |dR|_F %.2e, |dw| %.2e of %.2e, |da| %.2e of %.2e\n",
              what.c_str(), c.iterations(), s.solves, c.converged(), dR, dw, rate_scale, da, acc_scale);
  EXPECT_LE(dR, 1e-9) << what;
  EXPECT_LE(dw, 1e-9 * std::max(1.0, rate_scale)) << what;
  EXPECT_LE(da, 1e-9 * std::max(1.0, acc_scale)) << what;
  // Stricter, relative to the actual scales: a mismatch in a small quantity
  // must not hide behind the absolute floor.
  EXPECT_LE(dw, 1e-9 * rate_scale) << what;
  EXPECT_LE(da, 1e-9 * acc_scale) << what;
  if (s.solves >= 0) {
    EXPECT_EQ(c.iterations(), s.solves) << what << ": same fixed-point path as scipy";
  } else {
    std::printf("NOTICE %s: scipy's solves could not be counted (\"solves\": null or missing in the script's "
                "output), so the check that we take the same fixed-point path as scipy was NOT made\n",
                what.c_str());
  }
}

Mat axis_rotation(int axis, double angle) {
  Vec3 a = Vec3::Zero();
  a(axis) = angle;
  return so::exp_skew(Mat(so::hat3(a(0), a(1), a(2))));
}

/// scipy's from_euler(seq, angles, degrees=True) for seq = "xyz" (extrinsic:
/// about the fixed x, then y, then z: R = Rz Ry Rx) or "XYZ" (intrinsic:
/// R = Rx Ry Rz).
Mat from_euler_degrees(const std::string& seq, const Vec3& deg) {
  const Vec3 a = deg * (so::kPi / 180.0);
  const Mat X = axis_rotation(0, a(0)), Y = axis_rotation(1, a(1)), Z = axis_rotation(2, a(2));
  return seq == "xyz" ? Mat(Z * Y * X) : Mat(X * Y * Z);
}

TEST(RotationSplineScipy, DocstringExample) {
  const std::vector<double> times = {0, 10, 20, 40};
  const std::vector<Vec3> angles = {{-10, 20, 30}, {0, 15, 40}, {-30, 45, 30}, {20, 45, 90}};
  for (const char* seq_name : {"xyz", "XYZ"}) {
    const std::string seq = seq_name;
    std::vector<Mat> R;
    for (const Vec3& a : angles) R.push_back(from_euler_degrees(seq, a));
    const so3::RotationSplineCurve c(times, R);
    compare_with_scipy(c, times, R, "docstring example, Euler " + seq);
    if (::testing::Test::IsSkipped()) return;
  }
}

std::vector<double> random_times(int N, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> t{1.5};
  for (int k = 0; k < N; ++k) t.push_back(t.back() + 0.1 + 1.9 * rng.uniform());
  return t;
}

TEST(RotationSplineScipy, FiftyRandomRotationsNonUniformTimes) {
  const int N = 49;
  Rng rng(2024);
  const ManifoldPtr M = make_special_orthogonal(3);
  std::vector<Mat> R{M->random_point(rng)};
  for (int k = 0; k < N; ++k) {
    Vec3 axis(rng.normal(), rng.normal(), rng.normal());
    axis *= 1.2 * rng.uniform() / axis.norm();
    R.push_back(R.back() * so::exp_skew(Mat(so::hat3(axis(0), axis(1), axis(2)))));
  }
  const std::vector<double> times = random_times(N, 2025);
  const so3::RotationSplineCurve c(times, R);
  EXPECT_TRUE(c.converged());
  compare_with_scipy(c, times, R, "50 random steps <= 1.2 rad, non-uniform times");
}

TEST(RotationSplineScipy, StoppingRuleIsAbsolutePlusRelativeAsInScipy) {
  // scipy stops when |delta| < 1e-9 (1 + |w|) componentwise: relative for
  // large rates, absolute for small ones. The same 50 rotations (steps up to
  // 0.5 rad) on time scales 1e-6 (rates ~ 1e6 rad/s) and 1e3 (~ 1e-3 rad/s)
  // converge in fewer than 10 solves, and the count depends on that exact
  // form (a purely absolute or purely relative rule gives another count).
  const int N = 49;
  Rng rng(2030);
  const ManifoldPtr M = make_special_orthogonal(3);
  std::vector<Mat> R{M->random_point(rng)};
  for (int k = 0; k < N; ++k) {
    Vec3 axis(rng.normal(), rng.normal(), rng.normal());
    axis *= 0.5 * rng.uniform() / axis.norm();
    R.push_back(R.back() * so::exp_skew(Mat(so::hat3(axis(0), axis(1), axis(2)))));
  }
  for (double scale : {1e-6, 1e3}) {
    std::vector<double> times = random_times(N, 2031);
    for (double& t : times) t *= scale;
    const so3::RotationSplineCurve c(times, R);
    EXPECT_TRUE(c.converged());
    EXPECT_LT(c.iterations(), 10);
    char label[64];
    std::snprintf(label, sizeof label, "50 random steps <= 0.5 rad, time scale %g", scale);
    compare_with_scipy(c, times, R, label);
    if (::testing::Test::IsSkipped()) return;
  }
}

TEST(RotationSplineScipy, FiftyHaarRandomRotationsWhereScipyStopsUnconverged) {
  const int N = 49;
  Rng rng(2026);
  const ManifoldPtr M = make_special_orthogonal(3);
  std::vector<Mat> R;
  for (int k = 0; k <= N; ++k) R.push_back(M->random_point(rng));
  const std::vector<double> times = random_times(N, 2027);
  const so3::RotationSplineCurve c(times, R);
  EXPECT_FALSE(c.converged()) << "this data set is meant to exercise scipy's iteration cap";
  compare_with_scipy(c, times, R, "50 Haar-random rotations, non-uniform times");
}

TEST(RotationSplineScipy, MethodOnUniformTimes) {
  const int N = 20;
  InterpolationProblem p;
  p.manifold = make_special_orthogonal(3);
  p.points = testing::random_walk(*p.manifold, N, 0.9, 2028);
  p.t0 = -2.0;
  p.dt = 0.3;
  const Solution s = make_rotation_spline()->solve(p);
  const auto* c = dynamic_cast<const so3::RotationSplineCurve*>(s.curve.get());
  ASSERT_NE(c, nullptr);
  std::vector<double> times;
  for (int k = 0; k <= N; ++k) times.push_back(p.time(k));
  compare_with_scipy(*c, times, p.points, "method, uniform times");
}

/// `riembez interpolate --derivatives`: its angular rate and acceleration
/// columns against scipy's RotationSpline(t, 1) and (t, 2) at the same
/// times (the K samples and both sides of every knot), to 1e-8 of their
/// scale; the ambient velocity is R hat(w) and the acceleration R hat(a).
void expect_cli_derivatives_equal_scipy(const std::vector<double>& times) {
  const int N = static_cast<int>(times.size()) - 1;
  const ManifoldPtr M = make_special_orthogonal(3);
  const std::vector<Mat> R = testing::random_walk(*M, N, 0.8, 2040);
  const testing::TempDir tmp("riembez-test-cli-derivatives");
  const fs::path dir = tmp.path();
  {
    std::ofstream d(dir / "data.csv");
    for (int k = 0; k <= N; ++k) {
      d << g17(times[static_cast<std::size_t>(k)]);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) d << "," << g17(R[static_cast<std::size_t>(k)](i, j));
      d << "\n";
    }
  }
  const std::string cmd = std::string(RIEMBEZ_CLI) + " interpolate -m rotation-spline -i " +
                          quote((dir / "data.csv").string()) + " -o " + quote((dir / "curve.csv").string()) +
                          " --derivatives " + quote((dir / "d.csv").string()) + " -K 121 > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream f(dir / "d.csv");
  std::string line;
  std::getline(f, line);
  std::string expected = "t,side";
  for (const char* part : {"v", "a"})
    for (int e = 1; e <= 9; ++e) expected += std::string(",") + part + "_" + std::to_string(e);
  EXPECT_EQ(line, expected + ",wx,wy,wz,ax,ay,az");
  std::vector<double> ts;
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    int col = 0;
    while (std::getline(ss, cell, ',')) {
      if (col++ == 1) {
        ASSERT_TRUE(cell == "+" || cell == "-") << line;
        continue;
      }
      v.push_back(std::stod(cell));
    }
    ASSERT_EQ(v.size(), 25u) << line;
    ts.push_back(v[0]);
    rows.push_back(v);
  }
  EXPECT_GE(rows.size(), 121u + (N - 1));  // the samples and the other side of every interior knot
  const ScipyResult s = run_scipy(times, R, ts);
  if (s.skipped) GTEST_SKIP() << s.why;
  ASSERT_EQ(s.rows.size(), rows.size());
  double rate_scale = 0.0, acc_scale = 0.0, dw = 0.0, da = 0.0, dv = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const ScipyRow& r = s.rows[k];
    rate_scale = std::max(rate_scale, r.rate.norm());
    acc_scale = std::max(acc_scale, r.acc.norm());
    const Vec3 w(rows[k][19], rows[k][20], rows[k][21]), a(rows[k][22], rows[k][23], rows[k][24]);
    dw = std::max(dw, (w - r.rate).norm());
    da = std::max(da, (a - r.acc).norm());
    Mat V(3, 3), A(3, 3);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) V(i, j) = rows[k][1 + 3 * i + j], A(i, j) = rows[k][10 + 3 * i + j];
    dv = std::max(dv, (V - r.R * so::hat3(r.rate(0), r.rate(1), r.rate(2))).norm());
    dv = std::max(dv, (A - r.R * so::hat3(r.acc(0), r.acc(1), r.acc(2))).norm() / std::max(1.0, acc_scale));
  }
  std::printf("CLI --derivatives vs scipy: |dw| %.2e of %.2e, |da| %.2e of %.2e, ambient %.2e\n", dw, rate_scale, da,
              acc_scale, dv);
  EXPECT_LE(dw, 1e-8 * rate_scale);
  EXPECT_LE(da, 1e-8 * acc_scale);
  EXPECT_LE(dv, 1e-8 * std::max(1.0, rate_scale));
}

TEST(RotationSplineScipy, CliDerivativesEqualScipy) {
  std::vector<double> times;
  for (int k = 0; k <= 30; ++k) times.push_back(0.5 + 0.25 * k);
  expect_cli_derivatives_equal_scipy(times);
}

TEST(RotationSplineScipy, CliDerivativesEqualScipyOnNonUniformTimes) {
  // The data file's time column is not uniform: the CLI keeps the times as
  // read and rotation-spline builds on them, as scipy does.
  expect_cli_derivatives_equal_scipy(random_times(30, 2041));
}

}  // namespace
}  // namespace riembez
