// File formats of the CLI: data CSV reader, curve CSV and summary JSON
// writers, atomic output files. The rules are documented in io.hpp.
#include "riembez/experiments/io.hpp"

#include <fcntl.h>
#include <locale.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <clocale>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "riembez/core/error.hpp"
#include "riembez/geometry/so_n.hpp"
#include "riembez/metrics/metrics.hpp"

#ifndef RIEMBEZ_VERSION
#define RIEMBEZ_VERSION "unknown"
#endif

namespace riembez::io {
namespace {

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n\v\f";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string::size_type start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

/// Short human form of a small positive number (for tolerances, residuals).
std::string short_number(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 3);
  return std::string(buf, r.ptr);
}

std::string at_line(const std::string& source, int line) { return source + ":" + std::to_string(line); }

/// Integer square root if k is a perfect square, else -1.
int exact_sqrt(std::size_t k) {
  auto r = static_cast<std::size_t>(std::llround(std::sqrt(static_cast<double>(k))));
  while (r * r > k) --r;
  while ((r + 1) * (r + 1) <= k) ++r;
  return r * r == k ? static_cast<int>(r) : -1;
}

std::string describe_nonfinite(double v) { return std::isnan(v) ? "NaN" : (v > 0 ? "+Inf" : "-Inf"); }

/// How one data line is laid out; fixed by the first data line.
struct Layout {
  bool has_time = false;
  int n = 0;
  std::size_t fields = 0;
  int first_line = 0;
  std::string describe(DataFormat f) const {
    std::string what = f == DataFormat::Quaternion ? "a quaternion w,x,y,z"
                                                   : "a row-major " + std::to_string(n) + "x" + std::to_string(n) + " matrix";
    return std::to_string(fields) + " fields (" + (has_time ? "time, then " : "") + what + ", as on line " +
           std::to_string(first_line) + ")";
  }
};

Layout infer_layout(std::size_t k, DataFormat format, const std::string& where) {
  Layout L;
  L.fields = k;
  if (format == DataFormat::Quaternion) {
    if (k != 4 && k != 5)
      throw InputError(where, "expected 4 fields (w,x,y,z) or 5 (t,w,x,y,z) for quaternion data, got " +
                                  std::to_string(k));
    L.has_time = k == 5;
    L.n = 3;
    return L;
  }
  // k = n*n: no time; k = 1 + n*n: time first. For n >= 2 at most one holds.
  const int a = exact_sqrt(k), b = k >= 1 ? exact_sqrt(k - 1) : -1;
  if (a >= 2) {
    L.n = a;
    L.has_time = false;
  } else if (b >= 2) {
    L.n = b;
    L.has_time = true;
  } else {
    throw InputError(where, "cannot infer n from " + std::to_string(k) +
                                " field(s): a data line holds n*n numbers (a row-major n x n matrix) or 1 + n*n "
                                "(time first), n >= 2 (4, 5, 9, 10, 16, 17, ...; quaternions need --format quat)");
  }
  return L;
}

Mat quaternion_to_rotation(double w, double x, double y, double z) {
  Mat R(3, 3);
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

std::string fmt_time(double t) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, t);  // shortest round trip
  return std::string(buf, r.ptr);
}

// Keys in the documented order (humans read these files too).
using Json = nlohmann::ordered_json;

Json matrix_json(const Mat& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

Json number_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

}  // namespace

// ---------------------------------------------------------------- numbers --

std::optional<double> parse_number(const std::string& field) {
  std::string s = trim(field);
  if (!s.empty() && s[0] == '+') {
    s.erase(0, 1);
    if (s.empty() || s[0] == '+' || s[0] == '-') return std::nullopt;  // "+-1", "++1"
  }
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  const auto r = std::from_chars(b, e, v, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    // from_chars leaves v unset on overflow/underflow; strtod in the C
    // locale (never the user's: "1,5" vs "1.5") gives +-HUGE_VAL, which the
    // finiteness check then reports, or the underflowed denormal/zero.
    if (r.ptr != e) return std::nullopt;
    static const locale_t c_locale = ::newlocale(LC_ALL_MASK, "C", static_cast<locale_t>(nullptr));
    return ::strtod_l(s.c_str(), nullptr, c_locale);
  }
  if (r.ec != std::errc() || r.ptr != e) return std::nullopt;
  return v;
}

