// libFuzzer harness: the YAML config loader, riembez::experiments::parse_config,
// and what the runner does next with a parsed config (the smoke variant, the
// resolved JSON and its hash, the grid expansion when it is small).
//
// Contract (config.hpp): a config, or an InputError. A yaml-cpp exception,
// any other exception, or a crash is a finding. `source` is in a folder that
// does not exist, so relative `base:` and data files are refused as missing.
#include <cstddef>
#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

#include <vector>

#include "fuzz_support.hpp"
#include "riembez/experiments/config.hpp"

namespace {

using namespace riembez;
using namespace riembez::experiments;

/// The number of cells a grid expands to, saturated at `cap` + 1.
std::size_t cell_bound(const SweepConfig& c, std::size_t cap) {
  std::size_t total = 0;
  for (const StudySpec& s : c.studies) {
    std::size_t p = std::max<std::size_t>(1, s.specs.size());
    for (std::size_t axis : {s.grid.n.size(), s.grid.N.size(), s.grid.sigma.size(), s.grid.h.size(),
                             s.grid.seeds.size()}) {
      p *= std::max<std::size_t>(1, axis);
      if (p > cap) return cap + 1;
    }
    total += p;
    if (total > cap) return cap + 1;
  }
  return total;
}

void exercise(const SweepConfig& c) {
  (void)resolved_config_json(c);
  (void)config_hash(c);
  const SweepConfig smoke = smoke_variant(c);
  (void)config_hash(smoke);
  // Expanding is linear in the cells; keep each input well under 1 s.
  if (cell_bound(c, 2000) <= 2000) {
    const std::vector<Cell> cells = expand_grid(c);
    for (std::size_t i = 0; i < cells.size(); ++i)
      fuzz::require(cells[i].index == static_cast<int>(i), "cell indices not 0..k-1 in order");
    const std::vector<Cell> shard = shard_cells(cells, 1, 2);
    fuzz::require(shard.size() == (cells.size() + 1) / 2, "shard 1/2 does not hold every other cell");
  }
}

/// Whether text is valid UTF-8 (no overlong forms or surrogates checked:
/// enough to tell Latin-1 and random bytes from UTF-8).
bool valid_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (len == 0 || i + len > s.size()) return false;
    for (std::size_t k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return false;
    i += len;
  }
  return true;
}

/// Whether the YAML document refers to itself through an alias (a node that
/// contains itself). Walks the tree depth-first with the path of ancestors;
/// gives up (false) after `budget` nodes, so that an alias bomb still reaches
/// the library.
bool has_alias_cycle(const YAML::Node& node, std::vector<YAML::Node>& path, long& budget) {
  if (--budget < 0) return false;
  for (const YAML::Node& ancestor : path)
    if (ancestor.is(node)) return true;
  if (!node.IsMap() && !node.IsSequence()) return false;
  path.push_back(node);
  bool cycle = false;
  for (auto it = node.begin(); it != node.end() && !cycle; ++it) {
    if (node.IsMap())
      cycle = has_alias_cycle(it->first, path, budget) || has_alias_cycle(it->second, path, budget);
    else
      cycle = has_alias_cycle(*it, path, budget);
  }
  path.pop_back();
  return cycle;
}

bool self_referential(const std::string& text) {
  try {
    std::vector<YAML::Node> path;
    long budget = 100000;
    return has_alias_cycle(YAML::Load(text), path, budget);
  } catch (const std::exception&) {
    return false;  // not YAML: the library's own message
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Known finding, reported and held by the disabled test
  // FuzzRegressions.DISABLED_ConfigWithInvalidUtf8IsAnInputError: a config
  // that is not UTF-8 parses, and its resolved JSON then throws nlohmann's
  // type_error (an internal failure of `riembez run`). Skipped here so that
  // the fuzzer explores the rest; remove this line once config.cpp refuses it.
  if (!valid_utf8(text)) return 0;
  // Known finding, reported and held by the disabled test
  // FuzzRegressions.DISABLED_ConfigWithSelfReferentialAliasIsAnInputError: a
  // node that contains itself through an alias (`grid: &g {self: *g}`)
  // recurses without end in config.cpp's tree builder (stack overflow,
  // a segfault of `riembez run`). Skipped here for the same reason.
  if (self_referential(text)) return 0;
  try {
    exercise(parse_config(text, "/nonexistent-riembez-fuzz/fuzz.yaml"));
  } catch (const InputError&) {
    // the typed refusal of a bad config
  } catch (const std::exception& e) {
    fuzz::contract_broken(std::string("parse_config threw a non-InputError: ") + e.what());
  }
  return 0;
}
