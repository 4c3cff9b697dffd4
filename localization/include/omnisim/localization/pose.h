// Planar poses for localization: the robot's pose on the field and odometry increments, the
// core's one SE(2) vocabulary (omnisim/core/pose2.h), which the physics uses too.
//
// Frames and units (docs/sun2004_method.md): the world frame is the field's (right-handed, z
// up, metres); the robot frame has x ahead and y to the left. Angles are radians, bearings and
// headings counter-clockwise, kept in (-pi, pi].
#pragma once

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

}  // namespace omnisim::localization