std::string format_double(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 17);
  return std::string(buf, r.ptr);
}

DataFormat parse_data_format(const std::string& text) {
  if (text == "matrix") return DataFormat::Matrix;
  if (text == "quat" || text == "quaternion") return DataFormat::Quaternion;
  throw InputError("--format", "expected 'matrix' or 'quat', got '" + text + "'");
}

// ---------------------------------------------------------------- reader ---

DataSet read_data_csv(const std::string& path, const DataReadOptions& options) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path, std::string("cannot open the data file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path, "cannot read the data file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open the data file: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, "read error");
  return parse_data_csv(text.str(), path, options);
}

DataSet parse_data_csv(const std::string& text_in, const std::string& source, const DataReadOptions& options) {
  if (options.t0 && !std::isfinite(*options.t0))
    throw InputError("--t0", "must be a finite number, got " + format_double(*options.t0));
  if (options.dt && !(std::isfinite(*options.dt) && *options.dt > 0.0))
    throw InputError("--dt", "must be a finite number > 0, got " + format_double(*options.dt));

  std::string text = text_in;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // UTF-8 BOM (spreadsheet exports)

  DataSet data;
  data.source = source;
  std::optional<Layout> layout;
  bool seen_first_line = false;
  ManifoldPtr so;

  std::istringstream lines(text);
  std::string raw;
  int line_no = 0;
  while (std::getline(lines, raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty()) continue;
    const std::string where = at_line(source, line_no);
    const std::vector<std::string> fields = split_fields(line);

    std::vector<std::optional<double>> values;
    values.reserve(fields.size());
    for (const auto& f : fields) values.push_back(parse_number(f));

    if (!seen_first_line) {
      seen_first_line = true;
      // Header iff no field is a number (see io.hpp for why not "any").
      if (std::none_of(values.begin(), values.end(), [](const auto& v) { return v.has_value(); })) continue;
    }

    if (!layout) {
      layout = infer_layout(fields.size(), options.format, where);
      layout->first_line = line_no;
      data.n = layout->n;
      data.has_time_column = layout->has_time;
      so = make_special_orthogonal(layout->n);
    } else if (fields.size() != layout->fields) {
      throw InputError(where, "wrong number of fields: expected " + layout->describe(options.format) + ", got " +
                                  std::to_string(fields.size()));
    }

    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string name = "field " + std::to_string(i + 1) + (layout->has_time && i == 0 ? " (the time)" : "");
      if (!values[i]) {
        if (fields[i].empty()) throw InputError(where, name + " is empty");
        throw InputError(where, name + " is not a number: '" + fields[i] + "'");
      }
      if (!std::isfinite(*values[i])) throw InputError(where, name + " is " + describe_nonfinite(*values[i]) + " (not a finite number)");
    }

    const std::size_t off = layout->has_time ? 1 : 0;
    if (layout->has_time) {
      const double t = *values[0];
      if (!data.times.empty() && !(t > data.times.back()))
        throw InputError(where, "times must be strictly increasing: " + fmt_time(t) + " follows " +
                                    fmt_time(data.times.back()) + " (line " + std::to_string(data.lines.back()) + ")");
      data.times.push_back(t);
    }

    Mat R;
    if (options.format == DataFormat::Quaternion) {
      const double w = *values[off], x = *values[off + 1], y = *values[off + 2], z = *values[off + 3];
      const double norm = std::sqrt(w * w + x * x + y * y + z * z);
      if (!(std::abs(norm - 1.0) <= kQuaternionNormTol))
        throw InputError(where, "quaternion (w,x,y,z) has norm " + format_double(norm) + ", not 1 (tolerance " +
                                    short_number(kQuaternionNormTol) + ")");
      R = quaternion_to_rotation(w / norm, x / norm, y / norm, z / norm);
    } else {
      const int n = layout->n;
      R.resize(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) R(i, j) = *values[off + static_cast<std::size_t>(i * n + j)];
    }
    const int n = layout->n;
    const double orth = (R.transpose() * R - Mat::Identity(n, n)).norm();
    if (!(orth <= kOrthogonalityTol))
      throw InputError(where, "not a rotation matrix: |R^T R - I|_F = " + short_number(orth) + " exceeds " +
                                  short_number(kOrthogonalityTol) +
                                  " (write the data with 17 significant digits)");
    const double det = R.determinant();
    if (!(det > 0.0))
      throw InputError(where, "det R = " + short_number(det) + ": a reflection, not a rotation");

    // Consecutive points on each other's cut locus: the geodesic between
    // them, and so every geodesic-based interpolant, is not unique (ERRATA 14).
    if (!data.points.empty()) {
      try {
        (void)so->log(data.points.back(), R);
      } catch (const CutLocusError&) {
        throw InputError(where, "consecutive points (lines " + std::to_string(data.lines.back()) + " and " +
                                    std::to_string(line_no) +
                                    ") are on each other's cut locus: the rotation angle of R_k^T R_{k+1} is "
                                    "within " + short_number(so::kCutLocusAngleTol) +
                                    " of pi, so the geodesic between them is not unique");
      }
    }
    data.points.push_back(std::move(R));
    data.lines.push_back(line_no);
  }

  if (data.points.empty())
    throw InputError(source, seen_first_line ? "no data points (only a header line)" : "no data points (the file is empty)");

  const int N = data.N();
  if (data.has_time_column) {
    if (options.t0 || options.dt)
      throw InputError(at_line(source, data.lines.front()),
                       "the file has a time column, so --t0/--dt must not be given (two sources for the times)");
    data.t0 = data.times.front();
    data.dt = N > 0 ? (data.times.back() - data.times.front()) / N : 1.0;
    double tmax = 0.0;
    for (double t : data.times) tmax = std::max(tmax, std::abs(t));
    const double tol = kUniformTimeRelTol * data.dt + 8.0 * std::numeric_limits<double>::epsilon() * tmax;
    for (int i = 1; i < N; ++i) {
      const double expected = data.t0 + data.dt * i;
      const double off = data.times[static_cast<std::size_t>(i)] - expected;
      if (!(std::abs(off) <= tol))
        throw InputError(at_line(source, data.lines[static_cast<std::size_t>(i)]),
                         "times must be uniformly spaced (the methods use knots t_i = t0 + i dt): time " +
                             fmt_time(data.times[static_cast<std::size_t>(i)]) + " of point " + std::to_string(i) +
                             " should be " + fmt_time(expected) + " (t0 = " + fmt_time(data.t0) +
                             ", dt = " + fmt_time(data.dt) + " from lines " + std::to_string(data.lines.front()) +
                             " and " + std::to_string(data.lines.back()) + "), off by " + short_number(off) +
                             " > tolerance " + short_number(tol));
    }
  } else {
    data.t0 = options.t0.value_or(0.0);
    data.dt = options.dt.value_or(1.0);
    for (int i = 0; i <= N; ++i) data.times.push_back(data.t0 + data.dt * i);
  }

  return data;
}

