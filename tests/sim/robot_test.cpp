// Robots: command limits, frames, and collisions with walls, goal posts, each other and the ball.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/sim/simulation.h"
#include "test_worlds.h"

namespace omnisim::sim {
namespace {

using testing::FloorOnly;
using testing::ModelOn;
using testing::MslField;

// The floor with the ball parked out of the robots' way.
SimModel RobotModel(const WorldDescription& world) {
  SimModel model = ModelOn(world);
  model.ball_initial_position = Vec3(-3.0, -3.0, model.ball.radius);
  return model;
}

struct Extremes {
  double max_speed = 0.0, max_omega = 0.0;      // body, world frame
  double max_accel = 0.0, max_angular_accel = 0.0;  // body, world frame
  double max_wheel_accel = 0.0;                 // wheels' twist, robot frame
};

Extremes DriveAndMeasure(Simulation& sim, int steps) {
  const double dt = sim.model().time_step;
  Extremes e;
  Twist2 previous = sim.state().robots[0].world_v_robot;
  Twist2 previous_wheels = sim.state().robots[0].wheel_twist_robot;
  for (int i = 0; i < steps; ++i) {
    sim.Step();
    const Twist2& v = sim.state().robots[0].world_v_robot;
    const Twist2& w = sim.state().robots[0].wheel_twist_robot;
    e.max_speed = std::max(e.max_speed, std::hypot(v.vx, v.vy));
    e.max_omega = std::max(e.max_omega, std::abs(v.omega));
    e.max_accel = std::max(e.max_accel, std::hypot(v.vx - previous.vx, v.vy - previous.vy) / dt);
    e.max_angular_accel = std::max(e.max_angular_accel, std::abs(v.omega - previous.omega) / dt);
    e.max_wheel_accel = std::max(
        e.max_wheel_accel, std::hypot(w.vx - previous_wheels.vx, w.vy - previous_wheels.vy) / dt);
    previous = v;
    previous_wheels = w;
  }
  return e;
}

TEST(RobotDrive, SpeedAndAccelerationLimitsAreObeyed) {
  SimModel model = RobotModel(FloorOnly());
  model.robots.push_back(MslRobotSpec("r", Pose2{0, 0, 0.4}));
  const RobotLimits limits = model.robots[0].limits;
  {
    Simulation sim(model, 1);
    sim.SetCommand(0, Twist2{10.0, -4.0, 0.0});  // beyond the speed limit
    const Extremes e = DriveAndMeasure(sim, 3000);
    std::printf("linear: max speed %.6f m/s, max accel %.6f m/s^2\n", e.max_speed, e.max_accel);
    EXPECT_LE(e.max_speed, limits.max_speed * (1 + 1e-9));
    EXPECT_GT(e.max_speed, limits.max_speed * (1 - 1e-9));  // and it gets there
    EXPECT_LE(e.max_accel, limits.max_acceleration * (1 + 1e-6));
  }
  {
    Simulation sim(model, 1);
    sim.SetCommand(0, Twist2{0.0, 0.0, -20.0});
    const Extremes e = DriveAndMeasure(sim, 3000);
    std::printf("angular: max omega %.6f rad/s, max accel %.6f rad/s^2\n", e.max_omega,
                e.max_angular_accel);
    EXPECT_LE(e.max_omega, limits.max_omega * (1 + 1e-9));
    EXPECT_GT(e.max_omega, limits.max_omega * (1 - 1e-9));
    EXPECT_LE(e.max_angular_accel, limits.max_angular_acceleration * (1 + 1e-6));
  }
}

TEST(RobotDrive, TurningWhileDrivingIsLimitedByGrip) {
  // Full speed while spinning at full rate asks for |v| omega = 21 m/s^2 of centripetal
  // acceleration; the wheels obey their limits and the body slides within the carpet's grip.
  SimModel model = RobotModel(FloorOnly());
  model.robots.push_back(MslRobotSpec("r", Pose2{0, 0, 0.0}));
  const RobotSpec& spec = model.robots[0];
  Simulation sim(model, 1);
  sim.SetCommand(0, Twist2{10.0, 0.0, 20.0});
  const Extremes e = DriveAndMeasure(sim, 3000);
  std::printf("spin+drive: max speed %.4f, max accel %.4f (grip %.4f), wheel accel %.4f\n",
              e.max_speed, e.max_accel, spec.traction_coefficient * 9.81, e.max_wheel_accel);
  EXPECT_LE(e.max_wheel_accel, spec.limits.max_acceleration * (1 + 1e-6));
  EXPECT_LE(e.max_speed, spec.limits.max_speed * (1 + 1e-9));
  EXPECT_LE(e.max_accel, spec.traction_coefficient * 9.81 * (1 + 1e-6));
  EXPECT_GT(sim.state().robots[0].slip_distance, 1.0);
}

TEST(RobotDrive, AccelerationLimitHoldsWithoutTurning) {
  SimModel model = RobotModel(FloorOnly());
  model.robots.push_back(MslRobotSpec("r", Pose2{0, 0, 0.0}));
  Simulation sim(model, 1);
  sim.SetCommand(0, Twist2{3.0, 0.0, 0.0});
  sim.Advance(0.5);
  // 3 m/s^2 for 0.5 s: 1.5 m/s, 0.375 m.
  EXPECT_NEAR(sim.state().robots[0].world_v_robot.vx, 1.5, 1e-6);
  EXPECT_NEAR(sim.state().robots[0].world_T_robot.x, 0.375, 0.002);
}

TEST(RobotDrive, CommandIsInTheRobotFrame) {
  SimModel model = RobotModel(FloorOnly());
  model.robots.push_back(MslRobotSpec("r", Pose2{0, 0, core::kPi / 2}));  // facing +y
  Simulation sim(model, 1);
  sim.SetCommand(0, Twist2{0.0, 1.0, 0.0});  // to the robot's left = world -x
  sim.Advance(2.0);
  const Pose2& p = sim.state().robots[0].world_T_robot;
  EXPECT_LT(p.x, -1.5);
  EXPECT_NEAR(p.y, 0.0, 1e-9);
  EXPECT_NEAR(p.yaw, core::kPi / 2, 1e-9);
}

TEST(RobotCollision, StopsAtTheWall) {
  SimModel model = RobotModel(MslField());  // east wall's inner face at x = 7
  model.robots.push_back(MslRobotSpec("r", Pose2{5.0, 3.0, 0.0}));
  Simulation sim(model, 1);
  sim.SetCommand(0, Twist2{2.0, 0.0, 0.0});
  sim.Advance(3.0);
  const RobotState& r = sim.state().robots[0];
  std::printf("wall: x %.4f, vx %.5f, slip %.3f m\n", r.world_T_robot.x, r.world_v_robot.vx,
              r.slip_distance);
  EXPECT_LT(r.world_T_robot.x, 7.0 - 0.26 + 0.005);
  EXPECT_GT(r.world_T_robot.x, 7.0 - 0.26 - 0.02);
  EXPECT_NEAR(r.world_v_robot.vx, 0.0, 0.01);
  EXPECT_TRUE(r.in_contact);
  EXPECT_NEAR(r.world_T_robot.yaw, 0.0, 1e-3);  // upright and not spun by the impact
}

TEST(RobotCollision, BlockedByAGoalPost) {
  SimModel model = RobotModel(MslField());
  const double post_x = 6.0625, post_y = 1.0625, post_r = 0.0625;
  model.robots.push_back(MslRobotSpec("r", Pose2{4.0, post_y, 0.0}));
  Simulation sim(model, 1);
  sim.SetCommand(0, Twist2{1.5, 0.0, 0.0});
  double min_gap = 1e9;
  for (int i = 0; i < 3000; ++i) {
    sim.Step();
    const Pose2& p = sim.state().robots[0].world_T_robot;
    min_gap = std::min(min_gap, std::hypot(p.x - post_x, p.y - post_y) - 0.26 - post_r);
  }
  const RobotState& r = sim.state().robots[0];
  std::printf("post: min gap %.4f m, final x %.4f\n", min_gap, r.world_T_robot.x);
  EXPECT_GT(min_gap, -0.01);  // no driving through the post
  EXPECT_LT(r.world_T_robot.x, post_x - 0.26);
  EXPECT_NEAR(std::hypot(r.world_v_robot.vx, r.world_v_robot.vy), 0.0, 0.02);
}

TEST(RobotCollision, StrongerRobotPushesAWeakerOne) {
  SimModel model = RobotModel(FloorOnly());
  RobotSpec pusher = MslRobotSpec("pusher", Pose2{0.0, 0.0, 0.0});
  pusher.mass = 40.0;
  RobotSpec pushed = MslRobotSpec("pushed", Pose2{0.6, 0.0, 0.0});  // 8 cm gap
  pushed.mass = 20.0;
  model.robots = {pusher, pushed};
  Simulation sim(model, 1);
  sim.SetCommand(0, Twist2{1.0, 0.0, 0.0});
  sim.SetCommand(1, Twist2{});  // holds still with its wheels
  sim.Advance(3.0);
  const RobotState& a = sim.state().robots[0];
  const RobotState& b = sim.state().robots[1];
  std::printf("push: pusher x %.3f, pushed x %.3f, pushed slip %.3f m\n", a.world_T_robot.x,
              b.world_T_robot.x, b.slip_distance);
  EXPECT_GT(b.world_T_robot.x, 0.6 + 1.5) << "the weaker robot is shoved along";
  EXPECT_GT(b.world_T_robot.x - a.world_T_robot.x, 0.52 - 0.01) << "bodies do not overlap";
  EXPECT_TRUE(b.in_contact);
}

TEST(RobotCollision, EqualRobotsPushingHeadOnStall) {
  SimModel model = RobotModel(FloorOnly());
  model.robots = {MslRobotSpec("a", Pose2{-0.5, 0.0, 0.0}),
                  MslRobotSpec("b", Pose2{0.5, 0.0, core::kPi})};
  Simulation sim(model, 1);
  sim.SetCommand(0, Twist2{1.0, 0.0, 0.0});
  sim.SetCommand(1, Twist2{1.0, 0.0, 0.0});
  sim.Advance(3.0);
  const RobotState& a = sim.state().robots[0];
  const RobotState& b = sim.state().robots[1];
  EXPECT_NEAR(a.world_T_robot.x, -0.26, 0.02);
  EXPECT_NEAR(b.world_T_robot.x, 0.26, 0.02);
  EXPECT_GT(a.slip_distance, 2.0);
  EXPECT_GT(b.slip_distance, 2.0);
}

TEST(RobotCollision, RobotDrivingIntoTheBallKnocksItAway) {
  SimModel model = RobotModel(FloorOnly());
  model.ball_initial_position = Vec3(1.0, 0.0, model.ball.radius);
  model.robots.push_back(MslRobotSpec("r", Pose2{0.0, 0.0, 0.0}));
  const double e = model.robots[0].material.restitution;  // robot against the ball
  Simulation sim(model, 1);
  sim.SetCommand(0, Twist2{2.0, 0.0, 0.0});
  double robot_v_at_hit = 0.0, max_ball_v = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const double robot_v = sim.state().robots[0].world_v_robot.vx;
    sim.Step();
    const double ball_v = sim.state().ball.world_v_ball.x();
    if (ball_v > max_ball_v) {
      max_ball_v = ball_v;
      if (robot_v_at_hit == 0.0) robot_v_at_hit = robot_v;
    }
  }
  // A 35 kg robot against a 0.43 kg ball: the ball leaves at about (1 + e) times its speed
  // (less what the carpet's friction takes while the ball slides during the contact).
  std::printf("robot hit ball at %.3f m/s; ball max %.3f m/s\n", robot_v_at_hit, max_ball_v);
  EXPECT_GT(max_ball_v, (1.0 + e) * robot_v_at_hit * 0.9);
  EXPECT_LT(max_ball_v, (1.0 + e) * robot_v_at_hit * 1.02);
}

// More touching pairs than Bullet's contact pools hold (sim/src/simulation.cpp keeps 128
// manifolds and 128 collision algorithms; past them Bullet allocates from the heap): 136 pairs
// of robots pushing head-on, as EqualRobotsPushingHeadOnStall's one pair, side by side. Every
// pair touches and stalls where the single pair does.
TEST(RobotCollision, MorePairsThanBulletsPoolsAllStall) {
  SimModel model = RobotModel(FloorOnly());
  model.ball_initial_position = Vec3(-30.0, -30.0, model.ball.radius);
  const double radius = 0.26;
  std::vector<Vec3> centres;  // each pair's midpoint
  for (int column = 0; column < 17; ++column) {
    for (int row = 0; row < 8; ++row) {
      const double x = 1.5 * column, y = 0.8 * row;
      const std::string k = std::to_string(centres.size());
      centres.emplace_back(x, y, 0.0);
      model.robots.push_back(MslRobotSpec("a" + k, Pose2{x - 0.3, y, 0.0}));
      model.robots.push_back(MslRobotSpec("b" + k, Pose2{x + 0.3, y, core::kPi}));
    }
  }
  Simulation sim(model, 1);
  for (std::size_t i = 0; i < model.robots.size(); ++i) sim.SetCommand(i, Twist2{1.0, 0.0, 0.0});
  sim.Advance(0.5);
  int touching = 0;
  double worst = 0.0;  // the largest distance of a robot from where the single pair stalls
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const Pose2& a = sim.state().robots[2 * k].world_T_robot;
    const Pose2& b = sim.state().robots[2 * k + 1].world_T_robot;
    touching += static_cast<int>(sim.state().robots[2 * k].in_contact &&
                                 sim.state().robots[2 * k + 1].in_contact);
    worst = std::max({worst, std::hypot(a.x - (centres[k].x() - radius), a.y - centres[k].y()),
                      std::hypot(b.x - (centres[k].x() + radius), b.y - centres[k].y())});
  }
  std::printf("%zu pairs: %d touching, worst %.4f m from the stall\n", centres.size(), touching,
              worst);
  EXPECT_EQ(touching, 136);  // more touching pairs than the pools hold manifolds
  EXPECT_LT(worst, 0.02);    // EqualRobotsPushingHeadOnStall's tolerance
}

}  // namespace
}  // namespace omnisim::sim
