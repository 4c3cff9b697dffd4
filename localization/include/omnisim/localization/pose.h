// Planar poses for localization: the robot's pose on the field and odometry increments, the
// core's one SE(2) vocabulary (omnisim/core/pose2.h), which the physics uses too.
//
// Frames and units (docs/sun2004_method.md): the world frame is the field's (right-handed, z
// up, metres); the robot frame has x ahead and y to the left. Angles are radians, bearings and
// headings counter-clockwise, kept in (-pi, pi].
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "omnisim/core/pose2.h"

namespace omnisim::localization {

using Mat3 = Eigen::Matrix3d;
using core::Between;
using core::CircularMean;
using core::HeadingDistance;
using core::Pose2;
using core::PositionDistance;
using core::Vec2;
using core::Vec3;
using core::WrapAngle;

// Odometry noise of one increment: variances that grow linearly with the distance d and the
// rotation |dtheta| driven.
struct OdometryNoise {
  double translation_variance_per_metre = 0.0;  // m^2 / m, each axis
  double rotation_variance_per_radian = 0.0;    // rad^2 / rad
  double rotation_variance_per_metre = 0.0;     // rad^2 / m
};

// An EKF's prediction by a robot-frame odometry increment: world_T_robot * increment, and the
// covariance F P F^T + G Q G^T (F, G the compounding's Jacobians by the pose and by the
// increment, Q the increment's diagonal noise from `noise`).
inline void PredictByOdometry(const Pose2& increment, const OdometryNoise& noise, Pose2* world_T_robot,
                              Mat3* covariance) {
  const double c = std::cos(world_T_robot->yaw), s = std::sin(world_T_robot->yaw);
  Mat3 F = Mat3::Identity();
  F(0, 2) = -s * increment.x - c * increment.y;
  F(1, 2) = c * increment.x - s * increment.y;
  Mat3 G = Mat3::Identity();
  G.topLeftCorner<2, 2>() << c, -s, s, c;
  const double d = std::hypot(increment.x, increment.y);
  const double turn = std::abs(increment.yaw);
  const Vec3 q(noise.translation_variance_per_metre * d, noise.translation_variance_per_metre * d,
               noise.rotation_variance_per_radian * turn + noise.rotation_variance_per_metre * d);
  *world_T_robot = *world_T_robot * increment;
  *covariance = F * *covariance * F.transpose() + G * q.asDiagonal() * G.transpose();
}

}  // namespace omnisim::localization
