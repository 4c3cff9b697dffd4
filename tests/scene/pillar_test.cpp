// The support pillar (scene/pillar.h): the sector it hides from a viewpoint against rays cast
// at the rod on the CPU, its rules, the MSL robot part it becomes and the shipped vertical
// stereo scene's pillar.
#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/core/pose2.h"
#include "omnisim/scene/pillar.h"
#include "omnisim/scene/robot.h"
#include "omnisim/scene/scene_file.h"
#include "scene_test_util.h"

namespace omnisim::scene {
namespace {

PillarParams StereoPillar() {
  PillarParams p;
  p.offset = Eigen::Vector2d(-0.06, 0.0);
  p.radius = 0.012;
  p.from_z = 0.423;
  p.to_z = 0.60;
  return p;
}

// Whether the ray from `origin` at (azimuth, elevation) hits the solid rod: the part of the ray
// within the rod's circle seen from above and the part between its bottom and top overlap.
bool HitsRod(const PillarParams& p, const Eigen::Vector3d& origin, double azimuth, double elevation) {
  const double h = std::cos(elevation), v = std::sin(elevation);
  const Eigen::Vector2d q = origin.head<2>() - p.offset, u(std::cos(azimuth), std::sin(azimuth));
  // |q + s u|^2 <= r^2 for the horizontal run s = t h.
  const double b = q.dot(u), c = q.squaredNorm() - p.radius * p.radius, disc = b * b - c;
  if (disc < 0.0) return false;
  double t0 = (-b - std::sqrt(disc)) / h, t1 = (-b + std::sqrt(disc)) / h;
  t0 = std::max(t0, 0.0);
  if (std::abs(v) > 1e-12) {
    double z0 = (p.from_z - origin.z()) / v, z1 = (p.to_z - origin.z()) / v;
    if (z0 > z1) std::swap(z0, z1);
    t0 = std::max(t0, z0);
    t1 = std::min(t1, z1);
  } else if (origin.z() < p.from_z || origin.z() > p.to_z) {
    return false;
  }
  return t0 <= t1;
}

TEST(PillarBlockedSector, TheVerticalStereoPillarSeenFromTheLowerViewpoint) {
  const std::optional<BlockedSector> s = PillarBlockedSector(StereoPillar(), Eigen::Vector3d(0, 0, 0.40));
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->azimuth, core::kPi, 1e-12);
  EXPECT_NEAR(s->half_width, std::asin(0.2), 1e-12);
  EXPECT_NEAR(s->distance, 0.06, 1e-12);
  // The bottom edge (0.023 m above the viewpoint) is lowest at the far side of the rod, the top
  // (0.20 m above) highest at its near side.
  EXPECT_NEAR(s->elevation_min, std::atan2(0.023, 0.072), 1e-12);
  EXPECT_NEAR(s->elevation_max, std::atan2(0.20, 0.048), 1e-12);
}

// For several viewpoints (below, beside, above the rod): every ray that hits the rod lies in the
// sector, and the hits reach its azimuth edges and both elevation bounds.
TEST(PillarBlockedSector, HoldsEveryRayThatHitsTheRodAndIsTight) {
  const PillarParams p = StereoPillar();
  for (const Eigen::Vector3d& viewpoint : {Eigen::Vector3d(0, 0, 0.40), Eigen::Vector3d(0, 0, 0.70),
                                           Eigen::Vector3d(0.05, 0.08, 0.5), Eigen::Vector3d(0.1, -0.1, 0.1)}) {
    SCOPED_TRACE(viewpoint.transpose());
    const std::optional<BlockedSector> s = PillarBlockedSector(p, viewpoint);
    ASSERT_TRUE(s.has_value());
    double widest = 0.0, lowest = 10.0, highest = -10.0;
    int hits = 0;
    const int n = 1200;
    for (int i = 0; i < n; ++i) {
      // Azimuths across twice the sector, elevations over (-90, 90) deg.
      const double da = (2.0 * i / (n - 1) - 1.0) * 2.0 * s->half_width;
      for (int j = 1; j < n; ++j) {
        const double elevation = (static_cast<double>(j) / n - 0.5) * core::kPi;
        if (!HitsRod(p, viewpoint, s->azimuth + da, elevation)) continue;
        ++hits;
        EXPECT_LE(std::abs(da), s->half_width + 1e-12);
        EXPECT_GE(elevation, s->elevation_min - 1e-12);
        EXPECT_LE(elevation, s->elevation_max + 1e-12);
        widest = std::max(widest, std::abs(da));
        lowest = std::min(lowest, elevation);
        highest = std::max(highest, elevation);
      }
    }
    EXPECT_GT(hits, 100);
    const double step = 4.0 * s->half_width / (n - 1) + core::kPi / n;  // the sampling
    EXPECT_GT(widest, s->half_width - step);
    EXPECT_LT(lowest, s->elevation_min + step);
    EXPECT_GT(highest, s->elevation_max - step);
  }
}

TEST(PillarBlockedSector, NoSectorFromInsideTheRod) {
  PillarParams p = StereoPillar();
  EXPECT_FALSE(PillarBlockedSector(p, Eigen::Vector3d(-0.055, 0.005, 0.4)).has_value());
  EXPECT_FALSE(PillarBlockedSector(p, Eigen::Vector3d(-0.06, 0.0, 0.4)).has_value());
  EXPECT_TRUE(PillarBlockedSector(p, Eigen::Vector3d(-0.06, 0.013, 0.4)).has_value());
}

TEST(PillarParams, RulesNameTheirKeys) {
  const auto key = [](const PillarParams& p) {
    const std::optional<core::ParamError> e = PillarParams::Validate(p, 0.40, 0.40);
    return e ? e->key : std::string();
  };
  EXPECT_EQ(key(StereoPillar()), "");
  PillarParams p = StereoPillar();
  p.radius = 0.0;
  EXPECT_EQ(key(p), "radius");
  p = StereoPillar();
  p.to_z = p.from_z;
  EXPECT_EQ(key(p), "to_z");
  p = StereoPillar();
  p.from_z = -0.1;
  EXPECT_EQ(key(p), "from_z");
  p = StereoPillar();
  p.offset = Eigen::Vector2d(0.0, -0.19);  // 0.19 + 0.012 > 0.20: out of the footprint
  EXPECT_EQ(key(p), "offset");
  p.offset = Eigen::Vector2d(0.01, 0.0);  // the axis inside the rod
  EXPECT_EQ(key(p), "offset");
  // An MSL robot checks its pillar against its footprint, under "pillar.".
  MslRobotParams robot;
  robot.footprint_x = robot.footprint_y = 0.40;
  robot.pillar = p;
  const std::optional<optics::ParamError> e = MslRobotParams::Validate(robot);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->key, "pillar.offset");
}

