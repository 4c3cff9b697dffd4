// Odometry: exact without noise, drift statistics as configured, calibration and quantisation
// errors, and the physical slip of collisions and pushes.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/sim/odometry.h"
#include "omnisim/sim/simulation.h"
#include "test_worlds.h"

namespace omnisim::sim {
namespace {

using testing::FloorOnly;
using testing::ModelOn;
using testing::MslField;

// Drives `odometry` with the encoder angles of a constant body twist for `steps` steps of dt,
// as a perfect robot would read them.
void DriveConstantTwist(Odometry& odometry, const std::vector<Wheel>& wheels,
                        const Twist2& twist, double dt, int steps, Eigen::VectorXd& angles) {
  const Eigen::VectorXd rates = WheelJacobian(wheels) * Eigen::Vector3d(twist.vx, twist.vy,
                                                                        twist.omega);
  for (int i = 0; i < steps; ++i) {
    angles += rates * dt;
    odometry.Update(angles);
  }
}

std::vector<Wheel> MslWheels() { return MslRobotSpec("r", Pose2{}).wheels; }

TEST(Odometry, WithoutNoiseItIntegratesTheWheelsExactly) {
  for (const auto& wheels : {MslWheels(), DifferentialWheels(0.4, 0.08)}) {
    const bool differential = wheels.size() == 2;
    const Twist2 twist{1.2, differential ? 0.0 : -0.4, 0.7};
    Odometry odometry(wheels, OdometryConfig{}, 1);
    Eigen::VectorXd angles = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(wheels.size()));
    DriveConstantTwist(odometry, wheels, twist, 0.001, 3000, angles);
    // A constant body twist for 3 s is one SE(2) exponential.
    const Pose2 expected = ExpSE2(Twist2{3 * twist.vx, 3 * twist.vy, 3 * twist.omega});
    EXPECT_NEAR(odometry.odom_T_robot().x, expected.x, 1e-9);
    EXPECT_NEAR(odometry.odom_T_robot().y, expected.y, 1e-9);
    EXPECT_NEAR(odometry.odom_T_robot().yaw, expected.yaw, 1e-9);
  }
}

// Final odometry errors (x, y, yaw) of many seeded straight runs of `distance` metres.
std::vector<Eigen::Vector3d> StraightRunErrors(const OdometryConfig& config, double distance,
                                               int seeds) {
  const auto wheels = MslWheels();
  std::vector<Eigen::Vector3d> errors;
  const double dt = 0.001, speed = 2.0;
  const int steps = static_cast<int>(std::lround(distance / (speed * dt)));
  for (int seed = 0; seed < seeds; ++seed) {
    Odometry odometry(wheels, config, static_cast<std::uint64_t>(seed) + 100);
    Eigen::VectorXd angles = Eigen::VectorXd::Zero(3);
    DriveConstantTwist(odometry, wheels, Twist2{speed, 0.0, 0.0}, dt, steps, angles);
    const Pose2& p = odometry.odom_T_robot();
    errors.emplace_back(p.x - distance, p.y, p.yaw);
  }
  return errors;
}

double Rms(const std::vector<Eigen::Vector3d>& errors, int axis) {
  double sum = 0.0;
  for (const auto& e : errors) sum += e(axis) * e(axis);
  return std::sqrt(sum / static_cast<double>(errors.size()));
}

TEST(Odometry, TranslationDriftGrowsAsTheSquareRootOfDistance) {
  OdometryConfig config;
  config.noise.translation_variance_per_metre = 0.02 * 0.02;  // 2 cm after 1 m
  const int seeds = 200;  // RMS known to about 5 %
  for (double distance : {2.0, 8.0}) {
    const auto errors = StraightRunErrors(config, distance, seeds);
    const double expected = 0.02 * std::sqrt(distance);
    const double along = Rms(errors, 0), across = Rms(errors, 1);
    std::printf("translation noise, %.0f m: rms along %.4f, across %.4f, expected %.4f m\n",
                distance, along, across, expected);
    EXPECT_NEAR(along / expected, 1.0, 0.15);
    EXPECT_NEAR(across / expected, 1.0, 0.15);
    EXPECT_LT(Rms(errors, 2), 1e-12);  // no heading noise configured
  }
}

TEST(Odometry, HeadingDriftMakesTheLateralErrorGrowAsDistanceToTheThreeHalves) {
  OdometryConfig config;
  const double sigma2 = std::pow(core::kPi / 180.0, 2);  // (1 deg)^2 per metre
  config.noise.rotation_variance_per_metre = sigma2;
  const int seeds = 200;
  double previous = 0.0;
  for (double distance : {2.0, 8.0}) {
    const auto errors = StraightRunErrors(config, distance, seeds);
    // Heading is a random walk theta(s), var sigma2 s; the lateral error is its integral,
    // var sigma2 D^3 / 3.
    const double expected_lateral = std::sqrt(sigma2 * std::pow(distance, 3) / 3.0);
    const double expected_heading = std::sqrt(sigma2 * distance);
    const double lateral = Rms(errors, 1), heading = Rms(errors, 2);
    std::printf("heading noise, %.0f m: rms heading %.5f (expected %.5f) rad, lateral %.4f "
                "(expected %.4f) m\n", distance, heading, expected_heading, lateral,
                expected_lateral);
    EXPECT_NEAR(heading / expected_heading, 1.0, 0.15);
    EXPECT_NEAR(lateral / expected_lateral, 1.0, 0.2);
    EXPECT_GT(lateral, previous * 4.0);  // 4^(3/2) = 8 in theory
    previous = lateral;
  }
}

TEST(Odometry, WheelRadiusErrorGrowsLinearly) {
  OdometryConfig config;
  config.wheel_radius_scale = 1.01;  // believes the wheels 1 % larger than they are
  for (double distance : {2.0, 8.0}) {
    const auto errors = StraightRunErrors(config, distance, 1);
    EXPECT_NEAR(errors[0](0), 0.01 * distance, 1e-9);
  }
}

TEST(Odometry, QuantisedEncodersGiveABoundedError) {
  OdometryConfig config;
  config.encoder_ticks_per_revolution = 512;
  const double distance = 3.0;
  const auto errors = StraightRunErrors(config, distance, 1);
  // Each reading is at most one tick short. The wheels' readings then never disagree by more
  // than a tick each, so the heading is wrong by at most r * 3 ticks / (3 R) (R = 0.20 m wheel
  // base), and the position by that angle times the distance plus a tick of travel.
  const double tick = 2.0 * core::kPi / 512;
  const double heading_bound = 0.05 * 3 * tick / (3 * 0.20);
  std::printf("512-tick encoders over %.0f m: position error %.4f m (bound %.4f), heading "
              "%.5f rad (bound %.5f)\n", distance, errors[0].head<2>().norm(),
              heading_bound * distance + 0.05 * tick, std::abs(errors[0](2)), heading_bound);
  EXPECT_LT(std::abs(errors[0](2)), heading_bound);
  EXPECT_LT(errors[0].head<2>().norm(), heading_bound * distance + 0.05 * tick);
  EXPECT_GT(errors[0].head<2>().norm(), 0.0);
}

TEST(Odometry, SeedsGiveReproducibleAndDistinctNoise) {
  OdometryConfig config;
  config.noise = TypicalOmniOdometryNoise();
  const auto a = StraightRunErrors(config, 2.0, 2);
  const auto b = StraightRunErrors(config, 2.0, 2);
  EXPECT_EQ(a[0], b[0]);
  EXPECT_EQ(a[1], b[1]);
  EXPECT_NE(a[0], a[1]);
}

// --- In the simulation: the encoders see the wheels, never the body. ---

SimModel OneRobot(const WorldDescription& world, const Pose2& start, bool noise) {
  SimModel model = ModelOn(world);
  model.ball_initial_position = Vec3(-4.0, -3.5, model.ball.radius);
  RobotSpec robot = MslRobotSpec("r", start);
  if (!noise) robot.odometry.noise = OdometryNoise{};
  model.robots.push_back(robot);
  return model;
}

// Distance between the truth and the odometry estimate mapped into the world.
double OdometryError(const Simulation& sim, std::size_t i = 0) {
  const RobotState& r = sim.state().robots[i];
  const Pose2 world_T_odom = sim.model().robots[i].initial_world_T_robot;
  const Pose2 estimate = world_T_odom * r.odom_T_robot;
  return (estimate.translation() - r.world_T_robot.translation()).norm();
}

TEST(OdometryInSim, FreeDrivingWithoutNoiseTracksTheTruth) {
  Simulation sim(OneRobot(FloorOnly(), Pose2{0, 0, 0.3}, false), 1);
  sim.SetCommand(0, Twist2{1.5, 0.5, 0.8});
  sim.Advance(2.0);
  sim.SetCommand(0, Twist2{-1.0, 1.0, -1.5});
  sim.Advance(2.0);
  const RobotState& r = sim.state().robots[0];
  std::printf("free driving: odometry error %.2e m, slip %.2e m\n", OdometryError(sim),
              r.slip_distance);
  EXPECT_LT(OdometryError(sim), 0.005);  // only the integrators differ (Bullet's Euler vs SE(2))
  EXPECT_LT(r.slip_distance, 1e-9);
  EXPECT_FALSE(r.in_contact);
}

TEST(OdometryInSim, PushingAgainstAWallAddsSlip) {
  const int seeds = 8;
  double free_error = 0.0, wall_error = 0.0, wall_slip = 0.0;
  for (int seed = 0; seed < seeds; ++seed) {
    // Same drive, same noise: 2 m/s for 3 s along y = 3, once in the open, once 1.5 m from the
    // east wall (inner face x = 7), which it reaches after ~1 s and then pushes against.
    Simulation open(OneRobot(MslField(), Pose2{-6.0, 3.0, 0.0}, true),
                    static_cast<std::uint64_t>(seed));
    Simulation wall(OneRobot(MslField(), Pose2{5.24, 3.0, 0.0}, true),
                    static_cast<std::uint64_t>(seed));
    open.SetCommand(0, Twist2{2.0, 0.0, 0.0});
    wall.SetCommand(0, Twist2{2.0, 0.0, 0.0});
    open.Advance(3.0);
    wall.Advance(3.0);
    free_error += OdometryError(open) / seeds;
    wall_error += OdometryError(wall) / seeds;
    wall_slip += wall.state().robots[0].slip_distance / seeds;
    EXPECT_LT(open.state().robots[0].slip_distance, 1e-9);
  }
  std::printf("mean odometry error: free %.3f m, against the wall %.3f m (slip %.3f m)\n",
              free_error, wall_error, wall_slip);
  EXPECT_GT(wall_slip, 2.0);
  EXPECT_GT(wall_error, 10.0 * free_error);
  EXPECT_NEAR(wall_error, wall_slip, 0.3);  // the slip is what the odometry got wrong
}

TEST(OdometryInSim, APushedRobotsOdometryMissesThePush) {
  SimModel model = ModelOn(FloorOnly());
  model.ball_initial_position = Vec3(-3.0, -3.0, model.ball.radius);
  RobotSpec pusher = MslRobotSpec("pusher", Pose2{0.0, 0.0, 0.0});
  pusher.mass = 40.0;
  pusher.odometry.noise = OdometryNoise{};
  RobotSpec pushed = MslRobotSpec("pushed", Pose2{0.6, 0.0, 0.0});
  pushed.mass = 20.0;
  pushed.odometry.noise = OdometryNoise{};
  model.robots = {pusher, pushed};
  Simulation sim(model, 1);
  sim.SetCommand(0, Twist2{1.0, 0.0, 0.0});
  sim.Advance(3.0);
  const double moved = sim.state().robots[1].world_T_robot.x - 0.6;
  std::printf("pushed %.3f m: pushed robot's odometry error %.3f m, pusher's %.2e m\n", moved,
              OdometryError(sim, 1), OdometryError(sim, 0));
  EXPECT_GT(moved, 1.5);
  EXPECT_NEAR(OdometryError(sim, 1), moved, 0.01);  // its wheels held still: it saw nothing
  // The pusher slips only at the impact, while its wheels regain the speed the collision took.
  EXPECT_LT(OdometryError(sim, 0), 0.05 * moved);
}

TEST(OdometryInSim, DriftGrowsWithDistanceDriven) {
  const int seeds = 8;
  double rms_short = 0.0, rms_long = 0.0;
  for (int seed = 0; seed < seeds; ++seed) {
    Simulation sim(OneRobot(FloorOnly(), Pose2{0, 0, 0}, true), static_cast<std::uint64_t>(seed));
    sim.SetCommand(0, Twist2{0.0, 2.0, 0.5});  // a sideways arc
    sim.Advance(1.0);
    rms_short += std::pow(OdometryError(sim), 2) / seeds;
    sim.Advance(4.0);
    rms_long += std::pow(OdometryError(sim), 2) / seeds;
  }
  rms_short = std::sqrt(rms_short);
  rms_long = std::sqrt(rms_long);
  std::printf("typical noise: rms error %.4f m after 1 s, %.4f m after 5 s\n", rms_short,
              rms_long);
  EXPECT_GT(rms_long, 2.0 * rms_short);
}

}  // namespace
}  // namespace omnisim::sim
