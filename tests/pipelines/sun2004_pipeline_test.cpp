// The Sun 2004 pipeline as runner stages: the estimator on synthetic observations (exact
// answers), the stages' parameters, and short rendered runs of the shipped scenarios' setups
// (the CI subset of sun2004_rotate, sun2004_grid and sun2004_closed_loop; the full runs are in
// docs/results/sun2004.md).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "omnisim/config/input_error.h"
#include "omnisim/core/math.h"
#include "omnisim/pipelines/pipelines.h"
#include "pipeline_test_util.h"
#include "omnisim/pipelines/sun2004.h"
#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"
#include "omnisim/scene/world_file.h"
#include "omnisim/vision/colour.h"
#include "synthetic_observations.h"

namespace omnisim::pipelines {
namespace {

namespace fs = std::filesystem;

using testing::FullRegistry;
using testing::Source;

runner::Scenario Load(const std::string& text, const std::string& name) {
  return runner::LoadScenarioFile(omnisim::testing::WriteTempFile(name + ".yaml", text), FullRegistry());
}

// Jiaolong as the shipped sun2004 scenarios mount it.
std::string Jiaolong(const std::string& where, const std::string& localization,
                     const std::string& controller, double rate_hz = 15.0) {
  return testing::JiaolongBody() + where + R"(
    cameras:
      - {name: omni, file: cameras/sun2004_conical.yaml, pose: {position: [0, 0, 0.60]},
         rate_hz: )" + std::to_string(rate_hz) + R"(, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: sun2004, colours: )" + Source("colours/sun2004_conical.yaml") + R"(}
    localization: )" + localization + R"(
    processing_time: 0.05
    controller: )" + controller + "\n";
}

// --- The estimator on synthetic observations ---------------------------------------------------

struct EstimatorHarness {
  std::unique_ptr<runner::Estimator> estimator;

  explicit EstimatorHarness(const std::string& params) {
    const runner::Registry registry = FullRegistry();
    config::MapReader reader = config::MapReader::FromString(params, "params.yaml");
    runner::StageSetup setup;
    setup.scenario_file = Source("scenarios/x.yaml");
    setup.world_file = Source("worlds/robocup_msl_2004.yaml");
    const scene::World world = scene::LoadWorldFile(setup.world_file);
    setup.world = &world;
    const runner::Maker<runner::Estimator> make = registry.FindEstimator("sun2004")->factory(reader, setup);
    runner::RobotContext context;
    context.robot = "r";
    context.known_world_T_robot_start = sim::Pose2{-2.0, 0.5, 0.3};
    estimator = make(context);
  }
};

runner::PerceptionOutput Frame(const localization::Pose2& truth, double stamp) {
  runner::PerceptionOutput out;
  out.stamp = stamp;
  out.camera = "omni";
  out.observations = localization::testing::Observe(localization::testing::MslField(), truth, stamp);
  return out;
}

TEST(Sun2004Estimator, ScoresEveryLocalizerAtTheFrameStampAndCarriesTheFixByOdometry) {
  EstimatorHarness h("{type: sun2004, use: frame}");
  // The robot stands at (1, -1, 40 deg); the odometry frame is its start, so odom = identity.
  const localization::Pose2 truth{1.0, -1.0, 40.0 * core::kPi / 180.0};
  runner::EstimatorInput in;
  in.t = 0.0;
  runner::Estimate e = h.estimator->Update(in);
  EXPECT_FALSE(e.valid);  // nothing seen yet: a global localization

  // The frame taken at t = 0.03 arrives at t = 0.08, after the robot moved 0.1 m ahead.
  in.t = 0.03;
  h.estimator->Update(in);
  in.t = 0.08;
  in.odometry.odom_T_robot = sim::Pose2{0.1, 0.0, 0.0};
  in.perceptions = {Frame(truth, 0.03)};
  e = h.estimator->Update(in);
  ASSERT_TRUE(e.valid);
  std::map<std::string, runner::ScoredEstimate> scored;
  for (const runner::ScoredEstimate& s : e.scored) scored[s.name] = s;
  for (const char* name : {"sun2004.frame", "sun2004.case_I", "sun2004.paper.frame",
                           "sun2004.paper.case_I", "sun2004.fused"}) {
    ASSERT_TRUE(scored.count(name)) << name;
    EXPECT_DOUBLE_EQ(scored[name].stamp, 0.03);
    ASSERT_TRUE(scored[name].world_T_robot);
    EXPECT_NEAR(scored[name].world_T_robot->x, truth.x, 1e-6) << name;
    EXPECT_NEAR(scored[name].world_T_robot->y, truth.y, 1e-6) << name;
    EXPECT_NEAR(scored[name].world_T_robot->yaw, truth.yaw, 1e-6) << name;
  }
  EXPECT_EQ(scored.count("sun2004.ball"), 0u);  // no ball in the observations
  // The controller's estimate is the fix moved 0.1 m along the robot's heading.
  EXPECT_NEAR(e.world_T_robot.x, truth.x + 0.1 * std::cos(truth.yaw), 1e-6);
  EXPECT_NEAR(e.world_T_robot.y, truth.y + 0.1 * std::sin(truth.yaw), 1e-6);

  // Next tick without a frame: nothing new to score, the fix carried on.
  in.t = 0.09;
  in.perceptions.clear();
  e = h.estimator->Update(in);
  EXPECT_TRUE(e.valid);
  EXPECT_TRUE(e.scored.empty());

  runner::MetricValues m;
  h.estimator->AddMetrics(&m);
  EXPECT_EQ(m.at("sun2004.frames"), 1.0);
  EXPECT_EQ(m.at("sun2004.case_share.I"), 1.0);
  EXPECT_EQ(m.at("sun2004.paper.case_share.I"), 1.0);
  EXPECT_GT(m.at("timing.localization_ms.mean"), 0.0);
}

TEST(Sun2004Estimator, TheOdometryIsReadAtTheFrameStampBetweenTicks) {
  EstimatorHarness h("{type: sun2004, use: frame}");
  runner::EstimatorInput in;
  in.t = 0.0;
  h.estimator->Update(in);
  // Frame at 0.005, between ticks at 0.0 (odom 0) and 0.01 (odom 0.2 m ahead): the fix is
  // taken at odom 0.1 m, so at the 0.01 tick the estimate is the fix plus 0.1 m.
  in.t = 0.01;
  in.odometry.odom_T_robot = sim::Pose2{0.2, 0.0, 0.0};
  h.estimator->Update(in);
  const localization::Pose2 truth{-3.0, 2.0, 0.0};
  in.t = 0.02;
  in.perceptions = {Frame(truth, 0.005)};
  const runner::Estimate e = h.estimator->Update(in);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.world_T_robot.x, truth.x + 0.1, 1e-6);
}

