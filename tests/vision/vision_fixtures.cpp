#include "vision_fixtures.h"

#include <cmath>

#include "omnisim/config/camera_file.h"
#include "omnisim/pipelines/world_maps.h"
#include "omnisim/scene/world_file.h"

namespace omnisim::vision::testing {

const optics::Camera& SunCamera() {
  static const optics::Camera camera =
      config::LoadCameraFile(OMNISIM_SOURCE_DIR "/cameras/sun2004_conical.yaml");
  return camera;
}

const localization::FieldMap& MslField() {
  static const std::string file = OMNISIM_SOURCE_DIR "/worlds/robocup_msl_2004.yaml";
  static const localization::FieldMap map =
      pipelines::FieldMapFromWorld(scene::LoadWorldFile(file), file);
  return map;
}

SyntheticFrame Frame(const localization::Pose2& pose, std::optional<localization::Vec2> ball,
                     const std::vector<SyntheticRobot>& robots, double noise_sigma,
                     std::uint64_t seed) {
  SyntheticFieldOptions options;
  options.sensor_height = kSensorHeight;
  options.noise_sigma = noise_sigma;
  options.blur_sigma = noise_sigma > 0.0 ? 0.5 : 0.0;
  options.seed = seed;
  return SyntheticField(MslField(), SunCamera(), options).Render(pose, ball, robots);
}

const ColourThresholds& LearnedThresholds() {
  static const ColourThresholds thresholds = [] {
    std::vector<LabelledImage> images;
    const localization::Pose2 poses[] = {{-2.0, 0.5, 0.3}, {3.0, -2.0, 2.0}, {0.5, 2.5, -1.2}};
    std::uint64_t seed = 100;
    for (const auto& pose : poses) {
      SyntheticRobot cyan{"cyan_2", {pose.x + 1.2, pose.y - 0.8, 0.4}};
      SyntheticRobot magenta{"magenta_1", {pose.x - 1.0, pose.y + 1.0, 1.0}};
      magenta.marker_rgb = {0.85f, 0.05f, 0.65f};
      const auto frame = Frame(pose, localization::Vec2(pose.x + 1.0, pose.y + 0.3),
                               {cyan, magenta}, 2.0, seed++);
      images.push_back({frame.bgr, frame.ids, frame.legend});
    }
    return LearnColourThresholds(images, MslLearningOptions());
  }();
  return thresholds;
}

const Sun2004Perception& SunPerception() {
  static const Sun2004Perception perception =
      MakeSun2004Perception(SunCamera(), kSensorHeight, kBallRadius, LearnedThresholds());
  return perception;
}

double BearingFrom(const localization::Pose2& pose, const localization::Vec2& p_world) {
  const localization::Vec2 d = p_world - pose.translation();
  return localization::WrapAngle(std::atan2(d.y(), d.x()) - pose.yaw);
}

}  // namespace omnisim::vision::testing
