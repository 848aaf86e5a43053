// Construction scaling of the general methods on every curved space, run by
// scripts/bench.sh:
//   bench_scaling [--spaces S^2,SPD(3),...] [--methods a,b,...] [--N 100,316,...]
//                 [--budget SECONDS] [--no-caps]
// For each (space, method) it times Method::solve (the library call only:
// validation and build, no metrics) on random walks R_0 = base point,
// consecutive points sigma apart (generate_random_walk, seed 1, t_k = k) at
// each N, and prints one JSON line per cell: space, method, N, sigma,
// seconds (the fastest of the repetitions), reps, status ("ok", the
// method's own "not_converged", or "failed"), and the reason of a failure.
//
// The data: steps of sigma = 0.35 on S^2, SPD(3), Gr(4,2) and H^2, and 0.5
// (Frobenius, 0.354 rad) on SO(3), the walk of bench_riembez; on SPD(3) and
// H^2 the walk is kept in a ball (problem() says why). A method
// whose build throws at the largest N, or returns a curve that leaves the
// manifold or is not finite (the forward recursions of sa-c2-printed, sa-c2
// and sa-c2-shoot amplify the data's oscillation geometrically and reach the
// cut locus on long walks), is retried on smoother walks (sigma divided by
// 3.5 each time, down to 0.35 / 3.5^3): its exponent is then measured on
// data it runs on, and the sigma is in the output. If no sigma works the
// cells are printed as failed, with the reason, never dropped.
//
// sa-c1's, msa-ceres's and riemannian-cubic's cells stop at N = 3162 (see
// max_N in main for why).
//
// Repetitions: as many as fit in --budget seconds per cell (at least one,
// at most 5), the minimum reported (the least disturbed by other load).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "riembez/core/error.hpp"
#include "riembez/core/random.hpp"
#include "riembez/experiments/generators.hpp"
#include "riembez/methods/method.hpp"

