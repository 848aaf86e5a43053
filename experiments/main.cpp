// The `riembez` command-line program (DESIGN.md "Interfaces that other tools
// rely on"). The only file that includes CLI11 (its headers are slow to
// compile); everything it reads or writes is done by riembez/experiments/io.hpp.
//
// Subcommands are small: each has an add_<name>() that declares its options
// on a CLI::App and returns the function to run once the command line has
// been parsed. A new subcommand (`run`, `merge`) is one such function plus a
// line in main().
//
// Exit codes: 0 success; 2 bad input or bad usage (unknown method, malformed
// or invalid data, too few points, missing file, bad option), with a message
// on stderr naming the file, line and problem; 1 internal failure (a method
// failing on valid data, e.g. a CutLocusError between non-consecutive points
// deep inside sa-c1, or any other exception).
#include <algorithm>
#include <cstdint>
#include <exception>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "riembez/core/error.hpp"
#include "riembez/core/logging.hpp"
#include "riembez/curves/extrapolation.hpp"
#include "riembez/experiments/io.hpp"
#include "riembez/experiments/sweep.hpp"
#include "riembez/geometry/manifold.hpp"
#include "riembez/methods/method.hpp"

#ifndef RIEMBEZ_VERSION
#define RIEMBEZ_VERSION "unknown"
#endif

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitInput = 2;
/// The curve CSV is built in memory before the atomic write; 10^6 rows of
/// SO(3) are ~240 MB.
constexpr int kMaxSamples = 1000000;

using Action = std::function<int()>;

/// A subcommand: its CLI11 node and what to run once it has been parsed.
struct Command {
  CLI::App* app;
  Action run;
};

/// Runs a subcommand and maps every exception to an exit code and one
/// message on stderr.
int run_guarded(const Action& action) {
  try {
    return action();
  } catch (const riembez::InputError& e) {
    std::cerr << "riembez: error: " << e.what() << "\n";
    return kExitInput;
  } catch (const std::exception& e) {
    // CutLocusError, MethodError (the data passed every input check, so the
    // method itself failed), Error, std::bad_alloc, ...
    std::cerr << "riembez: internal failure: " << e.what() << "\n";
    return kExitInternal;
  } catch (...) {
    std::cerr << "riembez: internal failure: unknown exception\n";
    return kExitInternal;
  }
}

// ---------------------------------------------------------------- methods --

Command add_methods(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "methods",
      "List the interpolation methods: one line each, the name, the description, then the spaces it runs on");
  return {cmd, [] {
    const riembez::MethodRegistry& registry = riembez::MethodRegistry::builtin();
    std::size_t width = 0;
    for (const std::string& name : registry.names()) width = std::max(width, name.size());
    for (const std::string& name : registry.names()) {
      const riembez::Method& method = registry.get(name);
      std::string spaces;
      for (const std::string& c : riembez::supported_spaces(method)) spaces += (spaces.empty() ? "" : ", ") + c;
      std::cout << std::left << std::setw(static_cast<int>(width + 2)) << name << method.description()
                << " [spaces: " << (spaces.empty() ? "none" : spaces) << "]"
                << (method.nonuniform_times() ? " [times: any increasing]" : " [times: uniform]") << "\n";
    }
    return kExitOk;
  }};
}

// ------------------------------------------------------------ interpolate --

struct InterpolateArgs {
  std::string method, input, output, json, jets, derivatives, format = "matrix", manifold, at,
      extrapolate = "error", ends, end_velocities;
  std::vector<std::string> options;  // KEY=VALUE, the method's options
  double t0 = 0.0, dt = 1.0;
  bool t0_given = false, dt_given = false, manifold_given = false;
  int samples = 0;  // 0: io::default_sample_count(N)
  std::uint64_t max_input_bytes = riembez::io::kDefaultMaxInputBytes;
  int max_n = riembez::io::kDefaultMaxN;
  double max_step_ratio = riembez::io::kDefaultMaxStepRatio;
};

