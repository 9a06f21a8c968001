#pragma once
/// Deterministic random numbers for the simulator: the same seed gives the same bytes on every platform
/// and thread count. Each noise source and each frame derives its own stream from (seed, stream id).

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace mrio::sim {

/// SplitMix64 step: used to derive independent stream seeds.
inline std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Seed of stream `stream` (e.g. a noise source id, a frame number) under a scenario seed.
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t x = seed ^ (0xD1B54A32D192ED03ULL * (stream + 1));
  splitmix64(x);
  return splitmix64(x);
}

/// xoshiro256** generator with portable uniform and normal draws (no std:: distributions, whose
/// output differs between standard libraries).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& v : s_) v = splitmix64(x);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller; the second value of each pair is kept for the next call).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(6.283185307179586 * u2);
    has_spare_ = true;
    return r * std::cos(6.283185307179586 * u2);
  }
  double normal(double sigma) { return sigma * normal(); }
  /// Exponential with mean 1 (the power of a Rayleigh-fading return).
  double exponential() { return -std::log(1.0 - uniform()); }
  /// Poisson with mean lambda (Knuth: exact, and quick while lambda is small).
  int poisson(double lambda) {
    const double l = std::exp(-lambda);
    int k = 0;
    double p = 1.0;
    do {
      ++k;
      p *= uniform();
    } while (p > l && k < 10000);
    return k - 1;
  }
  /// Poisson for a mean of any size: Knuth's product below 30, above it the normal approximation (rounded,
  /// at least 0), where the product would take lambda draws and underflow past ~700.
  int poisson_any_mean(double lambda) {
    if (lambda < 30.0) return poisson(lambda);
    return std::max(0, static_cast<int>(std::lround(lambda + std::sqrt(lambda) * normal())));
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace mrio::sim
