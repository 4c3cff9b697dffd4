// The whole perception step on synthetic frames of the paper's camera (noise 2 grey levels,
// blur 0.5 px): goal edges, posts and the ball against the truth; the goal split at the seam;
// an occluded goal edge; and the frame's pose through localization.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/localization/frame_localizer.h"
#include "vision_fixtures.h"

namespace omnisim::vision {
namespace {

using localization::GoalColour;
using localization::Pose2;
using localization::Vec2;
using localization::WrapAngle;
using testing::BearingFrom;
using testing::MslField;
using testing::SunPerception;

struct Truth {
  Pose2 pose;
  Vec2 ball;
};

const Truth kPoses[] = {
    {{-2.0, 0.0, 0.0}, {-1.0, 0.0}},   // the scene of scenes/msl_sun2004.yaml
    {{1.0, 1.5, 0.7}, {2.0, 0.8}},
    {{-3.5, -2.0, -2.2}, {-3.0, -1.0}},
    {{2.5, -1.0, 3.0}, {1.0, -1.5}},
    {{0.0, 2.5, -1.57}, {0.3, 1.2}},
};

TEST(Sun2004Perception, GoalEdgesPostsAndBallMatchTheTruth) {
  double worst_edge = 0.0, worst_post = 0.0, worst_ball_bearing = 0.0, worst_ball_range = 0.0;
  double worst_goal_range = 0.0;
  for (const Truth& t : kPoses) {
    const auto frame = testing::Frame(t.pose, t.ball);
    const auto obs = SunPerception().Process(frame.bgr, 0.0);
    ASSERT_EQ(obs.goals.size(), 2u) << t.pose.x << " " << t.pose.y;
    for (const auto& g : obs.goals) {
      const auto& goal = *MslField().Goal(g.colour);
      if (!g.ccw_edge_occluded) {
        worst_edge = std::max(worst_edge, std::abs(WrapAngle(g.bearing_ccw - BearingFrom(t.pose, goal.LeftPost()))));
      }
      if (!g.cw_edge_occluded) {
        worst_edge = std::max(worst_edge, std::abs(WrapAngle(g.bearing_cw - BearingFrom(t.pose, goal.RightPost()))));
      }
      ASSERT_TRUE(g.range_centre);
      const double truth = *localization::RayIntoGoal(goal, t.pose.translation(),
                                                       t.pose.yaw + g.range_bearing);
      worst_goal_range = std::max(worst_goal_range, std::abs(*g.range_centre - truth) / truth);
    }
    // Every post seen is one of the map's on its side, at the right bearing.
    for (const auto& p : obs.posts) {
      double best = core::kPi;
      for (const auto* post : MslField().PostsOnSide(p.side)) {
        best = std::min(best, std::abs(WrapAngle(p.bearing - BearingFrom(t.pose, post->position))));
      }
      worst_post = std::max(worst_post, best);
    }
    EXPECT_GE(obs.posts.size(), 2u);
    ASSERT_TRUE(obs.ball);
    worst_ball_bearing = std::max(worst_ball_bearing, std::abs(WrapAngle(obs.ball->bearing - BearingFrom(t.pose, t.ball))));
    const double range = (t.ball - t.pose.translation()).norm();
    worst_ball_range = std::max(worst_ball_range, std::abs(obs.ball->range - range) / range);
  }
  std::printf("worst errors: goal edge %.2f deg, goal range %.1f %%, post %.2f deg, ball %.2f deg "
              "and %.1f %%\n", worst_edge / core::kDegToRad, 100 * worst_goal_range, worst_post / core::kDegToRad,
              worst_ball_bearing / core::kDegToRad, 100 * worst_ball_range);
  EXPECT_LT(worst_edge, 1.0 * core::kDegToRad);
  EXPECT_LT(worst_goal_range, 0.06);  // observed 3.8 %: half a pixel is 4 % at 9 m
  EXPECT_LT(worst_post, 1.0 * core::kDegToRad);
  EXPECT_LT(worst_ball_bearing, 1.0 * core::kDegToRad);
  EXPECT_LT(worst_ball_range, 0.05);
}

// The blue goal straight behind the robot is cut by the panorama's seam and mended.
TEST(Sun2004Perception, AGoalBehindTheRobotIsMendedAtTheSeam) {
  const Pose2 pose{-1.0, 0.3, 0.0};
  PerceptionDebug debug;
  const auto obs = SunPerception().Process(testing::Frame(pose, std::nullopt).bgr, 0.0, &debug);
  const auto* blue = obs.Goal(GoalColour::kBlue);
  ASSERT_NE(blue, nullptr);
  bool split = false;
  for (const Blob& b : debug.goal_blobs) split |= b.split_at_seam;
  EXPECT_TRUE(split);
  const auto& goal = *MslField().Goal(GoalColour::kBlue);
  EXPECT_NEAR(WrapAngle(blue->bearing_ccw - BearingFrom(pose, goal.LeftPost())), 0.0, 1.0 * core::kDegToRad);
  EXPECT_NEAR(WrapAngle(blue->bearing_cw - BearingFrom(pose, goal.RightPost())), 0.0, 1.0 * core::kDegToRad);
}

// And the ball straight behind it too (paper Fig. 7c).
TEST(Sun2004Perception, TheBallBehindTheRobotIsMendedAtTheSeam) {
  const Pose2 pose{1.0, 1.0, 0.5};
  const Vec2 ball = pose * Vec2(-1.2, 0.0);
  const auto obs = SunPerception().Process(testing::Frame(pose, ball).bgr, 0.0);
  ASSERT_TRUE(obs.ball);
  EXPECT_TRUE(obs.ball->split_at_seam);
  EXPECT_NEAR(std::abs(obs.ball->bearing), core::kPi, 1.0 * core::kDegToRad);
  EXPECT_NEAR(obs.ball->range, 1.2, 0.06);
}

// A tall robot (0.8 m, above the camera) standing in front of the yellow goal's right post:
// that edge is the robot's. (A robot lower than the camera leaves the goal's top visible
// above it, and the edge there is the post's.)
TEST(Sun2004Perception, AnOccludedGoalEdgeIsMarked) {
  const Pose2 pose{1.0, 0.0, 0.0};
  SyntheticRobot robot{"magenta_1", {3.0, -0.4, 0.0}};
  robot.height = 0.8;
  robot.marker_rgb = {0.85f, 0.05f, 0.65f};
  const auto obs = SunPerception().Process(testing::Frame(pose, std::nullopt, {robot}).bgr, 0.0);
  const auto* yellow = obs.Goal(GoalColour::kYellow);
  ASSERT_NE(yellow, nullptr);
  EXPECT_TRUE(yellow->cw_edge_occluded);
  // The edge seen there is the robot's, degrees away from the post.
  EXPECT_GT(std::abs(WrapAngle(yellow->bearing_cw -
                               BearingFrom(pose, MslField().Goal(GoalColour::kYellow)->RightPost()))),
            2.0 * core::kDegToRad);
  EXPECT_FALSE(yellow->ccw_edge_occluded);
  EXPECT_NEAR(WrapAngle(yellow->bearing_ccw -
                        BearingFrom(pose, MslField().Goal(GoalColour::kYellow)->LeftPost())),
              0.0, 1.0 * core::kDegToRad);
  EXPECT_FALSE(obs.obstacles.empty());
}

// A robot right in front of the goal's middle hides its floor contact there: the range is
// read in the nearest column that still shows it, not on the robot's top.
TEST(Sun2004Perception, AGoalBottomHiddenByARobotIsRangedBesideIt) {
  const Pose2 pose{0.0, 0.0, 0.0};
  const SyntheticRobot robot{"cyan_4", {4.0, 0.0, 0.0}};
  const auto obs = SunPerception().Process(testing::Frame(pose, std::nullopt, {robot}).bgr, 0.0);
  const auto* yellow = obs.Goal(GoalColour::kYellow);
  ASSERT_NE(yellow, nullptr);
  ASSERT_TRUE(yellow->range_centre);
  EXPECT_GT(std::abs(yellow->range_bearing), 3.0 * core::kDegToRad);  // beside the robot (+-3.2 degrees)
  const double truth = *localization::RayIntoGoal(*MslField().Goal(GoalColour::kYellow),
                                                  pose.translation(), yellow->range_bearing);
  EXPECT_NEAR(*yellow->range_centre, truth, 0.06 * truth);
}

// A robot hides a corner post's bottom band: the two bands still seen (middle and top) do not
// tell its side, and the observation says so instead of naming the wrong one.
TEST(Sun2004Perception, APostWithItsBottomHiddenHasNoSide) {
  const Pose2 pose{-2.0, 0.0, 0.0};
  const auto& post = MslField().posts[1];  // post_2 at (-6.5, 4.5): blue-yellow-blue
  const Vec2 towards = (post.position - pose.translation()).normalized();
  const SyntheticRobot robot{"cyan_5", {-2.0 + 4.0 * towards.x(), 4.0 * towards.y(), 0.3}};
  const auto obs = SunPerception().Process(testing::Frame(pose, std::nullopt, {robot}).bgr, 0.0);
  const double expected = BearingFrom(pose, post.position);
  const localization::PostObservation* seen = nullptr;
  for (const auto& p : obs.posts) {
    if (std::abs(WrapAngle(p.bearing - expected)) < 2.0 * core::kDegToRad) seen = &p;
  }
  ASSERT_NE(seen, nullptr);
  EXPECT_FALSE(seen->side_known);
  EXPECT_FALSE(seen->range.has_value());
  // Localization then considers every post for it, and finds post_2.
  localization::FrameLocalizer localizer(MslField());
  const auto identities = localizer.IdentifyPosts(obs, pose);
  for (std::size_t i = 0; i < obs.posts.size(); ++i) {
    if (&obs.posts[i] == seen) {
      EXPECT_EQ(identities[i]->name, "post_2");
    }
  }
}

// From pixels to pose: the paper's frame-by-frame method and its refinement.
TEST(Sun2004Perception, FramesLocalizeTheRobot) {
  localization::FrameLocalizer paper(MslField());
  localization::FrameLocalizerOptions options;
  options.refine = true;
  localization::FrameLocalizer refined(MslField(), options);
  double paper_sum = 0.0, refined_sum = 0.0, refined_heading = 0.0;
  int n = 0;
  for (const Truth& t : kPoses) {
    const auto obs = SunPerception().Process(testing::Frame(t.pose, t.ball).bgr, 0.0);
    const auto a = paper.Solve(obs);
    const auto b = refined.Solve(obs);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->which, localization::LocalizationCase::kI);
    paper_sum += localization::PositionDistance(a->world_T_robot, t.pose);
    refined_sum += localization::PositionDistance(b->world_T_robot, t.pose);
    refined_heading += localization::HeadingDistance(b->world_T_robot, t.pose);
    ++n;
  }
  std::printf("synthetic frames, mean position error: paper Case I %.3f m, refined %.3f m "
              "(heading %.2f deg)\n", paper_sum / n, refined_sum / n, refined_heading / n / core::kDegToRad);
  EXPECT_LT(refined_sum / n, 0.10);
  EXPECT_LT(refined_heading / n, 1.0 * core::kDegToRad);
  EXPECT_LT(paper_sum / n, 0.3);  // observed 0.19 m: the ranges' errors
}

TEST(PerceptionOptions, RejectsOptionsOutOfRange) {
  PerceptionOptions options;
  EXPECT_FALSE(options.Validate().has_value());
  options.ball_min_k = 1.5;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->Message(), "ball_min_k: must lie in [0, 1]");
  options = {};
  options.min_post_band_area = 0;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->key, "min_post_band_area");
}

