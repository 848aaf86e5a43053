// File formats of the CLI: data CSV reader, curve CSV and summary JSON
// writers, atomic output files. The rules are documented in io.hpp.
#include "riembez/experiments/io.hpp"

#include <fcntl.h>
#include <limits.h>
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
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

#include "riembez/core/error.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/geometry/so_n.hpp"
#include "riembez/geometry/special_orthogonal.hpp"
#include "riembez/metrics/metrics.hpp"

#ifndef RIEMBEZ_VERSION
#define RIEMBEZ_VERSION "unknown"
#endif

namespace riembez::io {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

// A loop, not find_first_not_of(" \t\r\n\v\f"): that one scans the set
// for every byte, and every field of every data line is trimmed.
std::string_view trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && is_space(s[b])) ++b;
  while (e > b && is_space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

std::size_t count_fields(std::string_view line) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
}

/// Calls f(field) for each trimmed comma-separated field until f returns false.
template <typename F>
void for_each_field(std::string_view line, F&& f) {
  std::string_view::size_type start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    if (!f(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)))) return;
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

/// A field quoted for a message: control bytes escaped, and cut short, so
/// that a hostile field cannot flood the terminal.
std::string quote_field(std::string_view f) {
  constexpr std::size_t kMaxShown = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < f.size() && i < kMaxShown; ++i) {
    const auto c = static_cast<unsigned char>(f[i]);
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  out += "'";
  if (f.size() > kMaxShown) out += " (" + std::to_string(f.size()) + " bytes, first " + std::to_string(kMaxShown) + " shown)";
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
long long exact_sqrt(std::size_t k) {
  auto r = static_cast<std::size_t>(std::llround(std::sqrt(static_cast<double>(k))));
  while (r * r > k) --r;
  while ((r + 1) * (r + 1) <= k) ++r;
  return r * r == k ? static_cast<long long>(r) : -1;
}

/// For rotations A, B of SO(n): every rotation angle of A^T B is below
/// pi/2, so the pair is far from each other's cut locus (an angle of pi) and
/// their log need not be tried to know it exists. trace(A^T B) =
/// n - 2 sum_k (1 - cos theta_k) > n - 2 leaves no cos theta_k <= 0; the
/// trace is the sum of the entrywise products (no matrix product), and its
/// rounding is nothing beside the distance from pi/2 to pi.
bool below_quarter_turn(const Mat& A, const Mat& B) { return A.cwiseProduct(B).sum() > A.rows() - 2.0; }

std::string describe_nonfinite(double v) { return std::isnan(v) ? "NaN" : (v > 0 ? "+Inf" : "-Inf"); }

std::string fmt_time(double t) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, t);  // shortest round trip
  return std::string(buf, r.ptr);
}

std::string shape_text(int rows, int cols) { return std::to_string(rows) + "x" + std::to_string(cols); }

/// The data are SO(n) with this n (the JSON's and DataSet's `n`), or 0. The
/// canonical name is the only thing the interface promises to say.
int special_orthogonal_n(const Manifold& M) {
  return M.rows() == M.cols() && M.name() == "SO(" + std::to_string(M.rows()) + ")" ? M.rows() : 0;
}

/// How one data line is laid out; fixed by the first data line.
struct Layout {
  bool has_time = false;
  int rows = 0, cols = 0;
  std::size_t fields = 0;
  int first_line = 0;
  std::string describe(DataFormat f, const Manifold* named) const {
    std::string what;
    if (f == DataFormat::Quaternion) what = "a quaternion w,x,y,z";
    else if (named && cols == 1) what = "the " + std::to_string(rows) + " coordinates of a point of " + named->name();
    else if (named) what = "a row-major " + shape_text(rows, cols) + " matrix, a point of " + named->name();
    else what = "a row-major " + shape_text(rows, cols) + " matrix";
    return std::to_string(fields) + " fields (" + (has_time ? "time, then " : "") + what + ", as on line " +
           std::to_string(first_line) + ")";
  }
};

