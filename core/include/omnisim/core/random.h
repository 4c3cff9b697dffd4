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

// Independent stream number `stream` of a master seed, SplitMix64(seed + golden * stream).
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);

// The streams of a run: every random draw follows from the scenario's one seed. Each random
// consumer seeds its own engine with DeriveSeed(scenario seed, stream, index), so that adding a
// robot or an occluder does not shift the draws of the others. StreamId gives the stream
// numbers (the values they had as bare constants before this table, so runs keep their bytes):
//
//   stream         index                     number       who draws
//   kOdometry      physics robot i           2 i          sim::Simulation: encoder noise
//   kMountSwing    physics robot i           2 i + 1      sim::Simulation: camera-mount swing
//   kOccluderWalk  occluder i                2^16 + i     runner: random-walk targets
//   kSensorNoise   (none)                    2^20         render: the images' sensor noise
//   kPlacements    scenario robot i          2^24 + i     runner: `placements: {random: ...}`
//   kLightsOff     (none)                    2^25         runner: `lights_off: {count|share}`
//   kStage         scenario robot i          2^26 + i     the robot's stages (RobotContext::seed)
//   kShots         (none)                    2^27         runner: `ball: {shots: ...}`
//   kCameraTruth   robot i, camera j         2^28 + 2^8 i + j  runner: a camera's `truth:` errors
//   kSurvey        (none)                    2^29         runner: `survey:`, the map's errors
//   kReference     scenario robot i          2^30 + i     runner: `reference:`, the robot's
//                  the ball: 2^24            2^30 + 2^24  measured pose / the ball's (then
//                                                         derived per step or placement)
//
// "Physics robot i" counts the scenario's robots, then its occluders. The index ranges keep the
// numbers apart: fewer than 2^15 physics robots, 2^20 - 2^16 occluders, 2^24 robots (2^20 with
// a `truth:` camera), 2^8 cameras per robot. A new consumer of randomness gets a new row here,
// never a number of its own.
enum class Stream { kOdometry, kMountSwing, kOccluderWalk, kSensorNoise, kPlacements, kLightsOff, kStage, kShots, kCameraTruth, kSurvey, kReference };

// The stream number of `stream` for entity `index` (0 for the streams without one), as tabled above.
std::uint64_t StreamId(Stream stream, std::uint64_t index = 0);

// DeriveSeed(seed, StreamId(stream, index)): the seed of one named stream of a run.
std::uint64_t DeriveSeed(std::uint64_t seed, Stream stream, std::uint64_t index = 0);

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