TEST(Sun2004Estimator, ForcedCasesAndTheCaseShares) {
  EstimatorHarness h("{type: sun2004, use: paper, forced_cases: true}");
  runner::EstimatorInput in;
  const localization::Pose2 truth{-1.5, 1.0, 2.0};
  in.t = 0.1;
  in.perceptions = {Frame(truth, 0.1)};
  runner::Estimate e = h.estimator->Update(in);
  int forced_ii = 0, forced_iii = 0;
  for (const runner::ScoredEstimate& s : e.scored) {
    if (s.name == "sun2004.forced.case_II" || s.name == "sun2004.paper.forced.case_II") ++forced_ii;
    if (s.name == "sun2004.forced.case_III" || s.name == "sun2004.paper.forced.case_III") ++forced_iii;
    if (s.name.find("forced") != std::string::npos) {
      // Perfect observations: every forced solution is the truth.
      EXPECT_NEAR(s.world_T_robot->x, truth.x, 1e-6) << s.name;
      EXPECT_NEAR(s.world_T_robot->y, truth.y, 1e-6) << s.name;
    }
  }
  EXPECT_EQ(forced_ii, 4);   // two goals x two localizers
  EXPECT_EQ(forced_iii, 4);
  // A frame with one goal and no posts is Case II for both localizers.
  localization::Observations one = localization::testing::WithoutPosts(localization::testing::WithoutGoal(
      localization::testing::Observe(localization::testing::MslField(), truth, 0.2), localization::GoalColour::kBlue));
  runner::PerceptionOutput out;
  out.stamp = 0.2;
  out.observations = one;
  in.t = 0.2;
  in.perceptions = {out};
  h.estimator->Update(in);
  // And a frame that is not Sun 2004's (another pipeline's, a blank one) is ignored.
  runner::PerceptionOutput other;
  other.stamp = 0.25;
  other.observations = std::string("not observations");
  in.t = 0.3;
  in.perceptions = {other, runner::PerceptionOutput{}};
  EXPECT_TRUE(h.estimator->Update(in).scored.empty());
  runner::MetricValues m;
  h.estimator->AddMetrics(&m);
  EXPECT_EQ(m.at("sun2004.frames"), 2.0);
  EXPECT_EQ(m.at("sun2004.case_share.I"), 0.5);
  EXPECT_EQ(m.at("sun2004.case_share.II"), 0.5);
  EXPECT_EQ(m.at("sun2004.paper.case_share.II"), 0.5);
}

