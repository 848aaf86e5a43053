#pragma once
// Portable, seeded random numbers. std::mt19937_64 is fully specified by the
// standard (same stream on every platform); std::uniform_real_distribution and
// std::normal_distribution are not, so we transform the raw bits ourselves.
#include <cmath>
#include <cstdint>
#include <random>

namespace riembez {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1): the top 53 bits of one 64-bit draw.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Standard normal by the Box-Muller transform (one value per call; the
  /// pair's second value is kept for the next call). Uses only std::log,
  /// std::sqrt, std::cos, std::sin, which glibc rounds correctly.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586476925286766559 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  std::uint64_t raw() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace riembez
