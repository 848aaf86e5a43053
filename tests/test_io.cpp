// Unit tests of riembez/experiments/io.hpp: the data CSV reader (header
// detection, time column, quaternions, every error with its line number),
// the curve CSV writer (exact header, sample times, 17-digit round trip), the
// summary JSON and the atomic output files. Fixed data and seeds only.
#include "riembez/geometry/so_n.hpp"
#include "riembez/experiments/io.hpp"

#include <stdlib.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include "riembez/core/error.hpp"
#include "riembez/methods/method.hpp"
#include "test_support.hpp"

// Failing fsync on demand: this definition takes the place of libc's for the
// whole test binary (the library is linked statically into it), so that
// AtomicFile::commit's failure path can be driven. Otherwise it is fsync.
namespace {
std::atomic<bool> g_fail_fsync{false};
}  // namespace
extern "C" int fsync(int fd) {
  if (g_fail_fsync.load()) {
    errno = EIO;
    return -1;
  }
  return static_cast<int>(::syscall(SYS_fsync, fd));
}

namespace riembez {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

Mat rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// One data line: optional time, then the row-major matrix, 17 digits.
std::string line(const Mat& R, std::optional<double> t = std::nullopt) {
  std::string s = t ? io::format_double(*t) : "";
  for (int i = 0; i < R.rows(); ++i)
    for (int j = 0; j < R.cols(); ++j) s += (s.empty() ? "" : ",") + io::format_double(R(i, j));
  return s + "\n";
}

/// Four small rotations along a smooth path.
std::vector<Mat> sample_rotations(int count = 4) {
  std::vector<Mat> R;
  for (int k = 0; k < count; ++k) R.push_back(rot(0.3 * k, Eigen::Vector3d(1, 2, 3)) * rot(0.1 * k * k, Eigen::Vector3d(0, 1, 0)));
  return R;
}

std::string data_text(const std::vector<Mat>& R, std::optional<double> t0 = std::nullopt, double dt = 1.0) {
  std::string s;
  for (std::size_t k = 0; k < R.size(); ++k)
    s += line(R[k], t0 ? std::optional<double>(*t0 + dt * static_cast<double>(k)) : std::nullopt);
  return s;
}

/// The InputError thrown by f (fails the test if none is).
InputError input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return InputError("", "");
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return InputError("", "");
}

InputError parse_error(const std::string& text, const io::DataReadOptions& opt = {}) {
  return input_error_of([&] { (void)io::parse_data_csv(text, "data.csv", opt); });
}

// ---------------------------------------------------------------- numbers --

TEST(IoParseNumber, AcceptsCNumbersOnlyWhenTheWholeFieldIsConsumed) {
  EXPECT_EQ(io::parse_number("1.5"), 1.5);
  EXPECT_EQ(io::parse_number("  -2e-3 "), -2e-3);
  EXPECT_EQ(io::parse_number("+3"), 3.0);
  EXPECT_EQ(io::parse_number("0"), 0.0);
  EXPECT_TRUE(std::isnan(*io::parse_number("nan")));
  EXPECT_TRUE(std::isnan(*io::parse_number("NaN")));
  EXPECT_EQ(io::parse_number("-inf"), -HUGE_VAL);
  EXPECT_EQ(io::parse_number("1e400"), HUGE_VAL);  // overflow: reported later as not finite
  for (const char* bad : {"", " ", "1.5x", "x", "1..5", "0x10", "+-1", "++1", "1 2", "1,5", "--1", "e5"})
    EXPECT_FALSE(io::parse_number(bad).has_value()) << "'" << bad << "'";
}

TEST(IoFormatDouble, IsPercent17gAndRoundTripsBitExactly) {
  EXPECT_EQ(io::format_double(0.1), "0.10000000000000001");
  EXPECT_EQ(io::format_double(1.0), "1");
  std::mt19937_64 gen(20190826);  // fixed seed
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 20000; ++trial) {
    double x;
    if (trial % 2 == 0) {
      x = unit(gen);
    } else {  // arbitrary finite bit patterns, all exponents
      const std::uint64_t bits = gen();
      std::memcpy(&x, &bits, sizeof x);
      if (!std::isfinite(x)) continue;
    }
    const std::string s = io::format_double(x);
    char ref[64];
    std::snprintf(ref, sizeof ref, "%.17g", x);
    ASSERT_EQ(s, ref);
    const auto back = io::parse_number(s);
    ASSERT_TRUE(back.has_value()) << s;
    ASSERT_EQ(std::memcmp(&x, &*back, sizeof x), 0) << s;
  }
}

// ---------------------------------------------------------------- reader ---

TEST(IoReadDataCsv, MatricesWithoutHeaderOrTimes) {
  const auto R = sample_rotations();
  const io::DataSet d = io::parse_data_csv(data_text(R), "data.csv");
  EXPECT_EQ(d.n, 3);
  EXPECT_EQ(d.N(), 3);
  EXPECT_FALSE(d.has_time_column);
  EXPECT_EQ(d.t0, 0.0);
  EXPECT_EQ(d.dt, 1.0);
  EXPECT_EQ(d.lines, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(d.times, (std::vector<double>{0, 1, 2, 3}));
  for (int k = 0; k < 4; ++k) EXPECT_EQ(d.points[k], R[k]) << "17 digits must read back exactly";
}

TEST(IoReadDataCsv, HeaderBlankLinesWhitespaceCrlfAndBom) {
  const auto R = sample_rotations();
  std::string text = "\xEF\xBB\xBF t , m11,m12,m13,m21,m22,m23,m31,m32,m33\r\n\r\n";
  for (std::size_t k = 0; k < R.size(); ++k) {
    std::string l = line(R[k], 0.5 * k);
    std::string spaced;
    for (char c : l) spaced += c == ',' ? std::string(" ,\t") : std::string(1, c);
    spaced.insert(spaced.size() - 1, "  \r");
    text += "   " + spaced + "\n";  // blank line after every point
  }
  const io::DataSet d = io::parse_data_csv(text, "data.csv");
  EXPECT_EQ(d.N(), 3);
  EXPECT_TRUE(d.has_time_column);
  EXPECT_EQ(d.lines, (std::vector<int>{3, 5, 7, 9}));
  EXPECT_EQ(d.t0, 0.0);
  EXPECT_EQ(d.dt, 0.5);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(d.points[k], R[k]);
}

TEST(IoReadDataCsv, AFirstLineWithSomeNumbersIsDataNotAHeader) {
  // A typo in the first data line must not be swallowed as a header.
  const auto R = sample_rotations();
  std::string text = data_text(R);
  text.replace(text.find(','), 1, ",O");  // field 2 becomes "O<number>"
  const InputError e = parse_error(text);
  EXPECT_EQ(e.where(), "data.csv:1");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("field 2"), HasSubstr("not a number")));
}

TEST(IoReadDataCsv, OnlyTheFirstLineCanBeAHeader) {
  const auto R = sample_rotations();
  const InputError e = parse_error("a,b,c,d,e,f,g,h,i\n" + line(R[0]) + "a,b,c,d,e,f,g,h,i\n");
  EXPECT_EQ(e.where(), "data.csv:3");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("field 1"), HasSubstr("'a'")));
}