void check_data_for_method(const DataSet& data, const Method& method) {
  const ManifoldPtr M = make_special_orthogonal(data.n);
  try {
    method.check_manifold(*M);
  } catch (const MethodError& e) {
    throw InputError(data.source, "method '" + method.name() + "' cannot run on " + M->name() + " data: " + e.what());
  }
  if (data.N() < method.min_N()) {
    std::ostringstream os;
    os << "method '" << method.name() << "' needs at least " << method.min_N() + 1 << " data points (N >= "
       << method.min_N() << "), got " << data.points.size() << " (lines " << data.lines.front() << "-"
       << data.lines.back() << ")";
    throw InputError(data.source, os.str());
  }
}

InterpolationProblem make_problem(const DataSet& data) {
  InterpolationProblem p;
  p.manifold = make_special_orthogonal(data.n);
  p.points = data.points;
  p.t0 = data.t0;
  p.dt = data.dt;
  return p;
}

// ---------------------------------------------------------------- curve CSV

int default_sample_count(int N) {
  if (N < 1) return 101;
  const int per_segment = std::max(10, (100 + N - 1) / N);
  return per_segment * N + 1;
}

std::vector<double> sample_times(double t_begin, double t_end, int K) {
  if (K < 2) throw InputError("--samples", "need at least 2 samples, got " + std::to_string(K));
  std::vector<double> t(static_cast<std::size_t>(K));
  const double span = t_end - t_begin;
  for (int j = 0; j < K - 1; ++j) t[static_cast<std::size_t>(j)] = t_begin + span * (static_cast<double>(j) / (K - 1));
  t.front() = t_begin;
  t.back() = t_end;
  return t;
}

