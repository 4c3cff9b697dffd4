// The vertical stereo rig's support pillar (scene/pillar.h) in the lower camera's image: the
// shipped scene rendered with and without it, pixel by pixel against the sector that
// scene::PillarBlockedSector predicts.
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "omnisim/core/pose2.h"
#include "omnisim/scene/pillar.h"
#include "omnisim/scene/scene_file.h"
#include "render_test_util.h"

namespace omnisim::render {
namespace {

using namespace testing;

bool IsRod(const scene::Primitive& p) {
  return p.shape == scene::Shape::kCylinder && p.world_T_body.translation().head<2>().norm() > 0.03;
}

TEST(Pillar, HidesThePredictedSectorOfTheLowerCameraAndNothingElse) {
  const scene::Scene with = scene::LoadSceneFile(std::string(OMNISIM_SOURCE_DIR) + "/scenes/vertical_stereo.yaml");
  scene::Scene without = with;
  std::size_t robot = with.bodies.size();
  for (std::size_t b = 0; b < with.bodies.size(); ++b) {
    if (with.bodies[b].name == "stereo_robot") robot = b;
  }
  ASSERT_LT(robot, with.bodies.size());
  // The rod as the scene built it: the robot's one cylinder off its axis.
  std::optional<scene::PillarParams> pillar;
  std::vector<scene::Primitive>& parts = without.bodies[robot].parts;
  for (auto it = parts.begin(); it != parts.end();) {
    if (!IsRod(*it)) {
      ++it;
      continue;
    }
    ASSERT_FALSE(pillar.has_value());
    pillar = scene::PillarParams{};
    pillar->offset = it->world_T_body.translation().head<2>();
    pillar->radius = it->size.x();
    pillar->from_z = it->world_T_body.translation().z() - 0.5 * it->size.z();
    pillar->to_z = it->world_T_body.translation().z() + 0.5 * it->size.z();
    it = parts.erase(it);
  }
  ASSERT_TRUE(pillar.has_value());
  std::size_t lower = with.cameras.size();
  for (std::size_t c = 0; c < with.cameras.size(); ++c) {
    if (with.cameras[c].name == "lower") lower = c;
  }
  ASSERT_LT(lower, with.cameras.size());
  const scene::SceneCamera& camera = with.cameras[lower];
  // The camera is upright on the robot, which stands unturned: sensor, body and world axes agree.
  ASSERT_NEAR((camera.parent_T_sensor.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  ASSERT_NEAR((with.bodies[robot].world_T_body.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  const std::optional<scene::BlockedSector> sector = scene::PillarBlockedSector(*pillar, camera.parent_T_sensor.translation());
  ASSERT_TRUE(sector.has_value());

  OutputSelection ids_only;
  ids_only.colour = ids_only.distance = false;
  RenderOutputs a, b;
  Renderer(with).Render(lower, {}, &a, ids_only);
  Renderer no_rod(without);
  no_rod.Render(lower, {}, &b, ids_only);
  const std::uint16_t robot_id = no_rod.legend().Id("stereo_robot");
  ASSERT_NE(robot_id, IdLegend::kNone);

  const double bottom_near = std::atan2(pillar->from_z - camera.parent_T_sensor.translation().z(),
                                        sector->distance - pillar->radius);
  const double margin = 1.5 * core::kDegToRad;  // about a pixel and a half
  int inside = 0, outside = 0, changed = 0;
  for (int v = 0; v < a.ids.rows; ++v) {
    for (int u = 0; u < a.ids.cols; ++u) {
      const auto ray = camera.camera.Unproject(Vec2(u, v));
      if (!ray) continue;
      const Vec3& d = ray->direction;
      const double off = std::abs(core::WrapAngle(std::atan2(d.y(), d.x()) - sector->azimuth));
      const double elevation = std::atan2(d.z(), d.head<2>().norm());
      const std::uint16_t id_with = a.ids.at<std::uint16_t>(v, u), id_without = b.ids.at<std::uint16_t>(v, u);
      if (off < 0.6 * sector->half_width && elevation > bottom_near + margin && elevation < sector->elevation_max) {
        // Well inside the sector: the rod, which is not there without it.
        ++inside;
        EXPECT_EQ(id_with, robot_id) << u << ", " << v;
        EXPECT_NE(id_without, robot_id) << u << ", " << v;
      }
      if (off > sector->half_width + margin || elevation < sector->elevation_min - margin) {
        // Outside it: the same image.
        ++outside;
        EXPECT_EQ(id_with, id_without) << u << ", " << v;
      }
      if (id_with != id_without) {
        ++changed;
        EXPECT_EQ(id_with, robot_id) << u << ", " << v;
      }
    }
  }
  EXPECT_GT(inside, 30);
  EXPECT_GT(outside, 20000);
  EXPECT_GT(changed, inside);
}

}  // namespace
}  // namespace omnisim::render
