// The sweep engine (lib/experiments/sweep), through the library: table
// layout, failed-method rows, CSV quoting, determinism across --jobs,
// resume after an interruption, refusing to mix results, shards + merge,
// convergence orders, meta.json, and a smoke run of every shipped config.
// tests/test_sweep_cli.cpp does the same through the `riembez` binary,
// including kill -9 of a real run.
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "riembez/core/error.hpp"
#include "riembez/experiments/config.hpp"
#include "riembez/experiments/sweep.hpp"
#include "test_support.hpp"

namespace riembez::experiments {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Rows = std::vector<std::vector<std::string>>;

/// Scratch folders of this file: riembez-test-sweep-XXXXXX.
class TempDir : public testing::TempDir {
 public:
  TempDir() : testing::TempDir("riembez-test-sweep") {}
};
using testing::slurp;

Rows read_csv(const std::string& path) { return parse_csv(slurp(path), path); }

/// The table without its timing columns (construct_s, eval_ns): what must be
/// bit-identical between runs.
Rows without_timings(Rows rows) {
  const auto& h = table_columns();
  std::vector<std::size_t> drop;
  for (const char* c : {"eval_ns", "construct_s"})
    drop.push_back(static_cast<std::size_t>(std::find(h.begin(), h.end(), c) - h.begin()));
  std::sort(drop.rbegin(), drop.rend());
  for (auto& r : rows)
    for (std::size_t d : drop)
      if (d < r.size()) r.erase(r.begin() + static_cast<std::ptrdiff_t>(d));
  return rows;
}

std::size_t col(const std::string& name) {
  const auto& h = table_columns();
  return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
}

/// 3 walk studies' cells x 3 methods, including N = 2 (too few points for
/// every method: status=error rows), and a smooth study with an h axis.
const char* kSweep = R"(name: unit
methods: [sa-c1, sa-c2-printed, sa-c2]
metric_options: {eval_samples: 20}
studies:
  - name: walk
    generator: random-walk
    grid:
      N: [2, 4, 8]
      sigma: [0.3, 1.5]
      seeds: 2
  - name: conv
    generator: {kind: smooth, span: 2}
    grid:
      h: {from: 0.5, to: 0.125, factor: 0.5}
)";

SweepConfig sweep_config(const std::string& text = kSweep) { return parse_config(text, "unit.yaml"); }

RunOptions quiet(const std::string& dir, int jobs = 1) {
  RunOptions o;
  o.out_dir = dir;
  o.jobs = jobs;
  o.progress = ProgressMode::Off;
  return o;
}

// ----------------------------------------------------------------- CSV ----

TEST(Csv, QuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("1.5e-07"), "1.5e-07");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"pi\""), "\"say \"\"pi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field(" padded"), "\" padded\"");
  EXPECT_EQ(csv_line({"a", "b,c", ""}), "a,\"b,c\",\n");
}

