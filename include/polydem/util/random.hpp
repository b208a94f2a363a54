#pragma once
// Reproducible random numbers. The engine is std::mt19937_64, whose output
// sequence the C++ standard fixes, and the conversions to real numbers are
// written out here (std::uniform_real_distribution is implementation-defined),
// so a seed gives the same numbers on every platform and compiler.
#include <cstdint>
#include <random>

namespace polydem {

/// SplitMix64 finaliser: decorrelates nearby seeds (seed, seed+1, ...).
constexpr std::uint64_t mix_seed(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Seed of an independent stream number `index` derived from a user seed:
/// particle i of a library always gets the same stream, whatever the thread count.
constexpr std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t index) {
  return mix_seed(mix_seed(seed) ^ (index * 0xD1B54A32D192ED03ull));
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1) with 53 random bits: the paper's rand().
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), unbiased (rejection sampling). n > 0.
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
    std::uint64_t r;
    do { r = engine_(); } while (r >= limit);
    return r % n;
  }
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace polydem
