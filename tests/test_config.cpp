// Sweep configs (lib/experiments/config): parsing, every error case naming
// the key and the line, ranges, grid expansion (counts, order, stable ids),
// shards, smoke grids, `base:` inheritance and the config hash.
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "riembez/core/error.hpp"
#include "riembez/experiments/config.hpp"
#include "test_support.hpp"

namespace riembez::experiments {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

/// Scratch folders of this file: riembez-test-config-XXXXXX.
class TempDir : public ::riembez::testing::TempDir {
 public:
  TempDir() : ::riembez::testing::TempDir("riembez-test-config") {}
};

const char* kMinimal = R"(name: t
methods: [sa-c1, sa-c2]
generator: random-walk
grid:
  N: [4, 8]
  sigma: [0.5]
)";

/// Parses `yaml` as "cfg.yaml" and expects an InputError at cfg.yaml:LINE
/// whose message contains every `parts`.
void expect_error(const std::string& yaml, int line, const std::vector<std::string>& parts) {
  SCOPED_TRACE(yaml);
  try {
    parse_config(yaml, "cfg.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "cfg.yaml:" + std::to_string(line)) << e.what();
    for (const std::string& p : parts) EXPECT_THAT(e.problem(), HasSubstr(p)) << e.what();
  }
}

// ------------------------------------------------------------- parsing ----

TEST(Config, MinimalConfigGetsSeededDefaults) {
  const SweepConfig c = parse_config(kMinimal, "cfg.yaml");
  EXPECT_EQ(c.name, "t");
  EXPECT_EQ(c.family, "SO");
  ASSERT_EQ(c.methods.size(), 2u);
  EXPECT_EQ(c.methods[0].name, "sa-c1");
  EXPECT_EQ(c.methods[0].label, "sa-c1");
  ASSERT_EQ(c.studies.size(), 1u);
  const StudySpec& s = c.studies[0];
  EXPECT_EQ(s.name, "main");
  EXPECT_EQ(s.generator.kind, GeneratorKind::RandomWalk);
  EXPECT_EQ(s.grid.n, std::vector<int>({3}));
  EXPECT_EQ(s.grid.N, std::vector<int>({4, 8}));
  EXPECT_EQ(s.grid.seeds, std::vector<std::uint64_t>({1}));
  EXPECT_TRUE(s.grid.h.empty());
  EXPECT_EQ(c.metrics, metric_columns());  // default: all
  EXPECT_EQ(c.default_output(), "results/t");
  // default smoke grid: the first value of every axis
  EXPECT_EQ(s.smoke.N, std::vector<int>({4}));
  EXPECT_EQ(s.smoke.sigma, std::vector<double>({0.5}));
}

TEST(Config, NameDefaultsToTheFileStem) {
  const SweepConfig c = parse_config("methods: sa-c1\ngenerator: paper-fig1\n", "dir/my-sweep.yaml");
  EXPECT_EQ(c.name, "my-sweep");
  EXPECT_EQ(c.default_output(), "results/my-sweep");
}

TEST(Config, MethodLabelsAndOptions) {
  const SweepConfig c = parse_config(R"(name: t
methods:
  - sa-c1
  - name: sa-c2-exact
    label: sa-c2-exact-tuned
    options: {tolerance: 1e-8, max_iterations: 50}
generator: paper-fig1
)",
                                     "cfg.yaml");
  ASSERT_EQ(c.methods.size(), 2u);
  EXPECT_EQ(c.methods[1].name, "sa-c2-exact");
  EXPECT_EQ(c.methods[1].label, "sa-c2-exact-tuned");
  EXPECT_EQ(c.methods[1].options.get_string("tolerance", ""), "1e-8");
  EXPECT_EQ(c.methods[1].options.get_int("max_iterations", 0), 50);
}

TEST(Config, MethodEndsAndEndVelocities) {
  const SweepConfig c = parse_config(R"(name: t
methods:
  - name: sa-c2-exact
    label: natural
    ends: natural
  - name: sa-c2-exact
    label: clamped
    ends: clamped
    end_velocities: [0, 1, 0, -1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0]
generator: paper-fig1
)",
                                     "cfg.yaml");
  ASSERT_EQ(c.methods.size(), 2u);
  EXPECT_EQ(c.methods[0].ends, EndKind::Natural);
  EXPECT_EQ(c.methods[1].ends, EndKind::Clamped);
  EXPECT_EQ(c.methods[1].end_velocities, "0,1,0,-1,0,0,0,0,0,0,0,1,0,0,0,0,-1,0");
  expect_error("name: t\nmethods:\n  - name: sa-c1-local\n    ends: natural\ngenerator: paper-fig1\n", 4,
               {"cannot honour ends 'natural'"});
  expect_error("name: t\nmethods:\n  - name: sa-c2-exact\n    ends: loose\ngenerator: paper-fig1\n", 4,
               {"expected paper, natural, clamped or periodic"});
  expect_error("name: t\nmethods:\n  - name: sa-c2-exact\n    ends: clamped\ngenerator: paper-fig1\n", 3,
               {"needs end_velocities"});
}

