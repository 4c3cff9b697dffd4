// Synthetic omnidirectional frames of a RoboCup field, drawn through a camera model by casting
// every pixel's ray (Unproject) into a handful of analytic shapes: the carpet with its outline,
// goals (the world's goal element, scene/goal_geometry.h: coloured back and side walls, white
// posts and crossbar), banded corner posts, the ball, black robots with a marker band, the
// hall's walls and ceiling. Each pixel also gets the object id a renderer's id image would give
// it, so the frames serve as labelled training images. For tests, benchmarks and documentation
// pictures, not a renderer (render/ is); lighting is one directional light and an ambient
// term, colours are converted to sRGB.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "omnisim/localization/field_map.h"
#include "omnisim/localization/pose.h"
#include "omnisim/optics/camera.h"
#include "omnisim/scene/robot.h"

namespace omnisim::vision {

struct SyntheticRobot {
  std::string name = "robot";          // object name in the id image
  localization::Pose2 world_T_robot;
  double half_size = 0.225;            // m: half the square footprint
  double height = 0.5;                 // m
  cv::Vec3f marker_rgb{0.0f, 0.75f, 0.85f};  // linear RGB of the team band (cyan)
};

struct SyntheticFieldOptions {
  double sensor_height = 0.60;   // m: the sensor origin (the cone's apex) above the floor
  cv::Vec2d field_half_size{6.0, 4.0};  // m: the outline's half length and half width
  double line_width = 0.05;      // m
  double ball_radius = scene::kMslBallRadius;  // m
  int supersampling = 2;         // s x s rays per pixel, averaged (antialiasing)
  double noise_sigma = 0.0;      // grey levels of Gaussian noise
  double blur_sigma = 0.0;       // px of Gaussian blur
  std::uint64_t seed = 1;        // for the noise
  // Linear RGB colours (the palette of worlds/robocup_msl_2004.yaml).
  cv::Vec3f carpet{0.10f, 0.42f, 0.12f}, goal_yellow{0.95f, 0.80f, 0.05f},
      goal_blue{0.05f, 0.20f, 0.75f}, ball{1.0f, 0.45f, 0.05f}, white{0.95f, 0.95f, 0.95f},
      robot{0.04f, 0.04f, 0.04f}, hall_floor{0.36f, 0.34f, 0.32f}, hall_wall{0.72f, 0.72f, 0.68f},
      ceiling{0.30f, 0.30f, 0.32f};
};

struct SyntheticFrame {
  cv::Mat bgr;  // CV_8UC3, sRGB
  cv::Mat ids;  // CV_16UC1, 0 where the camera has no ray
  std::map<std::uint16_t, std::string> legend;
};

class SyntheticField {
 public:
  SyntheticField(const localization::FieldMap& map, const optics::Camera& camera,
                 SyntheticFieldOptions options = {});

  // The frame of the camera on a robot at world_T_robot (sensor axes = robot axes), the ball
  // at `ball_world` (none: no ball) and other robots.
  SyntheticFrame Render(const localization::Pose2& world_T_robot,
                        const std::optional<localization::Vec2>& ball_world,
                        const std::vector<SyntheticRobot>& robots = {}) const;

  const optics::Camera& camera() const { return camera_; }

 private:
  struct Ray {
    cv::Vec3d origin, direction;  // sensor frame
    bool valid = false;
  };
  localization::FieldMap map_;
  optics::Camera camera_;
  SyntheticFieldOptions options_;
  std::vector<Ray> rays_;  // per pixel and sub-sample
};

}  // namespace omnisim::vision
