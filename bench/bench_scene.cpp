#include "bench_scene.h"

#include <cmath>
#include <exception>
#include <map>

#include "omnisim/config/camera_file.h"
#include "omnisim/scene/pose.h"
#include "omnisim/scene/scene_file.h"

namespace omnisim::bench {

std::string Source(const std::string& path) { return std::string(OMNISIM_SOURCE_DIR) + "/" + path; }

optics::Camera Scaled(const optics::Camera& camera, double factor) {
  const auto scale_image = [factor](optics::ImageSize s) {
    return optics::ImageSize{static_cast<int>(std::lround(s.width * factor)),
                             static_cast<int>(std::lround(s.height * factor))};
  };
  const auto scale_pinhole = [factor](optics::Pinhole k) {
    return optics::Pinhole{k.fx * factor, k.fy * factor, (k.cx + 0.5) * factor - 0.5,
                           (k.cy + 0.5) * factor - 0.5};
  };
  if (const auto* h = std::get_if<optics::HyperbolicCamera>(&camera.model())) {
    auto p = h->params();
    p.image = scale_image(p.image);
    p.pinhole = scale_pinhole(p.pinhole);
    return optics::Camera(optics::HyperbolicCamera(p));
  }
  if (const auto* c = std::get_if<optics::ConicalCamera>(&camera.model())) {
    auto p = c->params();
    p.image = scale_image(p.image);
    p.pinhole = scale_pinhole(p.pinhole);
    return optics::Camera(optics::ConicalCamera(p));
  }
  if (const auto* f = std::get_if<optics::FisheyeCamera>(&camera.model())) {
    auto p = f->params();
    p.image = scale_image(p.image);
    p.a *= factor;
    p.c *= factor;
    p.u0 = (p.u0 + 0.5) * factor - 0.5;
    p.v0 = (p.v0 + 0.5) * factor - 0.5;
    return optics::Camera(optics::FisheyeCamera(p));
  }
  const auto& k = std::get<optics::PerspectiveCamera>(camera.model());
  auto p = k.params();
  p.image = scale_image(p.image);
  p.pinhole = scale_pinhole(p.pinhole);
  return optics::Camera(optics::PerspectiveCamera(p));
}

scene::Scene BenchScene(Model model, int width) {
  scene::Scene scene = scene::LoadSceneFile(Source("scenes/msl_8robots.yaml"));
  optics::Camera camera = config::LoadCameraFile(Source("cameras/default_hyperbolic.yaml"));
  Eigen::Isometry3d body_T_sensor = scene::PoseFromRpyDeg({0, 0, 0.7082}, {0, 0, 0});
  switch (model) {
    case kHyperbolic:
      break;
    case kFisheye:
      camera = config::LoadCameraFile(Source("cameras/gamallo_fisheye.yaml"));
      body_T_sensor = scene::PoseFromRpyDeg({0, 0, 0.75}, {180, 0, 0});
      break;
    case kConical:
      camera = config::LoadCameraFile(Source("cameras/sun2004_conical.yaml"));
      body_T_sensor = scene::PoseFromRpyDeg({0, 0, 0.7082}, {0, 0, 0});
      break;
    case kPerspective:
      camera = config::LoadCameraFile(Source("cameras/stuttgart_front.yaml"));
      body_T_sensor = scene::PoseFromRpyDeg({0.2, 0, 0.45}, {-90, 0, -90});
      break;
  }
  camera = Scaled(camera, double(width) / camera.image().width);
  scene::SceneCamera c{"bench", "", camera, {}, "cyan_4", body_T_sensor};
  scene.cameras = {c};
  return scene;
}

std::vector<Eigen::Isometry3d> MovedBodies(const scene::Scene& scene, std::int64_t frame) {
  std::vector<Eigen::Isometry3d> poses;
  const double t = 0.033 * static_cast<double>(frame % 300);
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    Eigen::Isometry3d pose = scene.bodies[b].world_T_body;
    pose.translation().x() += 0.2 * std::sin(0.5 * t + double(b));
    pose.translation().y() += 0.2 * std::cos(0.4 * t + double(b));
    pose.rotate(Eigen::AngleAxisd(0.1 * t, Eigen::Vector3d::UnitZ()));
    poses.push_back(pose);
  }
  return poses;
}

std::optional<int> IntInRange(const std::string& text, int lo, int hi) {
  std::size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || value < lo || value > hi) return std::nullopt;
  return value;
}

std::optional<Model> ModelFromName(const std::string& name) {
  static const std::map<std::string, Model> kModels = {
      {"hyperbolic", kHyperbolic}, {"fisheye", kFisheye}, {"conical", kConical}, {"perspective", kPerspective}};
  const auto it = kModels.find(name);
  if (it == kModels.end()) return std::nullopt;
  return it->second;
}

}  // namespace omnisim::bench
