#include "omnisim/scene/pose.h"

#include "omnisim/core/math.h"

namespace omnisim::scene {

Eigen::Isometry3d PoseFromRpyDeg(const Eigen::Vector3d& position, const Eigen::Vector3d& rpy_deg) {
  const Eigen::Vector3d rpy = rpy_deg * core::kDegToRad;
  Eigen::Isometry3d parent_T_child = Eigen::Isometry3d::Identity();
  parent_T_child.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  parent_T_child.translation() = position;
  return parent_T_child;
}

}  // namespace omnisim::scene