std::string curve_csv_header(int rows, int cols) {
  // m<i><j> as in DESIGN.md; with 10 or more rows/columns "m111" would be
  // ambiguous, so the indices are then separated: m<i>_<j>.
  const bool sep = rows >= 10 || cols >= 10;
  std::string h = "t";
  for (int i = 1; i <= rows; ++i)
    for (int j = 1; j <= cols; ++j) h += ",m" + std::to_string(i) + (sep ? "_" : "") + std::to_string(j);
  return h;
}

void write_curve_csv(std::ostream& out, const Curve& curve, int K) {
  const std::vector<double> ts = sample_times(curve.t_begin(), curve.t_end(), K);
  const Manifold& M = curve.manifold();
  out << curve_csv_header(M.rows(), M.cols()) << '\n';
  const std::vector<Mat> values = curve.evaluate_batch(ts);  // equals evaluate(t) per time
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const double t = ts[k];
    const Mat& P = values[k];
    std::string row = format_double(t);
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      for (Eigen::Index j = 0; j < P.cols(); ++j) row += ',' + format_double(P(i, j));
    out << row << '\n';
  }
}

std::string curve_csv(const Curve& curve, int K) {
  std::ostringstream os;
  write_curve_csv(os, curve, K);
  return os.str();
}

std::string jets_csv(const Curve& curve, int K) {
  const std::vector<double> ts = sample_times(curve.t_begin(), curve.t_end(), K);
  std::vector<std::pair<double, Side>> at;
  for (std::size_t i = 0; i < ts.size(); ++i) at.emplace_back(ts[i], i + 1 == ts.size() ? Side::Left : Side::Right);
  for (double b : curve.breakpoints())
    if (b > curve.t_begin() && b < curve.t_end()) {
      at.emplace_back(b, Side::Left);
      at.emplace_back(b, Side::Right);
    }
  std::sort(at.begin(), at.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : (a.second == Side::Left && b.second == Side::Right);
  });
  // a sample time that is also a breakpoint appears once per side
  at.erase(std::unique(at.begin(), at.end()), at.end());
  std::ostringstream os;
  os << "t,side,speed,acceleration\n";
  for (const auto& [t, side] : at) {
    const CurveJet j = curve.jet(t, side);
    const double v = j.velocity.norm(), a = j.acceleration.norm();
    if (!std::isfinite(v) || !std::isfinite(a))
      throw Error("jets: the curve's derivatives are not finite at t = " + format_double(t));
    os << format_double(t) << ',' << (side == Side::Left ? '-' : '+') << ',' << format_double(v) << ','
       << format_double(a) << '\n';
  }
  return os.str();
}

// ---------------------------------------------------------------- summary --

