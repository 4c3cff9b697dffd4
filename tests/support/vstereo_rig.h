// The vertical stereo pair of scenes/vertical_stereo.yaml as a rig that moves the ball: shared by
// tests/vision/vstereo_detector_test.cpp and the Table 1 sweep, build/omnisim-vstereo-sweep
// (bench/vstereo_sweep.cpp). The scene's ball and its stand become one body, `obstacle`, moved by
// its translation from where the scene file puts it, and a second ball, `second_ball`, is parked
// out of sight. Header-only: it needs the scene and vision libraries, not GoogleTest.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "omnisim/core/pose2.h"
#include "omnisim/scene/scene_file.h"
#include "omnisim/vision/colour.h"

namespace omnisim::testing {

struct VStereoRigOptions {
  double noise_sigma = 2.5;  // both cameras' sensor noise (grey levels), as the vstereo scenarios
  double blur_sigma = 0.5;   // and their blur (px)
  bool stand = true;         // the ball on its stand (false: the ball alone)
  bool specular = true;      // false: the ball and stand matte (no highlight)
};

struct VStereoRig {
  scene::Scene scene;
  vision::ColourThresholds colours;
  std::size_t robot = 0, obstacle = 0, second = 0;
  Eigen::Vector3d ball_in_file = Eigen::Vector3d::Zero();  // world: the ball's centre in the scene file

  explicit VStereoRig(const std::string& source_dir, const VStereoRigOptions& o = {})
      : scene(scene::LoadSceneFile(source_dir + "/scenes/vertical_stereo.yaml")),
        colours(vision::ReadColourThresholds(source_dir + "/colours/vstereo.yaml")) {
    for (auto& c : scene.cameras) {
      c.sensor.noise_sigma = o.noise_sigma;
      c.sensor.blur_sigma = o.blur_sigma;
    }
    scene::Body body{"obstacle", {}, Eigen::Isometry3d::Identity()};
    std::vector<scene::Primitive> kept;
    scene::Primitive ball_part;
    for (const scene::Primitive& p : scene.world.primitives) {
      if (p.name == "obstacle_stand" && !o.stand) continue;
      if (p.name == "obstacle_ball" || p.name == "obstacle_stand") {
        body.parts.push_back(p);
        if (!o.specular) body.parts.back().material.specular = 0.0f;
        if (p.name == "obstacle_ball") {
          ball_in_file = p.world_T_body.translation();
          ball_part = p;
        }
      } else {
        kept.push_back(p);
      }
    }
    scene.world.primitives = kept;
    scene.bodies.push_back(body);
    ball_part.name = "second_ball";
    ball_part.world_T_body = Eigen::Isometry3d::Identity();
    scene.bodies.push_back(scene::Body{"second_ball", {ball_part}, Eigen::Isometry3d::Identity()});
    for (std::size_t k = 0; k < scene.bodies.size(); ++k) {
      if (scene.bodies[k].name == scene.cameras.front().mounted_on) robot = k;
      if (scene.bodies[k].name == "obstacle") obstacle = k;
      if (scene.bodies[k].name == "second_ball") second = k;
    }
  }

  // Poses with the robot at (x, y, yaw), the ball at `ball` and the second ball at `ball2`
  // (world centres; far below the floor: out of sight).
  std::vector<Eigen::Isometry3d> Poses(const core::Pose2& world_T_robot, const Eigen::Vector3d& ball,
                                       const Eigen::Vector3d& ball2 = Eigen::Vector3d(0, 0, -20)) const {
    std::vector<Eigen::Isometry3d> poses;
    for (const auto& b : scene.bodies) poses.push_back(b.world_T_body);
    Eigen::Isometry3d robot_pose = Eigen::Isometry3d::Identity();
    robot_pose.translation() = Eigen::Vector3d(world_T_robot.x, world_T_robot.y, 0.0);
    robot_pose.linear() = Eigen::AngleAxisd(world_T_robot.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    poses[robot] = robot_pose;
    poses[obstacle].translation() = ball - ball_in_file;
    poses[second].translation() = ball2;
    return poses;
  }
  Eigen::Isometry3d WorldTSensor(const std::vector<Eigen::Isometry3d>& poses, std::size_t camera) const {
    return poses[robot] * scene.cameras[camera].parent_T_sensor;
  }
  // A ball at horizontal distance L from the axis, Z above the lower viewpoint, azimuth a in
  // the robot frame.
  Eigen::Vector3d BallAt(const core::Pose2& world_T_robot, double l, double z, double azimuth) const {
    const double a = world_T_robot.yaw + azimuth;
    return {world_T_robot.x + l * std::cos(a), world_T_robot.y + l * std::sin(a),
            scene.cameras[0].parent_T_sensor.translation().z() + z};
  }
};

}  // namespace omnisim::testing
