#pragma once
// The one random source of task sampling and demonstration generation. std::mt19937_64 is fully
// specified by the standard, but the standard distributions are not (libstdc++ and libc++ give
// different numbers for the same seed), so the draws are made here from the raw 64-bit output:
// the same seed gives the same samples with every compiler and library.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string_view>

namespace synergos::tasks {

class TaskRng {
 public:
  explicit TaskRng(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t NextU64() { return engine_(); }

  /// Uniform in [0, 1), 53 random bits.
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi]; returns lo when lo == hi.
  double Uniform(double lo, double hi) { return lo == hi ? lo : lo + (hi - lo) * Uniform01(); }

  /// Standard normal (Box-Muller, one value per call).
  double Normal() {
    const double u1 = 1.0 - Uniform01();  // (0, 1]
    const double u2 = Uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

  /// Uniform index in [0, n); n must be positive.
  std::size_t Index(std::size_t n) {
    return static_cast<std::size_t>(Uniform01() * static_cast<double>(n)) % n;
  }

 private:
  std::mt19937_64 engine_;
};

/// SplitMix64 finaliser: derives independent seeds (per recording, per repetition) from one
/// base seed, so a recording does not depend on which others were generated before it.
inline std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a + 0x9E3779B97F4A7C15ULL * (b + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// FNV-1a of a label (task or subject name), for MixSeed.
inline std::uint64_t HashLabel(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace synergos::tasks