// --- Parameters ---------------------------------------------------------------------------------

TEST(Sun2004Stages, BadParametersNameTheKey) {
  struct Case {
    std::string stage, text, key, rule;
  };
  const Case cases[] = {
      {"perception", "{type: sun2004}", "colours", "missing required key"},
      {"perception", "{type: sun2004, colours: nope.yaml}", "colours", "does not exist"},
      {"perception", "{type: sun2004, colours: colours/sun2004_conical.yaml, min_goal_e: -1}", "min_goal_e", "must lie in"},
      {"perception", "{type: sun2004, colours: colours/sun2004_conical.yaml, colour: x}", "colour", "unknown key"},
      {"localization", "{type: sun2004, use: gps}", "use", "must be fused, frame or paper"},
      {"localization", "{type: sun2004, start: maybe}", "start", "must be unknown or known"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string text = R"(
world: robocup_msl_2004
duration: 1
robots:)" + Jiaolong("    start: {position: [0, 0]}", c.stage == "localization" ? c.text : "{type: sun2004}",
                                 "{type: scripted, commands: [{t: 0}]}");
    std::string scenario = text;
    if (c.stage == "perception") {
      const std::string from = "perception: {type: sun2004, colours: " + Source("colours/sun2004_conical.yaml") + "}";
      std::string replacement = c.text;
      const std::string shipped = "colours/sun2004_conical.yaml";
      const std::size_t at = replacement.find(shipped);
      if (at != std::string::npos) replacement.replace(at, shipped.size(), Source(shipped));
      scenario.replace(scenario.find(from), from.size(), "perception: " + replacement);
    }
    try {
      Load(scenario, "bad_params");
      ADD_FAILURE() << "loaded";
    } catch (const config::InputError& e) {
      EXPECT_NE(e.key().find(c.key), std::string::npos) << e.what();
      EXPECT_NE(e.rule().find(c.rule), std::string::npos) << e.what();
    }
  }
}

TEST(Sun2004Stages, ACameraOffTheRobotsAxisIsRefusedWhenTheRunStarts) {
  std::string text = R"(
world: robocup_msl_2004
duration: 0.5
robots:)" + Jiaolong("    start: {position: [0, 0]}", "{type: sun2004}", "{type: scripted, commands: [{t: 0}]}");
  text.replace(text.find("position: [0, 0, 0.60]"), 22, "position: [0.1, 0, 0.60]");
  const runner::Scenario s = Load(text, "off_axis");
  try {
    runner::RunScenario(s);
    ADD_FAILURE() << "ran";
  } catch (const config::InputError& e) {
    EXPECT_NE(e.rule().find("vertical axis"), std::string::npos) << e.what();
  }
}

// --- Short rendered runs (the CI subset of the shipped scenarios) ------------------------------

TEST(Sun2004Rendered, AQuarterTurnWithBothGoalsIsCaseIWithinTheTargets) {
  const runner::Scenario s = Load(R"(
world: robocup_msl_2004
duration: 3
seed: 1
metrics: [localization, timing]
robots:)" + Jiaolong("    start: {position: [-1.5, 0.5], yaw_deg: 0}", "{type: sun2004, use: frame}",
                     "{type: scripted, commands: [{t: 0, omega_deg: 30}]}") + R"(
