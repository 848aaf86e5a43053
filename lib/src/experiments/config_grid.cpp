// Grid expansion of a sweep config: the resolved config as canonical JSON,
// its hash, the cells (with their stable ids), the cell cap and the shards.
// Parsing and validation are in config.cpp.
#include "riembez/experiments/config.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "riembez/core/error.hpp"
#include "riembez/experiments/io.hpp"

namespace riembez::experiments {
namespace {

using Json = nlohmann::json;

Json grid_json(const GridSpec& g) {
  Json j = Json::object();
  if (!g.n.empty()) j["n"] = g.n;
  if (!g.N.empty()) j["N"] = g.N;
  if (!g.sigma.empty()) j["sigma"] = g.sigma;
  if (!g.h.empty()) j["h"] = g.h;
  if (!g.seeds.empty()) j["seeds"] = g.seeds;
  return j;
}

Json generator_json(const GeneratorSpec& g) {
  Json j = Json::object();
  j["kind"] = to_string(g.kind);
  switch (g.kind) {
    case GeneratorKind::RandomWalk:
      j["random_start"] = g.random_start;
      // Only when given: the ids and hashes of every existing config stay.
      if (g.spacing != TimeSpacing::Uniform) {
        static const char* names[] = {"uniform", "jitter", "gaps", "geometric"};
        j["times"] = {{"spacing", names[static_cast<int>(g.spacing)]}, {"amount", g.spacing_amount}};
      }
      break;
    case GeneratorKind::Smooth:
      j["speed"] = g.speed;
      j["bend"] = g.bend;
      j["span"] = g.span ? Json(*g.span) : Json(nullptr);
      break;
    case GeneratorKind::File:
      // The path as written (not as resolved: the hash must not depend on
      // where the repository is checked out) and the content's hash.
      j["path"] = g.file;
      j["file_hash"] = g.file_hash;
      j["format"] = g.format == io::DataFormat::Matrix ? "matrix" : "quat";
      j["t0"] = g.t0 ? Json(*g.t0) : Json(nullptr);
      j["dt"] = g.dt ? Json(*g.dt) : Json(nullptr);
      break;
    case GeneratorKind::PaperFig1: break;
  }
  return j;
}

Json config_json(const SweepConfig& c, bool for_hash) {
  Json j = Json::object();
  j["name"] = c.name;
  if (!for_hash) {
    j["description"] = c.description;
    j["output"] = c.output;
  }
  if (c.specs.empty()) {
    j["manifold"] = c.family;
  } else {
    j["manifold"] = c.specs;
  }
  j["smoke"] = c.smoke;
  Json methods = Json::array();
  for (const MethodSpec& m : c.methods) {
    Json o = Json::object();
    for (const auto& [k, v] : m.options.values()) o[k] = v;
    methods.push_back({{"label", m.label}, {"name", m.name}, {"options", o}});
  }
  j["methods"] = methods;
  Json studies = Json::array();
  for (const StudySpec& s : c.studies) {
    Json js = {{"name", s.name}, {"generator", generator_json(s.generator)}, {"grid", grid_json(s.grid)}};
    // Only a study's own manifold is written: a config without one keeps
    // the resolved JSON (and the hash) it had before studies could name one.
    if (s.own_manifold) js["manifold"] = s.specs.empty() ? Json(s.family) : Json(s.specs);
    // The smoke grid does not change the results of a full run (and a smoke
    // run's grid IS its smoke grid), so it is not hashed.
    if (!for_hash) js["smoke_grid"] = grid_json(s.smoke);
    studies.push_back(js);
  }
  j["studies"] = studies;
  j["metrics"] = c.metrics;
  j["metric_options"] = {{"eval_samples", c.metric_options.eval_samples},
                         {"truth_per_piece", c.metric_options.truth_per_piece},
                         {"msa_rel_tol", c.metric_options.msa_rel_tol}};
  return j;
}

std::string cell_key(const SweepConfig& c, const StudySpec& s, const Cell& cell) {
  // Every input that determines the cell's data, and nothing else.
  std::ostringstream os;
  os << "study=" << s.name << ";generator=" << generator_json(s.generator).dump() << ";manifold=" << cell.manifold
     << ";N=" << cell.N;
  if (cell.sigma) os << ";sigma=" << io::format_double(*cell.sigma);
  if (cell.h) os << ";h=" << io::format_double(*cell.h);
  if (cell.seed) os << ";seed=" << *cell.seed;
  (void)c;
  return os.str();
}

}  // namespace

std::string fnv1a64_hex(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string resolved_config_json(const SweepConfig& config, bool pretty) {
  return config_json(config, false).dump(pretty ? 2 : -1);
}

std::string config_hash(const SweepConfig& config) {
  return "fnv1a64:" + fnv1a64_hex(config_json(config, true).dump());
}

namespace {
/// "SO" and 3 -> "SO(3)", "S" and 2 -> "S^2".
std::string spec_of_family(const std::string& family, int n) {
  const std::string s = std::to_string(n);
  return family == "SO" || family == "SPD" ? family + "(" + s + ")" : family + "^" + s;
}
}  // namespace

std::string SweepConfig::family_spec(int n) const { return spec_of_family(family, n); }
std::string StudySpec::family_spec(int n) const { return spec_of_family(family, n); }

namespace {
/// The first size of a canonical spec: the n column of the tables.
int first_size(const std::string& spec) {
  const std::size_t i = spec.find_first_of("0123456789");
  return i == std::string::npos ? 0 : std::stoi(spec.substr(i));
}
}  // namespace

std::vector<Cell> expand_grid(const SweepConfig& config) {
  std::vector<Cell> cells;
  for (std::size_t si = 0; si < config.studies.size(); ++si) {
    const StudySpec& s = config.studies[si];
    auto manifold_name = [&](int n) { return s.family_spec(n); };
    // The study's manifold axis as (n column, spec): the family sized by the
    // grid's n, or the listed specs (which have no n axis).
    auto spaces = [&](const GridSpec& g) {
      std::vector<std::pair<int, std::string>> axis;
      if (s.specs.empty())
        for (int n : g.n) axis.emplace_back(n, manifold_name(n));
      else
        for (const std::string& spec : s.specs) axis.emplace_back(first_size(spec), spec);
      return axis;
    };
    auto push = [&](Cell c) {
      c.index = static_cast<int>(cells.size());
      c.study = static_cast<int>(si);
      c.id = fnv1a64_hex(cell_key(config, s, c));
      cells.push_back(std::move(c));
    };
    const GridSpec& g = s.grid;
    switch (s.generator.kind) {
      case GeneratorKind::PaperFig1: {
        Cell c;
        c.n = 3;
        c.N = 3;
        c.manifold = "SO(3)";
        push(c);
        break;
      }
      case GeneratorKind::File: {
        Cell c;
        c.N = s.generator.data->N();
        if (s.specs.empty()) {  // SO(n), n from the rows
          c.n = s.generator.data->n;
          c.manifold = manifold_name(c.n);
        } else {
          c.manifold = s.specs[0];
          c.n = first_size(c.manifold);
        }
        push(c);
        break;
      }
      case GeneratorKind::RandomWalk:
        for (const auto& [n, spec] : spaces(g))
          for (int N : g.N)
            for (double sigma : g.sigma)
              for (std::uint64_t seed : g.seeds) {
                Cell c;
                c.n = n;
                c.N = N;
                c.manifold = spec;
                c.sigma = sigma;
                c.seed = seed;
                push(c);
              }
        break;
      case GeneratorKind::Smooth: {
        const std::vector<int> Ns = s.generator.span ? std::vector<int>{0} : g.N;
        for (const auto& [n, spec] : spaces(g))
          for (int N : Ns)
            for (double h : g.h)
              for (std::uint64_t seed : g.seeds) {
                Cell c;
                c.n = n;
                c.N = s.generator.span ? static_cast<int>(std::lround(*s.generator.span / h)) : N;
                c.manifold = spec;
                c.h = h;
                c.seed = seed;
                push(c);
              }
        break;
      }
    }
  }
  return cells;
}

double count_cells(const SweepConfig& config) {
  double total = 0.0;
  for (const StudySpec& s : config.studies) {
    const GridSpec& g = s.grid;
    const auto size = [](const auto& v) { return static_cast<double>(v.size()); };
    // The manifold axis: the family's n values, or the listed specs (no n axis).
    const double spaces = s.specs.empty() ? size(g.n) : size(s.specs);
    switch (s.generator.kind) {
      case GeneratorKind::PaperFig1:
      case GeneratorKind::File: total += 1.0; break;
      case GeneratorKind::RandomWalk: total += spaces * size(g.N) * size(g.sigma) * size(g.seeds); break;
      case GeneratorKind::Smooth:
        total += spaces * (s.generator.span ? 1.0 : size(g.N)) * size(g.h) * size(g.seeds);
        break;
    }
  }
  return total;
}

void check_cell_count(const SweepConfig& config, double cap) {
  const double total = count_cells(config);
  if (total <= cap) return;
  // Name the study with the most cells: that is the grid to shrink.
  std::string where = config.source;
  double most = -1.0;
  for (const StudySpec& s : config.studies) {
    SweepConfig one = config;
    one.studies = {s};
    const double k = count_cells(one);
    if (k > most) {
      most = k;
      where = s.grid_where;
    }
  }
  std::ostringstream os;
  os << (config.smoke ? "the smoke grid" : "the grid") << " has " << io::format_double(total)
     << " cells, more than the cap of " << io::format_double(cap) << " (riembez run --max-cells raises it)";
  throw InputError(where, os.str());
}

std::vector<Cell> shard_cells(const std::vector<Cell>& cells, int K, int M) {
  if (M < 1 || K < 1 || K > M)
    throw InputError("--shard", "expected K/M with 1 <= K <= M, got " + std::to_string(K) + "/" + std::to_string(M));
  std::vector<Cell> out;
  for (const Cell& c : cells)
    if (c.index % M == K - 1) out.push_back(c);
  return out;
}

}  // namespace riembez::experiments
