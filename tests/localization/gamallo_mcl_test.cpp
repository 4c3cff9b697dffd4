// Monte Carlo localization on the ceiling lights: it converges along a path from the search's
// first result, with noisy odometry, dropped lights and clutter.
#include <gtest/gtest.h>

#include <random>

#include "gamallo_fixtures.h"
#include "omnisim/core/math.h"
#include "omnisim/localization/gamallo_mcl.h"
#include "omnisim/localization/gamallo_search.h"

namespace omnisim::localization {
namespace {

using testing::DomusBeacons;
using testing::DomusFreeSpace;
using testing::GamalloSetup;

TEST(GamalloMcl, ConvergesAlongAPathWithNoisyOdometry) {
  const BeaconMap map = DomusBeacons();
  const FreeSpace area = DomusFreeSpace();
  GamalloSearch search(map, GamalloSetup(72.0), area, MeritOptions{}, SearchOptions{});
  MclOptions options;
  GamalloMcl mcl(map, GamalloSetup(72.0), area, MeritOptions{}, options, 7);
  std::mt19937 rng(21);
  std::normal_distribution<double> noise(0.0, 1.0);
  // 40 images 0.4 m apart, along a gentle curve through the hall.
  Pose2 truth{0.0, -7.0, 0.1};
  const Pose2 step{0.4, 0.0, 0.02};
  double worst_after_five = 0.0;
  for (int k = 0; k < 40; ++k) {
    if (k > 0) {
      truth = truth * step;
      // Odometry: 5 % scale error on the distance, noisy heading.
      const Pose2 odometry{step.x * 1.05 + 0.01 * noise(rng), 0.01 * noise(rng),
                           step.yaw + 0.005 * noise(rng)};
      mcl.Predict(odometry);
    }
    const auto detected = testing::SyntheticDetections(map, truth, {1.5, 0.15, 1, 70.0}, &rng);
    const SearchResult result = search.Search(detected, 100 + k);
    const MclEstimate estimate = mcl.Update(detected, result);
    ASSERT_TRUE(estimate.initialised);
    const double error = PositionDistance(estimate.world_T_robot, truth);
    if (k >= 5) worst_after_five = std::max(worst_after_five, error);
  }
  EXPECT_LT(worst_after_five, 0.15);
  EXPECT_GT(mcl.estimate().mode_share, 0.5);
  MclOptions bad;
  bad.outlier_share = 1.0;
  ASSERT_TRUE(bad.Validate().has_value());
  EXPECT_EQ(bad.Validate()->Message(), "outlier_share: must lie in (0, 1)");
}

// A view that is symmetric where the robot starts (every high beacon has a twin under a half
// turn about (10, 0)) and stops being so where it drives: three low lights near x = 21 that only
// the true trajectory comes under. The search alone reports the first images symmetric; the
// filter keeps both groups, and the odometry and the low lights settle it on the truth.
TEST(GamalloMcl, SettlesALocallySymmetricViewByDriving) {
  BeaconMap map = testing::HalfTurnSymmetricMap();
  int k = 0;
  for (const Vec3& p : {Vec3(20.5, 0.8, 3.2), Vec3(21.5, -0.6, 3.3), Vec3(22.0, 0.4, 3.25)}) {
    map.beacons.push_back({"B" + std::to_string(k++), p});
  }
  FreeSpace area;
  area.min = Vec2(-6.0, -6.0);
  area.max = Vec2(26.0, 6.0);
  SearchOptions search_options;
  GamalloSearch search(map, GamalloSetup(75.0), area, MeritOptions{}, search_options);
  GamalloMcl mcl(map, GamalloSetup(75.0), area, MeritOptions{}, MclOptions{}, 3);
  std::mt19937 rng(13);
  Pose2 truth{11.0, 0.5, 0.0};
  const Pose2 step{0.4, 0.0, 0.0};
  bool first_symmetric = false;
  for (int i = 0; i < 28; ++i) {
    if (i > 0) {
      truth = truth * step;
      mcl.Predict(step);
    }
    const auto detected = testing::SyntheticDetections(map, truth, {0.5, 0.0, 0, 72.0}, &rng);
    const SearchResult result = search.Search(detected, 50 + i);
    if (i == 0) first_symmetric = result.symmetric;
    mcl.Update(detected, result);
  }
  EXPECT_TRUE(first_symmetric);
  EXPECT_LT(PositionDistance(mcl.estimate().world_T_robot, truth), 0.15);
  EXPECT_LT(HeadingDistance(mcl.estimate().world_T_robot, truth), 2.0 * core::kPi / 180.0);
}

TEST(GamalloMcl, LikelihoodPeaksAtTheTruth) {
  const BeaconMap map = DomusBeacons();
  GamalloMcl mcl(map, GamalloSetup(72.0), DomusFreeSpace(), MeritOptions{}, MclOptions{}, 1);
  std::mt19937 rng(2);
  const Pose2 truth{6.0, -4.0, -0.5};
  const auto detected = testing::SyntheticDetections(map, truth, {0.5, 0.0, 0, 70.0}, &rng);
  SearchResult none;
  mcl.Update(detected, none);  // no search result: nothing to start from
  EXPECT_FALSE(mcl.estimate().initialised);
  const double at_truth = mcl.LogLikelihood(detected, truth);
  EXPECT_GT(at_truth, mcl.LogLikelihood(detected, {6.3, -4.0, -0.5}));
  EXPECT_GT(at_truth, mcl.LogLikelihood(detected, {6.0, -4.0, -0.45}));
  EXPECT_GT(at_truth, mcl.LogLikelihood(detected, {-6.0, -4.0, 2.6}));
}

}  // namespace
}  // namespace omnisim::localization
