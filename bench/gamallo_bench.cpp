// build/omnisim-bench-gamallo: Gamallo et al.'s localization per image, single-threaded
// (docs/results/gamallo.md quotes the numbers; the paper: about 300 ms for 2502 poses on a
// Pentium 4, the target: at most 3 ms).
//
// Inputs: cameras/gamallo_fisheye.yaml 1.8 m up, the lights of worlds/museum_domus.yaml, the hall's
// free space typed in (as in tests/localization/gamallo_fixtures.cpp), detections of the
// beacons seen from (8, -6, 23 degrees) with 1 px noise and one clutter point, and an IR frame
// with those lights drawn as saturated spots on a noisy dark background.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "omnisim/config/camera_file.h"
#include "omnisim/core/math.h"
#include "omnisim/localization/gamallo_mcl.h"
#include "omnisim/localization/gamallo_search.h"
#include "omnisim/pipelines/world_maps.h"
#include "omnisim/scene/world_file.h"
#include "omnisim/vision/ceiling_lights.h"

namespace {

using namespace omnisim;
using localization::Pose2;
using localization::Vec2;
using localization::Vec3;

localization::FreeSpace Hall() {
  localization::FreeSpace area;
  area.min = Vec2(-8.7, -13.2);
  area.max = Vec2(30.2, 5.7);
  for (const Vec2& c : {Vec2(13.8, -1.5), Vec2(19.5, -1.5), Vec2(26.0, -1.5)}) area.discs.push_back({c, 0.55});
  area.discs.push_back({Vec2(5.0, 4.0), 0.7});
  area.boxes.push_back({Vec2(-6.5, 3.5), Vec2(0.8, 1.3), 0.0});
  area.boxes.push_back({Vec2(10.0, -12.5), Vec2(1.8, 0.8), 0.0});
  area.boxes.push_back({Vec2(28.8, -5.0), Vec2(1.05, 1.05), 0.0});
  return area;
}

struct Setup {
  std::shared_ptr<const optics::Camera> camera = std::make_shared<const optics::Camera>(
      config::LoadCameraFile(OMNISIM_SOURCE_DIR "/cameras/gamallo_fisheye.yaml"));
  std::string world_file = OMNISIM_SOURCE_DIR "/worlds/museum_domus.yaml";
  localization::BeaconMap map =
      pipelines::BeaconMapFromWorld(scene::LoadWorldFile(world_file), world_file);
  localization::FreeSpace area = Hall();
  localization::CeilingCameraSetup ceiling;
  Pose2 truth{8.0, -6.0, 23.0 * core::kPi / 180.0};
  std::vector<Vec2> detected;
  std::vector<Pose2> poses;  // 2502
  cv::Mat frame;

  Setup() {
    ceiling.camera = camera;
    ceiling.robot_T_sensor.translation() = Vec3(0, 0, 1.8);
    ceiling.max_zenith = 72.0 * core::kPi / 180.0;
    localization::CeilingCameraSetup seen = ceiling;
    seen.max_zenith = 70.0 * core::kPi / 180.0;
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (const auto& px : localization::MapThroughModel(map, seen, truth)) {
      if (px) detected.push_back(*px + Vec2(noise(rng), noise(rng)));
    }
    detected.push_back(Vec2(250.0, 300.0));
    // The paper's 2502 checks: 702 poses of the 2 m / 10 degree grid, 1800 around the truth.
    localization::GamalloSearch search(map, ceiling, area, {}, {});
    for (int i = 0; i < 702; ++i) poses.push_back(search.grid()[(i * 7) % search.grid().size()]);
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    while (poses.size() < 2502) {
      poses.push_back({truth.x + d(rng), truth.y + d(rng), truth.yaw + 0.2 * d(rng)});
    }
    frame = cv::Mat(480, 640, CV_8UC1);
    for (int v = 0; v < 480; ++v) {
      for (int u = 0; u < 640; ++u) {
        frame.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(12.0 + 2.0 * noise(rng));
      }
    }
    for (const Vec2& p : detected) cv::circle(frame, cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y())), 3, cv::Scalar(255), -1);
  }
};

const Setup& S() {
  static const Setup setup;
  return setup;
}

void BM_GamalloMerit2502Poses(benchmark::State& state) {
  localization::MeritEvaluator evaluator(S().map, S().ceiling, S().area, {});
  evaluator.SetDetections(S().detected);
  for (auto _ : state) {
    double sum = 0.0;
    for (const Pose2& pose : S().poses) sum += evaluator.Evaluate(pose).eps;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["poses"] = static_cast<double>(S().poses.size());
  state.counters["detections"] = static_cast<double>(S().detected.size());
}
BENCHMARK(BM_GamalloMerit2502Poses)->Unit(benchmark::kMillisecond);

// Arg 0: the paper's search as published; 1: with the pair seeds and the tilt-aware refinement
// (the shipped scenarios' gamallo.global).
void BM_GamalloSearch(benchmark::State& state) {
  localization::SearchOptions options;
  if (state.range(0) != 0) {
    options.seed_detections = 5;
    options.refine = true;
    options.refine_tilt = true;
  }
  localization::GamalloSearch search(S().map, S().ceiling, S().area, {}, options);
  int evaluations = 0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const auto result = search.Search(S().detected, ++seed);
    evaluations = result.evaluations;
    state.counters["seeds"] = result.seed_poses;
    benchmark::DoNotOptimize(result.best.world_T_robot.x);
  }
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_GamalloSearch)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_CeilingLightDetection(benchmark::State& state) {
  const vision::CeilingLightDetector detector(S().camera, {});
  std::size_t lights = 0;
  for (auto _ : state) {
    const auto found = detector.Detect(S().frame);
    lights = found.lights.size();
    benchmark::DoNotOptimize(lights);
  }
  state.counters["lights"] = static_cast<double>(lights);
}
BENCHMARK(BM_CeilingLightDetection)->Unit(benchmark::kMillisecond);

void BM_GamalloMclStep(benchmark::State& state) {
  localization::GamalloSearch search(S().map, S().ceiling, S().area, {}, {});
  const auto result = search.Search(S().detected, 1);
  localization::GamalloMcl mcl(S().map, S().ceiling, S().area, {}, {}, 1);
  mcl.Update(S().detected, result);
  for (auto _ : state) {
    mcl.Predict({0.0, 0.0, 0.0});
    const auto estimate = mcl.Update(S().detected, result);
    benchmark::DoNotOptimize(estimate.world_T_robot.x);
  }
  state.counters["particles"] = static_cast<double>(mcl.particles().size());
}
BENCHMARK(BM_GamalloMclStep)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // single-threaded, like the localization
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