TEST(Csv, RoundTripsAwkwardFields) {
  const Rows rows = {{"CutLocusError: log(R_0^T R_5), angle = pi, \"cut locus\"", "x", ""},
                     {"line1\nline2\r\nline3", ",", "\"\""},
                     {"", "", ""}};
  std::string text;
  for (const auto& r : rows) text += csv_line(r);
  EXPECT_EQ(parse_csv(text, "t.csv"), rows);
  EXPECT_EQ(parse_csv("a,b\r\nc,d\r\n", "t.csv"), Rows({{"a", "b"}, {"c", "d"}}));
  EXPECT_EQ(parse_csv("a,b", "t.csv"), Rows({{"a", "b"}}));  // no final newline
  try {
    parse_csv("a,b\n\"open,\nc\n", "t.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "t.csv:2");
    EXPECT_THAT(e.problem(), HasSubstr("unterminated"));
  }
  EXPECT_THROW(parse_csv("\"a\"b,c\n", "t.csv"), InputError);
}

TEST(Orders, FitRecoversAPowerLaw) {
  const std::vector<double> h = {0.4, 0.2, 0.1, 0.05, 0.025};
  std::vector<double> e;
  for (double x : h) e.push_back(3.0 * std::pow(x, 4.0));
  int used = 0;
  const std::optional<double> slope = fit_order(h, e, &used);
  ASSERT_TRUE(slope.has_value());
  EXPECT_NEAR(*slope, 4.0, 1e-12);
  EXPECT_EQ(used, 5);
  // zero and non-finite errors are left out; fewer than two points: no fit
  EXPECT_FALSE(fit_order({0.1, 0.2}, {0.0, NAN}, &used).has_value());
  EXPECT_EQ(used, 0);
  EXPECT_FALSE(fit_order({0.1}, {1.0}).has_value());
}

TEST(Shard, Parse) {
  EXPECT_EQ(parse_shard("2/3"), std::make_pair(2, 3));
  EXPECT_EQ(parse_shard("1/1"), std::make_pair(1, 1));
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "-1/2", "1/2/3", ""})
    EXPECT_THROW(parse_shard(bad), InputError) << bad;
}

// ---------------------------------------------------------- the table -----

TEST(Sweep, TableLayoutAndFailedRows) {
  TempDir dir;
  const SweepConfig c = sweep_config();
  const SweepReport r = run_sweep(c, quiet(dir.path()));
  const std::size_t cells = expand_grid(c).size();
  ASSERT_EQ(cells, 12u + 3u);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.cells_total, static_cast<int>(cells));
  EXPECT_EQ(r.rows, static_cast<int>(cells * 3));

  Rows t = read_csv(dir / "table.csv");
  ASSERT_EQ(t.size(), 1 + cells * 3);
  EXPECT_EQ(t[0], table_columns());
  t.erase(t.begin());
  // rows in cell order, then method order
  const std::vector<Cell> plan = expand_grid(c);
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i][col("cell")], plan[i / 3].id);
    EXPECT_EQ(t[i][col("method")], c.methods[i % 3].label);
    EXPECT_EQ(t[i].size(), table_columns().size());
  }
  // N = 2 is too few points for every method: status=error with the reason,
  // every metric empty, and the sweep went on
  int failed = 0;
  for (const auto& row : t) {
    if (row[col("N")] == "2") {
      ++failed;
      EXPECT_EQ(row[col("status")], "error");
      EXPECT_THAT(row[col("error")], HasSubstr("MethodError"));
      EXPECT_THAT(row[col("error")], HasSubstr("at least 4 data points"));
      EXPECT_EQ(row[col("msa")], "");
      EXPECT_EQ(row[col("interp_err_max")], "");
    } else {
      EXPECT_EQ(row[col("status")], "ok") << row[col("error")];
      EXPECT_EQ(row[col("error")], "");
      EXPECT_NE(row[col("msa")], "");
      EXPECT_NE(row[col("eval_ns")], "");
      EXPECT_NE(row[col("data_diameter")], "");
      EXPECT_EQ(row[col("msa_ratio")], "");  // no riemannian-cubic in the sweep
      // sa-c1 interpolates every point (no moved point); sa-c2 moves the last
      if (row[col("method")] == "sa-c1") {
        EXPECT_EQ(row[col("moved_dist_max")], "");
      }
      if (row[col("method")] == "sa-c2") {
        EXPECT_NE(row[col("moved_dist_max")], "");
      }
      // truth only for the smooth study, sigma only for the walk
      EXPECT_EQ(row[col("truth_err_max")].empty(), row[col("study")] == "walk");
      EXPECT_EQ(row[col("sigma")].empty(), row[col("study")] == "conv");
      EXPECT_EQ(row[col("h")].empty(), row[col("study")] == "walk");
    }
  }
  EXPECT_EQ(failed, 2 * 2 * 3);
  EXPECT_EQ(r.rows_failed, failed);
  EXPECT_EQ(r.cells_failed, 4);

  // 17 significant digits: the values read back exactly
  const std::string msa = t[12][col("msa")];  // cell 4: N = 4, ok
  ASSERT_NE(msa, "");
  EXPECT_EQ(io::format_double(*io::parse_number(msa)), msa);

  // convergence.csv exists (no iterative method yet: header only)
  const Rows conv = read_csv(dir / "convergence.csv");
  ASSERT_GE(conv.size(), 1u);
  EXPECT_EQ(conv[0], convergence_columns());

  // orders.csv: one row per method of the h study, 3 h values each
  const Rows orders = read_csv(dir / "orders.csv");
  ASSERT_EQ(orders.size(), 1u + 3u);
  EXPECT_EQ(orders[0], orders_columns());
  for (std::size_t i = 1; i < orders.size(); ++i) {
    EXPECT_EQ(orders[i][1], "conv");
    EXPECT_EQ(orders[i][4], "");  // N = span / h varies with h
    EXPECT_EQ(orders[i][8], "3");
    EXPECT_NE(orders[i][7], "");
  }
}

