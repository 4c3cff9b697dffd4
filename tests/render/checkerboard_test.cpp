// The `checkerboard:` element (scene/checkerboard.h) rendered and found by OpenCV: a scene
// file places the board, the renderer draws it through a camera, cv::findChessboardCorners
// finds every inner corner, and each lies where the camera model projects it.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_runner.h"
#include "omnisim/render/renderer.h"
#include "omnisim/scene/checkerboard.h"
#include "omnisim/scene/pose.h"
#include "omnisim/scene/scene_file.h"

namespace omnisim::render {
namespace {

// RFC Stuttgart's front camera 1 m up looking along +x at a 9 x 7 board of 35 mm squares 1 m
// ahead, its face turned towards the camera (rpy [0, -90, 0]: the board's z is the world's -x).
const char* const kScene = R"(world: empty
props:
  - checkerboard: {name: board, squares: [9, 7], square_m: 0.035, position: [1.0, -0.105, 0.86], rpy_deg: [0, -90, 0]}
cameras:
  - name: front
    file: cameras/stuttgart_front.yaml
    pose: {position: [0, 0, 1.0], rpy_deg: [-90, 0, -90]}
)";

TEST(Checkerboard, ASceneFilesBoardIsFoundByOpenCvWhereTheModelProjectsItsCorners) {
  const std::string file = omnisim::testing::WriteTempFile("checkerboard_scene.yaml", kScene);
  const scene::Scene s = scene::LoadSceneFile(file);
  Renderer renderer(s);
  RenderOutputs out;
  renderer.Render(0, {}, &out);
  cv::Mat grey;
  cv::cvtColor(out.colour, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> found;
  ASSERT_TRUE(cv::findChessboardCorners(grey, cv::Size(8, 6), found));
  cv::cornerSubPix(grey, found, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  ASSERT_EQ(found.size(), 48u);
  scene::Checkerboard board;
  const Eigen::Isometry3d world_T_board = scene::PoseFromRpyDeg({1.0, -0.105, 0.86}, {0, -90, 0});
  const Eigen::Isometry3d sensor_T_world = s.cameras[0].parent_T_sensor.inverse();
  std::vector<Eigen::Vector2d> projected;
  for (const Eigen::Vector3d& c : board.Corners()) {
    const auto px = s.cameras[0].camera.Project(sensor_T_world * (world_T_board * c));
    ASSERT_TRUE(px);
    projected.push_back(*px);
  }
  double worst = 0.0;
  for (const cv::Point2f& f : found) {
    double nearest = 1e9;
    for (const Eigen::Vector2d& p : projected) nearest = std::min(nearest, std::hypot(f.x - p.x(), f.y - p.y()));
    worst = std::max(worst, nearest);
  }
  EXPECT_LT(worst, 0.5);
  // The board is scenery: nothing of it collides.
  for (const scene::Primitive& p : s.world.primitives) EXPECT_FALSE(p.collides) << p.name;
}

}  // namespace
}  // namespace omnisim::render
