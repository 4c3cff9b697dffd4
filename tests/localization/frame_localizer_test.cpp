// The paper's frame-by-frame localizer: the case it picks for what is visible, plausibility,
// the refinement, and Case IV's dead reckoning with the time since the last fix.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/localization/frame_localizer.h"
#include "synthetic_observations.h"

namespace omnisim::localization {
namespace {

using testing::MslField;
using testing::Observe;
using testing::WithoutGoal;
using testing::WithoutPosts;

OdometryReading Odom(double time, const Pose2& odom_T_robot) { return {time, odom_T_robot}; }

TEST(FrameLocalizer, PicksTheCaseByWhatIsVisible) {
  FrameLocalizer localizer(MslField());
  const Pose2 truth{-1.0, 1.5, 0.8};
  const auto all = Observe(localizer.map(), truth, 0.0);
  struct Row {
    Observations obs;
    LocalizationCase expected;
  } rows[] = {
      {all, LocalizationCase::kI},
      {WithoutPosts(all), LocalizationCase::kI},
      {WithoutGoal(all, GoalColour::kBlue), LocalizationCase::kIII},
      {WithoutPosts(WithoutGoal(all, GoalColour::kBlue)), LocalizationCase::kII},
      {WithoutPosts(WithoutGoal(all, GoalColour::kYellow)), LocalizationCase::kII},
  };
  for (const Row& row : rows) {
    const auto estimate = localizer.Solve(row.obs);
    ASSERT_TRUE(estimate);
    EXPECT_EQ(estimate->which, row.expected);
    EXPECT_LT(PositionDistance(estimate->world_T_robot, truth), 1e-6);
    EXPECT_LT(HeadingDistance(estimate->world_T_robot, truth), 1e-6);
    EXPECT_EQ(estimate->time_since_fix, 0.0);
  }
  Observations nothing;
  EXPECT_FALSE(localizer.Solve(nothing).has_value());
  // Both goals without ranges (and one edge occluded): Case I by resection.
  Observations no_ranges = WithoutPosts(all);
  for (GoalObservation& g : no_ranges.goals) g.range_centre.reset();
  no_ranges.goals[0].cw_edge_occluded = true;
  const auto resected = localizer.Solve(no_ranges);
  ASSERT_TRUE(resected);
  EXPECT_EQ(resected->which, LocalizationCase::kI);
  EXPECT_LT(PositionDistance(resected->world_T_robot, truth), 1e-6);
}

TEST(FrameLocalizer, CaseIIIIdentifiesTheCornerPost) {
  FrameLocalizer localizer(MslField());
  int right = 0, total = 0;
  for (double x = -5.0; x <= 5.0; x += 1.0) {
    for (double y = -3.0; y <= 3.0; y += 1.0) {
      const Pose2 truth{x, y, 0.3 * x};
      const auto all = Observe(localizer.map(), truth, 0.0);
      for (std::size_t post = 0; post < 4; ++post) {
        const auto obs = testing::OnlyPost(WithoutGoal(all, GoalColour::kBlue), post);
        const auto estimate = localizer.Solve(obs);
        ++total;
        if (estimate && estimate->which == LocalizationCase::kIII &&
            PositionDistance(estimate->world_T_robot, truth) < 1e-6) {
          ++right;
        }
      }
    }
  }
  std::printf("Case III with one post of unknown identity: %d of %d right\n", right, total);
  EXPECT_GE(right, total * 95 / 100);
}

TEST(FrameLocalizer, RefinementReducesNoisyCaseIErrors) {
  const FieldMap map = MslField();
  FrameLocalizer paper(map);
  FrameLocalizerOptions options;
  options.refine = true;
  FrameLocalizer refined(map, options);
  std::mt19937 rng(11);
  const testing::ObservationNoise noise{0.5 * core::kDegToRad, 0.05};
  double paper_sum = 0.0, refined_sum = 0.0;
  int n = 0;
  for (double x = -5.0; x <= 5.0; x += 0.5) {
    for (double y = -3.5; y <= 3.5; y += 0.5) {
      const Pose2 truth{x, y, 0.25 * y};
      const auto obs = WithoutPosts(Observe(map, truth, 0.0, noise, &rng));
      const auto a = paper.Solve(obs);
      const auto b = refined.Solve(obs);
      ASSERT_TRUE(a && b);
      EXPECT_TRUE(b->refined);
      paper_sum += PositionDistance(a->world_T_robot, truth);
      refined_sum += PositionDistance(b->world_T_robot, truth);
      ++n;
    }
  }
  std::printf("Case I mean error, 0.5 deg / 5 %%: paper %.3f m, refined %.3f m\n", paper_sum / n,
              refined_sum / n);
  EXPECT_LT(refined_sum, 0.6 * paper_sum);
}

TEST(FrameLocalizer, CaseIVDeadReckonsFromTheLastFix) {
  FrameLocalizer localizer(MslField());
  Observations nothing;
  EXPECT_EQ(localizer.Step(nothing, Odom(0.0, Pose2{})).which, LocalizationCase::kNone);
  const Pose2 truth{1.0, -1.0, 0.5};
  const Pose2 odom_start{10.0, 3.0, -1.0};  // the odometry frame is arbitrary
  auto fix = localizer.Step(Observe(localizer.map(), truth, 1.0), Odom(1.0, odom_start));
  ASSERT_EQ(fix.which, LocalizationCase::kI);
  // Drive without landmarks: 0.2 m ahead and 0.1 rad left per frame.
  Pose2 true_pose = truth, odom = odom_start;
  const Pose2 step{0.2, 0.0, 0.1};
  for (int i = 1; i <= 10; ++i) {
    true_pose = true_pose * step;
    odom = odom * step;
    nothing.time = 1.0 + 0.1 * i;
    const auto estimate = localizer.Step(nothing, Odom(nothing.time, odom));
    EXPECT_EQ(estimate.which, LocalizationCase::kIV);
    EXPECT_NEAR(estimate.time_since_fix, 0.1 * i, 1e-12);
    EXPECT_LT(PositionDistance(estimate.world_T_robot, true_pose), 1e-9);
    EXPECT_LT(HeadingDistance(estimate.world_T_robot, true_pose), 1e-9);
  }
  // Landmarks again: a fresh fix.
  const auto again = localizer.Step(Observe(localizer.map(), true_pose, 2.1), Odom(2.1, odom));
  EXPECT_EQ(again.which, LocalizationCase::kI);
  EXPECT_EQ(again.time_since_fix, 0.0);
}

TEST(FrameLocalizer, RejectsAnInvalidMap) {
  FieldMap map = MslField();
  EXPECT_FALSE(map.Validate().has_value());
  map.goals.pop_back();
  EXPECT_EQ(map.Validate()->key, "goals");
  EXPECT_THROW(FrameLocalizer{map}, std::invalid_argument);
  map = MslField();
  map.posts[1].radius = 0.0;
  EXPECT_EQ(map.Validate()->Message(), "posts[1].radius: must be > 0 (post '" + map.posts[1].name + "')");
  map = MslField();
  map.goals[1].name = map.goals[0].name;
  EXPECT_EQ(map.Validate()->key, "goals[1].name");
}

}  // namespace
}  // namespace omnisim::localization