TEST(Sun2004Perception, RejectsAnImageOfTheWrongSize) {
  EXPECT_THROW(SunPerception().Process(cv::Mat(100, 100, CV_8UC3), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace omnisim::vision

namespace omnisim::vision {
namespace {

// Sec. 2.3: E tells a goal from a corner post anywhere on the field (the threshold of
// PerceptionOptions::min_goal_e lies between them; a post's E is its bottom band's, the
// landmark's bottom), and the panorama's K of a goal stays near 1.
TEST(Sun2004Perception, EigenAreaSeparatesGoalsFromPostsOverTheField) {
  double min_goal_e = 1e9, max_post_e = 0.0, min_goal_k = 1.0;
  int frames = 0, posts = 0;
  for (double x = -5.0; x <= 5.0; x += 2.5) {
    for (double y = -3.0; y <= 3.0; y += 1.5) {
      const auto obs = SunPerception().Process(
          testing::Frame(localization::Pose2{x, y, 0.7 * x - y}, std::nullopt).bgr, 0.0);
      ++frames;
      for (const auto& g : obs.goals) {
        min_goal_e = std::min(min_goal_e, g.shape.e);
        min_goal_k = std::min(min_goal_k, g.shape.k);
      }
      for (const auto& p : obs.posts) {
        max_post_e = std::max(max_post_e, p.shape.e);
        ++posts;
      }
      EXPECT_EQ(obs.goals.size(), 2u) << x << " " << y;
    }
  }
  std::printf("over %d frames: goals' E >= %.2f, posts' E <= %.2f (%d posts; threshold %.1f); "
              "goals' K >= %.2f\n", frames, min_goal_e, max_post_e, posts,
              SunPerception().options().min_goal_e, min_goal_k);
  EXPECT_GT(min_goal_e, SunPerception().options().min_goal_e);
  EXPECT_LT(max_post_e, SunPerception().options().min_goal_e);
  EXPECT_GT(posts, 2 * frames);
}

}  // namespace
}  // namespace omnisim::vision

namespace omnisim::vision {
namespace {

// The scene of scenes/msl_sun2004.yaml: five other robots, two of them goalkeepers standing
// in the goal mouths. Lower than the camera, they hide the goals' lower middle but not their
// edges, which stay right; the refined pose stays good.
TEST(Sun2004Perception, TheSceneWithRobotsInFrontOfTheGoals) {
  auto robot = [](const char* name, double x, double y, double yaw_deg, bool magenta) {
    SyntheticRobot r{name, {x, y, yaw_deg * core::kDegToRad}};
    if (magenta) r.marker_rgb = {0.85f, 0.05f, 0.65f};
    return r;
  };
  const std::vector<SyntheticRobot> robots = {
      robot("cyan_2", -5.4, 0.3, 0, false), robot("cyan_3", -3.0, 2.5, 30, false),
      robot("magenta_1", 5.4, -0.2, 180, true), robot("magenta_2", 1.5, -1.2, 160, true),
      robot("magenta_3", 0.5, 2.0, -150, true)};
  const Pose2 pose{-2.0, 0.0, 0.0};
  const auto obs = SunPerception().Process(testing::Frame(pose, Vec2(-1.0, 0.0), robots).bgr, 0.0);
  ASSERT_EQ(obs.goals.size(), 2u);
  int occluded = 0;
  for (const auto& g : obs.goals) {
    const auto& goal = *MslField().Goal(g.colour);
    occluded += g.cw_edge_occluded + g.ccw_edge_occluded;
    // The goalkeeper hides the goal's bottom at the centroid: the range is read beside it.
    ASSERT_TRUE(g.range_centre);
    const double truth = *localization::RayIntoGoal(goal, pose.translation(), pose.yaw + g.range_bearing);
    std::printf("  %s goal: range %.2f m at %.1f deg (centroid %.1f deg), truth %.2f m\n",
                localization::GoalColourName(g.colour), *g.range_centre, g.range_bearing / core::kDegToRad,
                g.bearing_centroid / core::kDegToRad, truth);
    EXPECT_NEAR(*g.range_centre, truth, 0.06 * truth);
    if (!g.ccw_edge_occluded) {
      EXPECT_NEAR(WrapAngle(g.bearing_ccw - BearingFrom(pose, goal.LeftPost())), 0.0, 1.0 * core::kDegToRad);
    }
    if (!g.cw_edge_occluded) {
      EXPECT_NEAR(WrapAngle(g.bearing_cw - BearingFrom(pose, goal.RightPost())), 0.0, 1.0 * core::kDegToRad);
    }
  }
  EXPECT_GE(obs.obstacles.size(), 4u);
  ASSERT_TRUE(obs.ball);
  localization::FrameLocalizerOptions options;
  options.refine = true;
  const auto estimate = localization::FrameLocalizer(MslField(), options).Solve(obs);
  ASSERT_TRUE(estimate);
  std::printf("scene with robots: %d goal edges occluded, %zu obstacles, refined error %.3f m, "
              "%.2f deg\n", occluded, obs.obstacles.size(),
              localization::PositionDistance(estimate->world_T_robot, pose),
              localization::HeadingDistance(estimate->world_T_robot, pose) / core::kDegToRad);
  EXPECT_LT(localization::PositionDistance(estimate->world_T_robot, pose), 0.15);
  EXPECT_LT(localization::HeadingDistance(estimate->world_T_robot, pose), 1.0 * core::kDegToRad);
}

}  // namespace
}  // namespace omnisim::vision
