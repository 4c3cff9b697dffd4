// The constant description: validation messages, planar algebra, wheel kinematics.
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/sim/path_follower.h"
#include "omnisim/sim/simulation.h"
#include "test_worlds.h"

namespace omnisim::sim {
namespace {

// The model's broken rule as "key: rule" ("" when it is valid).
std::string ErrorOf(const SimModel& model) {
  const std::optional<core::ParamError> error = model.Validate();
  EXPECT_TRUE(error.has_value());
  return error ? error->Message() : "";
}

// The message of the std::invalid_argument that `make` throws; "" when it throws none.
template <class F>
std::string InvalidArgument(F make) {
  try {
    make();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SimModel, TheMslFieldIsValid) {
  SimModel model = testing::ModelOn(testing::MslField());
  model.robots.push_back(MslRobotSpec("a", Pose2{1, 1, 0}));
  model.robots.push_back(MuseumRobotSpec("b", Pose2{-1, 1, 0}));
  const std::optional<core::ParamError> error = model.Validate();
  EXPECT_FALSE(error.has_value()) << error->Message();
}

TEST(SimModel, ErrorsNameTheBrokenRule) {
  SimModel model = testing::ModelOn(testing::MslField());
  model.world.colliders[3].shape = CylinderShape{-0.1, 1.0};
  const std::string name = model.world.colliders[3].name;
  EXPECT_EQ(ErrorOf(model),
            "world.colliders[3].shape.radius: cylinder radius must be > 0 (collider '" + name + "')");

  model = testing::ModelOn(testing::MslField());
  model.world.colliders[2].name = model.world.colliders[1].name;
  EXPECT_EQ(ErrorOf(model), "world.colliders[2].name: must be unique (collider '" +
                               model.world.colliders[2].name + "')");

  model = testing::ModelOn(testing::FloorOnly());
  model.world.colliders[0].material.restitution = 1.5;
  EXPECT_EQ(model.world.Validate()->key, "colliders[0].material.restitution");
  EXPECT_NE(ErrorOf(model).find("restitution: must be in [0, 1]"), std::string::npos);

  model = testing::ModelOn(testing::FloorOnly());
  model.world.colliders[0].world_T_body.linear() *= 2.0;
  EXPECT_EQ(model.world.Validate()->key, "colliders[0].world_T_body");
  EXPECT_NE(ErrorOf(model).find("rigid transform"), std::string::npos);

  model = testing::ModelOn(testing::FloorOnly());
  model.robots = {MslRobotSpec("a", Pose2{}), MslRobotSpec("a", Pose2{2, 0, 0})};
  EXPECT_EQ(ErrorOf(model), "robots[1].name: must be unique (robot 'a')");

  model.robots = {MslRobotSpec("a", Pose2{})};
  model.robots[0].limits.max_speed = 0.0;
  EXPECT_EQ(ErrorOf(model), "robots[0].limits.max_speed: must be > 0 (robot 'a')");

  model.robots[0] = MslRobotSpec("a", Pose2{});
  model.robots[0].wheels.pop_back();
  EXPECT_NE(ErrorOf(model).find("at least 3 wheels"), std::string::npos);

  model.robots[0] = MslRobotSpec("a", Pose2{});
  model.robots[0].odometry.wheel_radius_scale = -1.0;
  EXPECT_EQ(model.Validate()->key, "robots[0].odometry.wheel_radius_scale");

  model.robots[0] = MslRobotSpec("a", Pose2{});
  model.robots[0].mount_swing.pitch_stddev = -0.1;
  EXPECT_EQ(model.robots[0].Validate()->key, "mount_swing.pitch_deg");

  model = testing::ModelOn(testing::FloorOnly());
  model.time_step = 0.0;
  EXPECT_EQ(ErrorOf(model), "time_step: must be > 0");
  model.time_step = 0.001;
  model.ball.mass = -1.0;
  EXPECT_EQ(ErrorOf(model), "ball.mass: must be > 0");
  EXPECT_EQ(model.ball.Validate()->key, "mass");

  model = testing::ModelOn(testing::FloorOnly());
  model.world.air_density = -1.0;
  EXPECT_EQ(model.world.Validate()->key, "air_density");
  EXPECT_EQ(ErrorOf(model), "world.air_density: must be >= 0");
}

TEST(SimModel, SimulationRefusesAnInvalidModel) {
  SimModel model = testing::ModelOn(testing::FloorOnly());
  model.time_step = -1.0;
  EXPECT_EQ(InvalidArgument([&] { Simulation simulation(model, 1); }),
            "sim model: time_step: must be > 0");
}

TEST(Odometry, RulesNameTheScenarioKey) {
  OdometryConfig config;
  EXPECT_FALSE(config.Validate().has_value());
  config.noise.rotation_variance_per_metre = -1e-3;
  EXPECT_EQ(config.Validate()->key, "rotation_variance_per_metre");
  config = OdometryConfig{};
  config.encoder_ticks_per_revolution = -1;
  EXPECT_EQ(config.Validate()->Message(), "encoder_ticks_per_revolution: must be >= 0");
  EXPECT_EQ(InvalidArgument([&] { Odometry odometry(OmniWheels(3, 0.2, 0.05, 0.3), config, 1); }),
            "odometry.encoder_ticks_per_revolution: must be >= 0");
}

TEST(PathFollower, RulesNameTheKey) {
  PathFollowerConfig config;
  EXPECT_FALSE(config.Validate().has_value());
  config.goal_tolerance = 0.0;
  EXPECT_EQ(config.Validate()->key, "goal_tolerance");
  EXPECT_EQ(InvalidArgument([&] { PathFollower follower({Vec2(0.0, 0.0), Vec2(1.0, 0.0)}, config); }),
            "path_follower.goal_tolerance: must be > 0");
}

TEST(Pose2, ComposeInverseAndWrap) {
  const Pose2 a_T_b{1.0, -2.0, 2.5};
  const Pose2 b_T_c{0.3, 0.4, 1.5};
  const Pose2 identity = a_T_b * a_T_b.Inverse();
  EXPECT_NEAR(identity.x, 0.0, 1e-12);
  EXPECT_NEAR(identity.y, 0.0, 1e-12);
  EXPECT_NEAR(identity.yaw, 0.0, 1e-12);
  const Vec2 p_c(0.7, -0.1);
  const Vec2 direct = (a_T_b * b_T_c) * p_c;
  const Vec2 stepwise = a_T_b * (b_T_c * p_c);
  EXPECT_NEAR((direct - stepwise).norm(), 0.0, 1e-12);
  EXPECT_NEAR((a_T_b * b_T_c).yaw, 4.0 - 2.0 * core::kPi, 1e-12);  // wrapped into (-pi, pi]
  EXPECT_DOUBLE_EQ(WrapAngle(-core::kPi), core::kPi);
  const Eigen::Vector3d p3 = a_T_b.ToIsometry3() * Eigen::Vector3d(p_c.x(), p_c.y(), 0.0);
  EXPECT_NEAR((p3.head<2>() - a_T_b * p_c).norm(), 0.0, 1e-12);
}

TEST(Pose2, ExponentialOfATurnIsAnArc) {
  // Quarter circle of radius 1: forward pi/2 m while turning pi/2 rad.
  const Pose2 end = ExpSE2(Twist2{core::kPi / 2, 0.0, core::kPi / 2});
  EXPECT_NEAR(end.x, 1.0, 1e-12);
  EXPECT_NEAR(end.y, 1.0, 1e-12);
  EXPECT_NEAR(end.yaw, core::kPi / 2, 1e-12);
}

TEST(Wheels, OmniWheelsTurnAlikeForAPureRotation) {
  const auto wheels = OmniWheels(3, 0.2, 0.05, 0.3);
  const Eigen::VectorXd rates = WheelJacobian(wheels) * Eigen::Vector3d(0.0, 0.0, 1.0);
  for (Eigen::Index i = 0; i < rates.size(); ++i) EXPECT_NEAR(rates(i), 0.2 / 0.05, 1e-12);
  EXPECT_EQ(WheelJacobian(wheels).fullPivLu().rank(), 3);
  const auto diff = DifferentialWheels(0.4, 0.08);
  const Eigen::VectorXd turn = WheelJacobian(diff) * Eigen::Vector3d(0.0, 0.0, 1.0);
  EXPECT_NEAR(turn(0), -0.2 / 0.08, 1e-12);  // left wheel backwards when turning left
  EXPECT_NEAR(turn(1), 0.2 / 0.08, 1e-12);
}

}  // namespace
}  // namespace omnisim::sim