// Methods that run only on SO(3) give "unsupported" rows elsewhere (not
// failures); riemannian-cubic in the sweep fills msa_ratio (1 for itself);
// iterative methods write their traces to convergence.csv.
TEST(Sweep, UnsupportedRowsMsaRatioAndTraces) {
  TempDir dir;
  const SweepConfig c = sweep_config(R"(name: unit2
methods: [sa-c1, msa-ceres, riemannian-cubic, shoemake]
metric_options: {eval_samples: 5}
studies:
  - name: walk
    generator: random-walk
    grid:
      n: [2, 3]
      N: [5]
      sigma: [0.4]
      seeds: 1
)");
  const SweepReport r = run_sweep(c, quiet(dir.path()));
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.rows_failed, 0);
  EXPECT_EQ(r.cells_failed, 0);
  Rows t = read_csv(dir / "table.csv");
  t.erase(t.begin());
  ASSERT_EQ(t.size(), 2u * 4u);
  for (const auto& row : t) {
    const std::string& m = row[col("method")];
    if (m == "shoemake" && row[col("n")] == "2") {
      EXPECT_EQ(row[col("status")], "unsupported");
      EXPECT_THAT(row[col("error")], HasSubstr("SO(3)"));
      EXPECT_EQ(row[col("msa")], "");
      continue;
    }
    ASSERT_EQ(row[col("status")], "ok") << m << ": " << row[col("error")];
    ASSERT_NE(row[col("msa_ratio")], "") << m;
    const double ratio = *io::parse_number(row[col("msa_ratio")]);
    if (m == "riemannian-cubic") {
      EXPECT_EQ(ratio, 1.0);
    } else {
      // the yardstick minimises over all C2 curves on a fine grid: it is
      // below every interpolant up to its discretisation error
      EXPECT_GT(ratio, 0.99) << m;
    }
  }
  const Rows conv = read_csv(dir / "convergence.csv");
  std::set<std::string> traced;
  for (std::size_t i = 1; i < conv.size(); ++i) traced.insert(conv[i][3]);
  EXPECT_EQ(traced, (std::set<std::string>{"msa-ceres", "riemannian-cubic"}));
}

