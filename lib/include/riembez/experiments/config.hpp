#pragma once
// Sweep configs (DESIGN.md "Sweeps"): the YAML schema, its parsing and
// validation, and the expansion of a config's grid into cells. The schema is
// documented, with an example, in configs/README.md; this header is its
// reference.
//
// Every mistake in a config is an InputError whose where() is "FILE:LINE"
// (1-based, of the offending key or value, in the file it was written in --
// a value inherited from a `base:` file is reported in the base file) and
// whose problem() names the key path ("grid.N", "methods[2].options") and
// says what is wrong, so that the CLI prints "FILE:LINE: grid.N: ..." and
// exits with 2. Unknown keys, wrong types, impossible values, unknown
// methods (the message lists the known ones) and unknown generators are all
// such errors. yaml-cpp types never appear in this header (yaml-cpp is a
// private dependency of the library).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "riembez/experiments/generators.hpp"
#include "riembez/experiments/io.hpp"
#include "riembez/methods/method.hpp"
#include "riembez/metrics/metrics.hpp"

namespace riembez::experiments {

enum class GeneratorKind { RandomWalk, Smooth, File, PaperFig1 };
/// "random-walk", "smooth", "file", "paper-fig1" (the names used in configs).
std::string to_string(GeneratorKind kind);

/// The data generator of a study and its parameters (DESIGN.md "Data generators").
struct GeneratorSpec {
  GeneratorKind kind = GeneratorKind::RandomWalk;
  bool random_start = false;   ///< random-walk: R_0 Haar-random instead of I
  /// random-walk: `times: {spacing: uniform | jitter | gaps | geometric,
  /// amount: a}` (spaced_times); uniform (knots 0, 1, ..., N) by default.
  TimeSpacing spacing = TimeSpacing::Uniform;
  double spacing_amount = 0.0;
  double speed = 1.0;          ///< smooth: |A|_F
  double bend = 1.0;           ///< smooth: |B|_F
  /// smooth: the sampled interval [0, span]; then N = span / h is derived
  /// (must come out an integer) and grid.N must not be given. This is what a
  /// convergence study wants: the same curve, sampled ever more finely.
  std::optional<double> span;
  std::string file;            ///< file: the path as written in the config
  std::string file_path;       ///< file: resolved against the config's folder
  io::DataFormat format = io::DataFormat::Matrix;
  std::optional<double> t0, dt;
  /// file: the data, read and validated when the config is loaded (so a bad
  /// data file is a config error) and its FNV-1a 64 hash (part of the cell
  /// ids and of the config hash: changed data never mixes with old results).
  std::shared_ptr<const io::DataSet> data;
  std::string file_hash;
};

/// The axes of a grid. An axis that does not apply to the generator is empty.
struct GridSpec {
  std::vector<int> n;                  ///< group size: SO(n) or R^n
  std::vector<int> N;                  ///< number of points minus one
  std::vector<double> sigma;           ///< random-walk step
  std::vector<double> h;               ///< smooth sampling step
  std::vector<std::uint64_t> seeds;
};

/// One generator and its grid. A config has one study (the short form:
/// top-level `generator`, `grid`, `smoke`) or several (`studies:`); the
/// table's `study` column tells them apart.
struct StudySpec {
  std::string name;  ///< "main" in the short form
  /// The study's manifold axis, as SweepConfig's `family` and `specs`: the
  /// config's, unless the study gives its own `manifold:` (own_manifold), so
  /// that one config can compare spaces whose grids differ (the h range
  /// that a space's metrics can afford).
  std::string family = "SO";
  std::vector<std::string> specs;
  bool own_manifold = false;
  /// The spec of family sized n ("SO(3)", "S^2").
  std::string family_spec(int n) const;
  GeneratorSpec generator;
  GridSpec grid;
  GridSpec smoke;    ///< the grid with the `smoke:` overrides applied
  std::string grid_where, smoke_where;  ///< FILE:LINE of the grid and of the smoke grid (for messages)
};

/// A method of the sweep: the registry name, the label used in the table's
/// `method` column (default: the name; distinct labels let one method run
/// with several option sets), and its options.
struct MethodSpec {
  std::string label;
  std::string name;
  Options options;
  /// `ends:` (Default when absent) and, for clamped ends, `end_velocities:`
  /// as --end-velocities takes them (a list of numbers or one comma text;
  /// their count is checked against each cell's space).
  EndKind ends = EndKind::Default;
  std::string end_velocities;
};

/// The metric columns of table.csv, in their fixed order (DESIGN.md "Metrics").
/// moved_dist_max: max over the moved data points of d(original, moved).
const std::vector<std::string>& metric_columns();

struct SweepConfig {
  std::string name;         ///< [A-Za-z0-9._-]+; the table's `config` column
  std::string description;
  std::string source;       ///< the config file
  std::vector<std::string> files;  ///< the config file, then its bases
  /// `manifold:` either a family sized by the grid's n axis ("SO", "R",
  /// "S", "SPD", "H": SO(n), R^n, S^n, SPD(n), H^n), or one spec or a list
  /// of specs ("S^2", "Gr(4,2)", ...), each a value of the manifold axis
  /// (then the grid has no n axis, and `specs` holds them, canonical).
  /// The default of every study; a study's own `manifold:` replaces it for
  /// that study (StudySpec::family, specs).
  std::string family = "SO";
  std::vector<std::string> specs;
  /// The spec of family sized n ("SO(3)", "S^2").
  std::string family_spec(int n) const;
  std::vector<MethodSpec> methods;
  std::vector<StudySpec> studies;
  /// The metrics to report (default: all), in metric_columns() order; the
  /// others' columns stay empty (the column set never changes).
  std::vector<std::string> metrics;
  MetricOptions metric_options;
  std::string output;       ///< as written; "" -> results/<name>
  std::string output_where; ///< FILE:LINE of `output:` (for messages)
  bool smoke = false;       ///< the grids are the smoke grids (smoke_variant)

