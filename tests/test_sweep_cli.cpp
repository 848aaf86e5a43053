// `riembez run` and `riembez merge` through the real binary (RIEMBEZ_CLI):
// kill -9 of a running sweep then --resume, shards + merge, --smoke, exit
// codes and the progress lines. The library-level tests are in
// test_sweep.cpp; these check that the CLI wires them as documented.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "riembez/experiments/sweep.hpp"
#include "test_support.hpp"

extern char** environ;

namespace riembez::experiments {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Rows = std::vector<std::vector<std::string>>;

/// Scratch folders of this file: riembez-test-sweep-cli-XXXXXX.
class TempDir : public testing::TempDir {
 public:
  TempDir() : testing::TempDir("riembez-test-sweep-cli") {}
};
using testing::slurp;

/// Starts the CLI with `args`, stdout and stderr to `log`; returns its pid.
pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> all = {RIEMBEZ_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, RIEMBEZ_CLI, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  EXPECT_EQ(rc, 0) << "cannot start " << RIEMBEZ_CLI;
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

struct Result {
  int code;
  std::string output;  // stdout + stderr
};

Result run(const std::vector<std::string>& args, const TempDir& tmp) {
  const std::string log = tmp / "log.txt";
  const int code = wait_exit(spawn(args, log));
  return {code, slurp(log)};
}

Rows without_timings(const std::string& path) {
  Rows rows = parse_csv(slurp(path), path);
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

int finished_cells(const std::string& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir + "/cells", ec)) {
    const std::string name = e.path().filename().string();
    if (name[0] != '.' && name.size() == 16 + 4 && e.path().extension() == ".csv") ++n;
  }
  return n;
}

std::string write_config(const TempDir& tmp, const std::string& name, const std::string& text) {
  const std::string p = tmp / (name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

/// Enough cells (108, SO(3)) to take a few seconds on one core, each a few
/// milliseconds, so that the kills land mid-run.
const char* kLong = R"(name: long
methods: [sa-c1, sa-c2-printed, sa-c2]
metric_options: {eval_samples: 200}
generator: random-walk
grid:
  n: [3]
  N: [8, 16, 24]
  sigma: [0.2, 0.8, 1.6]
  seeds: 12
smoke: {seeds: 1, N: 8, sigma: 0.2, n: 3}
)";

TEST(SweepCli, KillMinus9ThenResumeGivesEveryRowExactlyOnce) {
  TempDir tmp;
  const std::string cfg = write_config(tmp, "long", kLong);
  const std::string ref = tmp / "ref", dir = tmp / "run";
  ASSERT_EQ(run({"run", cfg, "--out", ref, "--jobs", "2"}, tmp).code, 0);
  const int total = 3 * 3 * 12;

  // Kill the real process twice, at different moments, then finish it.
  for (int kill_at : {5, 40}) {
    std::vector<std::string> args = {"run", cfg, "--out", dir, "--jobs", "1"};
    if (kill_at != 5) args.push_back("--resume");
    const pid_t pid = spawn(args, tmp / "kill.log");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (finished_cells(dir) < kill_at && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ::kill(pid, SIGKILL);
    EXPECT_EQ(wait_exit(pid), 128 + SIGKILL);
    const int done = finished_cells(dir);
    EXPECT_GE(done, kill_at);
    ASSERT_LT(done, total) << "the run finished before it was killed: make the config longer";
    EXPECT_FALSE(fs::exists(dir + "/table.csv"));
  }
  const Result resumed = run({"run", cfg, "--out", dir, "--jobs", "2", "--resume"}, tmp);
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_EQ(finished_cells(dir), total);

  const Rows got = without_timings(dir + "/table.csv"), want = without_timings(ref + "/table.csv");
  ASSERT_EQ(got.size(), 1u + total * 3u);
  std::set<std::pair<std::string, std::string>> keys;
  const auto& h = table_columns();
  const std::size_t c_cell = static_cast<std::size_t>(std::find(h.begin(), h.end(), "cell") - h.begin());
  const std::size_t c_method = static_cast<std::size_t>(std::find(h.begin(), h.end(), "method") - h.begin());
  for (std::size_t i = 1; i < got.size(); ++i) {
    EXPECT_EQ(got[i].size(), h.size() - 2) << "torn line " << i;
    EXPECT_TRUE(keys.insert({got[i][c_cell], got[i][c_method]}).second) << "row twice: " << got[i][c_cell];
  }
  EXPECT_EQ(got, want);
}

/// A small sweep (12 cells, well under a second): the interesting kills
/// are in its first milliseconds, before meta.json exists.
const char* kQuick = R"(name: quick
methods: [sa-c1, sa-c2]
metric_options: {eval_samples: 20}
generator: random-walk
grid:
  n: [3]
  N: [4, 6]
  sigma: [0.5, 1.0]
  seeds: 3
)";

TEST(SweepCli, KilledAtAnyMomentIncludingTheFirstMillisecondsResumesToTheUninterruptedTable) {
  TempDir tmp;
  const std::string cfg = write_config(tmp, "quick", kQuick);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run({"run", cfg, "--out", tmp / "ref", "--jobs", "1", "--quiet"}, tmp).code, 0);
  const double whole_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const Rows want = without_timings(tmp / "ref/table.csv");
  ASSERT_EQ(want.size(), 1u + 12u * 2u);

  // Kills at fixed-seed random moments (0 ms, 24 in 0-50 ms, 15 over the
  // whole run), and as soon as each thing a run creates appears (the
  // folder, the marker, the lock, cells/, meta.json, cells.csv): those land
  // in the first milliseconds whatever the machine's speed.
  struct Kill {
    double delay_ms;
    std::string appears;  // kill when this file appears, if not empty
  };
  std::vector<Kill> kills = {{0.0, ""}};
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> early(0.0, 50.0), any(0.0, std::max(60.0, 1.2 * whole_ms));
  for (int k = 0; k < 24; ++k) kills.push_back({early(rng), ""});
  for (int k = 0; k < 15; ++k) kills.push_back({any(rng), ""});
  for (const char* f : {"", ".riembez-owner", ".lock", "cells", "meta.json", "cells.csv"})
    for (int k = 0; k < 2; ++k) kills.push_back({0.0, std::string("/") + f});

  int folder_without_meta = 0;
  for (std::size_t k = 0; k < kills.size(); ++k) {
    const Kill& c = kills[k];
    SCOPED_TRACE("killed after " + std::to_string(c.delay_ms) + " ms" +
                 (c.appears.empty() ? std::string() : " when DIR" + c.appears + " appeared"));
    const std::string dir = tmp / ("run" + std::to_string(k));
    const pid_t pid = spawn({"run", cfg, "--out", dir, "--jobs", "1", "--quiet"}, tmp / "kill.log");
    if (c.appears.empty()) {
      std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(c.delay_ms * 1000.0)));
    } else {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      std::error_code ec;
      while (!fs::exists(dir + c.appears, ec) && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
    ::kill(pid, SIGKILL);
    wait_exit(pid);
    if (fs::exists(dir) && !fs::exists(dir + "/meta.json")) ++folder_without_meta;
    const Result resumed = run({"run", cfg, "--out", dir, "--jobs", "1", "--resume", "--quiet"}, tmp);
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    EXPECT_EQ(without_timings(dir + "/table.csv"), want);
    EXPECT_EQ(finished_cells(dir), 12);
  }
  // Some kills left a folder without meta.json: the case the marker is for.
  EXPECT_GT(folder_without_meta, 0);
}

TEST(SweepCli, ShardsAndMerge) {
  TempDir tmp;
  const std::string cfg = write_config(tmp, "small", R"(name: small
methods: [sa-c1, sa-c2]
metric_options: {eval_samples: 10}
generator: random-walk
grid: {N: [4, 6, 8], sigma: [0.5, 1.0], seeds: 2}
smoke: {N: 4}
)");
  ASSERT_EQ(run({"run", cfg, "--out", tmp / "whole", "--jobs", "2"}, tmp).code, 0);
  for (const char* k : {"1/3", "2/3", "3/3"}) {
    const Result r = run({"run", cfg, "--out", tmp / (std::string("shard") + k[0]), "--shard", k}, tmp);
    ASSERT_EQ(r.code, 0) << r.output;
  }
  const Result m = run({"merge", tmp / "merged", tmp / "shard1", tmp / "shard2", tmp / "shard3"}, tmp);
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_EQ(without_timings(tmp / "merged/table.csv"), without_timings(tmp / "whole/table.csv"));
  EXPECT_TRUE(fs::exists(tmp / "merged/meta.json"));
  EXPECT_TRUE(fs::exists(tmp / "merged/convergence.csv"));
  // an incomplete set of shards is bad input
  const Result bad = run({"merge", tmp / "merged2", tmp / "shard1", tmp / "shard3"}, tmp);
  EXPECT_EQ(bad.code, 2);
  EXPECT_THAT(bad.output, HasSubstr("missing"));
  EXPECT_EQ(run({"run", cfg, "--out", tmp / "x", "--shard", "4/3"}, tmp).code, 2);
}

TEST(SweepCli, BadConfigIsExitCode2NamingFileAndLine) {
  TempDir tmp;
  const std::string cfg = write_config(tmp, "bad", "name: bad\nmethods: [sa-c1]\ngenerator: random-walk\ngrid:\n"
                                                   "  N: 4\n  sigma: -1\n");
  const Result r = run({"run", cfg, "--out", tmp / "out"}, tmp);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr(cfg + ":6"));
  EXPECT_THAT(r.output, HasSubstr("grid.sigma"));
  EXPECT_FALSE(fs::exists(tmp / "out/table.csv"));
  const Result missing = run({"run", tmp / "nope.yaml"}, tmp);
  EXPECT_EQ(missing.code, 2);
}