Mat quaternion_to_rotation(double w, double x, double y, double z) {
  Mat R(3, 3);
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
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

namespace {

std::optional<double> parse_number_view(std::string_view field) {
  std::string_view s = trim(field);
  if (!s.empty() && s[0] == '+') {
    s.remove_prefix(1);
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
    return ::strtod_l(std::string(s).c_str(), nullptr, c_locale);
  }
  if (r.ec != std::errc() || r.ptr != e) return std::nullopt;
  return v;
}

}  // namespace

std::optional<double> parse_number(const std::string& field) { return parse_number_view(field); }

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

namespace {

bool is_line_end(char c) { return c == '\n' || c == '\r' || c == '\0'; }

/// The first "\n", "\r" or NUL at or after pos, or npos. This runs over
/// every byte of the input, so it skips eight bytes at a time while none of
/// them is below 0x0e ('\r' + 1): (w - 0x0e..0e) & ~w & 0x80..80 is nonzero
/// iff some byte of w is (the "has a byte less than n" test, exact for
/// n <= 128). A word with such a byte (a tab, say) is looked at bytewise.
/// (find_first_of("\r\n\0") scans the set once for every byte.)
std::size_t find_line_end(std::string_view s, std::size_t pos) {
  constexpr std::uint64_t kOnes = 0x0101010101010101ull, kHighs = 0x8080808080808080ull;
  const char* p = s.data();
  const std::size_t n = s.size();
  std::size_t i = pos;
  while (true) {
    for (std::uint64_t w; i + 8 <= n; i += 8) {
      std::memcpy(&w, p + i, 8);
      if ((w - kOnes * 0x0e) & ~w & kHighs) break;
    }
    for (const std::size_t stop = std::min(n, i + 8); i < stop; ++i)
      if (is_line_end(p[i])) return i;
    if (i >= n) return std::string_view::npos;
  }
}

/// Splits a byte stream into lines: "\n", "\r\n" and a lone "\r" each end
/// one line (a "\r\n" split across two chunks too). Lines inside a chunk are
/// passed on as views into it; only a line that crosses a chunk boundary is
/// copied. A NUL byte is an error at once: the input is not text.
class LineSplitter {
 public:
  using Sink = std::function<void(std::string_view line, int line_no)>;
  LineSplitter(std::string source, Sink sink) : source_(std::move(source)), sink_(std::move(sink)) {}

  void feed(std::string_view chunk) {
    std::size_t pos = 0;
    if (pending_cr_ && !chunk.empty()) {
      pending_cr_ = false;
      if (chunk[0] == '\n') pos = 1;  // the rest of a "\r\n"
    }
    while (pos < chunk.size()) {
      const auto end = find_line_end(chunk, pos);
      if (end == std::string_view::npos) {
        partial_.append(chunk.substr(pos));
        return;
      }
      if (chunk[end] == '\0')
        throw InputError(at_line(source_, line_no_ + 1), "a NUL byte: this is not a text (CSV) file");
      emit(chunk.substr(pos, end - pos));
      pos = end + 1;
      if (chunk[end] == '\r') {
        if (pos < chunk.size()) {
          if (chunk[pos] == '\n') ++pos;
        } else {
          pending_cr_ = true;
        }
      }
    }
  }
  /// The last line, if the input does not end with a line break.
  void finish() {
    if (!partial_.empty()) emit({});
  }

 private:
  void emit(std::string_view tail) {
    ++line_no_;
    if (partial_.empty()) {
      sink_(tail, line_no_);
    } else {
      partial_.append(tail);
      sink_(partial_, line_no_);
      partial_.clear();
    }
  }
  std::string source_;
  Sink sink_;
  std::string partial_;
  bool pending_cr_ = false;
  int line_no_ = 0;
};

/// The rules of io.hpp "Data CSV", one line at a time.
class DataParser {
 public:
  DataParser(const std::string& source, const DataReadOptions& options) : options_(options) {
    if (options.t0 && !std::isfinite(*options.t0))
      throw InputError("--t0", "must be a finite number, got " + format_double(*options.t0));
    if (options.dt && !(std::isfinite(*options.dt) && *options.dt > 0.0))
      throw InputError("--dt", "must be a finite number > 0, got " + format_double(*options.dt));
    if (options.max_n < 1) throw InputError("--max-n", "must be >= 1, got " + std::to_string(options.max_n));
    check_max_step_ratio(options.max_step_ratio, "--max-step-ratio");
    named_ = options.manifold.get();
    if (named_) {
      if (named_->rows() > options.max_n || named_->cols() > options.max_n)
        throw InputError("--manifold", named_->name() + " has " + shape_text(named_->rows(), named_->cols()) +
                                           " points, above the cap of " + std::to_string(options.max_n) +
                                           " rows and columns (--max-n raises it)");
      if (options.format == DataFormat::Quaternion && special_orthogonal_n(*named_) != 3)
        throw InputError("--format", "quaternions are SO(3) data, but the space is " + named_->name());
    }
    data_.source = source;
    if (named_) set_manifold(options.manifold);
  }

  // The messages' "file:line" is built only when one is thrown: a data file
  // has up to millions of lines and nearly all are fine.
  void line(std::string_view raw, int line_no) {
    bytes_seen_ += raw.size() + 1;
    if (line_no == 1 && raw.substr(0, 3) == "\xEF\xBB\xBF") raw.remove_prefix(3);  // UTF-8 BOM (spreadsheet exports)
    const std::string_view text = trim(raw);
    if (text.empty()) return;
    const auto where = [&] { return at_line(data_.source, line_no); };
    // The count first: a line is never split into more fields than a point can have.
    const std::size_t k = count_fields(text);

    if (!seen_first_line_) {
      seen_first_line_ = true;
      // Header iff no field is a number (see io.hpp for why not "any").
      bool any_number = false;
      for_each_field(text, [&](std::string_view f) {
        any_number = parse_number_view(f).has_value();
        return !any_number;
      });
      if (!any_number) return;
    }

    if (!layout_) {
      layout_ = make_layout(k, where());
      layout_->first_line = line_no;
      data_.has_time_column = layout_->has_time;
    } else if (k != layout_->fields) {
      throw InputError(where(), "wrong number of fields: expected " + layout_->describe(options_.format, named_) +
                                  ", got " + std::to_string(k));
    }

    values_.resize(k);
    std::size_t i = 0;
    for_each_field(text, [&](std::string_view field) {
      const auto name = [&] { return "field " + std::to_string(i + 1) + (layout_->has_time && i == 0 ? " (the time)" : ""); };
      const std::optional<double> v = parse_number_view(field);
      if (!v) {
        if (field.empty()) throw InputError(where(), name() + " is empty");
        throw InputError(where(), name() + " is not a number: " + quote_field(field));
      }
      if (!std::isfinite(*v)) throw InputError(where(), name() + " is " + describe_nonfinite(*v) + " (not a finite number)");
      values_[i++] = *v;
      return true;
    });

    if (data_.points.size() == data_.points.capacity()) reserve_more();
    const std::size_t off = layout_->has_time ? 1 : 0;
    if (layout_->has_time) {
      const double t = values_[0];
      if (!data_.times.empty() && !(t > data_.times.back()))
        throw InputError(where(), "times must be strictly increasing: " + fmt_time(t) + " follows " +
                                    fmt_time(data_.times.back()) + " (line " + std::to_string(data_.lines.back()) + ")");
      data_.times.push_back(t);
    }

    Mat P = options_.format == DataFormat::Quaternion ? quaternion_point(off, line_no) : matrix_point(off);
    if (named_) check_named_point(P, line_no);
    else check_rotation(P, line_no);
    data_.points.push_back(std::move(P));
    data_.lines.push_back(line_no);
  }

  DataSet finish() {
    DataSet& data = data_;
    const std::string& source = data.source;
    if (data.points.empty())
      throw InputError(source, seen_first_line_ ? "no data points (only a header line)" : "no data points (the file is empty)");

    const int N = data.N();
    if (data.has_time_column) {
      if (options_.t0 || options_.dt)
        throw InputError(at_line(source, data.lines.front()),
                         "the file has a time column, so --t0/--dt must not be given (two sources for the times)");
      const double span = data.times.back() - data.times.front();
      if (!std::isfinite(span))
        throw InputError(at_line(source, data.lines.back()),
                         "the times span from " + fmt_time(data.times.front()) + " (line " +
                             std::to_string(data.lines.front()) + ") to " + fmt_time(data.times.back()) +
                             ", which overflows a double (t_last - t_first is not finite)");
      const TimeGrid grid = time_grid(data.times);
      data.t0 = grid.t0;
      data.dt = grid.dt;
      data.uniform_times = grid.uniform;
      if (!data.uniform_times) check_step_ratio(data.times, data.lines, options_.max_step_ratio, PointNaming{source});
    } else {
      data.t0 = options_.t0.value_or(0.0);
      data.dt = options_.dt.value_or(1.0);
      const double t_end = data.t0 + data.dt * N;
      if (!std::isfinite(t_end))
        throw InputError(options_.dt ? "--dt" : "--t0",
                         "the last knot t0 + N dt = " + fmt_time(data.t0) + " + " + std::to_string(N) + " * " +
                             fmt_time(data.dt) + " overflows a double");
      data.times.clear();
      data.times.reserve(static_cast<std::size_t>(N) + 1);
      for (int i = 0; i <= N; ++i) data.times.push_back(data.t0 + data.dt * i);
    }
    // The methods locate t in [t0 + i dt, t0 + (i + 1) dt]: every knot must
    // be a distinct double (not so when dt is below the rounding of t0).
    for (int i = 1; i <= N && data.uniform_times; ++i)
      if (!(data.t0 + data.dt * i > data.t0 + data.dt * (i - 1)))
        throw InputError(source, "the knots t0 + i dt are not distinct doubles (t0 = " + fmt_time(data.t0) +
                                     ", dt = " + fmt_time(data.dt) + ": dt is below the rounding of the times)");
    if (data.points.capacity() > 2 * data.points.size()) {  // an estimate far over (see reserve_more)
      data.points.shrink_to_fit();
      data.times.shrink_to_fit();
      data.lines.shrink_to_fit();
    }
    return std::move(data_);
  }

  /// The size of the whole input, when known (a regular file, a string).
  void expect_bytes(std::uint64_t bytes) { expected_bytes_ = bytes; }

 private:
  Layout make_layout(std::size_t k, const std::string& where) {
    Layout L;
    L.fields = k;
    if (options_.format == DataFormat::Quaternion) {
      if (k != 4 && k != 5)
        throw InputError(where, "expected 4 fields (w,x,y,z) or 5 (t,w,x,y,z) for quaternion data, got " +
                                    std::to_string(k));
      L.has_time = k == 5;
      L.rows = L.cols = 3;
      if (!named_) set_manifold(make_special_orthogonal(3));
      return L;
    }
    if (named_) {
      L.rows = named_->rows();
      L.cols = named_->cols();
      const std::size_t D = static_cast<std::size_t>(L.rows) * static_cast<std::size_t>(L.cols);
      if (k != D && k != D + 1) {
        const std::string layout = L.cols == 1 ? "coordinates" : "numbers of the row-major " + shape_text(L.rows, L.cols) + " matrix";
        throw InputError(where, "expected " + std::to_string(D) + " or " + std::to_string(D + 1) + " fields for " +
                                    named_->name() + ", got " + std::to_string(k) + " (a point is its " +
                                    std::to_string(D) + " " + layout + ", optionally after the time)");
      }
      L.has_time = k == D + 1;
      return L;
    }
    // k = n*n: no time; k = 1 + n*n: time first. For n >= 2 at most one holds.
    const long long a = exact_sqrt(k), b = k >= 1 ? exact_sqrt(k - 1) : -1;
    long long n = 0;
    if (a >= 2) {
      n = a;
      L.has_time = false;
    } else if (b >= 2) {
      n = b;
      L.has_time = true;
    } else {
      throw InputError(where, "cannot infer n from " + std::to_string(k) +
                                  " field(s): a data line holds n*n numbers (a row-major n x n matrix) or 1 + n*n "
                                  "(time first), n >= 2 (4, 5, 9, 10, 16, 17, ...; quaternions need --format quat)");
    }
    if (n > options_.max_n)
      throw InputError(where, std::to_string(k) + " fields imply SO(" + std::to_string(n) + "), above the cap of n <= " +
                                  std::to_string(options_.max_n) + " (--max-n raises it)");
    L.rows = L.cols = static_cast<int>(n);
    set_manifold(make_special_orthogonal(L.rows));
    return L;
  }

  /// Room for more points. Doubling would copy the vectors some twenty
  /// times for 10^6 points, each time into fresh memory (a third of the
  /// reading time); with the input's size known, the number of points is
  /// estimated from the bytes per point so far, once a sample of lines has
  /// been read, with a margin. Later lines longer than the sample's cost a
  /// step of at least a quarter more; shorter ones over-reserve, which
  /// finish() trims back once over twice.
  void reserve_more() {
    const std::size_t n = data_.points.size();
    std::size_t want = 2 * n + 1;
    if (expected_bytes_ > 0 && n >= 1024) {
      const double estimate = 1.02 * static_cast<double>(expected_bytes_) * static_cast<double>(n) /
                              static_cast<double>(bytes_seen_);
      want = std::max(n + n / 4 + 1, static_cast<std::size_t>(estimate) + 64);
    }
    data_.points.reserve(want);
    data_.lines.reserve(want);
    if (layout_->has_time) data_.times.reserve(want);
  }

  void set_manifold(ManifoldPtr M) {
    data_.n = special_orthogonal_n(*M);
    pairs_.emplace(M, named_ != nullptr, PointNaming{data_.source});
    data_.manifold = std::move(M);
  }

  Mat matrix_point(std::size_t off) const {
    const int rows = layout_->rows, cols = layout_->cols;
    Mat P(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) P(i, j) = values_[off + static_cast<std::size_t>(i) * cols + j];
    return P;
  }

  Mat quaternion_point(std::size_t off, int line_no) const {
    const double w = values_[off], x = values_[off + 1], y = values_[off + 2], z = values_[off + 3];
    const double norm = std::sqrt(w * w + x * x + y * y + z * z);
    if (!(std::abs(norm - 1.0) <= kQuaternionNormTol))
      throw InputError(at_line(data_.source, line_no), "quaternion (w,x,y,z) has norm " + format_double(norm) +
                                                           ", not 1 (tolerance " + short_number(kQuaternionNormTol) + ")");
    return quaternion_to_rotation(w / norm, x / norm, y / norm, z / norm);
  }

  /// SO(n) read from the row length: the rotation-specific messages.
  void check_rotation(const Mat& R, int line_no) const {
    const int n = layout_->rows;
    // SO(3) first in fixed size (no allocation). It only passes a matrix the
    // general expressions below pass too: its norm and determinant differ
    // from theirs by rounding, far less than the margins taken here. Anything
    // else goes to them, and the messages print their values.
    bool passed = false;
    if (n == 3) {
      const Eigen::Matrix3d F = R;
      passed = (F.transpose() * F - Eigen::Matrix3d::Identity()).norm() <= 0.5 * kOrthogonalityTol &&
               F.determinant() > 0.5;
    }
    if (!passed) {
      const double orth = (R.transpose() * R - Mat::Identity(n, n)).norm();
      if (!(orth <= kOrthogonalityTol))
        throw InputError(at_line(data_.source, line_no), "not a rotation matrix: |R^T R - I|_F = " +
                                                             short_number(orth) + " exceeds " +
                                                             short_number(kOrthogonalityTol) +
                                                             " (write the data with 17 significant digits)");
      const double det = R.determinant();
      if (!(det > 0.0))
        throw InputError(at_line(data_.source, line_no),
                         "det R = " + short_number(det) + ": a reflection, not a rotation");
    }

    if (!data_.points.empty()) (*pairs_)(data_.points.back(), data_.lines.back(), R, line_no);
  }

  /// A named space: its own check_point and cut locus.
  void check_named_point(const Mat& P, int line_no) {
    const std::string why = named_->check_point(P, kPointTol);
    if (!why.empty())
      throw InputError(at_line(data_.source, line_no), "not a point of " + named_->name() + ": " + why);
    if (!data_.points.empty()) (*pairs_)(data_.points.back(), data_.lines.back(), P, line_no);
  }

  const DataReadOptions& options_;
  const Manifold* named_ = nullptr;
  DataSet data_;
  std::optional<Layout> layout_;
  /// The cut-locus rule for consecutive points, made with the space.
  std::optional<ConsecutivePointsCheck> pairs_;
  std::vector<double> values_;
  bool seen_first_line_ = false;
  std::uint64_t expected_bytes_ = 0, bytes_seen_ = 0;
};

/// What kind of file a stat() says, for messages.
std::string file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

DataSet read_data_csv(const std::string& path, const DataReadOptions& options) {
  const bool is_stdin = path == "-";
  const std::string source = is_stdin ? "<stdin>" : path;
  DataParser parser(source, options);  // option errors before any I/O
  int fd = 0;
  if (!is_stdin) {
    do fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    while (fd < 0 && errno == EINTR);
    if (fd < 0) throw InputError(source, std::string("cannot open the data file: ") + std::strerror(errno));
  }
  // Closes what we opened (never standard input) on every path.
  struct Closer {
    int fd;
    bool own;
    ~Closer() {
      if (own) ::close(fd);
    }
  } closer{fd, !is_stdin};

  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(source, std::string("cannot read the data file: ") + std::strerror(errno));
  // Regular files and pipes (a shell pipe, <(...), a FIFO); a terminal on
  // standard input is a person typing. Anything else (a directory, /dev/zero)
  // is not a data file.
  const bool tty = is_stdin && ::isatty(fd);
  if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode) && !tty)
    throw InputError(source, "cannot read the data file: it is " + file_kind(st.st_mode) +
                                 ", not a regular file or a pipe");
  const std::uint64_t cap = options.max_input_bytes;
  if (S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) > cap)
    throw InputError(source, "the file has " + std::to_string(st.st_size) + " bytes, more than the input cap of " +
                                 std::to_string(cap) + " (--max-input-bytes raises it)");

  if (S_ISREG(st.st_mode)) parser.expect_bytes(static_cast<std::uint64_t>(st.st_size));
  LineSplitter lines(source, [&](std::string_view l, int no) { parser.line(l, no); });
  std::vector<char> buf(std::size_t{1} << 16);
  std::uint64_t total = 0;
  while (true) {
    // Never more than cap + 1 bytes: one past the cap proves the input is over it.
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), cap + 1 - total));
    const ssize_t got = ::read(fd, buf.data(), want);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(source, std::string("read error: ") + std::strerror(errno));
    }
    if (got == 0) break;
    total += static_cast<std::uint64_t>(got);
    if (total > cap) {
      lines.feed(std::string_view(buf.data(), static_cast<std::size_t>(got) - 1));  // a bad line before the cap is the first problem
      throw InputError(source, "more than " + std::to_string(cap) +
                                   " bytes of input, the input cap (--max-input-bytes raises it); stopped reading there");
    }
    lines.feed(std::string_view(buf.data(), static_cast<std::size_t>(got)));
  }
  lines.finish();
  return parser.finish();
}

