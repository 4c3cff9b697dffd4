// Shared inputs of the RFC Stuttgart tests (localization/stuttgart*.h): the rig of the shipped
// camera files on the robot, and the detections vision would report for a known ball, made by
// projecting the ball's silhouette through the camera model and fitting a circle to it.
#pragma once

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omnisim/core/random.h"
#include "omnisim/localization/stuttgart.h"

namespace omnisim::localization::testing {

inline constexpr double kFrontAhead = 0.10;  // m: the front camera ahead of the robot's axis (chosen)

// cameras/stuttgart_omni.yaml, its viewpoint 0.80 m above the floor on the robot's axis.
MountedCamera StuttgartOmni();
// cameras/stuttgart_front.yaml, 0.50 m above the floor, kFrontAhead ahead, level, looking ahead.
MountedCamera StuttgartFront();
// The front mount turned in place by pan about the robot's z and tilt about the sensor's x (rad).
Eigen::Isometry3d Knocked(const Eigen::Isometry3d& robot_T_sensor, double pan, double tilt);

struct DetectionNoise {
  double centre_sigma_px = 0.0;  // each axis
  double radius_sigma_px = 0.0;
};

// The detection of a ball of `radius` with its centre at robot_p_ball: the circle fitted (Kasa's
// algebraic fit) to 32 points of the silhouette's projection; the base pixel is the projection
// of the ground contact. nullopt when the ball's centre or any silhouette point is not imaged.
std::optional<BallDetection> DetectBall(const MountedCamera& camera, const Eigen::Vector3d& robot_p_ball,
                                        double radius = kStuttgartBallRadius,
                                        const DetectionNoise& noise = {}, core::Rng* rng = nullptr);

// MakeBallRay of DetectBall, or nullopt.
std::optional<BallRay> ObserveBall(const MountedCamera& camera, const Eigen::Vector3d& robot_p_ball,
                                   double stamp, const DetectionNoise& noise = {}, core::Rng* rng = nullptr,
                                   const BallRayOptions& options = {});

}  // namespace omnisim::localization::testing