TEST(Config, MetricsSubsetKeepsTheFixedOrderAndTurnsOffTiming) {
  const SweepConfig c =
      parse_config("name: t\nmethods: sa-c1\ngenerator: paper-fig1\nmetrics: [msa, interp_err_max]\n", "cfg.yaml");
  EXPECT_EQ(c.metrics, std::vector<std::string>({"interp_err_max", "msa"}));
  EXPECT_EQ(c.metric_options.eval_samples, 0);  // eval_ns not wanted: not measured
}

// ------------------------------------------------- errors: key and line ---

TEST(ConfigErrors, UnknownTopLevelKey) {
  expect_error("name: t\nmethods: sa-c1\ngenerator: paper-fig1\ngrids: {}\n", 4, {"grids", "unknown key", "grid"});
}

TEST(ConfigErrors, UnknownGridKey) {
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: 4\n  sigma: 1\n  M: 3\n", 7,
               {"grid.M", "unknown key"});
}

TEST(ConfigErrors, WrongTypes) {
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: abc\n  sigma: 1\n", 5,
               {"grid.N", "expected an integer", "abc"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: 4.5\n  sigma: 1\n", 5,
               {"grid.N", "expected an integer"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: \"4\"\n  sigma: 1\n", 5,
               {"grid.N", "expected an integer"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: 4\n  sigma: [0.5, big]\n", 6,
               {"grid.sigma[1]", "expected a number", "big"});
  expect_error("name: t\nmethods: {sa-c1: 1}\ngenerator: paper-fig1\n", 2, {"methods", "a non-empty list"});
  expect_error("name: t\nmethods:\n  - label: x\ngenerator: paper-fig1\n", 3, {"methods[0]", "missing key 'name'"});
  expect_error("name: t\nmethods: sa-c1\ngenerator:\n  kind: random-walk\n  random_start: maybe\ngrid: {N: 4, sigma: 1}\n",
               5, {"generator.random_start", "true or false"});
  expect_error("name: t\nmethods:\n  - name: sa-c1\n    options: {x: [1, 2]}\ngenerator: paper-fig1\n", 4,
               {"methods[0].options.x", "expected a text value"});
  expect_error("name: [t]\nmethods: sa-c1\ngenerator: paper-fig1\n", 1, {"name", "expected a text value"});
}

TEST(ConfigErrors, UnknownMethodOptionKeyNamesTheKeyItsLineAndTheKnownKeys) {
  // A misspelt key would otherwise be ignored and the default used.
  expect_error("name: t\nmethods:\n  - sa-c1\n  - name: msa-ceres\n    options:\n      max_iterations: 3\n"
               "      samples_per_segmnet: 4\ngenerator: paper-fig1\n",
               7,
               {"methods[1].options.samples_per_segmnet", "unknown option 'samples_per_segmnet' of msa-ceres",
                "samples_per_segment", "discretisation", "num_threads"});
  expect_error("name: t\nmethods:\n  - name: sa-c1\n    options: {window: 4}\ngenerator: paper-fig1\n", 4,
               {"unknown option 'window' of sa-c1", "it has no options"});
  // The same key is fine on the method that reads it.
  EXPECT_NO_THROW(
      parse_config("name: t\nmethods:\n  - name: sa-c1-local\n    options: {window: 4}\ngenerator: paper-fig1\n",
                   "cfg.yaml"));
}

TEST(ConfigErrors, ImpossibleValues) {
  const std::string head = "name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n";
  expect_error(head + "  N: 0\n  sigma: 1\n", 5, {"grid.N", ">= 1", "got 0"});
  expect_error(head + "  N:\n    - 3\n    - -2\n  sigma: 1\n", 7, {"grid.N", ">= 1", "got -2"});
  expect_error(head + "  N: 4\n  sigma: -0.1\n", 6, {"grid.sigma", ">= 0", "-0.1"});
  expect_error(head + "  n: [3, 1]\n  N: 4\n  sigma: 1\n", 5, {"grid.n", ">= 2", "SO(n)"});
  expect_error(head + "  N: 4\n  sigma: 1\n  seeds: 0\n", 7, {"grid.seeds", "count"});
  expect_error(head + "  N: [4, 4]\n  sigma: 1\n", 5, {"grid.N", "appears twice"});
  expect_error(head + "  N: 4\n  sigma: nan\n", 6, {"grid.sigma", "finite"});
  // R^1 is fine where SO(1) is not
  EXPECT_NO_THROW(parse_config("name: t\nmanifold: R\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  n: 1\n  N: 4\n"
                               "  sigma: 1\n",
                               "cfg.yaml"));
  expect_error("name: t\nmanifold: Q\nmethods: sa-c1\ngenerator: paper-fig1\n", 2, {"manifold", "expected a family", "Gr(n,k)"});
  expect_error("name: t\nmanifold: [S^2, S^2]\nmethods: sa-c1\ngenerator: paper-fig1\n", 2, {"manifold", "twice"});
  expect_error("name: t\nmanifold: [S^2]\nmethods: sa-c1\ngenerator: {kind: random-walk}\ngrid: {n: [2], N: [4], sigma: [0.1]}\n",
               5, {"no n axis"});
  expect_error("name: a b\nmethods: sa-c1\ngenerator: paper-fig1\n", 1, {"name", "not a valid name"});
}

TEST(ConfigErrors, UnknownMethodListsTheKnownOnes) {
  expect_error("name: t\nmethods:\n  - sa-c1\n  - sa-c3\ngenerator: paper-fig1\n", 4,
               {"methods[1]", "unknown method 'sa-c3'", "sa-c1", "sa-c2-printed", "sa-c2"});
  expect_error("name: t\nmethods: []\ngenerator: paper-fig1\n", 2, {"methods", "non-empty"});
  expect_error("name: t\ngenerator: paper-fig1\n", 1, {"methods", "missing"});
  expect_error("name: t\nmethods: [sa-c1, sa-c1]\ngenerator: paper-fig1\n", 2, {"methods[1]", "appears twice"});
}

TEST(ConfigErrors, UnknownGeneratorAndAxesThatDoNotApply) {
  expect_error("name: t\nmethods: sa-c1\ngenerator: brownian\n", 3,
               {"generator", "unknown generator 'brownian'", "random-walk", "smooth", "file", "paper-fig1"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: {kind: walk}\n", 3, {"generator.kind", "unknown generator"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: 4\n  sigma: 1\n  h: 0.1\n", 7,
               {"grid.h", "does not apply", "random-walk"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: paper-fig1\ngrid:\n  N: 4\n", 5,
               {"grid.N", "does not apply", "one cell"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: {kind: smooth, speed: 1, spin: 2}\ngrid: {N: 4, h: 0.1}\n", 3,
               {"generator.spin", "unknown key"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: file\n", 3, {"generator", "needs a path"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: {kind: file, path: /nonexistent/x.csv}\n", 3,
               {"generator.path", "cannot read"});
  expect_error("name: t\nmanifold: R\nmethods: sa-c1\ngenerator: paper-fig1\n", 4, {"generator", "SO(3)"});
}

TEST(ConfigErrors, MissingAxes) {
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: 4\n", 5, {"grid.sigma", "missing"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: smooth\ngrid:\n  N: 4\n", 5, {"grid.h", "missing"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\n", 1, {"grid.N", "missing"});
}

TEST(ConfigErrors, BadRanges) {
  const std::string head = "name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  sigma: 1\n";
  expect_error(head + "  N: {from: 8, to: 4, step: 2}\n", 6, {"grid.N.step", "point from"});
  expect_error(head + "  N: {from: 4, to: 8, stride: 2}\n", 6, {"grid.N.stride", "unknown key"});
  expect_error(head + "  N: {from: 4, step: 2}\n", 6, {"grid.N", "'from' and 'to'"});
  expect_error(head + "  N: {from: 4, to: 64, factor: 0.5}\n", 6, {"grid.N.factor", "> 1"});
  expect_error(head + "  N: {from: 4, to: 64, step: 2, factor: 2}\n", 6, {"grid.N", "not both"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: 4\n  sigma: {from: 0, to: 1}\n", 6,
               {"grid.sigma", "needs 'step' or 'factor'"});
}

TEST(ConfigErrors, YamlStructure) {
  expect_error("name: t\nmethods: [sa-c1\ngenerator: paper-fig1\n", 3, {"not valid YAML"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: paper-fig1\nname: u\n", 4, {"duplicate key 'name'"});
  expect_error("- a\n- b\n", 1, {"a map of keys"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: paper-fig1\nstudies:\n  - name: a\n    generator: paper-fig1\n", 3,
               {"generator", "not both"});
  expect_error("name: t\nmethods: sa-c1\nstudies:\n  - name: a\n    generator: paper-fig1\n  - name: a\n"
               "    generator: paper-fig1\n",
               6, {"studies[1]", "appears twice"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: paper-fig1\nmetrics: [msa, jerk]\n", 4,
               {"metrics[1]", "unknown metric 'jerk'", "interp_err_max"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: paper-fig1\nmetric_options: {eval_samples: -1}\n", 4,
               {"metric_options.eval_samples"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid: {N: 4, sigma: 1}\nsmoke: {N: 0}\n", 5,
               {"smoke.N", ">= 1"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid: {N: 4, sigma: 1}\nsmoke: {h: 1}\n", 5,
               {"smoke.h", "does not apply"});
}

TEST(ConfigErrors, SpanMustGiveAWholeN) {
  expect_error("name: t\nmethods: sa-c1\ngenerator: {kind: smooth, span: 1}\ngrid:\n  h: [0.5, 0.3]\n", 5,
               {"grid.h", "whole number"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: {kind: smooth, span: 1}\ngrid:\n  h: 0.5\n  N: 4\n", 6,
               {"grid.N", "does not apply", "span / h"});
}

// --------------------------------------------------------------- ranges ---

TEST(ConfigRanges, ArithmeticAndGeometric) {
  const SweepConfig c = parse_config(R"(name: t
methods: sa-c1
generator: random-walk
grid:
  n: {from: 2, to: 8}
  N: {from: 3, to: 12, step: 3}
  sigma: {from: 0.05, to: 2.5, step: 0.05}
  seeds: 3
)",
                                     "cfg.yaml");
  const GridSpec& g = c.studies[0].grid;
  EXPECT_EQ(g.n, std::vector<int>({2, 3, 4, 5, 6, 7, 8}));  // integer step defaults to 1
  EXPECT_EQ(g.N, std::vector<int>({3, 6, 9, 12}));
  ASSERT_EQ(g.sigma.size(), 50u);
  EXPECT_EQ(g.sigma[1], 0.1);  // decimal values, not 0.1 + rounding
  EXPECT_EQ(g.sigma[2], 0.15);
  EXPECT_EQ(g.sigma.back(), 2.5);
  EXPECT_EQ(g.seeds, std::vector<std::uint64_t>({1, 2, 3}));  // a count: 1..k

  const SweepConfig d = parse_config(R"(name: t
methods: sa-c1
generator: smooth
grid:
  N: {from: 4, to: 64, factor: 2}
  h: {from: 0.5, to: 0.015625, factor: 0.5}
  seeds: [7, 3]
  n: {from: 6, to: 2, step: -2}
)",
                                     "cfg.yaml");
  const GridSpec& h = d.studies[0].grid;
  EXPECT_EQ(h.N, std::vector<int>({4, 8, 16, 32, 64}));
  EXPECT_EQ(h.h, std::vector<double>({0.5, 0.25, 0.125, 0.0625, 0.03125, 0.015625}));
  EXPECT_EQ(h.seeds, std::vector<std::uint64_t>({7, 3}));  // a list: as given
  EXPECT_EQ(h.n, std::vector<int>({6, 4, 2}));

  // integer geometric ranges round and drop repeats
  const SweepConfig e = parse_config(
      "name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: {from: 3, to: 20, factor: 1.5}\n  sigma: 1\n",
      "cfg.yaml");
  EXPECT_EQ(e.studies[0].grid.N, std::vector<int>({3, 5, 7, 10, 15}));
}

// ------------------------------------------------------ grid expansion ----

TEST(GridExpansion, CountOrderAndIndices) {
  const SweepConfig c = parse_config(R"(name: t
methods: [sa-c1]
generator: random-walk
grid:
  n: [3, 4]
  N: [4, 8, 16]
  sigma: [0.1, 0.5]
  seeds: 2
)",
                                     "cfg.yaml");
  const std::vector<Cell> cells = expand_grid(c);
  ASSERT_EQ(cells.size(), 2u * 3u * 2u * 2u);
  for (std::size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(cells[i].index, static_cast<int>(i));
  // n outermost, then N, sigma, seed fastest
  EXPECT_EQ(cells[0].n, 3);
  EXPECT_EQ(cells[0].N, 4);
  EXPECT_EQ(*cells[0].sigma, 0.1);
  EXPECT_EQ(*cells[0].seed, 1u);
  EXPECT_EQ(*cells[1].seed, 2u);
  EXPECT_EQ(*cells[2].sigma, 0.5);
  EXPECT_EQ(cells[4].N, 8);
  EXPECT_EQ(cells[12].n, 4);
  EXPECT_EQ(cells[12].manifold, "SO(4)");
  EXPECT_FALSE(cells[0].h.has_value());
  std::set<std::string> ids;
  for (const Cell& cell : cells) {
    EXPECT_EQ(cell.id.size(), 16u);
    ids.insert(cell.id);
  }
  EXPECT_EQ(ids.size(), cells.size());
}

TEST(GridExpansion, IdsSurviveAddingAMethodOrAGridValue) {
  const std::vector<Cell> a = expand_grid(parse_config(kMinimal, "cfg.yaml"));
  const std::vector<Cell> b = expand_grid(parse_config(R"(name: other-name
methods: [sa-c2-printed, sa-c1, sa-c2]
generator: random-walk
grid:
  N: [2, 4, 8]
  sigma: [0.5]
)",
                                                       "cfg.yaml"));
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(a[0].id, b[1].id);  // N = 4, at another index now
  EXPECT_EQ(a[1].id, b[2].id);
  EXPECT_NE(b[0].id, b[1].id);
  // and ids depend on the data: another generator parameter, another id
  const std::vector<Cell> c = expand_grid(parse_config(
      "name: t\nmethods: sa-c1\ngenerator: {kind: random-walk, random_start: true}\ngrid: {N: [4, 8], sigma: 0.5}\n",
      "cfg.yaml"));
  EXPECT_NE(a[0].id, c[0].id);
}

TEST(GridExpansion, StudiesFileAndPaperFig1) {
  const std::string data = std::string(RIEMBEZ_SOURCE_DIR) + "/configs/data/paper-fig1.csv";
  const SweepConfig c = parse_config(R"(name: t
methods: sa-c1
studies:
  - name: fig1
    generator: paper-fig1
  - name: user
    generator: {kind: file, path: )" + data + R"(}
  - name: walk
    generator: random-walk
    grid: {N: [4, 5], sigma: 1}
    smoke: {N: 5}
  - name: conv
    generator: {kind: smooth, span: 2}
    grid: {h: [0.5, 0.25], n: [2, 3]}
)",
                                     "cfg.yaml");
  const std::vector<Cell> cells = expand_grid(c);
  ASSERT_EQ(cells.size(), 1u + 1u + 2u + 4u);
  EXPECT_EQ(cells[0].study, 0);
  EXPECT_EQ(cells[0].manifold, "SO(3)");
  EXPECT_EQ(cells[0].N, 3);
  EXPECT_EQ(cells[1].study, 1);
  EXPECT_EQ(cells[1].N, 3);  // four rotations in the file
  EXPECT_EQ(cells[2].study, 2);
  EXPECT_EQ(cells[4].N, 4);  // span 2 / h 0.5
  EXPECT_EQ(cells[5].N, 8);
  EXPECT_EQ(cells[6].manifold, "SO(3)");
  // the Fig. 1 study and the same data from the file are different cells
  EXPECT_NE(cells[0].id, cells[1].id);

  const std::vector<Cell> smoke = expand_grid(smoke_variant(c));
  ASSERT_EQ(smoke.size(), 1u + 1u + 1u + 1u);
  EXPECT_EQ(smoke[2].N, 5);
  EXPECT_EQ(*smoke[3].h, 0.5);
  EXPECT_EQ(smoke[3].n, 2);
}

TEST(GridExpansion, AStudyCanNameItsOwnManifold) {
  // A convergence config comparing spaces: SO(n) sized by n (the config's
  // family), then S^2 and SPD(3) with a grid of their own.
  const char* text = R"(name: t
methods: sa-c1
manifold: SO
studies:
  - name: so
    generator: {kind: smooth, span: 2}
    grid: {n: [2, 3], h: [0.5, 0.25]}
  - name: curved
    manifold: [S^2, SPD(3)]
    generator: {kind: smooth, span: 2}
    grid: {h: [0.5, 0.25, 0.125]}
    smoke: {h: 0.5}
  - name: flat
    manifold: R
    generator: random-walk
    grid: {n: 4, N: 3, sigma: 1}
)";
  const SweepConfig c = parse_config(text, "cfg.yaml");
  ASSERT_EQ(c.studies.size(), 3u);
  EXPECT_FALSE(c.studies[0].own_manifold);
  EXPECT_EQ(c.studies[0].family, "SO");
  EXPECT_TRUE(c.studies[1].own_manifold);
  EXPECT_EQ(c.studies[1].family, "");
  EXPECT_EQ(c.studies[1].specs, (std::vector<std::string>{"S^2", "SPD(3)"}));
  EXPECT_EQ(c.studies[2].family, "R");
  const std::vector<Cell> cells = expand_grid(c);
  ASSERT_EQ(cells.size(), 4u + 6u + 1u);
  EXPECT_EQ(count_cells(c), 11.0);
  EXPECT_EQ(cells[0].manifold, "SO(2)");
  EXPECT_EQ(cells[3].manifold, "SO(3)");
  EXPECT_EQ(cells[4].manifold, "S^2");
  EXPECT_EQ(cells[4].n, 2);
  EXPECT_EQ(cells[6].N, 16);  // span 2 / h 0.125
  EXPECT_EQ(cells[7].manifold, "SPD(3)");
  EXPECT_EQ(cells[7].n, 3);
  EXPECT_EQ(cells[10].manifold, "R^4");
  EXPECT_EQ(expand_grid(smoke_variant(c)).size(), 1u + 2u + 1u);  // the first n and h; both specs
  // The resolved JSON names a study's manifold only when the study gives one
  // (configs without one keep their hash).
  const nlohmann::json j = nlohmann::json::parse(resolved_config_json(c));
  EXPECT_FALSE(j["studies"][0].contains("manifold"));
  EXPECT_EQ(j["studies"][1]["manifold"], nlohmann::json({"S^2", "SPD(3)"}));
  EXPECT_EQ(j["studies"][2]["manifold"], "R");
  EXPECT_EQ(j["manifold"], "SO");
  // A cell's id depends on its data only: the same study under a top-level
  // manifold gives the same ids.
  const SweepConfig top = parse_config(R"(name: t
methods: sa-c1
manifold: [S^2, SPD(3)]
studies:
  - name: curved
    generator: {kind: smooth, span: 2}
    grid: {h: [0.5, 0.25, 0.125]}
)",
                                       "cfg.yaml");
  const std::vector<Cell> same = expand_grid(top);
  ASSERT_EQ(same.size(), 6u);
  EXPECT_EQ(count_cells(top), 6.0);  // a list of specs is the manifold axis, with no n axis to multiply
  for (int k = 0; k < 6; ++k) EXPECT_EQ(same[k].id, cells[4 + k].id) << k;
  // Giving a study its own manifold is a different sweep.
  EXPECT_NE(config_hash(c), config_hash(parse_config(std::string(text).replace(std::string(text).find("[S^2, SPD(3)]"),
                                                                                13, "[S^2]"),
                                                     "cfg.yaml")));
}

TEST(ConfigErrors, BadStudyManifoldsNameTheKeyAndTheLine) {
  const std::string head = "name: t\nmethods: sa-c1\nstudies:\n  - name: a\n    generator: {kind: smooth, span: 2}\n"
                           "    grid: {h: 0.5}\n  - name: b\n";
  const std::string gen = "    generator: {kind: smooth, span: 2}\n    grid: {h: 0.5}\n";
  expect_error(head + "    manifold: Q\n" + gen, 8, {"studies[1].manifold", "expected a family", "got 'Q'"});
  expect_error(head + "    manifold: [S^2, T^2]\n" + gen, 8, {"studies[1].manifold[1]", "expected a family", "T^2"});
  expect_error(head + "    manifold: [S^2, S^2]\n" + gen, 8, {"studies[1].manifold", "listed twice"});
  expect_error(head + "    manifold: []\n" + gen, 8, {"studies[1].manifold", "empty list"});
  expect_error(head + "    manifold: {S: 2}\n" + gen, 8, {"studies[1].manifold", "expected a text value"});
  expect_error(head + "    manifold: SPD(0)\n" + gen, 8, {"studies[1].manifold", "SPD(0)"});
  // The study's own manifold governs its axes and generators.
  expect_error(head + "    manifold: S^2\n    generator: {kind: smooth, span: 2}\n    grid: {n: [2], h: 0.5}\n", 10,
               {"studies[1].grid.n", "no n axis"});
  expect_error(head + "    manifold: S^2\n    generator: paper-fig1\n", 9, {"studies[1].generator", "manifold: SO"});
  expect_error(head + "    manifold: S\n" + gen.substr(0, gen.find("    grid")) + "    grid: {n: 0, h: 0.5}\n", 10,
               {"studies[1].grid.n", ">= 1"});
  // The short form has no studies: its manifold is the top-level key.
  expect_error("name: t\nmethods: sa-c1\ngenerator: paper-fig1\nstudy_manifold: S^2\n", 4, {"unknown key"});
}

TEST(GridExpansion, FileGeneratorOnTheSpaceTheStudyNames) {
  TempDir dir;
  // Three points on S^2 (unit vectors), one per line.
  const std::string data = dir.write("dirs.csv", "1,0,0\n0.8,0.6,0\n0.6,0.48,0.64\n");
  const SweepConfig c = parse_config("name: t\nmethods: sa-c1\nmanifold: S^2\ngenerator: {kind: file, path: " + data +
                                         "}\n",
                                     "cfg.yaml");
  const std::vector<Cell> cells = expand_grid(c);
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0].manifold, "S^2");
  EXPECT_EQ(cells[0].N, 2);
  EXPECT_EQ(cells[0].n, 2);
  // The reader checks the points on the named space: these are not unit
  // vectors of S^3's ambient R^4 (wrong count) ...
  try {
    parse_config("name: t\nmethods: sa-c1\nmanifold: S^3\ngenerator: {kind: file, path: " + data + "}\n", "cfg.yaml");
    ADD_FAILURE() << "3 numbers per line read as S^3";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), data + ":1") << e.what();
    EXPECT_THAT(e.problem(), HasSubstr("data of cfg.yaml:4")) << e.what();
  }
  // ... and a family sized by n, or a list of spaces, is refused by name.
  expect_error("name: t\nmethods: sa-c1\nmanifold: S\ngenerator: {kind: file, path: " + data + "}\n", 4,
               {"generator", "one spec such as S^2"});
  expect_error("name: t\nmethods: sa-c1\nmanifold: [S^2, S^3]\ngenerator: {kind: file, path: " + data + "}\n", 4,
               {"generator", "not a list"});
}

TEST(ConfigErrors, TheCliExitsWith2OnABadStudyManifold) {
  TempDir dir;
  const std::string cfg = dir.write("bad.yaml", R"(name: bad
methods: sa-c1
studies:
  - name: a
    manifold: [S^2, SO(1)]
    generator: {kind: smooth, span: 2}
    grid: {h: 0.5}
)");
  const std::string out = dir / "out", err = dir / "stderr";
  const std::string cmd = std::string("'") + RIEMBEZ_CLI + "' run '" + cfg + "' --quiet --out '" + out + "' 2> '" + err +
                          "' > /dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << cmd;
  EXPECT_EQ(WEXITSTATUS(status), 2) << cmd;
  std::ifstream in(err);
  const std::string message((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(message, AllOf(HasSubstr(cfg + ":5: studies[0].manifold[1]: "), HasSubstr("SO(1)")));
  EXPECT_FALSE(std::filesystem::exists(out + "/table.csv"));
}

TEST(GridExpansion, ShardsPartitionTheCells) {
  const SweepConfig c = parse_config(
      "name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid: {N: [4, 5, 6, 7], sigma: [0.1, 0.2], seeds: 3}\n",
      "cfg.yaml");
  const std::vector<Cell> cells = expand_grid(c);
  ASSERT_EQ(cells.size(), 24u);
  std::multiset<int> seen;
  for (int K = 1; K <= 5; ++K)
    for (const Cell& cell : shard_cells(cells, K, 5)) {
      EXPECT_EQ(cell.index % 5, K - 1);
      seen.insert(cell.index);
    }
  ASSERT_EQ(seen.size(), cells.size());
  for (int i = 0; i < 24; ++i) EXPECT_EQ(seen.count(i), 1u);
  EXPECT_THROW(shard_cells(cells, 0, 3), InputError);
  EXPECT_THROW(shard_cells(cells, 4, 3), InputError);
}

// ------------------------------------------------------ hostile configs ---

TEST(ConfigHostile, AGridOverTheCellCapIsRefusedAtTheGridsLine) {
  // 1000 x 1000 x 2 = 2e6 cells: refused before the grid is expanded.
  const std::string text = "name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: {from: 1, to: 1000}\n"
                           "  sigma: {from: 0.001, to: 1, step: 0.001}\n  seeds: 2\n";
  const SweepConfig c = parse_config(text, "cfg.yaml");
  EXPECT_EQ(count_cells(c), 2e6);
  try {
    check_cell_count(c, kDefaultMaxCells);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "cfg.yaml:4");
    EXPECT_THAT(e.problem(), AllOf(HasSubstr("2000000 cells"), HasSubstr("cap of 1000000"), HasSubstr("--max-cells")));
  }
  EXPECT_NO_THROW(check_cell_count(c, 2e6));
  // An axis product beyond 32-bit integers: 1e12 cells.
  const SweepConfig huge = parse_config(
      "name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: {from: 1, to: 1000000}\n"
      "  sigma: 1\n  seeds: {from: 1, to: 1000000}\n",
      "cfg.yaml");
  EXPECT_EQ(count_cells(huge), 1e12);
  EXPECT_THROW(check_cell_count(huge, kDefaultMaxCells), InputError);
  // The smoke grid is what a --smoke run counts, at the smoke: line.
  const SweepConfig sm = smoke_variant(parse_config(std::string(kMinimal) + "smoke: {N: {from: 1, to: 2000}}\n", "cfg.yaml"));
  try {
    check_cell_count(sm, 1000);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "cfg.yaml:7");
    EXPECT_THAT(e.problem(), HasSubstr("the smoke grid has 2000 cells"));
  }
}

TEST(ConfigHostile, AGeometricRangeThatDoesNotAdvanceIsRefusedQuickly) {
  // A factor within 1e-10 of 1 takes 2e11 steps (on an integer axis, whose
  // rounded repeats are dropped, the list would not even grow).
  const std::string head = "name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  sigma: 1\n";
  expect_error(head + "  N: {from: 1, to: 1000000000, factor: 1.0000000001}\n", 6,
               {"grid.N.factor", "does not advance", "more than a million steps"});
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: 4\n"
               "  sigma: {from: 0.1, to: 1, factor: 1.0000000000000002}\n",
               6, {"grid.sigma.factor", "does not advance"});
  // A factor that advances is fine, including one that rounds to repeats.
  EXPECT_EQ(parse_config(head + "  N: {from: 1, to: 3, factor: 1.2}\n", "cfg.yaml").studies[0].grid.N,
            std::vector<int>({1, 2, 3}));
}

TEST(ConfigHostile, DuplicateChecksAreNotQuadratic) {
  // A million-value axis and a map of 100000 keys: a pairwise check would
  // take 5e11 and 5e9 comparisons (minutes); sorted, a few seconds, most of
  // them yaml-cpp's parse (the bound leaves room for sanitizer builds).
  const auto start = std::chrono::steady_clock::now();
  const SweepConfig c = parse_config(
      "name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: 4\n"
      "  sigma: {from: 0.000001, to: 1, step: 0.000001}\n",
      "cfg.yaml");
  EXPECT_EQ(c.studies[0].grid.sigma.size(), 1000000u);
  std::string map = "name: t\nmethods: sa-c1\ngenerator: paper-fig1\ndescription:\n";
  for (int k = 0; k < 100000; ++k) map += "  k" + std::to_string(k) + ": 1\n";
  expect_error(map, 5, {"description", "expected a text value"});
  map += "  k17: 2\n";
  expect_error(map, 100005, {"duplicate key 'k17'"});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(s, 60.0);  // measured 3-6 s in Release on a loaded machine
  // Repeats are still found, wherever they are.
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: 4\n  sigma:\n    - 0.5\n"
               "    - 0.25\n    - 1\n    - 0.25\n",
               10, {"grid.sigma", "the value 0.25 appears twice"});
}

TEST(ConfigHostile, YamlAliasBombsStopAtTheNodeLimit) {
  // Nine levels of ten aliases each name 10^9 scalars in nine lines.
  std::string text = "name: t\nmethods: sa-c1\ngenerator: paper-fig1\nx:\n  l0: &l0 [a, a, a, a, a, a, a, a, a, a]\n";
  for (int k = 1; k <= 8; ++k) {
    const std::string prev = "*l" + std::to_string(k - 1);
    text += "  l" + std::to_string(k) + ": &l" + std::to_string(k) + " [";
    for (int j = 0; j < 10; ++j) text += (j ? ", " : "") + prev;
    text += "]\n";
  }
  // The expansion is measured from the parser's events before any tree is
  // built: the error names the line of the alias that takes what aliases
  // add past 10^5 nodes (l4's: those of l1 to l3 add about 1.2 * 10^4, each
  // *l3 adds 11111), in time linear in the text (measured: milliseconds;
  // counting while building, as before, took 2 s and 260 MB to reach 10^6).
  const auto start = std::chrono::steady_clock::now();
  expect_error(text, 9, {"the config's YAML aliases expand to more than 100000 values"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  // A node that contains itself is refused at its alias, not followed.
  expect_error("name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid: &g\n  N: [4]\n  sigma: [0.5]\n  self: *g\n", 7,
               {"a YAML alias of a node that contains it"});
  // Aliases themselves are fine.
  const SweepConfig c = parse_config(
      "name: t\nmethods: sa-c1\ngenerator: random-walk\ngrid:\n  N: &n [4, 6]\n  sigma: 1\n"
      "smoke:\n  N: *n\n",
      "cfg.yaml");
  EXPECT_EQ(c.studies[0].smoke.N, std::vector<int>({4, 6}));
  // So is deep nesting up to the limit, and beyond it an error, not a crash.
  std::string deep = "name: t\nmethods: sa-c1\ngenerator: paper-fig1\ndescription: ";
  for (int k = 0; k < 100; ++k) deep += "[";
  for (int k = 0; k < 100; ++k) deep += "]";
  expect_error(deep + "\n", 4, {"nests deeper than 64 levels"});
}

TEST(ConfigHostile, AnOutputOutsideTheWorkingTreeIsRefused) {
  const std::string head = "name: t\nmethods: sa-c1\ngenerator: paper-fig1\n";
  for (const char* bad : {"/tmp/x", "../x", "a/../../x", "./../x", "//x"}) {
    SCOPED_TRACE(bad);
    const SweepConfig c = parse_config(head + "output: " + bad + "\n", "cfg.yaml");
    try {
      check_output_path(c);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "cfg.yaml:4");
      EXPECT_THAT(e.problem(), AllOf(HasSubstr(bad), HasSubstr("--out")));
    }
  }
  for (const char* good : {"results/x", "a/../b", "x", "./y/"}) {
    SCOPED_TRACE(good);
    EXPECT_NO_THROW(check_output_path(parse_config(head + "output: " + good + "\n", "cfg.yaml")));
  }
  EXPECT_NO_THROW(check_output_path(parse_config(head, "cfg.yaml")));  // results/<name>
}

// ----------------------------------------------------------------- hash ---

TEST(ConfigHash, StableUnderFormattingAndSensitiveToTheSweep) {
  const std::string h = config_hash(parse_config(kMinimal, "cfg.yaml"));
  EXPECT_THAT(h, ::testing::StartsWith("fnv1a64:"));
  EXPECT_EQ(h.size(), 8u + 16u);
  // comments, flow vs block style, key order, ranges vs lists, description,
  // output and the smoke grid do not change the results, nor the hash
  const SweepConfig same = parse_config(R"(# a comment
grid: {sigma: 0.5, N: {from: 4, to: 8, step: 4}}
generator:
  kind: random-walk
description: the same sweep
methods:
  - sa-c1
  - sa-c2
name: t
output: elsewhere/
smoke: {N: 8}
)",
                                        "other.yaml");
  EXPECT_EQ(config_hash(same), h);
  EXPECT_NE(resolved_config_json(same), resolved_config_json(parse_config(kMinimal, "cfg.yaml")));
  // anything that changes a row changes the hash
  std::string text = kMinimal;
  EXPECT_NE(config_hash(parse_config(text.replace(text.find("[4, 8]"), 6, "[4, 9]"), "cfg.yaml")), h);
  EXPECT_NE(config_hash(parse_config(std::string(kMinimal) + "  seeds: 2\n", "cfg.yaml")), h);
  EXPECT_NE(config_hash(parse_config(std::string(kMinimal) + "metrics: [msa]\n", "cfg.yaml")), h);
  EXPECT_NE(config_hash(smoke_variant(parse_config(kMinimal, "cfg.yaml"))), h);
  EXPECT_EQ(fnv1a64_hex(""), "cbf29ce484222325");  // the FNV-1a 64 offset basis
  EXPECT_EQ(fnv1a64_hex("a"), "af63dc4c8601ec8c");  // published test vector
}

// ----------------------------------------------------------------- base ---

TEST(ConfigBase, DerivedConfigStatesOnlyWhatDiffers) {
  TempDir dir;
  dir.write("base.yaml", R"(name: base-name
description: shared
methods: [sa-c1, sa-c2-printed, sa-c2]
generator: random-walk
grid:
  n: [3]
  N: [4]
  sigma: [0.5]
  seeds: 2
metric_options: {eval_samples: 10}
)");
  const std::string derived = dir.write("derived.yaml", R"(base: base.yaml
grid:
  N: [8, 16]
metric_options: null
)");
  const SweepConfig c = load_config(derived);
  EXPECT_EQ(c.name, "derived");  // never inherited: another sweep, another folder
  EXPECT_EQ(c.description, "shared");
  EXPECT_EQ(c.methods.size(), 3u);
  EXPECT_EQ(c.studies[0].grid.N, std::vector<int>({8, 16}));   // overridden
  EXPECT_EQ(c.studies[0].grid.seeds, std::vector<std::uint64_t>({1, 2}));  // inherited
  EXPECT_EQ(c.metric_options.eval_samples, MetricOptions{}.eval_samples);  // null deleted the base's key
  ASSERT_EQ(c.files.size(), 2u);
}

TEST(ConfigBase, ErrorsNameTheFileTheValueWasWrittenIn) {
  TempDir dir;
  dir.write("base.yaml", "methods: [sa-c1]\ngenerator: random-walk\ngrid:\n  sigma: -1\n");
  const std::string derived = dir.write("derived.yaml", "base: base.yaml\ngrid:\n  N: 4\n");
  try {
    load_config(derived);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), dir.path() + "/base.yaml:4");
    EXPECT_THAT(e.problem(), HasSubstr("grid.sigma"));
  }
  const std::string bad = dir.write("bad.yaml", "name: x\nbase: missing.yaml\n");
  try {
    load_config(bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), dir.path() + "/bad.yaml:2");
    EXPECT_THAT(e.problem(), HasSubstr("missing.yaml"));
  }
  dir.write("a.yaml", "base: b.yaml\n");
  dir.write("b.yaml", "base: ./a.yaml\n");
  try {
    load_config(dir.path() + "/a.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.problem(), HasSubstr("cycle"));
  }
}

}  // namespace
}  // namespace riembez::experiments
