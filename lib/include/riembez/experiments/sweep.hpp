#pragma once
// The sweep engine (DESIGN.md "Sweeps"): runs every (cell, method) of a
// config in parallel and writes, into the output folder DIR,
//
//   table.csv        one tidy row per (cell, method): table_columns()
//   convergence.csv  the iteration traces of iterative methods: convergence_columns()
//   orders.csv       (studies with an h axis) fitted convergence orders: orders_columns()
//   meta.json        resolved config, its hash, git commit, versions, machine,
//                    start/end times (UTC ISO 8601), cell counts
//   cells.csv        the plan: every cell of the config (all shards), in order
//   cells/ID.csv     the rows of one finished cell (ID.conv.csv: its traces)
//
// Determinism: rows are sorted by cell order, then method order, whatever
// --jobs is; every column except the timings construct_s, eval_ns (and
// convergence.csv's elapsed_s) is bit-identical between runs.
//
// Crash safety (kill -9 at any moment): a worker writes a finished cell's
// rows to cells/ID.csv atomically (temporary file, fsync, rename; its traces
// to cells/ID.conv.csv first), so a cell file is either complete or absent.
// table.csv and convergence.csv are assembled from the cell files, also
// atomically, once every cell is done. --resume skips the cells whose file
// exists, so a restarted run ends with every row exactly once.
//
// Refusing to mix results: the ownership marker .riembez-owner, written
// atomically before anything else (the lock, the cells, meta.json), holds
// the config hash and the shard; folders written before it existed are
// recognised by meta.json. Without --resume a folder holding results is an
// error (same hash: "use --resume"; a different hash: a different config);
// with --resume the hash and the shard must match. A folder holding only
// this run's own marker (a run killed in its first milliseconds) is new.
//
// Every problem the user can fix (config, folder, --shard) is an InputError
// (exit 2). A method failing on a cell is not: its row says status=error and
// why, and the sweep goes on.
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "riembez/experiments/config.hpp"

namespace riembez::experiments {

// ------------------------------------------------------------ commands ----

/// `riembez run CONFIG [--out DIR] [--jobs J] [--shard K/M] [--resume] [--smoke] [--overwrite]`.
struct SweepArgs {
  std::string config;     ///< the YAML config
  std::string out;        ///< "" -> the config's output (default results/<name>); with smoke, a new temp folder
  int jobs = 0;           ///< worker threads; 0 -> std::thread::hardware_concurrency()
  std::string shard;      ///< "" (all cells) or "K/M"
  bool resume = false;    ///< finish an interrupted run in DIR
  bool smoke = false;     ///< run the config's smoke grid instead of its grid
  bool overwrite = false; ///< delete DIR's previous riembez results first (only the files riembez writes)
  bool quiet = false;     ///< no progress on stderr
  double max_cells = kDefaultMaxCells;  ///< refuse a grid of more cells (before expanding it)
  std::function<bool()> interrupted;     ///< RunOptions::interrupted
};

struct SweepReport;

/// Runs the sweep as `riembez run` does (the config, --smoke, --shard,
/// --out and its default, the checks before any folder is made) and
/// returns its report (out_dir: where it wrote). Throws as run_sweep_command.
SweepReport run_sweep_from_args(const SweepArgs& args);

/// Runs the sweep and prints its one-line summary (unless quiet); returns
/// the exit code (0: the sweep finished, even if some methods failed on
/// some cells -- those rows say why). Throws InputError for
/// bad input (the CLI maps it to 2) and other exceptions for internal failures.
int run_sweep_command(const SweepArgs& args);

/// `riembez merge OUT DIR...`.
struct MergeArgs {
  std::string out;
  std::vector<std::string> dirs;
  bool quiet = false;
};

/// Merges finished shard folders (same config hash, together every cell of
/// the plan exactly once) into OUT: table.csv, convergence.csv, orders.csv,
/// cells.csv, meta.json. Returns 0; throws InputError on any mismatch.
int merge_command(const MergeArgs& args);

// -------------------------------------------------------------- library ---

enum class ProgressMode { Auto, Plain, Off };  ///< Auto: a bar if stderr is a terminal, else plain lines

struct RunOptions {
  std::string out_dir;
  int jobs = 0;
  int shard_index = 1;  ///< K of K/M
  int shard_count = 1;  ///< M of K/M
  bool resume = false;
  bool overwrite = false;
  ProgressMode progress = ProgressMode::Auto;
  /// For tests of interruption: run at most this many cells, then stop
  /// without assembling the tables (as if killed). -1: no limit.
  int max_cells = -1;
  /// A config with more cells is refused before its grid is expanded.
  double cell_cap = kDefaultMaxCells;
  /// Asked every 100 ms, on the thread that called run_sweep, while cells
  /// run; true interrupts the sweep: the cells being computed stop at their
  /// next interruption point (core/interrupt.hpp) and are not written, no
  /// new cell starts, meta.json says "interrupted", and run_sweep throws
  /// Interrupted. The folder is then what a killed run leaves, and --resume
  /// finishes it. Empty: never interrupted.
  std::function<bool()> interrupted;
};

struct SweepReport {
  std::string out_dir;
  int cells_total = 0;    ///< cells of this shard
  int cells_done = 0;     ///< finished, now or before (--resume)
  int cells_failed = 0;   ///< with at least one row whose status is not "ok"
  int cells_run = 0;      ///< computed by this call
  int cells_skipped = 0;  ///< found already finished (--resume)
  int rows = 0;
  int rows_failed = 0;
  bool complete = false;  ///< every cell done and the tables assembled
  double wall_s = 0.0;
};

SweepReport run_sweep(const SweepConfig& config, const RunOptions& options);

/// "K/M" -> (K, M); throws InputError("--shard", ...) unless 1 <= K <= M.
std::pair<int, int> parse_shard(const std::string& text);

// ------------------------------------------------------------- formats ----

/// table.csv: config, study, cell, generator, manifold, n, N, sigma, h, seed,
/// data_diameter (max_{i<j} d(R_i, R_j) of the cell's data), method, status,
/// then metric_columns() in order, then error, notes (the Solution's notes
/// joined by "; "), iterations and returned_start (from Solution::extra,
/// empty for methods that do not report them). Numbers with 17
/// significant digits; an empty field where a value does not apply.
const std::vector<std::string>& table_columns();
/// convergence.csv: config, study, cell, method, iteration, cost,
/// gradient_norm, step_norm, elapsed_s.
const std::vector<std::string>& convergence_columns();
/// orders.csv: config, study, manifold, n, N (empty when N = span / h varies
/// with h), sigma, method, order, points, h_min, h_max, err_h_min.
const std::vector<std::string>& orders_columns();

/// One CSV field, quoted (RFC 4180) when it holds a comma, a quote, a line
/// break or surrounding spaces.
std::string csv_field(const std::string& value);
/// Fields joined by commas, ending in "\n".
std::string csv_line(const std::vector<std::string>& fields);
/// RFC 4180 records (quoted fields may hold commas, "" and line breaks; \r\n
/// accepted). Throws InputError naming `source` and the line of an
/// unterminated quote or stray character after a closing quote.
std::vector<std::vector<std::string>> parse_csv(const std::string& text, const std::string& source);

/// Least-squares slope of log(err) against log(h) (the observed order of
/// convergence) over the pairs with h > 0 and finite err > 0; nullopt with
/// fewer than two such pairs. `used` receives their number.
std::optional<double> fit_order(const std::vector<double>& h, const std::vector<double>& err, int* used = nullptr);

}  // namespace riembez::experiments
