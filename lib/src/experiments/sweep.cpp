// The sweep engine: cells in parallel, crash-safe cell files, table
// assembly, resume, shards, merge, progress. The file layout and the
// guarantees are documented in sweep.hpp; the results folder (ownership,
// lock, resume decision), the CSV codec and the provenance are their own
// files (results_folder, csv_codec, provenance).
#include "riembez/experiments/sweep.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "riembez/core/error.hpp"
#include "riembez/core/interrupt.hpp"
#include "riembez/experiments/generators.hpp"
#include "riembez/experiments/io.hpp"
#include "csv_codec.hpp"
#include "provenance.hpp"
#include "results_folder.hpp"
#include "riembez/metrics/metrics.hpp"

namespace riembez::experiments {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;
using namespace detail;  // the folder, CSV and provenance helpers this engine uses

std::string num(double x) { return io::format_double(x); }

// --------------------------------------------------------- the cells ------

struct CellOutput {
  Rows rows;
  Rows trace;
  bool failed = false;
};

ManifoldPtr manifold_of(const SweepConfig&, const Cell& cell) { return make_manifold(cell.manifold); }

GeneratedData generate(const SweepConfig& config, const Cell& cell, const Manifold& M) {
  const GeneratorSpec& g = config.studies[static_cast<std::size_t>(cell.study)].generator;
  switch (g.kind) {
    case GeneratorKind::RandomWalk: {
      GeneratedData d = generate_random_walk(M, cell.N, *cell.sigma, *cell.seed, g.random_start);
      if (g.spacing != TimeSpacing::Uniform) d.times = spaced_times(g.spacing, g.spacing_amount, cell.N, *cell.seed);
      return d;
    }
    case GeneratorKind::Smooth: return generate_smooth(M, cell.N, *cell.h, *cell.seed, g.speed, g.bend);
    case GeneratorKind::PaperFig1: return generate_paper_fig1();
    case GeneratorKind::File: {
      GeneratedData d;
      d.points = g.data->points;
      d.t0 = g.data->t0;
      d.dt = g.data->dt;
      if (!g.data->uniform_times) d.times = g.data->times;
      return d;
    }
  }
  throw Error("unknown generator");
}

std::vector<std::string> grid_fields(const SweepConfig& config, const Cell& cell) {
  const StudySpec& s = config.studies[static_cast<std::size_t>(cell.study)];
  return {config.name,
          s.name,
          cell.id,
          to_string(s.generator.kind),
          cell.manifold,
          std::to_string(cell.n),
          std::to_string(cell.N),
          cell.sigma ? num(*cell.sigma) : "",
          cell.h ? num(*cell.h) : "",
          cell.seed ? std::to_string(*cell.seed) : ""};
}

/// A row counts as failed unless its method succeeded ("ok") or does not run
/// on the cell's manifold at all ("unsupported").
bool status_failed(const std::string& status) { return status != "ok" && status != "unsupported"; }

/// "CutLocusError: ..." -- the kind of failure, then its message.
std::string describe(const std::exception& e) {
  if (dynamic_cast<const CutLocusError*>(&e)) return std::string("CutLocusError: ") + e.what();
  if (dynamic_cast<const MethodError*>(&e)) return std::string("MethodError: ") + e.what();
  if (dynamic_cast<const InvalidPointError*>(&e)) return std::string("InvalidPointError: ") + e.what();
  if (dynamic_cast<const Error*>(&e)) return std::string("Error: ") + e.what();
  return std::string("exception: ") + e.what();
}

/// Runs every method of the config on one cell. A method's failure becomes
/// its row's status/error; an InputError (a malformed method option: wrong
/// for every cell) is rethrown, naming the method, to stop the sweep.
CellOutput compute_cell(const SweepConfig& config, const Cell& cell) {
  CellOutput out;
  const std::vector<std::string> grid = grid_fields(config, cell);
  const std::vector<std::string>& metrics = metric_columns();

  InterpolationProblem problem;
  GeneratedData data;
  std::string data_error;
  try {
    problem.manifold = manifold_of(config, cell);
    data = generate(config, cell, *problem.manifold);
    problem.points = data.points;
    problem.t0 = data.t0;
    problem.dt = data.dt;
    problem.times = data.times;
  } catch (const std::exception& e) {
    data_error = "generator: " + describe(e);
  }
  // data_diameter = max_{i<j} d(R_i, R_j): with the path length N sigma it
  // shows when a walk has wrapped past the cut locus, where Theorem 1's
  // "sufficiently close" hypothesis (every point mapped into every tangent
  // space, Algorithm 1) no longer holds.
  std::string diameter;
  if (data_error.empty()) {
    try {
      double d = 0.0;
      for (std::size_t i = 0; i < problem.points.size(); ++i)
        for (std::size_t j = i + 1; j < problem.points.size(); ++j)
          d = std::max(d, problem.manifold->distance(problem.points[i], problem.points[j]));
      diameter = num(d);
    } catch (const std::exception&) {
      // a pair exactly on the cut locus: the distance is still pi, but
      // leave the field empty rather than guess
    }
  }

  struct Result {
    std::string status = "ok", error;
    std::map<std::string, double> values;
    // What the method says about its own run (empty where it says nothing).
    std::string notes, iterations, returned_start;
  };
  std::vector<Result> results;
  for (const MethodSpec& spec : config.methods) {
    interruption_point();
    Result r;
    const Method& method = MethodRegistry::builtin().get(spec.name);
    if (!data_error.empty()) {
      r.status = "error";
      r.error = data_error;
      results.push_back(r);
      continue;
    }
    // A method that does not run on this manifold at all (shoemake on SO(4))
    // is "unsupported": a row that says so, not a failure of the method.
    try {
      method.check_manifold(*problem.manifold);
    } catch (const std::exception& e) {
      r.status = "unsupported";
      r.error = describe(e);
      results.push_back(r);
      continue;
    }
    try {
      problem.options = spec.options;
      problem.ends = EndConditions{};
      problem.ends.kind = spec.ends;
      if (spec.ends == EndKind::Clamped) io::parse_end_velocities(spec.end_velocities, *problem.manifold, problem.ends);
      Solution sol = method.solve(problem);
      if (!sol.curve) throw Error(spec.name + " returned no curve");
      r.values = compute_metrics(*sol.curve, problem, config.metric_options, data.truth ? &data.truth : nullptr);
      r.values["construct_s"] = sol.construct_s;
      if (!sol.moved_points.empty()) {
        double d = 0.0;
        for (const MovedPoint& m : sol.moved_points) d = std::max(d, problem.manifold->distance(m.original, m.moved));
        r.values["moved_dist_max"] = d;
      }
      r.status = sol.status;
      for (const std::string& note : sol.notes) r.notes += (r.notes.empty() ? "" : "; ") + note;
      if (const auto it = sol.extra.find("iterations"); it != sol.extra.end()) r.iterations = num(it->second);
      if (const auto it = sol.extra.find("returned_start"); it != sol.extra.end()) r.returned_start = num(it->second);
      for (const IterationRecord& it : sol.trace)
        out.trace.push_back({config.name, grid[1], cell.id, spec.label, std::to_string(it.iteration), num(it.cost),
                             num(it.gradient_norm), num(it.step_norm), num(it.elapsed_s)});
    } catch (const Interrupted&) {
      throw;  // not the method's failure: the cell is left unwritten
    } catch (const InputError& e) {
      throw InputError(config.source, "methods: " + spec.label + ": " + e.what());
    } catch (const std::exception& e) {
      r = Result{};
      r.status = "error";
      r.error = describe(e);
    }
    results.push_back(std::move(r));
  }

  // msa_ratio (DESIGN.md "Metrics"): msa / msa of riemannian-cubic on the
  // same data, when that method is in the sweep and succeeded here.
  std::optional<double> reference_msa;
  for (std::size_t k = 0; k < config.methods.size(); ++k)
    if (config.methods[k].name == "riemannian-cubic" && results[k].status == "ok" && results[k].values.count("msa")) {
      reference_msa = results[k].values.at("msa");
      break;
    }

  for (std::size_t k = 0; k < config.methods.size(); ++k) {
    Result& r = results[k];
    if (reference_msa && r.values.count("msa") && *reference_msa > 0.0)
      r.values["msa_ratio"] = r.values.at("msa") / *reference_msa;
    std::vector<std::string> row = grid;
    row.push_back(diameter);
    row.push_back(config.methods[k].label);
    row.push_back(r.status);
    for (const std::string& m : metrics) {
      auto it = r.values.find(m);
      row.push_back(it != r.values.end() && config.wants(m) ? num(it->second) : "");
    }
    row.push_back(r.error);
    row.push_back(r.notes);
    row.push_back(r.iterations);
    row.push_back(r.returned_start);
    if (status_failed(r.status)) out.failed = true;
    out.rows.push_back(std::move(row));
  }
  return out;
}

/// Writes a finished cell: traces first, then the rows. The rows file is the
/// cell's "done" mark, so a cell killed between the two is simply rerun (and
/// its traces rewritten).
void write_cell(const std::string& dir, const Cell& cell, const CellOutput& out) {
  const std::string tf = trace_file(dir, cell.id);
  if (!out.trace.empty()) {
    io::write_file_atomic(tf, csv_text(convergence_columns(), out.trace));
  } else if (exists(tf)) {
    std::error_code ec;
    fs::remove(tf, ec);
  }
  io::write_file_atomic(cell_file(dir, cell.id), csv_text(table_columns(), out.rows));
}

// ---------------------------------------------------------- the plan ------

const std::vector<std::string>& plan_columns() {
  static const std::vector<std::string> v = {"index", "cell",  "study", "generator", "manifold",
                                             "n",     "N",     "sigma", "h",         "seed"};
  return v;
}

std::string plan_csv(const SweepConfig& config, const std::vector<Cell>& cells) {
  Rows rows;
  for (const Cell& c : cells) {
    std::vector<std::string> g = grid_fields(config, c);
    rows.push_back({std::to_string(c.index), c.id, g[1], g[3], g[4], g[5], g[6], g[7], g[8], g[9]});
  }
  return csv_text(plan_columns(), rows);
}

// -------------------------------------------------------------- orders ----

/// orders.csv from the table rows: per (study, manifold, n, N unless N = span
/// / h, sigma, method), the slope of log(mean over seeds of truth_err_max)
/// against log(h), and the same of truth_err_interior (order_interior: away
/// from the ends). Rows that failed, or have no truth error, are left out.
Rows compute_orders(const Rows& table, const std::set<std::string>& span_studies) {
  const auto& H = table_columns();
  const std::size_t c_config = column(H, "config"), c_study = column(H, "study"), c_man = column(H, "manifold"),
                    c_n = column(H, "n"), c_N = column(H, "N"), c_sigma = column(H, "sigma"), c_h = column(H, "h"),
                    c_method = column(H, "method"), c_status = column(H, "status"),
                    c_err = column(H, "truth_err_max"), c_err_in = column(H, "truth_err_interior");
  std::vector<std::vector<std::string>> keys;
  // Per h: the truth errors over the whole span, and in the middle half.
  std::map<std::vector<std::string>, std::map<double, std::array<std::vector<double>, 2>>> groups;
  for (const auto& r : table) {
    if (r[c_h].empty()) continue;
    const bool span = span_studies.count(r[c_study]) > 0;
    std::vector<std::string> key = {r[c_config], r[c_study], r[c_man], r[c_n], span ? "" : r[c_N], r[c_sigma],
                                    r[c_method]};
    if (!groups.count(key)) keys.push_back(key);
    auto& by_h = groups[key];
    const double h = *io::parse_number(r[c_h]);
    by_h[h];  // every h appears, even if all its rows failed
    if (r[c_status] == "ok") {
      for (int w = 0; w < 2; ++w) {
        const std::string& cell = r[w == 0 ? c_err : c_err_in];
        if (cell.empty()) continue;
        const std::optional<double> e = io::parse_number(cell);
        if (e) by_h[h][static_cast<std::size_t>(w)].push_back(*e);
      }
    }
  }
  Rows out;
  for (const auto& key : keys) {
    std::vector<double> hs, errs, hs_in, errs_in;
    for (const auto& [h, es] : groups[key]) {
      const auto mean = [](const std::vector<double>& v) {
        double m = 0.0;
        for (double e : v) m += e;
        return m / static_cast<double>(v.size());
      };
      if (!es[0].empty()) hs.push_back(h), errs.push_back(mean(es[0]));
      if (!es[1].empty()) hs_in.push_back(h), errs_in.push_back(mean(es[1]));
    }
    int used = 0, used_in = 0;
    const std::optional<double> slope = fit_order(hs, errs, &used);
    const std::optional<double> slope_in = fit_order(hs_in, errs_in, &used_in);
    double h_min = 0, h_max = 0, e_min = 0;
    bool any = false;
    for (std::size_t i = 0; i < hs.size(); ++i) {
      if (!(hs[i] > 0.0 && std::isfinite(errs[i]) && errs[i] > 0.0)) continue;
      if (!any || hs[i] < h_min) h_min = hs[i], e_min = errs[i];
      if (!any || hs[i] > h_max) h_max = hs[i];
      any = true;
    }
    std::vector<std::string> row = key;
    row.push_back(slope ? num(*slope) : "");
    row.push_back(std::to_string(used));
    row.push_back(any ? num(h_min) : "");
    row.push_back(any ? num(h_max) : "");
    row.push_back(any ? num(e_min) : "");
    row.push_back(slope_in ? num(*slope_in) : "");
    out.push_back(std::move(row));
  }
  return out;
}

std::set<std::string> span_studies_of(const SweepConfig& c) {
  std::set<std::string> s;
  for (const StudySpec& st : c.studies)
    if (st.generator.span) s.insert(st.name);
  return s;
}

bool has_h_axis(const Rows& table) {
  const std::size_t c_h = column(table_columns(), "h");
  return std::any_of(table.begin(), table.end(), [&](const auto& r) { return !r[c_h].empty(); });
}

// ------------------------------------------------------------ progress ----

std::string duration_text(double s) {
  char buf[64];
  if (!std::isfinite(s)) return "?";
  if (s < 100) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%d min %02d s", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%d h %02d min", static_cast<int>(s) / 3600, (static_cast<int>(s) % 3600) / 60);
  return buf;
}

