#pragma once
// Structured random rotations for the SO(n) tests: the cases a real Schur
// decomposition has to survive.
#include "riembez/core/random.hpp"
#include "riembez/geometry/manifold.hpp"
#include "riembez/geometry/so_n.hpp"

namespace riembez::testing {

/// A random rotation exp(P Theta P^T) of SO(n) (M): P Haar-random, Theta
/// with plane angles in [0, angle], the first exactly `angle` (so `angle` is
/// the rotation angle), random signs; `kind` adds structure: 1 = two planes
/// with the same angle, 2 = a single rotated plane (repeated zero angles),
/// 3 = the identity (a repeated control point), else independent angles.
inline Mat structured_rotation(const Manifold& M, Rng& rng, double angle, int kind) {
  const int n = M.rows();
  Mat W = Mat::Zero(n, n);
  if (kind == 3) return Mat::Identity(n, n);
  for (int k = 0; 2 * k + 1 < n; ++k) {
    double a = k == 0 ? angle : angle * rng.uniform();
    if (kind == 1 && k == 1) a = W(1, 0);
    if (kind == 2 && k > 0) a = 0.0;
    if (rng.uniform() < 0.5) a = -a;
    W(2 * k + 1, 2 * k) = a;
    W(2 * k, 2 * k + 1) = -a;
  }
  const Mat P = M.random_point(rng);
  return so::exp_skew(Mat(P * W * P.transpose()));
}

}  // namespace riembez::testing
