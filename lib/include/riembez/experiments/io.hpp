#pragma once
// File formats of the `riembez` command line (DESIGN.md "Interfaces that
// other tools rely on"): the data CSV it reads, the curve CSV and summary
// JSON it writes, and the atomic file writing that guarantees a rejected
// input never leaves a half-written or clobbered output behind.
//
// Every problem with user input is an InputError whose where() is
// "FILE:LINE" (1-based line of the file, counting header and blank lines), or
// "FILE" when no single line is to blame, and whose problem() says what is
// wrong, so that the CLI can print "FILE:LINE: problem" and exit with 2.
//
// ---- Data CSV (input) ----
// One data point per line, comma-separated; surrounding whitespace, blank
// lines, a UTF-8 byte-order mark and every common line end are tolerated:
// "\n", "\r\n" and a lone "\r" (old Mac exports) each end one line, and line
// numbers count them so.
//
//  Header: the first non-blank line is a header iff NONE of its fields is a
//    number (e.g. "t,m11,m12,..."). A line with some numeric and some
//    non-numeric fields is data with a malformed number: treating it as a
//    header would silently drop a data point. ("nan" and "inf" count as
//    numbers, so a first line with a NaN is reported as NaN, not skipped.)
//
//  The space. With DataReadOptions::manifold (the CLI's --manifold SPEC) the
//    points are points of that space, D = rows() * cols() numbers each (the
//    rows() x cols() point matrix in row-major order: the D coordinates of a
//    vector for R^m, S^d, H^d; the n x n matrix for SO(n), SPD(n); the n x k
//    basis for Gr(n,k)). A line holds D numbers, or 1 + D with the time
//    first. Every point must pass the space's check_point(p, 1e-9).
//    Without it the data are SO(n) with n read from the row length:
//
//  Width (format matrix, no space named): the first data line has k fields.
//    k == n*n with n >= 2    -> a row-major n x n matrix, no time column;
//    k == 1 + n*n, n >= 2    -> time first, then the matrix;
//    anything else (k = 1, 2, 3, 6, 7, ...) is an error.
//    Both readings can never apply at once for n >= 2 (the only squares one
//    apart are 0 and 1), so the rule is unambiguous. SO(2) data therefore has
//    4 (or 5) fields; quaternions need --format quat.
//  Width (format quat, SO(3) only): k == 4 -> (w, x, y, z), k == 5 ->
//    (t, w, x, y, z). Scalar first (Hamilton convention: q = (cos(a/2),
//    sin(a/2) u) is the rotation by angle a about the unit axis u, R = the
//    usual active rotation matrix). q and -q give the same R. |q| must be
//    within 1e-6 of 1; it is then normalised.
//  Every later data line must have the same number of fields.
//  Size caps: a point matrix may have at most max_n rows and columns (SO(n):
//    n <= max_n); a line with more fields than that allows is refused before
//    its fields are split.
//
//  Points (SO(n) read from the row length): finite, |R^T R - I|_F <= 1e-9
//    and det R > 0 (no re-projection: data that are only approximately
//    orthogonal are rejected, not silently changed; print them with 17
//    significant digits).
//  Times: with a time column the times must be finite and strictly
//    increasing. They are uniform (t0 = t_first, dt = (t_last - t_first) / N,
//    the knots t0 + i dt every method uses) when every |t_i - (t0 + i dt)|
//    is at most 1e-9 dt + 8 eps max_i |t_i| (the second term is the rounding
//    of the time values themselves); otherwise they are kept as read
//    (DataSet::uniform_times false) and the largest step may be at most
//    max_step_ratio times the smallest (both lines named otherwise). The
//    span t_last - t_first must be a finite double. Without a time column
//    t0 and dt come from the options (default
//    0 and 1), and t0 + N dt must be finite; giving --t0/--dt for a file
//    WITH a time column is an error (two sources of truth).
//  Consecutive points p_k, p_{k+1} on each other's cut locus (the space's
//    log throws CutLocusError; for SO(n) a relative rotation angle within
//    1e-10 of pi, so::kCutLocusAngleTol) are rejected: the geodesic between
//    them is not unique. Both line numbers are named. This rule and the step
//    ratio above are check_step_ratio and ConsecutivePointsCheck below,
//    which riembez.interpolate applies too.
//
// The file reader (read_data_csv) reads "-" as standard input, and any
// regular file or pipe (so process substitution, <(...), works); it refuses
// directories and devices, and reads in one streaming pass of at most
// max_input_bytes bytes (a larger file is refused before it is read, an
// endless pipe is cut off at the cap). A NUL byte is refused at once: the
// input is not text.
//
// ---- Curve CSV (output) ----
// Header "t," and the value columns (curve_csv_header), then K >= 2 rows at the K equally spaced times
// t_begin + j (t_end - t_begin) / (K - 1), j = 0..K-1 (the last row exactly
// t_end), each the time and the row-major point matrix, every number printed with
// 17 significant digits ("%.17g", locale independent), so it reads back to
// the same double. The CLI's default K is default_sample_count(N): at least
// 101 rows and always a multiple of N plus one, so that every knot t_i is a
// sample time.
//
// ---- Summary JSON (output) ----
// See summary_json(): method, manifold, n, N, t0, dt, status, error,
// control_points, moved_points, construct_s, metrics (and input, samples,
// notes, version).
#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "riembez/curves/curve.hpp"
#include "riembez/methods/method.hpp"

