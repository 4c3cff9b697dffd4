// Dead reckoning from wheel encoders, as a real robot would compute it.
//
// The odometry sees only the cumulative wheel angles its encoders report (one per wheel, rad)
// and the wheel geometry it believes in; it never sees the physics' ground truth. Each update
// turns the encoder increments into a body-frame increment (least squares through the wheel
// Jacobian, wheels.h), adds random noise, and composes it onto odom_T_robot with the exact SE(2)
// exponential. The odometry frame is the robot's base frame at start-up (or a given pose).
//
// Error sources, all configurable (OdometryConfig):
//  * random noise whose *variance* grows with the distance d and rotation |dtheta| of each
//    increment, so the error's standard deviation after driving D metres is sqrt(k D) whatever
//    the time step (a per-step std proportional to d would vanish as dt -> 0):
//      var(dx) = var(dy) = translation_variance_per_metre * d + translation_variance_per_radian * |dtheta|
//      var(dtheta)       = rotation_variance_per_radian * |dtheta| + rotation_variance_per_metre * d
//  * a calibration error: the believed wheel radius is wheel_radius_scale x the true one;
//  * encoder quantisation (ticks per revolution).
// Slip is not modelled here: it is physical. When the wheels turn without the body following
// (pushing into a wall, being pushed by another robot: Simulation's traction model), the
// encoders report motion that did not happen and the estimate drifts without bound, as Sun et
// al. warn for MSL robots.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omnisim/core/param_error.h"

#include "omnisim/sim/random.h"
#include "omnisim/sim/types.h"
#include "omnisim/sim/wheels.h"

namespace omnisim::sim {

struct OdometryNoise {
  double translation_variance_per_metre = 0.0;   // m^2 per m driven
  double translation_variance_per_radian = 0.0;  // m^2 per rad turned
  double rotation_variance_per_radian = 0.0;     // rad^2 per rad turned
  double rotation_variance_per_metre = 0.0;      // rad^2 per m driven
};

// Assumed figures for an MSL omni-base on carpet (not measured): 2 cm position std after 1 m,
// 1 degree heading std after 1 m, 2 % of the rotation turned.
OdometryNoise TypicalOmniOdometryNoise();

struct OdometryConfig {
  OdometryNoise noise;
  double wheel_radius_scale = 1.0;       // believed radius / true radius, > 0
  int encoder_ticks_per_revolution = 0;  // >= 0; 0 = ideal encoders

  // The first broken rule, keyed as a scenario's `odometry` section spells it
  // ("translation_variance_per_metre", "wheel_radius_scale", ...), or nothing.
  std::optional<core::ParamError> Validate() const;
};

class Odometry {
 public:
  // `true_wheels` is the robot's real geometry; the odometry believes in it with radii scaled
  // by config.wheel_radius_scale. The encoders read 0 at construction.
  Odometry(const std::vector<Wheel>& true_wheels, const OdometryConfig& config,
           std::uint64_t seed, const Pose2& odom_T_robot_start = Pose2{});

  // Feeds the cumulative encoder angles (rad, one per wheel, in the order of the wheels).
  void Update(const Eigen::VectorXd& wheel_angles);

  const Pose2& odom_T_robot() const { return odom_T_robot_; }
  // Path length the odometry believes it drove (m) and rotation it believes it turned (rad).
  double distance() const { return distance_; }
  double rotation() const { return rotation_; }

 private:
  double Quantize(double angle) const;

  OdometryConfig config_;
  Eigen::MatrixXd believed_jacobian_pinv_;  // 3 x n: body twist per wheel rate
  Eigen::VectorXd last_reading_;
  Pose2 odom_T_robot_;
  double distance_ = 0.0;
  double rotation_ = 0.0;
  Rng rng_;
};

}  // namespace omnisim::sim