/// Cells done / total, rate and ETA on stderr: a bar redrawn with \r on a
/// terminal; plain lines at most once a second otherwise (logs, CI, Slurm).
class Progress {
 public:
  Progress(ProgressMode mode, int total, int already_done)
      : mode_(mode), total_(total), base_(already_done), start_(Clock::now()), last_(start_) {
    if (mode_ == ProgressMode::Auto) mode_ = ::isatty(STDERR_FILENO) ? ProgressMode::Auto : ProgressMode::Plain;
  }
  bool tty() const { return mode_ == ProgressMode::Auto; }

  void update(int done_now) {
    if (mode_ == ProgressMode::Off) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < (tty() ? 0.1 : 1.0)) return;
    last_ = now;
    draw(done_now);
  }

  void finish(int done_now, int failed) {
    if (mode_ == ProgressMode::Off) return;
    const double el = std::chrono::duration<double>(Clock::now() - start_).count();
    if (tty()) {
      draw(done_now);
      std::cerr << "\n";
    }
    char buf[256];
    std::snprintf(buf, sizeof buf, "[run] %d/%d cells done (%d now, in %.1f s), %d with failed methods\n",
                  base_ + done_now, total_, done_now, el, failed);
    std::cerr << buf << std::flush;
  }

 private:
  void draw(int done_now) {
    const double el = std::chrono::duration<double>(Clock::now() - start_).count();
    const int done = base_ + done_now;
    const double rate = el > 0.0 ? done_now / el : 0.0;
    const double eta = rate > 0.0 ? (total_ - done) / rate : NAN;
    char stats[160];
    std::snprintf(stats, sizeof stats, "%d/%d cells, %.2g cells/s, ETA %s", done, total_, rate,
                  duration_text(eta).c_str());
    if (tty()) {
      constexpr int kWidth = 30;
      const int filled = total_ > 0 ? kWidth * done / total_ : kWidth;
      std::cerr << "\r[run] [" << std::string(static_cast<std::size_t>(filled), '#')
                << std::string(static_cast<std::size_t>(kWidth - filled), '.') << "] " << stats << "\033[K"
                << std::flush;
    } else {
      std::cerr << "[run] " << stats << "\n" << std::flush;
    }
  }

  ProgressMode mode_;
  int total_, base_;
  Clock::time_point start_, last_;
};

