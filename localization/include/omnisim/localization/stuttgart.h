// RFC Stuttgart's stereo of an omnidirectional and a perspective camera (seed 001,
// docs/references.md#stuttgart; the equations are in docs/stuttgart_method.md): the ball's
// centre in 3D from one frame of each camera.
//
// Every camera frame's ball detection (vision: the fitted circle's centre and radius in pixels)
// becomes a BallRay, a measurement in the robot frame (x forward, y left, z up, origin on the
// floor under the mirror axis): the ray from the camera's viewpoint towards the ball's centre and
// the angle the ball subtends. From one or two BallRays the paper's four single-frame methods
// give the centre:
//
//   EstimateOmni          the omni ray meets the plane z = ball radius (the ball assumed on the
//                         floor, Sec. III.A, Fig. 2);
//   EstimatePerspective   range R / sin(angular radius) along the perspective ray;
//   EstimateTriangulation the midpoint of the common perpendicular of the two rays (Sec. III.B,
//                         Fig. 4);
//   EstimateCombination   bearing phi from the omni ray, horizontal distance d from the
//                         perspective camera's size range, height h from the omni ray at d
//                         (Sec. III.C, Fig. 5).
//
// Each returns nullopt where its geometry is undefined (a ray that misses the floor, parallel
// rays, a point behind a camera, no size), never NaN. The rays must be in one frame at one
// time: for unsynchronized frames the caller pairs each with the other camera's latest (as the
// paper did), or fuses them with the tracker (stuttgart_tracker.h), which uses the stamps.
#pragma once

#include <memory>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omnisim/core/param_error.h"
#include "omnisim/optics/camera.h"

namespace omnisim::localization {

using StuttgartVec2 = Eigen::Vector2d;
using StuttgartVec3 = Eigen::Vector3d;

inline constexpr double kStuttgartBallRadius = 0.11;  // m, FIFA size 5 (sim/ball.h)

// Which of the rig's two cameras a measurement comes from.
enum class StereoCamera { kOmni = 0, kPerspective = 1 };

// One camera frame's ball, as vision reports it (pixels, OpenCV convention).
struct BallDetection {
  StuttgartVec2 centre_px = StuttgartVec2::Zero();  // the fitted circle's centre
  double radius_px = 0.0;                           // the fitted circle's radius
  std::optional<StuttgartVec2> base_px;             // ground contact point, where vision found it
  // The silhouette cone when vision fitted it on the viewing sphere (vision::BallCandidate::
  // centre_ray, angular_radius_rad): its axis, unit, sensor frame, and half-angle (rad). When
  // given, MakeBallRay takes the ray and the angular radius from it instead of fitting a cone
  // to rays through points of the image circle.
  std::optional<StuttgartVec3> sensor_cone_axis = std::nullopt;
  double cone_half_angle = 0.0;
};

// A camera and where it sits on the robot.
struct MountedCamera {
  std::shared_ptr<const optics::Camera> camera;
  Eigen::Isometry3d robot_T_sensor = Eigen::Isometry3d::Identity();
  StereoCamera id = StereoCamera::kOmni;
};

struct BallRayOptions {
  // px, standard deviation of the detected centre (each axis). 0.2: the front camera's centres
  // on the far-ball test's places (tests/vision/ball_detector_render_test.cpp, 1.8 to 9 m) lie
  // 0.02 to 0.15 px from the true centre's image; a margin over that, as for the radius. The
  // first guess, 0.5 px, made the tracker trust a far ball's size over its elevation.
  double pixel_sigma = 0.2;
  // px, standard deviation of the detected radius. 0.1: the perspective camera's radii on
  // stuttgart_kick's frames (sensor noise 2.5, blur 0.5) scatter by 0.02 px at 1 m to 0.07 px
  // at 9 m (docs/results/stuttgart.md); a margin over that, not the 0.5 px of a first guess,
  // which made the tracker trust its model over a far ball's size by a factor of 25.
  double radius_sigma_px = 0.1;
  int rim_samples = 16;         // >= 4: points on the fitted circle for the silhouette cone
  // Give the tracker the size range (range_rel_sigma). Off for the omni camera, whose few pixels
  // of ball make the size range poor (Sec. I, Fig. 1); the angular radius is kept either way.
  bool size_range = true;

  std::optional<core::ParamError> Validate() const;
};

// One camera frame's ball as a measurement, robot frame (or whatever frame Transformed gave).
struct BallRay {
  double stamp = 0.0;                               // s, the frame's exposure time
  StereoCamera camera = StereoCamera::kOmni;
  StuttgartVec3 origin = StuttgartVec3::Zero();     // m, the camera's viewpoint
  StuttgartVec3 direction = StuttgartVec3::UnitX(); // unit, towards the ball's centre
  // 3x3, rank 2, rad^2: covariance of `direction` from pixel_sigma through the camera model
  // (J J^T sigma^2, J the unit ray's derivative by the pixel), so the omni camera's poor
  // elevation resolution and good azimuth show.
  Eigen::Matrix3d direction_covariance = Eigen::Matrix3d::Zero();
  // rad, half the angle the ball subtends. The rays to rim_samples points of the fitted circle
  // are fitted with a circular cone (the ball's silhouette); its axis becomes `direction` (the
  // centre pixel's ray stays where the cone is undefined) and its half-angle is this. nullopt
  // when fewer than 3 rim points unproject or the cone's axis is not within the half-angle of
  // the centre pixel's ray.
  std::optional<double> angular_radius;
  // Relative standard deviation of the size range R / sin(angular_radius) (cot(alpha) times the
  // angular radius's sigma from radius_sigma_px); only with size_range and an angular radius.
  std::optional<double> range_rel_sigma;

  // The same measurement in frame a, given a_T_frame (origin moved, direction and covariance
  // rotated).
  BallRay Transformed(const Eigen::Isometry3d& a_T_frame) const;
  // R / sin(angular_radius): the distance from the viewpoint to the centre, or nullopt.
  std::optional<double> SizeRange(double ball_radius) const;
};

// The measurement from a detection, or nullopt when the centre does not unproject (outside the
// image or mirror) or the detection is not finite. A bad radius (<= 0) leaves the angular
// radius undefined but keeps the ray.
std::optional<BallRay> MakeBallRay(const BallDetection& detection, const MountedCamera& camera,
                                   double stamp, const BallRayOptions& options = {});

struct StereoOptions {
  double ball_radius = kStuttgartBallRadius;  // m
  // deg: triangulation is refused for rays closer to parallel than this.
  double min_ray_angle_deg = 0.5;
  double max_range = 20.0;  // m: estimates farther than this from a viewpoint are refused

  std::optional<core::ParamError> Validate() const;
};

// The four methods, robot frame (the rays' frame), the ball's centre in metres.
std::optional<StuttgartVec3> EstimateOmni(const BallRay& omni, const StereoOptions& options = {});
std::optional<StuttgartVec3> EstimatePerspective(const BallRay& perspective,
                                                 const StereoOptions& options = {});
std::optional<StuttgartVec3> EstimateTriangulation(const BallRay& omni, const BallRay& perspective,
                                                   const StereoOptions& options = {});
// d is measured from the omni viewpoint's vertical (the robot's axis in the paper's rig).
std::optional<StuttgartVec3> EstimateCombination(const BallRay& omni, const BallRay& perspective,
                                                 const StereoOptions& options = {});


}  // namespace omnisim::localization
