#pragma once
// Data generators (DESIGN.md "Data generators"). Seeded and portable: the
// same (generator, seed, manifold, N, parameters) gives bit-identical data on
// every machine with IEEE doubles and a correctly rounded libm (glibc): the
// random numbers come from std::mt19937_64 through our own transforms
// (core/random.hpp), never from std::*_distribution.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "riembez/geometry/manifold.hpp"
#include "riembez/metrics/metrics.hpp"

namespace riembez {

struct GeneratedData {
  std::vector<Mat> points;
  double t0 = 0.0;
  double dt = 1.0;
  std::vector<double> times;  ///< non-uniform knots t_0..t_N; empty: t0 + i dt
  TruthCurve truth;  ///< empty unless the data are samples of a known curve
};

/// Irregular sampling times for generated data (the times of the sweep's
/// data; the points are generated as before): t_0 = 0 and steps
///  - Uniform: 1 each;
///  - Jitter(a), 0 <= a < 1: 1 + a (2u - 1), u uniform in [0, 1): ratios up
///    to (1 + a) / (1 - a);
///  - Gaps(a), a >= 1: every fifth step (s = 4, 9, ...) a, the others 1
///    (dropped frames);
///  - Geometric(a), a > 0: a^s (a spread of a^(N-1) end to end).
/// Seeded by the cell's seed through its own stream (the points do not
/// change with the spacing).
enum class TimeSpacing { Uniform, Jitter, Gaps, Geometric };
std::vector<double> spaced_times(TimeSpacing kind, double amount, int N, std::uint64_t seed);

/// R_0 = I (or a Haar-random point), R_{k+1} = Exp_{R_k}(sigma U_k), U_k a
/// random unit tangent vector (|U_k|_F = 1, uniform direction): consecutive
/// points exactly sigma apart. Knots t_k = k.
GeneratedData generate_random_walk(const Manifold& M, int N, double sigma, std::uint64_t seed,
                                   bool random_start = false);

/// Samples at t_k = k h, k = 0..N, of the known smooth curve
///   SO(n):  R(t) = exp(t A) exp(t^2 B)
///   R^m:    p(t) = a sin(t) + b t^2
///   others: Exp_o(A sin(t) + B t^2) at the base point o
/// with A, B (a, b) seeded random directions of Frobenius norm `speed` and
/// `bend`. The truth curve is attached for truth_err_max; off R^m and SO(n)
/// it refers to M, which must outlive it.
GeneratedData generate_smooth(const Manifold& M, int N, double h, std::uint64_t seed, double speed = 1.0,
                              double bend = 1.0);

/// The paper's Fig. 1: four rotations of SO(3) at times 1, 5, 9, 13 (the
/// rotations are our choice, documented in scripts/make_fig1_data.py, which
/// writes the same matrices to configs/data/paper-fig1.csv):
/// exp(hat(w)) with w = (0,0,0), (0,0,1.2), (1,0.3,1.2), (0.9,1.1,0.2).
GeneratedData generate_paper_fig1();

}  // namespace riembez