Json meta_base(const SweepConfig& config) {
  Json j;
  j["riembez_meta"] = kMetaVersion;
  j["config_name"] = config.name;
  j["config_file"] = config.source;
  j["config_files"] = config.files;
  j["config_hash"] = config_hash(config);
  j["config"] = Json::parse(resolved_config_json(config));
  j["smoke"] = config.smoke;
  return j;
}

Json count_json(int total, int done, int failed, int rows, int rows_failed) {
  return {{"total", total}, {"done", done}, {"failed", failed}, {"rows", rows}, {"rows_failed", rows_failed}};
}

/// Orders cells by an estimate of their cost, the largest first: N points
/// on a space of m ambient coordinates cost about N m^1.5 (matrix products),
/// and the grid's expansion order puts the largest n and N last, so that with
/// several jobs a run ended with one worker on the last large cell while the
/// others idled (sweep-n: 63 s wall for 55 s of work per core). Only the
/// order of the work changes: each cell is computed from its own seed into
/// its own file, and the table is assembled in expansion order.
void longest_first(std::vector<Cell>& cells) {
  std::map<std::string, double> size;  // ambient coordinates per space
  auto cost = [&](const Cell& c) {
    auto it = size.find(c.manifold);
    if (it == size.end()) {
      double m = 1.0;
      try {
        const ManifoldPtr M = make_manifold(c.manifold);
        m = static_cast<double>(M->rows() * M->cols());
      } catch (const Error&) {
        // the cell fails when it runs, with this message; its place in the order does not matter
      }
      it = size.emplace(c.manifold, m).first;
    }
    return static_cast<double>(c.N) * std::pow(it->second, 1.5);
  };
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t k = 0; k < cells.size(); ++k) order.emplace_back(-cost(cells[k]), k);
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Cell> sorted;
  sorted.reserve(cells.size());
  for (const auto& [c, k] : order) sorted.push_back(std::move(cells[k]));
  cells = std::move(sorted);
}

