// The seeded random streams: the same numbers everywhere, independent streams, unbiased draws.
#include <cmath>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/core/random.h"

namespace omnisim::core {
namespace {

TEST(SplitMix64, KnownValues) {
  // The reference SplitMix64 generator started at 0 outputs these first (Vigna's splitmix64.c):
  // its state advances by the golden increment before each mix, which is SplitMix64(k * golden).
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  EXPECT_EQ(SplitMix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(SplitMix64(kGolden), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(SplitMix64(2 * kGolden), 0x06C45D188009454FULL);
}

TEST(DeriveSeed, IsSplitMixOfTheStreamOffset) {
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  for (std::uint64_t seed : {0ull, 1ull, 42ull, 0xFFFFFFFFFFFFFFFFull}) {
    for (std::uint64_t stream : {0ull, 1ull, 2ull, 1ull << 20, (1ull << 24) + 3}) {
      EXPECT_EQ(DeriveSeed(seed, stream), SplitMix64(seed + kGolden * stream));
    }
  }
  EXPECT_EQ(DeriveSeed(5, 0), SplitMix64(5));
}

TEST(DeriveSeed, StreamsDiffer) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    for (std::uint64_t stream = 0; stream < 50; ++stream) seen.insert(DeriveSeed(seed, stream));
  }
  EXPECT_EQ(seen.size(), 20u * 50u);
}

TEST(Rng, SameSeedSameNumbers) {
  Rng a(123), b(123), c(124);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    differs = differs || x != c.Normal();
  }
  EXPECT_TRUE(differs);
}

// The mean and the mean square of 200,000 draws, each of which must satisfy `valid`.
template <typename Draw, typename Valid>
std::pair<double, double> Moments(Draw draw, Valid valid) {
  double sum = 0.0, sum2 = 0.0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double x = draw();
    EXPECT_TRUE(valid(x)) << "draw " << i << ": " << x;
    if (!valid(x)) break;
    sum += x;
    sum2 += x * x;
  }
  return {sum / kN, sum2 / kN};
}

TEST(Rng, Uniform01InRangeWithTheRightMoments) {
  Rng rng(9);
  const auto [mean, mean_square] =
      Moments([&] { return rng.Uniform01(); }, [](double u) { return u >= 0.0 && u < 1.0; });
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(mean_square - 0.25, 1.0 / 12.0, 0.002);
}

TEST(Rng, NormalHasZeroMeanAndUnitVariance) {
  Rng rng(11);
  const auto [mean, mean_square] =
      Moments([&] { return rng.Normal(); }, [](double x) { return std::isfinite(x); });
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(mean_square, 1.0, 0.015);
}

TEST(Rng, UniformIndexCoversEveryValueEvenly) {
  for (std::size_t n : {std::size_t(1), std::size_t(2), std::size_t(3), std::size_t(7),
                        std::size_t(1000)}) {
    Rng rng(n);
    std::vector<int> counts(n, 0);
    const int draws = static_cast<int>(2000 * n);
    for (int i = 0; i < draws; ++i) {
      const std::size_t k = rng.UniformIndex(n);
      ASSERT_LT(k, n);
      ++counts[k];
    }
    for (std::size_t k = 0; k < n; ++k) {
      // 2000 expected per value; 6 standard deviations (about 270) is a bound that holds.
      EXPECT_NEAR(counts[k], 2000, 270) << "n = " << n << ", value " << k;
    }
  }
}

TEST(Rng, UniformIndexIsPortable) {
  // The draws are defined by mt19937_64 (exact by the standard) and rejection: pin the first
  // values so that a change of algorithm is seen.
  Rng rng(2024);
  std::mt19937_64 engine(2024);
  for (int i = 0; i < 50; ++i) {
    const std::uint64_t x = engine();  // 2^64 mod 10 = 6: values >= 2^64 - 6 are rejected
    ASSERT_LT(x, 0xFFFFFFFFFFFFFFFAULL);
    EXPECT_EQ(rng.UniformIndex(10), x % 10);
  }
}

}  // namespace
}  // namespace omnisim::core
