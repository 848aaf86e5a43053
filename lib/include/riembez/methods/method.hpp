#pragma once
// The method interface (DESIGN.md "Core abstractions"): a Method takes an
// InterpolationProblem and returns a Solution. A registry maps the names
// used in configs and on the command line to methods; a new method is one
// file plus one line in lib/src/methods/registry.cpp.
#include <cstddef>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "riembez/curves/curve.hpp"
#include "riembez/geometry/manifold.hpp"

namespace riembez {

/// Per-method options as key -> text; typed getters name the key on error.
class Options {
 public:
  Options() = default;
  explicit Options(std::map<std::string, std::string> values) : values_(std::move(values)) {}
  void set(const std::string& key, const std::string& value) { values_[key] = value; }
  bool has(const std::string& key) const { return values_.count(key) > 0; }
  double get_double(const std::string& key, double fallback) const;
  int get_int(const std::string& key, int fallback) const;
  std::string get_string(const std::string& key, const std::string& fallback) const;
  const std::map<std::string, std::string>& values() const { return values_; }

 private:
  std::map<std::string, std::string> values_;
};

/// How a curve ends. Default: the method's own ends (its description says
/// which: the paper's quadratic end segments for the paper's methods,
/// scipy's chord rates for rotation-spline, natural for riemannian-cubic).
///  - Paper: the paper's quadratic first and last segments.
///  - Natural: cubic ends with zero covariant acceleration at t_0 and t_N.
///  - Clamped: cubic ends with the given velocities at t_0 and t_N.
///  - Periodic: a closed curve, C2 across the seam; the last data point
///    repeats the first (as scipy's CubicSpline requires).
enum class EndKind { Default, Paper, Natural, Clamped, Periodic };
/// "paper", "natural", "clamped", "periodic" (and "default"); InputError
/// naming `where` otherwise.
EndKind parse_end_kind(const std::string& text, const std::string& where = "ends");
std::string to_string(EndKind kind);

struct EndConditions {
  EndKind kind = EndKind::Default;
  /// Clamped: the ambient velocities at t_0 and t_N, per unit time, in the
  /// points' matrix shape (tangent at R_0 and R_N).
  Mat start_velocity, end_velocity;
};

/// The data of one interpolation: points R_0..R_N at times t_0 < ... < t_N.
/// Times are uniform (t_i = t0 + i dt, `times` empty: the paper's setting and
/// the only one every method accepts) or given one by one in `times` (N + 1
/// strictly increasing values; t0 and dt are then ignored). A method that has
/// a non-uniform form says so (Method::nonuniform_times); the others refuse
/// such a problem in validate_problem. Segment i lives on [t_i, t_{i+1}] of
/// duration h_i = step(i), in physical time: velocities are d/dt.
struct InterpolationProblem {
  ManifoldPtr manifold;
  std::vector<Mat> points;  ///< R_0 .. R_N
  double t0 = 0.0;          ///< uniform knots t_i = t0 + i dt (when times is empty)
  double dt = 1.0;
  Options options;
  std::vector<double> times;  ///< non-uniform knots t_0..t_N; empty: uniform
  EndConditions ends;

  int N() const { return static_cast<int>(points.size()) - 1; }
  bool uniform_times() const { return times.empty(); }
  double time(int i) const { return times.empty() ? t0 + dt * i : times[static_cast<std::size_t>(i)]; }
  /// h_i = t_{i+1} - t_i (dt when uniform).
  double step(int i) const { return times.empty() ? dt : times[i + 1] - times[i]; }
  /// t_0 .. t_N (computed when uniform).
  std::vector<double> knot_times() const;
  /// h_0 .. h_{N-1} for non-uniform times; empty for uniform ones (the
  /// argument the constructions take: empty selects the uniform formulas).
  std::vector<double> nonuniform_steps() const;
};

/// A data point the method did not interpolate (the paper's moved end point).
struct MovedPoint {
  int index;
  Mat original;
  Mat moved;
};

/// One iteration of an iterative method (goes to convergence.csv).
struct IterationRecord {
  int iteration = 0;
  double cost = 0.0;
  double gradient_norm = 0.0;
  double step_norm = 0.0;
  double elapsed_s = 0.0;
};

/// Labelled matrices ("Z1-", Z_1^-), in order, stored flat (one array of
/// values, one of label characters): a few bytes over the values themselves
/// rather than a heap block per matrix and per label, so that N = 10^6
/// solutions stay small (issue 6). Reads return copies:
///   for (const auto& [label, m] : points) ...;  points[j].second; points.size()
class LabelledPoints {
 public:
  using value_type = std::pair<std::string, Mat>;
  void emplace_back(const std::string& label, const Mat& m);
  void reserve(std::size_t count, std::size_t values_each, std::size_t label_chars_each);
  std::size_t size() const { return rows_.size(); }
  bool empty() const { return rows_.empty(); }
  void clear();
  std::string label(std::size_t j) const;
  Mat matrix(std::size_t j) const;
  value_type operator[](std::size_t j) const { return {label(j), matrix(j)}; }