DataSet parse_data_csv(const std::string& text, const std::string& source, const DataReadOptions& options) {
  DataParser parser(source, options);
  parser.expect_bytes(text.size());
  LineSplitter lines(source, [&](std::string_view l, int no) { parser.line(l, no); });
  lines.feed(text);
  lines.finish();
  return parser.finish();
}

TimeGrid time_grid(const std::vector<double>& times) {
  TimeGrid g;
  if (times.empty()) return g;
  const int N = static_cast<int>(times.size()) - 1;
  g.t0 = times.front();
  g.dt = N > 0 ? (times.back() - times.front()) / N : 1.0;
  double tmax = 0.0;
  for (double t : times) tmax = std::max(tmax, std::abs(t));
  const double tol = kUniformTimeRelTol * g.dt + 8.0 * std::numeric_limits<double>::epsilon() * tmax;
  for (int i = 1; i < N && g.uniform; ++i) {
    const double off = times[static_cast<std::size_t>(i)] - (g.t0 + g.dt * i);
    if (!(std::abs(off) <= tol)) g.uniform = false;
  }
  return g;
}

void check_data_for_method(const DataSet& data, const Method& method) {
  if (!data.manifold) throw Error(data.source + ": data set without a manifold");
  const Manifold& M = *data.manifold;
  try {
    method.check_manifold(M);
  } catch (const MethodError& e) {
    throw InputError(data.source, "method '" + method.name() + "' cannot run on " + M.name() + " data: " + e.what());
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
  if (!data.manifold) throw Error(data.source + ": data set without a manifold");
  InterpolationProblem p;
  p.manifold = data.manifold;
  p.points = data.points;
  p.t0 = data.t0;
  p.dt = data.dt;
  if (!data.uniform_times) p.times = data.times;
  return p;
}

// ------------------------------------------------- shared data checks

std::string PointNaming::where(int position) const {
  return by_line ? at_line(source, position) : source;
}

void check_max_step_ratio(double max_step_ratio, const std::string& option) {
  if (!(max_step_ratio >= 1.0 && max_step_ratio <= 1e300))
    throw InputError(option, "must be a number in [1, 1e300], got " + format_double(max_step_ratio));
}

void check_step_ratio(const std::vector<double>& times, const std::vector<int>& positions, double max_step_ratio,
                      const PointNaming& naming) {
  if (times.size() < 2 || positions.size() != times.size())
    throw Error("check_step_ratio: " + std::to_string(times.size()) + " times and " +
                std::to_string(positions.size()) + " positions");
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 1; i + 1 < times.size(); ++i) {
    const double h = times[i + 1] - times[i];
    if (h < times[lo + 1] - times[lo]) lo = i;
    if (h > times[hi + 1] - times[hi]) hi = i;
  }
  const double h_lo = times[lo + 1] - times[lo], h_hi = times[hi + 1] - times[hi];
  if (!(h_lo > 0.0) || !(h_hi <= max_step_ratio * h_lo)) {
    const std::string word = naming.plural();
    throw InputError(naming.where(positions[lo + 1]),
                     "the time steps range from " + short_number(h_lo) + " (" + word + " " +
                         std::to_string(positions[lo]) + "-" + std::to_string(positions[lo + 1]) + ") to " +
                         short_number(h_hi) + " (" + word + " " + std::to_string(positions[hi]) + "-" +
                         std::to_string(positions[hi + 1]) + "), a ratio above the cap " +
                         short_number(max_step_ratio) + " (" + naming.cap_option + ")");
  }
}

