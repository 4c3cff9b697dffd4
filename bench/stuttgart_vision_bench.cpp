// build/omnisim-bench-stuttgart-vision: RFC Stuttgart's ball vision per 640x480 frame pair, and
// with the five estimates (the target: both cameras plus the five under 2 ms per pair).
//
// The frames are rendered once, untimed: scenes/msl_stuttgart.yaml (the robot at (-1, 0) with
// the hyperbolic omni camera and the front perspective camera, the ball 2 m ahead, other robots
// and the goals in view) with 2.5 grey levels of noise and 0.5 px blur, as
// scenarios/stuttgart_training.yaml; colour classes from colours/stuttgart.yaml. Each detector's
// geometry (the valid mask from the camera model) is built once, outside the loop. OpenCV runs
// single-threaded (main below).
#include <benchmark/benchmark.h>

#include <array>
#include <memory>
#include <optional>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "omnisim/localization/stuttgart.h"
#include "omnisim/localization/stuttgart_tracker.h"
#include "omnisim/render/renderer.h"
#include "omnisim/scene/scene_file.h"
#include "omnisim/vision/ball_detector.h"
#include "omnisim/vision/colour.h"
#include "single_threaded_main.h"

namespace {

using namespace omnisim;

struct Setup {
  vision::ColourLut colours{vision::ReadColourThresholds(OMNISIM_SOURCE_DIR "/colours/stuttgart.yaml")};
  std::vector<vision::BallDetector> detectors;
  std::vector<cv::Mat> frames;  // omni, front
  std::vector<optics::Camera> cameras;
  std::vector<Eigen::Isometry3d> mounts;  // robot_T_sensor

  Setup() {
    scene::Scene scene = scene::LoadSceneFile(OMNISIM_SOURCE_DIR "/scenes/msl_stuttgart.yaml");
    for (auto& c : scene.cameras) {
      c.sensor.noise_sigma = 2.5;
      c.sensor.blur_sigma = 0.5;
      detectors.emplace_back(vision::BallImageGeometry::FromCamera(c.camera), vision::BallDetectorOptions{});
      cameras.push_back(c.camera);
      mounts.push_back(c.parent_T_sensor);
    }
    render::Renderer renderer(scene);
    for (std::size_t c = 0; c < scene.cameras.size(); ++c) {
      render::RenderOutputs out;
      renderer.Render(c, {}, &out, {true, false, false}, 1);
      frames.push_back(out.colour);
      if (detectors[c].Detect(out.colour, colours).balls.empty()) {
        throw std::runtime_error("stuttgart_vision_bench: no ball in camera " + scene.cameras[c].name);
      }
    }
  }
};

const Setup& S() {
  static const Setup setup;
  return setup;
}

void Detect(benchmark::State& state, std::size_t camera) {
  const Setup& s = S();  // the setup, untimed
  for (auto _ : state) {
    const vision::BallDetections d = s.detectors[camera].Detect(s.frames[camera], s.colours);
    benchmark::DoNotOptimize(d.balls.data());
  }
}

void BM_BallOmni(benchmark::State& state) { Detect(state, 0); }
BENCHMARK(BM_BallOmni)->Unit(benchmark::kMicrosecond);

void BM_BallFront(benchmark::State& state) { Detect(state, 1); }
BENCHMARK(BM_BallFront)->Unit(benchmark::kMicrosecond);

// Both cameras' frames of one pair.
void BM_BallPair(benchmark::State& state) {
  const Setup& s = S();
  for (auto _ : state) {
    for (std::size_t c = 0; c < s.frames.size(); ++c) {
      const vision::BallDetections d = s.detectors[c].Detect(s.frames[c], s.colours);
      benchmark::DoNotOptimize(d.balls.data());
    }
  }
}
BENCHMARK(BM_BallPair)->Unit(benchmark::kMicrosecond);

// The target: ball vision for both cameras plus the five estimates (the paper's four
// methods and the tracker's two updates) per frame pair. The tracker is fed the same still
// ball at advancing stamps (one pair every 1/30 s), as a robot watching a lying ball.
void BM_PairWithEstimates(benchmark::State& state) {
  const Setup& s = S();
  std::array<localization::MountedCamera, 2> mounts;
  for (std::size_t c = 0; c < 2; ++c) {
    mounts[c] = {std::make_shared<const optics::Camera>(s.cameras[c]), s.mounts[c],
                 c == 0 ? localization::StereoCamera::kOmni : localization::StereoCamera::kPerspective};
  }
  localization::BallTracker tracker;
  const Eigen::Isometry3d world_T_robot = Eigen::Isometry3d::Identity();
  double stamp = 0.0;
  for (auto _ : state) {
    std::array<std::optional<localization::BallRay>, 2> rays;
    for (std::size_t c = 0; c < 2; ++c) {
      const vision::BallDetections d = s.detectors[c].Detect(s.frames[c], s.colours);
      if (d.balls.empty()) continue;
      const vision::BallCandidate& b = d.balls.front();
      localization::BallDetection detection;
      detection.centre_px = b.centre;
      detection.radius_px = b.radius_px;
      detection.sensor_cone_axis = b.centre_ray;
      detection.cone_half_angle = b.angular_radius_rad;
      localization::BallRayOptions options;
      options.size_range = c == 1;
      rays[c] = localization::MakeBallRay(detection, mounts[c], stamp + (c == 0 ? 0.0 : 1.0 / 60.0), options);
    }
    if (rays[0] && rays[1]) {
      benchmark::DoNotOptimize(localization::EstimateOmni(*rays[0]));
      benchmark::DoNotOptimize(localization::EstimatePerspective(*rays[1]));
      benchmark::DoNotOptimize(localization::EstimateTriangulation(*rays[0], *rays[1]));
      benchmark::DoNotOptimize(localization::EstimateCombination(*rays[0], *rays[1]));
      tracker.Add(*rays[0], world_T_robot);
      tracker.Add(*rays[1], world_T_robot);
      benchmark::DoNotOptimize(tracker.latest());
    }
    stamp += 1.0 / 30.0;
  }
}
BENCHMARK(BM_PairWithEstimates)->Unit(benchmark::kMicrosecond);

// Once per camera, at start-up: the valid mask from the camera model (Unproject per pixel).
void BM_GeometryFromOmniCamera(benchmark::State& state) {
  const scene::Scene scene = scene::LoadSceneFile(OMNISIM_SOURCE_DIR "/scenes/msl_stuttgart.yaml");
  for (auto _ : state) {
    const vision::BallImageGeometry g = vision::BallImageGeometry::FromCamera(scene.cameras.front().camera);
    benchmark::DoNotOptimize(g.valid.data);
  }
}
BENCHMARK(BM_GeometryFromOmniCamera)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) { return omnisim::bench::RunSingleThreaded(argc, argv); }
