// A robot: a rigid upright body on wheels, driven by velocity commands.
//
// Model (docs/physics.md). The body is a Bullet rigid body (cylinder or box footprint, given
// height) that may translate in x, y and turn about z only: it stays upright and on the floor
// (z = 0) and does not touch the ground collider. Its wheels are modelled by traction:
//  1. the command (vx, vy, omega in the robot frame) is limited in speed and acceleration; the
//     result is the wheels' twist, what the motors drive and the encoders read;
//  2. before each step the wheels push the body towards the wheels' twist with at most the
//     friction the carpet allows, |impulse| <= traction_coefficient * m g dt (and the torque
//     equivalent with the wheel base as lever arm);
//  3. Bullet then resolves contacts with the other robots, the ball and the goals.
// Driving freely the body follows its wheels exactly. Commanded into a wall, the wall stops the
// body while the wheels keep turning (slip); pushed by a stronger robot, the body moves while
// the wheels do not. Both make the odometry drift. A differential base's wheels hold the lateral
// velocity at zero the same way (vy in the command is ignored).
//
// Default constants (MslRobotSpec), with the reasoning:
//   footprint 0.52 m, height 0.80 m   MSL rules: at most 52 x 52 cm, 80 cm high (RFC Stuttgart's
//                                     mirror is at the 80 cm limit).
//   mass 35 kg                        MSL robots weigh 30-40 kg (rules cap 40 kg).
//   max speed 3.5 m/s, 3.0 m/s^2      top MSL teams drive 3-4 m/s; acceleration limited by
//                                     the omni-wheels' grip and tipping.
//   max omega 6 rad/s, 12 rad/s^2     about one turn per second.
//   traction 0.8                      rubber omni-wheel rollers on carpet.
// Museum robot (MuseumRobotSpec): a slow differential base, 0.5 m/s, 0.5 m/s^2 (Gamallo et al.'s
// guide robot moved ~0.4 m between images taken once per second).
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "omnisim/sim/odometry.h"
#include "omnisim/sim/types.h"
#include "omnisim/sim/wheels.h"
#include "omnisim/sim/world.h"

namespace omnisim::sim {

enum class DriveKind {
  kOmni,          // holonomic: vx, vy and omega are all driven
  kDifferential,  // vx and omega are driven; the wheels hold vy at zero
};

struct RobotLimits {
  double max_speed = 3.5;                 // m/s, norm of (vx, vy)
  double max_acceleration = 3.0;          // m/s^2, norm of the change of (vx, vy)
  double max_omega = 6.0;                 // rad/s
  double max_angular_acceleration = 12.0;  // rad/s^2
};

// The camera support's roll and pitch: the base tilts with the irregular floor under it, and the
// mast amplifies it (Gamallo et al.: "the environment has an irregular floor, it produces swinging
// in the camera support"). Each angle is a first-order Gauss-Markov process in the distance
// travelled: stationary standard deviation `*_stddev`, decorrelating over `correlation_length`.
// A robot that stands still keeps its tilt.
struct MountSwingSpec {
  double roll_stddev = 0.0;          // rad
  double pitch_stddev = 0.0;         // rad
  double correlation_length = 0.25;  // m
};

// Footprint of the body (its shape seen from above); the body spans z in [0, height].
struct CircleFootprint {
  double radius = 0.26;  // m
};
struct RectangleFootprint {
  double length = 0.52;  // m, along robot x
  double width = 0.52;   // m, along robot y
};
using Footprint = std::variant<CircleFootprint, RectangleFootprint>;

struct RobotSpec {
  std::string name;  // unique within the simulation
  DriveKind drive = DriveKind::kOmni;
  Footprint footprint = CircleFootprint{};
  double height = 0.80;  // m
  double mass = 35.0;    // kg
  double traction_coefficient = 0.8;  // wheel-carpet friction
  RobotLimits limits;
  std::vector<Wheel> wheels;
  // Body against the ball (Material's convention; against a collider or another robot the
  // coefficients multiply).
  Material material{0.5, 0.4, 0.0};
  // Where the ball's centre is placed, in the robot frame, when this robot kicks (z = ball radius).
  Vec2 robot_p_kicker = Vec2(0.40, 0.0);  // m
  Pose2 initial_world_T_robot;
  OdometryConfig odometry;
  MountSwingSpec mount_swing;

  // The first broken rule, keyed as a scenario's robot entry spells it where it has the value
  // ("limits.max_speed", "odometry.wheel_radius_scale", "mount_swing.roll_deg"), else by the
  // field ("wheels[2].radius", "material.friction"); or nothing.
  std::optional<core::ParamError> Validate() const;
};

// An MSL soccer robot with the defaults above: round 0.52 m footprint, three omni-wheels.
RobotSpec MslRobotSpec(const std::string& name, const Pose2& initial_world_T_robot);
// The museum guide robot: a 0.5 m round differential base, 1.2 m mast, camera-mount swing of
// 0.5 degree std in roll and pitch (an assumption; the paper gives no figure).
RobotSpec MuseumRobotSpec(const std::string& name, const Pose2& initial_world_T_robot);

// Largest distance from the robot's centre to the edge of its footprint (m).
double FootprintRadius(const Footprint& footprint);

}  // namespace omnisim::sim
