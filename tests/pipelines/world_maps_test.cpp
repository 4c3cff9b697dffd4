// The a-priori maps from the loaded world: the MSL field map, the museum's beacon map, and the
// rules that point at the world file's line.
#include <string>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "gamallo_table_one.h"
#include "omnisim/config/input_error.h"
#include "omnisim/pipelines/world_maps.h"
#include "omnisim/scene/robot.h"
#include "omnisim/scene/world_file.h"
#include "omnisim/sim/ball.h"
#include "pipeline_test_util.h"

namespace omnisim::pipelines {
namespace {

using localization::GoalColour;
using localization::Vec2;
using testing::Source;

TEST(FieldMapFromWorld, TheMslWorld) {
  const std::string file = Source("worlds/robocup_msl_2004.yaml");
  const localization::FieldMap map = FieldMapFromWorld(scene::LoadWorldFile(file), file);
  const auto* yellow = map.Goal(GoalColour::kYellow);
  const auto* blue = map.Goal(GoalColour::kBlue);
  ASSERT_TRUE(yellow && blue);
  EXPECT_NEAR((yellow->mouth_centre - Vec2(6.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((yellow->into - Vec2(1.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((blue->into - Vec2(-1.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((yellow->LeftPost() - Vec2(6.0, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((blue->LeftPost() - Vec2(-6.0, -1.0)).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(yellow->width, 2.0);
  EXPECT_DOUBLE_EQ(yellow->height, 1.0);
  EXPECT_DOUBLE_EQ(yellow->depth, 0.5);
  ASSERT_EQ(map.posts.size(), 4u);
  EXPECT_EQ(map.posts[0].name, "post_1");
  EXPECT_EQ(map.posts[0].side, GoalColour::kYellow);
  EXPECT_EQ(map.posts[1].side, GoalColour::kBlue);
  EXPECT_NEAR((map.posts[2].position - Vec2(-6.5, -4.5)).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(map.posts[3].radius, 0.1);
  EXPECT_NEAR(map.upper_corner().x(), 6.5, 1e-9);  // the goals' back walls and the posts
  EXPECT_NEAR(map.upper_corner().y(), 4.5, 1e-9);
}

// The world file `text`, loaded, then its field map; the InputError's text, or "" when none.
std::string FieldMapError(const std::string& text) {
  const std::string file = omnisim::testing::WriteTempFile("field_map_world.yaml", text);
  try {
    FieldMapFromWorld(scene::LoadWorldFile(file), file);
  } catch (const config::InputError& e) {
    EXPECT_EQ(e.file(), file);
    return std::string(e.what()).substr(file.size());
  }
  return "";
}

TEST(FieldMapFromWorld, RulesNameTheWorldFilesLineAndKey) {
  const std::string yellow =
      "  - goal: {name: goal_yellow, position: [6, 0], width: 2, height: 1, depth: 0.5, colour: yellow}\n";
  const std::string blue =
      "  - goal: {name: goal_blue, position: [-6, 0], yaw_deg: 180, width: 2, height: 1, depth: 0.5, colour: blue}\n";
  EXPECT_EQ(FieldMapError("name: w\nobjects:\n" + yellow + blue), "");
  EXPECT_NE(FieldMapError("name: w\nobjects:\n" + yellow).find(":3: objects: a field map for localization"),
            std::string::npos);
  EXPECT_EQ(FieldMapError("name: w\nobjects:\n" + yellow +
                          "  - goal: {name: goal_red, position: [-6, 0], width: 2, height: 1, depth: 0.5, colour: red}\n"),
            ":4: objects[1].goal.name: a goal must be named goal_yellow or goal_blue for localization");
  EXPECT_EQ(FieldMapError("name: w\nobjects:\n" + yellow + blue +
                          "  - corner_post: {name: post_1, position: [6.5, 4.5], radius: 0.1, height: 1.0, "
                          "bands: [red]}\n"),
            ":5: objects[2].corner_post.bands: the bottom band must be goal_yellow, yellow, goal_blue or blue");
  // A map rule about one landmark (FieldMap::Validate's "posts[1].name") at that element's key.
  const std::string post =
      "  - corner_post: {name: post_1, position: [6.5, 4.5], radius: 0.1, height: 1.0, bands: [yellow, blue, yellow]}\n";
  EXPECT_EQ(FieldMapError("name: w\nobjects:\n" + yellow + blue + post + post),
            ":6: objects[3].corner_post.name: a field map for localization: landmark name given twice: post_1");
}

TEST(BeaconMapFromWorld, TheMuseumsLightsAreTableOneInOrder) {
  const std::string file = Source("worlds/museum_domus.yaml");
  const localization::BeaconMap map = BeaconMapFromWorld(scene::LoadWorldFile(file), file);
  const auto& table = omnisim::testing::GamalloTableOne();
  ASSERT_EQ(map.beacons.size(), table.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(map.beacons[i].name, table[i].label);
    EXPECT_EQ(map.beacons[i].world_p, Eigen::Vector3d(table[i].x, table[i].y, table[i].z));  // exactly
  }
}

TEST(BallRadius, TheWorldsDefaultBallIsThePhysicsBall) {
  // scene's default for a world file's `ball:` and sim's ball model: one FIFA size-5 ball.
  EXPECT_EQ(scene::kMslBallRadius, sim::kFifaSize5Radius);
  const scene::World world = scene::LoadWorldFile(Source("worlds/robocup_msl_2004.yaml"));
  ASSERT_EQ(world.bodies.size(), 1u);
  EXPECT_EQ(world.bodies.front().parts.front().size.x(), sim::kFifaSize5Radius);
}

}  // namespace
}  // namespace omnisim::pipelines
