// Map(P) (Algorithm 1): the beacon file, the free space, and the fast table projector held to
// the camera model's own Project.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "gamallo_fixtures.h"
#include "omnisim/core/math.h"
#include "omnisim/localization/gamallo_map.h"

namespace omnisim::localization {
namespace {

using testing::DomusBeacons;
using testing::DomusFreeSpace;
using testing::GamalloSetup;

TEST(GamalloBeacons, MapRules) {
  BeaconMap map = DomusBeacons();
  EXPECT_FALSE(map.Validate().has_value());
  map.beacons.push_back(map.beacons.front());
  const std::string last = "beacons[" + std::to_string(map.beacons.size() - 1) + "]";
  ASSERT_TRUE(map.Validate().has_value());
  EXPECT_EQ(map.Validate()->key, last + ".name");
  EXPECT_NE(map.Validate()->rule.find("given twice"), std::string::npos);
  map.beacons.pop_back();
  map.beacons.back().world_p.z() = std::nan("");
  ASSERT_TRUE(map.Validate().has_value());
  EXPECT_EQ(map.Validate()->key, "beacons[" + std::to_string(map.beacons.size() - 1) + "].world_p");
  EXPECT_NE(map.Validate()->rule.find("non-finite"), std::string::npos);
  ASSERT_TRUE(BeaconMap{}.Validate().has_value());
  EXPECT_EQ(BeaconMap{}.Validate()->key, "beacons");
  EXPECT_NE(BeaconMap{}.Validate()->rule.find("at least one"), std::string::npos);
}

TEST(GamalloFreeSpace, ObstaclesAndHallBounds) {
  const FreeSpace area = DomusFreeSpace();
  ASSERT_FALSE(area.Validate().has_value()) << area.Validate()->Message();
  EXPECT_TRUE(area.Contains(Vec2(5.0, -5.0)));
  EXPECT_FALSE(area.Contains(Vec2(13.8, -1.5)));   // a column
  EXPECT_FALSE(area.Contains(Vec2(10.0, -12.3)));  // an exhibit
  EXPECT_FALSE(area.Contains(Vec2(31.0, 0.0)));    // beyond the wall
  // 38.9 x 18.9 m, less three columns, the round exhibit, two boxes inside and the one at
  // y = -12.5 that the rectangle cuts to 1.5 m of its 1.6 m depth.
  const double expected = 38.9 * 18.9 - 3 * core::kPi * 0.55 * 0.55 - core::kPi * 0.7 * 0.7 - 1.6 * 2.6 -
                          3.6 * 1.5 - 2.1 * 2.1;
  EXPECT_NEAR(area.Area(), expected, 0.5);
  FreeSpace bad = area;
  bad.max.x() = bad.min.x();
  ASSERT_TRUE(bad.Validate().has_value());
  EXPECT_EQ(bad.Validate()->Message(), "min: must be < max");
  bad = area;
  bad.discs.at(1).radius = -0.5;
  ASSERT_TRUE(bad.Validate().has_value());
  EXPECT_EQ(bad.Validate()->key, "discs[1].radius");
  // Issue 19: a floor at 1e300 m reached the merit's float-to-int grid; the rectangle is
  // bounded to 10 km first.
  bad = area;
  bad.max.y() = 1e300;
  ASSERT_TRUE(bad.Validate().has_value());
  EXPECT_EQ(bad.Validate()->Message(), "max: must lie within +-10000 m");
  bad = area;
  bad.min.x() = -1e300;
  ASSERT_TRUE(bad.Validate().has_value());
  EXPECT_EQ(bad.Validate()->key, "min");
}

TEST(GamalloMapProjection, TableProjectorAgreesWithTheLensModel) {
  const BeaconMap map = DomusBeacons();
  CeilingCameraSetup setup = GamalloSetup(72.0);
  setup.robot_T_sensor.translation() = Vec3(0.05, -0.02, 1.8);  // off-centre and turned mount
  setup.robot_T_sensor.linear() = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  const CeilingProjector projector(setup);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(-8.0, 30.0), y(-13.0, 5.5), yaw(-core::kPi, core::kPi);
  int compared = 0;
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    const Pose2 pose{x(rng), y(rng), yaw(rng)};
    const auto reference = MapThroughModel(map, setup, pose);
    const auto fast = projector.Map(map, pose);
    std::size_t f = 0;
    for (std::size_t i = 0; i < reference.size(); ++i) {
      if (!reference[i]) continue;
      // Every beacon the model images within the limit is in the fast Map(P), at its pixel.
      ASSERT_LT(f, fast.size());
      // (A beacon exactly at the limit may fall either side; none of these poses does.)
      ASSERT_EQ(fast[f].beacon, static_cast<int>(i));
      worst = std::max(worst, (fast[f].pixel - *reference[i]).norm());
      ++f;
      ++compared;
    }
    EXPECT_EQ(f, fast.size());
  }
  EXPECT_GT(compared, 3000);
  EXPECT_LT(worst, 2e-3);  // px
}

TEST(GamalloMapProjection, LimitsAndRejectedSetups) {
  const BeaconMap map = DomusBeacons();
  const CeilingCameraSetup setup = GamalloSetup(40.0);
  const CeilingProjector projector(setup);
  // E3 straight above: at the image of the optical axis.
  const Pose2 under_e3{5.9, -2.04, 0.7};
  const auto px = projector.Project(map.beacons[2].world_p, setup.WorldTSensor(under_e3));
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR((*px - Vec2(319.5, 239.5)).norm(), 0.0, 1e-6);
  // A beacon below the lens, and one beyond the limit, are not in Map(P).
  EXPECT_FALSE(projector.Project(Vec3(6.0, -2.0, 1.0), setup.WorldTSensor(under_e3)).has_value());
  EXPECT_FALSE(projector.Project(Vec3(25.0, -2.0, 11.0), setup.WorldTSensor(under_e3)).has_value());

  CeilingCameraSetup tilted = setup;
  tilted.robot_T_sensor.linear() = Eigen::AngleAxisd(0.1, Vec3::UnitX()).toRotationMatrix();
  ASSERT_TRUE(tilted.Validate().has_value());
  EXPECT_EQ(tilted.Validate()->key, "robot_T_sensor");
  EXPECT_NE(tilted.Validate()->rule.find("straight up"), std::string::npos);
  EXPECT_THROW(CeilingProjector{tilted}, std::invalid_argument);
  CeilingCameraSetup wide = setup;
  wide.max_zenith = core::kPi / 2;
  ASSERT_TRUE(wide.Validate().has_value());
  EXPECT_EQ(wide.Validate()->key, "max_zenith");
  // A camera whose v axis is not a scaled copy of u (a skewed principal point swap) is not
  // radially symmetric about its axis.
  optics::FisheyeCamera::Params p = std::get<optics::FisheyeCamera>(setup.camera->model()).params();
  p.beta = 1.2;  // still symmetric in the table's sense: v = v0 + beta r sin(phi)
  CeilingCameraSetup stretched = setup;
  stretched.camera = std::make_shared<const optics::Camera>(optics::FisheyeCamera(p));
  EXPECT_NO_THROW(CeilingProjector{stretched});
  optics::PerspectiveCamera::Params q;
  q.image = {640, 480};
  q.pinhole = {300, 300, 319.5, 239.5};
  CeilingCameraSetup narrow = setup;
  narrow.camera = std::make_shared<const optics::Camera>(optics::PerspectiveCamera(q));
  narrow.max_zenith = 60.0 * core::kPi / 180.0;  // beyond what a 640 px pinhole images
  EXPECT_THROW(CeilingProjector{narrow}, std::invalid_argument);
}

}  // namespace
}  // namespace omnisim::localization