namespace {

using namespace riembez;
using Clock = std::chrono::steady_clock;

std::vector<std::string> split(const std::string& s) {
  // Commas inside parentheses belong to the spec ("Gr(4,2)").
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (char c : s) {
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out;
}

struct Cell {
  double seconds = 0.0;
  int reps = 0;
  std::string status;  // ok | not_converged | failed
  std::string reason;
  std::string extra;  // the method's own counters (iterations, ...), as JSON members
};

// Geodesic radius of the ball the walk is kept in on the non-compact spaces.
constexpr double kWalkRadius = 3.0;

/// generate_random_walk's walk (R_0 the base point, steps of Frobenius norm
/// sigma in a random direction); on the non-compact spaces (infinite
/// injectivity radius: SPD(n), H^d) steps of length sigma in the metric,
/// kept within kWalkRadius of R_0 by stepping straight back whenever the
/// walk is outside. A free walk drifts off
/// there (on H^2 at positive speed, ~0.1 sigma per step), and at N = 10^4
/// its points overflow cosh or lose positive definiteness in the data
/// themselves, before any method runs.
InterpolationProblem problem(const ManifoldPtr& M, int N, double sigma) {
  InterpolationProblem p;
  p.manifold = M;
  if (std::isfinite(M->injectivity_radius())) {
    const GeneratedData d = generate_random_walk(*M, N, sigma, 1);
    p.points = d.points;
  } else {
    Rng rng(1);
    const Mat o = M->identity();
    p.points.push_back(o);
    for (int k = 0; k < N; ++k) {
      const Mat& x = p.points.back();
      Mat u = M->distance(o, x) > kWalkRadius ? M->log(x, o) : M->random_unit_tangent(x, rng);
      // Unit in the metric, not in Frobenius: at the ball's edge an
      // ambient-unit tangent of SPD(3) is up to e^3 times longer.
      u /= std::sqrt(M->inner(x, u, u));
      p.points.push_back(M->project_point(M->exp(x, u * sigma)));
    }
  }
  p.t0 = 0.0;
  p.dt = 1.0;
  return p;
}

/// Empty if the curve is finite and on the manifold at 257 times across its
/// range (checked after the timing: not part of the construction).
std::string check_curve(const Manifold& M, const Solution& s) {
  const double a = s.curve->t_begin(), b = s.curve->t_end();
  for (int k = 0; k <= 256; ++k) {
    const double t = a + (b - a) * k / 256.0;
    const Mat X = s.curve->evaluate(t);
    if (!X.allFinite()) return "the curve is not finite at t = " + std::to_string(t);
    const std::string bad = M.check_point(X, 1e-6);
    if (!bad.empty()) return "the curve leaves the manifold at t = " + std::to_string(t) + ": " + bad;
  }
  return "";
}

Cell run_cell(const Method& m, const InterpolationProblem& p, double budget) {
  Cell c;
  double spent = 0.0;
  c.seconds = 1e300;
  try {
    while (c.reps < 5 && (c.reps == 0 || spent + c.seconds < budget)) {
      const auto t0 = Clock::now();
      Solution s = m.solve(p);
      const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
      ++c.reps;
      spent += dt;
      c.seconds = std::min(c.seconds, dt);
      if (c.reps == 1) {
        c.status = s.status;
        c.reason = check_curve(*p.manifold, s);
        if (!c.reason.empty()) {
          c.status = "failed";
          return c;
        }
        if (s.status != "ok" && !s.notes.empty()) c.reason = s.notes.front();
        for (const auto& [key, value] : s.extra) {
          std::ostringstream os;
          os << ", \"" << json_escape(key) << "\": " << (std::isfinite(value) ? value : -1.0);
          c.extra += os.str();
        }
      }
    }
  } catch (const std::exception& e) {
    c.status = "failed";
    c.reason = e.what();
  }
  return c;
}

void print(const std::string& space, const std::string& method, int N, double sigma, const Cell& c) {
  std::printf(
      "{\"space\": \"%s\", \"method\": \"%s\", \"N\": %d, \"sigma\": %.6g, \"seconds\": %.6g, \"reps\": %d, "
      "\"status\": \"%s\", \"reason\": \"%s\"%s}\n",
      space.c_str(), method.c_str(), N, sigma, c.status == "failed" ? -1.0 : c.seconds, c.reps, c.status.c_str(),
      json_escape(c.reason.substr(0, 400)).c_str(), c.extra.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> spaces = {"S^2", "SPD(3)", "Gr(4,2)", "H^2", "SO(3)"};
  std::vector<std::string> methods = {"sa-c1",        "sa-c1-local",   "sa-c2-printed",
                                      "sa-c2",        "sa-c2-exact",   "sa-c2-shoot",
                                      "popiel-noakes", "msa-ceres",    "riemannian-cubic"};
  std::vector<int> Ns = {100, 316, 1000, 3162, 10000};
  // sa-c1 maps every data point into every tangent space (Algorithm 1:
  // O(N^2) logs by construction; sa-c1-local is its O(N) form): at 10^4 it
  // alone would take minutes per space. The two Ceres methods cost ~20 ms
  // per knot on SPD(3) and Gr(4,2) (~200 s each at 10^4, on a shared
  // machine several times that). Their cells stop at 3162 (--no-caps runs
  // them to the largest N).
  std::map<std::string, int> max_N = {{"sa-c1", 3162}, {"msa-ceres", 3162}, {"riemannian-cubic", 3162}};
  double budget = 1.0;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--no-caps") {
      max_N.clear();
      continue;
    }
    if (a + 1 >= argc) {
      std::fprintf(stderr, "bench_scaling: %s needs a value\n", arg.c_str());
      return 2;
    }
    const std::string v = argv[++a];
    if (arg == "--spaces") {
      spaces = split(v);
    } else if (arg == "--methods") {
      methods = split(v);
    } else if (arg == "--N") {
      Ns.clear();
      for (const std::string& s : split(v)) Ns.push_back(std::stoi(s));
    } else if (arg == "--budget") {
      budget = std::stod(v);
    } else {
      std::fprintf(stderr, "bench_scaling: unknown argument %s\n", arg.c_str());
      return 2;
    }
  }
  std::sort(Ns.begin(), Ns.end());
  const std::vector<int> all_N = Ns;
  try {
    for (const std::string& space : spaces) {
      const ManifoldPtr M = make_manifold(space);
      const double sigma0 = M->is_lie_group() ? 0.5 : 0.35;
      for (const std::string& name : methods) {
        const Method& m = MethodRegistry::builtin().get(name);
        std::vector<int> Ns_m;
        for (int N : all_N)
          if (!max_N.count(name) || N <= max_N.at(name)) Ns_m.push_back(N);
        if (Ns_m.empty()) continue;
        // Pick the data at the largest N: the walk the method survives.
        double sigma = sigma0;
        std::string first_reason;
        Cell largest;
        for (int attempt = 0; attempt < 4; ++attempt, sigma /= 3.5) {
          largest = run_cell(m, problem(M, Ns_m.back(), sigma), budget);
          if (largest.status != "failed") break;
          if (first_reason.empty()) first_reason = largest.reason;
        }
        if (largest.status == "failed") {
          sigma = sigma0;
          largest.reason = "fails at every sigma down to " + std::to_string(sigma0 / (3.5 * 3.5 * 3.5)) +
                           "; at sigma " + std::to_string(sigma0) + ": " + first_reason;
        } else if (!first_reason.empty()) {
          largest.reason = "at sigma " + std::to_string(sigma0) + ": " + first_reason;
        }
        for (int N : Ns_m) {
          if (N == Ns_m.back()) {
            print(space, name, N, sigma, largest);
            continue;
          }
          print(space, name, N, sigma, run_cell(m, problem(M, N, sigma), budget));
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_scaling: %s\n", e.what());
    return 1;
  }
  return 0;
}