// notes, iterations and returned_start: what each method says about its run.
TEST(Sweep, NotesIterationsAndReturnedStartColumns) {
  TempDir dir;
  const SweepConfig c = sweep_config(R"(name: unit3
methods:
  - sa-c1
  - sa-c2-exact
  - {name: msa-ceres, label: msa-ceres-capped, options: {max_iterations: 1, start: local}}
metric_options: {eval_samples: 5}
studies:
  - name: walk
    generator: random-walk
    grid:
      N: [6]
      sigma: [1.2]
      seeds: 1
)");
  const SweepReport r = run_sweep(c, quiet(dir.path()));
  EXPECT_TRUE(r.complete);
  const std::vector<std::string> h = table_columns();
  ASSERT_GE(h.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(h.end() - 4, h.end()),
            (std::vector<std::string>{"error", "notes", "iterations", "returned_start"}));
  Rows t = read_csv(dir / "table.csv");
  t.erase(t.begin());
  ASSERT_EQ(t.size(), 3u);
  for (const auto& row : t) ASSERT_EQ(row.size(), h.size()) << "notes are CSV-quoted";
  const auto& sa_c1 = t[0];
  EXPECT_EQ(sa_c1[col("status")], "ok");
  EXPECT_EQ(sa_c1[col("iterations")], "") << "sa-c1 reports no iterations";
  EXPECT_EQ(sa_c1[col("returned_start")], "");
  const auto& exact = t[1];
  EXPECT_EQ(exact[col("status")], "ok") << exact[col("error")];
  ASSERT_NE(exact[col("iterations")], "");
  EXPECT_GE(*io::parse_number(exact[col("iterations")]), 1.0);
  EXPECT_EQ(exact[col("returned_start")], "");
  const auto& capped = t[2];
  EXPECT_EQ(capped[col("method")], "msa-ceres-capped");
  EXPECT_EQ(capped[col("status")], "not_converged") << "an iteration cap is never ok";
  // Ceres counts successful and unsuccessful steps: a cap of one iteration
  // leaves at most one rejected step before the accepted one.
  ASSERT_NE(capped[col("iterations")], "");
  EXPECT_GE(*io::parse_number(capped[col("iterations")]), 1.0);
  EXPECT_LE(*io::parse_number(capped[col("iterations")]), 2.0);
  EXPECT_TRUE(capped[col("returned_start")] == "0" || capped[col("returned_start")] == "1")
      << capped[col("returned_start")];
  EXPECT_THAT(capped[col("notes")], HasSubstr("Ceres did not converge"));
  EXPECT_THAT(capped[col("notes")], HasSubstr("; linear solver: ")) << "notes joined by '; '";
  EXPECT_EQ(r.rows_failed, 1);
}

TEST(Sweep, MetaJsonRecordsConfigVersionsAndMachine) {
  TempDir dir;
  const SweepConfig c = sweep_config();
  run_sweep(c, quiet(dir.path()));
  const nlohmann::json m = nlohmann::json::parse(slurp(dir / "meta.json"));
  EXPECT_EQ(m["config_hash"], config_hash(c));
  EXPECT_EQ(m["config"]["name"], "unit");
  EXPECT_EQ(m["config"]["studies"].size(), 2u);
  EXPECT_EQ(m["status"], "complete");
  EXPECT_TRUE(m["git"]["commit"].is_string());
  EXPECT_TRUE(m["versions"]["eigen"].is_string());
  EXPECT_TRUE(m["versions"]["compiler"].is_string());
  EXPECT_TRUE(m["machine"]["hostname"].is_string());
  EXPECT_GE(m["machine"]["nproc"].get<int>(), 1);
  EXPECT_TRUE(m["machine"]["os"].is_string());
  const std::regex iso(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)");
  EXPECT_TRUE(std::regex_match(m["start_time"].get<std::string>(), iso));
  EXPECT_TRUE(std::regex_match(m["end_time"].get<std::string>(), iso));
  EXPECT_EQ(m["cells"]["total"], 15);
  EXPECT_EQ(m["cells"]["done"], 15);
  EXPECT_EQ(m["cells"]["failed"], 4);
  // the plan
  const Rows plan = read_csv(dir / "cells.csv");
  EXPECT_EQ(plan.size(), 1u + 15u);
}

