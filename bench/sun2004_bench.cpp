// build/omnisim-bench-sun2004: Sun, Cao and Hong's vision and localization per 320x240 frame
// (target: at most 2 ms for both, docs/sun2004_method.md quotes the numbers).
//
// The frame is synthetic but realistic: the paper's conical camera 0.60 m above the floor of
// the MSL field (cameras/sun2004_conical.yaml, worlds/robocup_msl_2004.yaml), both goals, the
// corner posts, the ball and three robots, drawn through the camera model with 2 grey levels of
// noise and 0.5 px blur (vision::SyntheticField); colour classes learned from three other
// labelled frames. OpenCV runs single-threaded (main below).
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "omnisim/config/camera_file.h"
#include "omnisim/localization/frame_localizer.h"
#include "omnisim/localization/pose_filter.h"
#include "omnisim/vision/ball_tracker.h"
#include "omnisim/vision/blobs.h"
#include "omnisim/pipelines/world_maps.h"
#include "omnisim/scene/world_file.h"
#include "omnisim/sim/ball.h"
#include "omnisim/vision/perception.h"
#include "omnisim/vision/synthetic_field.h"
#include "single_threaded_main.h"

namespace {

using namespace omnisim;

struct Setup {
  optics::Camera camera = config::LoadCameraFile(OMNISIM_SOURCE_DIR "/cameras/sun2004_conical.yaml");
  const std::string world_file = OMNISIM_SOURCE_DIR "/worlds/robocup_msl_2004.yaml";
  localization::FieldMap map = pipelines::FieldMapFromWorld(scene::LoadWorldFile(world_file), world_file);
  cv::Mat frame;
  std::optional<vision::Sun2004Perception> perception;

