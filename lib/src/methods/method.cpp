#include "riembez/methods/method.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "riembez/core/error.hpp"
#include "riembez/core/interrupt.hpp"
#include "riembez/curves/reparametrised.hpp"

namespace riembez {

void LabelledPoints::emplace_back(const std::string& label, const Mat& m) {
  values_.insert(values_.end(), m.data(), m.data() + m.size());
  value_end_.push_back(values_.size());
  rows_.push_back(static_cast<int>(m.rows()));
  cols_.push_back(static_cast<int>(m.cols()));
  labels_ += label;
  label_end_.push_back(labels_.size());
}

void LabelledPoints::reserve(std::size_t count, std::size_t values_each, std::size_t label_chars_each) {
  values_.reserve(count * values_each);
  value_end_.reserve(count);
  rows_.reserve(count);
  cols_.reserve(count);
  labels_.reserve(count * label_chars_each);
  label_end_.reserve(count);
}

void LabelledPoints::clear() { *this = LabelledPoints(); }

std::string LabelledPoints::label(std::size_t j) const {
  const std::size_t a = j == 0 ? 0 : label_end_[j - 1];
  return labels_.substr(a, label_end_[j] - a);
}

Mat LabelledPoints::matrix(std::size_t j) const {
  const std::size_t a = j == 0 ? 0 : value_end_[j - 1];
  return Eigen::Map<const Mat>(values_.data() + a, rows_[j], cols_[j]);
}

double Options::get_double(const std::string& key, double fallback) const {
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != it->second.size() || !std::isfinite(v))
    throw InputError("option '" + key + "'", "expected a finite number, got '" + it->second + "'");
  return v;
}

int Options::get_int(const std::string& key, int fallback) const {
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != it->second.size())
    throw InputError("option '" + key + "'", "expected an integer, got '" + it->second + "'");
  return v;
}

std::string Options::get_string(const std::string& key, const std::string& fallback) const {
  auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second;
}

std::string unknown_option_problem(const Method& method, const std::string& key) {
  const std::vector<std::string> keys = method.option_keys();
  if (key == kParametrisationKey || std::find(keys.begin(), keys.end(), key) != keys.end()) return {};
  std::string known;
  for (const std::string& k : keys) known += (known.empty() ? "" : ", ") + k;
  return "unknown option '" + key + "' of " + method.name() +
         (keys.empty() ? " (it has no options but parametrisation)" : " (known: " + known + ", parametrisation)");
}

void check_option_keys(const Method& method, const Options& options) {
  for (const auto& kv : options.values()) {
    const std::string problem = unknown_option_problem(method, kv.first);
    if (!problem.empty()) throw InputError("", problem);
  }
}

EndKind parse_end_kind(const std::string& text, const std::string& where) {
  if (text == "default") return EndKind::Default;
  if (text == "paper") return EndKind::Paper;
  if (text == "natural") return EndKind::Natural;
  if (text == "clamped") return EndKind::Clamped;
  if (text == "periodic") return EndKind::Periodic;
  throw InputError(where, "expected paper, natural, clamped or periodic, got '" + text + "'");
}

std::string to_string(EndKind kind) {
  switch (kind) {
    case EndKind::Default: return "default";
    case EndKind::Paper: return "paper";
    case EndKind::Natural: return "natural";
    case EndKind::Clamped: return "clamped";
    case EndKind::Periodic: return "periodic";
  }
  return "?";
}

namespace {
/// Non-uniform times: N + 1 finite, strictly increasing values.
void check_times(const Method& method, const InterpolationProblem& p) {
  if (p.times.size() != p.points.size()) {
    std::ostringstream os;
    os << method.name() << ": " << p.times.size() << " times for " << p.points.size() << " data points";
    throw MethodError(os.str());
  }
  for (std::size_t k = 0; k < p.times.size(); ++k) {
    if (!std::isfinite(p.times[k]) || (k > 0 && !(p.times[k] > p.times[k - 1]))) {
      std::ostringstream os;
      os.precision(17);
      os << method.name() << ": the times must be finite and strictly increasing: time " << k << " is " << p.times[k];
      if (k > 0) os << " after " << p.times[k - 1];
      throw MethodError(os.str());
    }
  }
}

void check_ends(const Method& method, const InterpolationProblem& p) {
  const EndConditions& e = p.ends;
  if (e.kind == EndKind::Default) return;
  const std::vector<EndKind> ok = method.end_conditions();
  if (std::find(ok.begin(), ok.end(), e.kind) == ok.end()) {
    std::string have;
    for (EndKind k : ok) have += (have.empty() ? "" : ", ") + to_string(k);
    throw MethodError(method.name() + ": cannot honour ends '" + to_string(e.kind) + "' (" +
                      (have.empty() ? "it has only its own ends" : "it takes: " + have) + ")");
  }
  const Manifold& M = *p.manifold;
  if (e.kind == EndKind::Clamped) {
    const std::pair<const Mat*, std::size_t> ends[2] = {{&e.start_velocity, 0}, {&e.end_velocity, p.points.size() - 1}};
    for (const auto& [v, k] : ends) {
      const std::string which = k == 0 ? "start" : "end";
      if (v->rows() != M.rows() || v->cols() != M.cols() || !v->allFinite())
        throw MethodError(method.name() + ": clamped ends need finite " + which + " velocity of shape " +
                          std::to_string(M.rows()) + " x " + std::to_string(M.cols()));
      const Mat tangent = M.project_tangent(p.points[k], *v);
      if (!((tangent - *v).norm() <= 1e-9 * (1.0 + v->norm()))) {
        std::ostringstream os;
        os << method.name() << ": the " << which << " velocity is not tangent at data point " << k << " (off by "
           << (tangent - *v).norm() << ")";
        throw MethodError(os.str());
      }
    }
  }
  if (e.kind == EndKind::Periodic) {
    const double d = M.distance(p.points.front(), p.points.back());
    if (!(d <= 1e-9)) {
      std::ostringstream os;
      os << method.name() << ": periodic ends need the last data point to repeat the first (they are " << d
         << " apart)";
      throw MethodError(os.str());
    }
  }
}
}  // namespace

