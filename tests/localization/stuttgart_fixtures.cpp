#include "stuttgart_fixtures.h"

#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "omnisim/config/camera_file.h"
#include "omnisim/core/math.h"

namespace omnisim::localization::testing {
namespace {

std::shared_ptr<const optics::Camera> Load(const char* path) {
  return std::make_shared<const optics::Camera>(config::LoadCameraFile(std::string(OMNISIM_SOURCE_DIR) + path));
}

}  // namespace

MountedCamera StuttgartOmni() {
  static const std::shared_ptr<const optics::Camera> camera = Load("/cameras/stuttgart_omni.yaml");
  MountedCamera m;
  m.camera = camera;
  m.robot_T_sensor.translation() = Eigen::Vector3d(0.0, 0.0, 0.80);
  m.id = StereoCamera::kOmni;
  return m;
}

MountedCamera StuttgartFront() {
  static const std::shared_ptr<const optics::Camera> camera = Load("/cameras/stuttgart_front.yaml");
  MountedCamera m;
  m.camera = camera;
  Eigen::Matrix3d robot_R_sensor;
  robot_R_sensor.col(0) = Eigen::Vector3d(0.0, -1.0, 0.0);  // sensor x right
  robot_R_sensor.col(1) = Eigen::Vector3d(0.0, 0.0, -1.0);  // sensor y down
  robot_R_sensor.col(2) = Eigen::Vector3d(1.0, 0.0, 0.0);   // sensor z ahead
  m.robot_T_sensor.linear() = robot_R_sensor;
  m.robot_T_sensor.translation() = Eigen::Vector3d(kFrontAhead, 0.0, 0.50);
  m.id = StereoCamera::kPerspective;
  return m;
}

Eigen::Isometry3d Knocked(const Eigen::Isometry3d& robot_T_sensor, double pan, double tilt) {
  Eigen::Isometry3d out = robot_T_sensor;
  out.linear() = Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ()).toRotationMatrix() * robot_T_sensor.linear() *
                 Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return out;
}

std::optional<BallDetection> DetectBall(const MountedCamera& camera, const Eigen::Vector3d& robot_p_ball,
                                        double radius, const DetectionNoise& noise, core::Rng* rng) {
  const Eigen::Isometry3d sensor_T_robot = camera.robot_T_sensor.inverse();
  const Eigen::Vector3d c = sensor_T_robot * robot_p_ball;  // the sensor origin is the viewpoint
  const double dist = c.norm();
  if (!(dist > radius)) return std::nullopt;
  const Eigen::Vector3d axis = c / dist;
  const Eigen::Vector3d other = std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d b1 = axis.cross(other).normalized();
  const Eigen::Vector3d b2 = axis.cross(b1);
  const double sin_a = radius / dist;
  const double cos_a = std::sqrt(1.0 - sin_a * sin_a);
  // Kasa: u^2 + v^2 + D u + E v + F = 0 in the least-squares sense.
  const int n = 32;
  Eigen::MatrixXd a(n, 3);
  Eigen::VectorXd b(n);
  for (int k = 0; k < n; ++k) {
    const double t = core::kTwoPi * k / n;
    const Eigen::Vector3d dir = cos_a * axis + sin_a * (std::cos(t) * b1 + std::sin(t) * b2);
    const std::optional<optics::Vec2> px = camera.camera->Project(dist * cos_a * dir);
    if (!px) return std::nullopt;
    a.row(k) << px->x(), px->y(), 1.0;
    b(k) = -(px->squaredNorm());
  }
  if (!camera.camera->Project(c)) return std::nullopt;
  const Eigen::Vector3d def = a.colPivHouseholderQr().solve(b);
  BallDetection d;
  d.centre_px = -0.5 * def.head<2>();
  d.radius_px = std::sqrt(d.centre_px.squaredNorm() - def(2));
  d.base_px = camera.camera->Project(sensor_T_robot * (robot_p_ball - Eigen::Vector3d(0.0, 0.0, radius)));
  if (rng) {
    d.centre_px += noise.centre_sigma_px * Eigen::Vector2d(rng->Normal(), rng->Normal());
    d.radius_px += noise.radius_sigma_px * rng->Normal();
  }
  return d;
}

std::optional<BallRay> ObserveBall(const MountedCamera& camera, const Eigen::Vector3d& robot_p_ball,
                                   double stamp, const DetectionNoise& noise, core::Rng* rng,
                                   const BallRayOptions& options) {
  const std::optional<BallDetection> d = DetectBall(camera, robot_p_ball, kStuttgartBallRadius, noise, rng);
  if (!d) return std::nullopt;
  return MakeBallRay(*d, camera, stamp, options);
}

}  // namespace omnisim::localization::testing