TEST(IoReadDataCsv, TimeColumnGivesT0AndDt) {
  const auto R = sample_rotations(5);
  const io::DataSet d = io::parse_data_csv(data_text(R, 1.0, 2.0), "data.csv");
  EXPECT_TRUE(d.has_time_column);
  EXPECT_EQ(d.t0, 1.0);
  EXPECT_EQ(d.dt, 2.0);
  EXPECT_EQ(d.times, (std::vector<double>{1, 3, 5, 7, 9}));
  const InterpolationProblem p = io::make_problem(d);
  EXPECT_EQ(p.manifold->name(), "SO(3)");
  EXPECT_EQ(p.t0, 1.0);
  EXPECT_EQ(p.dt, 2.0);
  EXPECT_EQ(p.N(), 4);
}

TEST(IoReadDataCsv, TimesAreUniformToRoundingOfDecimalSteps) {
  // 0.1 * k is not exactly representable; printed values are still uniform.
  const auto R = sample_rotations(5);
  std::string text;
  for (int k = 0; k < 5; ++k) text += line(R[k], 1e3 + 0.1 * k);
  const io::DataSet d = io::parse_data_csv(text, "data.csv");
  EXPECT_NEAR(d.dt, 0.1, 1e-12);
  EXPECT_EQ(d.t0, 1e3);
}

TEST(IoReadDataCsv, OptionsGiveTimesWithoutATimeColumn) {
  io::DataReadOptions opt;
  opt.t0 = 2.0;
  opt.dt = 0.25;
  const io::DataSet d = io::parse_data_csv(data_text(sample_rotations()), "data.csv", opt);
  EXPECT_EQ(d.t0, 2.0);
  EXPECT_EQ(d.dt, 0.25);
  EXPECT_EQ(d.times, (std::vector<double>{2, 2.25, 2.5, 2.75}));
}

TEST(IoReadDataCsv, TimeColumnAndTimeOptionsConflict) {
  io::DataReadOptions opt;
  opt.dt = 0.5;
  const InputError e = parse_error("time,a,b,c,d,e,f,g,h,i\n" + data_text(sample_rotations(), 0.0), opt);
  EXPECT_EQ(e.where(), "data.csv:2");
  EXPECT_THAT(e.problem(), HasSubstr("time column"));
}

TEST(IoReadDataCsv, BadTimeOptions) {
  io::DataReadOptions opt;
  opt.dt = 0.0;
  EXPECT_THAT(parse_error(data_text(sample_rotations()), opt).what(), HasSubstr("--dt"));
  opt.dt = -1.0;
  EXPECT_THAT(parse_error(data_text(sample_rotations()), opt).what(), HasSubstr("--dt"));
  opt.dt.reset();
  opt.t0 = std::numeric_limits<double>::infinity();
  EXPECT_THAT(parse_error(data_text(sample_rotations()), opt).what(), HasSubstr("--t0"));
}

TEST(IoReadDataCsv, TimesMustIncreaseStrictly) {
  const auto R = sample_rotations();
  const std::string text = "t,a,b,c,d,e,f,g,h,i\n" + line(R[0], 0.0) + line(R[1], 1.0) + line(R[2], 1.0) + line(R[3], 3.0);
  const InputError e = parse_error(text);
  EXPECT_EQ(e.where(), "data.csv:4");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("strictly increasing"), HasSubstr("line 3")));
}

TEST(IoReadDataCsv, TimesOffTheUniformGridAreKeptAsRead) {
  const auto R = sample_rotations(5);
  const std::string text = line(R[0], 0.0) + line(R[1], 1.0) + line(R[2], 2.0) + line(R[3], 3.5) + line(R[4], 4.0);
  const io::DataSet d = io::parse_data_csv(text, "data.csv");
  EXPECT_FALSE(d.uniform_times);
  EXPECT_EQ(d.times, (std::vector<double>{0.0, 1.0, 2.0, 3.5, 4.0}));
  EXPECT_EQ(io::make_problem(d).times, d.times);
  // Uniform means within 1e-9 relative to dt: 1e-8 off is non-uniform, 1e-11 uniform.
  const std::string slightly = line(R[0], 0.0) + line(R[1], 1.0 + 1e-8) + line(R[2], 2.0) + line(R[3], 3.0);
  EXPECT_FALSE(io::parse_data_csv(slightly, "data.csv").uniform_times);
  const std::string tiny = line(R[0], 0.0) + line(R[1], 1.0 + 1e-11) + line(R[2], 2.0) + line(R[3], 3.0);
  const io::DataSet t = io::parse_data_csv(tiny, "data.csv");
  EXPECT_TRUE(t.uniform_times);
  EXPECT_TRUE(io::make_problem(t).uniform_times());
  EXPECT_EQ(t.dt, 1.0);
}

TEST(IoReadDataCsv, InfersNFromTheFieldCount) {
  const Mat R2 = (Mat(2, 2) << std::cos(0.3), -std::sin(0.3), std::sin(0.3), std::cos(0.3)).finished();
  io::DataSet d = io::parse_data_csv(line(Mat::Identity(2, 2)) + line(R2), "so2.csv");
  EXPECT_EQ(d.n, 2);
  EXPECT_FALSE(d.has_time_column);
  d = io::parse_data_csv(line(Mat::Identity(2, 2), 0.0) + line(R2, 1.0), "so2.csv");
  EXPECT_EQ(d.n, 2);
  EXPECT_TRUE(d.has_time_column);
  Mat R4 = Mat::Identity(4, 4);
  R4.block(0, 0, 3, 3) = rot(0.4, Eigen::Vector3d(0, 0, 1));
  d = io::parse_data_csv(line(Mat::Identity(4, 4), 5.0) + line(R4, 6.0), "so4.csv");
  EXPECT_EQ(d.n, 4);
  EXPECT_TRUE(d.has_time_column);
  EXPECT_EQ(d.points[1], R4);
  for (const char* bad : {"1\n", "1,0\n", "1,0,0\n", "1,0,0,0,1,0,0\n", "1,0,0,0,0,1,0,0,0,0,1\n"}) {
    const InputError e = parse_error(bad);
    EXPECT_EQ(e.where(), "data.csv:1") << bad;
    EXPECT_THAT(e.problem(), HasSubstr("cannot infer n")) << bad;
  }
}

TEST(IoReadDataCsv, Quaternions) {
  io::DataReadOptions opt;
  opt.format = io::DataFormat::Quaternion;
  const double c = std::cos(so::kPi / 4), s = std::sin(so::kPi / 4);
  const std::string text = "w,x,y,z\n1,0,0,0\n" + io::format_double(c) + ",0,0," + io::format_double(s) + "\n" +
                           io::format_double(-c) + ",0,0," + io::format_double(-s) + "\n" +
                           "1.0000005,0,0,0\n";  // |q| within 1e-6 of 1: normalised
  const io::DataSet d = io::parse_data_csv(text, "q.csv", opt);
  ASSERT_EQ(d.N(), 3);
  EXPECT_EQ(d.n, 3);
  EXPECT_EQ(d.lines, (std::vector<int>{2, 3, 4, 5}));
  const Mat Rz = (Mat(3, 3) << 0, -1, 0, 1, 0, 0, 0, 0, 1).finished();  // +90 degrees about z
  EXPECT_MAT_NEAR(d.points[0], Mat::Identity(3, 3), 0.0);
  EXPECT_MAT_NEAR(d.points[1], Rz, 1e-15);
  EXPECT_MAT_NEAR(d.points[2], Rz, 1e-15);  // -q is the same rotation
  EXPECT_MAT_NEAR(d.points[3], Mat::Identity(3, 3), 1e-15);
  // Scalar first: (w,x,y,z) = (cos a/2, sin a/2 u) against Eigen's AngleAxis.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, -2, 0.5).normalized()));
  const std::string one = io::format_double(q.w()) + "," + io::format_double(q.x()) + "," + io::format_double(q.y()) +
                          "," + io::format_double(q.z()) + "\n";
  EXPECT_MAT_NEAR(io::parse_data_csv(one, "q.csv", opt).points[0], Mat(q.toRotationMatrix()), 1e-15);
}

