// The goal's boxes (omnisim/scene/goal_geometry.h): the opening and the thicknesses they
// promise, and the `goal` world element built from exactly them.
#include <gtest/gtest.h>

#include "omnisim/scene/goal_geometry.h"
#include "omnisim/scene/world_file.h"
#include "scene_test_util.h"

namespace omnisim::scene {
namespace {

constexpr double kTol = 1e-12;

GoalGeometry Goal(double post_thickness, double wall_thickness) {
  GoalGeometry g;
  g.width = 2.0;
  g.height = 1.0;
  g.depth = 0.5;
  g.post_thickness = post_thickness;
  g.wall_thickness = wall_thickness;
  return g;
}

TEST(GoalBoxes, TheOpeningIsWidthByHeightAndTheBackWallDepthBehindTheGoalLine) {
  const GoalGeometry g = Goal(0.08, 0.03);
  const auto b = GoalBoxes(g);
  const GoalBox &left_post = b[0], &right_post = b[1], &crossbar = b[2], &back = b[3];
  const GoalBox &left_wall = b[4], &right_wall = b[5];
  // The posts' inner faces bound the opening, the crossbar's underside tops it.
  EXPECT_NEAR(left_post.lo.y(), 1.0, kTol);
  EXPECT_NEAR(right_post.hi.y(), -1.0, kTol);
  EXPECT_NEAR(crossbar.lo.z(), 1.0, kTol);
  EXPECT_NEAR(back.lo.x(), 0.5, kTol);
  // Square posts and a crossbar of post_thickness, centred on the goal line, on the floor.
  for (const GoalBox* p : {&left_post, &right_post}) {
    EXPECT_NEAR(p->hi.x() - p->lo.x(), 0.08, kTol);
    EXPECT_NEAR(p->hi.y() - p->lo.y(), 0.08, kTol);
    EXPECT_NEAR(p->lo.x() + p->hi.x(), 0.0, kTol);
    EXPECT_NEAR(p->lo.z(), 0.0, kTol);
    EXPECT_NEAR(p->hi.z(), 1.0, kTol);
  }
  EXPECT_NEAR(crossbar.hi.z() - crossbar.lo.z(), 0.08, kTol);
  EXPECT_NEAR(crossbar.lo.y(), right_post.lo.y(), kTol);  // over both posts
  EXPECT_NEAR(crossbar.hi.y(), left_post.hi.y(), kTol);
  // Walls of wall_thickness: the back wall across the full width, the side walls from the
  // posts' back faces to the back wall, outside the opening.
  EXPECT_NEAR(back.hi.x() - back.lo.x(), 0.03, kTol);
  EXPECT_NEAR(back.lo.y(), -1.03, kTol);
  EXPECT_NEAR(back.hi.y(), 1.03, kTol);
  EXPECT_NEAR(left_wall.lo.y(), 1.0, kTol);
  EXPECT_NEAR(left_wall.hi.y(), 1.03, kTol);
  EXPECT_NEAR(right_wall.lo.y(), -1.03, kTol);
  EXPECT_NEAR(right_wall.hi.y(), -1.0, kTol);
  for (const GoalBox* w : {&left_wall, &right_wall}) {
    EXPECT_NEAR(w->lo.x(), 0.04, kTol);
    EXPECT_NEAR(w->hi.x(), 0.5, kTol);
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(b[i].frame, i < 3) << i;
    EXPECT_TRUE((b[i].hi.array() > b[i].lo.array()).all()) << i;
  }
}

TEST(GoalBoxes, TheDefaultThicknessesAreTheMslGoals) {
  const GoalGeometry g;
  EXPECT_EQ(g.post_thickness, 0.10);
  EXPECT_EQ(g.wall_thickness, 0.02);
}

// The world element places exactly GoalBoxes: at `position`, turned by yaw_deg, in
// frame_colour and colour.
TEST(GoalBoxes, TheGoalElementIsBuiltFromThem) {
  const std::string path = testing::WriteTemp(
      "goal_geometry/goal.yaml",
      "name: w\nobjects:\n  - goal: {name: g, position: [-6, 1], yaw_deg: 180, width: 2, height: 1,\n"
      "           depth: 0.5, colour: blue, frame_colour: red, post_thickness: 0.08,\n"
      "           wall_thickness: 0.03}\n");
  const World world = LoadWorldFile(path);
  const std::vector<const Primitive*> parts = testing::Named(world, "g");
  const auto boxes = GoalBoxes(Goal(0.08, 0.03));
  ASSERT_EQ(parts.size(), boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    SCOPED_TRACE(i);
    const Primitive& p = *parts[i];
    EXPECT_EQ(p.shape, Shape::kBox);
    EXPECT_TRUE(p.size.isApprox(boxes[i].hi - boxes[i].lo, kTol));
    // Goal frame x points to -x in the world, y to -y.
    const Eigen::Vector3d centre = 0.5 * (boxes[i].lo + boxes[i].hi);
    EXPECT_TRUE(p.world_T_body.translation().isApprox(
        Eigen::Vector3d(-6.0 - centre.x(), 1.0 - centre.y(), centre.z()), kTol));
    EXPECT_EQ(p.material.colour, world.palette.at(boxes[i].frame ? "red" : "blue"));
  }
}

}  // namespace
}  // namespace omnisim::scene