  Setup() {
    vision::SyntheticFieldOptions options;
    options.noise_sigma = 2.0;
    options.blur_sigma = 0.5;
    std::vector<vision::LabelledImage> training;
    const localization::Pose2 poses[] = {{-2.0, 0.5, 0.3}, {3.0, -2.0, 2.0}, {0.5, 2.5, -1.2}};
    for (const auto& pose : poses) {
      options.seed += 1;
      const auto f = vision::SyntheticField(map, camera, options)
                         .Render(pose, localization::Vec2(pose.x + 1.0, pose.y + 0.3),
                                 {{"cyan_2", {pose.x + 1.2, pose.y - 0.8, 0.4}}});
      training.push_back({f.bgr, f.ids, f.legend});
    }
    const auto thresholds = vision::LearnColourThresholds(training, vision::MslLearningOptions());
    perception.emplace(vision::MakeSun2004Perception(camera, 0.60, sim::kFifaSize5Radius, thresholds));
    vision::SyntheticRobot magenta{"magenta_1", {1.5, -1.2, 2.8}};
    magenta.marker_rgb = {0.85f, 0.05f, 0.65f};
    options.seed = 99;
    frame = vision::SyntheticField(map, camera, options)
                .Render({-2.0, 0.0, 0.0}, localization::Vec2(-1.0, 0.0),
                        {{"cyan_2", {-5.4, 0.3, 0.0}}, magenta, {"cyan_3", {-3.0, 2.5, 0.5}}})
                .bgr;
  }
};

const Setup& S() {
  static const Setup setup;
  return setup;
}

void BM_CylindricalProjection(benchmark::State& state) {
  S();  // the setup, untimed
  cv::Mat panorama;
  for (auto _ : state) {
    S().perception->projection().Apply(S().frame, &panorama);
    benchmark::DoNotOptimize(panorama.data);
  }
}
BENCHMARK(BM_CylindricalProjection)->Unit(benchmark::kMicrosecond);

void BM_ClassifyPanorama(benchmark::State& state) {
  cv::Mat panorama, labels;
  S().perception->projection().Apply(S().frame, &panorama);
  for (auto _ : state) {
    S().perception->colours().Classify(panorama, &labels);
    benchmark::DoNotOptimize(labels.data);
  }
}
BENCHMARK(BM_ClassifyPanorama)->Unit(benchmark::kMicrosecond);

// The paper's comparison: classifying and extracting blobs in the original circular image.
void BM_CircularImageBlobs(benchmark::State& state) {
  S();
  cv::Mat labels;
  const auto circle = S().perception->projection().circle();
  for (auto _ : state) {
    S().perception->colours().Classify(S().frame, &labels);
    for (auto c : {vision::ColourClass::kGoalYellow, vision::ColourClass::kGoalBlue,
                   vision::ColourClass::kBall}) {
      benchmark::DoNotOptimize(vision::ExtractCircularBlobs(labels, c, circle).size());
    }
  }
}
BENCHMARK(BM_CircularImageBlobs)->Unit(benchmark::kMicrosecond);

// Vision alone: projection, classification, blobs, landmarks, ranges.
void BM_Perception(benchmark::State& state) {
  S();
  for (auto _ : state) {
    benchmark::DoNotOptimize(S().perception->Process(S().frame, 0.0).goals.size());
  }
}
BENCHMARK(BM_Perception)->Unit(benchmark::kMicrosecond);

void BM_FrameLocalizer(benchmark::State& state) {
  localization::FrameLocalizerOptions options;
  options.refine = state.range(0) != 0;
  localization::FrameLocalizer localizer(S().map, options);
  const auto obs = S().perception->Process(S().frame, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(localizer.Solve(obs)->world_T_robot.x);
}
BENCHMARK(BM_FrameLocalizer)->Arg(0)->Arg(1)->ArgName("refine")->Unit(benchmark::kMicrosecond);

void BM_PoseFilterStep(benchmark::State& state) {
  localization::PoseFilter filter(S().map);
  auto obs = S().perception->Process(S().frame, 0.0);
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 15.0;
    obs.time = t;
    benchmark::DoNotOptimize(filter.Step(obs, {t, localization::Pose2{}}).world_T_robot.x);
  }
}
BENCHMARK(BM_PoseFilterStep)->Unit(benchmark::kMicrosecond);

// The whole per-frame step the target is about: image -> observations -> fused pose and the
// tracked ball.
void BM_VisionPlusLocalization(benchmark::State& state) {
  localization::PoseFilter filter(S().map);
  vision::BallTracker ball;
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 15.0;
    const auto obs = S().perception->Process(S().frame, t);
    const auto pose = filter.Step(obs, {t, localization::Pose2{}});
    if (obs.ball) {
      const auto w = vision::BallInWorld(*obs.ball, pose.world_T_robot);
      ball.Update(t, w.position, w.sigma);
    }
    benchmark::DoNotOptimize(pose.world_T_robot.x);
  }
}
BENCHMARK(BM_VisionPlusLocalization)->Unit(benchmark::kMicrosecond);

// What the runner stages perception "sun2004" + localization "sun2004" do per frame
// (pipelines/sun2004.h): the perception, the paper's frame localizer, the refined one, the
// filter and the ball tracker.
void BM_Sun2004Stages(benchmark::State& state) {
  localization::FrameLocalizerOptions refined;
  refined.refine = true;
  localization::FrameLocalizer paper(S().map), frame(S().map, refined);
  localization::PoseFilter filter(S().map);
  vision::BallTracker ball;
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 15.0;
    const auto obs = S().perception->Process(S().frame, t);
    const localization::OdometryReading odometry{t, localization::Pose2{}};
    benchmark::DoNotOptimize(paper.Step(obs, odometry).world_T_robot.x);
    benchmark::DoNotOptimize(frame.Step(obs, odometry).world_T_robot.x);
    const auto pose = filter.Step(obs, odometry);
    if (obs.ball) {
      const auto w = vision::BallInWorld(*obs.ball, pose.world_T_robot);
      ball.Update(t, w.position, w.sigma);
    }
    benchmark::DoNotOptimize(pose.world_T_robot.x);
  }
}
BENCHMARK(BM_Sun2004Stages)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) { return omnisim::bench::RunSingleThreaded(argc, argv); }
