// Reproducible random numbers: seeds derived per stream, and draws that are the same bits on
// every standard library.
//
// std::mt19937_64 is specified to the bit by the C++ standard, but the algorithms of
// std::normal_distribution and std::uniform_int_distribution are not (libstdc++ and libc++
// differ), so the draws are made here: normal deviates with the Box-Muller transform, whole
// numbers by rejection. A run with the same seed on any platform draws the same numbers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>

namespace omnisim::core {

// SplitMix64's output function (Steele, Lea and Flood 2014) applied to x + 0x9E3779B97F4A7C15:
// a bijective 64-bit mix, for hashing seeds.
std::uint64_t SplitMix64(std::uint64_t x);

// Independent stream number `stream` of a master seed, SplitMix64(seed + golden * stream), so
// that adding a robot does not shift the noise of the others. The streams a run uses are named
// in one table (runner's seed streams, docs/scenarios.md).
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1) with 53 random bits.
  double Uniform01();
  // Standard normal N(0, 1).
  double Normal();
  // Uniform whole number in [0, n), n >= 1, without modulo bias.
  std::size_t UniformIndex(std::size_t n);

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace omnisim::core