TEST(SweepCli, MaxCellsAndAnOutputOutsideTheTreeAreExitCode2WithNothingWritten) {
  TempDir tmp;
  const std::string cfg = write_config(tmp, "four", "name: four\nmethods: [sa-c1]\ngenerator: random-walk\n"
                                                    "grid: {N: [4, 5], sigma: [0.5, 1]}\n");
  Result r = run({"run", cfg, "--out", tmp / "out", "--max-cells", "3"}, tmp);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(cfg + ":4: the grid has 4 cells, more than the cap of 3"));
  EXPECT_FALSE(fs::exists(tmp / "out"));
  r = run({"run", cfg, "--out", tmp / "smoke", "--max-cells", "0"}, tmp);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--max-cells"));
  EXPECT_EQ(run({"run", cfg, "--out", tmp / "out", "--max-cells", "4", "--quiet"}, tmp).code, 0);

  // output: absolute or above the working tree, without --out.
  const std::string abs_out = tmp / "abs";
  const std::string up = "riembez-test-must-not-exist-" + std::to_string(::getpid());
  for (const std::string& out : {abs_out, "../" + up}) {
    SCOPED_TRACE(out);
    const std::string c = write_config(tmp, "out", "name: out\nmethods: [sa-c1]\ngenerator: paper-fig1\n"
                                                   "output: " + out + "\n");
    r = run({"run", c, "--quiet"}, tmp);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr(c + ":4: output: '" + out + "'"));
    EXPECT_THAT(r.output, HasSubstr("--out"));
    EXPECT_FALSE(fs::exists(out));
    // --out chooses the folder: the config's output is not used.
    r = run({"run", c, "--quiet", "--out", tmp / "chosen"}, tmp);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_FALSE(fs::exists(out));
    fs::remove_all(tmp / "chosen");
  }
}