/// Reads every finished cell of `cells` in order and writes table.csv,
/// convergence.csv, orders.csv. Returns the table rows.
Rows assemble(const std::string& dir, const std::vector<Cell>& cells, const SweepConfig& config) {
  Rows table, trace;
  for (const Cell& c : cells) {
    Rows rows = read_table(cell_file(dir, c.id), table_columns());
    if (rows.size() != config.methods.size())
      throw InputError(cell_file(dir, c.id), "holds " + std::to_string(rows.size()) + " rows, expected " +
                                                 std::to_string(config.methods.size()) +
                                                 " (one per method); delete it and --resume");
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (rows[k][column(table_columns(), "cell")] != c.id ||
          rows[k][column(table_columns(), "method")] != config.methods[k].label)
        throw InputError(cell_file(dir, c.id), "does not hold the rows of cell " + c.id + " in method order");
    table.insert(table.end(), rows.begin(), rows.end());
    if (exists(trace_file(dir, c.id))) {
      Rows t = read_table(trace_file(dir, c.id), convergence_columns());
      trace.insert(trace.end(), t.begin(), t.end());
    }
  }
  io::write_file_atomic(join_path(dir, "table.csv"), csv_text(table_columns(), table));
  io::write_file_atomic(join_path(dir, "convergence.csv"), csv_text(convergence_columns(), trace));
  if (has_h_axis(table))
    io::write_file_atomic(join_path(dir, "orders.csv"),
                          csv_text(orders_columns(), compute_orders(table, span_studies_of(config))));
  return table;
}

}  // namespace

