// Seeded randomness that gives the same numbers on every platform: raw
// mt19937_64 bits turned into doubles by hand, since the std:: distributions'
// output is implementation-defined.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace formsim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : bits_(seed) {}
  // Uniform in [lo, hi), from 53 random bits.
  double uniform(double lo = 0, double hi = 1) {
    return lo + (hi - lo) * (static_cast<double>(bits_() >> 11) * 0x1.0p-53);
  }
  // Standard normal, Box-Muller.
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 bits_;
};

// Independent streams from one scene seed (sensor noise, start jitter, ...).
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  return seed * 0x9E3779B97F4A7C15ull + stream * 0xBF58476D1CE4E5B9ull + 1;
}

}  // namespace formsim
