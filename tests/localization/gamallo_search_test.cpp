// The paper's search (Algorithm 3): it finds a known pose, and reports a symmetric ceiling.
#include <gtest/gtest.h>

#include <random>

#include "gamallo_fixtures.h"
#include "omnisim/core/math.h"
#include "omnisim/localization/gamallo_search.h"

namespace omnisim::localization {
namespace {

using testing::DomusBeacons;
using testing::DomusFreeSpace;
using testing::GamalloSetup;

TEST(GamalloSearch, FindsKnownPosesOfTheHall) {
  const BeaconMap map = DomusBeacons();
  SearchOptions options;
  options.refine = true;
  GamalloSearch search(map, GamalloSetup(72.0), DomusFreeSpace(), MeritOptions{}, options);
  // The paper's counts: 6 iterations of 192 new poses after the grid.
  std::mt19937 rng(3);
  const Pose2 poses[] = {{2.0, -5.0, 0.3}, {12.5, -8.0, -2.0}, {20.0, 1.0, 1.2}, {-4.0, -11.0, 2.8}};
  for (const Pose2& truth : poses) {
    SCOPED_TRACE(testing::SyntheticDetections(map, truth, {}, &rng).size());
    const auto detected = testing::SyntheticDetections(map, truth, {1.0, 0.0, 1, 70.0}, &rng);
    const SearchResult result = search.Search(detected, 17);
    EXPECT_EQ(result.grid_poses, static_cast<int>(search.grid().size()));
    EXPECT_EQ(result.evaluations, result.grid_poses + 6 * 192);
    ASSERT_TRUE(result.found());
    EXPECT_LT(PositionDistance(result.best_unrefined.world_T_robot, truth), 0.4);
    EXPECT_LT(HeadingDistance(result.best_unrefined.world_T_robot, truth), 4.0 * core::kDegToRad);
    EXPECT_LT(PositionDistance(result.best.world_T_robot, truth), 0.1);
    EXPECT_LT(HeadingDistance(result.best.world_T_robot, truth), 1.0 * core::kDegToRad);
    EXPECT_FALSE(result.symmetric);
    // Deterministic for a seed.
    const SearchResult again = search.Search(detected, 17);
    EXPECT_EQ(again.best.world_T_robot.vector(), result.best.world_T_robot.vector());
  }
}

// Beyond the paper: under the mezzanine (type B lights 1.4 m above the lens) the paper's 2 m
// grid rarely comes within THRESHOLD; the pair seeds do, and the tilt-aware refinement takes out
// the camera swing.
TEST(GamalloSearch, SeedsAndTiltRefinementUnderTheLowCeiling) {
  const BeaconMap map = DomusBeacons();
  SearchOptions options;
  options.seed_detections = 5;
  options.refine = true;
  options.refine_tilt = true;
  GamalloSearch search(map, GamalloSetup(72.0), DomusFreeSpace(), MeritOptions{}, options);
  std::mt19937 rng(8);
  const Pose2 poses[] = {{17.0, 0.1, 1.55}, {23.0, 2.7, -0.4}, {26.0, 0.5, 2.9}};
  for (const Pose2& truth : poses) {
    const auto detected =
        testing::SyntheticDetections(map, truth, {0.5, 0.0, 0, 70.0, 0.6, -0.5}, &rng);
    ASSERT_GE(detected.size(), 4u);
    const SearchResult result = search.Search(detected, 3);
    EXPECT_GT(result.seed_poses, 0);
    EXPECT_EQ(result.evaluations, result.grid_poses + result.seed_poses + 6 * 192);
    EXPECT_LT(PositionDistance(result.best.world_T_robot, truth), 0.05);
    EXPECT_LT(HeadingDistance(result.best.world_T_robot, truth), 0.5 * core::kDegToRad);
    // The seeds alone hold a pose near the truth.
    double nearest = 1e9;
    for (const Pose2& seed : search.SeedPoses(detected)) nearest = std::min(nearest, PositionDistance(seed, truth));
    EXPECT_LT(nearest, 0.25);
  }
}

TEST(GamalloSearch, TiltRefinementRemovesMostOfTheSwingsPositionError) {
  const BeaconMap map = DomusBeacons();
  SearchOptions plain;
  plain.refine = true;
  SearchOptions tilt = plain;
  tilt.refine_tilt = true;
  GamalloSearch a(map, GamalloSetup(72.0), DomusFreeSpace(), MeritOptions{}, plain);
  GamalloSearch b(map, GamalloSetup(72.0), DomusFreeSpace(), MeritOptions{}, tilt);
  std::mt19937 rng(4);
  std::normal_distribution<double> swing(0.0, 0.5);  // degrees, the guide's mount swing
  std::uniform_real_distribution<double> x(-5.0, 20.0), y(-10.0, -3.0), yaw(-core::kPi, core::kPi);
  double without = 0.0, with = 0.0;
  const int n = 12;
  for (int k = 0; k < n; ++k) {
    const Pose2 truth{x(rng), y(rng), yaw(rng)};
    const auto detected = testing::SyntheticDetections(
        map, truth, {0.5, 0.0, 0, 70.0, swing(rng), swing(rng)}, &rng);
    without += PositionDistance(a.Search(detected, k).best.world_T_robot, truth) / n;
    const SearchResult result = b.Search(detected, k);
    with += PositionDistance(result.best.world_T_robot, truth) / n;
    // Polish refines any pose against the same image, to the same optimum.
    const ScoredPose polished = b.Polish({truth.x + 0.2, truth.y - 0.1, truth.yaw + 0.02});
    EXPECT_LT(PositionDistance(polished.world_T_robot, result.best.world_T_robot), 0.01);
  }
  // A 0.5 degree tilt makes the lights 9 m up seem 8 cm away.
  EXPECT_GT(without, 0.05);
  EXPECT_LT(with, 0.6 * without);
  EXPECT_LT(with, 0.08);
}

TEST(GamalloSearch, GridFollowsTheFreeSpace) {
  SearchOptions options;
  GamalloSearch search(DomusBeacons(), GamalloSetup(), DomusFreeSpace(), MeritOptions{}, options);
  const FreeSpace area = DomusFreeSpace();
  for (const Pose2& p : search.grid()) EXPECT_TRUE(area.Contains(p.translation()));
  // 20 x 10 positions every 2 m over 38.9 x 18.9 m, less those inside obstacles, 36 headings.
  EXPECT_EQ(search.grid().size() % 36, 0u);
  EXPECT_GT(search.grid().size(), 36u * 180);
  EXPECT_LE(search.grid().size(), 36u * 200);
  options.grid_heading_step_deg = 7.0;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->Message(), "grid_heading_step_deg: must divide 360");
}

TEST(GamalloSearch, SymmetricCeilingIsReportedAsTwoGroups) {
  const BeaconMap map = testing::HalfTurnSymmetricMap();
  FreeSpace area;
  area.min = Vec2(2.0, -6.0);
  area.max = Vec2(18.0, 6.0);
  SearchOptions options;
  GamalloSearch search(map, GamalloSetup(75.0), area, MeritOptions{}, options);
  const Pose2 truth{12.0, 1.5, 30.0 * core::kDegToRad};
  const Pose2 twin{8.0, -1.5, WrapAngle(210.0 * core::kDegToRad)};
  std::mt19937 rng(9);
  const auto detected = testing::SyntheticDetections(map, truth, {0.5, 0.0, 0, 72.0}, &rng);
  ASSERT_GE(detected.size(), 8u);
  const SearchResult result = search.Search(detected, 5);
  ASSERT_TRUE(result.found());
  EXPECT_TRUE(result.symmetric);
  ASSERT_GE(result.groups.size(), 2u);
  // The two largest groups are the pose and its twin.
  const Pose2 a = result.groups[0].best, b = result.groups[1].best;
  const bool ordered = PositionDistance(a, truth) < 0.5;
  const Pose2& near_truth = ordered ? a : b;
  const Pose2& near_twin = ordered ? b : a;
  EXPECT_LT(PositionDistance(near_truth, truth), 0.5);
  EXPECT_LT(HeadingDistance(near_truth, truth), 5.0 * core::kDegToRad);
  EXPECT_LT(PositionDistance(near_twin, twin), 0.5);
  EXPECT_LT(HeadingDistance(near_twin, twin), 5.0 * core::kDegToRad);

  // Break the symmetry (one beacon moved): the same view is no longer ambiguous.
  BeaconMap broken = map;
  broken.beacons[1].world_p += Vec3(2.5, -1.5, 0.0);
  GamalloSearch unique(broken, GamalloSetup(75.0), area, MeritOptions{}, options);
  const auto seen = testing::SyntheticDetections(broken, truth, {0.5, 0.0, 0, 72.0}, &rng);
  const SearchResult one = unique.Search(seen, 5);
  EXPECT_FALSE(one.symmetric);
  EXPECT_LT(PositionDistance(one.best.world_T_robot, truth), 0.5);
}

TEST(GamalloSearch, GroupPosesLinksNeighboursOnly) {
  const std::vector<Pose2> poses = {{0, 0, 0}, {0.8, 0, 0}, {1.6, 0, 0.1}, {5, 5, 0}, {0, 0, 2.0}};
  const std::vector<int> group = GroupPoses(poses, 1.0, 20.0 * core::kDegToRad);
  EXPECT_EQ(group, (std::vector<int>{0, 0, 0, 1, 2}));
}

}  // namespace
}  // namespace omnisim::localization
