// The random streams of a run: the table of stream numbers (core/random.h) and what it keeps apart.
#include <set>

#include <gtest/gtest.h>

#include "omnisim/core/random.h"

namespace omnisim::core {
namespace {

TEST(RandomStreams, NumbersAreTheTablesOnes) {
  // The numbers the streams had as bare constants before the table: runs keep their bytes.
  EXPECT_EQ(StreamId(Stream::kOdometry, 3), 6u);
  EXPECT_EQ(StreamId(Stream::kMountSwing, 3), 7u);
  EXPECT_EQ(StreamId(Stream::kOccluderWalk, 2), (1u << 16) + 2u);
  EXPECT_EQ(StreamId(Stream::kSensorNoise), 1u << 20);
  EXPECT_EQ(StreamId(Stream::kPlacements, 1), (1u << 24) + 1u);
  EXPECT_EQ(StreamId(Stream::kLightsOff), 1u << 25);
  EXPECT_EQ(StreamId(Stream::kStage, 4), (1u << 26) + 4u);
  EXPECT_EQ(StreamId(Stream::kShots), 1u << 27);
  EXPECT_EQ(StreamId(Stream::kCameraTruth, 256 * 2 + 1), (1u << 28) + 513u);  // robot 2, camera 1
  EXPECT_EQ(StreamId(Stream::kSurvey), 1u << 29);
  EXPECT_EQ(DeriveSeed(5, Stream::kPlacements, 1), DeriveSeed(5, (1u << 24) + 1u));
}

TEST(RandomStreams, EveryStreamOfEveryEntityIsItsOwn) {
  std::set<std::uint64_t> numbers, seeds;
  int count = 0;
  for (Stream s : {Stream::kOdometry, Stream::kMountSwing, Stream::kOccluderWalk, Stream::kPlacements,
                   Stream::kStage, Stream::kCameraTruth}) {
    for (std::uint64_t i = 0; i < 100; ++i) {
      numbers.insert(StreamId(s, i));
      seeds.insert(DeriveSeed(1, s, i));
      ++count;
    }
  }
  for (Stream s : {Stream::kSensorNoise, Stream::kLightsOff, Stream::kShots, Stream::kSurvey}) {
    numbers.insert(StreamId(s));
    seeds.insert(DeriveSeed(1, s));
    ++count;
  }
  EXPECT_EQ(numbers.size(), static_cast<std::size_t>(count));
  EXPECT_EQ(seeds.size(), static_cast<std::size_t>(count));
  EXPECT_NE(DeriveSeed(1, Stream::kStage, 0), DeriveSeed(2, Stream::kStage, 0)) << "the seed matters";
}

}  // namespace
}  // namespace omnisim::core
