#include "gamallo_fixtures.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "gamallo_table_one.h"
#include "omnisim/config/camera_file.h"
#include "omnisim/core/math.h"

namespace omnisim::localization::testing {

std::shared_ptr<const optics::Camera> GamalloFisheye() {
  static const auto camera = std::make_shared<const optics::Camera>(
      config::LoadCameraFile(OMNISIM_SOURCE_DIR "/cameras/gamallo_fisheye.yaml"));
  return camera;
}

BeaconMap DomusBeacons() {
  BeaconMap map;
  for (const omnisim::testing::TableOneBeacon& b : omnisim::testing::GamalloTableOne()) {
    map.beacons.push_back({b.label, Vec3(b.x, b.y, b.z)});
  }
  return map;
}

FreeSpace DomusFreeSpace() {
  FreeSpace area;
  area.min = Vec2(-8.7, -13.2);
  area.max = Vec2(30.2, 5.7);
  for (const Vec2& c : {Vec2(13.8, -1.5), Vec2(19.5, -1.5), Vec2(26.0, -1.5)}) {
    area.discs.push_back({c, 0.25 + 0.3});
  }
  area.discs.push_back({Vec2(5.0, 4.0), 0.4 + 0.3});
  area.boxes.push_back({Vec2(-6.5, 3.5), Vec2(0.5 + 0.3, 1.0 + 0.3), 0.0});
  area.boxes.push_back({Vec2(10.0, -12.5), Vec2(1.5 + 0.3, 0.5 + 0.3), 0.0});
  area.boxes.push_back({Vec2(28.8, -5.0), Vec2(0.75 + 0.3, 0.75 + 0.3), 0.0});
  return area;
}

BeaconMap HalfTurnSymmetricMap() {
  BeaconMap map;
  const Vec2 c(10.0, 0.0);
  const Vec3 half[] = {{3.0, 1.0, 9.0}, {-2.0, 4.0, 9.5}, {1.0, -5.0, 8.5}, {6.0, 3.0, 9.0}, {-5.0, -2.0, 9.0}};
  int k = 0;
  for (const Vec3& q : half) {
    map.beacons.push_back({"L" + std::to_string(k++), Vec3(c.x() + q.x(), c.y() + q.y(), q.z())});
    map.beacons.push_back({"L" + std::to_string(k++), Vec3(c.x() - q.x(), c.y() - q.y(), q.z())});
  }
  return map;
}

CeilingCameraSetup GamalloSetup(double max_zenith_deg) {
  CeilingCameraSetup setup;
  setup.camera = GamalloFisheye();
  setup.robot_T_sensor.translation() = Vec3(0.0, 0.0, 1.8);
  setup.max_zenith = max_zenith_deg * core::kPi / 180.0;
  return setup;
}

std::vector<Vec2> SyntheticDetections(const BeaconMap& map, const Pose2& world_T_robot,
                                      const DetectionNoise& noise, std::mt19937* rng) {
  CeilingCameraSetup setup = GamalloSetup(noise.max_zenith_deg);
  // The robot's base, tilted by the swing (roll about its x, then pitch about its y axis).
  Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
  world_T_base.translation() = Vec3(world_T_robot.x, world_T_robot.y, 0.0);
  world_T_base.linear() = (Eigen::AngleAxisd(world_T_robot.yaw, Vec3::UnitZ()) *
                           Eigen::AngleAxisd(noise.roll_deg * core::kPi / 180.0, Vec3::UnitX()) *
                           Eigen::AngleAxisd(noise.pitch_deg * core::kPi / 180.0, Vec3::UnitY()))
                              .toRotationMatrix();
  const Eigen::Isometry3d sensor_T_world = (world_T_base * setup.robot_T_sensor).inverse();
  std::vector<std::optional<Vec2>> pixels;
  for (const Beacon& b : map.beacons) {
    const Vec3 p = sensor_T_world * b.world_p;
    if (p.z() > 0.0 && std::atan2(p.head<2>().norm(), p.z()) <= setup.max_zenith) {
      pixels.push_back(setup.camera->Project(p));
    } else {
      pixels.emplace_back();
    }
  }
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Vec2> out;
  for (const auto& px : pixels) {
    if (!px) continue;
    if (noise.drop_share > 0.0 && uniform(*rng) < noise.drop_share) continue;
    Vec2 p = *px;
    if (noise.sigma_px > 0.0) p += noise.sigma_px * Vec2(gauss(*rng), gauss(*rng));
    out.push_back(p);
  }
  const auto centre = *setup.camera->Project(Vec3::UnitZ());
  const double zenith = noise.max_zenith_deg * core::kPi / 180.0;
  const double radius = (*setup.camera->Project(Vec3(std::sin(zenith), 0, std::cos(zenith))) - centre).norm();
  for (int k = 0; k < noise.clutter; ++k) {
    const double r = radius * std::sqrt(uniform(*rng)), a = 2.0 * core::kPi * uniform(*rng);
    out.push_back(centre + r * Vec2(std::cos(a), std::sin(a)));
  }
  if (rng) std::shuffle(out.begin(), out.end(), *rng);
  return out;
}

}  // namespace omnisim::localization::testing
