// libFuzzer harness: the data CSV reader, riembez::io::parse_data_csv.
//
// Input: one byte of options, then the CSV text. The option byte picks the
// space (none: SO(n) read from the row length, or one named spec), the
// format (matrix or quaternion) and whether t0/dt are given.
// Contract: a DataSet that keeps the documented invariants, or an
// InputError (io.hpp: every problem with user input is one). Anything else
// escaping, or a crash, is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "riembez/experiments/io.hpp"
#include "riembez/geometry/manifold.hpp"

namespace {

using namespace riembez;

const std::vector<ManifoldPtr>& spaces() {
  static const std::vector<ManifoldPtr> all = [] {
    std::vector<ManifoldPtr> v{nullptr};  // no --manifold: SO(n) from the row length
    for (const char* spec : {"SO(2)", "SO(3)", "SO(4)", "R^2", "S^2", "SPD(3)", "Gr(4,2)", "H^2"})
      v.push_back(make_manifold(spec));
    return v;
  }();
  return all;
}

void check_invariants(const io::DataSet& d) {
  using fuzz::require;
  require(d.manifold != nullptr, "DataSet without a manifold");
  require(!d.points.empty(), "DataSet without points");
  require(d.points.size() == d.lines.size() && d.points.size() == d.times.size(),
          "points, lines and times differ in length");
  require(std::isfinite(d.t0) && std::isfinite(d.dt) && d.dt > 0, "t0 or dt not finite, or dt <= 0");
  for (std::size_t i = 0; i < d.points.size(); ++i) {
    require(d.points[i].rows() == d.manifold->rows() && d.points[i].cols() == d.manifold->cols(),
            "a point of the wrong shape");
    require(d.points[i].allFinite(), "a non-finite point");
    require(std::isfinite(d.times[i]), "a non-finite time");
    if (i > 0) require(d.times[i] > d.times[i - 1], "times not strictly increasing");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t opt = data[0];
  io::DataReadOptions options;
  options.manifold = spaces()[(opt & 0x0f) % spaces().size()];
  if (opt & 0x10) options.format = io::DataFormat::Quaternion;
  if (opt & 0x20) options.t0 = -2.5;
  if (opt & 0x40) options.dt = 0.25;
  // Small caps, so that a wide line is refused rather than a big matrix built.
  options.max_n = 8;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const io::DataSet d = io::parse_data_csv(text, "fuzz.csv", options);
    check_invariants(d);
  } catch (const InputError&) {
    // the typed refusal of bad input
  } catch (const std::exception& e) {
    fuzz::contract_broken(std::string("parse_data_csv threw a non-InputError: ") + e.what());
  }
  return 0;
}