ball: {position: [-0.5, 0.5]}
)",
                                  "rotate");
  // K in the original image as well (the paper's Fig. 5), on the same perception stage.
  runner::Scenario with_k = s;
  {
    std::string text = R"(
world: robocup_msl_2004
duration: 3
seed: 1
metrics: [localization, timing]
robots:)" + Jiaolong("    start: {position: [-1.5, 0.5], yaw_deg: 0}", "{type: sun2004, use: frame}",
                     "{type: scripted, commands: [{t: 0, omega_deg: 30}]}") + "ball: {position: [-0.5, 0.5]}\n";
    const std::string colours = Source("colours/sun2004_conical.yaml") + "}";
    text.replace(text.find(colours), colours.size(), Source("colours/sun2004_conical.yaml") + ", compare_original: true}");
    with_k = Load(text, "rotate_k");
  }
  const runner::RunResult k = runner::RunScenario(with_k);
  // A quarter turn: the original image's K swings through half its period, the panorama's not.
  for (const char* landmark : {"goal_yellow", "goal_blue", "ball"}) {
    SCOPED_TRACE(landmark);
    const std::string name = landmark;
    EXPECT_LT(k.metrics.at("sun2004.k.panorama." + name + ".cv"), 0.05);
    EXPECT_GT(k.metrics.at("sun2004.k.original." + name + ".cv"),
              2.0 * k.metrics.at("sun2004.k.panorama." + name + ".cv"));
  }
  const runner::RunResult r = runner::RunScenario(s);
  const auto& m = r.metrics;
  EXPECT_EQ(m.at("sun2004.case_share.I"), 1.0);
  EXPECT_GE(m.at("sun2004.case_I.count"), 40.0);
  EXPECT_LT(m.at("sun2004.case_I.position_error_m.mean"), 0.10);
  EXPECT_LT(m.at("sun2004.case_I.heading_error_deg.mean"), 1.0);
  EXPECT_LT(m.at("sun2004.fused.position_error_m.mean"), 0.10);
  // The ball 1 m away: within 0.2 m; the controller's estimate puts its centre one radius up.
  EXPECT_LT(m.at("sun2004.ball.position_error_m.mean"), 0.2);
  int ball_z = 0;
  for (const runner::EstimateRow& row : r.estimates) {
    if (runner::kEstimateQuantities[static_cast<std::size_t>(row.quantity)] != "ball_z") continue;
    EXPECT_DOUBLE_EQ(row.estimate, 0.11);
    ++ball_z;
  }
  EXPECT_GT(ball_z, 100);
  EXPECT_GT(m.at("timing.vision_ms.mean"), 0.0);
}

TEST(Sun2004Rendered, ACoarseGridMeetsTheGridTargets) {
  // sun2004_grid with a 2.75 m step and two headings: 5 x 3 x 2 = 30 poses.
  const runner::Scenario s = Load(R"(
world: robocup_msl_2004
duration: 6.1
seed: 1
metrics: [timing]
robots:)" + Jiaolong(R"(    placements:
      every_s: 0.2
      grid: {min: [-5.5, -3.5], max: [5.5, 3.5], step: 2.75, yaw_deg: [0, 135]})",
                     "{type: sun2004, use: frame, forced_cases: true}",
                     "{type: scripted, commands: [{t: 0}]}", 5.0) + R"(
)",
                                  "grid");
  ASSERT_EQ(s.robots[0].placements.size(), 30u);
  // The camera's frames must fall mid-placement, as in the shipped file.
  runner::Scenario shifted = s;
  shifted.robots[0].cameras[0].phase_s = 0.1;
  const runner::RunResult r = runner::RunScenario(shifted);
  const auto& m = r.metrics;
  EXPECT_EQ(m.at("sun2004.frames"), 30.0);
  EXPECT_GE(m.at("sun2004.case_share.I"), 0.9);
  EXPECT_LT(m.at("sun2004.case_I.position_error_m.mean"), 0.10);
  EXPECT_LT(m.at("sun2004.case_I.heading_error_deg.mean"), 1.0);
  EXPECT_LT(m.at("sun2004.forced.case_III.position_error_m.mean"), 0.25);
}

TEST(Sun2004Rendered, TheShippedClosedLoopCourseShortened) {
  // sun2004_closed_loop for its first 12 s: the first fixes, the first two legs.
  const runner::RunResult r = runner::RunScenario(testing::ShippedShortened("sun2004_closed_loop", 12.0));
  const auto& m = r.metrics;
  EXPECT_GE(m.at("control.waypoints_reached"), 2.0);
  EXPECT_LT(m.at("sun2004.fused.position_error_m.mean"), 0.10);
  EXPECT_LT(m.at("control.cross_track_error_m.mean"), 0.10);
  // Driving on the estimate, not the odometry: the odometry alone has drifted further.
  EXPECT_GT(m.at("odometry.position_error_m.final"), m.at("localization.position_error_m.final"));
}

// --- The command-line tools --------------------------------------------------------------------

