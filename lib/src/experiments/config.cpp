// Sweep configs, the schema: the YAML tree (config_tree.cpp, `base:` merged,
// every value with its file and line) read into a SweepConfig and
// validated. The schema is documented in configs/README.md and config.hpp;
// grid expansion, the hash and the shards are in config_grid.cpp.
#include "riembez/experiments/config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "config_tree.hpp"
#include "riembez/core/error.hpp"
#include "riembez/experiments/io.hpp"
#include "riembez/geometry/manifold.hpp"
#include "riembez/methods/method.hpp"

namespace riembez::experiments {
namespace {

using detail::CNode;
using detail::Loc;

// ---------------------------------------------------------- the reader ----

[[noreturn]] void fail(const Loc& loc, const std::string& path, const std::string& what) {
  throw InputError(loc.str(), path.empty() ? what : path + ": " + what);
}

std::string join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string kind_name(const CNode& n) {
  switch (n.kind) {
    case CNode::Kind::Null: return "nothing";
    case CNode::Kind::Scalar: return "'" + n.scalar + "'";
    case CNode::Kind::Sequence: return "a list";
    case CNode::Kind::Map: return "a map";
  }
  return "?";
}

void expect_map(const CNode& n, const std::string& path) {
  if (n.kind != CNode::Kind::Map) fail(n.loc, path, "expected a map of keys, got " + kind_name(n));
}

void check_keys(const CNode& n, const std::string& path, const std::vector<std::string>& allowed) {
  expect_map(n, path);
  for (std::size_t i = 0; i < n.map.size(); ++i)
    if (std::find(allowed.begin(), allowed.end(), n.map[i].first) == allowed.end())
      fail(n.key_locs[i], path.empty() ? n.map[i].first : path + "." + n.map[i].first,
           "unknown key (allowed here: " + join(allowed) + ")");
}

std::string sub(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string item(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string as_string(const CNode& n, const std::string& path) {
  if (n.kind != CNode::Kind::Scalar) fail(n.loc, path, "expected a text value, got " + kind_name(n));
  return n.scalar;
}

long long as_int(const CNode& n, const std::string& path) {
  if (n.kind != CNode::Kind::Scalar || n.quoted) fail(n.loc, path, "expected an integer, got " + kind_name(n));
  const std::string& s = n.scalar;
  long long v = 0;
  const char* b = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
  const auto r = std::from_chars(b, s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) fail(n.loc, path, "expected an integer, got '" + s + "'");
  return v;
}

double as_double(const CNode& n, const std::string& path) {
  if (n.kind != CNode::Kind::Scalar || n.quoted) fail(n.loc, path, "expected a number, got " + kind_name(n));
  const std::optional<double> v = io::parse_number(n.scalar);
  if (!v) fail(n.loc, path, "expected a number, got '" + n.scalar + "'");
  if (!std::isfinite(*v)) fail(n.loc, path, "expected a finite number, got '" + n.scalar + "'");
  return *v;
}

bool as_bool(const CNode& n, const std::string& path) {
  if (n.kind == CNode::Kind::Scalar && !n.quoted) {
    if (n.scalar == "true") return true;
    if (n.scalar == "false") return false;
  }
  fail(n.loc, path, "expected true or false, got " + kind_name(n));
}

void check_name(const CNode& n, const std::string& path, const std::string& value) {
  const bool ok = !value.empty() && std::all_of(value.begin(), value.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
  });
  if (!ok || value == "." || value == "..")
    fail(n.loc, path, "'" + value + "' is not a valid name (letters, digits, '.', '_', '-')");
}

/// Floats of a range rounded to 15 significant digits, so that steps of 0.05
/// give the decimal values one expects (2.5, not 2.5000000000000004).
double round15(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return *io::parse_number(buf);
}

constexpr std::size_t kMaxAxisValues = 1000000;

/// An axis: a scalar, a list of scalars, or a range map
///   {from, to, step}    arithmetic, `to` included if hit (to 1e-9 of step)
///   {from, to, factor}  geometric (from > 0), `to` included if hit
/// Integer axes round geometric values to the nearest integer and drop
/// repeats; their step defaults to 1.
template <class T>
std::vector<T> parse_axis(const CNode& n, const std::string& path) {
  constexpr bool kInt = std::is_integral_v<T>;
  auto read = [&](const CNode& v, const std::string& p) -> T {
    if constexpr (kInt) {
      const long long x = as_int(v, p);
      if (x < static_cast<long long>(std::numeric_limits<int>::min()) ||
          x > static_cast<long long>(std::numeric_limits<int>::max()))
        fail(v.loc, p, "integer out of range: " + v.scalar);
      return static_cast<T>(x);
    } else {
      return as_double(v, p);
    }
  };
  std::vector<T> out;
  if (n.kind == CNode::Kind::Scalar) {
    out.push_back(read(n, path));
  } else if (n.kind == CNode::Kind::Sequence) {
    if (n.items.empty()) fail(n.loc, path, "empty list");
    for (std::size_t i = 0; i < n.items.size(); ++i) out.push_back(read(n.items[i], item(path, i)));
  } else if (n.kind == CNode::Kind::Map) {
    check_keys(n, path, {"from", "to", "step", "factor"});
    const CNode* from = n.find("from");
    const CNode* to = n.find("to");
    const CNode* step = n.find("step");
    const CNode* factor = n.find("factor");
    if (!from || !to) fail(n.loc, path, "a range needs 'from' and 'to' (and 'step' or 'factor')");
    if (step && factor) fail(n.key_loc("factor"), path, "a range has either 'step' or 'factor', not both");
    if (!step && !factor && !kInt) fail(n.loc, path, "a range of numbers needs 'step' or 'factor'");
    const double a = as_double(*from, sub(path, "from"));
    const double b = as_double(*to, sub(path, "to"));
    if constexpr (kInt) {
      read(*from, sub(path, "from"));  // integer endpoints
      read(*to, sub(path, "to"));
    }
    if (factor) {
      const double f = as_double(*factor, sub(path, "factor"));
      if (!(a > 0.0) || !(b > 0.0)) fail(n.loc, path, "a geometric range needs from > 0 and to > 0");
      if (!(f > 0.0) || f == 1.0 || (b > a && f < 1.0) || (b < a && f > 1.0))
        fail(factor->loc, sub(path, "factor"),
             "must be > 1 when to > from and in (0, 1) when to < from, got " + io::format_double(f));
      const double lo = std::min(a, b) * (1.0 - 1e-9), hi = std::max(a, b) * (1.0 + 1e-9);
      // The steps are counted before they are taken: a factor within
      // rounding of 1 would otherwise loop (almost) for ever, and on an
      // integer axis, whose repeats are dropped, without the list growing.
      const double steps = std::log(b / a) / std::log(f) + 1.0;
      if (a * f == a || !(steps <= static_cast<double>(kMaxAxisValues)))
        fail(factor->loc, sub(path, "factor"),
             "the range does not advance: from " + io::format_double(a) + " to " + io::format_double(b) +
                 " by factor " + io::format_double(f) + " takes more than a million steps");
      for (double v = a; v >= lo && v <= hi; v *= f) {
        if (out.size() > kMaxAxisValues) fail(n.loc, path, "more than a million values");
        if constexpr (kInt) {
          const T r = static_cast<T>(std::llround(v));
          if (out.empty() || out.back() != r) out.push_back(r);
        } else {
          out.push_back(round15(v));
        }
      }
    } else {
      const double s = step ? as_double(*step, sub(path, "step")) : 1.0;
      if constexpr (kInt)
        if (step) read(*step, sub(path, "step"));
      if (s == 0.0 || (b - a) * s < 0.0)
        fail(step ? step->loc : n.loc, sub(path, "step"),
             "must be nonzero and point from 'from' to 'to', got " + io::format_double(s));
      const double count = std::floor((b - a) / s + 1e-9) + 1.0;
      if (count > static_cast<double>(kMaxAxisValues)) fail(n.loc, path, "more than a million values");
      for (int k = 0; k < static_cast<int>(count); ++k) {
        if constexpr (kInt)
          out.push_back(static_cast<T>(std::llround(a + k * s)));
        else
          out.push_back(round15(a + k * s));
      }
    }
    if (out.empty()) fail(n.loc, path, "the range is empty");
  } else {
    fail(n.loc, path, "expected a value, a list or a range {from, to, step|factor}, got nothing");
  }
  std::set<T> seen;  // k log k: an axis may have a million values
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!seen.insert(out[i]).second) {
      std::ostringstream os;
      os << "the value " << out[i] << " appears twice (cells would repeat)";
      fail(n.kind == CNode::Kind::Sequence ? n.items[i].loc : n.loc, path, os.str());
    }
  return out;
}

/// Where each value of an axis was written (for value errors).
Loc value_loc(const CNode& n, std::size_t i) {
  return n.kind == CNode::Kind::Sequence && i < n.items.size() ? n.items[i].loc : n.loc;
}

// -------------------------------------------------------- the schema ------

const std::vector<std::string>& generator_names() {
  static const std::vector<std::string> v = {"random-walk", "smooth", "file", "paper-fig1"};
  return v;
}

GeneratorKind generator_from(const CNode& n, const std::string& path, const std::string& name) {
  if (name == "random-walk") return GeneratorKind::RandomWalk;
  if (name == "smooth") return GeneratorKind::Smooth;
  if (name == "file") return GeneratorKind::File;
  if (name == "paper-fig1") return GeneratorKind::PaperFig1;
  fail(n.loc, path, "unknown generator '" + name + "' (known: " + join(generator_names()) + ")");
}

/// The grid axes each generator has.
std::vector<std::string> axes_of(const GeneratorSpec& g) {
  switch (g.kind) {
    case GeneratorKind::RandomWalk: return {"n", "N", "sigma", "seeds"};
    case GeneratorKind::Smooth: return g.span ? std::vector<std::string>{"n", "h", "seeds"}
                                              : std::vector<std::string>{"n", "N", "h", "seeds"};
    case GeneratorKind::File:
    case GeneratorKind::PaperFig1: return {};
  }
  return {};
}

GeneratorSpec parse_generator(const CNode& n, const std::string& path, const std::string& family,
                              const std::vector<std::string>& specs) {
  GeneratorSpec g;
  if (n.kind == CNode::Kind::Scalar) {
    g.kind = generator_from(n, path, n.scalar);
    if (g.kind == GeneratorKind::File) fail(n.loc, path, "the file generator needs a path: {kind: file, path: ...}");
  } else {
    expect_map(n, path);
    const CNode* kind = n.find("kind");
    if (!kind) fail(n.loc, path, "missing key 'kind' (one of " + join(generator_names()) + ")");
    g.kind = generator_from(*kind, sub(path, "kind"), as_string(*kind, sub(path, "kind")));
    switch (g.kind) {
      case GeneratorKind::RandomWalk:
        check_keys(n, path, {"kind", "random_start", "times"});
        if (const CNode* v = n.find("random_start")) g.random_start = as_bool(*v, sub(path, "random_start"));
        if (const CNode* t = n.find("times")) {
          const std::string tp = sub(path, "times");
          expect_map(*t, tp);
          check_keys(*t, tp, {"spacing", "amount"});
          const CNode* sp = t->find("spacing");
          if (!sp) fail(t->loc, tp, "missing key 'spacing' (uniform, jitter, gaps or geometric)");
          const std::string k = as_string(*sp, sub(tp, "spacing"));
          if (k == "uniform") g.spacing = TimeSpacing::Uniform;
          else if (k == "jitter") g.spacing = TimeSpacing::Jitter;
          else if (k == "gaps") g.spacing = TimeSpacing::Gaps;
          else if (k == "geometric") g.spacing = TimeSpacing::Geometric;
          else fail(sp->loc, sub(tp, "spacing"), "expected uniform, jitter, gaps or geometric, got '" + k + "'");
          const CNode* a = t->find("amount");
          if (g.spacing != TimeSpacing::Uniform && !a) fail(t->loc, tp, "missing key 'amount'");
          if (a) {
            g.spacing_amount = as_double(*a, sub(tp, "amount"));
            const double x = g.spacing_amount;
            const bool ok = g.spacing == TimeSpacing::Jitter ? (x >= 0.0 && x < 1.0)
                            : g.spacing == TimeSpacing::Gaps ? (x >= 1.0 && std::isfinite(x))
                            : g.spacing == TimeSpacing::Geometric ? (x > 0.0 && std::isfinite(x))
                                                                  : true;
            if (!ok)
              fail(a->loc, sub(tp, "amount"),
                   "out of range (jitter: 0 <= a < 1; gaps: a >= 1; geometric: a > 0)");
          }
        }
        break;
      case GeneratorKind::Smooth:
        check_keys(n, path, {"kind", "speed", "bend", "span"});
        if (const CNode* v = n.find("speed")) g.speed = as_double(*v, sub(path, "speed"));
        if (const CNode* v = n.find("bend")) g.bend = as_double(*v, sub(path, "bend"));
        if (const CNode* v = n.find("span")) {
          g.span = as_double(*v, sub(path, "span"));
          if (!(*g.span > 0.0)) fail(v->loc, sub(path, "span"), "must be > 0");
        }
        if (g.speed < 0.0) fail(n.find("speed")->loc, sub(path, "speed"), "must be >= 0");
        if (g.bend < 0.0) fail(n.find("bend")->loc, sub(path, "bend"), "must be >= 0");
        break;
      case GeneratorKind::File: {
        check_keys(n, path, {"kind", "path", "format", "t0", "dt"});
        const CNode* p = n.find("path");
        if (!p) fail(n.loc, path, "missing key 'path' (the data CSV, relative to this config's folder)");
        g.file = as_string(*p, sub(path, "path"));
        g.file_path = detail::resolve_path(p->loc.file, g.file);
        io::DataReadOptions ro;
        if (const CNode* v = n.find("format")) {
          try {
            g.format = io::parse_data_format(as_string(*v, sub(path, "format")));
          } catch (const InputError&) {
            fail(v->loc, sub(path, "format"), "expected 'matrix' or 'quat', got " + kind_name(*v));
          }
        }
        ro.format = g.format;
        // The space of the data: SO(n) with n read from the row length, or
        // the one spec the study names (the reader checks every point on it).
        if (specs.size() > 1)
          fail(n.loc, path, "the file generator reads one space: give manifold: one spec (e.g. S^2), not a list");
        if (specs.size() == 1) {
          ro.manifold = make_manifold(specs[0]);
        } else if (family != "SO") {
          fail(n.loc, path,
               "the file generator needs manifold: SO (n read from the rows) or one spec such as S^2 or SPD(3)");
        }
        if (const CNode* v = n.find("t0")) ro.t0 = g.t0 = as_double(*v, sub(path, "t0"));
        if (const CNode* v = n.find("dt")) ro.dt = g.dt = as_double(*v, sub(path, "dt"));
        std::string text;
        try {
          text = detail::read_text(g.file_path, p->loc.str(), "the data file");
        } catch (const InputError& e) {
          fail(p->loc, sub(path, "path"), e.problem());
        }
        try {
          g.data = std::make_shared<const io::DataSet>(io::parse_data_csv(text, g.file_path, ro));
        } catch (const InputError& e) {
          // The data file's own FILE:LINE is the precise place; say which config used it.
          throw InputError(e.where(), e.problem() + " (data of " + p->loc.str() + ")");
        }
        g.file_hash = fnv1a64_hex(text);
        break;
      }
      case GeneratorKind::PaperFig1:
        check_keys(n, path, {"kind"});
        break;
    }
  }
  if (g.kind == GeneratorKind::PaperFig1 && family != "SO")
    fail(n.loc, path, "paper-fig1 is data on SO(3): it needs manifold: SO");
  return g;
}

/// Validates and fills the grid of a study; `over` (the smoke overrides) is
/// applied on top of `base_grid` when given.
GridSpec parse_grid(const CNode* n, const std::string& path, const GeneratorSpec& g, const std::string& family,
                    const GridSpec* base_grid, const Loc& study_loc) {
  const std::vector<std::string> axes = axes_of(g);
  GridSpec grid = base_grid ? *base_grid : GridSpec{};
  if (n) {
    if (n->kind == CNode::Kind::Null) {
      // `grid:` with nothing under it: no axes given.
    } else {
      expect_map(*n, path);
      for (std::size_t i = 0; i < n->map.size(); ++i) {
        const std::string& key = n->map[i].first;
        const std::vector<std::string> all = {"n", "N", "sigma", "h", "seeds"};
        if (std::find(all.begin(), all.end(), key) == all.end())
          fail(n->key_locs[i], sub(path, key), "unknown key (allowed here: " + join(axes.empty() ? all : axes) + ")");
        if (std::find(axes.begin(), axes.end(), key) == axes.end()) {
          std::string why = "does not apply to generator '" + to_string(g.kind) + "'";
          if (axes.empty())
            why += " (it has no grid: one cell)";
          else
            why += " (its axes: " + join(axes) + ")";
          if (g.kind == GeneratorKind::Smooth && key == "N" && g.span) why += "; with span, N = span / h";
          fail(n->key_locs[i], sub(path, key), why);
        }
      }
      const std::string p = path;
      if (const CNode* v = n->find("n")) {
        if (family.empty())
          fail(v->loc, sub(p, "n"), "the manifold specs give the sizes: no n axis with a list of manifolds");
        grid.n = parse_axis<int>(*v, sub(p, "n"));
        const int lo = family == "SO" ? 2 : 1;
        for (std::size_t i = 0; i < grid.n.size(); ++i)
          if (grid.n[i] < lo)
            fail(value_loc(*v, i), sub(p, "n"),
                 "must be >= " + std::to_string(lo) + " for " + (family == "SO" ? "SO(n)" : family + " of size n") + ", got " +
                     std::to_string(grid.n[i]));
      }
      if (const CNode* v = n->find("N")) {
        grid.N = parse_axis<int>(*v, sub(p, "N"));
        for (std::size_t i = 0; i < grid.N.size(); ++i)
          if (grid.N[i] < 1)
            fail(value_loc(*v, i), sub(p, "N"), "must be >= 1 (N + 1 data points), got " + std::to_string(grid.N[i]));
      }
      if (const CNode* v = n->find("sigma")) {
        grid.sigma = parse_axis<double>(*v, sub(p, "sigma"));
        for (std::size_t i = 0; i < grid.sigma.size(); ++i)
          if (grid.sigma[i] < 0.0)
            fail(value_loc(*v, i), sub(p, "sigma"), "must be >= 0, got " + io::format_double(grid.sigma[i]));
      }
      if (const CNode* v = n->find("h")) {
        grid.h = parse_axis<double>(*v, sub(p, "h"));
        for (std::size_t i = 0; i < grid.h.size(); ++i) {
          if (!(grid.h[i] > 0.0))
            fail(value_loc(*v, i), sub(p, "h"), "must be > 0, got " + io::format_double(grid.h[i]));
          if (g.span) {
            const double q = *g.span / grid.h[i];
            if (std::abs(q - std::round(q)) > 1e-9 * q || std::round(q) < 1.0)
              fail(value_loc(*v, i), sub(p, "h"),
                   "span / h = " + io::format_double(q) + " must be a whole number >= 1 (it is N)");
          }
        }
      }
      if (const CNode* v = n->find("seeds")) {
        if (v->kind == CNode::Kind::Scalar) {
          // A single number is a count: seeds 1..k.
          const long long k = as_int(*v, sub(p, "seeds"));
          if (k < 1 || k > 1000000) fail(v->loc, sub(p, "seeds"), "a seed count must be in 1..1000000, got " + v->scalar);
          grid.seeds.clear();
          for (long long s = 1; s <= k; ++s) grid.seeds.push_back(static_cast<std::uint64_t>(s));
        } else {
          grid.seeds.clear();
          for (int s : parse_axis<int>(*v, sub(p, "seeds"))) {
            if (s < 0) fail(v->loc, sub(p, "seeds"), "seeds must be >= 0, got " + std::to_string(s));
            grid.seeds.push_back(static_cast<std::uint64_t>(s));
          }
        }
      }
    }
  }
  if (base_grid) return grid;  // smoke overrides of an already complete grid
  // Required axes and defaults (seeded: seed 1; n = 3).
  const Loc where = n && n->kind == CNode::Kind::Map ? n->loc : study_loc;
  auto has = [&](const std::string& a) { return std::find(axes.begin(), axes.end(), a) != axes.end(); };
  if (has("n") && grid.n.empty() && !family.empty()) grid.n = {3};  // a list of specs gives the sizes itself
  if (has("seeds") && grid.seeds.empty()) grid.seeds = {1};
  if (has("N") && grid.N.empty()) fail(where, sub(path, "N"), "missing (the number of points minus one)");
  if (has("sigma") && grid.sigma.empty()) fail(where, sub(path, "sigma"), "missing (the random-walk step)");
  if (has("h") && grid.h.empty()) fail(where, sub(path, "h"), "missing (the sampling step)");
  return grid;
}

/// The default smoke grid: the first value of every axis.
GridSpec first_values(const GridSpec& g) {
  GridSpec s;
  if (!g.n.empty()) s.n = {g.n.front()};
  if (!g.N.empty()) s.N = {g.N.front()};
  if (!g.sigma.empty()) s.sigma = {g.sigma.front()};
  if (!g.h.empty()) s.h = {g.h.front()};
  if (!g.seeds.empty()) s.seeds = {g.seeds.front()};
  return s;
}

/// `manifold:` (at `path`): a family sized by the grid's n, or one spec or a
/// list of specs (the manifold axis; then `family` is empty and `specs` holds
/// them, canonical).
void parse_manifold(const CNode& v, const std::string& path, std::string& family, std::vector<std::string>& specs) {
  const std::vector<std::string> families = {"SO", "R", "S", "SPD", "H"};
  auto spec_of = [&](const CNode& node, const std::string& where) {
    const std::string text = as_string(node, where);
    try {
      return make_manifold(text)->name();
    } catch (const InputError& e) {
      fail(node.loc, where,
           "expected a family (" + join(families) + ", sized by the grid's n) or a manifold spec (" +
               join(manifold_spec_forms()) + "), got '" + text + "': " + e.problem());
    }
    return std::string();
  };
  specs.clear();
  if (v.kind == CNode::Kind::Sequence) {
    if (v.items.empty()) fail(v.loc, path, "an empty list of manifolds");
    for (std::size_t i = 0; i < v.items.size(); ++i) specs.push_back(spec_of(v.items[i], item(path, i)));
    family = "";
  } else {
    const std::string text = as_string(v, path);
    if (std::find(families.begin(), families.end(), text) != families.end()) {
      family = text;
    } else {
      specs.push_back(spec_of(v, path));
      family = "";
    }
  }
  for (std::size_t i = 0; i < specs.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (specs[i] == specs[j]) fail(v.loc, path, "'" + specs[i] + "' is listed twice");
}

/// A study; `config` gives the manifold axis unless the study has its own.
StudySpec parse_study(const CNode& root, const std::string& path, const SweepConfig& config, bool short_form) {
  StudySpec s;
  s.family = config.family;
  s.specs = config.specs;
  const std::string p = short_form ? "" : path;
  if (short_form) {
    s.name = "main";
  } else {
    check_keys(root, path, {"name", "description", "manifold", "generator", "grid", "smoke"});
    const CNode* name = root.find("name");
    if (!name) fail(root.loc, path, "missing key 'name'");
    s.name = as_string(*name, sub(path, "name"));
    check_name(*name, sub(path, "name"), s.name);
    if (const CNode* v = root.find("manifold")) {
      parse_manifold(*v, sub(path, "manifold"), s.family, s.specs);
      s.own_manifold = true;
    }
  }
  const std::string& family = s.family;
  const CNode* gen = root.find("generator");
  if (!gen) fail(root.loc, sub(p, "generator"), "missing (one of " + join(generator_names()) + ")");
  s.generator = parse_generator(*gen, sub(p, "generator"), family, s.specs);
  s.grid = parse_grid(root.find("grid"), sub(p, "grid"), s.generator, family, nullptr, root.loc);
  s.grid_where = (root.find("grid") ? root.key_loc("grid") : root.loc).str();
  s.smoke_where = root.find("smoke") ? root.key_loc("smoke").str() : s.grid_where;
  if (const CNode* smoke = root.find("smoke")) {
    if (smoke->kind != CNode::Kind::Null) expect_map(*smoke, sub(p, "smoke"));
    const GridSpec first = first_values(s.grid);
    s.smoke = parse_grid(smoke, sub(p, "smoke"), s.generator, family, &first, root.loc);
  } else {
    s.smoke = first_values(s.grid);
  }
  return s;
}

MethodSpec parse_method(const CNode& n, const std::string& path) {
  MethodSpec m;
  const CNode* name_node = &n;
  if (n.kind == CNode::Kind::Map) {
    check_keys(n, path, {"name", "label", "options", "ends", "end_velocities"});
    name_node = n.find("name");
    if (!name_node) fail(n.loc, path, "missing key 'name' (the method)");
    m.name = as_string(*name_node, sub(path, "name"));
    if (const CNode* l = n.find("label")) {
      m.label = as_string(*l, sub(path, "label"));
      check_name(*l, sub(path, "label"), m.label);
    }
    if (const CNode* o = n.find("options")) {
      if (o->kind != CNode::Kind::Null) {
        expect_map(*o, sub(path, "options"));
        for (const auto& [k, v] : o->map) m.options.set(k, as_string(v, sub(sub(path, "options"), k)));
      }
    }
  } else {
    m.name = as_string(n, path);
  }
  const MethodRegistry& registry = MethodRegistry::builtin();
  if (!registry.contains(m.name))
    fail(name_node->loc, path, "unknown method '" + m.name + "' (known: " + join(registry.names()) + ")");
  if (const CNode* e = n.kind == CNode::Kind::Map ? n.find("ends") : nullptr) {
    try {
      m.ends = parse_end_kind(as_string(*e, sub(path, "ends")), sub(path, "ends"));
    } catch (const InputError& err) {
      fail(e->loc, sub(path, "ends"), err.problem());
    }
    const std::vector<EndKind> ok = registry.get(m.name).end_conditions();
    if (m.ends != EndKind::Default && std::find(ok.begin(), ok.end(), m.ends) == ok.end())
      fail(e->loc, sub(path, "ends"), "method '" + m.name + "' cannot honour ends '" + to_string(m.ends) + "'");
  }
  if (const CNode* v = n.kind == CNode::Kind::Map ? n.find("end_velocities") : nullptr) {
    if (m.ends != EndKind::Clamped) fail(v->loc, sub(path, "end_velocities"), "needs ends: clamped");
    if (v->kind == CNode::Kind::Sequence) {
      for (std::size_t i = 0; i < v->items.size(); ++i)
        m.end_velocities += (i ? "," : "") + as_string(v->items[i], item(sub(path, "end_velocities"), i));
    } else {
      m.end_velocities = as_string(*v, sub(path, "end_velocities"));
    }
  } else if (m.ends == EndKind::Clamped) {
    fail(n.loc, path, "ends: clamped needs end_velocities (the start velocity, then the end's)");
  }
  // Refused here rather than in the cell, so that a misspelt key stops the
  // run before any cell, with the line it was written on.
  if (const CNode* o = n.kind == CNode::Kind::Map ? n.find("options") : nullptr) {
    for (const auto& kv : o->map) {
      const std::string problem = unknown_option_problem(registry.get(m.name), kv.first);
      if (!problem.empty()) fail(o->key_loc(kv.first), sub(sub(path, "options"), kv.first), problem);
    }
  }
  if (m.label.empty()) m.label = m.name;
  return m;
}

}  // namespace

// ---------------------------------------------------------------- public --

std::string to_string(GeneratorKind kind) {
  switch (kind) {
    case GeneratorKind::RandomWalk: return "random-walk";
    case GeneratorKind::Smooth: return "smooth";
    case GeneratorKind::File: return "file";
    case GeneratorKind::PaperFig1: return "paper-fig1";
  }
  return "?";
}

const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> v = {
      "interp_err_max",      "interp_err_last",   "c1_defect_max", "c2_defect_max",  "c2_defect_rel",
      "c2_defect_cubic_max", "c2_defect_cubic_rel", "c2_defect_end_max", "msa",      "msa_ratio",
      "truth_err_max",       "truth_err_interior", "moved_dist_max", "construct_s", "eval_ns"};
  return v;
}

bool SweepConfig::wants(const std::string& metric) const {
  return std::find(metrics.begin(), metrics.end(), metric) != metrics.end();
}

std::string SweepConfig::default_output() const { return output.empty() ? "results/" + name : output; }

SweepConfig parse_config(const std::string& text, const std::string& source) {
  SweepConfig c;
  c.source = source;
  CNode root = detail::load_tree(text, source, c.files);

  check_keys(root, "", {"name", "description", "manifold", "methods", "generator", "grid", "smoke", "studies",
                        "metrics", "metric_options", "output"});
  if (const CNode* v = root.find("name")) {
    c.name = as_string(*v, "name");
    check_name(*v, "name", c.name);
  } else {
    c.name = detail::stem_of(source);  // the file's stem, like results/<stem>/
    check_name(root, "name (from the file name)", c.name);
  }
  if (const CNode* v = root.find("description")) c.description = as_string(*v, "description");
  if (const CNode* v = root.find("manifold")) parse_manifold(*v, "manifold", c.family, c.specs);
  if (const CNode* v = root.find("output")) {
    c.output = as_string(*v, "output");
    c.output_where = v->loc.str();
  }

  const CNode* methods = root.find("methods");
  if (!methods) fail(root.loc, "methods", "missing (a list of method names, see `riembez methods`)");
  if (methods->kind == CNode::Kind::Scalar) {
    c.methods.push_back(parse_method(*methods, "methods"));
  } else {
    if (methods->kind != CNode::Kind::Sequence || methods->items.empty())
      fail(methods->loc, "methods", "expected a non-empty list of methods, got " + kind_name(*methods));
    for (std::size_t i = 0; i < methods->items.size(); ++i) {
      c.methods.push_back(parse_method(methods->items[i], item("methods", i)));
      for (std::size_t j = 0; j < i; ++j)
        if (c.methods[j].label == c.methods[i].label)
          fail(methods->items[i].loc, item("methods", i),
               "method label '" + c.methods[i].label + "' appears twice (give one a distinct label:)");
    }
  }

  const CNode* studies = root.find("studies");
  if (studies) {
    for (const char* k : {"generator", "grid", "smoke"})
      if (root.find(k))
        fail(root.key_loc(k), k, "give either top-level generator/grid/smoke (one study) or studies:, not both");
    if (studies->kind != CNode::Kind::Sequence || studies->items.empty())
      fail(studies->loc, "studies", "expected a non-empty list of studies, got " + kind_name(*studies));
    for (std::size_t i = 0; i < studies->items.size(); ++i) {
      c.studies.push_back(parse_study(studies->items[i], item("studies", i), c, false));
      for (std::size_t j = 0; j < i; ++j)
        if (c.studies[j].name == c.studies[i].name)
          fail(studies->items[i].loc, item("studies", i), "study name '" + c.studies[i].name + "' appears twice");
    }
  } else {
    c.studies.push_back(parse_study(root, "", c, true));
  }

  if (const CNode* v = root.find("metrics")) {
    const std::vector<std::string>& known = metric_columns();
    std::set<std::string> chosen;
    auto add = [&](const CNode& m, const std::string& p) {
      const std::string name = as_string(m, p);
      if (std::find(known.begin(), known.end(), name) == known.end())
        fail(m.loc, p, "unknown metric '" + name + "' (known: " + join(known) + ")");
      if (!chosen.insert(name).second) fail(m.loc, p, "metric '" + name + "' appears twice");
    };
    if (v->kind == CNode::Kind::Sequence) {
      if (v->items.empty()) fail(v->loc, "metrics", "empty list (leave the key out for all metrics)");
      for (std::size_t i = 0; i < v->items.size(); ++i) add(v->items[i], item("metrics", i));
    } else {
      add(*v, "metrics");
    }
    for (const std::string& m : known)
      if (chosen.count(m)) c.metrics.push_back(m);
  } else {
    c.metrics = metric_columns();
  }

  if (const CNode* v = root.find("metric_options")) {
    check_keys(*v, "metric_options", {"eval_samples", "truth_per_piece", "msa_rel_tol"});
    if (const CNode* o = v->find("eval_samples")) {
      const long long k = as_int(*o, "metric_options.eval_samples");
      if (k < 0 || k > 100000000) fail(o->loc, "metric_options.eval_samples", "must be in 0..1e8");
      c.metric_options.eval_samples = static_cast<int>(k);
    }
    if (const CNode* o = v->find("truth_per_piece")) {
      const long long k = as_int(*o, "metric_options.truth_per_piece");
      if (k < 1 || k > 100000) fail(o->loc, "metric_options.truth_per_piece", "must be in 1..100000");
      c.metric_options.truth_per_piece = static_cast<int>(k);
    }
    if (const CNode* o = v->find("msa_rel_tol")) {
      c.metric_options.msa_rel_tol = as_double(*o, "metric_options.msa_rel_tol");
      if (!(c.metric_options.msa_rel_tol > 0.0 && c.metric_options.msa_rel_tol < 1.0))
        fail(o->loc, "metric_options.msa_rel_tol", "must be in (0, 1)");
    }
  }
  // Skip the evaluation timing when eval_ns is not wanted (it costs time).
  if (!c.wants("eval_ns")) c.metric_options.eval_samples = 0;
  return c;
}

SweepConfig load_config(const std::string& path) {
  return parse_config(detail::read_text(path, path, "the config", /*pipes=*/true), path);
}

SweepConfig smoke_variant(const SweepConfig& config) {
  SweepConfig s = config;
  if (s.smoke) return s;
  s.smoke = true;
  for (StudySpec& st : s.studies) {
    st.grid = st.smoke;
    st.grid_where = st.smoke_where;
  }
  return s;
}

void check_output_path(const SweepConfig& config) {
  if (config.output.empty()) return;
  const std::filesystem::path p = std::filesystem::path(config.output).lexically_normal();
  if (p.is_absolute())
    throw InputError(config.output_where, "output: '" + config.output +
                                              "' is an absolute path; a config writes inside the working tree "
                                              "(give --out to choose a folder elsewhere)");
  if (!p.empty() && *p.begin() == "..")
    throw InputError(config.output_where, "output: '" + config.output +
                                              "' leaves the working tree; a config writes inside it "
                                              "(give --out to choose a folder elsewhere)");
}

}  // namespace riembez::experiments
