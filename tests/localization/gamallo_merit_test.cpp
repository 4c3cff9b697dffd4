// The merit function (Algorithm 2) on hand-built detections, and the fast evaluator held to it.
#include <gtest/gtest.h>

#include <random>

#include "gamallo_fixtures.h"
#include "omnisim/localization/gamallo_merit.h"

namespace omnisim::localization {
namespace {

using testing::DomusBeacons;
using testing::DomusFreeSpace;
using testing::GamalloSetup;

TEST(GamalloMerit, PaperFigureEightExample) {
  // Fig. 8: four detections, three near a projected beacon, one near none:
  // N(P) = 3, eps_P = r13 + r24 + r32 + THRESHOLD.
  MeritOptions options;
  options.threshold_px = 10.0;
  const std::vector<Vec2> projected = {{100, 100}, {200, 100}, {150, 180}, {300, 300}};
  const std::vector<Vec2> detected = {{103, 104}, {150, 174}, {201, 101}, {50, 400}};
  const MeritTerms terms = EvaluateMerit(projected, detected, options);
  EXPECT_EQ(terms.detections, 4);
  EXPECT_EQ(terms.matched, 3);
  EXPECT_DOUBLE_EQ(terms.eps, 5.0 + 6.0 + std::sqrt(2.0) + 10.0);
  ASSERT_TRUE(terms.merit().has_value());
  EXPECT_DOUBLE_EQ(*terms.merit(), (21.0 + std::sqrt(2.0)) / 3.0);
}

TEST(GamalloMerit, EachDetectionCountsOnceAgainstItsNearestBeacon) {
  MeritOptions options;
  options.threshold_px = 10.0;
  // Two beacons near one detection: the nearer one is its match, the other costs nothing.
  const MeritTerms one = EvaluateMerit({{0, 0}, {4, 0}}, {{3, 0}}, options);
  EXPECT_EQ(one.matched, 1);
  EXPECT_DOUBLE_EQ(one.eps, 1.0);
  // Two detections may match the same beacon.
  const MeritTerms shared = EvaluateMerit({{0, 0}}, {{3, 0}, {0, 4}}, options);
  EXPECT_EQ(shared.matched, 2);
  EXPECT_DOUBLE_EQ(shared.eps, 7.0);
  // A distance equal to THRESHOLD is no match (the strict '<').
  const MeritTerms edge = EvaluateMerit({{0, 0}}, {{10, 0}}, options);
  EXPECT_EQ(edge.matched, 0);
  EXPECT_FALSE(edge.merit().has_value());
  // No match at all ranks after any defined merit.
  EXPECT_TRUE(MeritBetter(100.0, std::nullopt));
  EXPECT_FALSE(MeritBetter(std::nullopt, 100.0));
  EXPECT_FALSE(MeritBetter(std::nullopt, std::nullopt));
  MeritOptions bad;
  bad.threshold_px = 0.0;
  ASSERT_TRUE(bad.Validate().has_value());
  EXPECT_EQ(bad.Validate()->key, "threshold_px");
}

TEST(GamalloMerit, FastEvaluatorAgreesWithAlgorithmTwo) {
  const BeaconMap map = DomusBeacons();
  const CeilingCameraSetup setup = GamalloSetup(72.0);
  MeritOptions options;
  MeritEvaluator evaluator(map, setup, DomusFreeSpace(), options);
  std::mt19937 rng(11);
  const Pose2 truth{8.0, -6.0, 0.4};
  const auto detected = testing::SyntheticDetections(map, truth, {1.0, 0.1, 2, 70.0}, &rng);
  ASSERT_GE(detected.size(), 8u);
  evaluator.SetDetections(detected);
  std::uniform_real_distribution<double> dx(-1.5, 1.5), dyaw(-0.3, 0.3);
  int matched_poses = 0;
  for (int k = 0; k < 300; ++k) {
    const Pose2 pose{truth.x + dx(rng), truth.y + dx(rng), WrapAngle(truth.yaw + dyaw(rng))};
    std::vector<Vec2> projected;
    for (const auto& px : MapThroughModel(map, setup, pose)) {
      if (px) projected.push_back(*px);
    }
    const MeritTerms reference = EvaluateMerit(projected, detected, options);
    const MeritTerms fast = evaluator.Evaluate(pose);
    EXPECT_EQ(fast.matched, reference.matched);
    EXPECT_NEAR(fast.eps, reference.eps, 1e-3);
    if (reference.matched > 0) ++matched_poses;
  }
  EXPECT_GT(matched_poses, 100);
  // At the truth, every true light matches within its noise; clutter does not.
  const MeritTerms at_truth = evaluator.Evaluate(truth);
  EXPECT_EQ(at_truth.matched, static_cast<int>(detected.size()) - 2);
  EXPECT_LT(*at_truth.merit(), 2.0 * options.threshold_px * 2 / at_truth.matched + 3.0);
  // The grid's shared pass per position gives what one pose at a time gives.
  const double yaws[] = {-2.0, -0.5, 0.4, 1.9, 3.1};
  MeritTerms shared[5];
  evaluator.EvaluateHeadings(truth.translation(), yaws, 5, shared);
  for (int k = 0; k < 5; ++k) {
    const MeritTerms one = evaluator.Evaluate({truth.x, truth.y, yaws[k]});
    EXPECT_EQ(shared[k].matched, one.matched);
    EXPECT_NEAR(shared[k].eps, one.eps, 1e-9);
  }
  // Matches name the beacons.
  const auto matches = evaluator.Matches(truth);
  EXPECT_EQ(static_cast<int>(matches.size()), at_truth.matched);
}

// Issue 19: a pose far off the cells (or a free space of 10 km) is range-checked in double
// before any conversion to int; it sees no beacon rather than reading past the grid.
TEST(GamalloMerit, APoseFarOffTheGridMatchesNothing) {
  const BeaconMap map = DomusBeacons();
  const CeilingCameraSetup setup = GamalloSetup(72.0);
  FreeSpace wide = DomusFreeSpace();
  wide.min = Vec2(-1e4, -1e4);
  wide.max = Vec2(1e4, 1e4);
  for (const FreeSpace& area : {DomusFreeSpace(), wide}) {
    MeritEvaluator evaluator(map, setup, area, MeritOptions{});
    evaluator.SetDetections({Vec2(300.0, 200.0), Vec2(320.0, 260.0)});
    for (const double far : {1e12, -1e300, 1e300}) {
      EXPECT_EQ(evaluator.Evaluate(Pose2{far, 0.0, 0.0}).matched, 0) << far;
      EXPECT_EQ(evaluator.Evaluate(Pose2{0.0, far, 0.0}).matched, 0) << far;
    }
  }
}

}  // namespace
}  // namespace omnisim::localization