TEST(Sun2004Cli, LearnColoursFromARunsFramesAndViewThem) {
  const fs::path dir = fs::temp_directory_path() / "omnisim_sun2004_cli";
  fs::remove_all(dir);
  // The training scenario for 1 s: 5 poses.
  const auto run = omnisim::testing::RunOmnisim("run sun2004_training --duration 1.0 --no-progress --out " +
                                                (dir / "train").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string colours = (dir / "colours.yaml").string();
  const auto learn = omnisim::testing::RunOmnisim("learn-colours " + (dir / "train" / "frames").string() +
                                                  " --out " + colours);
  ASSERT_EQ(learn.exit_code, 0) << learn.err;
  const vision::ColourThresholds learned = vision::ReadColourThresholds(colours);
  for (vision::ColourClass c : {vision::ColourClass::kGoalBlue, vision::ColourClass::kGoalYellow,
                                vision::ColourClass::kCarpet, vision::ColourClass::kRobot}) {
    EXPECT_NE(learned.Find(c), nullptr) << vision::ColourClassName(c);
  }
  const auto view = omnisim::testing::RunOmnisim(
      "sun2004-view " + (dir / "train" / "frames" / "jiaolong.omni_000000.png").string() + " " +
      (dir / "train" / "frames" / "jiaolong.omni_000001.png").string() +
      " --camera cameras/sun2004_conical.yaml --colours " + colours + " --out " + (dir / "view").string());
  ASSERT_EQ(view.exit_code, 0) << view.err;
  EXPECT_TRUE(fs::exists(dir / "view" / "jiaolong.omni_000000_omni.png"));
  EXPECT_TRUE(fs::exists(dir / "view" / "jiaolong.omni_000001_panorama.png"));
  EXPECT_TRUE(fs::exists(dir / "view" / "k_plot.png"));
  EXPECT_NE(view.out.find("goal_yellow"), std::string::npos);

  // The distance calibration (sun2004_calibration): the smooth fits beat Lagrange's between
  // the nodes, as on the synthetic frames (docs/sun2004_method.md).
  const auto calibration = omnisim::testing::RunOmnisim("run sun2004_calibration --no-progress --out " +
                                                        (dir / "calibration").string());
  ASSERT_EQ(calibration.exit_code, 0) << calibration.err;
  const auto fit = omnisim::testing::RunOmnisim(
      "sun2004-calibrate " + (dir / "calibration" / "frames").string() +
      " --camera cameras/sun2004_conical.yaml --colours colours/sun2004_conical.yaml"
      " --distances 0.8,0.9,1,1.25,1.5,1.75,2,2.25,2.5,2.75,3,3.25,3.5,3.75,4,4.5,5"
      " --nodes 0.8,1,1.5,2,2.5,3,3.5,4,5");
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  double lagrange = 0.0, cubic = 0.0, model = 0.0, dummy = 0.0;
  const std::size_t at = fit.out.find("error mean / max");
  ASSERT_NE(at, std::string::npos) << fit.out;
  ASSERT_EQ(std::sscanf(fit.out.c_str() + at,
                        "error mean / max Lagrange %lf / %lf m monotone cubic %lf / %lf m camera model %lf",
                        &lagrange, &dummy, &cubic, &dummy, &model),
            5)
      << fit.out.substr(at);
  EXPECT_LT(cubic, 0.05);
  EXPECT_LT(model, 0.05);
  EXPECT_GT(lagrange, 3.0 * cubic);

  // Bad input: exit 2, nothing written.
  EXPECT_EQ(omnisim::testing::RunOmnisim("learn-colours " + (dir / "nope").string() + " --out " +
                                         (dir / "x.yaml").string()).exit_code, 2);
  EXPECT_EQ(omnisim::testing::RunOmnisim("learn-colours " + (dir / "train").string() + " --out " +
                                         (dir / "x.yaml").string()).exit_code, 2);  // no ids.json
  EXPECT_FALSE(fs::exists(dir / "x.yaml"));
  // A legend whose id overflows (issue 19's row: stoul's out_of_range, exit 4): exit 2 naming it.
  fs::create_directories(dir / "overflow");
  std::ofstream(dir / "overflow" / "ids.json") << "{\"none\": 0, \"ids\": {\"99999999999999999999999\": \"carpet\"}}";
  const auto overflow = omnisim::testing::RunOmnisim("learn-colours " + (dir / "overflow").string() + " --out " +
                                                     (dir / "x.yaml").string());
  EXPECT_EQ(overflow.exit_code, 2);
  EXPECT_NE(overflow.err.find("ids lie in [1, 65535], but one is '99999999999999999999999'"), std::string::npos)
      << overflow.err;
  EXPECT_FALSE(fs::exists(dir / "x.yaml"));
  EXPECT_EQ(omnisim::testing::RunOmnisim("sun2004-view x.png --camera cameras/sun2004_conical.yaml").exit_code, 2);
  EXPECT_EQ(omnisim::testing::RunOmnisim("sun2004-calibrate " + (dir / "calibration" / "frames").string() +
                                         " --camera cameras/sun2004_conical.yaml --colours colours/sun2004_conical.yaml"
                                         " --distances 1,2 --nodes 3").exit_code,
            2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace omnisim::pipelines