TEST(Sweep, DeterministicWhateverTheNumberOfJobs) {
  TempDir a, b;
  const SweepConfig c = sweep_config();
  run_sweep(c, quiet(a.path(), 1));
  run_sweep(c, quiet(b.path(), 2));
  const Rows ta = read_csv(a / "table.csv"), tb = read_csv(b / "table.csv");
  EXPECT_EQ(without_timings(ta), without_timings(tb));
  // ... and the timings really differ between runs, so the test compares
  // what it claims to (not two copies of one file)
  ASSERT_EQ(ta.size(), tb.size());
  int construct_differs = 0;
  for (std::size_t i = 1; i < ta.size(); ++i)
    if (!ta[i][col("construct_s")].empty() && ta[i][col("construct_s")] != tb[i][col("construct_s")]) ++construct_differs;
  EXPECT_GT(construct_differs, 0) << "construct_s is the same in every row of two runs";
  EXPECT_EQ(slurp(a / "orders.csv"), slurp(b / "orders.csv"));
  EXPECT_EQ(slurp(a / "cells.csv"), slurp(b / "cells.csv"));
}

// -------------------------------------------------------------- resume ----

TEST(Sweep, ResumeAfterAnInterruptionGivesEveryRowOnce) {
  TempDir ref, dir;
  const SweepConfig c = sweep_config();
  run_sweep(c, quiet(ref.path(), 2));

  RunOptions o = quiet(dir.path(), 2);
  o.max_cells = 5;  // stop as if killed after 5 cells
  const SweepReport part = run_sweep(c, o);
  EXPECT_FALSE(part.complete);
  EXPECT_FALSE(fs::exists(dir / "table.csv"));
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "cells")) files += e.path().extension() == ".csv";
  EXPECT_EQ(files, 5);
  // what a kill -9 in the middle of a write leaves: a torn temporary
  std::ofstream(dir / "cells/.0123456789abcdef.csv.tmp.XyZ123") << "config,study,cell\nunit,walk,01234";

  // a plain rerun refuses (it would mix or redo results) and says --resume
  try {
    run_sweep(c, quiet(dir.path()));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.problem(), HasSubstr("--resume"));
  }

  o.max_cells = -1;
  o.resume = true;
  const SweepReport rest = run_sweep(c, o);
  EXPECT_TRUE(rest.complete);
  EXPECT_EQ(rest.cells_skipped, 5);
  EXPECT_EQ(rest.cells_run, 10);
  EXPECT_FALSE(fs::exists(dir / "cells/.0123456789abcdef.csv.tmp.XyZ123"));
  EXPECT_EQ(without_timings(read_csv(dir / "table.csv")), without_timings(read_csv(ref / "table.csv")));

  // resuming a finished run just reassembles it
  const SweepReport again = run_sweep(c, o);
  EXPECT_EQ(again.cells_run, 0);
  EXPECT_EQ(without_timings(read_csv(dir / "table.csv")), without_timings(read_csv(ref / "table.csv")));
  const nlohmann::json m = nlohmann::json::parse(slurp(dir / "meta.json"));
  EXPECT_EQ(m["invocations"], 3);
}

TEST(Sweep, RefusesToMixResults) {
  TempDir dir;
  const SweepConfig c = sweep_config();
  run_sweep(c, quiet(dir.path()));
  const SweepConfig other = sweep_config(std::string(kSweep) + "metrics: [msa]\n");
  for (bool resume : {false, true}) {
    RunOptions o = quiet(dir.path());
    o.resume = resume;
    try {
      run_sweep(other, o);
      FAIL() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), dir.path());
      EXPECT_THAT(e.problem(), HasSubstr("different config"));
    }
  }
  // resuming another shard of the same config into this folder
  RunOptions shard = quiet(dir.path());
  shard.resume = true;
  shard.shard_index = 1;
  shard.shard_count = 2;
  EXPECT_THROW(run_sweep(c, shard), InputError);
  // --overwrite deletes our results (and nothing else) and starts over
  std::ofstream(dir / "plot.png") << "not ours";
  RunOptions ow = quiet(dir.path());
  ow.overwrite = true;
  EXPECT_TRUE(run_sweep(other, ow).complete);
  EXPECT_TRUE(fs::exists(dir / "plot.png"));
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "meta.json"))["config_hash"], config_hash(other));

  // a non-empty folder that is not ours is never touched
  TempDir foreign;
  std::ofstream(foreign / "notes.txt") << "mine";
  EXPECT_THROW(run_sweep(c, quiet(foreign.path())), InputError);
  RunOptions fo = quiet(foreign.path());
  fo.overwrite = true;
  EXPECT_THROW(run_sweep(c, fo), InputError);
  EXPECT_TRUE(fs::exists(foreign / "notes.txt"));
}

