// Planar poses and twists shared by the physics, the odometry and the controllers: the core's
// (omnisim/core/pose2.h), under the names sim's code has always used.
#pragma once

#include "omnisim/core/pose2.h"

namespace omnisim::sim {

using core::ExpSE2;
using core::Pose2;
using core::Twist2;
using core::Vec2;
using core::Vec3;
using core::WrapAngle;

}  // namespace omnisim::sim
