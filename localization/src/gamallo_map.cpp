#include "omnisim/localization/gamallo_map.h"

#include <cmath>
#include <set>
#include <string>

#include "omnisim/core/math.h"

namespace omnisim::localization {
std::optional<core::ParamError> BeaconMap::Validate() const {
  using core::ParamError;
  if (beacons.empty()) return ParamError{"beacons", "the map needs at least one beacon"};
  std::set<std::string> names;
  for (std::size_t i = 0; i < beacons.size(); ++i) {
    const Beacon& b = beacons[i];
    const std::string key = "beacons[" + std::to_string(i) + "].";
    if (b.name.empty()) return ParamError{key + "name", "a beacon has no name"};
    if (!names.insert(b.name).second) return ParamError{key + "name", "beacon '" + b.name + "' is given twice"};
    if (!b.world_p.allFinite()) {
      return ParamError{key + "world_p", "beacon '" + b.name + "' has a non-finite position"};
    }
  }
  return std::nullopt;
}

bool FreeSpace::Contains(const Vec2& p) const {
  if (!(p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y())) return false;
  for (const Disc& d : discs) {
    if ((p - d.centre).squaredNorm() < d.radius * d.radius) return false;
  }
  for (const Box& b : boxes) {
    const Vec2 q = p - b.centre;
    const double c = std::cos(b.yaw), s = std::sin(b.yaw);
    const double x = c * q.x() + s * q.y(), y = -s * q.x() + c * q.y();
    if (std::abs(x) < b.half_size.x() && std::abs(y) < b.half_size.y()) return false;
  }
  return true;
}

double FreeSpace::Area(double cell) const {
  double area = 0.0;
  for (double x = min.x() + 0.5 * cell; x < max.x(); x += cell) {
    for (double y = min.y() + 0.5 * cell; y < max.y(); y += cell) {
      if (Contains(Vec2(x, y))) area += cell * cell;
    }
  }
  return area;
}

std::optional<core::ParamError> FreeSpace::Validate() const {
  using core::ParamError;
  if (!min.allFinite()) return ParamError{"min", "must be finite"};
  if (!max.allFinite()) return ParamError{"max", "must be finite"};
  if (!(min.x() < max.x() && min.y() < max.y())) return ParamError{"min", "must be < max"};
  // Bounded, so that grids over it (the merit's cells, Area's count) fit an int.
  for (const Vec2* corner : {&min, &max}) {
    if (!(corner->cwiseAbs().maxCoeff() <= kMaxFreeSpaceCoordinate)) {
      return ParamError{corner == &min ? "min" : "max", "must lie within +-" + std::to_string(static_cast<int>(kMaxFreeSpaceCoordinate)) + " m"};
    }
  }
  for (std::size_t i = 0; i < discs.size(); ++i) {
    const Disc& d = discs[i];
    const std::string key = "discs[" + std::to_string(i) + "].";
    if (!d.centre.allFinite()) return ParamError{key + "centre", "an obstacle disc's centre must be finite"};
    if (!(d.radius > 0.0) || !std::isfinite(d.radius)) {
      return ParamError{key + "radius", "an obstacle disc's radius must be a finite number > 0"};
    }
  }
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    const std::string key = "boxes[" + std::to_string(i) + "].";
    if (!b.centre.allFinite()) return ParamError{key + "centre", "an obstacle box's centre must be finite"};
    if (!std::isfinite(b.yaw)) return ParamError{key + "yaw", "an obstacle box's yaw must be finite"};
    if (!(b.half_size.x() > 0.0) || !(b.half_size.y() > 0.0) || !b.half_size.allFinite()) {
      return ParamError{key + "half_size", "an obstacle box's half sizes must be finite and > 0"};
    }
  }
  return std::nullopt;
}

std::optional<core::ParamError> CeilingCameraSetup::Validate() const {
  using core::ParamError;
  if (!camera) return ParamError{"camera", "no camera model"};
  if (!camera->is_central()) return ParamError{"camera", "the camera model must be central (one viewpoint)"};
  if (!robot_T_sensor.matrix().allFinite()) return ParamError{"robot_T_sensor", "must be finite"};
  const Vec3 axis = robot_T_sensor.linear() * Vec3::UnitZ();
  if ((axis - Vec3::UnitZ()).norm() > 1e-9) {
    return ParamError{"robot_T_sensor", "the camera must look straight up: sensor z along the robot's z"};
  }
  if (!(robot_T_sensor.translation().z() > 0.0)) {
    return ParamError{"robot_T_sensor", "the lens must be above the floor"};
  }
  if (!(max_zenith > 0.0 && max_zenith < 0.5 * core::kPi)) {
    return ParamError{"max_zenith", "must lie strictly between 0 and 90 degrees"};
  }
  return std::nullopt;
}

Pose2 CeilingCameraSetup::WorldTSensor(const Pose2& world_T_robot) const {
  const Eigen::Matrix3d& r = robot_T_sensor.linear();
  const Pose2 robot_T_sensor_2d{robot_T_sensor.translation().x(), robot_T_sensor.translation().y(),
                                std::atan2(r(1, 0), r(0, 0))};
  return world_T_robot * robot_T_sensor_2d;
}

Pose2 CeilingCameraSetup::WorldTRobot(const Pose2& world_T_sensor) const {
  const Pose2 sensor_at_origin = WorldTSensor(Pose2{});  // robot_T_sensor in the plane
  return world_T_sensor * sensor_at_origin.Inverse();
}