namespace riembez::io {

enum class DataFormat { Matrix, Quaternion };

/// "matrix" or "quat" (also "quaternion"); throws InputError otherwise.
DataFormat parse_data_format(const std::string& text);

/// Defaults of the reader's size caps (DataReadOptions).
inline constexpr std::uint64_t kDefaultMaxInputBytes = std::uint64_t{1} << 30;  // 1 GiB
inline constexpr int kDefaultMaxN = 64;
inline constexpr double kDefaultMaxStepRatio = 1e6;

struct DataReadOptions {
  DataFormat format = DataFormat::Matrix;
  /// The space of the points; null: SO(n) with n read from the row length.
  ManifoldPtr manifold;
  /// Times for a file without a time column: t_i = t0 + i dt. Must be unset
  /// for a file with a time column.
  std::optional<double> t0;
  std::optional<double> dt;
  /// read_data_csv refuses more input than this many bytes.
  std::uint64_t max_input_bytes = kDefaultMaxInputBytes;
  /// Largest number of rows or columns of a point matrix (SO(n): n).
  int max_n = kDefaultMaxN;
  /// Non-uniform times: the largest step over the smallest may be at most this.
  double max_step_ratio = kDefaultMaxStepRatio;
};

/// Tolerances of the reader (documented above).
inline constexpr double kOrthogonalityTol = 1e-9;
/// check_point tolerance for the points of a named space.
inline constexpr double kPointTol = 1e-9;
inline constexpr double kQuaternionNormTol = 1e-6;
inline constexpr double kUniformTimeRelTol = 1e-9;

struct DataSet {
  std::string source;           ///< the file name used in messages
  ManifoldPtr manifold;         ///< the space of the points
  int n = 0;                    ///< the n of SO(n) data; 0 for any other space
  bool has_time_column = false;
  std::vector<Mat> points;      ///< R_0 .. R_N
  std::vector<int> lines;       ///< 1-based line of each point
  std::vector<double> times;    ///< as read, or t0 + i dt
  double t0 = 0.0;
  double dt = 1.0;              ///< the mean step (t_N - t_0) / N
  /// The times are t0 + i dt to the reader's tolerance; false: non-uniform
  /// times, the problem carries them one by one (InterpolationProblem::times).
  bool uniform_times = true;

  int N() const { return static_cast<int>(points.size()) - 1; }
};

/// The reader's rule for the times of a time column, t_0 < ... < t_N: t0 =
/// t_0, dt = (t_N - t_0) / N (1 for a single time), and uniform when every
/// |t_i - (t0 + i dt)| is at most kUniformTimeRelTol dt + 8 eps max_i |t_i|.
/// Uniform times are then the knots t0 + i dt (every method accepts them);
/// other times are kept one by one. The Python bindings apply the same rule
/// to a times array, so that both front ends build the same problem.
struct TimeGrid {
  double t0 = 0.0;
  double dt = 1.0;
  bool uniform = true;
};
TimeGrid time_grid(const std::vector<double>& times);

// ---- data checks shared by the reader and the Python bindings ----
//
// Two of the reader's rules hold for data however they arrive: the step
// ratio of non-uniform times, and consecutive points on each other's cut
// locus. The reader calls these functions with the file's lines, the
// Python bindings with the points' indices, so both front ends refuse the
// same data with the same message.

/// How the checks name the data points in their messages.
struct PointNaming {
  /// The data's name: the file ("data.csv", "<stdin>") or the argument ("times").
  std::string source;
  /// Positions are 1-based file lines: where() is "FILE:LINE" and two of
  /// them read "lines 3 and 4". Otherwise 0-based indices: where() is
  /// `source` alone and "indices 2 and 3".
  bool by_line = true;
  /// How the caller raises the step-ratio cap, named in its message.
  std::string cap_option = "--max-step-ratio";

