// Measurement models: analytic Jacobians against finite differences, the goal ray, and the
// least-squares refinement from a wrong start.
#include <cmath>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/localization/measurement.h"
#include "synthetic_observations.h"

namespace omnisim::localization {
namespace {

using testing::MslField;
using testing::Observe;

TEST(RayIntoGoal, HitsTheBackWallOrASideWall) {
  const FieldMap map = MslField();
  const FieldGoal& yellow = *map.Goal(GoalColour::kYellow);
  // Straight at the back centre from the field centre: 6.5 m.
  EXPECT_NEAR(*RayIntoGoal(yellow, {0.0, 0.0}, 0.0), 6.5, 1e-12);
  // From (5, 3) aiming at (6.25, -1): crosses the mouth, ends on the right side wall.
  const Vec2 from(5.0, 3.0), to(6.25, -1.0);
  const Vec2 d = to - from;
  EXPECT_NEAR(*RayIntoGoal(yellow, from, std::atan2(d.y(), d.x())), d.norm(), 1e-12);
  // Away from the goal: no hit.
  EXPECT_FALSE(RayIntoGoal(yellow, {0.0, 0.0}, core::kPi).has_value());
}

TEST(Predict, JacobiansMatchFiniteDifferences) {
  const FieldMap map = MslField();
  const Pose2 pose{-1.3, 0.8, 0.4};
  const auto obs = Observe(map, pose, 0.0);
  const auto measurements =
      MeasurementsOf(obs, map, {&map.posts[0], &map.posts[1], &map.posts[2], &map.posts[3]}, {});
  ASSERT_EQ(measurements.size(), 2u * 3u + 4u * 2u);
  for (const ScalarMeasurement& m : measurements) {
    Eigen::RowVector3d jac;
    ASSERT_TRUE(Predict(m, pose, &jac)) << m.label;
    for (int i = 0; i < 3; ++i) {
      Vec3 plus = pose.vector(), minus = pose.vector();
      plus[i] += 1e-5;
      minus[i] -= 1e-5;
      const double numeric = WrapAngle(*Predict(m, Pose2::FromVector(plus)) -
                                       *Predict(m, Pose2::FromVector(minus))) / 2e-5;
      EXPECT_NEAR(jac[i], numeric, 1e-5) << m.label << " d/d" << i;
    }
    // Perfect observations: zero innovation at the true pose.
    EXPECT_NEAR(*Innovation(m, pose), 0.0, 1e-9) << m.label;
  }
}

TEST(RefinePose, RecoversThePoseFromAWrongStart) {
  const FieldMap map = MslField();
  const Pose2 truth{2.2, -1.7, -2.0};
  const auto obs = Observe(map, truth, 0.0);
  const auto measurements =
      MeasurementsOf(obs, map, {&map.posts[0], &map.posts[1], &map.posts[2], &map.posts[3]}, {});
  const auto result = RefinePose(measurements, Pose2{1.5, -1.0, -1.7});
  ASSERT_TRUE(result);
  EXPECT_TRUE(result->converged);
  EXPECT_NEAR(PositionDistance(result->world_T_robot, truth), 0.0, 1e-6);
  EXPECT_NEAR(HeadingDistance(result->world_T_robot, truth), 0.0, 1e-6);
  EXPECT_LT(result->rms_normalised, 1e-4);
}

TEST(RefinePose, NeedsThreeMeasurements) {
  const FieldMap map = MslField();
  auto obs = Observe(map, Pose2{0.0, 0.0, 0.0}, 0.0);
  auto measurements = MeasurementsOf(obs, map, {}, {});
  measurements.resize(2);
  EXPECT_FALSE(RefinePose(measurements, Pose2{}).has_value());
}

}  // namespace
}  // namespace omnisim::localization