std::vector<std::optional<Vec2>> MapThroughModel(const BeaconMap& map,
                                                 const CeilingCameraSetup& setup,
                                                 const Pose2& world_T_robot) {
  if (const auto error = setup.Validate()) {
    throw std::invalid_argument("CeilingCameraSetup: " + error->Message());
  }
  // Eq. (3): B^C = R_C B^W - C^W, as one isometry: sensor_T_world = (world_T_robot robot_T_sensor)^-1.
  const Eigen::Isometry3d sensor_T_world = (world_T_robot.ToIsometry3() * setup.robot_T_sensor).inverse();
  std::vector<std::optional<Vec2>> pixels;
  pixels.reserve(map.beacons.size());
  for (const Beacon& b : map.beacons) {
    const Vec3 p_sensor = sensor_T_world * b.world_p;
    const double zenith = std::atan2(p_sensor.head<2>().norm(), p_sensor.z());
    if (!(p_sensor.z() > 0.0) || zenith > setup.max_zenith) {
      pixels.emplace_back();
      continue;
    }
    pixels.push_back(setup.camera->Project(p_sensor));  // eqs. (1), (2)
  }
  return pixels;
}

CeilingProjector::CeilingProjector(const CeilingCameraSetup& setup, int table_size) : setup_(setup) {
  if (const auto error = setup_.Validate()) {
    throw std::invalid_argument("CeilingCameraSetup: " + error->Message());
  }
  if (table_size < 16) throw std::invalid_argument("CeilingProjector: table_size must be >= 16");
  const optics::Camera& camera = *setup_.camera;
  lens_height_ = setup_.robot_T_sensor.translation().z();
  const auto axis = camera.Project(Vec3::UnitZ());
  if (!axis) throw std::invalid_argument("CeilingProjector: the camera does not image its axis");
  centre_ = *axis;
  auto radii = [&](double theta, double* ru, double* rv) {
    const double s = std::sin(theta), c = std::cos(theta);
    const auto pu = camera.Project(Vec3(s, 0.0, c));
    const auto pv = camera.Project(Vec3(0.0, s, c));
    if (!pu || !pv) return false;
    *ru = pu->x() - centre_.x();
    *rv = pv->y() - centre_.y();
    return true;
  };
  // Radial symmetry: every azimuth is imaged at centre + (r_u cos phi, r_v sin phi).
  for (int i = 1; i <= 10; ++i) {
    const double theta = setup_.max_zenith * i / 10.0;
    double ru = 0.0, rv = 0.0;
    if (!radii(theta, &ru, &rv)) {
      throw std::invalid_argument("CeilingProjector: the camera does not image every zenith up to "
                                  "max_zenith");
    }
    for (int k = 0; k < 8; ++k) {
      const double phi = 2.0 * core::kPi * (k + 0.37) / 8.0;
      const auto p = camera.Project(Vec3(std::sin(theta) * std::cos(phi),
                                         std::sin(theta) * std::sin(phi), std::cos(theta)));
      const Vec2 expected = centre_ + Vec2(ru * std::cos(phi), rv * std::sin(phi));
      if (!p || (*p - expected).norm() > 1e-6) {
        throw std::invalid_argument("CeilingProjector: the camera model is not radially symmetric "
                                    "about its axis");
      }
    }
  }
  max_tau_ = std::pow(std::tan(setup_.max_zenith), 2);
  tau_scale_ = (table_size - 2) / max_tau_;  // max_tau falls inside the last interval
  table_u_.resize(table_size);
  table_v_.resize(table_size);
  for (int k = 0; k < table_size; ++k) {
    const double tau = k / tau_scale_;
    const double theta = k == 0 ? 1e-7 : std::atan(std::sqrt(tau));
    double ru = 0.0, rv = 0.0;
    // Beyond max_zenith (the last entry) the model may not image: reuse the edge.
    if (!radii(std::min(theta, setup_.max_zenith), &ru, &rv)) {
      throw std::invalid_argument("CeilingProjector: the camera does not image max_zenith");
    }
    const double t = std::tan(std::min(theta, setup_.max_zenith));
    table_u_[k] = static_cast<float>(ru / t);
    table_v_[k] = static_cast<float>(rv / t);
  }
}

std::optional<Vec2> CeilingProjector::Project(const Vec3& world_p, const Pose2& world_T_sensor) const {
  const double dz = world_p.z() - lens_height_;
  if (!(dz > 0.0)) return std::nullopt;
  const double dx = world_p.x() - world_T_sensor.x, dy = world_p.y() - world_T_sensor.y;
  const double c = std::cos(world_T_sensor.yaw), s = std::sin(world_T_sensor.yaw);
  const double xs = c * dx + s * dy, ys = -s * dx + c * dy;
  const double tau = (xs * xs + ys * ys) / (dz * dz);
  if (tau > max_tau_) return std::nullopt;
  const double t = tau * tau_scale_;
  const int k = static_cast<int>(t);
  const double f = t - k;
  const double gu = table_u_[k] + f * (table_u_[k + 1] - table_u_[k]);
  const double gv = table_v_[k] + f * (table_v_[k + 1] - table_v_[k]);
  return Vec2(centre_.x() + gu * xs / dz, centre_.y() + gv * ys / dz);
}

std::vector<ProjectedBeacon> CeilingProjector::Map(const BeaconMap& map,
                                                   const Pose2& world_T_robot) const {
  const Pose2 world_T_sensor = setup_.WorldTSensor(world_T_robot);
  std::vector<ProjectedBeacon> out;
  for (std::size_t i = 0; i < map.beacons.size(); ++i) {
    if (const auto px = Project(map.beacons[i].world_p, world_T_sensor)) {
      out.push_back({static_cast<int>(i), *px});
    }
  }
  return out;
}

}  // namespace omnisim::localization