TEST(PillarParams, AnMslRobotGetsTheRodAsAPartItsOwnCamerasSee) {
  MslRobotParams robot;
  robot.name = "stereo";
  const Body without = MakeMslRobot(robot);
  robot.pillar = StereoPillar();
  const Body with = MakeMslRobot(robot);
  ASSERT_EQ(with.parts.size(), without.parts.size() + 1);
  const Primitive& rod = with.parts.back();
  EXPECT_EQ(rod.name, "stereo");
  EXPECT_EQ(rod.shape, Shape::kCylinder);
  EXPECT_TRUE(rod.self_view);
  EXPECT_TRUE(testing::Contains(rod, Eigen::Vector3d(-0.06, 0.0, 0.43)));
  EXPECT_TRUE(testing::Contains(rod, Eigen::Vector3d(-0.06 + 0.0119, 0.0, 0.599)));
  EXPECT_FALSE(testing::Contains(rod, Eigen::Vector3d(-0.06, 0.0, 0.42)));
  EXPECT_FALSE(testing::Contains(rod, Eigen::Vector3d(-0.06, 0.0121, 0.5)));
}

TEST(ShippedScenes, TheVerticalStereoRobotHasItsSupportPillar) {
  const Scene scene = LoadSceneFile((testing::SourceDir() / "scenes" / "vertical_stereo.yaml").string());
  const Body* robot = nullptr;
  for (const Body& b : scene.bodies) {
    if (b.name == "stereo_robot") robot = &b;
  }
  ASSERT_NE(robot, nullptr);
  int rods = 0;
  for (const Primitive& p : robot->parts) {
    if (p.shape != Shape::kCylinder || std::abs(p.world_T_body.translation().x() + 0.06) > 1e-12) continue;
    ++rods;
    EXPECT_NEAR(p.size.x(), 0.012, 1e-12);
    EXPECT_NEAR(p.world_T_body.translation().z() - 0.5 * p.size.z(), 0.423, 1e-12);
    EXPECT_NEAR(p.world_T_body.translation().z() + 0.5 * p.size.z(), 0.60, 1e-12);
  }
  EXPECT_EQ(rods, 1);
}

}  // namespace
}  // namespace omnisim::scene