  class const_iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = LabelledPoints::value_type;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = value_type;
    const_iterator(const LabelledPoints* p, std::size_t j) : p_(p), j_(j) {}
    value_type operator*() const { return (*p_)[j_]; }
    const_iterator& operator++() {
      ++j_;
      return *this;
    }
    bool operator==(const const_iterator& o) const { return j_ == o.j_ && p_ == o.p_; }
    bool operator!=(const const_iterator& o) const { return !(*this == o); }

   private:
    const LabelledPoints* p_;
    std::size_t j_;
  };
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size()}; }

 private:
  std::vector<double> values_;
  std::vector<std::size_t> value_end_;  ///< values of entry j end at value_end_[j]
  std::vector<int> rows_, cols_;
  std::string labels_;
  std::vector<std::size_t> label_end_;
};

struct Solution {
  std::shared_ptr<const Curve> curve;
  /// The method's control points, labelled ("Z1-", "Z1+", ...), in order.
  LabelledPoints control_points;
  std::vector<MovedPoint> moved_points;
  /// "ok", or "not_converged" (an iterative method stopped short of its
  /// tolerance; the curve is still returned and measured). Failures throw.
  std::string status = "ok";
  std::vector<std::string> notes;
  std::vector<IterationRecord> trace;
  double construct_s = 0.0;
  /// Method-reported quantities beyond the common metrics, by name (e.g.
  /// "msa_discrete" of a discretised energy, "iterations"); the sweep
  /// writes them to their own columns when configured.
  std::map<std::string, double> extra;
};

class Method {
 public:
  virtual ~Method() = default;
  virtual std::string name() const = 0;
  virtual std::string description() const = 0;
  /// Smallest N (number of points minus one) the method accepts.
  virtual int min_N() const = 0;
  /// Throws MethodError if the method cannot run on this manifold.
  virtual void check_manifold(const Manifold&) const {}
  /// Every option key the method reads. Any other key is refused (a misspelt
  /// key would otherwise be ignored silently and the default used).
  virtual std::vector<std::string> option_keys() const { return {}; }
  /// True if the method builds its curve in physical time for any strictly
  /// increasing times (InterpolationProblem::times); false: uniform times
  /// only, and validate_problem refuses non-uniform ones.
  virtual bool nonuniform_times() const { return false; }
  /// The end conditions the method can be asked for besides Default; any
  /// other is refused in validate_problem (naming these).
  virtual std::vector<EndKind> end_conditions() const { return {}; }
  /// Validates the problem (sizes, N, manifold), then builds. Implementations
  /// override build(); solve() adds validation and timing.
  Solution solve(const InterpolationProblem& problem) const;

 protected:
  virtual Solution build(const InterpolationProblem& problem) const = 0;
};

/// The option every method takes: `physical` (default: the method's own
/// construction on the data's times, refused by methods without a
/// non-uniform form when the times are not uniform) or `unit` (on
/// non-uniform times: the method built on unit knots, each segment mapped
/// affinely onto [t_i, t_{i+1}], UnitKnotCurve; any method).
inline constexpr const char* kParametrisationKey = "parametrisation";

/// Empty if `key` is one of method.option_keys(), else the problem
/// ("unknown option 'K' of METHOD (known: a, b)"; "(it has no options)").
std::string unknown_option_problem(const Method& method, const std::string& key);

/// Throws InputError naming the first key of `options` that `method` does
/// not read, and the keys it does.
void check_option_keys(const Method& method, const Options& options);

/// Throws InputError for an unknown option key (check_option_keys), and
/// MethodError unless the problem is well formed for `method`: a manifold,
/// at least min_N + 1 points, each a valid point to 1e-9, finite t0 and
/// dt > 0, non-uniform times (if any) N + 1 finite strictly increasing
/// values on a method that has a non-uniform form, and end conditions the
/// method honours (clamped: two finite tangent velocities; periodic: the
/// last point equal to the first to 1e-9).
void validate_problem(const Method& method, const InterpolationProblem& problem);

/// The spaces `method` runs on, as `riembez methods` lists them: for each
/// form of manifold_probe_specs(), the form itself ("S^d") when
/// check_manifold accepts every probed size, else the sizes it accepts
/// ("SO(3)"), in the probes' order.
std::vector<std::string> supported_spaces(const Method& method);

class MethodRegistry {
 public:
  /// The registry with every built-in method.
  static const MethodRegistry& builtin();
  void add(std::unique_ptr<Method> method);
  /// Throws InputError naming the unknown method and listing the known ones.
  const Method& get(const std::string& name) const;
  bool contains(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  std::vector<std::unique_ptr<Method>> methods_;
};

}  // namespace riembez
