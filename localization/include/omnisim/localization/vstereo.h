// Omni-directional vertical stereo (seed 002, docs/vstereo_method.md): two central cameras on one
// vertical axis, the lower one's viewpoint (mirror focus) at height bz_lower and the upper one's
// at bz_upper. Every vertical half-plane through the axis is seen by both cameras along the same
// azimuth, so an epipolar line is a radial line and matching is one-dimensional (Sec. 2).
//
// Frames: the rig frame is the robot frame (x ahead, y left, z up, metres, origin on the floor)
// with the common axis its z axis; a ray is a unit direction from one camera's focus (0, 0, bz_i),
// robot frame. A direction's azimuth is atan2(y, x), its elevation atan2(z, hypot(x, y)), rad.
//
//   TriangulateCoaxial   the paper's eq. (1), in radial form (below): the point P seen along the
//                        lower ray e_1 and the upper ray e_2, its horizontal distance L from the
//                        axis, azimuth and height, and its first-order covariance;
//   CommonView           the region both cameras see (the paper's area 'a', Figs. 3-4): each
//                        camera's band of elevations, and whether a point or a whole ball lies in
//                        both bands;
//   EpipolarElevations   from one camera's ray, the elevations at which the other camera can see
//                        the same point for horizontal distances in [L_min, L_max]: the 1-D
//                        search range of the radial matcher.
//
// Eq. (1) in radial form. The paper writes X = ex1 ex2 (bz2 - bz1) / (ex2 ez1 - ez2 ex1) and
// likewise Y and Z, with the rays' x components in the denominator, which is 0 / 0 for a point
// at azimuth +-90 degrees (ex = 0). Both rays lie in the vertical half-plane of the point, so
// the x components may be replaced by the radial ones rho_i = hypot(ex_i, ey_i):
//   t_1 = rho_2 (bz2 - bz1) / (rho_2 ez1 - ez2 rho_1)     (distance along e_1)
//   X = ex1 t_1,  Y = ey1 t_1,  Z = (ez1 rho_2 bz2 - ez2 rho_1 bz1) / (rho_2 ez1 - ez2 rho_1),
//   L = rho_1 t_1 = (bz2 - bz1) / (tan el_1 - tan el_2).
// As in the paper the direction of (X, Y) is the lower ray's azimuth; the upper ray supplies only
// its elevation (its azimuth is checked against the lower one's). None of these functions
// returns NaN: what they cannot answer is nullopt with a reason.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "omnisim/core/param_error.h"
#include "omnisim/optics/camera.h"
#include "omnisim/optics/hyperbolic.h"

namespace omnisim::localization {

// The two cameras' viewpoints on the common axis (the robot frame's z axis).
struct VerticalRig {
  double bz_lower = 0.0;  // m, height of the lower camera's focus OM_1, robot frame
  double bz_upper = 0.0;  // m, height of the upper camera's focus OM_2, robot frame

  double baseline() const { return bz_upper - bz_lower; }  // m, bz2 - bz1 of eq. (1)
  // Both finite and bz_upper > bz_lower.
  std::optional<core::ParamError> Validate() const;
};

// The elevations a camera sees, at every azimuth (rad, from its focus; -pi/2 is the nadir).
struct ElevationBand {
  double min_elevation = 0.0;  // rad
  double max_elevation = 0.0;  // rad

  bool Contains(double elevation) const {
    return elevation >= min_elevation && elevation <= max_elevation;
  }
  // Finite, in [-pi/2, pi/2], min_elevation < max_elevation.
  std::optional<core::ParamError> Validate() const;
};

// The band a hyperbolic camera sees: directions whose mirror point lies between blind_radius
// and rim_radius, elev(r) = atan2(z(r), r) with z(r) = -c + a sqrt(1 + r^2 / b^2) the mirror's
// height at radius r (sensor frame, docs/cameras.md). nullopt when the image clips the mirror
// ring somewhere (then the limits depend on the azimuth, and no band describes the camera):
// checked by projecting directions just inside both limits at `azimuth_samples` azimuths.
std::optional<ElevationBand> HyperbolicElevationBand(const optics::HyperbolicCamera& camera,
                                                     int azimuth_samples = 360);

// Why an answer was refused.
enum class StereoRefusal {
  kNone = 0,
  kNotFinite,          // an input ray is not finite or not of unit length (to 1e-6)
  kOnAxis,             // a ray lies within options.min_radial of the axis: no azimuth
  kAzimuthMismatch,    // the rays' azimuths differ by more than options.max_azimuth_difference
  kParallel,           // el_1 - el_2 below options.min_parallax (parallel or nearly)
  kDiverging,          // el_1 < el_2: the rays meet behind the cameras
  kTooFar,             // L beyond options.max_distance
  kOutsideCommonView,  // the point (the ball) is not wholly in both cameras' bands
};
const char* ToString(StereoRefusal refusal);

// Both cameras' bands: the paper's area 'a' is the set of points in both.
struct CommonView {
  ElevationBand lower;
  ElevationBand upper;