std::map<std::string, double> solution_metrics(const Solution& solution, const InterpolationProblem& problem) {
  if (!solution.curve) throw Error("solution has no curve");
  std::map<std::string, double> m = compute_metrics(*solution.curve, problem);
  m["construct_s"] = solution.construct_s;  // metrics.hpp: "added by the caller"
  return m;
}

std::string summary_json(const RunSummary& s) {
  Json j = Json::object();
  j["version"] = RIEMBEZ_VERSION;
  j["method"] = s.method;
  if (s.data) {
    j["manifold"] = "SO(" + std::to_string(s.data->n) + ")";
    j["n"] = s.data->n;
    j["N"] = s.data->N();
    j["t0"] = s.data->t0;
    j["dt"] = s.data->dt;
  } else {
    j["manifold"] = nullptr;
    j["n"] = nullptr;
    j["N"] = nullptr;
    j["t0"] = nullptr;
    j["dt"] = nullptr;
  }
  j["input"] = s.input;
  j["status"] = s.status;
  j["error"] = s.error.empty() ? Json(nullptr) : Json(s.error);
  Json cps = Json::array(), moved = Json::array(), notes = Json::array();
  if (s.solution) {
    for (const auto& [label, m] : s.solution->control_points) cps.push_back({{"label", label}, {"matrix", matrix_json(m)}});
    for (const MovedPoint& p : s.solution->moved_points)
      moved.push_back({{"index", p.index}, {"original", matrix_json(p.original)}, {"moved", matrix_json(p.moved)}});
    for (const std::string& n : s.solution->notes) notes.push_back(n);
  }
  j["control_points"] = std::move(cps);
  j["moved_points"] = std::move(moved);
  j["notes"] = std::move(notes);
  j["construct_s"] = s.solution ? Json(s.solution->construct_s) : Json(nullptr);
  j["samples"] = s.samples;
  Json metrics = Json::object();
  for (const auto& [name, value] : s.metrics) metrics[name] = number_or_null(value);
  j["metrics"] = std::move(metrics);
  return j.dump(2) + "\n";
}

// ---------------------------------------------------------------- atomic ---

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw InputError("output", "empty file name");
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw InputError(path_, "cannot write the output file: it is a directory");
  const auto slash = path_.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path_.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  // A unique sibling name; O_EXCL makes the creation race-free, and a plain
  // open() (rather than mkstemp's 0600) gives the file the usual
  // 0666 & ~umask permissions.
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    temp_path_ = dir + "." + base + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    fd_ = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ >= 0) return;
    if (errno != EEXIST) break;
  }
  const std::string why = std::strerror(errno);
  temp_path_.clear();
  throw InputError(path_, "cannot create the output file: " + why);
}

AtomicFile::~AtomicFile() {
  if (!committed_) discard();
}

void AtomicFile::discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_path_.empty()) ::unlink(temp_path_.c_str());
  temp_path_.clear();
}

void AtomicFile::write(const std::string& data) {
  if (fd_ < 0) throw Error(path_ + ": write after commit or failure");
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t w = ::write(fd_, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      discard();
      throw Error(path_ + ": cannot write the output file: " + why);
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
}

void AtomicFile::commit() {
  if (fd_ < 0) throw Error(path_ + ": commit after commit or failure");
  // fsync before rename: otherwise a crash can leave the new name pointing
  // at an empty file on some file systems.
  if (::fsync(fd_) != 0 || ::close(fd_) != 0) {
    fd_ = -1;
    const std::string why = std::strerror(errno);
    discard();
    throw Error(path_ + ": cannot write the output file: " + why);
  }
  fd_ = -1;
  if (::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    discard();
    throw Error(path_ + ": cannot move the output file into place: " + why);
  }
  temp_path_.clear();
  committed_ = true;
}

void write_file_atomic(const std::string& path, const std::string& contents) {
  AtomicFile f(path);
  f.write(contents);
  f.commit();
}

}  // namespace riembez::io
