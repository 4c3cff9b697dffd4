// RFC Stuttgart's pipeline as runner stages (pipelines/stuttgart.h): the stages' parameters, the
// metric names the registry declares, and short rendered runs of the shipped scenarios (the CI
// subset of stuttgart_static and stuttgart_calibration; the full runs are in
// docs/results/stuttgart.md).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "omnisim/config/input_error.h"
#include "omnisim/pipelines/stuttgart.h"
#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"
#include "pipeline_test_util.h"

namespace omnisim::pipelines {
namespace {

using testing::FullRegistry;

std::string Rig(const std::string& perception, const std::string& localization) {
  return R"(
world: robocup_msl_2004
duration: 1
robots:
  - name: rfc_1
    team: magenta
    start: {position: [-3.0, 0.0], yaw_deg: 0}
    cameras:
      - {name: omni, file: cameras/stuttgart_omni.yaml, pose: {position: [0, 0, 0.80]}, rate_hz: 30}
      - {name: front, file: cameras/stuttgart_front.yaml, pose: {position: [0.25, 0, 0.50], rpy_deg: [-90, 0, -90]},
         rate_hz: 30, phase_s: 0.0167}
    perception: )" + perception + R"(
    localization: )" + localization + R"(
    controller: {type: scripted, commands: [{t: 0}]}
ball: {position: [-1.5, 0.2]}
)";
}

TEST(StuttgartStages, BadParametersNameTheKey) {
  struct Case {
    std::string perception, localization, key, rule;
  };
  const std::string ok_p = "{type: stuttgart_ball, colours: colours/stuttgart.yaml}";
  const std::string ok_l = "{type: stuttgart}";
  const Case cases[] = {
      {"{type: stuttgart_ball}", ok_l, "colours", "missing required key"},
      {"{type: stuttgart_ball, colours: colours/stuttgart.yaml, seed_step_px: 0}", ok_l, "seed_step_px", "must lie in"},
      {"{type: stuttgart_ball, colours: colours/stuttgart.yaml, min_boundary_points: 200}", ok_l, "min_boundary_points",
       "must lie in [5, 120]"},
      {"{type: stuttgart_ball, colours: colours/stuttgart.yaml, omni: front}", ok_l, "front", "another camera"},
      {"{type: stuttgart_ball, colours: colours/stuttgart.yaml, mirror_centre_frames: 1000}", ok_l,
       "mirror_centre_frames", "must lie in"},
      {ok_p, "{type: stuttgart, name_prefix: stuttgart.mine}", "name_prefix", "must be one of stuttgart,"},
      {ok_p, "{type: stuttgart, use: average}", "use", "must be one of omni, perspective, triangulation"},
      {ok_p, "{type: stuttgart, pair_max_age: 2}", "pair_max_age", "must lie in [0, 1]"},
      {ok_p, "{type: stuttgart, recalibrate: sometimes}", "recalibrate", ""},
      {ok_p, "{type: stuttgart, seed: 3}", "seed", "unknown key"},
      {ok_p, "{type: stuttgart, pose: gps}", "pose", "must be odometry or landmarks"},
      {ok_p, "{type: stuttgart, radius_sigma_px: 0}", "radius_sigma_px", "must lie in"},
      {ok_p, "{type: stuttgart, goal_obstacles: 2}", "goal_obstacles", ""},
      {"{type: stuttgart_ball, colours: colours/stuttgart.yaml, landmarks: maybe}", ok_l, "landmarks", ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.perception + " / " + c.localization);
    try {
      runner::LoadScenarioFile(omnisim::testing::WriteTempFile("stuttgart_bad.yaml", Rig(c.perception, c.localization)),
                               FullRegistry());
      ADD_FAILURE() << "loaded";
    } catch (const config::InputError& e) {
      EXPECT_NE(e.key().find(c.key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.rule), std::string::npos) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
    }
  }
}

TEST(StuttgartStages, TheRegistryDeclaresThePapersTableMetricsForEveryPrefix) {
  const runner::Scenario s =
      runner::LoadScenarioFile(testing::Source("scenarios/stuttgart_static.yaml"), FullRegistry());
  const std::vector<std::string> names = runner::MetricNames(s);
  for (const char* n : {"stuttgart.combination.abs_error.x", "stuttgart.omni.rel_error_pct.avg",
                        "stuttgart.tracker.position_error_3d_m.mean", "stuttgart.kick.triangulation.rms_3d_m",
                        "stuttgart.keeper.perspective.rms_3d_m", "stuttgart.vision.seen_share.front",
                        "stuttgart.calibration.first_knock_s"}) {
    EXPECT_TRUE(std::binary_search(names.begin(), names.end(), n)) << n;
  }
  for (const char* n : {"stuttgart.keeper.pose.position_error_m.mean", "stuttgart.keeper.pose.heading_error_deg.p95",
                        "stuttgart.vision.landmarks_ms.mean"}) {
    EXPECT_TRUE(std::binary_search(names.begin(), names.end(), n)) << n;
  }
}

// The front camera must be a perspective camera, the omni one a mirror: checked when the run
// starts (the cameras are the robot's), naming the stage's key.
TEST(StuttgartStages, CamerasOfTheWrongKindAreRefusedWhenTheRunStarts) {
  const runner::Scenario s = runner::LoadScenarioFile(
      omnisim::testing::WriteTempFile(
          "stuttgart_swapped.yaml",
          Rig("{type: stuttgart_ball, colours: colours/stuttgart.yaml, omni: front, front: omni}", "{type: stuttgart}")),
      FullRegistry());
  try {
    runner::RunScenario(s);
    ADD_FAILURE() << "ran";
  } catch (const config::InputError& e) {
    EXPECT_EQ(e.key(), "robots.rfc_1.perception.omni") << e.what();
    EXPECT_NE(std::string(e.what()).find("must name a mirror or fisheye camera"), std::string::npos) << e.what();
  }
}

// --- Short rendered runs (the CI subset of the shipped scenarios) ------------------------------

TEST(StuttgartRendered, TheKeeperKnowsWhereItIsFromTheGoalsAndPosts) {
  // stuttgart_keeper's first 4 s: the keeper's pose from Sun et al.'s landmarks in its omni
  // image (pose: landmarks), the first shot at 1 s saved or not; the pose scored every omni frame.
  const runner::Scenario s = testing::ShippedShortened("stuttgart_keeper", 4.0);
  const runner::RunResult r = runner::RunScenario(s);
  const auto& m = r.metrics;
  EXPECT_GE(m.at("stuttgart.keeper.pose.count"), 100.0);  // 30 Hz over 4 s, a few frames aside
  EXPECT_LT(m.at("stuttgart.keeper.pose.position_error_m.mean"), 0.08);
  EXPECT_LT(m.at("stuttgart.keeper.pose.heading_error_deg.mean"), 1.0);
  EXPECT_GT(m.at("stuttgart.vision.landmarks_ms.mean"), 0.0);
}

TEST(StuttgartRendered, TheStaticTableItsFirstThreePositions) {
  // stuttgart_static's first 3 s: a ball on a 0.34 m stand 1.99 m away, one on a 0.44 m stand
  // 1.2 m away, one on the ground 2.99 m away; both cameras with noise, 90 frames each.
  const runner::Scenario s = testing::ShippedShortened("stuttgart_static", 3.0);
  const runner::RunResult r = runner::RunScenario(s);
  const auto& m = r.metrics;
  EXPECT_EQ(m.at("stuttgart.vision.seen_share.front"), 1.0);
  EXPECT_GE(m.at("stuttgart.vision.seen_share.omni"), 0.95);
  // The combination (the paper's best) within the issue's targets on these three.
  for (const char* q : {"x", "z", "d", "phi"}) {
    EXPECT_LT(m.at(std::string("stuttgart.combination.rel_error_pct.") + q), 1.0) << q;
  }
  EXPECT_LT(m.at("stuttgart.combination.rel_error_pct.h"), 8.0);
  // The omni camera alone puts the two raised balls on the floor, far too far away.
  EXPECT_GT(m.at("stuttgart.omni.abs_error.d"), 0.5);
  EXPECT_LT(m.at("stuttgart.omni.abs_error.phi"), 0.5);
  EXPECT_LT(m.at("stuttgart.perspective.position_error_3d_m.mean"), 0.02);
  EXPECT_LT(m.at("stuttgart.tracker.position_error_3d_m.mean"), 0.03);
  // Nothing scored within settle_s of a placement.
  for (const runner::ScoredRow& row : r.scored) {
    const double since = row.t - std::floor(row.t);
    EXPECT_FALSE(since < 0.2 - 1e-9) << row.name << " at " << row.t;
  }
}

TEST(StuttgartRendered, TheFrontCamerasPanAndTiltFromTheOmniCamera) {
  // stuttgart_calibration's first 3 s: the front camera 2 degrees off in pan and 1 in tilt.
  const runner::Scenario s = testing::ShippedShortened("stuttgart_calibration", 3.0);
  const FrontCameraCalibration c = CalibrateFrontCamera(s, "rfc_1");
  EXPECT_GT(c.samples, 50);
  EXPECT_NEAR(c.pan_deg, 2.0, 0.15);
  EXPECT_NEAR(std::abs(c.tilt_deg), 1.0, 0.15);
  EXPECT_GT(c.rms_before_deg, 1.5);
  EXPECT_LT(c.rms_after_deg, 0.2);
  // The corrected mount keeps the camera's place.
  EXPECT_NEAR((c.calibrated.translation() - c.nominal.translation()).norm(), 0.0, 1e-12);
  EXPECT_THROW(CalibrateFrontCamera(s, "nobody"), config::InputError);
}

// The command's arguments and the robot are checked before anything runs (the full run is
// the test above through the library; docs/results/stuttgart.md has the command's output).
TEST(StuttgartCli, CalibrateChecksItsArgumentsFirst) {
  const omnisim::testing::CliResult no_out = omnisim::testing::RunOmnisim("stuttgart-calibrate stuttgart_calibration");
  EXPECT_EQ(no_out.exit_code, 2) << no_out.err;
  EXPECT_NE(no_out.err.find("--out POSE.yaml is required"), std::string::npos) << no_out.err;
  const omnisim::testing::CliResult csv =
      omnisim::testing::RunOmnisim("stuttgart-calibrate stuttgart_calibration --out pose.csv");
  EXPECT_EQ(csv.exit_code, 2) << csv.err;
  const omnisim::testing::CliResult nobody =
      omnisim::testing::RunOmnisim("stuttgart-calibrate stuttgart_calibration --robot nobody --out x.yaml");
  EXPECT_EQ(nobody.exit_code, 2) << nobody.err;
  EXPECT_NE(nobody.err.find("no robot 'nobody'"), std::string::npos) << nobody.err;
  const omnisim::testing::CliResult missing = omnisim::testing::RunOmnisim("stuttgart-calibrate no_such --out x.yaml");
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
}

}  // namespace
}  // namespace omnisim::pipelines