  std::string where(int position) const;
  const char* plural() const { return by_line ? "lines" : "indices"; }
};

/// The step-ratio cap itself must be a number in [1, 1e300]; InputError
/// naming `option` otherwise.
void check_max_step_ratio(double max_step_ratio, const std::string& option);

/// Non-uniform times (finite, strictly increasing, at least two): the
/// largest step t_{i+1} - t_i may be at most max_step_ratio times the
/// smallest, since every construction divides by the steps and squares their
/// ratios. InputError at the position ending the smallest step, naming the
/// positions of both steps. positions[k] names times[k].
void check_step_ratio(const std::vector<double>& times, const std::vector<int>& positions, double max_step_ratio,
                      const PointNaming& naming);

/// Consecutive data points p_k, p_{k+1} on each other's cut locus (the
/// space's log throws CutLocusError; on SO(n) a relative rotation angle
/// within so::kCutLocusAngleTol of pi) have no unique geodesic between them:
/// InputError at p_{k+1}'s position naming both. Two valid points whose log
/// the space cannot compute (InvalidPointError or another Error of the log)
/// are bad input too. Both points must already pass the space's point check.
class ConsecutivePointsCheck {
 public:
  /// named: the space was named (--manifold, manifold=), so the message
  /// names it; otherwise the data are rotations of SO(n) read from their
  /// shape and the message speaks of the rotation angle.
  ConsecutivePointsCheck(ManifoldPtr manifold, bool named, PointNaming naming);
  /// p at position p_pos, then q at q_pos.
  void operator()(const Mat& p, int p_pos, const Mat& q, int q_pos) const;

