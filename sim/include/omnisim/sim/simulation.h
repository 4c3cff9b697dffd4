// The physics of omnisim: robots, the ball and the static field in a Bullet world.
//
// MuJoCo's split: SimModel is the constant description (world, ball, robots, step) and is
// validated once; Simulation owns the Bullet world built from it, and SimState is the mutable
// state that only Step() changes, exposed read-only as plain values (ground truth plus each
// robot's odometry estimate).
//
// Time: fixed step (default 1 ms). Step() advances exactly one step; state().time is
// step * time_step, never an accumulated sum. Determinism: Bullet runs single-threaded with a
// fixed insertion order, no wall clock, no threads and no unordered containers; the seed drives
// only the sensor-side noise (odometry, camera-mount swing), through independent streams per
// robot. The same model, seed and call sequence give bit-identical states.
//
// Frames and units: world frame z up, floor top at z = 0, metres, seconds, radians.
//
// Numerical trouble is counted, not thrown: a non-finite ball or robot is reset to its initial
// state and counted in state().warnings.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "omnisim/sim/ball.h"
#include "omnisim/sim/kick.h"
#include "omnisim/sim/robot.h"
#include "omnisim/sim/types.h"
#include "omnisim/sim/world.h"

namespace omnisim::sim {

struct SimModel {
  WorldDescription world;
  BallSpec ball;
  Vec3 ball_initial_position = Vec3(0.0, 0.0, kFifaSize5Radius);  // m, world frame (centre)
  std::vector<RobotSpec> robots;
  double time_step = 0.001;   // s, > 0
  int solver_iterations = 20;  // Bullet sequential-impulse iterations per step, >= 1
  // m, > 0: at an impact the ball goes at most about this deep into what it hits. Only
  // penetrating contacts act on the ball, so in one step it sinks |v_n| dt before its contact
  // acts (4.5 mm at a 9 m/s chip's first bounce, 10 mm into a post at 12 m/s): a step whose
  // swept ball would go deeper is split into ceil(|v_n| dt / max_impact_depth) equal sub-steps.
  double max_impact_depth = 0.5e-3;

  // Checks the world, ball, every robot, the step, and that robot names are unique: the first
  // broken rule, keyed by the field's path, robots named in the rule ({"robots[1].limits.max_speed",
  // "must be > 0 (robot 'r2')"}), or nothing.
  std::optional<core::ParamError> Validate() const;
};

struct BallState {
  Vec3 world_p_ball = Vec3::Zero();      // m, centre
  Vec3 world_v_ball = Vec3::Zero();      // m/s
  Vec3 world_omega_ball = Vec3::Zero();  // rad/s
};

struct RobotState {
  // Ground truth.
  Pose2 world_T_robot;
  Twist2 world_v_robot;    // body velocity: vx, vy along world axes (m/s), omega (rad/s)
  double slip_distance = 0.0;  // m, integral of |wheel surface velocity - body velocity| dt
  bool in_contact = false;     // touched a robot, an obstacle or the ball in the last step
  double mount_roll = 0.0;     // rad, camera-support roll (about robot x), MountSwingSpec
  double mount_pitch = 0.0;    // rad, camera-support pitch (about robot y)
  // What the robot itself knows.
  Twist2 command_robot;         // last command, robot frame, before limits
  Twist2 wheel_twist_robot;     // what the wheels drive after the limits, robot frame
  Eigen::VectorXd wheel_angles;  // rad, cumulative encoder angle of each wheel
  // Dead-reckoning estimate (odometry.h). The odometry frame is the robot's start pose:
  // world_T_odom = RobotSpec::initial_world_T_robot.
  Pose2 odom_T_robot;
};

struct SimWarnings {
  int non_finite_resets = 0;  // bodies reset after a NaN or infinity
};

struct SimState {
  std::int64_t step = 0;
  double time = 0.0;  // s
  BallState ball;
  std::vector<RobotState> robots;  // in SimModel::robots order
  SimWarnings warnings;
};

class Simulation {
 public:
  // Throws std::invalid_argument with Validate's message if the model is not valid.
  Simulation(SimModel model, std::uint64_t seed);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  const SimModel& model() const;
  const SimState& state() const;
  std::uint64_t seed() const;

  // Advances one fixed step: due kicks, wheel traction, air forces, Bullet, encoders, odometry.
  void Step();
  // Steps until state().time reaches `seconds` more (rounded to whole steps).
  void Advance(double seconds);

  // Index of the robot with this name.
  std::optional<std::size_t> FindRobot(std::string_view name) const;
  // Velocity command in the robot frame, held until the next call.
  void SetCommand(std::size_t robot, const Twist2& command_robot);
  // Queues a kick. False (and `error` says why) for an unknown robot, a time already past, or a
  // speed or angle out of range.
  bool ScheduleKick(const Kick& kick, std::string* error = nullptr);
  // Puts the ball somewhere with a given velocity and spin (scenario set-up, tests). Start-up
  // overlaps (a ball or robot inside another body) are pushed apart by Bullet: avoid them.
  void SetBallState(const BallState& ball);
  // Moves a robot to a pose, at rest (sweeps over poses, a kidnapped robot). Its encoders and
  // odometry do not see the jump. Avoid overlaps, as for SetBallState.
  void PlaceRobot(std::size_t robot, const Pose2& world_T_robot);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omnisim::sim
