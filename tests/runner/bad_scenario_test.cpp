// Malformed scenario files: each one stops loading with file, line, key and rule, through the
// library and through `omnisim run` (exit 2, nothing written).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "omnisim/config/input_error.h"
#include "omnisim/runner/scenario.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

namespace fs = std::filesystem;

// A valid scenario; each case replaces one piece of it.
const char* const kGood = R"(name: good
description: a valid scenario
world: robocup_msl_2004
duration: 2
seed: 3
physics: {time_step: 0.001, output_interval: 0.01}
robots:
  - name: r1
    team: cyan
    start: {position: [-2, 0], yaw_deg: 0}
    cameras:
      - {name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.8]}, rate_hz: 30}
    perception: {type: none}
    localization: {type: odometry}
    processing_time: 0.05
    controller: {type: waypoint, waypoints: [{position: [-1, 0]}]}
occluders:
  - {name: o1, team: magenta, start: {position: [2, 0]}, motion: {type: static}}
ball:
  position: [0, 1]
  kicks: [{t: 1, speed: 5, azimuth_deg: 180, elevation_deg: 30}]
expect:
  localization.position_error_m.max: {max: 1}
)";

std::string Replace(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << "case text not found: " << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

using testing::BadCase;

std::vector<BadCase> Cases() {
  return {
      {"unknown_top_key", Replace("seed: 3", "seed: 3\nsede: 4"), "sede", "unknown key"},
      {"missing_duration", Replace("duration: 2\n", ""), "duration", "missing required key"},
      {"duration_zero", Replace("duration: 2", "duration: 0"), "duration", "must lie in (0, 3600]"},
      {"duration_quoted", Replace("duration: 2", "duration: '2'"), "duration", "quoted string"},
      {"seed_negative", Replace("seed: 3", "seed: -1"), "seed", "must be >= 0"},
      {"seed_not_integer", Replace("seed: 3", "seed: 1.5"), "seed", "must be an integer"},
      {"face_bands_zero", Replace("seed: 3", "seed: 3\nrender: {face_bands: 0}"), "render.face_bands",
       "must be in [1, 8]"},
      {"motion_samples_zero", Replace("seed: 3", "seed: 3\nrender: {motion_samples: 0}"), "render.motion_samples",
       "must be in [1, 16]"},
      {"rolling_bands_one", Replace("seed: 3", "seed: 3\nrender: {rolling_bands: 1}"), "render.rolling_bands",
       "must be in [2, 64]"},
      {"shadows_not_a_bool", Replace("seed: 3", "seed: 3\nrender: {shadows: 3}"), "render.shadows",
       "must be true or false"},
      // The MSL world has no windows: asking for their daylight or reflections is an error.
      {"daylight_without_windows", Replace("seed: 3", "seed: 3\nrender: {daylight: true}"), "render.daylight",
       "has no illumination.daylight"},
      {"reflections_without_glass", Replace("seed: 3", "seed: 3\nrender: {reflections: true}"), "render.reflections",
       "has no reflections:"},
      {"unknown_world", Replace("world: robocup_msl_2004", "world: moon_base"), "world", "unknown world"},
      {"time_step_too_large", Replace("time_step: 0.001", "time_step: 0.05"), "physics.time_step",
       "must lie in [1e-05, 0.01]"},
      // Issue 19's rows: a step of 1e-300 asked for more steps than memory holds; a duration
      // shorter than one step ran and wrote an empty run.
      {"time_step_tiny", Replace("time_step: 0.001", "time_step: 1e-300"), "physics.time_step",
       "must lie in [1e-05, 0.01]"},
      {"duration_under_one_step", Replace("duration: 2", "duration: 1e-300"), "duration",
       "must be at least one physics time step (0.001 s)"},
      {"output_interval_not_multiple", Replace("output_interval: 0.01", "output_interval: 0.0125"),
       "physics.output_interval", "whole multiple of time_step"},
      {"unknown_kind", Replace("    team: cyan\n", "    kind: tank\n    team: cyan\n"), "robots[0].kind",
       "must be msl or guide"},
      {"missing_team", Replace("    team: cyan\n", ""), "robots[0].team", "missing required key"},
      {"duplicate_robot_names", Replace("name: o1", "name: r1"), "occluders[0].name", "used twice"},
      {"robots_overlap_at_start", Replace("start: {position: [2, 0]}", "start: {position: [-1.8, 0]}"),
       "occluders[0].start", "overlaps 'r1' at the start"},
      {"robot_named_like_world_object", Replace("name: o1", "name: carpet"), "occluders[0].name",
       "name of a world object"},
      {"camera_file_missing", Replace("cameras/default_hyperbolic.yaml", "cameras/nope.yaml"),
       "robots[0].cameras[0].file", "does not exist"},
      {"camera_rate_zero", Replace("rate_hz: 30", "rate_hz: 0"), "robots[0].cameras[0].rate_hz",
       "must lie in (0, 1000]"},
      {"camera_phase_too_late", Replace("rate_hz: 30}", "rate_hz: 30, phase_s: 0.05}"),
       "robots[0].cameras[0].phase_s", "must lie in [0, 1 / rate_hz)"},
      {"camera_pose_2d", Replace("position: [0, 0, 0.8]", "position: [0, 0]"),
       "robots[0].cameras[0].pose.position", "a list of 3 numbers"},
      {"unknown_controller", Replace("type: waypoint", "type: teleport"), "robots[0].controller.type",
       "unknown controller 'teleport'"},
      {"unknown_perception", Replace("type: none", "type: deep_magic"), "robots[0].perception.type",
       "unknown perception 'deep_magic'"},
      {"unknown_localization", Replace("type: odometry", "type: gps"), "robots[0].localization.type",
       "unknown localization 'gps'"},
      {"missing_controller", Replace("    controller: {type: waypoint, waypoints: [{position: [-1, 0]}]}\n", ""),
       "robots[0].controller", "missing required key"},
      {"waypoint_unknown_param", Replace("waypoints: [{position: [-1, 0]}]}", "waypoints: [{position: [-1, 0]}], sped: 2}"),
       "robots[0].controller.sped", "unknown key"},
      {"waypoint_list_empty", Replace("waypoints: [{position: [-1, 0]}]", "waypoints: []"),
       "robots[0].controller.waypoints", "at least one waypoint"},
      {"waypoint_speed_negative", Replace("waypoints: [{position: [-1, 0]}]}", "waypoints: [{position: [-1, 0]}], speed: -1}"),
       "robots[0].controller.speed", "must lie in (0, 10]"},
      {"processing_time_negative", Replace("processing_time: 0.05", "processing_time: -0.01"),
       "robots[0].processing_time", "must lie in [0, 10]"},
      {"kick_from_unknown_robot", Replace("elevation_deg: 30}", "elevation_deg: 30, from: r9}"),
       "ball.kicks[0].from", "unknown robot 'r9'"},
      {"kick_point_below_the_floor", Replace("elevation_deg: 30}", "elevation_deg: 30, from: [1, 0, -0.5]}"),
       "ball.kicks[0].from", "at least its radius"},
      {"kick_after_the_end", Replace("{t: 1, speed", "{t: 2.5, speed"), "ball.kicks[0].t",
       "must lie in [0, duration)"},
      {"kick_elevation_too_steep", Replace("elevation_deg: 30", "elevation_deg: 120"),
       "ball.kicks[0].elevation_deg", "must lie in [-90, 90]"},
      {"occluder_motion_unknown", Replace("motion: {type: static}", "motion: {type: teleport}"),
       "occluders[0].motion.type", "must be static, path, random_walk or follow"},
      {"expect_unknown_metric", Replace("localization.position_error_m.max: {max: 1}", "localisation.error: {max: 1}"),
       "expect.localisation.error", "unknown metric"},
      {"expect_min_above_max", Replace("{max: 1}", "{min: 2, max: 1}"),
       "expect.localization.position_error_m.max", "min (2) is above max (1)"},
      {"unknown_metric_group", Replace("expect:", "metrics: [localization, fun]\nexpect:"), "metrics",
       "unknown metric group 'fun'"},
      {"frames_every_zero", Replace("expect:", "frames: {every: 0}\nexpect:"), "frames.every", "must be >= 1"},
      {"odometry_scale_out_of_range", Replace("    processing_time: 0.05\n", "    processing_time: 0.05\n    odometry: {wheel_radius_scale: 0}\n"),
       "robots[0].odometry.wheel_radius_scale", "must lie in [0.5, 2]"},
      {"placements_with_start",
       Replace("    processing_time: 0.05\n", "    processing_time: 0.05\n    placements: {every_s: 0.5, poses: [{position: [-2, 0]}]}\n"),
       "robots[0].start", "drop 'start'"},
      {"placements_two_kinds",
       Replace("    start: {position: [-2, 0], yaw_deg: 0}\n",
               "    placements: {every_s: 0.5, poses: [{position: [-2, 0]}], random: {count: 3, min: [0, 0], max: [1, 1]}}\n"),
       "robots[0].placements", "exactly one of"},
      {"placements_too_many_for_duration",
       Replace("    start: {position: [-2, 0], yaw_deg: 0}\n",
               "    placements: {every_s: 0.5, grid: {min: [-3, -1], max: [-2, 1], step: 0.5}}\n"),
       "robots[0].placements", "need a duration above"},
      {"placements_grid_step_zero",
       Replace("    start: {position: [-2, 0], yaw_deg: 0}\n",
               "    placements: {every_s: 0.5, grid: {min: [-3, -1], max: [-2, 1], step: 0}}\n"),
       "robots[0].placements.grid.step", "must lie in (0, 100]"},
      // Issue 19: bodies, waypoints and areas off the world's floor (or at 1e300 m), a robot
      // inside a wall, and a placements grid from -1e300 to 1e300 m (undefined behaviour: a
      // float-to-int overflow) ran.
      {"robot_outside_the_world", Replace("start: {position: [-2, 0], yaw_deg: 0}", "start: {position: [-20, 0], yaw_deg: 0}"),
       "robots[0].start.position", "the start of 'r1' (-20, 0) is outside the world 'robocup_msl_2004': no ground under it"},
      {"robot_at_1e300", Replace("start: {position: [-2, 0], yaw_deg: 0}", "start: {position: [1e300, 0], yaw_deg: 0}"),
       "robots[0].start.position", "the start of 'r1' (1e+300, 0) is beyond +-10000 m"},
      {"robot_inside_a_wall", Replace("start: {position: [-2, 0], yaw_deg: 0}", "start: {position: [-9.95, 0], yaw_deg: 0}"),
       "robots[0].start.position", "'r1' stands inside the world object 'wall' at its start (-9.95, 0)"},
      {"occluder_inside_a_goal_post", Replace("start: {position: [2, 0]}", "start: {position: [6.0, 1.0]}"),
       "occluders[0].start.position", "'o1' stands inside the world object 'goal_yellow' at its start"},
      {"waypoint_at_1e300", Replace("waypoints: [{position: [-1, 0]}]", "waypoints: [{position: [-1, 1e300]}]"),
       "robots[0].controller.waypoints[0].position", "the waypoint (-1, 1e+300) is beyond +-10000 m"},
      {"occluder_path_waypoint_outside", Replace("motion: {type: static}", "motion: {type: path, waypoints: [{position: [2, 0]}, {position: [30, 0]}]}"),
       "occluders[0].motion.waypoints[1].position", "the waypoint (30, 0) is outside the world"},
      {"random_walk_area_at_1e300", Replace("motion: {type: static}", "motion: {type: random_walk, area: {min: [0, 0], max: [1e300, 1]}}"),
       "occluders[0].motion.area", "the random walk's area reaches (1e+300, 1), beyond +-10000 m"},
      {"placements_grid_at_1e300",
       Replace("    start: {position: [-2, 0], yaw_deg: 0}\n",
               "    placements: {every_s: 0.5, grid: {min: [-1e300, -1e300], max: [1e300, 1e300], step: 1}}\n"),
       "robots[0].placements.grid", "more than 10^6 poses"},
      {"placements_outside_the_world",
       Replace("    start: {position: [-2, 0], yaw_deg: 0}\n",
               "    placements: {every_s: 0.5, poses: [{position: [-2, 0]}, {position: [-2, 9]}]}\n"),
       "robots[0].placements", "placement 1 of 'r1' (-2, 9) is outside the world"},
      {"yaml_syntax", Replace("duration: 2", "duration: [2"), "", "invalid YAML"},
      // Issue 19: anchors and aliases are refused before any value is built (an alias bomb ran
      // for minutes at full CPU).
      {"yaml_alias_bomb", Replace("seed: 3", "seed: 3\nlols: {a: &a [x, x, x, x], b: &b [*a, *a, *a, *a], c: [*b, *b, *b, *b]}"),
       "lols.a", "an anchor '&a' is not allowed"},
      {"yaml_alias_of_a_camera", Replace("    cameras:\n      - {name: omni",
                                         "    cameras:\n      - &cam {name: omni"),
       "robots[0].cameras[0]", "an anchor '&cam' is not allowed"},
  };
}

TEST(BadScenario, TheGoodOneLoads) {
  EXPECT_NO_THROW(testing::LoadText(kGood, "good"));
  EXPECT_GE(Cases().size(), 15u);
}

TEST(BadScenario, EachCaseNamesFileLineKeyAndRule) { testing::ExpectLoadErrors("bad", Cases()); }

TEST(BadScenario, TheProgramExitsTwoAndWritesNothing) {
  for (const BadCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    const std::string file = omnisim::testing::WriteTempFile("bad_cli_" + c.name + ".yaml", c.text);
    const std::string out = testing::TempFolder("bad_out") + "/run";
    const omnisim::testing::CliResult r = omnisim::testing::RunOmnisim("run '" + file + "' --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(file + ":"), std::string::npos) << r.err;
    if (!c.key.empty()) {
      EXPECT_NE(r.err.find(": " + c.key + ": "), std::string::npos) << r.err;
    }
    EXPECT_NE(r.err.find(c.rule), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(fs::exists(out)) << "nothing is written for a bad scenario";
    for (const auto& entry : fs::directory_iterator(fs::path(out).parent_path())) {
      ADD_FAILURE() << "left behind: " << entry.path();
    }
  }
}

TEST(BadScenario, BadCommandLines) {
  struct Case {
    std::string args, message;
  };
  const std::string good = omnisim::testing::WriteTempFile("good_cli.yaml", kGood);
  for (const Case& c : std::vector<Case>{
           {"run", "expected a scenario"},
           {"run no_such_scenario", "no such scenario"},
           {"run '" + good + "' --seed -3", "--seed must be a whole number"},
           {"run '" + good + "' --duration 0", "--duration: duration: must lie in (0, 3600]"},
           {"run '" + good + "' --frobnicate", "unknown option '--frobnicate'"},
           {"run '" + good + "' --out", "--out needs a folder"},
           {"list extra", "takes no arguments"},
       }) {
    SCOPED_TRACE(c.args);
    const omnisim::testing::CliResult r = omnisim::testing::RunOmnisim(c.args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
}

TEST(BadScenario, AnOutputFolderThatIsNotARunsIsRefused) {
  const std::string good = omnisim::testing::WriteTempFile("good_cli2.yaml", kGood);
  const std::string out = testing::TempFolder("foreign");
  { std::ofstream(out + "/notes.txt") << "mine"; }
  const omnisim::testing::CliResult r =
      omnisim::testing::RunOmnisim("run '" + good + "' --duration 0.1 --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is neither empty nor a previous run's output"), std::string::npos) << r.err;
  EXPECT_EQ(testing::ReadFile(out + "/notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(out + "/truth.csv"));
}

// Issue 19's rows: an earlier run's folder whose frames/ holds a file of the user's, or where a
// path the run writes is the user's folder, was deleted whole by the replacement. Refused, and
// kept; a folder of only a run's files is still replaced.
TEST(BadScenario, AnEarlierRunsFolderHoldingAUsersFileIsRefusedAndKept) {
  const std::string good = omnisim::testing::WriteTempFile("good_cli3.yaml", kGood);
  struct Row {
    std::string name;
    std::string mine;     // the user's file, relative to the folder
    std::string foreign;  // what the message names
  };
  for (const Row& row : std::vector<Row>{{"frames_note", "frames/notes.txt", "frames/notes.txt"},
                                         {"frames_png", "frames/holiday.png", "frames/holiday.png"},
                                         {"folder_as_truth", "truth.csv/notes.txt", "truth.csv (not a plain file)"},
                                         {"folder_as_frame", "frames/r1.omni_000000.png/notes.txt",
                                          "frames/r1.omni_000000.png"}}) {
    SCOPED_TRACE(row.name);
    const std::string out = testing::TempFolder("earlier_" + row.name);
    fs::create_directories(out + "/frames");
    { std::ofstream(out + "/metrics.json") << "{}"; }
    { std::ofstream(out + "/frames/ids.json") << "{}"; }
    fs::create_directories(fs::path(out + "/" + row.mine).parent_path());
    { std::ofstream(out + "/" + row.mine) << "mine"; }
    const omnisim::testing::CliResult r =
        omnisim::testing::RunOmnisim("run '" + good + "' --duration 0.1 --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(out + ": --out: is neither empty nor a previous run's output (it holds '" + row.foreign + "'"),
              std::string::npos) << r.err;
    EXPECT_EQ(testing::ReadFile(out + "/" + row.mine), "mine");
    EXPECT_EQ(testing::ReadFile(out + "/metrics.json"), "{}");
  }
  // Only a run's own files: replaced.
  const std::string out = testing::TempFolder("earlier_own");
  fs::create_directories(out + "/frames");
  { std::ofstream(out + "/metrics.json") << "{}"; }
  { std::ofstream(out + "/frames/r1.omni_000000.png") << "png"; }
  { std::ofstream(out + "/frames/r1.omni_000000_ids.png") << "png"; }
  const omnisim::testing::CliResult r =
      omnisim::testing::RunOmnisim("run '" + good + "' --duration 0.1 --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(testing::ReadFile(out + "/metrics.json"), "{}");
  EXPECT_FALSE(fs::exists(out + "/frames"));
}

// `omnisim run --out .` in an empty folder ran and then failed to rename the current folder
// (exit 4, "Device or resource busy"): the run's files are moved into it instead.
TEST(BadScenario, OutDotInAnEmptyFolderWritesTheRunThere) {
  const std::string good = omnisim::testing::WriteTempFile("good_cli4.yaml", kGood);
  const std::string here = testing::TempFolder("out_dot");
  const std::string command = "cd '" + here + "' && '" + std::string(OMNISIM_BINARY) + "' run '" + good +
                              "' --duration 0.1 --no-progress --out . >/dev/null 2>'" + here + ".err'";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << testing::ReadFile(here + ".err");
  EXPECT_TRUE(fs::exists(here + "/metrics.json"));
  EXPECT_TRUE(fs::exists(here + "/truth.csv"));
  for (const auto& entry : fs::directory_iterator(here)) {
    EXPECT_NE(entry.path().filename().string().front(), '.') << "left behind: " << entry.path();
  }
  // Again, now that it holds a run: refused (the run would replace the current folder).
  const int again = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(again));
  EXPECT_EQ(WEXITSTATUS(again), 2);
  EXPECT_NE(testing::ReadFile(here + ".err").find("holds a previous run's output and the current folder"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(here + "/metrics.json"));
}

}  // namespace
}  // namespace omnisim::runner