  std::optional<core::ParamError> Validate() const;
  // Whether a ball of `radius` (m, >= 0; 0 for a point) centred at p_robot is seen wholly by
  // both cameras: for each camera its centre's elevation el_i and angular radius
  // alpha_i = asin(radius / d_i) (d_i the distance from focus i) satisfy
  // el_i - alpha_i >= min_elevation and el_i + alpha_i <= max_elevation; a focus inside the
  // ball or a centre on the axis is not seen. On refusal `why` (if given) says which rule
  // failed (kNotFinite, kOnAxis or kOutsideCommonView).
  bool Sees(const VerticalRig& rig, const Eigen::Vector3d& p_robot, double radius = 0.0,
            StereoRefusal* why = nullptr) const;
};

// One ray's angular noise: standard deviations of its elevation angle and of its azimuth angle
// (rad; a detector's pixel sigma becomes these through the camera model). The defaults, 0.3
// degrees, are about a third of a pixel of the 256 x 240 rig; callers set their detector's.
struct RayNoise {
  double elevation_sigma = 0.005;  // rad
  double azimuth_sigma = 0.005;    // rad
};

struct CoaxialStereoOptions {
  double min_radial = 1e-6;               // rho_i below this: the ray is on the axis
  double max_azimuth_difference = 0.035;  // rad (2 degrees): the two rays' azimuths must agree
  double min_parallax = 1e-4;             // rad, el_1 - el_2 below this is parallel
  double max_distance = 20.0;             // m, L beyond this is refused
  RayNoise lower;                         // the lower ray's noise, for the covariance
  RayNoise upper;                         // the upper ray's noise (its azimuth is not used)
  // When given, the estimate is refused (kOutsideCommonView) unless a ball of object_radius
  // at the estimated point is wholly in both bands.
  std::optional<CommonView> common_view;
  double object_radius = 0.0;  // m, >= 0

  std::optional<core::ParamError> Validate() const;
};

// A triangulated point, robot frame.
struct StereoPoint {
  Eigen::Vector3d p_robot = Eigen::Vector3d::Zero();  // m, (X, Y, Z) of eq. (1)
  double distance = 0.0;                              // m, L: horizontal distance from the axis
  double azimuth = 0.0;                               // rad, (-pi, pi], the lower ray's
  double height = 0.0;                                // m, Z above the floor
  double parallax = 0.0;                              // rad, el_1 - el_2 > 0
  double azimuth_difference = 0.0;  // rad, upper ray's azimuth minus the lower's, wrapped
  // 3x3, m^2: first-order covariance of p_robot from options.lower and options.upper (the
  // elevations' and the lower azimuth's sigmas through X = L cos az_1, Y = L sin az_1,
  // Z = bz1 + L tan el_1, L = (bz2 - bz1) / (tan el_1 - tan el_2)).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double distance_sigma = 0.0;  // m, of L
  double height_sigma = 0.0;    // m, of Z
};

// Eq. (1) from the lower ray e_lower and the upper ray e_upper (unit, robot frame, from the foci
// (0, 0, bz_lower) and (0, 0, bz_upper)). nullopt with `why` (if given) set on refusal.
// Throws std::invalid_argument when the rig or the options are not valid.
std::optional<StereoPoint> TriangulateCoaxial(const VerticalRig& rig,
                                              const Eigen::Vector3d& e_lower,
                                              const Eigen::Vector3d& e_upper,
                                              const CoaxialStereoOptions& options = {},
                                              StereoRefusal* why = nullptr);

// Which of the rig's cameras a ray comes from.
enum class RigCamera { kLower = 0, kUpper = 1 };

// A closed interval of elevations (rad).
struct ElevationInterval {
  double min_elevation = 0.0;  // rad
  double max_elevation = 0.0;  // rad
};

// The radial epipolar search range. A point seen by camera `from` at elevation `elevation`
// (its ray's azimuth is the search's azimuth in the other camera) at horizontal distance L from
// the axis is seen by the other camera at
//   tan el_other = tan el_from + (bz_from - bz_other) / L,
// monotonic in L; the interval covers L in [min_distance, max_distance] (0 < min <= max, m),
// intersected with `other_band` when given. nullopt when the elevation is not in (-pi/2, pi/2),
// the distances are not valid or the interval misses the band.
std::optional<ElevationInterval> EpipolarElevations(
    const VerticalRig& rig, RigCamera from, double elevation, double min_distance,
    double max_distance, const std::optional<ElevationBand>& other_band = std::nullopt);

// The end pixels of the radial epipolar segment in a camera's image: the directions at
// `azimuth` (rad, in that camera's sensor frame, which shares the rig's axis) and the
// interval's two elevations, projected. nullopt when either end is not imaged.
struct EpipolarSegment {
  Eigen::Vector2d from_px = Eigen::Vector2d::Zero();  // at min_elevation
  Eigen::Vector2d to_px = Eigen::Vector2d::Zero();    // at max_elevation
};
std::optional<EpipolarSegment> EpipolarSegmentPx(const optics::Camera& camera, double azimuth,
                                                 const ElevationInterval& interval);

// Unit direction of an azimuth and an elevation (rad); the inverse of Azimuth and Elevation.
Eigen::Vector3d DirectionOf(double azimuth, double elevation);
double Azimuth(const Eigen::Vector3d& direction);    // rad, (-pi, pi]; 0 on the axis
double Elevation(const Eigen::Vector3d& direction);  // rad, [-pi/2, pi/2]; 0 for zero

}  // namespace omnisim::localization
