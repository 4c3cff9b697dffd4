// A support pillar on a robot: a vertical rod beside the camera axis. The omni-directional
// vertical stereo rig (seed 002, Sec. 3, Fig. 5) holds its upper camera unit over the lower one
// on such a pillar, and "occlusion occurs by the support pillar in the image of lower camera".
// The rod is part of the robot's body (MslRobotParams::pillar, drawn by MakeMslRobot); this
// header also gives, as pure geometry, the directions it hides from a viewpoint, so that a
// scenario can pass them to the robot's software as a list of blocked azimuth sectors (the
// software never reads the scene).
//
// Frames: the robot's body frame (origin on the floor under the body's centre, x forward,
// y left, z up), metres and radians; azimuth counter-clockwise from x, elevation above the
// horizontal.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "omnisim/core/param_error.h"

namespace omnisim::scene {

struct PillarParams {
  Eigen::Vector2d offset{-0.06, 0.0};  // m, the rod's axis (x, y), body frame
  double radius = 0.012;                // m, in (0, 0.1]
  double from_z = 0.0;                  // m, the rod's bottom, >= 0
  double to_z = 0.5;                    // m, its top, in (from_z, 1]
  Eigen::Vector3f colour{0.55f, 0.55f, 0.57f};  // linear RGB in [0, 1]: anodised aluminium

  // The first rule broken, with its key (offset, radius, from_z, to_z): the rod must lie within
  // a body footprint_x x footprint_y (m, centred on the body origin) and clear of the body's
  // vertical axis (|offset| > radius), where the cameras sit.
  static std::optional<core::ParamError> Validate(const PillarParams& pillar, double footprint_x,
                                                  double footprint_y);
};

// The directions a pillar hides from one viewpoint: every ray from the viewpoint that hits the
// rod has an azimuth within half_width of `azimuth` and an elevation in [elevation_min,
// elevation_max]. The azimuth bounds are exact (the two tangents to the rod's circle); the
// elevation bounds are the rod's bottom and top edges seen at the nearest (distance - radius)
// and farthest (distance + radius) points of its circle, exact at the sector's centre and
// conservative towards its edges.
struct BlockedSector {
  double azimuth = 0.0;        // rad, towards the rod's axis, in (-pi, pi]
  double half_width = 0.0;     // rad, asin(radius / distance), in (0, pi / 2)
  double elevation_min = 0.0;  // rad, in (-pi / 2, pi / 2)
  double elevation_max = 0.0;  // rad, >= elevation_min
  double distance = 0.0;       // m, horizontal, from the viewpoint to the rod's axis
};

// The sector `pillar` hides from a viewpoint at body_p_viewpoint (a camera's position in the
// body frame, e.g. robot_T_sensor.translation() of an upright mount; for a camera turned about
// z by yaw, subtract yaw from the azimuths to get the sensor frame's). nullopt when the
// viewpoint lies within the rod's circle seen from above (distance <= radius), where no sector
// describes what it hides.
std::optional<BlockedSector> PillarBlockedSector(const PillarParams& pillar,
                                                 const Eigen::Vector3d& body_p_viewpoint);

}  // namespace omnisim::scene
