// Renderer::SetCameraMount: a camera moved on its mount (a knocked mount) renders exactly as a
// scene built with that mount, without rebuilding the ray tables.
#include <gtest/gtest.h>

#include "omnisim/scene/pose.h"
#include "render_test_util.h"

namespace omnisim::render {
namespace {

using namespace testing;

// RFC Stuttgart's front camera 0.5 m up on a robot body at `robot`, looking along the robot's
// x (the scenarios' mount) at a box, a ball and a lamp on a grey floor.
scene::Scene FrontCameraScene(const Eigen::Isometry3d& body_T_sensor) {
  scene::Scene s;
  s.world.primitives.push_back(Box("floor", Vec3(0, 0, -0.05), Vec3(12, 12, 0.1), {0.4f, 0.4f, 0.4f}));
  s.world.primitives.push_back(Box("box", Vec3(3.0, 0.6, 0.2), Vec3(0.4, 0.4, 0.4), {0.7f, 0.7f, 0.7f}));
  s.world.primitives.push_back(Sphere("ball", Vec3(2.0, -0.3, 0.11), 0.11));
  s.world.primitives.push_back(Box("wall", Vec3(5.0, 0.0, 1.0), Vec3(0.1, 8.0, 2.0), {0.2f, 0.5f, 0.8f}));
  scene::Body robot;
  robot.name = "robot_1";
  robot.parts.push_back(Box("robot_1", Vec3(0, 0, 0.3), Vec3(0.4, 0.4, 0.6)));
  robot.world_T_body.translation() = Vec3(-0.5, 0.2, 0.0);
  s.bodies.push_back(robot);
  s.cameras.push_back({"front", "", CameraFromFile("stuttgart_front.yaml"), {}, "robot_1", body_T_sensor});
  return s;
}

TEST(CameraMount, AKnockedMountRendersAsTheSceneWithThatMount) {
  const Eigen::Isometry3d nominal = scene::PoseFromRpyDeg(Vec3(0.25, 0, 0.5), Vec3(-90, 0, -90));
  // 2 deg of roll, 1.5 of pitch and 3 of yaw about the robot's axes, around the camera.
  Eigen::Isometry3d knocked = nominal;
  knocked.linear() = scene::PoseFromRpyDeg(Vec3::Zero(), Vec3(2.0, 1.5, 3.0)).linear() * nominal.linear();

  Renderer moved(FrontCameraScene(nominal));
  RenderOutputs before, after, reference;
  moved.Render(0, {}, &before);
  moved.SetCameraMount(0, knocked);
  moved.Render(0, {}, &after);
  Renderer built(FrontCameraScene(knocked));
  built.Render(0, {}, &reference);

  EXPECT_TRUE(SameBytes(after.colour, reference.colour));
  EXPECT_TRUE(SameBytes(after.ids, reference.ids));
  EXPECT_TRUE(SameBytes(after.distance, reference.distance));
  // The knock moves the picture: a 3 deg yaw is about 26 px at f = 500 px.
  cv::Mat diff;
  cv::absdiff(before.ids, after.ids, diff);
  EXPECT_GT(cv::countNonZero(diff), 1000);
  // And back: the nominal mount renders the first image again.
  moved.SetCameraMount(0, nominal);
  RenderOutputs again;
  moved.Render(0, {}, &again);
  EXPECT_TRUE(SameBytes(before.colour, again.colour));
  EXPECT_THROW(moved.SetCameraMount(1, nominal), std::invalid_argument);
}

}  // namespace
}  // namespace omnisim::render
