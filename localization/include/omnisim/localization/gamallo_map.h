// Gamallo et al. (seed 003): the map of ceiling beacons, the free space the robot may stand in,
// and Map(P), the ceiling map projection (Sec. III-C, Algorithm 1): where every beacon would be
// imaged if the camera stood at the candidate pose P (docs/gamallo_method.md).
//
// Frames: world z up (metres; the beacons' Table I coordinates), the robot's base frame on the
// floor with x ahead, the camera's sensor frame through the nominal mount robot_T_sensor. The
// paper's camera looks straight up, 1.8 m above the floor: the sensor's z axis is the world's
// vertical, so a pose P = (x, y, heading) only moves the camera in the plane and turns it about
// its axis.
//
// Two ways to compute Map(P), which the tests hold to each other:
//   MapThroughModel    Algorithm 1 as written: every beacon into the sensor frame
//                      (B^C = R_C B^W - C^W, eq. (3)) and through the camera model's Project
//                      (eqs. (1), (2)); slow, exact, any camera model;
//   CeilingProjector   the same numbers from one 1D table. For a camera looking straight up a
//                      beacon at height dz above the lens and horizontal offset (x, y) in the
//                      sensor frame is seen at zenith theta = atan(rho / dz), rho = |(x, y)|,
//                      and for a radially symmetric central model (the fisheye) imaged at
//                        u = u_c + G_u(tau) x / dz,   v = v_c + G_v(tau) y / dz,
//                        tau = rho^2 / dz^2 = tan^2(theta),   G(tau) = r(theta) / tan(theta),
//                      with r the model's radius along +u (G_u) and +v (G_v). G depends on
//                      the zenith alone, so one table of G over tau serves every beacon height;
//                      it is sampled from the model's own Project when the projector is built
//                      (and the radial symmetry checked there), then linearly interpolated:
//                      no trigonometry per beacon and pose, a few multiplications.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omnisim/core/math.h"
#include "omnisim/core/param_error.h"
#include "omnisim/localization/pose.h"
#include "omnisim/optics/camera.h"

namespace omnisim::localization {

struct Beacon {
  std::string name;                     // "E1", "B65"
  Vec3 world_p = Vec3::Zero();          // m
};

struct BeaconMap {
  std::vector<Beacon> beacons;

  // At least one beacon, names unique and not empty, positions finite: nothing, or the broken
  // rule ("beacons" when there are none, else "beacons[i].name" or "beacons[i].world_p").
  std::optional<core::ParamError> Validate() const;
};

// Where the robot may stand: a rectangle of floor minus obstacles' footprints (already grown by
// the robot's radius). The search's grid and the sweep's poses lie in it.
// The largest coordinate (m) of a free space's rectangle: 10 km, as a world's (scene files).
inline constexpr double kMaxFreeSpaceCoordinate = 1e4;

struct FreeSpace {
  Vec2 min = Vec2::Zero();  // m
  Vec2 max = Vec2::Zero();  // m
  struct Disc {
    Vec2 centre = Vec2::Zero();
    double radius = 0.0;
  };
  struct Box {  // a rectangle turned by yaw about its centre
    Vec2 centre = Vec2::Zero();
    Vec2 half_size = Vec2::Zero();
    double yaw = 0.0;
  };
  std::vector<Disc> discs;
  std::vector<Box> boxes;

  bool Contains(const Vec2& p_world) const;
  double Area(double cell = 0.05) const;  // m^2, counted on a grid of `cell`
  // min < max within +-kMaxFreeSpaceCoordinate, everything finite, radii and half sizes > 0:
  // nothing, or the broken rule ("min",
  // "discs[i].radius", "boxes[i].half_size", ...).
  std::optional<core::ParamError> Validate() const;
};

// A pixel of Map(P): which beacon, and where it is imaged.
struct ProjectedBeacon {
  int beacon = 0;  // index into BeaconMap::beacons
  Vec2 pixel = Vec2::Zero();
};

// How the camera sits on the robot, checked: a central, radially symmetric model whose sensor
// z axis is the robot's (and so the world's) vertical.
struct CeilingCameraSetup {
  std::shared_ptr<const optics::Camera> camera;
  Eigen::Isometry3d robot_T_sensor = Eigen::Isometry3d::Identity();  // nominal mount
  // Beacons further than this from the optical axis are near the horizon (Fig. 7's shaded
  // region) and left out of Map(P).
  double max_zenith = 70.0 * core::kPi / 180.0;  // rad, (0, pi/2)

  // Nothing, or the broken rule (key "camera", "robot_T_sensor" or "max_zenith").
  std::optional<core::ParamError> Validate() const;
  // The camera's pose in the plane: x, y of the lens, yaw of the sensor's x axis.
  Pose2 WorldTSensor(const Pose2& world_T_robot) const;
  // The robot's pose for a camera pose in the plane (the inverse of WorldTSensor).
  Pose2 WorldTRobot(const Pose2& world_T_sensor) const;
};

// Algorithm 1 through the full model: for every beacon, its pixel or nullopt (not imaged, below
// the lens, or beyond max_zenith). Throws std::invalid_argument for a setup that is not valid.
std::vector<std::optional<Vec2>> MapThroughModel(const BeaconMap& map,
                                                 const CeilingCameraSetup& setup,
                                                 const Pose2& world_T_robot);

class CeilingProjector {
 public:
  // Throws std::invalid_argument when the setup is not valid, the model is not central or not
  // radially symmetric about its axis (checked to 1e-6 px on 8 azimuths), does not image every
  // zenith up to max_zenith, or `table_size` < 16.
  CeilingProjector(const CeilingCameraSetup& setup, int table_size = 4096);

  // The beacon's pixel for a camera at world_T_sensor (WorldTSensor), or nullopt when the
  // beacon is below the lens or beyond max_zenith.
  std::optional<Vec2> Project(const Vec3& world_p, const Pose2& world_T_sensor) const;
  // Map(P) for the robot pose: the beacons imaged, in map order.
  std::vector<ProjectedBeacon> Map(const BeaconMap& map, const Pose2& world_T_robot) const;

  const CeilingCameraSetup& setup() const { return setup_; }
  double lens_height() const { return lens_height_; }  // m above the floor
  Vec2 centre() const { return centre_; }              // px: the image of the optical axis
  double max_tau() const { return max_tau_; }          // tan^2(max_zenith)
  // The table, for the fast evaluators: G_u, G_v at tau = k / tau_scale, k = 0..size-1.
  const std::vector<float>& table_u() const { return table_u_; }
  const std::vector<float>& table_v() const { return table_v_; }
  double tau_scale() const { return tau_scale_; }

 private:
  CeilingCameraSetup setup_;
  double lens_height_ = 0.0;
  Vec2 centre_ = Vec2::Zero();
  double max_tau_ = 0.0;
  double tau_scale_ = 0.0;
  std::vector<float> table_u_, table_v_;
};

}  // namespace omnisim::localization