TEST(SweepCli, RerunAsksForResumeAndProgressIsPlainWithoutATerminal) {
  TempDir tmp;
  const std::string cfg = write_config(tmp, "tiny", "name: tiny\nmethods: [sa-c1]\ngenerator: random-walk\n"
                                                    "grid: {N: [4, 5], sigma: 0.5}\nsmoke: {N: 4}\n");
  const Result first = run({"run", cfg, "--out", tmp / "out"}, tmp);
  ASSERT_EQ(first.code, 0) << first.output;
  // stderr is a file here: plain lines, no \r redraws, and a final line
  EXPECT_THAT(first.output, HasSubstr("[run] 2/2 cells done"));
  EXPECT_EQ(first.output.find('\r'), std::string::npos);
  const Result again = run({"run", cfg, "--out", tmp / "out"}, tmp);
  EXPECT_EQ(again.code, 2);
  EXPECT_THAT(again.output, HasSubstr("--resume"));
  EXPECT_EQ(run({"run", cfg, "--out", tmp / "out", "--resume"}, tmp).code, 0);
}

TEST(SweepCli, SmokeRunsTheSmokeGrid) {
  TempDir tmp;
  const Result r =
      run({"run", std::string(RIEMBEZ_SOURCE_DIR) + "/configs/paper.yaml", "--smoke", "--out", tmp / "smoke"}, tmp);
  ASSERT_EQ(r.code, 0) << r.output;
  const Rows t = parse_csv(slurp(tmp / "smoke/table.csv"), "table.csv");
  ASSERT_GT(t.size(), 1u);
  // a small grid: every cell has one row per method
  std::set<std::string> cells, methods;
  for (std::size_t i = 1; i < t.size(); ++i) cells.insert(t[i][2]), methods.insert(t[i][11]);
  EXPECT_EQ(t[0][2], "cell");
  EXPECT_EQ(t[0][11], "method");
  EXPECT_LE(cells.size(), 12u);
  EXPECT_EQ(t.size() - 1, cells.size() * methods.size());
}

}  // namespace
}  // namespace riembez::experiments
