// A program that uses an installed riembez through its public headers only:
// two interpolations on SO(3) whose answers are known, printed as lines
// tests/package_test.cmake checks.
//
//  1. Points on one geodesic, R_k = exp(0.3 k hat(e_z)), k = 0..4, equally
//     spaced in time: the C2 interpolant is that geodesic (zero covariant
//     acceleration everywhere satisfies every condition), so at t = 1.5 it
//     is the rotation by 0.45 about e_z.
//  2. A seeded random walk of 9 points, 0.5 apart: sa-c2-exact keeps every
//     point and is C2 at every knot, both to round-off.
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <riembez/experiments/generators.hpp>
#include <riembez/geometry/manifold.hpp>
#include <riembez/methods/method.hpp>
#include <riembez/metrics/metrics.hpp>

namespace {

riembez::Mat rotation_about_z(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

int run() {
  const riembez::MethodRegistry& registry = riembez::MethodRegistry::builtin();
  std::printf("methods: %zu\n", registry.names().size());
  const riembez::Method& method = registry.get("sa-c2-exact");

  riembez::InterpolationProblem geodesic;
  geodesic.manifold = riembez::make_manifold("SO(3)");
  for (int k = 0; k <= 4; ++k) geodesic.points.push_back(rotation_about_z(0.3 * k));
  const riembez::Solution on_geodesic = method.solve(geodesic);
  const riembez::Mat at = on_geodesic.curve->evaluate(1.5);
  const Eigen::AngleAxisd axis_angle{Eigen::Matrix3d(at)};
  std::printf("geodesic angle at t=1.5: %.12f\n", axis_angle.angle());
  std::printf("geodesic axis z: %.12f\n", axis_angle.axis().z());
  std::printf("geodesic deviation: %.3e\n", (at - rotation_about_z(0.45)).norm());

  const riembez::GeneratedData walk = riembez::generate_random_walk(*geodesic.manifold, 8, 0.5, 7);
  riembez::InterpolationProblem problem;
  problem.manifold = geodesic.manifold;
  problem.points = walk.points;
  problem.t0 = walk.t0;
  problem.dt = walk.dt;
  const riembez::Solution solution = method.solve(problem);
  riembez::MetricOptions options;
  options.eval_samples = 0;  // no timing: the output must be the same on every run
  const std::map<std::string, double> metrics = riembez::compute_metrics(*solution.curve, problem, options);
  std::printf("walk status: %s\n", solution.status.c_str());
  std::printf("walk interp_err_max: %.3e\n", metrics.at("interp_err_max"));
  std::printf("walk c2_defect_max: %.3e\n", metrics.at("c2_defect_max"));
  return 0;
}

}  // namespace

int main() {
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
