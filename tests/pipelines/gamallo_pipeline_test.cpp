// The Gamallo et al. pipeline as runner stages: the free space of the Domus world, the stages'
// parameters, the estimator on synthetic detections, and short rendered runs of the shipped
// scenarios (the CI subset of gamallo_domus_path and gamallo_domus_sweep; the full runs are in
// docs/results/gamallo.md).
#include <cmath>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "omnisim/config/camera_file.h"
#include "omnisim/config/input_error.h"
#include "omnisim/core/math.h"
#include "omnisim/localization/gamallo_map.h"
#include "omnisim/pipelines/gamallo.h"
#include "omnisim/pipelines/pipelines.h"
#include "omnisim/pipelines/world_maps.h"
#include "pipeline_test_util.h"
#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"
#include "omnisim/scene/world_file.h"

namespace omnisim::pipelines {
namespace {

using testing::FullRegistry;
using testing::Source;

TEST(GamalloStages, FreeSpaceOfTheDomusHall) {
  const localization::FreeSpace area =
      GamalloFreeSpace(scene::LoadWorldFile(Source("worlds/museum_domus.yaml")), 0.35);
  ASSERT_FALSE(area.Validate().has_value()) << area.Validate()->Message();
  // The floor x -9.0..30.5, y -13.5..6.0 less the clearance.
  EXPECT_NEAR(area.min.x(), -8.65, 1e-9);
  EXPECT_NEAR(area.max.y(), 5.65, 1e-9);
  EXPECT_TRUE(area.Contains({5.0, -5.0}));
  EXPECT_FALSE(area.Contains({13.8, -1.5}));   // a column
  EXPECT_FALSE(area.Contains({14.3, -1.5}));   // within the clearance of it
  EXPECT_FALSE(area.Contains({10.0, -12.2}));  // an exhibit
  EXPECT_TRUE(area.Contains({22.0, 2.0}));     // under the mezzanine: its ceiling is no obstacle
  EXPECT_FALSE(area.Contains({-9.0 + 0.2, 0.0}));  // within the clearance of the west wall
  // 38.8 x 18.8 m less three columns (r 0.6), the round exhibit (r 0.75), the boxes 1.7 x 2.7,
  // 2.2 x 2.2 and, cut by the rectangle, 3.7 x 1.5 m.
  EXPECT_NEAR(area.Area(0.02), 38.8 * 18.8 - 3 * core::kPi * 0.36 - core::kPi * 0.5625 - 1.7 * 2.7 - 2.2 * 2.2 - 3.7 * 1.5, 0.3);
}

std::string Guide(const std::string& localization, const std::string& extra = "") {
  return R"(
world: museum_domus
duration: 3
robots:
  - name: guide
    kind: guide
    start: {position: [4.0, -6.0], yaw_deg: 20}
    cameras:
      - {name: ceiling, file: cameras/gamallo_fisheye.yaml, pose: {position: [0, 0, 1.80]}, rate_hz: 1,
         phase_s: 0.5, sensor: {ir_filter: true, noise_sigma: 2.0, blur_sigma: 0.7}}
    perception: {type: gamallo_lights}
    localization: )" + localization + R"(
    controller: {type: scripted, commands: [{t: 0}]}
)" + extra;
}

TEST(GamalloStages, BadParametersNameTheKey) {
  struct Case {
    std::string localization, key, rule;
  };
  const Case cases[] = {
      {"{type: gamallo_global, beacons: worlds/museum_domus_beacons.csv}", "beacons", "the world's lights"},
      {"{type: gamallo_global, threshold_px: -1}", "threshold_px", "must lie in"},
      {"{type: gamallo_global, particles: 2.5}", "particles", "whole number"},
      // A rule of the search's options, at the stage's key for the option.
      {"{type: gamallo_global, grid_heading_step_deg: 7}", "localization.grid_heading_step_deg", "must divide 360"},
      {"{type: gamallo_global, sigma_px: 2}", "sigma_px", "unknown key"},
      {"{type: gamallo_mcl, outlier_share: 1.5}", "outlier_share", "must lie in"},
      // The draws follow the scenario's seed (RobotContext::seed): no key of their own.
      {"{type: gamallo_global, seed: 3}", "seed", "unknown key"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.localization);
    try {
      runner::LoadScenarioFile(omnisim::testing::WriteTempFile("gamallo_bad.yaml", Guide(c.localization)),
                               FullRegistry());
      ADD_FAILURE() << "loaded";
    } catch (const config::InputError& e) {
      EXPECT_NE(e.key().find(c.key), std::string::npos) << e.what();
      EXPECT_NE(e.rule().find(c.rule), std::string::npos) << e.what();
    }
  }
}

TEST(GamalloStages, AWorldWithoutLightsIsAnErrorAtTheWorld) {
  const std::string world = omnisim::testing::WriteTempFile(
      "gamallo_dark_world.yaml", "name: dark\nobjects:\n  - box: {name: floor, position: [0, 0, -0.05], size: [20, 20, 0.1], colour: grey}\n");
  std::string scenario = Guide("{type: gamallo_global}");
  const std::string from = "world: museum_domus";
  ASSERT_NE(scenario.find(from), std::string::npos);
  scenario.replace(scenario.find(from), from.size(), "world: " + world);
  try {
    runner::LoadScenarioFile(omnisim::testing::WriteTempFile("gamallo_dark.yaml", scenario), FullRegistry());
    ADD_FAILURE() << "loaded";
  } catch (const config::InputError& e) {
    EXPECT_EQ(e.file(), world);
    EXPECT_NE(e.rule().find("at least one beacon"), std::string::npos) << e.what();
  }
}

// A Gamallo estimator of `type` with the extra `params` for the guide, its fisheye 1.8 m up,
// drawing from `seed` (RobotContext::seed).
std::unique_ptr<runner::Estimator> GuideEstimator(const std::string& type, const std::string& params,
                                                  std::uint64_t seed) {
  config::MapReader reader = config::MapReader::FromString(
      "{" + (params.empty() ? std::string() : params.substr(2)) + "}", "params.yaml");
  runner::StageSetup setup;
  setup.scenario_file = Source("scenarios/x.yaml");
  setup.world_file = Source("worlds/museum_domus.yaml");
  const scene::World world = scene::LoadWorldFile(setup.world_file);
  setup.world = &world;
  const auto make = FullRegistry().FindEstimator(type)->factory(reader, setup);
  runner::RobotContext context;
  context.robot = "guide";
  context.seed = seed;
  runner::CameraInfo camera;
  camera.name = "ceiling";
  camera.model = std::make_shared<const optics::Camera>(config::LoadCameraFile(Source("cameras/gamallo_fisheye.yaml")));
  camera.robot_T_sensor.translation() = Eigen::Vector3d(0, 0, 1.8);
  context.cameras.push_back(camera);
  return make(context);
}

// The beacons' exact pixels in the guide's camera at `truth`, as gamallo_lights reports them.
GamalloLights LightsSeenFrom(const localization::Pose2& truth) {
  localization::CeilingCameraSetup ceiling;
  ceiling.camera = std::make_shared<const optics::Camera>(config::LoadCameraFile(Source("cameras/gamallo_fisheye.yaml")));
  ceiling.robot_T_sensor.translation() = Eigen::Vector3d(0, 0, 1.8);
  ceiling.max_zenith = 70.0 * core::kPi / 180.0;
  const std::string world_file = Source("worlds/museum_domus.yaml");
  const localization::BeaconMap map = BeaconMapFromWorld(scene::LoadWorldFile(world_file), world_file);
  GamalloLights lights;
  for (const auto& px : localization::MapThroughModel(map, ceiling, truth)) {
    if (px) lights.pixels.push_back(*px);
  }
  return lights;
}

TEST(GamalloEstimator, ScoresEachImageAtItsStampAndCarriesTheFixByOdometry) {
  const auto estimator = GuideEstimator("gamallo_mcl", ", seed_detections: 5, refine: true", 0);
  for (int k = 0; k < 3; ++k) {
    const localization::Pose2 truth{3.0 + 0.4 * k, -6.0, 0.2};
    runner::EstimatorInput in;
    in.t = k + 0.1;
    in.odometry.stamp = in.t;
    in.odometry.odom_T_robot = sim::Pose2{0.4 * k + 0.05, 0.0, 0.0};  // 5 cm beyond the frame
    runner::PerceptionOutput frame;
    frame.stamp = k;
    frame.observations = LightsSeenFrom(truth);
    // The odometry at the frame's stamp (a tick before the result arrives).
    runner::EstimatorInput at_frame;
    at_frame.t = k;
    at_frame.odometry.odom_T_robot = sim::Pose2{0.4 * k, 0.0, 0.0};
    estimator->Update(at_frame);
    in.perceptions.push_back(frame);
    const runner::Estimate e = estimator->Update(in);
    ASSERT_EQ(e.scored.size(), 2u);
    for (const runner::ScoredEstimate& s : e.scored) {
      EXPECT_TRUE(s.name == "gamallo.global" || s.name == "gamallo.mcl") << s.name;
      EXPECT_DOUBLE_EQ(s.stamp, frame.stamp);
      EXPECT_EQ(s.failure_over_m, 1.0) << "NAME.failure_rate: the share of images over 1 m off";
      ASSERT_TRUE(s.world_T_robot.has_value());
      EXPECT_NEAR(s.world_T_robot->x, truth.x, 0.02);
      EXPECT_NEAR(s.world_T_robot->y, truth.y, 0.02);
    }
    // The controller's estimate: the fix carried 5 cm on by the odometry since its frame.
    ASSERT_TRUE(e.valid);
    EXPECT_NEAR(e.world_T_robot.x, truth.x + 0.05 * std::cos(0.2), 0.02);
  }
  runner::MetricValues metrics;
  estimator->AddMetrics(&metrics);
  EXPECT_EQ(metrics.at("gamallo.global.images"), 3.0);
  EXPECT_EQ(metrics.at("gamallo.global.symmetric_share"), 0.0);
  EXPECT_GT(metrics.at("gamallo.global.time_ms.mean"), 0.0);
}

// The search's particles follow the robot's stream of the scenario seed (RobotContext::seed):
// the same seed, the same pose to the bit; another seed, other particles.
sim::Pose2 OneSearch(std::uint64_t seed) {
  const auto estimator = GuideEstimator("gamallo_global", "", seed);
  runner::PerceptionOutput frame;
  frame.observations = LightsSeenFrom(localization::Pose2{3.0, -6.0, 0.2});
  runner::EstimatorInput in;
  in.t = 0.1;
  in.perceptions.push_back(frame);
  const runner::Estimate e = estimator->Update(in);
  EXPECT_EQ(e.scored.size(), 1u);
  if (e.scored.empty() || !e.scored[0].world_T_robot) return {};
  return *e.scored[0].world_T_robot;
}

TEST(GamalloEstimator, ItsParticlesFollowTheRobotsSeed) {
  const sim::Pose2 a = OneSearch(7), b = OneSearch(7), c = OneSearch(8);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.yaw, b.yaw);
  EXPECT_TRUE(a.x != c.x || a.y != c.y || a.yaw != c.yaw) << "another seed, the same particles";
  // Both find the pose: the seed changes the draws, not the answer.
  EXPECT_NEAR(a.x, 3.0, 0.5);
  EXPECT_NEAR(c.y, -6.0, 0.5);
}