int interpolate(const InterpolateArgs& a) {
  namespace io = riembez::io;
  // Everything the user can get wrong is checked before any output exists.
  const riembez::Method& method = riembez::MethodRegistry::builtin().get(a.method);
  riembez::Options method_options;
  for (const std::string& kv : a.options) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw riembez::InputError("--option", "expected KEY=VALUE, got '" + kv + "'");
    const std::string key = kv.substr(0, eq);
    if (method_options.has(key)) throw riembez::InputError("--option", "option '" + key + "' given twice");
    method_options.set(key, kv.substr(eq + 1));
  }
  try {
    riembez::check_option_keys(method, method_options);
  } catch (const riembez::InputError& e) {
    throw riembez::InputError("--option", e.problem());
  }
  io::DataReadOptions read_options;
  read_options.format = io::parse_data_format(a.format);
  if (a.manifold_given) {
    try {
      read_options.manifold = riembez::make_manifold(a.manifold);
    } catch (const riembez::InputError& e) {
      throw riembez::InputError("--manifold", e.problem());
    }
  }
  read_options.max_input_bytes = a.max_input_bytes;
  read_options.max_n = a.max_n;
  read_options.max_step_ratio = a.max_step_ratio;
  if (a.t0_given) read_options.t0 = a.t0;
  if (a.dt_given) read_options.dt = a.dt;
  if (!a.json.empty() && a.json == a.output)
    throw riembez::InputError("--json", "the summary and the curve cannot be the same file '" + a.output + "'");
  if (!a.jets.empty() && (a.jets == a.output || a.jets == a.json))
    throw riembez::InputError("--jets", "the jets file must differ from the curve and summary files ('" + a.jets + "')");
  if (!a.derivatives.empty() &&
      (a.derivatives == a.output || a.derivatives == a.json || a.derivatives == a.jets))
    throw riembez::InputError("--derivatives", "the derivatives file must differ from the other output files ('" +
                                                   a.derivatives + "')");

  const io::DataSet data = io::read_data_csv(a.input, read_options);
  io::check_data_for_method(data, method);
  riembez::InterpolationProblem problem = io::make_problem(data);
  problem.options = method_options;
  if (!a.ends.empty()) problem.ends.kind = riembez::parse_end_kind(a.ends, "--ends");
  if (!a.end_velocities.empty()) {
    if (problem.ends.kind != riembez::EndKind::Clamped)
      throw riembez::InputError("--end-velocities", "needs --ends clamped");
    io::parse_end_velocities(a.end_velocities, *data.manifold, problem.ends);
  } else if (problem.ends.kind == riembez::EndKind::Clamped) {
    throw riembez::InputError("--ends", "clamped ends need --end-velocities (2D numbers: the start velocity, then the end's)");
  }
  try {
    riembez::validate_problem(method, problem);
  } catch (const riembez::MethodError& e) {
    throw riembez::InputError(a.input, e.what());
  }
  const int K = a.samples > 0 ? a.samples : io::default_sample_count(data.N());
  const riembez::Extrapolation extrapolation = riembez::parse_extrapolation(a.extrapolate, "--extrapolate");
  // --at: the outputs' rows at the user's times. Outside the data's span
  // the policy decides; with `error` such a time is bad input, found
  // before the method runs.
  io::TimesFile at;
  if (!a.at.empty()) {
    if (a.samples > 0) throw riembez::InputError("--at", "give either --at or --samples, not both");
    at = io::read_times_csv(a.at);
    const double lo = data.times.front(), hi = data.times.back(), tol = riembez::knots::piece_tolerance(lo, hi);
    if (extrapolation == riembez::Extrapolation::Error)
      for (std::size_t k = 0; k < at.times.size(); ++k)
        if (!(at.times[k] >= lo - tol && at.times[k] <= hi + tol))
          throw riembez::InputError(a.at + ":" + std::to_string(at.lines[k]),
                                    "t = " + io::format_double(at.times[k]) + " is outside the data's span [" +
                                        io::format_double(lo) + ", " + io::format_double(hi) +
                                        "] (--extrapolate clamp or geodesic evaluates there)");
  }

  // Temporaries now (an unwritable output directory is reported before the
  // method runs); renamed into place only at the very end.
  io::AtomicFile curve_file(a.output);
  std::unique_ptr<io::AtomicFile> json_file;
  if (!a.json.empty()) json_file = std::make_unique<io::AtomicFile>(a.json);
  std::unique_ptr<io::AtomicFile> jets_file;
  if (!a.jets.empty()) jets_file = std::make_unique<io::AtomicFile>(a.jets);
  std::unique_ptr<io::AtomicFile> derivatives_file;
  if (!a.derivatives.empty()) derivatives_file = std::make_unique<io::AtomicFile>(a.derivatives);

  io::RunSummary summary;
  summary.method = method.name();
  summary.input = a.input;
  summary.data = &data;
  summary.ends = problem.ends.kind;

  riembez::Solution solution;
  std::string curve_text, jets_text, derivatives_text;
  try {
    solution = method.solve(problem);
    if (!solution.curve) throw riembez::Error(method.name() + " returned no curve");
    if (at.times.empty()) {
      curve_text = io::curve_csv(*solution.curve, K);
      if (jets_file) jets_text = io::jets_csv(*solution.curve, K);
      if (derivatives_file) derivatives_text = io::derivatives_csv(*solution.curve, K);
    } else {
      const riembez::ExtrapolatedCurve curve(solution.curve, extrapolation);
      std::vector<std::pair<double, riembez::Side>> points;
      for (double t : at.times) points.emplace_back(t, riembez::Side::Right);
      curve_text = io::curve_csv_at(curve, at.times);
      if (jets_file) jets_text = io::jets_csv_at(curve, points);
      if (derivatives_file) derivatives_text = io::derivatives_csv_at(curve, points);
    }
    summary.metrics = io::solution_metrics(solution, problem);
  } catch (const riembez::InputError&) {
    throw;  // e.g. a malformed method option: bad input, nothing written
  } catch (const std::exception& e) {
    // The method failed on valid data: record the failure in the summary (a
    // sweep wants to see it), leave any existing curve file untouched.
    if (json_file) {
      summary.status = "error";
      summary.error = e.what();
      json_file->write(io::summary_json(summary));
      json_file->commit();
    }
    throw;
  }

  summary.solution = &solution;
  summary.status = solution.status;
  summary.samples = K;
  curve_file.write(curve_text);
  if (json_file) json_file->write(io::summary_json(summary));
  if (jets_file) jets_file->write(jets_text);
  if (derivatives_file) derivatives_file->write(derivatives_text);
  curve_file.commit();
  if (json_file) json_file->commit();
  if (jets_file) jets_file->commit();
  if (derivatives_file) derivatives_file->commit();
  return kExitOk;
}