ConsecutivePointsCheck::ConsecutivePointsCheck(ManifoldPtr manifold, bool named, PointNaming naming)
    : manifold_(std::move(manifold)), named_(named), naming_(std::move(naming)) {
  if (!manifold_) throw Error("ConsecutivePointsCheck: no manifold");
  special_orthogonal_ = special_orthogonal_n(*manifold_) > 0;
}

void ConsecutivePointsCheck::operator()(const Mat& p, int p_pos, const Mat& q, int q_pos) const {
  if (special_orthogonal_ && below_quarter_turn(p, q)) return;
  const std::string pair = "consecutive points (" + std::string(naming_.plural()) + " " + std::to_string(p_pos) +
                           " and " + std::to_string(q_pos) + ")";
  // The geodesic between them, and so every geodesic-based interpolant, is
  // not unique (ERRATA 14).
  if (!named_) {
    try {
      (void)manifold_->log(p, q);
    } catch (const CutLocusError&) {
      throw InputError(naming_.where(q_pos), pair +
                                                 " are on each other's cut locus: the rotation angle of R_k^T R_{k+1} "
                                                 "is within " + short_number(so::kCutLocusAngleTol) +
                                                 " of pi, so the geodesic between them is not unique");
    }
    return;
  }
  try {
    (void)manifold_->log(p, q);
  } catch (const CutLocusError& e) {
    throw InputError(naming_.where(q_pos), pair + " are on each other's cut locus in " + manifold_->name() +
                                               ", so the geodesic between them is not unique (" + e.what() + ")");
  } catch (const Error& e) {
    // Two points that each pass check_point but whose log the space
    // cannot compute (SPD(3) with entries of 1e17 next to entries of 1:
    // the whitened matrix is not numerically positive definite). Bad
    // input, reported as such, not an internal failure.
    throw InputError(naming_.where(q_pos), "the geodesic from the previous point (" +
                                               std::string(naming_.by_line ? "line " : "index ") +
                                               std::to_string(p_pos) + ") cannot be computed in " +
                                               manifold_->name() + ": " + e.what());
  }
}