 private:
  ManifoldPtr manifold_;
  bool named_ = false;
  bool special_orthogonal_ = false;  ///< SO(n): a quarter-turn test skips most logs
  PointNaming naming_;
};

/// Both checks on a problem's data in the reader's order, positions being
/// the indices 0..N: the cap itself; each point's pair with the previous one
/// (source "points") up to the first point that fails the space's
/// check_point, which is left to validate_problem to name (the reader stops
/// at it too); then, when every point passed and the times are finite and
/// strictly increasing (else validate_problem names them), the steps of
/// non-uniform times (source "times", the cap named as `cap_option`). The
/// Python bindings' call, made before validate_problem as the reader runs
/// before the method's checks.
void check_problem_data(const InterpolationProblem& problem, bool named, double max_step_ratio,
                        const std::string& cap_option);

/// Reads and validates a data CSV (rules above); "-" is standard input.
/// Throws InputError.
DataSet read_data_csv(const std::string& path, const DataReadOptions& options = {});
/// The same from already-read text; `source` names it in messages.
DataSet parse_data_csv(const std::string& text, const std::string& source, const DataReadOptions& options = {});

/// Throws InputError naming the file, the method and its minimum when the
/// data have fewer points than `method` needs, or are on a manifold the
/// method does not handle.
void check_data_for_method(const DataSet& data, const Method& method);

/// The problem for the methods: the data's manifold, the points, t0 and dt.
InterpolationProblem make_problem(const DataSet& data);

// ---- numbers ----

/// Parses one CSV field (surrounding whitespace allowed, one leading '+'
/// allowed; "nan", "inf" accepted and returned as such). Locale independent,
/// the whole field must be consumed. Returns nullopt if it is not a number.
std::optional<double> parse_number(const std::string& field);
/// "%.17g" without locale dependence: reads back to the same double.
std::string format_double(double x);

// ---- curve CSV ----

/// The CLI's default number of samples: m N + 1 with m = max(10, ceil(100/N)),
/// so at least 101 rows and every knot is a sample time.
int default_sample_count(int N);
/// The K sample times on [t_begin, t_end] (first and last exact).
std::vector<double> sample_times(double t_begin, double t_end, int K);
/// The curve CSV's header for points of rows x cols (the one place that
/// decides the column names): "t," then
///   cols == 1 (R^m, S^d, H^d):        x1,...,xD;
///   rows == cols > 1 (SO(n), SPD(n)): m11,...,mnn;
///   otherwise (Gr(n,k)):              y11,...,ynk.
/// With 10 or more rows or columns "m111" would be ambiguous, so the two
/// indices are then separated: m10_10, y1_10.
std::string curve_csv_header(int rows, int cols);
std::string curve_csv_header(const Manifold& manifold);
/// Header plus K rows. Throws InputError if K < 2.
void write_curve_csv(std::ostream& out, const Curve& curve, int K);
std::string curve_csv(const Curve& curve, int K);
/// The same at the given times, in their order (the CLI's --at).
std::string curve_csv_at(const Curve& curve, const std::vector<double>& times);
/// The speed and acceleration along a curve (`riembez interpolate --jets`):
/// header t,side,speed,acceleration; a row at each of the K sample times of
/// curve_csv (side "+", the right limit; "-" at t_end), and at every interior
/// breakpoint a second row with the other side's limit, so that a jump shows.
/// speed = |xi'(0)|_F, acceleration = |xi''(0)|_F (the covariant
/// acceleration: CurveJet). Rows are in time order, "-" before "+".
std::string jets_csv(const Curve& curve, int K);
std::string jets_csv_at(const Curve& curve, const std::vector<std::pair<double, Side>>& at);
/// Where jets_csv and derivatives_csv sample: the K sample times (side "+",
/// "-" at t_end) and both sides of every interior breakpoint, in time order,
/// "-" before "+".
std::vector<std::pair<double, Side>> jet_sample_points(const Curve& curve, int K);
/// The derivatives along a curve (`riembez interpolate --derivatives`), at
/// jet_sample_points: header t,side,v_1..v_D,a_1..a_D (D = rows * cols) with
/// the ambient velocity and covariant acceleration (CurveJet's vectors,
/// row-major for matrix spaces, as the curve CSV writes points); on SO(3)
/// also wx,wy,wz,ax,ay,az, the body angular rate and angular acceleration in
/// the convention of scipy's RotationSpline(t, 1) and (t, 2)
/// (so3_body_rates). Throws Error if a derivative is not finite.
std::string derivatives_csv(const Curve& curve, int K);
std::string derivatives_csv_at(const Curve& curve, const std::vector<std::pair<double, Side>>& at);
/// Evaluation times for --at: one finite number per line (blank lines
/// skipped, an optional header line), any order. InputError naming the
/// file and line otherwise.
/// --end-velocities: 2D comma-separated numbers (D = rows * cols of the
/// space's point matrix), the velocity at t_0 then at t_N, each row-major;
/// stored in ends.start_velocity and ends.end_velocity. InputError naming
/// the field that is not a finite number, or the count.
void parse_end_velocities(const std::string& text, const Manifold& manifold, EndConditions& ends);

struct TimesFile {
  std::vector<double> times;
  std::vector<int> lines;  ///< 1-based line of each time
};
TimesFile read_times_csv(const std::string& path);
std::string derivatives_csv_header(const Manifold& manifold);

// ---- summary JSON ----

struct RunSummary {
  std::string method;
  std::string input;          ///< data file
  const DataSet* data = nullptr;
  std::string status = "ok";  ///< "ok" or "error" (or a method's own status)
  std::string error;          ///< message when status is not "ok"
  const Solution* solution = nullptr;  ///< null when the method failed
  std::map<std::string, double> metrics;
  int samples = 0;            ///< K of the curve CSV, 0 if none written
  EndKind ends = EndKind::Default;  ///< the end conditions asked for
};

/// Pretty-printed JSON (2-space indent, trailing newline) with keys:
/// version, method, manifold (its name(): "SO(3)", "R^2"), n (SO(n)'s n,
/// null for other spaces), N, t0, dt (null for non-uniform times),
/// uniform_times, ends ("default" or the kind asked for), input, status, error
/// (null when ok), control_points [{label, matrix}], moved_points [{index,
/// original, moved}], notes, construct_s (null if the method failed),
/// samples, metrics {name: value}. Matrices are row-major nested lists.
/// Non-finite metric values are written as null.
std::string summary_json(const RunSummary& summary);

/// The metrics of DESIGN.md that apply to a finished solution:
/// riembez::compute_metrics (metrics/metrics.hpp) plus construct_s.
std::map<std::string, double> solution_metrics(const Solution& solution, const InterpolationProblem& problem);

// ---- atomic output ----

/// A file written to a temporary sibling ".NAME.tmp.PID.K" in the same
/// directory (NAME shortened so that the temporary's name fits the
/// directory's NAME_MAX) and renamed onto NAME only by commit(). If it is destroyed
/// uncommitted (an exception, a rejected input) the temporary is removed and
/// an existing NAME is left untouched. Several AtomicFiles can be written
/// first and committed last, so that either all outputs appear or none.
class AtomicFile {
 public:
  /// Creates the temporary. Throws InputError naming `path` if its directory
  /// is not writable or does not exist, or its name is over NAME_MAX.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends to the temporary. Throws Error on an I/O failure.
  void write(const std::string& data);
  /// Flushes, closes and renames into place. Throws Error on failure (the
  /// descriptor is closed and the temporary removed on every path).
  void commit();
  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_path_; }

 private:
  void discard() noexcept;
  std::string path_, temp_path_;
  int fd_ = -1;
  bool committed_ = false;
};

/// AtomicFile in one call.
void write_file_atomic(const std::string& path, const std::string& contents);

}  // namespace riembez::io
