// build/omnisim-bench-stuttgart-vision: RFC Stuttgart's ball vision per 640x480 frame pair (the
// issue's target: ball vision for both cameras plus the five estimates under 2 ms per pair).
//
// The frames are rendered once, untimed: scenes/msl_stuttgart.yaml (the robot at (-1, 0) with
// the hyperbolic omni camera and the front perspective camera, the ball 2 m ahead, other robots
// and the goals in view) with 2.5 grey levels of noise and 0.5 px blur, as
// scenarios/stuttgart_training.yaml; colour classes from colours/stuttgart.yaml. Each detector's
// geometry (the valid mask from the camera model) is built once, outside the loop. OpenCV runs
// single-threaded (main below).
#include <benchmark/benchmark.h>

#include <stdexcept>

#include <opencv2/core.hpp>

#include "omnisim/render/renderer.h"
#include "omnisim/scene/scene_file.h"
#include "omnisim/vision/ball_detector.h"
#include "omnisim/vision/colour.h"

namespace {

using namespace omnisim;

struct Setup {
  vision::ColourLut colours{vision::ReadColourThresholds(OMNISIM_SOURCE_DIR "/colours/stuttgart.yaml")};
  std::vector<vision::BallDetector> detectors;
  std::vector<cv::Mat> frames;  // omni, front

  Setup() {
    scene::Scene scene = scene::LoadSceneFile(OMNISIM_SOURCE_DIR "/scenes/msl_stuttgart.yaml");
    for (auto& c : scene.cameras) {
      c.sensor.noise_sigma = 2.5;
      c.sensor.blur_sigma = 0.5;
      detectors.emplace_back(vision::BallImageGeometry::FromCamera(c.camera), vision::BallDetectorOptions{});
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

// OpenCV single-threaded: the per-frame cost on one core, steadier on a shared machine (and a
// robot runs other work on the other cores).
int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