void check_problem_data(const InterpolationProblem& problem, bool named, double max_step_ratio,
                        const std::string& cap_option) {
  check_max_step_ratio(max_step_ratio, cap_option);
  if (!problem.manifold) throw Error("check_problem_data: no manifold");
  const Manifold& M = *problem.manifold;
  const ConsecutivePointsCheck pairs(problem.manifold, named, PointNaming{"points", false, cap_option});
  for (std::size_t k = 0; k < problem.points.size(); ++k) {
    if (!M.check_point(problem.points[k], kPointTol).empty()) return;
    if (k > 0) pairs(problem.points[k - 1], static_cast<int>(k - 1), problem.points[k], static_cast<int>(k));
  }
  const std::vector<double>& t = problem.times;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (!std::isfinite(t[k]) || (k > 0 && !(t[k] > t[k - 1]))) return;
  if (!problem.uniform_times() && t.size() >= 2) {
    std::vector<int> positions(problem.times.size());
    for (std::size_t k = 0; k < positions.size(); ++k) positions[k] = static_cast<int>(k);
    check_step_ratio(problem.times, positions, max_step_ratio, PointNaming{"times", false, cap_option});
  }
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
  std::string h = "t";
  if (cols == 1) {  // a vector: R^m, S^d, H^d (DESIGN.md "Beyond SO(n)")
    for (int i = 1; i <= rows; ++i) h += ",x" + std::to_string(i);
    return h;
  }
  // m<i><j> for square matrices, y<i><j> for an n x k basis (Gr(n,k)); with
  // 10 or more rows/columns "m111" would be ambiguous, so the indices are
  // then separated: m<i>_<j>.
  const char letter = rows == cols ? 'm' : 'y';
  const bool sep = rows >= 10 || cols >= 10;
  for (int i = 1; i <= rows; ++i)
    for (int j = 1; j <= cols; ++j) h += std::string(",") + letter + std::to_string(i) + (sep ? "_" : "") + std::to_string(j);
  return h;
}