TEST(IoReadDataCsv, QuaternionsWithTimeAndErrors) {
  io::DataReadOptions opt;
  opt.format = io::DataFormat::Quaternion;
  const io::DataSet d = io::parse_data_csv("0,1,0,0,0\n0.5,1,0,0,0\n1,1,0,0,0\n", "q.csv", opt);
  EXPECT_TRUE(d.has_time_column);
  EXPECT_EQ(d.dt, 0.5);
  InputError e = parse_error("1,0,0,0\n1.01,0,0,0\n", opt);
  EXPECT_EQ(e.where(), "data.csv:2");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("norm"), HasSubstr("1.01")));
  e = parse_error("1,0,0\n", opt);
  EXPECT_EQ(e.where(), "data.csv:1");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("expected 4 fields"), HasSubstr("got 3")));
  e = parse_error("1,0,0,0\n1,0,0,0,0\n", opt);
  EXPECT_EQ(e.where(), "data.csv:2");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("expected 4 fields"), HasSubstr("got 5")));
  // q = (0,1,0,0) vs (1,0,0,0): 180 degrees apart, consecutive -> cut locus.
  e = parse_error("1,0,0,0\n0,1,0,0\n", opt);
  EXPECT_EQ(e.where(), "data.csv:2");
  EXPECT_THAT(e.problem(), HasSubstr("cut locus"));
}

struct BadLine {
  const char* name;
  std::string bad_line;  // replaces data line 3 (file line 4, after a header)
  std::vector<std::string> expected;
};

void PrintTo(const BadLine& b, std::ostream* os) { *os << b.name; }

class IoReadDataCsvErrors : public ::testing::TestWithParam<BadLine> {};

TEST_P(IoReadDataCsvErrors, NameFileLineAndProblem) {
  const auto R = sample_rotations(5);
  std::string text = "t,a,b,c,d,e,f,g,h,i\n" + line(R[0], 0) + line(R[1], 1) + GetParam().bad_line + line(R[3], 3) +
                     line(R[4], 4);
  const InputError e = parse_error(text);
  EXPECT_EQ(e.where(), "data.csv:4");
  EXPECT_THAT(std::string(e.what()), StartsWith("data.csv:4: "));
  for (const std::string& s : GetParam().expected) EXPECT_THAT(e.problem(), HasSubstr(s));
}

std::string with_field(const Mat& R, double t, int field, const std::string& value) {
  std::string l = line(R, t);
  l.pop_back();
  std::vector<std::string> f;
  std::stringstream ss(l);
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  f[static_cast<std::size_t>(field - 1)] = value;
  std::string out;
  for (const auto& x : f) out += (out.empty() ? "" : ",") + x;
  return out + "\n";
}

const Mat kR = rot(0.6, Eigen::Vector3d(1, 2, 3)) * rot(0.4, Eigen::Vector3d(0, 1, 0));  // = sample_rotations()[2]

INSTANTIATE_TEST_SUITE_P(
    All, IoReadDataCsvErrors,
    ::testing::Values(
        BadLine{"MalformedNumber", with_field(kR, 2, 5, "0.3.1"), {"field 5", "not a number", "'0.3.1'"}},
        BadLine{"EmptyField", with_field(kR, 2, 7, ""), {"field 7", "empty"}},
        BadLine{"MalformedTime", with_field(kR, 2, 1, "two"), {"field 1 (the time)", "not a number"}},
        BadLine{"TooShort", "2,1,0,0,0,1,0,0,0\n", {"wrong number of fields", "expected 10", "got 9", "line 2"}},
        BadLine{"TooLong", "2,1,0,0,0,1,0,0,0,1,0\n", {"expected 10", "got 11"}},
        BadLine{"NotOrthogonal", "2,1,0,0,0,1.001,0,0,0,1\n", {"|R^T R - I|_F = 0.002", "exceeds 1e-09"}},
        BadLine{"SlightlyNotOrthogonal", "2,1,0,0,0,1.00000001,0,0,0,1\n", {"|R^T R - I|_F = 2e-08"}},
        BadLine{"DetMinusOne", "2,1,0,0,0,1,0,0,0,-1\n", {"det R = -1", "reflection"}},
        BadLine{"NaN", with_field(kR, 2, 4, "nan"), {"field 4", "NaN"}},
        BadLine{"Inf", with_field(kR, 2, 10, "-inf"), {"field 10", "-Inf"}},
        BadLine{"Overflow", with_field(kR, 2, 3, "1e999"), {"field 3", "+Inf"}},
        BadLine{"InfTime", with_field(kR, 2, 1, "inf"), {"field 1 (the time)", "+Inf"}}),
    [](const ::testing::TestParamInfo<BadLine>& info) { return std::string(info.param.name); });

TEST(IoReadDataCsv, ConsecutiveCutLocusPointsNameBothLines) {
  const Mat I = Mat::Identity(3, 3);
  const Mat Rx = (Mat(3, 3) << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();  // pi about x
  const Mat near = rot(so::kPi - 1e-12, Eigen::Vector3d(0, 1, 1));
  InputError e = parse_error("# comment-free header\n" + line(rot(0.1, Eigen::Vector3d(0, 0, 1))) + line(I) + line(Rx) + line(I));
  EXPECT_EQ(e.where(), "data.csv:4");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("lines 3 and 4"), HasSubstr("cut locus"), HasSubstr("pi")));
  e = parse_error(line(I) + "\n" + line(near));
  EXPECT_EQ(e.where(), "data.csv:3");
  EXPECT_THAT(e.problem(), HasSubstr("lines 1 and 3"));
  // pi - 1e-8 is far enough from the cut locus (1e-10) to be accepted.
  EXPECT_NO_THROW((void)io::parse_data_csv(line(I) + line(rot(so::kPi - 1e-8, Eigen::Vector3d(0, 1, 1))), "d.csv"));
  // Non-consecutive points at pi are fine for the reader (a method may still fail).
  const Mat Rz90 = rot(so::kPi / 2, Eigen::Vector3d(0, 0, 1));
  EXPECT_NO_THROW((void)io::parse_data_csv(line(I) + line(Rz90) + line(Rz90 * Rz90), "d.csv"));
}

TEST(IoReadDataCsv, EmptyOrHeaderOnly) {
  EXPECT_THAT(parse_error("").what(), AllOf(HasSubstr("data.csv"), HasSubstr("no data points")));
  EXPECT_THAT(parse_error("\n  \n").what(), HasSubstr("no data points"));
  EXPECT_THAT(parse_error("t,m11\n").what(), HasSubstr("only a header"));
}

TEST(IoReadDataCsv, FromAFileAndMissingFile) {
  const testing::TempDir tmp("riembez-test-io-read");
  const fs::path dir = tmp.path();
  const std::string path = (dir / "d.csv").string();
  {
    std::ofstream f(path);
    f << "h\n" << line(Mat::Identity(3, 3)) << "1,0,0\n";
  }
  InputError e = input_error_of([&] { (void)io::read_data_csv(path); });
  EXPECT_EQ(e.where(), path + ":3");
  e = input_error_of([&] { (void)io::read_data_csv((dir / "missing.csv").string()); });
  EXPECT_EQ(e.where(), (dir / "missing.csv").string());
  EXPECT_THAT(e.problem(), HasSubstr("No such file"));
  e = input_error_of([&] { (void)io::read_data_csv(dir.string()); });
  EXPECT_THAT(e.problem(), HasSubstr("directory"));
}

