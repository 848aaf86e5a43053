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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    exercise(parse_config(text, "/nonexistent-riembez-fuzz/fuzz.yaml"));
  } catch (const InputError&) {
    // the typed refusal of a bad config
  } catch (const std::exception& e) {
    fuzz::contract_broken(std::string("parse_config threw a non-InputError: ") + e.what());
  }
  return 0;
}