std::string curve_csv_header(const Manifold& manifold) { return curve_csv_header(manifold.rows(), manifold.cols()); }

namespace {
/// format_double appended to s, without a temporary string.
void append_double(std::string& s, double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 17);
  s.append(buf, r.ptr);
}
}  // namespace

void parse_end_velocities(const std::string& text, const Manifold& manifold, EndConditions& ends) {
  const int r = manifold.rows(), c = manifold.cols(), D = r * c;
  std::vector<double> v;
  std::size_t start = 0;
  for (int field = 1;; ++field) {
    const std::size_t comma = text.find(',', start);
    const std::string f = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::optional<double> x = parse_number(f);
    if (!x || !std::isfinite(*x))
      throw InputError("--end-velocities", "field " + std::to_string(field) + " is not a finite number: " + quote_field(f));
    v.push_back(*x);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (static_cast<int>(v.size()) != 2 * D)
    throw InputError("--end-velocities", "expected 2 x " + std::to_string(D) + " = " + std::to_string(2 * D) +
                                             " numbers for " + manifold.name() + " (the start velocity, then the end's), got " +
                                             std::to_string(v.size()));
  const auto matrix = [&](int off) {
    Mat m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = v[static_cast<std::size_t>(off + i * c + j)];
    return m;
  };
  ends.start_velocity = matrix(0);
  ends.end_velocity = matrix(D);
}

TimesFile read_times_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the times file");
  TimesFile out;
  std::string line;
  bool header_allowed = true;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::optional<double> t = parse_number(line);
    if (!t) {
      if (header_allowed && line.find_first_of("0123456789") == std::string::npos) {
        header_allowed = false;
        continue;
      }
      throw InputError(at_line(path, line_no), "expected one time per line, got " + quote_field(line));
    }
    header_allowed = false;
    if (!std::isfinite(*t)) throw InputError(at_line(path, line_no), "the time is not a finite number");
    out.times.push_back(*t);
    out.lines.push_back(line_no);
  }
  if (out.times.empty()) throw InputError(path, "no times in the file");
  return out;
}