// -------------------------------------------------------------- formats ---

const std::vector<std::string>& table_columns() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> c = {"config", "study", "cell", "generator",     "manifold", "n",     "N",
                                  "sigma",  "h",     "seed", "data_diameter", "method",   "status"};
    for (const std::string& m : metric_columns()) c.push_back(m);
    // The method's own account of its run: its notes joined by "; ", and
    // where it reports them its iteration count and whether it returned its
    // start (1) rather than its result (0).
    for (const char* extra : {"error", "notes", "iterations", "returned_start"}) c.push_back(extra);
    return c;
  }();
  return v;
}

const std::vector<std::string>& convergence_columns() {
  static const std::vector<std::string> v = {"config",        "study",     "cell",      "method",   "iteration",
                                             "cost",          "gradient_norm", "step_norm", "elapsed_s"};
  return v;
}

const std::vector<std::string>& orders_columns() {
  static const std::vector<std::string> v = {"config", "study", "manifold", "n",     "N",     "sigma",
                                             "method", "order", "points",   "h_min", "h_max", "err_h_min",
                                             "order_interior"};
  return v;
}

std::optional<double> fit_order(const std::vector<double>& h, const std::vector<double>& err, int* used) {
  std::vector<double> x, y;
  for (std::size_t i = 0; i < h.size() && i < err.size(); ++i)
    if (h[i] > 0.0 && std::isfinite(h[i]) && std::isfinite(err[i]) && err[i] > 0.0) {
      x.push_back(std::log(h[i]));
      y.push_back(std::log(err[i]));
    }
  if (used) *used = static_cast<int>(x.size());
  if (x.size() < 2) return std::nullopt;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(x.size());
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  if (!(sxx > 0.0)) return std::nullopt;
  return sxy / sxx;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  auto to_int = [&](const std::string& s) {
    if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
      throw InputError("--shard", "expected K/M (e.g. 2/8), got '" + text + "'");
    return std::stoi(s);
  };
  if (slash == std::string::npos) throw InputError("--shard", "expected K/M (e.g. 2/8), got '" + text + "'");
  const int K = to_int(text.substr(0, slash)), M = to_int(text.substr(slash + 1));
  if (M < 1 || K < 1 || K > M) throw InputError("--shard", "expected K/M with 1 <= K <= M, got '" + text + "'");
  return {K, M};
}

// ---------------------------------------------------------------- run -----