TEST(IoCheckDataForMethod, TooFewPointsNamesMethodAndMinimum) {
  const Method& m = MethodRegistry::builtin().get("sa-c1");
  const io::DataSet few = io::parse_data_csv("h\n" + data_text(sample_rotations(m.min_N())), "few.csv");
  const InputError e = input_error_of([&] { io::check_data_for_method(few, m); });
  EXPECT_EQ(e.where(), "few.csv");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("'sa-c1'"), HasSubstr("at least " + std::to_string(m.min_N() + 1)),
                                 HasSubstr("got " + std::to_string(m.min_N())), HasSubstr("lines 2-")));
  const io::DataSet enough = io::parse_data_csv(data_text(sample_rotations(m.min_N() + 1)), "ok.csv");
  EXPECT_NO_THROW(io::check_data_for_method(enough, m));
}

// ------------------------------------------------------- named spaces -----

io::DataReadOptions on(const std::string& spec) {
  io::DataReadOptions opt;
  opt.manifold = make_manifold(spec);
  return opt;
}

/// One data line of numbers (17 digits), the time first if given.
std::string numbers_line(const std::vector<double>& v, std::optional<double> t = std::nullopt) {
  std::string s = t ? io::format_double(*t) : "";
  for (double x : v) s += (s.empty() ? "" : ",") + io::format_double(x);
  return s + "\n";
}

TEST(IoReadDataCsvNamed, EuclideanPointsAreColumnVectors) {
  const std::string text = "t,x,y,z\n" + numbers_line({1, 2, 3}, 0.0) + numbers_line({2, 2, 3}, 0.5) +
                           numbers_line({-1, 0.25, 1e-3}, 1.0);
  const io::DataSet d = io::parse_data_csv(text, "r3.csv", on("R^3"));
  ASSERT_TRUE(d.manifold);
  EXPECT_EQ(d.manifold->name(), "R^3");
  EXPECT_EQ(d.n, 0) << "n is SO(n)'s";
  EXPECT_TRUE(d.has_time_column);
  EXPECT_EQ(d.lines, (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(d.dt, 0.5);
  ASSERT_EQ(d.points.size(), 3u);
  EXPECT_EQ(d.points[2], (Mat(3, 1) << -1, 0.25, 1e-3).finished());
  const InterpolationProblem p = io::make_problem(d);
  EXPECT_EQ(p.manifold->name(), "R^3");
  EXPECT_EQ(p.points, d.points);
  // Without the time column.
  const io::DataSet e = io::parse_data_csv(numbers_line({1, 2}) + numbers_line({3, 4}), "r2.csv", on("R^2"));
  EXPECT_FALSE(e.has_time_column);
  EXPECT_EQ(e.points[1], (Mat(2, 1) << 3, 4).finished());
}

TEST(IoReadDataCsvNamed, So3NamedEqualsTheDefault) {
  for (const std::string& text : {data_text(sample_rotations(5)), "h\n" + data_text(sample_rotations(5), 2.0, 0.5)}) {
    const io::DataSet a = io::parse_data_csv(text, "d.csv");
    const io::DataSet b = io::parse_data_csv(text, "d.csv", on("SO(3)"));
    EXPECT_EQ(b.manifold->name(), "SO(3)");
    EXPECT_EQ(a.manifold->name(), "SO(3)");
    EXPECT_EQ(b.n, 3);
    EXPECT_EQ(a.n, 3);
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.times, b.times);
    EXPECT_EQ(a.lines, b.lines);
    EXPECT_EQ(a.t0, b.t0);
    EXPECT_EQ(a.dt, b.dt);
    EXPECT_EQ(a.has_time_column, b.has_time_column);
  }
  // A named SO(2) takes 4 fields, as the default does.
  EXPECT_EQ(io::parse_data_csv(line(Mat::Identity(2, 2)), "d.csv", on("SO(2)")).n, 2);
}

TEST(IoReadDataCsvNamed, WrongFieldCountNamesTheSpace) {
  InputError e = parse_error("h\n" + numbers_line({1, 2}), on("R^3"));
  EXPECT_EQ(e.where(), "data.csv:2");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("expected 3 or 4 fields for R^3"), HasSubstr("got 2")));
  e = parse_error(numbers_line({1, 2, 3, 4, 5}), on("R^3"));
  EXPECT_THAT(e.problem(), HasSubstr("got 5"));
  // SO(3) named: 9 or 10, never a guess from the row length.
  e = parse_error(line(Mat::Identity(2, 2)), on("SO(3)"));
  EXPECT_EQ(e.where(), "data.csv:1");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("expected 9 or 10 fields for SO(3)"), HasSubstr("got 4")));
  // A later line with another width.
  e = parse_error(numbers_line({1, 2, 3}) + "\n" + numbers_line({1, 2, 3}, 1.0), on("R^3"));
  EXPECT_EQ(e.where(), "data.csv:3");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("wrong number of fields"), HasSubstr("expected 3"), HasSubstr("R^3"),
                                 HasSubstr("line 1"), HasSubstr("got 4")));
}

TEST(IoReadDataCsvNamed, BadPointsNameLineAndSpace) {
  InputError e = parse_error(numbers_line({1, 2, 3}) + "1,nan,3\n", on("R^3"));
  EXPECT_EQ(e.where(), "data.csv:2");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("field 2"), HasSubstr("NaN")));
  e = parse_error(line(Mat::Identity(3, 3)) + "1,0,0,0,1.01,0,0,0,1\n", on("SO(3)"));
  EXPECT_EQ(e.where(), "data.csv:2");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("not a point of SO(3)"), HasSubstr("orthogonal")));
  e = parse_error(line(Mat::Identity(3, 3)) + "1,0,0,0,1,0,0,0,-1\n", on("SO(3)"));
  EXPECT_THAT(e.problem(), HasSubstr("not a point of SO(3)"));
  // check_point's tolerance is 1e-9: 1e-8 off is refused, 1e-11 accepted.
  EXPECT_THAT(parse_error("1,0,0,0,1.00000001,0,0,0,1\n", on("SO(3)")).problem(), HasSubstr("not a point of SO(3)"));
  EXPECT_NO_THROW((void)io::parse_data_csv("1,0,0,0,1.00000000001,0,0,0,1\n", "d.csv", on("SO(3)")));
}

TEST(IoReadDataCsvNamed, ConsecutiveCutLocusPointsNameBothLines) {
  const Mat Rx = (Mat(3, 3) << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();  // pi about x
  const InputError e = parse_error(line(Mat::Identity(3, 3)) + "\n" + line(Rx), on("SO(3)"));
  EXPECT_EQ(e.where(), "data.csv:3");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("lines 1 and 3"), HasSubstr("cut locus"), HasSubstr("SO(3)")));
}

TEST(IoReadDataCsvNamed, QuaternionsOnlyForSo3) {
  io::DataReadOptions opt = on("SO(3)");
  opt.format = io::DataFormat::Quaternion;
  const io::DataSet d = io::parse_data_csv("1,0,0,0\n" + numbers_line({std::cos(0.3), 0, 0, std::sin(0.3)}), "q.csv", opt);
  EXPECT_EQ(d.n, 3);
  EXPECT_MAT_NEAR(d.points[1], rot(0.6, Eigen::Vector3d(0, 0, 1)), 1e-15);
  EXPECT_EQ(d.manifold->name(), "SO(3)");
  opt = on("R^4");
  opt.format = io::DataFormat::Quaternion;
  const InputError e = parse_error("1,0,0,0\n", opt);
  EXPECT_EQ(e.where(), "--format");
  EXPECT_THAT(e.problem(), HasSubstr("R^4"));
}