std::string curve_csv(const Curve& curve, int K) {
  return curve_csv_at(curve, sample_times(curve.t_begin(), curve.t_end(), K));
}

std::string curve_csv_at(const Curve& curve, const std::vector<double>& ts) {
  const Manifold& M = curve.manifold();
  const int r = M.rows(), c = M.cols();
  const std::size_t P = static_cast<std::size_t>(r) * static_cast<std::size_t>(c);
  std::string out = curve_csv_header(M) + "\n";
  out.reserve(out.size() + ts.size() * (P + 1) * 24);  // at most 24 characters per number
  // Values in chunks (equal to evaluate(t) per time), rows row-major.
  constexpr std::size_t kChunk = 4096;
  std::vector<double> values(kChunk * P);
  for (std::size_t c0 = 0; c0 < ts.size(); c0 += kChunk) {
    const std::size_t n = std::min(kChunk, ts.size() - c0);
    curve.evaluate_batch(ts.data() + c0, n, values.data());
    for (std::size_t k = 0; k < n; ++k) {
      append_double(out, ts[c0 + k]);
      const double* v = values.data() + k * P;
      for (int i = 0; i < r; ++i)
        for (int j = 0; j < c; ++j) {
          out += ',';
          append_double(out, v[static_cast<std::size_t>(j * r + i)]);
        }
      out += '\n';
    }
  }
  return out;
}

void write_curve_csv(std::ostream& out, const Curve& curve, int K) { out << curve_csv(curve, K); }

std::vector<std::pair<double, Side>> jet_sample_points(const Curve& curve, int K) {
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
  return at;
}

namespace {
/// The samples of curve.evaluate_batch(order) at jet_sample_points, in their
/// order: one batch per side.
CurveSamples samples_at(const Curve& curve, const std::vector<std::pair<double, Side>>& at, int order) {
  CurveSamples out;
  out.rows = curve.manifold().rows();
  out.cols = curve.manifold().cols();
  out.order = order;
  const std::size_t P = out.stride();
  for (const auto& [t, side] : at) out.times.push_back(t);
  out.value.resize(at.size() * P);
  out.velocity.resize(at.size() * P);
  if (order >= 2) out.acceleration.resize(at.size() * P);
  for (Side side : {Side::Left, Side::Right}) {
    std::vector<double> ts;
    std::vector<std::size_t> where;
    for (std::size_t k = 0; k < at.size(); ++k)
      if (at[k].second == side) ts.push_back(at[k].first), where.push_back(k);
    if (ts.empty()) continue;
    const CurveSamples s = curve.evaluate_batch(ts, order, side);
    for (std::size_t j = 0; j < ts.size(); ++j) {
      const std::size_t k = where[j];
      std::copy(s.value.begin() + j * P, s.value.begin() + (j + 1) * P, out.value.begin() + k * P);
      std::copy(s.velocity.begin() + j * P, s.velocity.begin() + (j + 1) * P, out.velocity.begin() + k * P);
      if (order >= 2)
        std::copy(s.acceleration.begin() + j * P, s.acceleration.begin() + (j + 1) * P,
                  out.acceleration.begin() + k * P);
    }
  }
  return out;
}
}  // namespace

std::string jets_csv(const Curve& curve, int K) { return jets_csv_at(curve, jet_sample_points(curve, K)); }

