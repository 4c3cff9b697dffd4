// Omni-directional vertical stereo's pipeline as runner stages (pipelines/vstereo.h): the stages'
// parameters, the metric names the registry declares, the rig checks at the run's start, and
// short rendered runs of the shipped scenarios (the CI subset of vstereo_grid, vstereo_drive and
// vstereo_singular; the full runs are in docs/results/vstereo.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "omnisim/config/input_error.h"
#include "omnisim/pipelines/vstereo.h"
#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"
#include "ball_size_check.h"
#include "pipeline_test_util.h"

namespace omnisim::pipelines {
namespace {

using testing::FullRegistry;

std::string Rig(const std::string& perception, const std::string& localization, const std::string& controller,
                const std::string& upper_z = "0.70") {
  return R"(
world: vertical_stereo_field
duration: 0.3
robots:
  - name: stereo_robot
    team: cyan
    start: {position: [-1.5, 0.0], yaw_deg: 0}
    cameras:
      - {name: lower, file: cameras/vertical_stereo_lower.yaml, pose: {position: [0, 0, 0.40]}, rate_hz: 10}
      - {name: upper, file: cameras/vertical_stereo_upper.yaml, pose: {position: [0, 0, )" +
         upper_z + R"(]}, rate_hz: 10}
    perception: )" + perception + R"(
    localization: )" + localization + R"(
    controller: )" + controller + R"(
)";
}

const char* const kOkPerception = "{type: vstereo, colours: colours/vstereo.yaml}";
const char* const kOkLocalization = "{type: vstereo}";
const char* const kOkController = "{type: vstereo_avoid, goal: [1.5, 0]}";

TEST(VStereoStages, BadParametersNameTheKeyAndTheRule) {
  struct Case {
    std::string perception, localization, controller, key, rule;
  };
  const std::string p = kOkPerception, l = kOkLocalization, c = kOkController;
  const Case cases[] = {
      {"{type: vstereo}", l, c, "colours", "missing required key"},
      {"{type: vstereo, colours: colours/stuttgart.yaml}", l, c, "colours", "has no `post_red` class"},
      {"{type: vstereo, colours: colours/vstereo.yaml, upper: lower}", l, c, "upper", "another camera"},
      {"{type: vstereo, colours: colours/vstereo.yaml, pillar_sectors: [[170, 190]]}", l, c, "pillar_sectors[0]",
       "must lie in [-180, 180]"},
      {"{type: vstereo, colours: colours/vstereo.yaml, pillar_sectors: [[170, 170]]}", l, c, "pillar_sectors[0]",
       "must differ"},
      {"{type: vstereo, colours: colours/vstereo.yaml, pillar_sectors: [170, -170]}", l, c, "pillar_sectors", ""},
      {"{type: vstereo, colours: colours/vstereo.yaml, sector_margin_deg: -1}", l, c, "sector_margin_deg",
       "must lie in [0, 30]"},
      {"{type: vstereo, colours: colours/vstereo.yaml, ball_model_blur_px: -0.1}", l, c, "ball_model_blur_px",
       "must lie in [0, 10]"},
      {"{type: vstereo, colours: colours/vstereo.yaml, ball_model: 1.5}", l, c, "ball_model", ""},
      {"{type: vstereo, colours: colours/vstereo.yaml, obstacles: [ball]}", l, c, "obstacles",
       "not a colour class other than the ball"},
      {"{type: vstereo, colours: colours/vstereo.yaml, obstacles: [post_red]}", l, c, "obstacles",
       "a post class cannot be an obstacle class"},
      {"{type: vstereo, colours: colours/vstereo.yaml, self_body: {size: [0.4, 0], height: 0.3}}", l, c,
       "self_body.size", "must be two lengths"},
      {"{type: vstereo, colours: colours/vstereo.yaml, self_body: {size: [0.4, 0.4]}}", l, c, "self_body.height",
       "missing required key"},
      {"{type: vstereo, colours: colours/vstereo.yaml, obstacle_min_elevation_deg: [-90, 95]}", l, c,
       "obstacle_min_elevation_deg", "must lie in [-90, 90)"},
      {"{type: vstereo, colours: colours/vstereo.yaml, centre_frames: -1}", l, c, "centre_frames",
       "must lie in [0, 1000]"},
      {"{type: vstereo, colours: colours/vstereo.yaml, centre_frames: 2.5}", l, c, "centre_frames",
       "must be a whole number"},
      {p, "{type: vstereo, azimuth_pairs: 1001}", c, "azimuth_pairs", "must lie in [0, 1000]"},
      {p, "{type: vstereo, elevation_pairs: -1}", c, "elevation_pairs", "must lie in [0, 1000]"},
      {p, "{type: vstereo, elevation_pairs: 1.5}", c, "elevation_pairs", "must be a whole number"},
      {p, "{type: vstereo, post_height: 0}", c, "post_height", "must lie in [0.01, 50]"},
      {p, "{type: vstereo, post_radius: -0.1}", c, "post_radius", "must lie in [0, 1]"},
      {p, "{type: vstereo, obstacle_pose: truth}", c, "obstacle_pose", "must be fused or odometry"},
      {p, "{type: vstereo, sign_rule: guess}", c, "sign_rule", "must be paper or predicted"},
      {p, "{type: vstereo, half_width: 0}", c, "half_width", "must lie in [0.1, 50]"},
      {p, "{type: vstereo, pair_tolerance: 1}", c, "pair_tolerance", "must lie in [0, 0.05]"},
      {p, "{type: vstereo, on_band: 0.5, near_band: 0.2}", c, "near_band", "must be at least on_band"},
      {p, "{type: vstereo, lsq_max_sigma: 0}", c, "lsq_max_sigma", "must lie in"},
      {p, "{type: vstereo, seed: 3}", c, "seed", "unknown key"},
      {p, l, "{type: vstereo_avoid}", "goal", "missing required key"},
      {p, l, "{type: vstereo_avoid, goal: [1, 2, 3]}", "goal", ""},
      {p, l, "{type: vstereo_avoid, goal: [1.5, 0], clearance: -0.1}", "clearance", "must lie in [0, 5]"},
      {p, l, "{type: vstereo_avoid, goal: [1.5, 0], speed: 0}", "speed", "must lie in"},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(k.perception + " / " + k.localization + " / " + k.controller);
    try {
      runner::LoadScenarioFile(
          omnisim::testing::WriteTempFile("vstereo_bad.yaml", Rig(k.perception, k.localization, k.controller)),
          FullRegistry());
      ADD_FAILURE() << "loaded";
    } catch (const config::InputError& e) {
      EXPECT_NE(e.key().find(k.key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(k.rule), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("vstereo_bad.yaml"), std::string::npos) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
    }
  }
}

TEST(VStereoStages, TheRegistryDeclaresTheScoredAndCountedMetrics) {
  const runner::Scenario s =
      runner::LoadScenarioFile(testing::Source("scenarios/vstereo_drive.yaml"), FullRegistry());
  const std::vector<std::string> names = runner::MetricNames(s);
  for (const char* n : {"vstereo.paper.position_error_m.mean", "vstereo.lsq.position_error_m.p95",
                        "vstereo.fused.heading_error_deg.max", "vstereo.lsq.on_circle.position_error_m.mean",
                        "vstereo.lsq.off_circle.count", "vstereo.obstacle.position_error_3d_m.mean",
                        "vstereo.obstacle.abs_error.h", "vstereo.paper.singular_share", "vstereo.nan_count",
                        "vstereo.refused.outside_common_view", "vstereo.vision.posts_seen.lower",
                        "control.goal_error_m", "vstereo.drive.final_error_m", "vstereo.drive.min_clearance_m",
                        "vstereo.odometry.position_error_m.mean"}) {
    EXPECT_TRUE(std::binary_search(names.begin(), names.end(), n)) << n;
  }
}

TEST(VStereoStages, ApproachMetricsNeedABallAndARobot) {
  const std::string rig = Rig(kOkPerception, kOkLocalization, kOkController);
  const std::string no_ball = rig + "approach_metrics:\n  - {name: vstereo.drive, robot: stereo_robot, goal: [1.5, 0]}\n";
  const std::string nobody =
      rig + "ball: {radius: 0.075}\napproach_metrics:\n  - {name: vstereo.drive, robot: nobody, goal: [1.5, 0]}\n";
  const std::string bad_name =
      rig + "ball: {radius: 0.075}\napproach_metrics:\n  - {name: 'vstereo drive', robot: stereo_robot, goal: [1, 0]}\n";
  const std::pair<std::string, std::string> cases[] = {
      {no_ball, "needs a ball"}, {nobody, "nobody"}, {bad_name, "must be a dotted name"}};
  for (const auto& [text, rule] : cases) {
    try {
      runner::LoadScenarioFile(omnisim::testing::WriteTempFile("vstereo_approach.yaml", text), FullRegistry());
      ADD_FAILURE() << "loaded: " << rule;
    } catch (const config::InputError& e) {
      EXPECT_NE(e.key().find("approach_metrics[0]"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(rule), std::string::npos) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
    }
  }
}

// The upper camera must stand above the lower one on its axis: checked when the run starts.
TEST(VStereoBallSize, TwoCirclesOfOneSphereAgreeAndAQuarterSmallerOneDoesNot) {
  // The ball 1.6 m out at the lower viewpoint's height, the upper viewpoint 0.3 m above: the
  // angular radii each camera sees of a 75 mm sphere there.
  const Eigen::Vector3d lower(0, 0, 0.4), upper(0, 0, 0.7), ball(1.6, 0.0, 0.4);
  const double r = 0.075;
  const double a_lower = std::asin(r / (ball - lower).norm()), a_upper = std::asin(r / (ball - upper).norm());
  EXPECT_NEAR(*internal::BallSizeMismatch(a_lower, lower, a_upper, upper, ball), 0.0, 1e-12);
  // vstereo_grid's two mismatches: the upper circle a quarter too small (|ln q| 0.25 to 0.27,
  // above the 0.2 the matcher allows); a 10 % error, as small balls' fits have, passes.
  EXPECT_GT(*internal::BallSizeMismatch(a_lower, lower, 0.77 * a_upper, upper, ball), 0.2);
  EXPECT_LT(*internal::BallSizeMismatch(a_lower, lower, 0.9 * a_upper, upper, ball), 0.2);
  // Order does not matter; no circle, no verdict.
  EXPECT_NEAR(*internal::BallSizeMismatch(0.77 * a_upper, upper, a_lower, lower, ball),
              *internal::BallSizeMismatch(a_lower, lower, 0.77 * a_upper, upper, ball), 1e-12);
  EXPECT_FALSE(internal::BallSizeMismatch(0.0, lower, a_upper, upper, ball));
  EXPECT_FALSE(internal::BallSizeMismatch(a_lower, lower, a_upper, upper, upper));
}

TEST(VStereoStages, AnUpperCameraBelowTheLowerOneIsRefusedWhenTheRunStarts) {
  const runner::Scenario s = runner::LoadScenarioFile(
      omnisim::testing::WriteTempFile("vstereo_low.yaml", Rig(kOkPerception, kOkLocalization, kOkController, "0.30")),
      FullRegistry());
  try {
    runner::RunScenario(s);
    ADD_FAILURE() << "ran";
  } catch (const config::InputError& e) {
    EXPECT_EQ(e.key(), "robots.stereo_robot.localization.upper") << e.what();
    EXPECT_NE(std::string(e.what()).find("on the lower camera's vertical axis"), std::string::npos) << e.what();
  }
}

// --- Short rendered runs (the CI subset of the shipped scenarios) ------------------------------

TEST(VStereoRendered, TableOneItsFirstTwoColumns) {
  // vstereo_grid's first 13.2 s: the ball at L = 0.2 m, Z = 0 .. 0.7 m, then at L = 0.4 m,
  // Z = 0, 0.1, 0.2, three azimuths each, two frame pairs per position. At L = 0.2 m both
  // cameras see the ball whole only at Z = 0 (higher, it leaves the lower camera's field); at
  // L = 0.4 m both see it up to Z = 0.2 m, as in the paper.
  const runner::Scenario s = testing::ShippedShortened("vstereo_grid", 13.2);
  const runner::RunResult r = runner::RunScenario(s);
  const auto& m = r.metrics;
  EXPECT_EQ(m.at("vstereo.nan_count"), 0.0);
  EXPECT_EQ(m.at("vstereo.grid.cells_seen"), 4.0);
  for (const char* z : {"100", "200", "300", "400", "500", "600", "700"}) {
    EXPECT_EQ(m.count(std::string("vstereo.grid.L200_Z") + z + ".horizontal_error_mm"), 0u) << z;
  }
  // The issue's target: at most half the paper's horizontal error (77.0, 59.2, 73.6, 115.6 mm);
  // the vertical error within the paper's (22.6, 17.2, 16.4, 26.8 mm).
  const char* cells[] = {"L200_Z0", "L400_Z0", "L400_Z100", "L400_Z200"};
  const double paper_h[] = {77.0, 59.2, 73.6, 115.6}, paper_v[] = {22.6, 17.2, 16.4, 26.8};
  for (int k = 0; k < 4; ++k) {
    const std::string cell = std::string("vstereo.grid.") + cells[k];
    EXPECT_LT(m.at(cell + ".horizontal_error_mm"), 0.5 * paper_h[k]) << cell;
    EXPECT_LT(std::abs(m.at(cell + ".vertical_error_mm")), paper_v[k]) << cell;
  }
  // The robot stands still in the middle: all four posts in every pair, eq. (2) not singular.
  // On the x axis its two circles touch (a fold: |Y| moves as the square root of the bearing
  // noise), so its position is 0.1 to 0.2 m off there while the least-squares pose is not.
  EXPECT_EQ(m.at("vstereo.paper.singular_share"), 0.0);
  EXPECT_EQ(m.at("vstereo.paper.count"), m.at("vstereo.frame_pairs"));
  EXPECT_LT(m.at("vstereo.paper.position_error_m.mean"), 0.25);
  EXPECT_LT(m.at("vstereo.lsq.position_error_m.mean"), 0.005);
}

TEST(VStereoRendered, TableOneItsLastColumnIsWithinHalfThePapers) {
  // vstereo_grid's last 9.6 s: the ball at L = 1.8 m, Z = 0 .. 0.7 m, three azimuths each, two
  // frame pairs per position, rendered as the scenario renders (4 cube texels per pixel, 4 x 4
  // rays). The issue's target for the cells where the 3 px ball is hardest: seen, and at most
  // half the paper's horizontal error (docs/results/vstereo.md, Table 1).
  runner::Scenario s = runner::LoadScenarioFile(testing::Source("scenarios/vstereo_grid.yaml"), testing::FullRegistry());
  std::vector<Eigen::Vector3d>& placements = s.ball.placements;
  ASSERT_EQ(placements.size(), 9u * 8u * 3u);  // L outermost: the last 24 are L = 1.8 m
  placements.erase(placements.begin(), placements.end() - 24);
  s.ball.position = placements.front();
  runner::SetDuration(&s, 24 * s.ball.placement_period, "test");
  s.expect.clear();
  const runner::RunResult r = runner::RunScenario(s);
  const auto& m = r.metrics;
  EXPECT_EQ(m.at("vstereo.nan_count"), 0.0);
  EXPECT_EQ(m.at("vstereo.grid.cells_seen"), 8.0);
  const double paper_h[] = {49.2, 46.1, 32.6, 53.7, 43.4, 36.4, 25.9, 40.5};  // Z = 0 .. 700 mm
  for (int k = 0; k < 8; ++k) {
    const std::string cell = "vstereo.grid.L1800_Z" + std::to_string(100 * k);
    ASSERT_EQ(m.count(cell + ".horizontal_error_mm"), 1u) << cell;
    EXPECT_LT(m.at(cell + ".horizontal_error_mm"), 0.5 * paper_h[k]) << cell;
  }
}

// A decalibrated rig (fixed errors: each camera's centre moved and its mount turned about the
// common axis; mirrors aligned) looking at the ball held at L = 1.0 and 1.8 m, Z = 0 and 0.3 m,
// three azimuths; `calibration` adds the stages' keys of the calibration in the loop.
// `tilted`: the mounts also rolled and pitched and the mirrors tilted (elevation errors), and
// `elevations` the localization's elevation_pairs (with the other calibration).
std::string DecalibratedRig(bool calibration, bool tilted = false, bool elevations = false) {
  return std::string() + R"(
world: vertical_stereo_field
duration: 4.8
seed: 5
robots:
  - name: stereo_robot
    team: cyan
    start: {position: [0.0, 0.0], yaw_deg: 0}
    cameras:
      - {name: lower, file: cameras/vertical_stereo_lower.yaml, pose: {position: [0, 0, 0.40]}, rate_hz: 10,
         sensor: {noise_sigma: 2.5, blur_sigma: 0.5}, truth: {centre_px: [1.2, -0.7], )" +
         (tilted ? "mirror_tilt_deg: [0.4, 0.2], mount: {rotate_deg: [0.4, -0.3, -0.3]}" : "mount: {rotate_deg: [0, 0, -0.3]}") +
         R"(}}
      - {name: upper, file: cameras/vertical_stereo_upper.yaml, pose: {position: [0, 0, 0.70]}, rate_hz: 10,
         sensor: {noise_sigma: 2.5, blur_sigma: 0.5}, truth: {centre_px: [-0.8, 0.9], )" +
         (tilted ? "mirror_tilt_deg: [-0.3, 0.5], mount: {rotate_deg: [-0.3, 0.4, 0.5]}" : "mount: {rotate_deg: [0, 0, 0.5]}") +
         R"(}}
    perception: {type: vstereo, colours: colours/vstereo.yaml)" +
         (calibration ? ", centre_frames: 10" : "") + R"(}
    localization: {type: vstereo, obstacle_pose: odometry)" +
         (calibration ? ", azimuth_pairs: 10" : "") + (elevations ? ", elevation_pairs: 10" : "") + R"(}
    controller: {type: scripted, commands: [{t: 0}]}
ball:
  radius: 0.075
  placements:
    every_s: 0.4
    settle_s: 0.15
    hold: true
    grid: {L: [1.0, 1.8, 0.8], Z: [0.0, 0.3, 0.3], azimuths_deg: [0, 90, -90], robot: stereo_robot, camera: lower}
grid_metrics:
  - {name: vstereo.grid, estimate: vstereo.obstacle, robot: stereo_robot, camera: lower, L: [1.0, 1.8, 0.8], Z: [0.0, 0.3, 0.3]}
)";
}

TEST(VStereoRendered, TheCalibrationInTheLoopMatchesWhatTheDecalibratedRigDoesNot) {
  const auto run = [](bool calibration) {
    return runner::RunScenario(runner::LoadScenarioFile(
                                   omnisim::testing::WriteTempFile("vstereo_decalibrated.yaml", DecalibratedRig(calibration)),
                                   FullRegistry()))
        .metrics;
  };
  const auto without = run(false), with = run(true);
  for (const auto* m : {&without, &with}) {
    std::printf("%s: cells %.0f, matches %.0f, mean horizontal error %.1f mm\n", m == &with ? "with" : "without",
                m->at("vstereo.grid.cells_seen"), m->at("vstereo.matches"),
                m->count("vstereo.grid.mean_horizontal_error_mm") ? m->at("vstereo.grid.mean_horizontal_error_mm") : -1.0);
  }
  for (const char* k : {"vstereo.calibration.centre_shift_px.lower.x", "vstereo.calibration.centre_shift_px.lower.y",
                        "vstereo.calibration.centre_shift_px.upper.x", "vstereo.calibration.centre_shift_px.upper.y",
                        "vstereo.calibration.relative_azimuth_deg", "vstereo.calibration.relative_azimuth_cos_deg",
                        "vstereo.calibration.relative_azimuth_sin_deg"}) {
    std::printf("  %s = %.4f\n", k, with.at(k));
  }
  EXPECT_EQ(without.count("vstereo.calibration.centre_frames.lower"), 0u);
  EXPECT_EQ(with.at("vstereo.calibration.centre_frames.lower"), 10.0);
  EXPECT_EQ(with.at("vstereo.calibration.centre_frames.upper"), 10.0);
  EXPECT_EQ(with.at("vstereo.calibration.azimuth_pairs"), 10.0);
  // The centres: the truth's shifts (aligned mirrors: the disc's centre is the principal point).
  EXPECT_NEAR(with.at("vstereo.calibration.centre_shift_px.lower.x"), 1.2, 0.1);
  EXPECT_NEAR(with.at("vstereo.calibration.centre_shift_px.lower.y"), -0.7, 0.1);
  EXPECT_NEAR(with.at("vstereo.calibration.centre_shift_px.upper.x"), -0.8, 0.1);
  EXPECT_NEAR(with.at("vstereo.calibration.centre_shift_px.upper.y"), 0.9, 0.1);
  // The upper camera turned 0.8 degrees further than the lower: its azimuths 0.8 degrees less.
  EXPECT_NEAR(with.at("vstereo.calibration.relative_azimuth_deg"), -0.8, 0.1);
  EXPECT_NEAR(with.at("vstereo.calibration.relative_azimuth_cos_deg"), 0.0, 0.15);
  EXPECT_NEAR(with.at("vstereo.calibration.relative_azimuth_sin_deg"), 0.0, 0.15);
  // Without it the radial match pairs a third of the frame pairs' balls, wrongly placed
  // (measured: 16 matches, 258 mm); with it every pair's ball, to 23 mm (48 matches).
  EXPECT_EQ(with.at("vstereo.grid.cells_seen"), 4.0);
  EXPECT_EQ(with.at("vstereo.matches"), with.at("vstereo.frame_pairs"));
  EXPECT_LT(without.at("vstereo.matches"), 0.5 * with.at("vstereo.matches"));
  EXPECT_GT(without.at("vstereo.grid.mean_horizontal_error_mm"), 100.0);
  EXPECT_LT(with.at("vstereo.grid.mean_horizontal_error_mm"), 40.0);
  EXPECT_EQ(with.at("vstereo.nan_count"), 0.0);
}

TEST(VStereoRendered, TheElevationsFromThePostsTopsTakeTheTiltsOutOfEquationOne) {
  const auto run = [](bool elevations) {
    return runner::RunScenario(runner::LoadScenarioFile(omnisim::testing::WriteTempFile(
                                                            "vstereo_tilted.yaml", DecalibratedRig(true, true, elevations)),
                                                        FullRegistry()))
        .metrics;
  };
  const auto without = run(false), with = run(true);
  for (const auto* m : {&without, &with}) {
    std::printf("%s elevation_pairs: cells %.0f, matches %.0f, mean horizontal error %.1f mm\n",
                m == &with ? "with" : "without", m->at("vstereo.grid.cells_seen"), m->at("vstereo.matches"),
                m->count("vstereo.grid.mean_horizontal_error_mm") ? m->at("vstereo.grid.mean_horizontal_error_mm") : -1.0);
  }
  for (const char* k : {"lower", "upper"}) {
    for (const char* term : {"_deg.", "_cos_deg.", "_sin_deg."}) {
      const std::string name = std::string("vstereo.calibration.elevation") + term + k;
      std::printf("  %s = %.4f\n", name.c_str(), with.at(name));
    }
    EXPECT_EQ(with.at(std::string("vstereo.calibration.elevation_pairs.") + k), 10.0) << k;
  }
  EXPECT_EQ(without.count("vstereo.calibration.elevation_pairs.lower"), 0u);
  // The tilts (0.5 degrees of mount, 0.45 to 0.6 of mirror per camera) put the ball several
  // degrees of parallax off at 1.8 m; the posts' tops take them out (measured in the report).
  EXPECT_EQ(with.at("vstereo.grid.cells_seen"), 4.0);
  EXPECT_GT(without.at("vstereo.grid.mean_horizontal_error_mm"), 60.0);
  EXPECT_LT(with.at("vstereo.grid.mean_horizontal_error_mm"), 0.5 * without.at("vstereo.grid.mean_horizontal_error_mm"));
  EXPECT_EQ(with.at("vstereo.nan_count"), 0.0);
}

TEST(VStereoRendered, TheObstaclesWholeRun) {
  // vstereo_obstacles whole (16 s, two seconds of rendering at 256 x 240): the ball on its stand,
  // the robot standing behind the dark person-sized cylinder, the person (found once the robot
  // has passed it: nearer, its foot lies in the floor the robot's own body hides), a robot
  // crossing, each matched to the truth per object. docs/results/vstereo.md has the figures.
  const runner::Scenario s = testing::ShippedShortened("vstereo_obstacles", 16.0);
  const runner::RunResult r = runner::RunScenario(s);
  const auto& m = r.metrics;
  EXPECT_EQ(m.at("vstereo.nan_count"), 0.0);
  EXPECT_GE(m.at("vstereo.objects_run.frames"), 159.0);
  EXPECT_GE(m.at("vstereo.objects_run.ball.detection_rate"), 0.8);
  EXPECT_LT(m.at("vstereo.objects_run.ball.position_error_m.mean"), 0.05);
  EXPECT_GT(m.at("vstereo.objects_run.person.detected"), 0.0);
  EXPECT_LT(m.at("vstereo.objects_run.person.position_error_m.mean"), 0.15);
  EXPECT_GT(m.at("vstereo.objects_run.behind.hidden"), 0.0);  // behind the person at the start
  EXPECT_LT(m.at("vstereo.objects_run.false_per_frame"), 1.0);
  EXPECT_GT(m.at("vstereo.other_obstacles"), 0.0);
}

TEST(VStereoRendered, TheDriveItsFirstSeconds) {
  // vstereo_drive's first 4 s: from (-1.5, 0) towards the ball on its stand at (0, 0), 1.5 to
  // 0.5 m ahead, seen by both cameras (Z = 0.3 m: Table 1's common view from L = 0.6 m on).
  const runner::Scenario s = testing::ShippedShortened("vstereo_drive", 4.0);
  const runner::RunResult r = runner::RunScenario(s);
  const auto& m = r.metrics;
  EXPECT_EQ(m.at("vstereo.nan_count"), 0.0);
  EXPECT_GE(m.at("vstereo.frame_pairs"), 39.0);
  EXPECT_EQ(m.at("vstereo.unpaired_frames"), 0.0);
  EXPECT_GE(m.at("vstereo.obstacle.count"), 30.0);
  EXPECT_LT(m.at("vstereo.obstacle.position_error_m.mean"), 0.08);
  EXPECT_LT(m.at("vstereo.fused.position_error_m.mean"), 0.03);
  EXPECT_LT(m.at("vstereo.lsq.position_error_m.mean"), 0.03);
  EXPECT_GT(m.at("control.distance_m"), 0.5);
  // The runner's approach metrics against the truth rows (every 10 ms; the metrics see every
  // 1 ms step, so they may only be closer): the robot's centre to the ball's, and the end.
  double closest = 1e9;
  Eigen::Vector2d last = Eigen::Vector2d::Zero();
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();
  for (const runner::TruthRow& row : r.truth) {
    if (r.entities[static_cast<std::size_t>(row.entity)] == "ball") ball = Eigen::Vector2d(row.x, row.y);
  }
  for (const runner::TruthRow& row : r.truth) {
    if (r.entities[static_cast<std::size_t>(row.entity)] != "stereo_robot") continue;
    last = Eigen::Vector2d(row.x, row.y);
    closest = std::min(closest, (last - ball).norm());
  }
  EXPECT_NEAR(m.at("vstereo.drive.final_error_m"), (last - Eigen::Vector2d(1.5, 0.0)).norm(), 0.005);
  EXPECT_LE(m.at("vstereo.drive.min_centre_distance_m"), closest + 1e-9);
  EXPECT_GT(m.at("vstereo.drive.min_centre_distance_m"), closest - 0.005);
  EXPECT_NEAR(m.at("vstereo.drive.min_clearance_m"),
              m.at("vstereo.drive.min_centre_distance_m") - 0.075 - std::hypot(0.2, 0.2), 1e-9);
}

TEST(VStereoRendered, TheSingularDriveItsFarStart) {
  // vstereo_singular's first 4 s: from the centre towards (-1.0, 0.3), more than 1 m inside the
  // singular circle: eq. (2) and the least-squares pose both fix it.
  const runner::Scenario s = testing::ShippedShortened("vstereo_singular", 4.0);
  const runner::RunResult r = runner::RunScenario(s);
  const auto& m = r.metrics;
  EXPECT_EQ(m.at("vstereo.nan_count"), 0.0);
  EXPECT_LT(m.at("vstereo.paper.singular_share"), 0.05);
  EXPECT_LT(m.at("vstereo.lsq.off_circle.position_error_m.mean"), 0.03);
  EXPECT_EQ(m.count("vstereo.lsq.on_circle.count"), 0u);
  EXPECT_LT(m.at("vstereo.fused.position_error_m.mean"), 0.03);
}

}  // namespace
}  // namespace omnisim::pipelines