TEST(IoReadDataCsvNamed, SpacesAboveTheSizeCapAreRefused) {
  InputError e = parse_error("1\n", on("SO(65)"));
  EXPECT_EQ(e.where(), "--manifold");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("SO(65)"), HasSubstr("64"), HasSubstr("--max-n")));
  EXPECT_EQ(parse_error("1\n", on("R^100")).where(), "--manifold");
  io::DataReadOptions opt = on("R^100");
  opt.max_n = 100;
  EXPECT_EQ(io::parse_data_csv(numbers_line(std::vector<double>(100, 0.5)), "d.csv", opt).points[0].rows(), 100);
}

// The spaces of the geometry redesign: the reader is generic, so these run
// as soon as make_manifold knows the space (each test skips until then).

ManifoldPtr known_manifold(const std::string& spec) {
  try {
    return make_manifold(spec);
  } catch (const InputError&) {
    return nullptr;
  }
}

#define REQUIRE_MANIFOLD(spec)                                                                  \
  if (!known_manifold(spec)) GTEST_SKIP() << "make_manifold does not know " << (spec) << " yet"; \
  static_assert(true)

/// The row-major numbers of a point matrix.
std::vector<double> row_major(const Mat& P) {
  std::vector<double> v;
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (Eigen::Index j = 0; j < P.cols(); ++j) v.push_back(P(i, j));
  return v;
}

struct SpaceCase {
  const char* name;
  const char* spec;
  std::vector<Mat> good;  // valid consecutive points
  Mat bad;                // not a point of the space
};

void PrintTo(const SpaceCase& c, std::ostream* os) { *os << c.name; }

Mat column(std::initializer_list<double> v) {
  Mat m(static_cast<Eigen::Index>(v.size()), 1);
  Eigen::Index i = 0;
  for (double x : v) m(i++, 0) = x;
  return m;
}

std::vector<SpaceCase> space_cases() {
  const double c = std::cos(0.3), s = std::sin(0.3);
  const double ch = std::cosh(0.4), sh = std::sinh(0.4);
  const Mat spd1 = (Mat(3, 3) << 2, 0.5, 0, 0.5, 1, 0.1, 0, 0.1, 3).finished();
  const Mat spd2 = (Mat(3, 3) << 1, 0, 0, 0, 2, 0, 0, 0, 0.5).finished();
  Mat gr1 = Mat::Zero(4, 2), gr2 = Mat::Zero(4, 2);
  gr1(0, 0) = gr1(1, 1) = 1;
  gr2(0, 0) = c, gr2(2, 0) = s, gr2(1, 1) = 1;
  Mat gr_bad = gr1;
  gr_bad(0, 1) = 0.1;  // columns not orthogonal
  Mat gr_long = gr1;
  gr_long(1, 1) = 1.1;  // a column not of unit length
  // SO(3) runs today, so the test bodies are known to work before the others land.
  return {
      {"So3NotOrthogonal", "SO(3)", {rot(0.1, Eigen::Vector3d(0, 0, 1)), rot(0.4, Eigen::Vector3d(1, 0, 0))},
       (Mat(3, 3) << 1, 0, 0, 0, 1, 1e-6, 0, 0, 1).finished()},
      {"SphereNotUnit", "S^2", {column({1, 0, 0}), column({c, s, 0})}, column({1, 1e-4, 0})},
      {"SphereZero", "S^2", {column({1, 0, 0}), column({c, s, 0})}, column({0, 0, 0})},
      {"SpdNotSymmetric", "SPD(3)", {spd1, spd2}, (Mat(3, 3) << 2, 0.5, 0, 0.4, 1, 0.1, 0, 0.1, 3).finished()},
      {"SpdNotPositiveDefinite", "SPD(3)", {spd1, spd2}, (Mat(3, 3) << 1, 2, 0, 2, 1, 0, 0, 0, 1).finished()},
      {"GrassmannNotOrthogonal", "Gr(4,2)", {gr1, gr2}, gr_bad},
      {"GrassmannNotUnit", "Gr(4,2)", {gr1, gr2}, gr_long},
      {"HyperbolicOffTheHyperboloid", "H^2", {column({1, 0, 0}), column({ch, sh, 0})}, column({ch + 1e-4, sh, 0})},
      {"HyperbolicLowerSheet", "H^2", {column({1, 0, 0}), column({ch, sh, 0})}, column({-ch, sh, 0})},
  };
}

class IoReadDataCsvSpaces : public ::testing::TestWithParam<SpaceCase> {};

TEST_P(IoReadDataCsvSpaces, GoodPointsReadBadPointNamesItsLine) {
  const SpaceCase& c = GetParam();
  REQUIRE_MANIFOLD(c.spec);
  const io::DataReadOptions opt = on(c.spec);
  const std::string good = numbers_line(row_major(c.good[0]), 0.0) + numbers_line(row_major(c.good[1]), 1.0);
  const io::DataSet d = io::parse_data_csv("header\n" + good, "d.csv", opt);
  EXPECT_EQ(d.manifold->name(), c.spec);
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_EQ(d.points[1], c.good[1]) << "row-major, 17 digits";
  const InputError e = parse_error("header\n" + good + "\n" + numbers_line(row_major(c.bad), 2.0), opt);
  EXPECT_EQ(e.where(), "data.csv:5");
  EXPECT_THAT(e.problem(), HasSubstr(std::string("not a point of ") + c.spec));
}

TEST_P(IoReadDataCsvSpaces, WrongFieldCount) {
  const SpaceCase& c = GetParam();
  REQUIRE_MANIFOLD(c.spec);
  const std::size_t D = static_cast<std::size_t>(c.good[0].size());
  std::vector<double> short_line = row_major(c.good[0]);
  short_line.pop_back();
  InputError e = parse_error("header\n" + numbers_line(short_line), on(c.spec));
  EXPECT_EQ(e.where(), "data.csv:2");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("expected " + std::to_string(D) + " or " + std::to_string(D + 1) +
                                           " fields for " + c.spec),
                                 HasSubstr("got " + std::to_string(D - 1))));
  std::vector<double> long_line = row_major(c.good[0]);
  long_line.push_back(0.0);
  long_line.push_back(0.0);
  EXPECT_THAT(parse_error(numbers_line(long_line), on(c.spec)).problem(), HasSubstr("got " + std::to_string(D + 2)));
}

INSTANTIATE_TEST_SUITE_P(All, IoReadDataCsvSpaces, ::testing::ValuesIn(space_cases()),
                         [](const ::testing::TestParamInfo<SpaceCase>& info) { return std::string(info.param.name); });

TEST(IoReadDataCsvSpacesCutLocus, AntipodesOnTheSphereAndPerpendicularPlanes) {
  REQUIRE_MANIFOLD("S^2");
  InputError e = parse_error(numbers_line({0, 0, 1}) + numbers_line({0, 0, -1}), on("S^2"));
  EXPECT_EQ(e.where(), "data.csv:2");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("lines 1 and 2"), HasSubstr("cut locus")));
  REQUIRE_MANIFOLD("Gr(4,2)");
  // span(e1, e2) and span(e3, e4): both principal angles are pi/2.
  e = parse_error(numbers_line({1, 0, 0, 1, 0, 0, 0, 0}) + numbers_line({0, 0, 0, 0, 1, 0, 0, 1}), on("Gr(4,2)"));
  EXPECT_EQ(e.where(), "data.csv:2");
  EXPECT_THAT(e.problem(), HasSubstr("cut locus"));
}

