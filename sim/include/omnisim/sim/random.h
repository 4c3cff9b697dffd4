// Reproducible random numbers: every random draw of a run follows from the scenario's one seed.
//
// std::mt19937_64 is specified to the bit by the C++ standard, but std::normal_distribution's
// algorithm is not (libstdc++ and libc++ differ), so normal deviates are drawn here with the
// Box-Muller transform. A run with the same seed on the same platform is bit-identical.
//
// The streams of a run. Each random consumer seeds its own engine with
// DeriveSeed(scenario seed, stream, index), so that adding a robot or an occluder does not shift
// the draws of the others. StreamId gives the stream numbers (the values they had as bare
// constants before this table, so runs keep their bytes):
//
//   stream         index                     number       who draws
//   kOdometry      physics robot i           2 i          sim::Simulation: encoder noise
//   kMountSwing    physics robot i           2 i + 1      sim::Simulation: camera-mount swing
//   kOccluderWalk  occluder i                2^16 + i     runner: random-walk targets
//   kSensorNoise   (none)                    2^20         render: the images' sensor noise
//   kPlacements    scenario robot i          2^24 + i     runner: `placements: {random: ...}`
//   kLightsOff     (none)                    2^25         runner: `lights_off: {count|share}`
//   kStage         scenario robot i          2^26 + i     the robot's stages (RobotContext::seed)
//
// "Physics robot i" counts the scenario's robots, then its occluders. The index ranges keep the
// numbers apart: fewer than 2^15 physics robots, 2^20 - 2^16 occluders, 2^24 robots.
#pragma once

#include <cstdint>
#include <random>

namespace omnisim::sim {

enum class Stream { kOdometry, kMountSwing, kOccluderWalk, kSensorNoise, kPlacements, kLightsOff, kStage };

// The stream number of `stream` for entity `index` (0 for the streams without one), as tabled above.
std::uint64_t StreamId(Stream stream, std::uint64_t index = 0);

// Independent stream number `stream` of a master seed (SplitMix64 of the pair).
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);
// DeriveSeed(seed, StreamId(stream, index)): the seed of one named stream of a run.
std::uint64_t DeriveSeed(std::uint64_t seed, Stream stream, std::uint64_t index = 0);

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1) with 53 random bits.
  double Uniform01();
  // Standard normal N(0, 1).
  double Normal();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace omnisim::sim
