#include "omnisim/core/random.h"

#include <cmath>

#include "omnisim/core/math.h"

namespace omnisim::core {

namespace {
constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
}  // namespace

std::uint64_t SplitMix64(std::uint64_t x) {
  std::uint64_t z = x + kGolden;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  return SplitMix64(seed + kGolden * stream);
}

std::uint64_t StreamId(Stream stream, std::uint64_t index) {
  switch (stream) {
    case Stream::kOdometry: return 2 * index;
    case Stream::kMountSwing: return 2 * index + 1;
    case Stream::kOccluderWalk: return (1u << 16) + index;
    case Stream::kSensorNoise: return 1u << 20;
    case Stream::kPlacements: return (1u << 24) + index;
    case Stream::kLightsOff: return 1u << 25;
    case Stream::kStage: return (1u << 26) + index;
    case Stream::kShots: return 1u << 27;
    case Stream::kCameraTruth: return (1u << 28) + index;  // index = 2^8 robot + camera
    case Stream::kSurvey: return 1u << 29;
    case Stream::kReference: return (1u << 30) + index;  // index = robot, or 2^24 for the ball
  }
  return 0;  // not reached: every stream is listed
}

std::uint64_t DeriveSeed(std::uint64_t seed, Stream stream, std::uint64_t index) {
  return DeriveSeed(seed, StreamId(stream, index));
}

double Rng::Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

double Rng::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box-Muller; 1 - u keeps the logarithm's argument in (0, 1].
  const double u1 = 1.0 - Uniform01();
  const double u2 = Uniform01();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = kTwoPi * u2;
  spare_ = r * std::sin(phi);
  has_spare_ = true;
  return r * std::cos(phi);
}

std::size_t Rng::UniformIndex(std::size_t n) {
  // Reject the top partial block of 2^64 so that every residue is equally likely.
  const std::uint64_t range = static_cast<std::uint64_t>(n);
  const std::uint64_t limit = std::uint64_t(0) - (std::uint64_t(0) - range) % range;  // multiple of n
  std::uint64_t x = engine_();
  while (limit != 0 && x >= limit) x = engine_();
  return static_cast<std::size_t>(x % range);
}

}  // namespace omnisim::core