// --------------------------------------------------- hostile input ---------

TEST(IoReadDataCsvHostile, LoneCrEndsALineAndLinesCountIt) {
  const auto R = sample_rotations();
  std::string text = "t,a,b,c,d,e,f,g,h,i\r";
  for (std::size_t k = 0; k < R.size(); ++k) {
    std::string l = line(R[k], static_cast<double>(k));
    l.back() = '\r';  // old Mac line ends
    text += l;
  }
  const io::DataSet d = io::parse_data_csv(text, "cr.csv");
  EXPECT_EQ(d.N(), 3);
  EXPECT_EQ(d.lines, (std::vector<int>{2, 3, 4, 5}));
  // Mixed ends: "\r\n" is one break, "\r" and "\n" one each, "\r\r" two (a blank line).
  const std::string mixed = line(R[0]).substr(0, line(R[0]).size() - 1) + "\r\n" +
                            line(R[1]).substr(0, line(R[1]).size() - 1) + "\r\r" + line(R[2]) + "1,0,0\r";
  const InputError e = parse_error(mixed);
  EXPECT_EQ(e.where(), "data.csv:5") << "the short line is the fifth";
}

TEST(IoReadDataCsvHostile, CrlfAcrossTheReadChunkIsOneLineBreak) {
  // The file reader reads 64 KiB chunks; put a "\r" last in the first chunk
  // and its "\n" first in the second: still one line break.
  constexpr std::size_t kChunk = std::size_t{1} << 16;
  const auto R = sample_rotations(4);
  std::string body;
  for (int k = 0; k < 700; ++k) {
    std::string l = line(R[static_cast<std::size_t>(k % 4)]);
    l.insert(l.size() - 1, "\r");
    body += l;
  }
  const std::string head = "header";
  std::size_t cr = std::string::npos;
  for (std::size_t p = body.find('\r'); p != std::string::npos && head.size() + 2 + p <= kChunk - 1; p = body.find('\r', p + 1))
    cr = p;
  ASSERT_NE(cr, std::string::npos);
  const std::string text = head + std::string(kChunk - 1 - (head.size() + 2 + cr), ' ') + "\r\n" + body;
  ASSERT_EQ(text[kChunk - 1], '\r');
  ASSERT_EQ(text[kChunk], '\n');
  const testing::TempDir tmp("riembez-test-io-chunk");
  const io::DataSet d = io::read_data_csv(tmp.write("d.csv", text));
  EXPECT_EQ(d.N(), 699);
  EXPECT_EQ(d.lines.back(), 701) << "no extra line at the chunk boundary";
  EXPECT_EQ(d.lines, io::parse_data_csv(text, "d.csv").lines);
}

TEST(IoReadDataCsvHostile, FieldCountAboveTheSizeCap) {
  // 65 x 65 = 4225 fields: SO(65), above the default cap of 64.
  std::string l = "1";
  for (int i = 1; i < 65 * 65; ++i) l += ",0";
  InputError e = parse_error(l + "\n");
  EXPECT_EQ(e.where(), "data.csv:1");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("4225 fields imply SO(65)"), HasSubstr("--max-n")));
  io::DataReadOptions opt;
  opt.max_n = 65;
  EXPECT_THAT(parse_error(l + "\n", opt).problem(), HasSubstr("not a rotation")) << "the cap raised, the count is read";
  // A million fields: refused from the count alone, without splitting them.
  std::string huge = "0";
  for (int i = 1; i < 1000 * 1000; ++i) huge += ",0";
  EXPECT_THAT(parse_error(huge + "\n").problem(), HasSubstr("imply SO(1000)"));
  EXPECT_THAT(parse_error(huge + ",0,0\n").problem(), HasSubstr("cannot infer n"));
}

TEST(IoReadDataCsvHostile, TimesWhoseSpanOverflows) {
  const auto R = sample_rotations(3);
  InputError e = parse_error(line(R[0], -1e308) + line(R[1], 0.0) + line(R[2], 1e308));
  EXPECT_EQ(e.where(), "data.csv:3");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("overflows"), HasSubstr("line 1")));
  io::DataReadOptions opt;
  opt.t0 = 1e308;
  opt.dt = 1e308;
  e = parse_error(data_text(R), opt);
  EXPECT_EQ(e.where(), "--dt");
  EXPECT_THAT(e.problem(), HasSubstr("overflows"));
  // dt below the rounding of t0: the knots would coincide.
  opt.t0 = 1e20;
  opt.dt = 1e-10;
  EXPECT_THAT(parse_error(data_text(R), opt).problem(), HasSubstr("not distinct"));
  // Large but finite spans are fine.
  EXPECT_NO_THROW((void)io::parse_data_csv(line(R[0], -1e307) + line(R[1], 0.0) + line(R[2], 1e307), "d.csv"));
}

TEST(IoReadDataCsvHostile, NulBytesAndLongFieldsInMessages) {
  const auto R = sample_rotations(2);
  std::string text = line(R[0]) + "1,0";
  text += std::string(1, '\0');
  text += "0,0\n";
  InputError e = parse_error(text);
  EXPECT_EQ(e.where(), "data.csv:2");
  EXPECT_THAT(e.problem(), HasSubstr("NUL byte"));
  // A field of junk is quoted short and escaped.
  const std::string junk = "\x1b[2J" + std::string(5000, 'x');
  e = parse_error(junk + ",0,0,0,1,0,0,0,1\n");
  EXPECT_THAT(e.problem(), AllOf(HasSubstr("'\\x1b[2Jxxx"), HasSubstr("(5004 bytes, first 40 shown)")));
  EXPECT_LT(e.problem().size(), 200u);
}

TEST(IoReadDataCsvHostile, OversizedFilesAndNonFiles) {
  const testing::TempDir tmp("riembez-test-io-cap");
  const std::string text = data_text(sample_rotations(4));
  const std::string path = tmp.write("d.csv", text);
  io::DataReadOptions opt;
  opt.max_input_bytes = text.size();
  EXPECT_EQ(io::read_data_csv(path, opt).N(), 3) << "exactly at the cap is fine";
  opt.max_input_bytes = text.size() - 1;
  InputError e = input_error_of([&] { (void)io::read_data_csv(path, opt); });
  EXPECT_EQ(e.where(), path);
  EXPECT_THAT(e.problem(), AllOf(HasSubstr(std::to_string(text.size()) + " bytes"), HasSubstr("--max-input-bytes")));
  e = input_error_of([&] { (void)io::read_data_csv("/dev/zero"); });
  EXPECT_EQ(e.where(), "/dev/zero");
  EXPECT_THAT(e.problem(), HasSubstr("character device, not a regular file or a pipe"));
  e = input_error_of([&] { (void)io::read_data_csv(tmp.path()); });
  EXPECT_THAT(e.problem(), HasSubstr("directory"));
}

// ---------------------------------------------------------------- curve CSV

/// gamma(t) = R0 exp((t - a) W): a known smooth curve on [a, b].
class GeodesicCurve : public Curve {
 public:
  GeodesicCurve(double a, double b) : M_(make_special_orthogonal(3)), a_(a), b_(b) {
    R0_ = rot(0.7, Eigen::Vector3d(1, 0, 1));
    W_ = so::hat3(0.3, -0.2, 0.5);
  }
  const Manifold& manifold() const override { return *M_; }
  double t_begin() const override { return a_; }
  double t_end() const override { return b_; }
  Mat evaluate(double t) const override { return R0_ * so::exp_skew(Mat(W_ * (t - a_))); }
  CurveJet jet(double t, Side) const override { return {evaluate(t), evaluate(t) * W_, Mat::Zero(3, 3)}; }
  std::vector<double> breakpoints() const override { return {a_, b_}; }