// -------------------------------------------------------------- shards ----

TEST(Sweep, ShardsMergedEqualOneRun) {
  TempDir whole, s1, s2, s3, out;
  const SweepConfig c = sweep_config();
  run_sweep(c, quiet(whole.path(), 2));
  const std::vector<std::string> dirs = {s1.path(), s2.path(), s3.path()};
  int total = 0;
  for (int k = 1; k <= 3; ++k) {
    RunOptions o = quiet(dirs[static_cast<std::size_t>(k - 1)]);
    o.shard_index = k;
    o.shard_count = 3;
    total += run_sweep(c, o).cells_total;
  }
  EXPECT_EQ(total, 15);
  // shards merged in any order
  MergeArgs m;
  m.out = out / "merged";
  m.dirs = {s3.path(), s1.path(), s2.path()};
  m.quiet = true;
  EXPECT_EQ(merge_command(m), 0);
  EXPECT_EQ(without_timings(read_csv(out / "merged/table.csv")), without_timings(read_csv(whole / "table.csv")));
  EXPECT_EQ(slurp(out / "merged/orders.csv"), slurp(whole / "orders.csv"));
  const nlohmann::json meta = nlohmann::json::parse(slurp(out / "merged/meta.json"));
  EXPECT_EQ(meta["config_hash"], config_hash(c));
  EXPECT_EQ(meta["merged_from"].size(), 3u);
  EXPECT_EQ(meta["cells"]["total"], 15);

  // merging again into the same output is fine (same config)
  EXPECT_EQ(merge_command(m), 0);

  // a missing shard, an overlap, a different config: each refused
  auto merge_error = [&](std::vector<std::string> ds, const std::string& what) {
    MergeArgs bad;
    bad.out = out / "bad";
    bad.dirs = std::move(ds);
    bad.quiet = true;
    try {
      merge_command(bad);
      ADD_FAILURE() << "no error for " << what;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  merge_error({s1.path(), s2.path()}, "a shard is missing");
  merge_error({s1.path(), s2.path(), s3.path(), s1.path()}, "overlap");
  merge_error({s1.path(), s2.path(), s3.path(), whole.path()}, "overlap");
  TempDir other;
  run_sweep(sweep_config(std::string(kSweep) + "metrics: [msa]\n"), quiet(other.path()));
  merge_error({s1.path(), other.path()}, "different config");
}

TEST(Sweep, MergeRefusesAnUnfinishedShard) {
  TempDir s1, s2, out;
  const SweepConfig c = sweep_config();
  RunOptions o = quiet(s1.path());
  o.shard_index = 1;
  o.shard_count = 2;
  run_sweep(c, o);
  o = quiet(s2.path());
  o.shard_index = 2;
  o.shard_count = 2;
  o.max_cells = 2;
  run_sweep(c, o);
  MergeArgs m;
  m.out = out.path();
  m.dirs = {s1.path(), s2.path()};
  m.quiet = true;
  try {
    merge_command(m);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.problem(), HasSubstr("not finished"));
    EXPECT_THAT(e.problem(), HasSubstr("--resume"));
  }
}

// ------------------------------------------------------ shipped configs ---

/// Every configs/*.yaml parses, declares a smoke grid, and its smoke grid
/// runs to completion: a config that no longer parses or runs fails CI.
std::vector<std::string> shipped_configs() {
  std::vector<std::string> configs;
  for (const auto& e : fs::directory_iterator(std::string(RIEMBEZ_SOURCE_DIR) + "/configs"))
    if (e.path().extension() == ".yaml") configs.push_back(e.path().stem().string());
  std::sort(configs.begin(), configs.end());
  return configs;
}

TEST(ShippedConfigs, TheRequiredConfigsExistAndEachHasItsSmokeTest) {
  const std::vector<std::string> configs = shipped_configs();
  ASSERT_GE(configs.size(), 5u);
  for (const char* required : {"paper", "sweep-N", "sweep-spread", "sweep-n", "convergence-order"})
    EXPECT_NE(std::find(configs.begin(), configs.end(), required), configs.end()) << required;
}

// One test per shipped config, so that ctest runs them in parallel and
// reports each one's time. The list is read from configs/ when ctest
// discovers the tests, which it does after each build of this binary: a new
// config joins at the next build (and TheRequiredConfigsExist... guards
// against an empty folder).
class SmokeGrid : public ::testing::TestWithParam<std::string> {};

TEST_P(SmokeGrid, RunsWithEveryRowAResultOrAnExpectedFailure) {
  const std::string path = std::string(RIEMBEZ_SOURCE_DIR) + "/configs/" + GetParam() + ".yaml";
  const SweepConfig full = load_config(path);
  EXPECT_EQ(full.name, GetParam()) << "results/<name>/ should match the file name";
  const std::string text = slurp(path);
  EXPECT_THAT(text, HasSubstr("smoke")) << "every shipped config declares its smoke grid";
  const SweepConfig smoke = smoke_variant(full);
  const std::size_t cells = expand_grid(smoke).size();
  EXPECT_GE(cells, 1u);
  EXPECT_LE(cells, 12u) << "a smoke grid should be tiny";
  EXPECT_LT(cells, expand_grid(full).size() + 1);
  TempDir dir;
  const SweepReport r = run_sweep(smoke, quiet(dir.path(), 2));
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.rows, static_cast<int>(cells * smoke.methods.size()));
  const Rows table = read_csv(dir / "table.csv");
  EXPECT_EQ(table.size(), 1 + cells * smoke.methods.size());
  // A completed run is not a passed smoke test: every row must be a
  // result or an expected failure. The only failures of the smoke grids
  // are the forward recursions reaching the cut locus or, on non-uniform
  // times, blowing up until a step cannot meet its C2 condition (the
  // documented finding); any other error (an internal one, a bad option)
  // fails here.
  int ok = 0;
  for (std::size_t i = 1; i < table.size(); ++i) {
    const auto& row = table[i];
    const std::string& status = row[col("status")];
    const std::string& method = row[col("method")];
    SCOPED_TRACE(method + " in cell " + row[col("cell")]);
    EXPECT_TRUE(status == "ok" || status == "unsupported" || status == "not_converged" || status == "error") << status;
    if (status == "error") {
      EXPECT_TRUE(method == "sa-c2-shoot" || method == "popiel-noakes") << row[col("error")];
      EXPECT_THAT(row[col("error")],
                  ::testing::AnyOf(::testing::StartsWith("CutLocusError: "),
                                   ::testing::StartsWith("MethodError: popiel-noakes: the forward recursion failed")));
    }
    if (status == "ok") {
      ++ok;
      for (const std::string& m : metric_columns())
        if (!row[col(m)].empty()) {
          const std::optional<double> v = io::parse_number(row[col(m)]);
          EXPECT_TRUE(v && std::isfinite(*v)) << m << " = " << row[col(m)];
        }
    }
  }
  // A grid whose every row failed as "expected" would pass the loop above.
  EXPECT_GE(ok, 1) << "no row of the smoke grid is ok";
}

INSTANTIATE_TEST_SUITE_P(ShippedConfigs, SmokeGrid, ::testing::ValuesIn(shipped_configs()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace riembez::experiments