void validate_problem(const Method& method, const InterpolationProblem& p) {
  check_option_keys(method, p.options);
  if (!p.manifold) throw MethodError(method.name() + ": no manifold given");
  method.check_manifold(*p.manifold);
  if (p.N() < method.min_N()) {
    std::ostringstream os;
    os << method.name() << " needs at least " << method.min_N() + 1 << " data points (N >= " << method.min_N()
       << "), got " << p.points.size();
    throw MethodError(os.str());
  }
  if (!std::isfinite(p.t0) || !std::isfinite(p.dt) || !(p.dt > 0.0))
    throw MethodError(method.name() + ": need finite t0 and dt > 0");
  if (!p.uniform_times()) {
    check_times(method, p);
    // parametrisation: unit builds any method on unit knots (Method::solve).
    const bool unit = p.options.get_string(kParametrisationKey, "physical") == "unit";
    if (!method.nonuniform_times() && !unit) {
      std::string have;
      for (const std::string& name : MethodRegistry::builtin().names())
        if (MethodRegistry::builtin().get(name).nonuniform_times()) have += (have.empty() ? "" : ", ") + name;
      throw MethodError(method.name() + ": the times are not uniformly spaced and this method has no non-uniform "
                        "form (methods that take any increasing times: " + (have.empty() ? "none" : have) +
                        "; or option parametrisation: unit)");
    }
  }
  check_ends(method, p);
  for (std::size_t k = 0; k < p.points.size(); ++k) {
    const std::string why = p.manifold->check_point(p.points[k], 1e-9);
    if (!why.empty()) {
      std::ostringstream os;
      os << method.name() << ": data point " << k << " is not on " << p.manifold->name() << ": " << why;
      throw MethodError(os.str());
    }
  }
}

std::vector<double> InterpolationProblem::knot_times() const {
  if (!times.empty()) return times;
  std::vector<double> out(points.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = time(static_cast<int>(i));
  return out;
}

std::vector<double> InterpolationProblem::nonuniform_steps() const {
  std::vector<double> h;
  if (times.empty()) return h;
  h.reserve(times.size() - 1);
  for (std::size_t i = 0; i + 1 < times.size(); ++i) h.push_back(times[i + 1] - times[i]);
  return h;
}

Solution Method::solve(const InterpolationProblem& problem) const {
  const std::string param = problem.options.get_string(kParametrisationKey, "physical");
  if (param != "physical" && param != "unit")
    throw InputError("option '" + std::string(kParametrisationKey) + "'", "expected physical or unit, got '" + param + "'");
  if (param == "unit" && !problem.uniform_times()) {
    // Built on unit knots, shown on the data's times (UnitKnotCurve).
    check_times(*this, problem);
    InterpolationProblem unit = problem;
    unit.times.clear();
    unit.t0 = 0.0;
    unit.dt = 1.0;
    std::map<std::string, std::string> rest = problem.options.values();
    rest.erase(kParametrisationKey);
    unit.options = Options(rest);
    Solution s = solve(unit);
    s.curve = std::make_shared<UnitKnotCurve>(s.curve, problem.times);
    s.notes.push_back("parametrisation unit: each segment built on a unit interval and mapped affinely onto its "
                      "[t_i, t_{i+1}] (velocities jump by h_i / h_{i-1} at the knots)");
    return s;
  }
  validate_problem(*this, problem);
  interruption_point();
  const auto start = std::chrono::steady_clock::now();
  Solution s = build(problem);
  s.construct_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

std::vector<std::string> supported_spaces(const Method& method) {
  std::vector<std::string> spaces;
  for (const auto& [form, specs] : manifold_probe_specs()) {
    std::vector<std::string> claimed;
    for (const std::string& spec : specs) {
      try {
        method.check_manifold(*make_manifold(spec));
        claimed.push_back(spec);
      } catch (const MethodError&) {
      }
    }
    if (claimed.size() == specs.size()) claimed = {form};
    spaces.insert(spaces.end(), claimed.begin(), claimed.end());
  }
  return spaces;
}

void MethodRegistry::add(std::unique_ptr<Method> method) {
  if (contains(method->name())) throw Error("method registered twice: " + method->name());
  methods_.push_back(std::move(method));
}

bool MethodRegistry::contains(const std::string& name) const {
  for (const auto& m : methods_)
    if (m->name() == name) return true;
  return false;
}

const Method& MethodRegistry::get(const std::string& name) const {
  for (const auto& m : methods_)
    if (m->name() == name) return *m;
  std::string known;
  for (const auto& m : methods_) known += (known.empty() ? "" : ", ") + m->name();
  throw InputError("method '" + name + "'", "unknown method (known: " + known + ")");
}

std::vector<std::string> MethodRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& m : methods_) out.push_back(m->name());
  return out;
}

}  // namespace riembez
