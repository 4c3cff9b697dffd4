// Sweep files: strict reading (FILE:LINE: KEY: RULE), the jobs a sampling plans, and each job's
// resolved scenario (docs/sweeps.md).
#include "omnisim/sweep/sweep_file.h"
#include "omnisim/sweep/sweep_folder.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "omnisim/config/input_error.h"
#include "omnisim/runner/scenario.h"
#include "omnisim/scene/world_file.h"

namespace omnisim::sweep {
namespace {

namespace fs = std::filesystem;

// The test's own folder: ctest runs the tests of this program in parallel processes.
fs::path Folder() {
  const fs::path dir = fs::path(::testing::TempDir()) / "omnisim_sweep_file" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(dir);
  return dir;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Folder() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::string Source(const std::string& relative) { return std::string(OMNISIM_SOURCE_DIR) + "/" + relative; }

// The error LoadSweepFile throws for `text`, as "LINE: KEY: RULE".
config::InputError ErrorOf(const std::string& text) {
  const std::string file = Write("bad.yaml", text);
  try {
    LoadSweepFile(file);
  } catch (const config::InputError& e) {
    EXPECT_EQ(e.file(), file);
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return config::InputError("", 0, "", "");
}

const char* kScenario = "scenario: " OMNISIM_SOURCE_DIR "/scenarios/waypoint_odometry.yaml\n";

TEST(SweepFile, TheSmallestSweepIsAScenarioAndItsSeeds) {
  const SweepFile s = LoadSweepFile(Write("small.yaml", "scenario: waypoint_odometry\nseeds: [1, 2, 3, 4, 5, 6]\n"));
  EXPECT_EQ(fs::path(s.scenario), fs::path(Source("scenarios/waypoint_odometry.yaml")).lexically_normal());
  const std::vector<Job> jobs = PlanJobs(s);
  ASSERT_EQ(jobs.size(), 6u);
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    EXPECT_EQ(jobs[j].cell, 0u);
    EXPECT_EQ(*jobs[j].seed, j + 1);
  }
  const JobFiles files = ResolveJob(s, jobs[3]);
  EXPECT_NE(files.scenario.find("\nseed: 4\n"), std::string::npos) << files.scenario;
  const runner::Scenario scenario = runner::LoadScenarioString(files.scenario, Write("job.yaml", files.scenario));
  EXPECT_EQ(scenario.seed, 4u);
}

TEST(SweepFile, ASeedRangeIsInclusive) {
  const SweepFile s = LoadSweepFile(Write("range.yaml", std::string(kScenario) + "seeds: {from: 3, to: 7}\n"));
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{3, 4, 5, 6, 7}));
}

TEST(SweepFile, AGridCrossesTheAxesFirstSlowestThenTheSeeds) {
  const SweepFile s = LoadSweepFile(Write("grid.yaml", std::string(kScenario) +
                                                           "seeds: [1, 2]\n"
                                                           "axes:\n"
                                                           "  duration: [2, 3]\n"
                                                           "  robots.r1.controller.speed: {from: 0.5, to: 1.5, step: 0.5}\n"));
  const std::vector<Job> jobs = PlanJobs(s);
  ASSERT_EQ(jobs.size(), 12u);
  EXPECT_EQ(s.axes[1].values, (std::vector<std::string>{"0.5", "1", "1.5"}));
  EXPECT_EQ(jobs[0].values, (std::vector<std::string>{"2", "0.5"}));
  EXPECT_EQ(jobs[1].values, (std::vector<std::string>{"2", "0.5"}));
  EXPECT_EQ(*jobs[1].seed, 2u);
  EXPECT_EQ(jobs[2].values, (std::vector<std::string>{"2", "1"}));
  EXPECT_EQ(jobs[2].cell, 1u);
  EXPECT_EQ(jobs[11].values, (std::vector<std::string>{"3", "1.5"}));
  EXPECT_EQ(jobs[11].cell, 5u);
  const JobFiles files = ResolveJob(s, jobs[11]);
  const runner::Scenario scenario = runner::LoadScenarioString(files.scenario, Write("job.yaml", files.scenario));
  EXPECT_EQ(scenario.duration, 3.0);
  EXPECT_EQ(scenario.seed, 2u);
}

TEST(SweepFile, OneAtATimeRunsTheBaseThenEachAxisAloneAtTheBasesOtherValues) {
  const SweepFile s = LoadSweepFile(Write("oat.yaml", std::string(kScenario) +
                                                          "seeds: [1, 2]\n"
                                                          "axes:\n"
                                                          "  duration: [2, 3]\n"
                                                          "  robots.r1.controller.speed: [0.5]\n"
                                                          "sampling: one_at_a_time\n"));
  EXPECT_EQ(s.sampling, Sampling::kOneAtATime);
  const std::vector<Job> jobs = PlanJobs(s);
  ASSERT_EQ(jobs.size(), 8u);  // (1 base + 2 + 1) cells x 2 seeds
  EXPECT_EQ(jobs[0].values, (std::vector<std::string>{"", ""}));
  EXPECT_EQ(jobs[1].cell, 0u);
  EXPECT_EQ(jobs[2].values, (std::vector<std::string>{"2", ""}));
  EXPECT_EQ(jobs[4].values, (std::vector<std::string>{"3", ""}));
  EXPECT_EQ(jobs[6].values, (std::vector<std::string>{"", "0.5"}));
  EXPECT_EQ(jobs[7].cell, 3u);
  const runner::Scenario base_scenario =
      runner::LoadScenarioFile(Source("scenarios/waypoint_odometry.yaml"));
  // The base job is the scenario as written (its seed replaced).
  const JobFiles base = ResolveJob(s, jobs[0]);
  const runner::Scenario b = runner::LoadScenarioString(base.scenario, Write("base.yaml", base.scenario));
  EXPECT_EQ(b.duration, base_scenario.duration);
  EXPECT_EQ(b.seed, 1u);
  // The speed's job keeps the base's duration.
  const JobFiles speed = ResolveJob(s, jobs[7]);
  const runner::Scenario v = runner::LoadScenarioString(speed.scenario, Write("speed.yaml", speed.scenario));
  EXPECT_EQ(v.duration, base_scenario.duration);
  EXPECT_NE(speed.scenario.find("0.5"), std::string::npos);
  // An interval has no values to take one at a time.
  const config::InputError e = ErrorOf(std::string(kScenario) +
                                       "axes:\n  duration: {min: 1, max: 2}\nsampling: one_at_a_time\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("one at a time"), std::string::npos) << e.what();
}

TEST(SweepFile, ListElementsAreNamedByTheirNameOrIndex) {
  const SweepFile s = LoadSweepFile(Write("list.yaml", std::string(kScenario) +
                                                           "axes:\n"
                                                           "  robots.r1.start.position.1: [-0.5]\n"
                                                           "  robots.0.controller.waypoints.2.position: [[-2.0, 0.8]]\n"
                                                           "  expect.localization.position_error_m.max.max: [0.7]\n"));
  const JobFiles files = ResolveJob(s, PlanJobs(s).at(0));
  const runner::Scenario scenario = runner::LoadScenarioString(files.scenario, Write("job.yaml", files.scenario));
  EXPECT_EQ(scenario.robots.at(0).spec.initial_world_T_robot.y, -0.5);
  EXPECT_NE(files.scenario.find("[-2.0, 0.8]"), std::string::npos) << files.scenario;
  EXPECT_NE(files.scenario.find("localization.position_error_m.max: {max: 0.7}"), std::string::npos) << files.scenario;
}

TEST(SweepFile, APathThatNamesNoKeyIsAnErrorAtItsLine) {
  config::InputError e = ErrorOf(std::string(kScenario) + "seeds: [1]\naxes:\n  robots.r2.start.position.1: [0]\n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "axes.robots.r2.start.position.1");
  EXPECT_NE(e.rule().find("no element named 'r2' (names: r1"), std::string::npos) << e.what();
  e = ErrorOf(std::string(kScenario) + "axes:\n  robots.r1.controller.waypoints.9.position: [[0, 0]]\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.rule().find("robots[0].controller.waypoints is a list of 4"), std::string::npos) << e.what();
  e = ErrorOf(std::string(kScenario) + "axes:\n  duration.x: [1]\n");
  EXPECT_NE(e.rule().find("holds a single value"), std::string::npos) << e.what();
  e = ErrorOf(std::string(kScenario) + "axes:\n  robots.r1.start.position.7: [1]\n");
  EXPECT_NE(e.rule().find("an index from 0 to 1"), std::string::npos) << e.what();
}

TEST(SweepFile, AKeyTheScenarioLeavesToItsDefaultIsAdded) {
  const SweepFile s = LoadSweepFile(Write("adds.yaml", std::string(kScenario) +
                                                           "axes:\n  robots.r1.odometry.wheel_radius_scale: [1.01]\n"
                                                           "  robots.r1.limits.max_speed: [2.0]\n"));
  EXPECT_TRUE(s.axes[0].adds);
  EXPECT_EQ(s.axes[1].matched, "robots[0].limits.max_speed");
  const JobFiles files = ResolveJob(s, PlanJobs(s).at(0));
  EXPECT_NE(files.scenario.find("      wheel_radius_scale: 1.01\n"), std::string::npos) << files.scenario;
  EXPECT_NE(files.scenario.find("    limits:\n      max_speed: 2.0\n"), std::string::npos) << files.scenario;
  const runner::Scenario scenario = runner::LoadScenarioString(files.scenario, Write("job.yaml", files.scenario));
  EXPECT_EQ(scenario.robots.at(0).spec.limits.max_speed, 2.0);
}

TEST(SweepFile, UnknownKeysWrongTypesAndBrokenRulesAreErrors) {
  config::InputError e = ErrorOf(std::string(kScenario) + "seed: [1]\n");
  EXPECT_EQ(e.key(), "seed");
  EXPECT_NE(e.rule().find("unknown key"), std::string::npos);
  e = ErrorOf(std::string(kScenario) + "seeds: [1, 2.5]\n");
  EXPECT_EQ(e.key(), "seeds[1]");
  e = ErrorOf(std::string(kScenario) + "seeds: [1, 1]\n");
  EXPECT_NE(e.rule().find("listed twice"), std::string::npos);
  e = ErrorOf(std::string(kScenario) + "axes: {duration: {min: 1, max: 2}}\n");
  EXPECT_NE(e.rule().find("has no grid"), std::string::npos) << e.what();
  e = ErrorOf(std::string(kScenario) + "axes: {duration: [2]}\nsampling: {random: 4}\n");
  EXPECT_EQ(e.key(), "sampling.seed");
  EXPECT_EQ(e.line(), 3);
  e = ErrorOf(std::string(kScenario) + "axes: {duration: [2]}\nsampling: sobol\n");
  EXPECT_EQ(e.key(), "sampling");
  e = ErrorOf(std::string(kScenario) + "axes: {robots.r1.start: [{position: [0, 0]}], robots.r1.start.yaw_deg: [1]}\n");
  EXPECT_NE(e.rule().find("overlaps the axis robots.r1.start"), std::string::npos) << e.what();
  e = ErrorOf("scenario: no_such_scenario\n");
  EXPECT_EQ(e.key(), "scenario");
  e = ErrorOf(std::string(kScenario) + "axes: {duration: []}\n");
  EXPECT_EQ(e.key(), "axes.duration");
}

TEST(SweepFile, RandomSamplingIsSeededAndStaysInItsInterval) {
  const std::string axes = "axes:\n  duration: {min: 2, max: 4}\n  robots.r1.controller.speed: [0.5, 1.0, 1.5]\n";
  const SweepFile a = LoadSweepFile(Write("r1.yaml", std::string(kScenario) + axes + "sampling: {random: 50, seed: 7}\n"));
  const SweepFile b = LoadSweepFile(Write("r2.yaml", std::string(kScenario) + axes + "sampling: {random: 50, seed: 7}\n"));
  const SweepFile c = LoadSweepFile(Write("r3.yaml", std::string(kScenario) + axes + "sampling: {random: 50, seed: 8}\n"));
  const std::vector<Job> ja = PlanJobs(a), jb = PlanJobs(b), jc = PlanJobs(c);
  ASSERT_EQ(ja.size(), 50u);
  std::set<std::string> speeds;
  bool differs = false;
  for (std::size_t k = 0; k < ja.size(); ++k) {
    EXPECT_EQ(ja[k].values, jb[k].values);
    differs = differs || ja[k].values != jc[k].values;
    const double d = std::stod(ja[k].values[0]);
    EXPECT_GE(d, 2.0);
    EXPECT_LT(d, 4.0);
    EXPECT_EQ(std::stod(ja[k].values[0]), d);  // the text reads back as the drawn double
    speeds.insert(ja[k].values[1]);
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(speeds, (std::set<std::string>{"0.5", "1.0", "1.5"}));
}

TEST(SweepFile, ALatinHypercubeHitsEveryStratumOfEveryAxisOnce) {
  const SweepFile s = LoadSweepFile(Write("lhs.yaml", std::string(kScenario) +
                                                          "axes:\n  duration: {min: 2, max: 4}\n"
                                                          "  robots.r1.controller.speed: {min: 0.5, max: 1.5}\n"
                                                          "seeds: [1, 2]\n"
                                                          "sampling: {latin_hypercube: 20, seed: 3}\n"));
  const std::vector<Job> jobs = PlanJobs(s);
  ASSERT_EQ(jobs.size(), 40u);
  for (std::size_t a = 0; a < 2; ++a) {
    const double lo = a == 0 ? 2.0 : 0.5;
    std::vector<int> hits(20, 0);
    for (std::size_t j = 0; j < jobs.size(); j += 2) {
      const int stratum = static_cast<int>((std::stod(jobs[j].values[a]) - lo) / 2.0 * 20.0 / (a == 0 ? 1.0 : 0.5));
      ASSERT_GE(stratum, 0);
      ASSERT_LT(stratum, 20);
      ++hits[static_cast<std::size_t>(stratum)];
    }
    EXPECT_EQ(hits, std::vector<int>(20, 1)) << "axis " << a;
  }
}

TEST(SweepFile, ACameraFilesKeyIsChangedInTheJobsOwnCopy) {
  const std::string scenario = Write("with_camera.yaml",
                                     "world: robocup_msl_2004\nduration: 1\n"
                                     "robots:\n  - name: r1\n    team: cyan\n    start: {position: [0, 0]}\n"
                                     "    cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, rate_hz: 5,\n"
                                     "               pose: {position: [0, 0, 0.8]}, sensor: {noise_sigma: 1.0}}]\n"
                                     "    controller: {type: scripted, commands: [{t: 0, vx: 0}]}\n");
  const SweepFile s = LoadSweepFile(Write("camera.yaml", "scenario: with_camera.yaml\n"
                                                             "axes:\n"
                                                             "  robots.r1.cameras.omni.file.mirror.a: [0.026, 0.030]\n"
                                                             "  robots.r1.cameras.omni.sensor.noise_sigma: [2.5]\n"));
  EXPECT_EQ(s.scenario, scenario);
  const std::vector<Job> jobs = PlanJobs(s);
  ASSERT_EQ(jobs.size(), 2u);
  const JobFiles files = ResolveJob(s, jobs[1]);
  ASSERT_EQ(files.cameras.size(), 1u);
  const auto& [name, text] = *files.cameras.begin();
  EXPECT_EQ(name, "robots.r1.cameras.omni.file.yaml");
  EXPECT_NE(text.find("mirror: {a: 0.030, b: 0.023"), std::string::npos) << text;
  EXPECT_NE(files.scenario.find("file: " + name), std::string::npos) << files.scenario;
  const fs::path job = Folder() / "camera_job";
  fs::create_directories(job);
  std::ofstream(job / name, std::ios::binary) << text;
  std::ofstream(job / "scenario.yaml", std::ios::binary) << files.scenario;
  const runner::Scenario loaded = runner::LoadScenarioFile((job / "scenario.yaml").string());
  const auto& mount = loaded.robots.at(0).cameras.at(0);
  EXPECT_EQ(mount.camera->sensor.noise_sigma, 2.5);
  EXPECT_EQ(fs::path(mount.file).filename(), name);
  // A key the camera file lacks is named with the file.
  const config::InputError e = ErrorOf("scenario: with_camera.yaml\naxes:\n  robots.r1.cameras.omni.file.mirror.c: [1]\n");
  EXPECT_NE(e.rule().find("names no key of the camera file"), std::string::npos) << e.what();
  EXPECT_NE(e.rule().find("has no key 'c' (keys: a, b, rim_radius, blind_radius)"), std::string::npos) << e.what();
}

TEST(SweepFile, FilesRelativeToTheScenariosFolderStayTheSameFiles) {
  const fs::path dir = Folder() / "own_folder";
  fs::create_directories(dir);
  fs::copy_file(Source("cameras/default_hyperbolic.yaml"), dir / "my_camera.yaml", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "s.yaml", std::ios::binary)
      << "world: robocup_msl_2004\nduration: 1\n"
         "robots:\n  - name: r1\n    team: cyan\n    start: {position: [0, 0]}\n"
         "    cameras: [{name: omni, file: my_camera.yaml, pose: {position: [0, 0, 0.8]}}]\n"
         "    controller: {type: scripted, commands: [{t: 0, vx: \"0\"}]}\n";
  const SweepFile s = LoadSweepFile(Write("own.yaml", "scenario: own_folder/s.yaml\nseeds: [2]\n"));
  const JobFiles files = ResolveJob(s, PlanJobs(s).at(0));
  EXPECT_NE(files.scenario.find("file: " + (dir / "my_camera.yaml").string()), std::string::npos) << files.scenario;
  EXPECT_NE(files.scenario.find("world: robocup_msl_2004"), std::string::npos);
  EXPECT_NE(files.scenario.find("vx: \"0\""), std::string::npos) << "a quoted string stays quoted";
}

}  // namespace
}  // namespace omnisim::sweep

namespace omnisim::sweep {
namespace {

// The plan loads every job's scenario with one runner::WorldCache (sweep_folder.cpp): each job
// gets the world as its file has it, its own `props:` added to its own copy.
TEST(SweepPlan, AWorldLoadedOnceGivesEveryJobTheFilesWorldAndOnlyItsOwnProps) {
  const std::string file = std::string(OMNISIM_SOURCE_DIR) + "/tests/sweep/data/plan/base.yaml";
  const runner::Scenario alone = runner::LoadScenarioFile(file);
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  runner::WorldCache worlds;
  for (int job = 0; job < 3; ++job) {
    const runner::Scenario s = runner::LoadScenarioString(text, file, runner::ScenarioOverrides{}, &worlds);
    EXPECT_EQ(s.world.primitives.size(), alone.world.primitives.size()) << "job " << job;
    EXPECT_EQ(s.world.primitives.back().name, "stand");
    EXPECT_EQ(s.world.landmarks.goals.size(), alone.world.landmarks.goals.size());
  }
  ASSERT_EQ(worlds.size(), 1u);
  EXPECT_EQ(worlds.begin()->first, alone.world_file);
  EXPECT_EQ(worlds.begin()->second.primitives.size() + 1, alone.world.primitives.size()) << "the cache holds the file's world, without the props";
}

// The plan hands the worlds it read to the local engine's forked jobs (SweepFolder::worlds,
// cli/sweep_command.cpp): each world file once, as LoadScenarioFile reads it; a resumed folder,
// whose plan loads nothing, hands none (its jobs read their files).
TEST(SweepPlan, ThePlanHandsItsWorldsToTheJobsOnceEachAndNoneWhenResumed) {
  const SweepFile sweep = LoadSweepFile(Source("tests/sweep/data/plan/sweep.yaml"));
  const fs::path out = Folder() / "worlds_handed";
  fs::remove_all(out);
  const SweepFolder fresh = PrepareSweepFolder(sweep, out.string(), "omnisim");
  ASSERT_EQ(fresh.job_dirs.size(), 16u);
  ASSERT_EQ(fresh.worlds->size(), 2u);  // the axis's two worlds
  for (const auto& [file, world] : *fresh.worlds) {
    EXPECT_EQ(world.primitives.size(), scene::LoadWorldFile(file).primitives.size()) << file;
  }
  const SweepFolder resumed = PrepareSweepFolder(sweep, out.string(), "omnisim");
  EXPECT_EQ(resumed.job_dirs, fresh.job_dirs);
  EXPECT_TRUE(resumed.worlds->empty());
}

}  // namespace
}  // namespace omnisim::sweep