 private:
  ManifoldPtr M_;
  double a_, b_;
  Mat R0_, W_;
};

/// gamma(t) = exp(t W) with a made-up one-sided acceleration (left 1, right
/// 3 times W) so that the jets file's two rows at the knot t = 1 differ.
class KinkedCurve : public Curve {
 public:
  KinkedCurve() : M_(make_special_orthogonal(3)), W_(so::hat3(0.0, 0.0, 0.5)) {}
  const Manifold& manifold() const override { return *M_; }
  double t_begin() const override { return 0.0; }
  double t_end() const override { return 2.0; }
  Mat evaluate(double t) const override { return so::exp_skew(Mat(W_ * t)); }
  CurveJet jet(double t, Side side) const override {
    const double k = t < 1.0 || (t == 1.0 && side == Side::Left) ? 1.0 : 3.0;
    return {evaluate(t), evaluate(t) * W_, evaluate(t) * W_ * k};
  }
  std::vector<double> breakpoints() const override { return {0.0, 1.0, 2.0}; }

 private:
  ManifoldPtr M_;
  Mat W_;
};

TEST(IoJetsCsv, SamplesThenBothSidesOfEveryInteriorKnot) {
  const KinkedCurve c;
  const std::string csv = io::jets_csv(c, 5);  // samples 0, 0.5, 1, 1.5, 2
  const double w = std::sqrt(2.0) * 0.5;       // |W|_F
  std::istringstream in(csv);
  std::string l;
  ASSERT_TRUE(std::getline(in, l));
  EXPECT_EQ(l, "t,side,speed,acceleration");
  std::vector<std::string> sides;
  std::vector<double> ts, acc;
  while (std::getline(in, l)) {
    std::stringstream ss(l);
    std::string f[4];
    for (auto& x : f) ASSERT_TRUE(static_cast<bool>(std::getline(ss, x, ','))) << l;
    ts.push_back(*io::parse_number(f[0]));
    sides.push_back(f[1]);
    EXPECT_NEAR(*io::parse_number(f[2]), w, 1e-15);
    acc.push_back(*io::parse_number(f[3]));
  }
  EXPECT_EQ(ts, (std::vector<double>{0.0, 0.5, 1.0, 1.0, 1.5, 2.0}));
  EXPECT_EQ(sides, (std::vector<std::string>{"+", "+", "-", "+", "+", "-"}));
  EXPECT_NEAR(acc[2], w, 1e-15);      // left limit at the knot
  EXPECT_NEAR(acc[3], 3 * w, 1e-15);  // right limit
}

TEST(IoCurveCsv, HeaderIsExact) {
  EXPECT_EQ(io::curve_csv_header(3, 3), "t,m11,m12,m13,m21,m22,m23,m31,m32,m33");
  EXPECT_EQ(io::curve_csv_header(2, 2), "t,m11,m12,m21,m22");
  const std::string h10 = io::curve_csv_header(10, 10);
  EXPECT_THAT(h10, StartsWith("t,m1_1,m1_2,"));
  EXPECT_THAT(h10, ::testing::EndsWith(",m10_9,m10_10"));
  // Vectors (R^m, S^d, H^d): one index.
  EXPECT_EQ(io::curve_csv_header(3, 1), "t,x1,x2,x3");
  EXPECT_EQ(io::curve_csv_header(1, 1), "t,x1");
  EXPECT_THAT(io::curve_csv_header(12, 1), ::testing::EndsWith(",x9,x10,x11,x12"));
  // An n x k basis (Gr(n,k)): y, the same two-index rule.
  EXPECT_EQ(io::curve_csv_header(4, 2), "t,y11,y12,y21,y22,y31,y32,y41,y42");
  EXPECT_THAT(io::curve_csv_header(10, 2), AllOf(StartsWith("t,y1_1,y1_2,y2_1,"), ::testing::EndsWith(",y10_2")));
  EXPECT_EQ(io::curve_csv_header(*make_manifold("R^2")), "t,x1,x2");
  EXPECT_EQ(io::curve_csv_header(*make_manifold("SO(2)")), "t,m11,m12,m21,m22");
}

TEST(IoCurveCsv, SampleTimesAndDefaultCount) {
  const auto t = io::sample_times(0.1, 0.7, 7);
  ASSERT_EQ(t.size(), 7u);
  EXPECT_EQ(t.front(), 0.1);
  EXPECT_EQ(t.back(), 0.7);
  for (std::size_t j = 1; j < t.size(); ++j) EXPECT_NEAR(t[j] - t[j - 1], 0.1, 1e-15);
  EXPECT_THROW((void)io::sample_times(0, 1, 1), InputError);
  EXPECT_THROW((void)io::sample_times(0, 1, 0), InputError);
  EXPECT_EQ(io::default_sample_count(4), 101);
  EXPECT_EQ(io::default_sample_count(3), 103);
  EXPECT_EQ(io::default_sample_count(20), 201);
  for (int N = 1; N <= 60; ++N) {
    const int K = io::default_sample_count(N);
    EXPECT_GE(K, 101) << N;
    EXPECT_EQ((K - 1) % N, 0) << "every knot must be a sample, N = " << N;
    EXPECT_GE((K - 1) / N, 10) << N;
  }
}