Command add_interpolate(CLI::App& app) {
  auto args = std::make_shared<InterpolateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "interpolate", "Interpolate the points of a data CSV with one method; write the sampled curve (and a JSON summary)");
  cmd->footer(
      "Data CSV: one point per line, an optional header line (a line with no numeric field), the point's D numbers\n"
      "or 1 + D (time first; times strictly increasing, any spacing: non-uniform times need a method with a\n"
      "non-uniform form, see `riembez methods`). Without --manifold the points are\n"
      "rotations: D = n*n (a row-major n x n matrix, n read from the row length). With --manifold SPEC the point\n"
      "matrix of SPEC row-major: D = m for R^m, n*n for SO(n). With --format quat: w,x,y,z or t,w,x,y,z (SO(3)).\n"
      "--input - reads standard input. Outputs are written atomically: on bad input nothing is written; if the\n"
      "method fails on valid data only the --json summary is written, with status \"error\".\n"
      "Exit codes: 0 success, 2 bad input or usage, 1 internal failure.");
  cmd->add_option("--method,-m", args->method, "Method name (see `riembez methods`)")->required();
  cmd->add_option("--input,-i", args->input, "Data CSV ('-': standard input)")->required();
  cmd->add_option("--output,-o", args->output,
                  "Curve CSV to write: header t,x1,...,xD (vectors) or t,m11,...,mnn (square matrices), then K rows")
      ->required();
  cmd->add_option("--option", args->options,
                  "A method option KEY=VALUE (repeatable; unknown keys are refused and the known ones listed)");
  cmd->add_option("--manifold", args->manifold,
                  "The space of the data, e.g. SO(3), R^2 (default: SO(n), n read from the row length)")
      ->each([args](const std::string&) { args->manifold_given = true; });
  cmd->add_option("--max-input-bytes", args->max_input_bytes,
                  "Refuse a data file (or stream) larger than this (default 1073741824, 1 GiB)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-n", args->max_n,
                  "Refuse points with more rows or columns than this, e.g. SO(n) with n above it (default 64)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-step-ratio", args->max_step_ratio,
                  "Refuse non-uniform times whose largest step is more than this many times the smallest (default 1e6)")
      ->check(CLI::Range(1.0, 1e300));
  cmd->add_option("--json", args->json, "Summary JSON to write (method, n, N, status, control points, metrics, ...)");
  cmd->add_option("--jets", args->jets,
                  "CSV to write: t,side,speed,acceleration (exact one-sided jets) at the K sample times, and both "
                  "sides of every knot");
  cmd->add_option("--derivatives", args->derivatives,
                  "CSV to write: t,side,v_1..v_D,a_1..a_D (ambient velocity and covariant acceleration, row-major) at "
                  "the times of --jets; on SO(3) also wx,wy,wz,ax,ay,az (body angular rate and acceleration, "
                  "as scipy's RotationSpline(t, 1) and (t, 2))");
  cmd->add_option("--t0", args->t0, "Time of the first point, for data without a time column (default 0)")
      ->each([args](const std::string&) { args->t0_given = true; });
  cmd->add_option("--dt", args->dt, "Time step, for data without a time column (default 1)")
      ->each([args](const std::string&) { args->dt_given = true; });
  cmd->add_option("--format", args->format, "Data format: matrix (default) or quat")
      ->check(CLI::IsMember({"matrix", "quat"}));
  cmd->add_option("--ends", args->ends,
                  "End conditions of the C2 methods: paper (the paper's quadratic ends), natural, clamped "
                  "(with --end-velocities) or periodic (the last point repeats the first); default: the method's own")
      ->check(CLI::IsMember({"paper", "natural", "clamped", "periodic"}));
  cmd->add_option("--end-velocities", args->end_velocities,
                  "Clamped ends: 2D comma-separated numbers, the ambient velocity at t_0 then at t_N (row-major for "
                  "matrix spaces)");
  cmd->add_option("--at", args->at,
                  "CSV of evaluation times (one per line, any order): the curve, --jets and --derivatives rows are at "
                  "these times (right limits at knots) instead of the K samples");
  cmd->add_option("--extrapolate", args->extrapolate,
                  "Outside the data's span [t_0, t_N]: error (default; exit 2), clamp (hold the end point) or geodesic "
                  "(continue along the end geodesic with the end velocity)")
      ->check(CLI::IsMember({"error", "clamp", "geodesic"}));
  cmd->add_option("--samples,-K", args->samples,
                  "Number K >= 2 of curve samples, equally spaced from t_0 to t_N inclusive (default: m N + 1 "
                  "with m = max(10, ceil(100/N)), so that every knot is a sample)")
      ->check(CLI::Range(2, kMaxSamples));
  return {cmd, [args] { return interpolate(*args); }};
}

}  // namespace

