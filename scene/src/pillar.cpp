#include "omnisim/scene/pillar.h"

#include <algorithm>
#include <cmath>

#include "omnisim/core/pose2.h"

namespace omnisim::scene {

std::optional<core::ParamError> PillarParams::Validate(const PillarParams& p, double footprint_x,
                                                       double footprint_y) {
  if (!p.offset.allFinite()) return core::ParamError{"offset", "must be finite"};
  if (!(p.radius > 0.0 && p.radius <= 0.1)) return core::ParamError{"radius", "must lie in (0, 0.1] m"};
  if (!(p.from_z >= 0.0 && p.from_z < 1.0)) return core::ParamError{"from_z", "must lie in [0, 1) m"};
  if (!(p.to_z > p.from_z && p.to_z <= 1.0)) return core::ParamError{"to_z", "must lie in (from_z, 1] m"};
  if (std::abs(p.offset.x()) + p.radius > 0.5 * footprint_x || std::abs(p.offset.y()) + p.radius > 0.5 * footprint_y) {
    return core::ParamError{"offset", "the rod (offset +- radius) must stand within the body's footprint"};
  }
  if (!(p.offset.norm() > p.radius)) {
    return core::ParamError{"offset", "the rod must stand clear of the body's axis (|offset| > radius), where the cameras sit"};
  }
  return std::nullopt;
}

std::optional<BlockedSector> PillarBlockedSector(const PillarParams& pillar, const Eigen::Vector3d& body_p_viewpoint) {
  const Eigen::Vector2d to_axis = pillar.offset - body_p_viewpoint.head<2>();
  const double d = to_axis.norm();
  if (!(d > pillar.radius)) return std::nullopt;
  BlockedSector s;
  s.distance = d;
  s.azimuth = core::WrapAngle(std::atan2(to_axis.y(), to_axis.x()));
  s.half_width = std::asin(pillar.radius / d);
  // atan2(height, s) is monotonic in s for a fixed height, so the extremes over the rod's
  // circle lie at its nearest and farthest points.
  const double bottom = pillar.from_z - body_p_viewpoint.z(), top = pillar.to_z - body_p_viewpoint.z();
  const double near = d - pillar.radius, far = d + pillar.radius;
  s.elevation_min = std::min(std::atan2(bottom, near), std::atan2(bottom, far));
  s.elevation_max = std::max(std::atan2(top, near), std::atan2(top, far));
  return s;
}

}  // namespace omnisim::scene
