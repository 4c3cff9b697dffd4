#include "mirror_landmarks.h"

#include <cmath>
#include <stdexcept>

#include "omnisim/config/input_error.h"
#include "omnisim/core/math.h"

namespace omnisim::pipelines::internal {

std::unique_ptr<vision::Sun2004Perception> MakeMirrorLandmarkPerception(
    const std::string& file, const std::string& key, const runner::CameraInfo& camera, double ball_radius,
    const vision::ColourThresholds& colours, const vision::PerceptionOptions& options) {
  auto fail = [&](const std::string& rule) {
    return config::InputError(file, 0, key, "'" + camera.name + "': " + rule);
  };
  const Eigen::Isometry3d& mount = camera.robot_T_sensor;
  if (mount.translation().head<2>().norm() > 1e-3) {
    throw fail("must sit on the robot's vertical axis (x, y within 1 mm)");
  }
  const Eigen::Vector3d axis = mount.linear() * Eigen::Vector3d::UnitZ();
  if (axis.z() < std::cos(1.0 * core::kPi / 180.0)) throw fail("must point straight up (within 1 degree)");
  const Eigen::Vector3d x = mount.linear() * Eigen::Vector3d::UnitX();
  vision::PerceptionOptions o = options;
  o.sensor_yaw = std::atan2(x.y(), x.x());
  try {
    return std::make_unique<vision::Sun2004Perception>(
        vision::MakeSun2004Perception(*camera.model, mount.translation().z(), ball_radius, colours, o));
  } catch (const std::invalid_argument& e) {
    throw fail(e.what());
  }
}

}  // namespace omnisim::pipelines::internal
