// Driving a holonomic robot to a point, shared by the pipelines' controllers (internal to
// pipelines/src).
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "omnisim/core/pose2.h"
#include "omnisim/sim/robot.h"

namespace omnisim::pipelines::internal {

// A world-frame velocity towards `target` and a turn to `yaw`, as a robot-frame command. The
// speed is proportional to the distance (`gain`), at most the robot's speed limit, and at most
// what its acceleration limit can still stop within the distance, sqrt(2 a d) with a at 80 % of
// max_acceleration (the rest for the command's latency). Without that last bound a keeper sent
// 0.6 m away at 3.5 m/s needs 2 m to stop at 3 m/s^2: it overshot and missed shots it had read
// right.
inline sim::Twist2 DriveTo(const core::Pose2& pose, const Eigen::Vector2d& target, double yaw,
                           double gain, double heading_gain, const sim::RobotLimits& limits) {
  const Eigen::Vector2d error = target - pose.translation();
  const double distance = error.norm();
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  if (distance > 0.0) {
    const double stoppable = std::sqrt(2.0 * 0.8 * limits.max_acceleration * distance);
    v = error / distance * std::min({gain * distance, limits.max_speed, stoppable});
  }
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  sim::Twist2 cmd;
  cmd.vx = c * v.x() + s * v.y();
  cmd.vy = -s * v.x() + c * v.y();
  cmd.omega = std::clamp(heading_gain * core::WrapAngle(yaw - pose.yaw), -limits.max_omega,
                         limits.max_omega);
  return cmd;
}

}  // namespace omnisim::pipelines::internal
