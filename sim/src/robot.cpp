#include "omnisim/sim/robot.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <Eigen/LU>

#include "omnisim/core/math.h"
#include "omnisim/sim/ball.h"

namespace omnisim::sim {

double FootprintRadius(const Footprint& footprint) {
  if (const auto* circle = std::get_if<CircleFootprint>(&footprint)) return circle->radius;
  const auto& rectangle = std::get<RectangleFootprint>(footprint);
  return 0.5 * std::hypot(rectangle.length, rectangle.width);
}

std::optional<core::ParamError> RobotSpec::Validate() const {
  using core::ParamError;
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (name.empty()) return ParamError{"name", "must not be empty"};
  if (const auto* circle = std::get_if<CircleFootprint>(&footprint)) {
    if (!positive(circle->radius)) return ParamError{"footprint.radius", "must be > 0"};
  } else {
    const auto& rectangle = std::get<RectangleFootprint>(footprint);
    if (!positive(rectangle.length)) return ParamError{"footprint.length", "must be > 0"};
    if (!positive(rectangle.width)) return ParamError{"footprint.width", "must be > 0"};
  }
  const std::pair<const char*, double> positives[] = {
      {"height", height},
      {"mass", mass},
      {"traction_coefficient", traction_coefficient},
      {"limits.max_speed", limits.max_speed},
      {"limits.max_acceleration", limits.max_acceleration},
      {"limits.max_omega", limits.max_omega},
      {"limits.max_angular_acceleration", limits.max_angular_acceleration}};
  for (const auto& [key, v] : positives) {
    if (!positive(v)) return ParamError{key, "must be > 0"};
  }
  const std::size_t min_wheels = drive == DriveKind::kOmni ? 3 : 2;
  if (wheels.size() < min_wheels) {
    return ParamError{"wheels", drive == DriveKind::kOmni ? "an omni base needs at least 3 wheels"
                                                          : "a differential base needs at least 2 wheels"};
  }
  for (std::size_t i = 0; i < wheels.size(); ++i) {
    const Wheel& w = wheels[i];
    const std::string key = "wheels[" + std::to_string(i) + "]";
    if (!positive(w.radius)) return ParamError{key + ".radius", "must be > 0"};
    if (!w.robot_p_wheel.allFinite()) return ParamError{key + ".robot_p_wheel", "must be finite"};
    if (std::abs(w.robot_drive_dir.norm() - 1.0) > 1e-9)
      return ParamError{key + ".robot_drive_dir", "must be a unit vector"};
  }
  // The odometry must be able to recover the driven degrees of freedom from the wheels.
  Eigen::MatrixXd jacobian = WheelJacobian(wheels);
  const Eigen::Index needed_rank = drive == DriveKind::kOmni ? 3 : 2;
  if (jacobian.fullPivLu().rank() < needed_rank)
    return ParamError{"wheels", "must determine the driven motion (wheel Jacobian rank too low)"};
  if (!std::isfinite(material.restitution) || material.restitution < 0.0 ||
      material.restitution > 1.0)
    return ParamError{"material.restitution", "must be in [0, 1]"};
  if (!std::isfinite(material.friction) || material.friction < 0.0)
    return ParamError{"material.friction", "must be >= 0"};
  if (!robot_p_kicker.allFinite()) return ParamError{"robot_p_kicker", "must be finite"};
  if (!std::isfinite(initial_world_T_robot.x) || !std::isfinite(initial_world_T_robot.y) ||
      !std::isfinite(initial_world_T_robot.yaw))
    return ParamError{"initial_world_T_robot", "must be finite"};
  if (std::optional<ParamError> error = odometry.Validate()) {
    error->key = "odometry." + error->key;
    return error;
  }
  if (!std::isfinite(mount_swing.roll_stddev) || mount_swing.roll_stddev < 0.0)
    return ParamError{"mount_swing.roll_deg", "must be >= 0"};
  if (!std::isfinite(mount_swing.pitch_stddev) || mount_swing.pitch_stddev < 0.0)
    return ParamError{"mount_swing.pitch_deg", "must be >= 0"};
  if (!positive(mount_swing.correlation_length))
    return ParamError{"mount_swing.correlation_length", "must be > 0"};
  return std::nullopt;
}

RobotSpec MslRobotSpec(const std::string& name, const Pose2& initial_world_T_robot) {
  RobotSpec spec;
  spec.name = name;
  spec.drive = DriveKind::kOmni;
  spec.footprint = CircleFootprint{0.26};
  spec.height = 0.80;
  spec.mass = 35.0;
  spec.traction_coefficient = 0.8;
  spec.limits = RobotLimits{};
  // Three 0.05 m omni-wheels on a 0.20 m circle, one pointing backwards (a common MSL layout).
  spec.wheels = OmniWheels(3, 0.20, 0.05, core::kPi / 3.0);
  spec.robot_p_kicker = Vec2(0.26 + kFifaSize5Radius + 0.01, 0.0);  // bumper, ball, gap
  spec.initial_world_T_robot = initial_world_T_robot;
  spec.odometry.noise = TypicalOmniOdometryNoise();
  return spec;
}

RobotSpec MuseumRobotSpec(const std::string& name, const Pose2& initial_world_T_robot) {
  RobotSpec spec;
  spec.name = name;
  spec.drive = DriveKind::kDifferential;
  spec.footprint = CircleFootprint{0.25};
  spec.height = 1.20;
  spec.mass = 40.0;
  spec.traction_coefficient = 0.6;
  spec.limits.max_speed = 0.5;
  spec.limits.max_acceleration = 0.5;
  spec.limits.max_omega = 1.0;
  spec.limits.max_angular_acceleration = 2.0;
  spec.wheels = DifferentialWheels(0.40, 0.08);
  spec.robot_p_kicker = Vec2(0.25 + kFifaSize5Radius + 0.01, 0.0);
  spec.initial_world_T_robot = initial_world_T_robot;
  spec.odometry.noise = TypicalOmniOdometryNoise();
  const double half_degree = 0.5 * core::kPi / 180.0;
  spec.mount_swing = MountSwingSpec{half_degree, half_degree, 0.25};
  return spec;
}

}  // namespace omnisim::sim