TEST(IoCurveCsv, RowsRoundTripBitExactly) {
  const GeodesicCurve c(0.3, 2.3);
  const int K = 9;
  const std::string csv = io::curve_csv(c, K);
  std::istringstream in(csv);
  std::string l;
  ASSERT_TRUE(std::getline(in, l));
  EXPECT_EQ(l, "t,m11,m12,m13,m21,m22,m23,m31,m32,m33");
  const auto ts = io::sample_times(0.3, 2.3, K);
  int rows = 0;
  while (std::getline(in, l)) {
    ASSERT_LT(rows, K);
    std::vector<double> v;
    std::stringstream ss(l);
    for (std::string f; std::getline(ss, f, ',');) {
      const auto x = io::parse_number(f);
      ASSERT_TRUE(x.has_value()) << f;
      EXPECT_EQ(f, io::format_double(*x)) << "17 significant digits";
      v.push_back(*x);
    }
    ASSERT_EQ(v.size(), 10u);
    EXPECT_EQ(v[0], ts[static_cast<std::size_t>(rows)]);
    const Mat P = c.evaluate(v[0]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_EQ(v[static_cast<std::size_t>(1 + 3 * i + j)], P(i, j)) << "row-major, exact";
    ++rows;
  }
  EXPECT_EQ(rows, K);
  EXPECT_THROW((void)io::curve_csv(c, 1), InputError);
}

// ---------------------------------------------------------------- summary --

TEST(IoSummaryJson, HasEveryKeyAndTheMethodResult) {
  const auto R = sample_rotations(5);
  const io::DataSet d = io::parse_data_csv(data_text(R, 0.0, 0.5), "d.csv");
  const InterpolationProblem p = io::make_problem(d);
  for (const std::string name : {"sa-c1", "sa-c2"}) {
    const Method& m = MethodRegistry::builtin().get(name);
    const Solution s = m.solve(p);
    io::RunSummary rs;
    rs.method = name;
    rs.input = "d.csv";
    rs.data = &d;
    rs.solution = &s;
    rs.status = s.status;
    rs.metrics = io::solution_metrics(s, p);
    rs.samples = 41;
    const auto j = nlohmann::json::parse(io::summary_json(rs));
    for (const char* key : {"version", "method", "manifold", "n", "N", "t0", "dt", "input", "status", "error",
                            "control_points", "moved_points", "notes", "construct_s", "samples", "metrics"})
      EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["method"], name);
    EXPECT_EQ(j["manifold"], "SO(3)");
    EXPECT_EQ(j["n"], 3);
    EXPECT_EQ(j["N"], 4);
    EXPECT_EQ(j["t0"], 0.0);
    EXPECT_EQ(j["dt"], 0.5);
    EXPECT_EQ(j["status"], "ok");
    EXPECT_TRUE(j["error"].is_null());
    EXPECT_EQ(j["samples"], 41);
    ASSERT_EQ(j["control_points"].size(), s.control_points.size());
    ASSERT_FALSE(s.control_points.empty());
    EXPECT_EQ(j["control_points"][0]["label"], s.control_points[0].first);
    const auto& m00 = j["control_points"][0]["matrix"];
    ASSERT_EQ(m00.size(), 3u);
    ASSERT_EQ(m00[0].size(), 3u);
    EXPECT_EQ(m00[0][1].get<double>(), s.control_points[0].second(0, 1)) << "row-major and exact";
    EXPECT_EQ(m00[1][0].get<double>(), s.control_points[0].second(1, 0));
    EXPECT_EQ(j["moved_points"].size(), s.moved_points.size());
    for (std::size_t k = 0; k < s.moved_points.size(); ++k) {
      EXPECT_EQ(j["moved_points"][k]["index"], s.moved_points[k].index);
      EXPECT_EQ(j["moved_points"][k]["moved"][2][2].get<double>(), s.moved_points[k].moved(2, 2));
      EXPECT_EQ(j["moved_points"][k]["original"][2][2].get<double>(), s.moved_points[k].original(2, 2));
    }
    ASSERT_TRUE(j["metrics"].contains("interp_err_max"));
    ASSERT_TRUE(j["metrics"].contains("interp_err_last"));
    EXPECT_EQ(j["metrics"]["construct_s"].get<double>(), s.construct_s);
    if (name == "sa-c1") {
      EXPECT_LT(j["metrics"]["interp_err_max"].get<double>(), 1e-12);
      EXPECT_TRUE(j["moved_points"].empty());
    }
    if (name == "sa-c2") {
      EXPECT_FALSE(j["moved_points"].empty()) << "Algorithm 2 moves the last point";
    }
  }
}

TEST(IoSummaryJson, ErrorSummaryAndNonFiniteMetrics) {
  const io::DataSet d = io::parse_data_csv(data_text(sample_rotations()), "d.csv");
  io::RunSummary rs;
  rs.method = "sa-c1";
  rs.data = &d;
  rs.status = "error";
  rs.error = "boom";
  rs.metrics["x"] = std::nan("");
  const auto j = nlohmann::json::parse(io::summary_json(rs));
  EXPECT_EQ(j["status"], "error");
  EXPECT_EQ(j["error"], "boom");
  EXPECT_TRUE(j["construct_s"].is_null());
  EXPECT_TRUE(j["control_points"].empty());
  EXPECT_TRUE(j["metrics"]["x"].is_null());
}

// ---------------------------------------------------------------- atomic ---

class IoAtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    tmp = std::make_unique<testing::TempDir>("riembez-test-io");
    dir = tmp->path();
  }
  void TearDown() override { tmp.reset(); }
  std::string read(const fs::path& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }
  std::vector<std::string> listing() {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  std::unique_ptr<testing::TempDir> tmp;
  fs::path dir;
};

TEST_F(IoAtomicFile, CommitCreatesAndReplaces) {
  const std::string p = (dir / "out.csv").string();
  io::write_file_atomic(p, "first\n");
  EXPECT_EQ(read(p), "first\n");
  io::write_file_atomic(p, "second\n");
  EXPECT_EQ(read(p), "second\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"out.csv"});
}

TEST_F(IoAtomicFile, UncommittedLeavesNothingAndKeepsTheOldFile) {
  const std::string fresh = (dir / "fresh.csv").string(), old = (dir / "old.csv").string();
  io::write_file_atomic(old, "keep me\n");
  {
    io::AtomicFile a(fresh), b(old);
    a.write("partial");
    b.write("partial");
    EXPECT_TRUE(fs::exists(a.temp_path()));
    EXPECT_EQ(fs::path(a.temp_path()).parent_path(), dir) << "same directory, so rename is atomic";
    EXPECT_FALSE(fs::exists(fresh));
    EXPECT_EQ(read(old), "keep me\n");
  }  // destroyed uncommitted, as when an exception unwinds
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_EQ(read(old), "keep me\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"old.csv"});
}

TEST_F(IoAtomicFile, ALongLegalNameGetsAShortTemporary) {
  const std::string name = std::string(251, 'a') + ".csv";  // 255 bytes: NAME_MAX on Linux file systems
  const std::string p = (dir / name).string();
  {
    io::AtomicFile f(p);
    const std::string temp = fs::path(f.temp_path()).filename().string();
    EXPECT_LE(temp.size(), 255u) << temp;
    EXPECT_EQ(fs::path(f.temp_path()).parent_path(), dir);
    EXPECT_EQ(temp[0], '.');
    EXPECT_THAT(temp, HasSubstr(".tmp.")) << "the mark the sweep's clean-up looks for";
    f.write("long\n");
    f.commit();
  }
  EXPECT_EQ(read(p), "long\n");
  EXPECT_EQ(listing(), std::vector<std::string>{name});
  // One byte more is not a legal name: refused before anything is written.
  const std::string too_long = (dir / (std::string(252, 'b') + ".csv")).string();
  const InputError e = input_error_of([&] { io::AtomicFile f(too_long); });
  EXPECT_EQ(e.where(), too_long);
  EXPECT_THAT(e.problem(), HasSubstr("256 bytes, more than the 255"));
  EXPECT_EQ(listing(), std::vector<std::string>{name});
}

/// Open descriptors of this process.
int open_fds() {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc/self/fd")) {
    (void)e;
    ++n;
  }
  return n;
}

TEST_F(IoAtomicFile, FailedFsyncClosesTheFileAndRemovesTheTemporary) {
  const std::string p = (dir / "out.csv").string();
  io::write_file_atomic(p, "old\n");
  const int before = open_fds();
  {
    io::AtomicFile f(p);
    f.write("new\n");
    const std::string temp = f.temp_path();
    EXPECT_TRUE(fs::exists(temp));
    EXPECT_EQ(open_fds(), before + 1);
    g_fail_fsync = true;
    try {
      f.commit();
      ADD_FAILURE() << "commit succeeded although fsync failed";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), AllOf(HasSubstr(p), HasSubstr("Input/output error")));
    }
    g_fail_fsync = false;
    EXPECT_EQ(open_fds(), before) << "the descriptor leaked";
    EXPECT_FALSE(fs::exists(temp));
  }
  EXPECT_EQ(open_fds(), before);
  EXPECT_EQ(read(p), "old\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"out.csv"});
}

TEST_F(IoAtomicFile, UnwritableTargetsAreInputErrors) {
  const std::string p = (dir / "no" / "such" / "dir.csv").string();
  InputError e = input_error_of([&] { io::AtomicFile f(p); });
  EXPECT_EQ(e.where(), p);
  EXPECT_THAT(e.problem(), HasSubstr("No such file"));
  e = input_error_of([&] { io::AtomicFile f(dir.string()); });
  EXPECT_THAT(e.problem(), HasSubstr("directory"));
  EXPECT_TRUE(listing().empty());
}

}  // namespace
}  // namespace riembez
