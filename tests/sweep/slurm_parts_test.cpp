// The Slurm engine's split of a sweep by the cluster's MaxArraySize (docs/sweeps.md, "A Slurm
// cluster"): every unfinished job in exactly one array, every index below MaxArraySize.
#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/sweep/engines.h"

namespace omnisim::sweep {
namespace {

std::vector<std::size_t> Range(std::size_t from, std::size_t to) {
  std::vector<std::size_t> out;
  for (std::size_t j = from; j < to; ++j) out.push_back(j);
  return out;
}

TEST(SlurmParts, TwentyJobsWithALimitOfEightAreThreeArraysHoldingEveryJobOnce) {
  const std::vector<SlurmPart> parts = SlurmParts(Range(0, 20), 8);
  ASSERT_EQ(parts.size(), 3u);
  std::multiset<std::size_t> jobs;
  for (const SlurmPart& p : parts) {
    EXPECT_EQ(p.offset % 8, 0u);
    for (std::size_t i : p.indices) {
      EXPECT_LT(i, 8u);
      jobs.insert(p.offset + i);
    }
  }
  const std::vector<std::size_t> every = Range(0, 20);
  EXPECT_EQ(jobs, std::multiset<std::size_t>(every.begin(), every.end()));
  EXPECT_EQ(ArrayRanges(parts[0].indices), "0-7");
  EXPECT_EQ(parts[2].offset, 16u);
  EXPECT_EQ(ArrayRanges(parts[2].indices), "0-3");
}

TEST(SlurmParts, OnlyTheUnfinishedJobsAndNoEmptyPart) {
  // Jobs 0-9 done: the first array is gone, the second starts at job 10 (index 2).
  const std::vector<SlurmPart> parts = SlurmParts({10, 11, 12, 13, 14, 15, 17, 19}, 8);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].offset, 8u);
  EXPECT_EQ(ArrayRanges(parts[0].indices), "2-7");
  EXPECT_EQ(parts[1].offset, 16u);
  EXPECT_EQ(ArrayRanges(parts[1].indices), "1,3");
  EXPECT_TRUE(SlurmParts({}, 8).empty());
  // Within the limit: one array, the indices the job numbers.
  const std::vector<SlurmPart> one = SlurmParts(Range(0, 1001), kSlurmDefaultMaxArraySize);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(ArrayRanges(one[0].indices), "0-1000");
  EXPECT_EQ(SlurmParts(Range(0, 1002), kSlurmDefaultMaxArraySize).size(), 2u);
}

TEST(SlurmParts, MaxArraySizeIsReadFromScontrolsConfig) {
  const std::string config =
      "Configuration data as of 2026-12-24T08:00:00\n"
      "AccountingStorageBackupHost = (null)\n"
      "MaxArraySize            = 40001\n"
      "MaxJobCount             = 10000\n";
  EXPECT_EQ(MaxArraySizeOf(config), std::optional<std::size_t>(40001));
  EXPECT_FALSE(MaxArraySizeOf("MaxJobCount = 10000\n").has_value());
  EXPECT_FALSE(MaxArraySizeOf("MaxArraySize = many\n").has_value());
  EXPECT_FALSE(MaxArraySizeOf("MaxArraySize = 0\n").has_value());
  EXPECT_FALSE(MaxArraySizeOf("").has_value());
  EngineOptions options;
  options.max_array_size = 8;
  EXPECT_EQ(SlurmMaxArraySize(options), 8u) << "the option wins over scontrol";
}

}  // namespace
}  // namespace omnisim::sweep