std::string jets_csv_at(const Curve& curve, const std::vector<std::pair<double, Side>>& at) {
  const CurveSamples s = samples_at(curve, at, 2);
  std::ostringstream os;
  os << "t,side,speed,acceleration\n";
  for (std::size_t k = 0; k < at.size(); ++k) {
    // Frobenius norms of the ambient vectors, as documented.
    const double t = at[k].first, v = s.velocity_at(k).norm(), a = s.acceleration_at(k).norm();
    if (!std::isfinite(v) || !std::isfinite(a))
      throw Error("jets: the curve's derivatives are not finite at t = " + format_double(t));
    os << format_double(t) << ',' << (at[k].second == Side::Left ? '-' : '+') << ',' << format_double(v) << ','
       << format_double(a) << '\n';
  }
  return os.str();
}

std::string derivatives_csv_header(const Manifold& manifold) {
  const int D = manifold.rows() * manifold.cols();
  std::string h = "t,side";
  for (const char* part : {"v", "a"})
    for (int e = 1; e <= D; ++e) h += std::string(",") + part + "_" + std::to_string(e);
  if (manifold.is<SpecialOrthogonal>() && manifold.rows() == 3) h += ",wx,wy,wz,ax,ay,az";
  return h;
}

std::string derivatives_csv(const Curve& curve, int K) {
  return derivatives_csv_at(curve, jet_sample_points(curve, K));
}

std::string derivatives_csv_at(const Curve& curve, const std::vector<std::pair<double, Side>>& at) {
  const Manifold& M = curve.manifold();
  const CurveSamples s = samples_at(curve, at, 2);
  const int r = M.rows(), c = M.cols();
  const std::size_t P = s.stride();
  const bool so3 = M.is<SpecialOrthogonal>() && r == 3;
  std::vector<double> w, alpha;
  if (so3) {
    w.resize(3 * at.size());
    alpha.resize(3 * at.size());
    so3_body_rates(s, w.data(), alpha.data());
  }
  std::string out = derivatives_csv_header(M) + "\n";
  std::string row;
  for (std::size_t k = 0; k < at.size(); ++k) {
    const double t = at[k].first;
    row = format_double(t);
    row += at[k].second == Side::Left ? ",-" : ",+";
    // Row-major, as the curve CSV writes points (storage is column-major).
    for (const std::vector<double>* part : {&s.velocity, &s.acceleration})
      for (int i = 0; i < r; ++i)
        for (int j = 0; j < c; ++j) {
          const double x = (*part)[k * P + static_cast<std::size_t>(j * r + i)];
          if (!std::isfinite(x))
            throw Error("derivatives: the curve's derivatives are not finite at t = " + format_double(t));
          row += ',' + format_double(x);
        }
    if (so3)
      for (const std::vector<double>* part : {&w, &alpha})
        for (int e = 0; e < 3; ++e) row += ',' + format_double((*part)[3 * k + static_cast<std::size_t>(e)]);
    out += row;
    out += '\n';
  }
  return out;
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
    j["manifold"] = s.data->manifold ? Json(s.data->manifold->name()) : Json(nullptr);
    j["n"] = s.data->n > 0 ? Json(s.data->n) : Json(nullptr);
    j["N"] = s.data->N();
    j["t0"] = s.data->t0;
    // Non-uniform times have no step: dt is null and the knots are the data's.
    j["dt"] = s.data->uniform_times ? Json(s.data->dt) : Json(nullptr);
    j["uniform_times"] = s.data->uniform_times;
  } else {
    j["manifold"] = nullptr;
    j["n"] = nullptr;
    j["N"] = nullptr;
    j["t0"] = nullptr;
    j["dt"] = nullptr;
  }
  j["ends"] = to_string(s.ends);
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
  // The longest name the directory takes: a legal long NAME must not fail
  // because its temporary's name is longer still.
  long name_max = ::pathconf(dir.empty() ? "." : dir.c_str(), _PC_NAME_MAX);
  if (name_max <= 0) name_max = NAME_MAX;
  if (base.size() > static_cast<std::size_t>(name_max))
    throw InputError(path_, "cannot create the output file: its name has " + std::to_string(base.size()) +
                                " bytes, more than the " + std::to_string(name_max) + " the directory allows");
  // A unique sibling name; O_EXCL makes the creation race-free, and a plain
  // open() (rather than mkstemp's 0600) gives the file the usual
  // 0666 & ~umask permissions. The ".tmp." marks it for the sweep's clean-up
  // of a killed run's leftovers; the base is shortened to fit.
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string suffix = ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    const std::size_t fixed = 1 + suffix.size(), limit = static_cast<std::size_t>(name_max);
    const std::size_t room = limit > fixed ? limit - fixed : 0;
    temp_path_ = dir + "." + base.substr(0, room) + suffix;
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
  // at an empty file on some file systems. The descriptor is closed whether
  // or not fsync succeeds.
  const int synced = ::fsync(fd_);
  const int sync_errno = errno;
  const int closed = ::close(fd_);
  const int close_errno = errno;
  fd_ = -1;
  if (synced != 0 || closed != 0) {
    const std::string why = std::strerror(synced != 0 ? sync_errno : close_errno);
    discard();
    throw Error(path_ + ": cannot write the output file: " + why);
  }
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