// --- Short rendered runs (the CI subset of the shipped scenarios) ------------------------------

TEST(GamalloRendered, TheShippedPathShortened) {
  // gamallo_domus_path for its first 10 s: 10 IR images with noise and swing, both estimators.
  const runner::Scenario s = testing::ShippedShortened("gamallo_domus_path", 10.0);
  const runner::RunResult r = runner::RunScenario(s);
  const auto& m = r.metrics;
  EXPECT_EQ(m.at("gamallo.global.count"), 10.0);
  EXPECT_EQ(m.at("gamallo.mcl.count"), 10.0);
  EXPECT_GE(m.at("gamallo.vision.lights.mean"), 8.0);
  EXPECT_LT(m.at("gamallo.global.position_error_m.mean"), 0.10);
  EXPECT_LT(m.at("gamallo.global.position_error_m.max"), 0.5);
  EXPECT_LT(m.at("gamallo.global.heading_error_deg.mean"), 1.0);
  EXPECT_LT(m.at("gamallo.mcl.position_error_m.max"), 0.3);
  // The paper's search as published is coarser.
  EXPECT_GT(m.at("gamallo.paper.position_error_m.mean"), m.at("gamallo.global.position_error_m.mean"));
  // NAME.failure_rate: the share of NAME's scored.csv rows over 1 m off.
  for (const char* name : {"gamallo.global", "gamallo.paper", "gamallo.mcl"}) {
    double rows = 0.0, over = 0.0;
    for (const runner::ScoredRow& row : r.scored) {
      if (row.name != name) continue;
      rows += 1.0;
      over += row.position_error > 1.0 ? 1.0 : 0.0;
    }
    EXPECT_EQ(rows, m.at(std::string(name) + ".count")) << name;
    EXPECT_EQ(m.at(std::string(name) + ".failure_rate"), over / rows) << name;
  }
  EXPECT_EQ(m.at("gamallo.global.failure_rate"), 0.0);
}