  bool wants(const std::string& metric) const;
  /// The output folder: `output`, or results/<name> (relative to the
  /// current directory, like every path given on the command line).
  std::string default_output() const;
};

/// Reads, merges (`base:`), parses and validates a config. Throws InputError.
SweepConfig load_config(const std::string& path);
/// The same from text; `source` names it in messages and is the folder
/// against which `base:` and generator files are resolved.
SweepConfig parse_config(const std::string& text, const std::string& source);

/// The config with every study's grid replaced by its smoke grid.
SweepConfig smoke_variant(const SweepConfig& config);

/// The resolved config as canonical JSON (keys sorted, ranges expanded,
/// defaults filled, bases merged; no comments). Two configs with the same
/// resolved JSON describe the same sweep.
std::string resolved_config_json(const SweepConfig& config, bool pretty = false);
/// "fnv1a64:<16 hex>" of resolved_config_json without `description` and
/// `output` (neither changes a result). Stable across machines and runs.
std::string config_hash(const SweepConfig& config);

/// FNV-1a 64 of bytes, as 16 lower-case hex digits.
std::string fnv1a64_hex(const std::string& bytes);

/// One point of the grid: the data a set of methods is run on.
struct Cell {
  int index = 0;      ///< position in the expansion (studies, then n, N, sigma, h, seed)
  std::string id;     ///< stable id (see expand_grid)
  int study = 0;      ///< index into SweepConfig::studies
  std::string manifold;  ///< "SO(3)", "R^2"
  int n = 0;
  int N = 0;
  std::optional<double> sigma, h;
  std::optional<std::uint64_t> seed;
};

/// The cells of the config in their deterministic order: studies in order,
/// then n, N, sigma, h, seeds (the last varies fastest). A cell's id is the
/// FNV-1a 64 hash (16 hex digits) of its study, generator parameters and grid
/// values -- not of its index -- so it survives adding a method, a grid value
/// or a study, and the same data always has the same id.
std::vector<Cell> expand_grid(const SweepConfig& config);

/// The default cap on the cells of one run (`riembez run --max-cells`):
/// beyond it a typo in a range would fill the disk or the memory.
constexpr double kDefaultMaxCells = 1e6;

/// The number of cells expand_grid would give (as a double: the product of
/// the axes may exceed any integer type).
double count_cells(const SweepConfig& config);

/// Throws InputError at the grid's FILE:LINE when the config has more than
/// `cap` cells; checked before the grid is expanded.
void check_cell_count(const SweepConfig& config, double cap);

/// Throws InputError at the FILE:LINE of `output:` when it is absolute or
/// leaves the current directory ("../x", "a/../../x"): a config from
/// elsewhere must not choose where files are written outside the working
/// tree. The caller skips the check when --out names the folder.
void check_output_path(const SweepConfig& config);

/// The cells of shard K of M (1 <= K <= M): those with index % M == K - 1.
std::vector<Cell> shard_cells(const std::vector<Cell>& cells, int K, int M);

}  // namespace riembez::experiments
