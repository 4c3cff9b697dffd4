// The museum guide robot: a slow differential base following a path, with camera-mount swing.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/sim/path_follower.h"
#include "omnisim/sim/simulation.h"
#include "test_worlds.h"

namespace omnisim::sim {
namespace {

SimModel MuseumModel(const RobotSpec& robot) {
  SimModel model = testing::ModelOn(testing::FloorOnly());
  model.ball_initial_position = Vec3(-20.0, -20.0, model.ball.radius);
  model.robots.push_back(robot);
  return model;
}

TEST(MuseumRobot, FollowsAPathWithoutSideSlip) {
  const std::vector<Vec2> path = {{0, 0}, {4, 0}, {4, 3}, {1, 5}};
  Simulation sim(MuseumModel(MuseumRobotSpec("guide", Pose2{0, 0, 0})), 3);
  PathFollower follower(path, PathFollowerConfig{});
  double max_lateral = 0.0, max_speed = 0.0, max_deviation = 0.0;
  int steps = 0;
  while (!follower.done() && steps < 60000) {
    const RobotState& r = sim.state().robots[0];
    if (steps % 20 == 0) sim.SetCommand(0, follower.Command(r.world_T_robot));  // 50 Hz loop
    const double yaw = r.world_T_robot.yaw;  // the heading the step's velocity was set with
    sim.Step();
    ++steps;
    const Twist2& v = sim.state().robots[0].world_v_robot;
    max_lateral = std::max(max_lateral, std::abs(-std::sin(yaw) * v.vx + std::cos(yaw) * v.vy));
    max_speed = std::max(max_speed, std::hypot(v.vx, v.vy));
    // Distance from the polyline.
    const Vec2 p = sim.state().robots[0].world_T_robot.translation();
    double d = 1e9;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const Vec2 ab = path[i] - path[i - 1];
      const double t = std::clamp((p - path[i - 1]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (path[i - 1] + t * ab - p).norm());
    }
    max_deviation = std::max(max_deviation, d);
  }
  const Pose2& end = sim.state().robots[0].world_T_robot;
  std::printf("museum path: %.1f s, end (%.3f, %.3f), max deviation %.3f m, max speed %.3f, "
              "max side velocity %.2e\n", sim.state().time, end.x, end.y, max_deviation,
              max_speed, max_lateral);
  ASSERT_TRUE(follower.done()) << "did not reach the end of the path";
  EXPECT_LT((end.translation() - path.back()).norm(), 0.06);
  EXPECT_LT(max_deviation, 0.35);   // corners are cut by about the lookahead
  EXPECT_LE(max_speed, 0.5 * (1 + 1e-9));
  EXPECT_LT(max_lateral, 1e-9);     // a differential base does not move sideways
}

TEST(MuseumRobot, IgnoresSidewaysCommands) {
  Simulation sim(MuseumModel(MuseumRobotSpec("guide", Pose2{0, 0, 0})), 3);
  sim.SetCommand(0, Twist2{0.0, 0.5, 0.0});
  sim.Advance(2.0);
  EXPECT_NEAR(sim.state().robots[0].world_T_robot.y, 0.0, 1e-12);
}

TEST(MuseumRobot, CameraMountSwingHasTheConfiguredSpread) {
  RobotSpec robot = MuseumRobotSpec("guide", Pose2{0, 0, 0});
  robot.mount_swing.correlation_length = 0.05;  // short, so one run gives many samples
  const double sigma = robot.mount_swing.roll_stddev;
  Simulation sim(MuseumModel(robot), 11);
  sim.SetCommand(0, Twist2{0.5, 0.0, 0.0});
  sim.Advance(1.0);  // up to speed
  double sum_roll2 = 0.0, sum_pitch2 = 0.0;
  int samples = 0;
  for (int i = 0; i < 1000; ++i) {  // one sample per 2 cm over 20 m
    sim.Advance(0.04);
    sum_roll2 += std::pow(sim.state().robots[0].mount_roll, 2);
    sum_pitch2 += std::pow(sim.state().robots[0].mount_pitch, 2);
    ++samples;
  }
  const double roll_std = std::sqrt(sum_roll2 / samples);
  const double pitch_std = std::sqrt(sum_pitch2 / samples);
  std::printf("mount swing: roll std %.5f, pitch std %.5f rad (configured %.5f)\n", roll_std,
              pitch_std, sigma);
  EXPECT_NEAR(roll_std / sigma, 1.0, 0.2);
  EXPECT_NEAR(pitch_std / sigma, 1.0, 0.2);

  // Standing still, the base keeps its tilt.
  sim.SetCommand(0, Twist2{});
  sim.Advance(2.0);
  const double roll = sim.state().robots[0].mount_roll;
  sim.Advance(1.0);
  EXPECT_EQ(sim.state().robots[0].mount_roll, roll);
}

TEST(PathFollower, TurnsInPlaceTowardsAPathBehind) {
  PathFollower follower({{0, 0}, {-3, 0}}, PathFollowerConfig{});
  const Twist2 command = follower.Command(Pose2{0, 0, 0});  // facing away from the path
  EXPECT_EQ(command.vx, 0.0);
  EXPECT_NE(command.omega, 0.0);
}

}  // namespace
}  // namespace omnisim::sim