TEST(GamalloRendered, TheShippedSweepsFirstPoses) {
  const runner::Scenario s = testing::ShippedShortened("gamallo_domus_sweep", 20.0);  // 20 of the 500 poses
  const runner::RunResult r = runner::RunScenario(s);
  EXPECT_EQ(r.metrics.at("gamallo.global.count"), 20.0);
  EXPECT_LT(r.metrics.at("gamallo.global.position_error_m.max"), 0.5);
}


// Gamallo's free space is built from the map the stages are given: with a `survey:` its walls
// and obstacles are the surveyed ones, not the world's.
TEST(GamalloPipeline, TheFreeSpaceIsBuiltFromTheSurvey) {
  const std::string text = "world: museum_domus\nduration: 0.1\nseed: 3\nsurvey: {sigma_m: 0.05, scale: 1.002}\n"
                           "robots:\n  - name: guide\n    kind: guide\n    start: {position: [0, 0], yaw_deg: 0}\n"
                           "    controller: {type: scripted, commands: [{t: 0}]}\n";
  const runner::Scenario s = runner::LoadScenarioString(text, "gamallo_survey.yaml");
  const localization::FreeSpace truth = GamalloFreeSpace(s.world, 0.3);
  const localization::FreeSpace surveyed = GamalloFreeSpace(s.software_world, 0.3);
  ASSERT_EQ(surveyed.boxes.size(), truth.boxes.size());
  ASSERT_FALSE(truth.boxes.empty());
  for (std::size_t i = 0; i < truth.boxes.size(); ++i) {
    const double d = (surveyed.boxes[i].centre - 1.002 * truth.boxes[i].centre).norm();
    EXPECT_GT(d, 1e-6) << i;
    EXPECT_LT(d, 0.4) << i;
  }
  EXPECT_GT((surveyed.min - truth.min).norm() + (surveyed.max - truth.max).norm(), 1e-3);
}

}  // namespace
}  // namespace omnisim::pipelines