SweepReport run_sweep(const SweepConfig& config, const RunOptions& o) {
  const auto wall_start = Clock::now();
  if (o.out_dir.empty()) throw InputError("--out", "no output folder given");
  check_cell_count(config, o.cell_cap);
  const std::vector<Cell> all = expand_grid(config);
  const std::vector<Cell> cells = shard_cells(all, o.shard_index, o.shard_count);
  const std::string dir = o.out_dir;
  const std::string hash = config_hash(config);

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw InputError(dir, "cannot create the output folder: " + ec.message());
  // The marker first (a new folder becomes recognisably ours before the
  // lock file or anything else exists in it), then the lock, then the
  // decision under the lock; --overwrite removes the old marker with the
  // rest, so it is written again.
  refuse_foreign(dir);
  const std::string marker = join_path(dir, kOwnerFile);
  const std::string owner = owner_json(config.name, hash, shard_text(o.shard_index, o.shard_count)).dump(2) + "\n";
  if (!exists(marker) && !has_content(dir)) io::write_file_atomic(marker, owner);
  // git runs in child processes: started before the lock exists, none of
  // them holds a copy of its descriptor (between fork and exec a child
  // would, and a kill then would leave the lock held for a moment after
  // the run died, refusing an immediate --resume).
  const Json git = git_info(config);
  DirLock lock(dir);
  const std::optional<Json> previous = check_folder(dir, hash, o);
  if (!exists(marker)) io::write_file_atomic(marker, owner);
  fs::create_directories(cells_dir(dir), ec);
  if (ec) throw InputError(cells_dir(dir), "cannot create the folder: " + ec.message());
  remove_stale_temporaries(dir);

  std::vector<Cell> pending;
  int skipped = 0;
  for (const Cell& c : cells) {
    if (exists(cell_file(dir, c.id))) ++skipped;
    else pending.push_back(c);
  }
  longest_first(pending);

  // meta.json before the cells: the provenance of what the folder holds.
  Json meta = meta_base(config);
  if (previous && previous->contains("git") && (*previous)["git"].value("commit", "") != git.value("commit", ""))
    std::cerr << "[run] warning: resuming results of commit " << (*previous)["git"].value("commit", "?")
              << " with commit " << git.value("commit", "?") << "\n";
  meta["git"] = git;
  meta["versions"] = versions();
  meta["machine"] = machine();
  meta["shard"] = {{"index", o.shard_index}, {"count", o.shard_count}, {"text", shard_text(o.shard_index, o.shard_count)}};
  const int jobs = std::max(1, o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  meta["jobs"] = jobs;
  meta["first_start_time"] = previous ? previous->value("first_start_time", previous->value("start_time", utc_now()))
                                      : utc_now();
  meta["start_time"] = utc_now();
  meta["end_time"] = nullptr;
  meta["invocations"] = previous ? previous->value("invocations", 1) + 1 : 1;
  meta["status"] = "running";
  meta["cells"] = count_json(static_cast<int>(cells.size()), skipped, 0, 0, 0);
  meta["cells_in_config"] = static_cast<int>(all.size());
  io::write_file_atomic(join_path(dir, "meta.json"), meta.dump(2) + "\n");
  io::write_file_atomic(join_path(dir, "cells.csv"), plan_csv(config, all));

  const int to_run = o.max_cells >= 0 ? std::min<int>(o.max_cells, static_cast<int>(pending.size()))
                                      : static_cast<int>(pending.size());
  Progress progress(o.progress, static_cast<int>(cells.size()), skipped);
  if (o.progress != ProgressMode::Off)
    std::cerr << "[run] " << config.name << (config.smoke ? " (smoke)" : "") << ": " << cells.size() << " cells"
              << (o.shard_count > 1 ? " of shard " + shard_text(o.shard_index, o.shard_count) : std::string())
              << " x " << config.methods.size() << " methods, " << skipped << " already done, " << jobs
              << " jobs -> " << dir << "\n";

  std::atomic<int> next{0}, done{0}, failed_now{0};
  // stop: no new cell is started (an error, or an interruption); interrupt:
  // the cells being computed are abandoned at their next interruption
  // point too (unwritten, so --resume computes them).
  std::atomic<bool> stop{false}, interrupt{false};
  std::mutex mutex;
  std::condition_variable cv;
  std::exception_ptr first_error;
  auto worker = [&] {
    const ScopedInterruptHook hook([](void* flag) { return static_cast<std::atomic<bool>*>(flag)->load(); },
                                   &interrupt);
    while (!stop) {
      const int k = next.fetch_add(1);
      if (k >= to_run) break;
      try {
        const CellOutput out = compute_cell(config, pending[static_cast<std::size_t>(k)]);
        write_cell(dir, pending[static_cast<std::size_t>(k)], out);
        if (out.failed) ++failed_now;
      } catch (...) {
        std::lock_guard<std::mutex> g(mutex);
        if (!first_error) first_error = std::current_exception();
        stop = true;
      }
      ++done;
      cv.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::min(jobs, std::max(1, to_run)); ++t) threads.emplace_back(worker);
  {
    std::unique_lock<std::mutex> g(mutex);
    while (done < to_run && !stop) {
      if (o.interrupted) {  // asked without the lock: a hook may wait (for Python's GIL)
        g.unlock();
        const bool now = o.interrupted();
        g.lock();
        if (now) {
          interrupt = stop = true;
          break;
        }
      }
      cv.wait_for(g, std::chrono::milliseconds(100));
      g.unlock();
      progress.update(done);
      g.lock();
    }
  }
  for (auto& t : threads) t.join();
  if (interrupt) {
    // As a killed run leaves it, but saying so: the finished cells are in
    // cells/, and --resume computes the rest.
    int finished = 0;
    for (const Cell& c : cells) finished += exists(cell_file(dir, c.id)) ? 1 : 0;
    if (o.progress != ProgressMode::Off)
      std::cerr << "\n[run] interrupted: " << finished << " of " << cells.size()
                << " cells done; --resume finishes the run in " << dir << "\n";
    meta["status"] = "interrupted";
    meta["end_time"] = utc_now();
    meta["cells"] = count_json(static_cast<int>(cells.size()), finished, 0, 0, 0);
    io::write_file_atomic(join_path(dir, "meta.json"), meta.dump(2) + "\n");
    throw Interrupted();
  }
  if (first_error) std::rethrow_exception(first_error);

  SweepReport report;
  report.out_dir = dir;
  report.cells_total = static_cast<int>(cells.size());
  report.cells_run = to_run;
  report.cells_skipped = skipped;
  report.cells_done = skipped + to_run;
  if (report.cells_done < report.cells_total) {  // max_cells: stopped as if killed
    report.wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    return report;
  }

  const Rows table = assemble(dir, cells, config);
  const std::size_t c_cell = column(table_columns(), "cell"), c_status = column(table_columns(), "status");
  std::set<std::string> failed_cells;
  for (const auto& r : table)
    if (status_failed(r[c_status])) {
      failed_cells.insert(r[c_cell]);
      ++report.rows_failed;
    }
  report.rows = static_cast<int>(table.size());
  report.cells_failed = static_cast<int>(failed_cells.size());
  report.complete = true;
  progress.finish(to_run, report.cells_failed);

  meta["end_time"] = utc_now();
  meta["status"] = "complete";
  meta["cells"] = count_json(report.cells_total, report.cells_done, report.cells_failed, report.rows, report.rows_failed);
  meta["cells"]["run_now"] = to_run;
  meta["cells"]["skipped"] = skipped;
  io::write_file_atomic(join_path(dir, "meta.json"), meta.dump(2) + "\n");
  report.wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return report;
}

SweepReport run_sweep_from_args(const SweepArgs& a) {
  SweepConfig config = load_config(a.config);
  if (a.smoke) config = smoke_variant(config);
  RunOptions o;
  if (!a.shard.empty()) std::tie(o.shard_index, o.shard_count) = parse_shard(a.shard);
  if (a.jobs < 0) throw InputError("--jobs", "must be >= 0 (0: one per core)");
  if (a.resume && a.overwrite) throw InputError("--resume", "--resume and --overwrite contradict each other");
  o.jobs = a.jobs;
  o.resume = a.resume;
  o.overwrite = a.overwrite;
  o.progress = a.quiet ? ProgressMode::Off : ProgressMode::Auto;
  if (!(a.max_cells >= 1.0)) throw InputError("--max-cells", "must be >= 1");
  o.cell_cap = a.max_cells;
  o.interrupted = a.interrupted;
  if (a.out.empty() && !a.smoke) check_output_path(config);
  check_cell_count(config, o.cell_cap);  // before a --smoke temp folder is made
  o.out_dir = !a.out.empty() ? a.out : a.smoke ? make_temp_dir(config.name) : config.default_output();
  return run_sweep(config, o);
}

int run_sweep_command(const SweepArgs& a) {
  const SweepReport r = run_sweep_from_args(a);
  if (!a.quiet)
    std::cerr << "[run] wrote " << join_path(r.out_dir, "table.csv") << " (" << r.rows << " rows, " << r.rows_failed
              << " failed: status not ok or unsupported) in " << duration_text(r.wall_s) << "\n";
  return 0;
}

// -------------------------------------------------------------- merge -----

int merge_command(const MergeArgs& a) {
  if (a.dirs.empty()) throw InputError("merge", "no shard folders given");
  if (a.out.empty()) throw InputError("merge", "no output folder given");
  struct Shard {
    std::string dir;
    Json meta;
    Rows table, trace;
  };
  std::vector<Shard> shards;
  std::string plan_text;
  std::error_code ec;
  for (const std::string& d : a.dirs) {
    if (fs::exists(a.out, ec) && fs::exists(d, ec) && fs::equivalent(a.out, d, ec))
      throw InputError(a.out, "the merge output cannot be one of the shard folders");
    if (!exists(join_path(d, "meta.json"))) throw InputError(d, "not a riembez results folder (no meta.json)");
    Shard s;
    s.dir = d;
    s.meta = read_meta(d);
    if (s.meta.value("status", "") != "complete") {
      const Json cells = s.meta.value("cells", Json::object());
      throw InputError(d, "shard " + (s.meta.contains("shard") ? s.meta["shard"].value("text", "?") : "?") +
                              " is not finished (" + std::to_string(cells.value("done", 0)) + "/" +
                              std::to_string(cells.value("total", 0)) + " cells); finish it with --resume");
    }
    if (!shards.empty() && s.meta.value("config_hash", "") != shards.front().meta.value("config_hash", ""))
      throw InputError(d, "comes from a different config (hash " + s.meta.value("config_hash", "") + ") than " +
                              shards.front().dir + " (hash " + shards.front().meta.value("config_hash", "") + ")");
    const std::string p = read_file(join_path(d, "cells.csv"));
    if (!shards.empty() && p != plan_text)
      throw InputError(d, "its cell plan (cells.csv) differs from that of " + shards.front().dir);
    plan_text = p;
    s.table = read_table(join_path(d, "table.csv"), table_columns());
    s.trace = read_table(join_path(d, "convergence.csv"), convergence_columns());
    shards.push_back(std::move(s));
  }

  // The plan: every cell of the config, in order.
  Rows plan = parse_csv(plan_text, join_path(shards.front().dir, "cells.csv"));
  if (plan.empty() || plan.front() != plan_columns())
    throw InputError(join_path(shards.front().dir, "cells.csv"), "unexpected header");
  plan.erase(plan.begin());
  std::map<std::string, std::size_t> order;
  for (std::size_t i = 0; i < plan.size(); ++i) order[plan[i][1]] = i;

  const std::size_t c_cell = column(table_columns(), "cell");
  std::vector<int> owner(plan.size(), -1);
  std::vector<Rows> rows_of(plan.size()), trace_of(plan.size());
  for (std::size_t si = 0; si < shards.size(); ++si) {
    std::set<std::size_t> mine;
    for (const auto& r : shards[si].table) {
      auto it = order.find(r[c_cell]);
      if (it == order.end())
        throw InputError(join_path(shards[si].dir, "table.csv"), "cell " + r[c_cell] + " is not in the plan");
      const std::size_t i = it->second;
      if (owner[i] >= 0 && owner[i] != static_cast<int>(si))
        throw InputError(shards[si].dir, "cell " + r[c_cell] + " (index " + plan[i][0] + ") is also in " +
                                             shards[static_cast<std::size_t>(owner[i])].dir +
                                             ": the shards overlap (each cell must come from exactly one)");
      owner[i] = static_cast<int>(si);
      rows_of[i].push_back(r);
    }
    const std::size_t t_cell = column(convergence_columns(), "cell");
    for (const auto& r : shards[si].trace) {
      auto it = order.find(r[t_cell]);
      if (it != order.end()) trace_of[it->second].push_back(r);
    }
  }
  std::vector<std::string> missing;
  for (std::size_t i = 0; i < plan.size(); ++i)
    if (owner[i] < 0) missing.push_back(plan[i][0]);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < missing.size() && k < 10; ++k) list += (k ? ", " : "") + missing[k];
    throw InputError("merge", std::to_string(missing.size()) + " of " + std::to_string(plan.size()) +
                                  " cells are in none of the folders (indices " + list +
                                  (missing.size() > 10 ? ", ..." : "") + "): a shard is missing");
  }

  Rows table, trace;
  int rows_failed = 0;
  std::set<std::string> failed_cells;
  const std::size_t c_status = column(table_columns(), "status");
  for (std::size_t i = 0; i < plan.size(); ++i) {
    for (const auto& r : rows_of[i]) {
      table.push_back(r);
      if (status_failed(r[c_status])) ++rows_failed, failed_cells.insert(r[c_cell]);
    }
    trace.insert(trace.end(), trace_of[i].begin(), trace_of[i].end());
  }

  // OUT: new, or a previous merge of the same config.
  const std::string hash = shards.front().meta.value("config_hash", "");
  if (has_content(a.out)) {
    if (!exists(join_path(a.out, "meta.json")))
      throw InputError(a.out, "the merge output folder is not empty and holds no riembez results");
    const Json old = read_meta(a.out);
    if (old.value("config_hash", "") != hash)
      throw InputError(a.out, "holds results of a different config (hash " + old.value("config_hash", "") + ")");
    if (!old.contains("merged_from"))
      throw InputError(a.out, "holds the results of a run, not of a merge; choose another output folder");
  }
  fs::create_directories(a.out, ec);
  if (!fs::is_directory(a.out)) throw InputError(a.out, "cannot create the folder");

  std::set<std::string> span_studies;
  for (const auto& st : shards.front().meta["config"].value("studies", Json::array()))
    if (st.contains("generator") && st["generator"].contains("span") && !st["generator"]["span"].is_null())
      span_studies.insert(st.value("name", ""));

  const std::string start = utc_now();
  io::write_file_atomic(join_path(a.out, "table.csv"), csv_text(table_columns(), table));
  io::write_file_atomic(join_path(a.out, "convergence.csv"), csv_text(convergence_columns(), trace));
  if (has_h_axis(table))
    io::write_file_atomic(join_path(a.out, "orders.csv"), csv_text(orders_columns(), compute_orders(table, span_studies)));
  io::write_file_atomic(join_path(a.out, "cells.csv"), plan_text);

  Json meta = shards.front().meta;
  for (const char* k : {"jobs", "invocations", "first_start_time", "shard"}) meta.erase(k);
  Json from = Json::array();
  std::set<std::string> commits;
  for (const Shard& s : shards) {
    from.push_back({{"dir", s.dir},
                    {"shard", s.meta.contains("shard") ? s.meta["shard"] : Json(nullptr)},
                    {"git", s.meta.value("git", Json::object())},
                    {"machine", s.meta.value("machine", Json::object())},
                    {"start_time", s.meta.value("start_time", "")},
                    {"end_time", s.meta.value("end_time", "")},
                    {"cells", s.meta.value("cells", Json::object())}});
    commits.insert(s.meta.value("git", Json::object()).value("commit", "unknown"));
  }
  if (commits.size() > 1)
    std::cerr << "[merge] warning: the shards were run from different commits (see meta.json merged_from)\n";
  meta["merged_from"] = from;
  meta["git"]["commit"] = commits.size() == 1 ? *commits.begin() : "mixed";
  meta["versions"] = versions();
  meta["machine"] = machine();
  meta["start_time"] = start;
  meta["end_time"] = utc_now();
  meta["status"] = "complete";
  meta["cells"] = count_json(static_cast<int>(plan.size()), static_cast<int>(plan.size()),
                             static_cast<int>(failed_cells.size()), static_cast<int>(table.size()), rows_failed);
  io::write_file_atomic(join_path(a.out, "meta.json"), meta.dump(2) + "\n");
  if (!a.quiet)
    std::cerr << "[merge] " << shards.size() << " folders, " << plan.size() << " cells, " << table.size()
              << " rows -> " << join_path(a.out, "table.csv") << "\n";
  return 0;
}

}  // namespace riembez::experiments
