// The four cases of Sun et al. Sec. 3.2 on observations computed from known poses over the
// whole field: exact with perfect inputs; bounded errors with noise; the right Case II
// candidate by shape; Case III's resection with every corner post.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/localization/cases.h"
#include "synthetic_observations.h"

namespace omnisim::localization {
namespace {

using testing::MslField;
using testing::Observe;

// Poses on a 0.5 m grid over the field (inside the lines by 0.5 m) at six headings.
std::vector<Pose2> GridPoses() {
  std::vector<Pose2> poses;
  for (double x = -5.5; x <= 5.5 + 1e-9; x += 0.5) {
    for (double y = -3.5; y <= 3.5 + 1e-9; y += 0.5) {
      for (double yaw_deg : {-150.0, -60.0, 0.0, 45.0, 120.0, 180.0}) {
        poses.push_back(Pose2{x, y, WrapAngle(yaw_deg * core::kDegToRad)});
      }
    }
  }
  return poses;
}

TEST(InscribedCircleCentre, SeesTheChordAtTheAngle) {
  const Vec2 a(1.0, 0.0), b(-1.0, 0.0);
  for (double angle : {20.0 * core::kDegToRad, 90.0 * core::kDegToRad, 150.0 * core::kDegToRad, -40.0 * core::kDegToRad}) {
    const Vec2 c = InscribedCircleCentre(a, b, angle);
    const double radius = (a - c).norm();
    EXPECT_NEAR((b - c).norm(), radius, 1e-12);
    // The point of the robot's arc farthest from the chord: the robot is on the left of
    // a -> b (here y < 0) when b is seen counter-clockwise of a.
    const Vec2 o = c + radius * Vec2(0.0, angle > 0 ? -1.0 : 1.0);
    const double seen = WrapAngle(std::atan2((b - o).y(), (b - o).x()) -
                                  std::atan2((a - o).y(), (a - o).x()));
    EXPECT_NEAR(seen, angle, 1e-12);
  }
}

// Exact wherever the paper's model holds: the range read at the goal's centroid is the
// distance to the goal's back centre. From near a corner the centroid's ray meets the outside
// of a side wall first (the camera sees that wall); those poses are counted, not checked.
TEST(CaseI, ExactWithPerfectInputsWhereThePapersModelHolds) {
  const FieldMap map = MslField();
  double worst_position = 0.0, worst_heading = 0.0;
  int checked = 0, total = 0;
  for (const Pose2& truth : GridPoses()) {
    ++total;
    const auto obs = Observe(map, truth, 0.0);
    bool back_wall = true;
    for (const GoalObservation& g : obs.goals) {
      const FieldGoal& goal = *map.Goal(g.colour);
      back_wall &= std::abs(*g.range_centre - (goal.BackCentre() - truth.translation()).norm()) <
                   1e-12;
    }
    const auto pose = SolveCaseI(*obs.Goal(GoalColour::kYellow), *obs.Goal(GoalColour::kBlue), map);
    ASSERT_TRUE(pose) << truth.x << " " << truth.y;
    if (!back_wall) continue;
    ++checked;
    worst_position = std::max(worst_position, PositionDistance(*pose, truth));
    worst_heading = std::max(worst_heading, HeadingDistance(*pose, truth));
  }
  std::printf("Case I exact at %d of %d grid poses (the rest see a side wall)\n", checked, total);
  EXPECT_GE(checked, total * 85 / 100);
  EXPECT_LT(worst_position, 1e-9);
  EXPECT_LT(worst_heading, 1e-9);
}

// Realistic noise for the conical camera at 320x240: 0.5 degrees on bearings, 3 % on ranges.
TEST(CaseI, NoisyInputsGiveBoundedErrors) {
  const FieldMap map = MslField();
  std::mt19937 rng(5);
  const testing::ObservationNoise noise{0.5 * core::kDegToRad, 0.03};
  double sum_position = 0.0, sum_heading = 0.0, max_position = 0.0;
  int n = 0;
  for (const Pose2& truth : GridPoses()) {
    const auto obs = Observe(map, truth, 0.0, noise, &rng);
    const auto pose = SolveCaseI(*obs.Goal(GoalColour::kYellow), *obs.Goal(GoalColour::kBlue), map);
    ASSERT_TRUE(pose);
    const double e = PositionDistance(*pose, truth);
    sum_position += e;
    max_position = std::max(max_position, e);
    sum_heading += HeadingDistance(*pose, truth);
    ++n;
  }
  const double mean_position = sum_position / n, mean_heading = sum_heading / n / core::kDegToRad;
  std::printf("Case I, noise 0.5 deg / 3 %%: mean %.3f m, max %.3f m, heading %.2f deg (%d poses)\n",
              mean_position, max_position, mean_heading, n);
  // Observed: mean 0.26 m, heading 2.5 degrees; the ranges dominate (3 % of 6 m is 0.18 m).
  EXPECT_LT(mean_position, 0.35);
  EXPECT_LT(mean_heading, 3.5);
}

TEST(CaseII, TheTruePoseIsACandidateAndTheShapePicksIt) {
  const FieldMap map = MslField();
  int solved = 0, total = 0;
  for (const Pose2& truth : GridPoses()) {
    const auto obs = Observe(map, truth, 0.0);
    for (const GoalObservation& goal : obs.goals) {
      ++total;
      const CaseIICandidates c = SolveCaseIICandidates(goal, map);
      ASSERT_TRUE(c.type_i || c.type_ii);
      const auto chosen = SolveCaseII(goal, map);
      ASSERT_TRUE(chosen);
      EXPECT_LT(PositionDistance(*chosen, truth), 1e-6) << truth.x << " " << truth.y;
      EXPECT_LT(HeadingDistance(*chosen, truth), 1e-6);
      // The other candidate is the mirror image across the goal's axis (y -> -y here).
      const auto& other = goal.shape.centroid_lean > 0.0 ? c.type_ii : c.type_i;
      if (other && std::abs(truth.y) > 1e-9) {
        EXPECT_NEAR(other->x, truth.x, 1e-6);
        EXPECT_NEAR(other->y, -truth.y, 1e-6);
      }
      ++solved;
    }
  }
  EXPECT_EQ(solved, total);
}

TEST(CaseII, TheWrongShapeTypeGivesTheMirrorPose) {
  const FieldMap map = MslField();
  const Pose2 truth{2.0, 2.5, -0.3};
  auto goal = *Observe(map, truth, 0.0).Goal(GoalColour::kYellow);
  goal.shape.centroid_lean = -goal.shape.centroid_lean;
  const auto wrong = SolveCaseII(goal, map);
  ASSERT_TRUE(wrong);
  EXPECT_NEAR(wrong->y, -2.5, 1e-6);
}

TEST(ResectThreeBearings, ExactForThreeKnownPoints) {
  const Vec2 points[3] = {{6.0, 1.0}, {6.0, -1.0}, {-6.5, 4.5}};
  const Pose2 truth{0.7, -1.2, 2.5};
  double bearings[3];
  for (int i = 0; i < 3; ++i) {
    const Vec2 d = points[i] - truth.translation();
    bearings[i] = WrapAngle(std::atan2(d.y(), d.x()) - truth.yaw);
  }
  const auto pose = ResectThreeBearings(points, bearings);
  ASSERT_TRUE(pose);
  EXPECT_NEAR(PositionDistance(*pose, truth), 0.0, 1e-9);
  EXPECT_NEAR(HeadingDistance(*pose, truth), 0.0, 1e-9);
}

TEST(CaseIII, ExactWithEveryPostAndGoal) {
  const FieldMap map = MslField();
  int solved = 0, total = 0;
  double worst = 0.0;
  for (const Pose2& truth : GridPoses()) {
    const auto obs = Observe(map, truth, 0.0);
    for (const GoalObservation& goal : obs.goals) {
      for (std::size_t i = 0; i < map.posts.size(); ++i) {
        ++total;
        const auto pose = SolveCaseIII(goal, obs.posts[i], map.posts[i], map);
        if (!pose) continue;
        ++solved;
        worst = std::max(worst, PositionDistance(*pose, truth));
        EXPECT_LT(HeadingDistance(*pose, truth), 1e-6);
      }
    }
  }
  std::printf("Case III: %d of %d (pose, goal, post) solved, worst error %.2e m\n", solved,
              total, worst);
  EXPECT_LT(worst, 1e-6);
  EXPECT_GE(solved, total * 97 / 100);  // the rest lie on (or next to) the danger circle
}

}  // namespace
}  // namespace omnisim::localization
