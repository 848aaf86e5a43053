// Cooperative interruption (riembez/core/interrupt.hpp): the hook's scope,
// where the methods ask it (the granularity the header documents), and a
// sweep told to stop, which leaves a folder that --resume finishes.
#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "riembez/core/interrupt.hpp"
#include "riembez/experiments/config.hpp"
#include "riembez/experiments/sweep.hpp"
#include "riembez/geometry/manifold.hpp"
#include "riembez/methods/method.hpp"
#include "test_support.hpp"

namespace riembez {
namespace {

namespace fs = std::filesystem;

/// Counts its calls; says stop from call `stop_at` on (0: never).
struct CountingHook {
  int calls = 0;
  int stop_at = 0;
  static bool ask(void* self) {
    auto* h = static_cast<CountingHook*>(self);
    ++h->calls;
    return h->stop_at > 0 && h->calls >= h->stop_at;
  }
};

InterpolationProblem walk(const std::string& spec, int N, double sigma, std::uint64_t seed) {
  InterpolationProblem p;
  p.manifold = make_manifold(spec);
  p.points = testing::random_walk(*p.manifold, N, sigma, seed);
  return p;
}

TEST(Interrupt, WithoutAHookNothingIsAsked) {
  EXPECT_FALSE(interrupt_requested());
  EXPECT_NO_THROW(interruption_point());
}

TEST(Interrupt, ScopesNestAndAStopIsKept) {
  CountingHook outer, inner;
  inner.stop_at = 2;
  const ScopedInterruptHook a(&CountingHook::ask, &outer);
  {
    const ScopedInterruptHook b(&CountingHook::ask, &inner);
    EXPECT_FALSE(interrupt_requested());
    EXPECT_TRUE(interrupt_requested());
    EXPECT_TRUE(interrupt_requested());  // kept: the hook is not asked again
    EXPECT_EQ(inner.calls, 2);
    EXPECT_THROW(interruption_point(), Interrupted);
  }
  EXPECT_FALSE(interrupt_requested());  // the outer hook again
  EXPECT_EQ(outer.calls, 1);
  // Another thread has no hook.
  bool other = true;
  std::thread([&] { other = interrupt_requested(); }).join();
  EXPECT_FALSE(other);
}

TEST(Interrupt, EveryMethodStopsBeforeItBuilds) {
  const MethodRegistry& registry = MethodRegistry::builtin();
  const InterpolationProblem p = walk("SO(3)", 5, 0.5, 1);
  for (const std::string& name : registry.names()) {
    SCOPED_TRACE(name);
    CountingHook stop;
    stop.stop_at = 1;
    const ScopedInterruptHook hook(&CountingHook::ask, &stop);
    EXPECT_THROW((void)registry.get(name).solve(p), Interrupted);
    EXPECT_EQ(stop.calls, 1);
  }
}

// The iterative methods ask again while they solve (every Ceres iteration,
// Newton step, fixed-point solve), and a stop there ends the construction
// with Interrupted rather than a not_converged or returned-start Solution.
// A direct method asks once, before it builds.
TEST(Interrupt, IterativeMethodsAskWhileTheySolveDirectOnesOnce) {
  struct Case {
    const char* method;
    const char* spec;
    int N;
    bool asks_while_solving;
  };
  for (const Case& c : {Case{"msa-ceres", "SO(3)", 6, true}, Case{"riemannian-cubic", "S^2", 5, true},
                        Case{"sa-c2-exact", "SO(3)", 8, true}, Case{"sa-c2-exact", "SPD(3)", 6, true},
                        Case{"rotation-spline", "SO(3)", 8, true}, Case{"squad", "SO(3)", 8, false},
                        Case{"popiel-noakes", "SO(3)", 4, false}, Case{"sa-c1-local", "S^2", 8, false}}) {
    SCOPED_TRACE(std::string(c.method) + " on " + c.spec);
    const Method& method = MethodRegistry::builtin().get(c.method);
    const InterpolationProblem p = walk(c.spec, c.N, 0.3, 3);
    CountingHook count;
    Solution whole;
    {
      const ScopedInterruptHook hook(&CountingHook::ask, &count);
      whole = method.solve(p);
    }
    if (!c.asks_while_solving) {
      EXPECT_EQ(count.calls, 1);
      continue;
    }
    EXPECT_GE(count.calls, 3);
    CountingHook stop;
    stop.stop_at = 2;  // the first question after the one before build()
    const ScopedInterruptHook hook(&CountingHook::ask, &stop);
    EXPECT_THROW((void)method.solve(p), Interrupted);
    EXPECT_EQ(stop.calls, 2);
  }
}

// ------------------------------------------------------------------ sweep --

const char* kSweep = R"(name: interrupt
methods: [sa-c1, sa-c2-exact]
metric_options: {eval_samples: 20}
generator: random-walk
grid:
  N: [8]
  sigma: [0.5]
  seeds: 60
)";

int cell_files(const std::string& dir) {
  int n = 0;
  if (!fs::is_directory(dir + "/cells")) return 0;
  for (const auto& e : fs::directory_iterator(dir + "/cells"))
    n += e.path().extension() == ".csv" && e.path().stem().extension() != ".conv";
  return n;
}

TEST(InterruptSweep, StopsWithItsFinishedCellsWrittenAndResumesToTheWholeTable) {
  using namespace experiments;
  testing::TempDir ref("riembez-test-interrupt"), dir("riembez-test-interrupt");
  const SweepConfig config = parse_config(kSweep, "interrupt.yaml");
  RunOptions o;
  o.jobs = 2;
  o.progress = ProgressMode::Off;
  o.out_dir = ref.path();
  const SweepReport whole = run_sweep(config, o);
  ASSERT_TRUE(whole.complete);
  ASSERT_EQ(whole.cells_total, 60);

  // Asked on this thread: waits for three finished cells, then says stop.
  o.out_dir = dir.path();
  int asked = 0;
  o.interrupted = [&] {
    ++asked;
    while (cell_files(dir.path()) < 3) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return true;
  };
  EXPECT_THROW(run_sweep(config, o), Interrupted);
  EXPECT_EQ(asked, 1);
  const int done = cell_files(dir.path());
  EXPECT_GE(done, 3);
  EXPECT_LT(done, 60);
  EXPECT_FALSE(fs::exists(dir / "table.csv"));
  const nlohmann::json meta = nlohmann::json::parse(testing::slurp(dir / "meta.json"));
  EXPECT_EQ(meta["status"], "interrupted");
  EXPECT_EQ(meta["cells"]["done"], done);

  o.interrupted = nullptr;
  o.resume = true;
  const SweepReport rest = run_sweep(config, o);
  EXPECT_TRUE(rest.complete);
  EXPECT_EQ(rest.cells_skipped, done);
  EXPECT_EQ(rest.cells_run, 60 - done);
  // Every column but the timings, as the uninterrupted run.
  const auto rows = [](const std::string& path) {
    std::vector<std::vector<std::string>> r = parse_csv(testing::slurp(path), path);
    const auto& h = table_columns();
    for (const char* timing : {"eval_ns", "construct_s"}) {
      const auto c = static_cast<std::size_t>(std::find(h.begin(), h.end(), timing) - h.begin());
      for (auto& row : r) row[c].clear();
    }
    return r;
  };
  EXPECT_EQ(rows(dir / "table.csv"), rows(ref / "table.csv"));
}

}  // namespace
}  // namespace riembez