Command add_run(CLI::App& app) {
  auto args = std::make_shared<riembez::experiments::SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run a sweep config: every method on every cell -> DIR/table.csv, convergence.csv, meta.json");
  cmd->add_option("config", args->config, "YAML sweep config (configs/README.md)")->required();
  cmd->add_option("--out,-o", args->out,
                  "Output folder (default: the config's output, results/<name>; with --smoke a new temp folder)");
  cmd->add_option("--jobs,-j", args->jobs, "Worker threads (default 0: one per core)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--shard", args->shard, "Run only shard K of M (cells with index % M == K-1), e.g. 2/8");
  cmd->add_flag("--resume", args->resume, "Finish an interrupted run in the output folder (finished cells are kept)");
  cmd->add_flag("--smoke", args->smoke, "Run the config's tiny smoke grid");
  cmd->add_flag("--overwrite", args->overwrite,
                "Delete the folder's previous riembez results first (only files riembez wrote)");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->add_option("--max-cells", args->max_cells,
                  "Refuse a config whose grid has more cells than this (default 1000000), before expanding it");
  return {cmd, [args] { return riembez::experiments::run_sweep_command(*args); }};
}

Command add_merge(CLI::App& app) {
  auto args = std::make_shared<riembez::experiments::MergeArgs>();
  CLI::App* cmd = app.add_subcommand("merge", "Merge the shard folders of one sweep into OUT");
  cmd->add_option("out", args->out, "Output folder")->required();
  cmd->add_option("dirs", args->dirs, "Shard folders (riembez run --shard K/M --out DIR)")->required();
  cmd->add_flag("--quiet,-q", args->quiet, "No summary line");
  return {cmd, [args] { return riembez::experiments::merge_command(*args); }};
}

int main(int argc, char** argv) {
  riembez::quiet_solver_logging();  // failures are in the statuses, not in glog lines
  CLI::App app{"riembez: Bezier and C2 interpolation on Riemannian symmetric spaces: SO(n), S^d, SPD(n), Gr(n,k), H^d, R^m (Samir & Adouani, GSI 2019, and the alternatives)",
               "riembez"};
  app.set_version_flag("--version", std::string("riembez ") + RIEMBEZ_VERSION);
  app.require_subcommand(1);

  const std::vector<Command> commands = {
      add_methods(app),
      add_interpolate(app),
      add_run(app),
      add_merge(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error is "bad usage" (2).
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitInput;
  }
  for (const Command& c : commands)
    if (c.app->parsed()) return run_guarded(c.run);
  std::cerr << "riembez: error: no subcommand given (try --help)\n";
  return kExitInput;
}
