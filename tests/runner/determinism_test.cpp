// The same scenario and seed give byte-identical outputs (timing.* aside: wall-clock figures);
// a different seed changes the noise; `--seed N` is the file with `seed: N`.
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "omnisim/runner/outputs.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

namespace fs = std::filesystem;
using omnisim::testing::CliResult;
using omnisim::testing::RunOmnisim;
using omnisim::testing::WriteTempFile;

CliResult RunShort(const std::string& out, const std::string& extra = "") {
  // The whole scenario (0.1 s of wall time): its expect: thresholds hold, so exit 0.
  return RunOmnisim("run waypoint_odometry --out '" + out + "' " + extra);
}

TEST(Determinism, SameSeedGivesIdenticalFiles) {
  const std::string a = testing::TempFolder("det_a") + "/run", b = testing::TempFolder("det_b") + "/run";
  const CliResult ra = RunShort(a), rb = RunShort(b);
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  for (const char* file : {"truth.csv", "estimates.csv"}) {
    const std::string fa = testing::ReadFile(a + "/" + file);
    ASSERT_FALSE(fa.empty()) << file;
    EXPECT_TRUE(fa == testing::ReadFile(b + "/" + file)) << file << " differs";
  }
  const std::string ma = testing::ReadFile(a + "/metrics.json");
  EXPECT_NE(ma.find("\"timing.realtime_factor\""), std::string::npos);
  EXPECT_EQ(testing::WithoutTiming(ma), testing::WithoutTiming(testing::ReadFile(b + "/metrics.json")));
}

TEST(Determinism, DifferentSeedChangesTheNoise) {
  const std::string a = testing::TempFolder("seed_a") + "/run", b = testing::TempFolder("seed_b") + "/run";
  ASSERT_EQ(RunShort(a, "--seed 1").exit_code, 0);
  ASSERT_EQ(RunShort(b, "--seed 2").exit_code, 0);
  EXPECT_NE(testing::ReadFile(a + "/truth.csv"), testing::ReadFile(b + "/truth.csv"))
      << "the robot drives on noisy odometry: other noise, other true path";
  const testing::MetricsFile ma = testing::ParseMetricsJson(testing::ReadFile(a + "/metrics.json"));
  const testing::MetricsFile mb = testing::ParseMetricsJson(testing::ReadFile(b + "/metrics.json"));
  EXPECT_EQ(ma.seed, 1);
  EXPECT_EQ(mb.seed, 2);
  EXPECT_NE(ma.metrics.at("odometry.position_error_m.final"), mb.metrics.at("odometry.position_error_m.final"));
}

// Every file under `folder` (frames/ included), by its path relative to the folder.
std::map<std::string, std::string> FilesUnder(const std::string& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) {
      files[fs::relative(entry.path(), folder).string()] = testing::ReadFile(entry.path().string());
    }
  }
  return files;
}

// Random placements and random dark lamps, both drawn while the file loads; a ceiling camera
// whose frames show which lamps are dark. No timing group: metrics.json is deterministic whole.
std::string RandomlyPlacedGuide(int seed) {
  return R"(
name: seeded
world: museum_domus
duration: 2
seed: )" + std::to_string(seed) + R"(
lights_off: {share: 0.3}
robots:
  - name: guide
    kind: guide
    cameras: [{name: ceiling, file: cameras/gamallo_fisheye.yaml, pose: {position: [0, 0, 1.8]}, rate_hz: 1, phase_s: 0.5}]
    controller: {type: scripted, commands: [{t: 0}]}
    placements: {every_s: 1, random: {count: 2, min: [-5, -10], max: [25, 3]}}
metrics: [localization, control, odometry]
frames: {every: 1}
)";
}

TEST(Determinism, SeedOptionReproducesTheFileWithThatSeed) {
  const std::string file_1 = WriteTempFile("seeded_1.yaml", RandomlyPlacedGuide(1));
  const std::string file_2 = WriteTempFile("seeded_2.yaml", RandomlyPlacedGuide(2));
  // What is drawn at load time follows the override.
  const Scenario loaded_1 = LoadScenarioFile(file_1);
  ScenarioOverrides seed_2;
  seed_2.seed = 2;
  const Scenario overridden = LoadScenarioFile(file_1, seed_2);
  const Scenario loaded_2 = LoadScenarioFile(file_2);
  EXPECT_EQ(overridden.seed, 2u);
  EXPECT_EQ(overridden.lights_off.names, loaded_2.lights_off.names);
  EXPECT_NE(overridden.lights_off.names, loaded_1.lights_off.names);
  ASSERT_EQ(overridden.robots.at(0).placements.size(), 2u);
  EXPECT_EQ(overridden.robots[0].placements[1].x, loaded_2.robots.at(0).placements.at(1).x);
  EXPECT_NE(overridden.robots[0].placements[1].x, loaded_1.robots.at(0).placements.at(1).x);

  // And so does every output file, byte for byte.
  const std::string a = testing::TempFolder("seed_option") + "/run";
  const std::string b = testing::TempFolder("seed_file") + "/run";
  const std::string c = testing::TempFolder("seed_one") + "/run";
  const CliResult ra = RunOmnisim("run '" + file_1 + "' --seed 2 --no-progress --out '" + a + "'");
  const CliResult rb = RunOmnisim("run '" + file_2 + "' --no-progress --out '" + b + "'");
  const CliResult rc = RunOmnisim("run '" + file_1 + "' --seed 1 --no-progress --out '" + c + "'");
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  ASSERT_EQ(rc.exit_code, 0) << rc.err;
  const std::map<std::string, std::string> fa = FilesUnder(a), fb = FilesUnder(b), fc = FilesUnder(c);
  for (const char* f : {"truth.csv", "estimates.csv", "scored.csv", "metrics.json", "world.json",
                        "frames/guide.ceiling_000000.png", "frames/guide.ceiling_000001.png"}) {
    EXPECT_TRUE(fa.count(f)) << f;
  }
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name << " differs between --seed 2 and seed: 2";
  }
  EXPECT_EQ(testing::ParseMetricsJson(fa.at("metrics.json")).seed, 2);
  EXPECT_EQ(testing::ParseMetricsJson(fc.at("metrics.json")).seed, 1);
  for (const char* f : {"truth.csv", "frames/guide.ceiling_000000.png"}) {
    EXPECT_FALSE(fa.at(f) == fc.at(f)) << f << ": --seed 1 and --seed 2 place the guide alike";
  }
}

// Through the library, a busy scenario: occluders on a random walk and a path, a chip kick
// that bounces, two robots (one of them on a camera schedule), collisions.
TEST(Determinism, BusyScenarioRepeatsToTheBit) {
  const std::string text = R"(
world: robocup_msl_2004
duration: 4
seed: 11
robots:
  - name: a
    team: cyan
    start: {position: [-3, 0]}
    cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.8]}, rate_hz: 25, phase_s: 0.013}]
    processing_time: 0.04
    controller: {type: waypoint, speed: 2, waypoints: [{position: [0, 0]}, {position: [0, 2], yaw_deg: 45}]}
  - name: b
    kind: guide
    start: {position: [2, -2], yaw_deg: 90}
    controller: {type: waypoint, speed: 0.4, waypoints: [{position: [2, 0]}, {position: [0.5, 1]}]}
occluders:
  - {name: walker, team: magenta, start: {position: [-1, -1]}, motion: {type: random_walk, speed: 1.5, area: {min: [-2, -2], max: [1, 1]}}}
  - {name: patrol, team: magenta, start: {position: [-1, 1.5]}, motion: {type: path, speed: 1, waypoints: [{position: [-3, 1.5]}, {position: [-1, 1.5]}]}}
ball:
  position: [-1.5, 0]
  kicks: [{t: 0.5, speed: 7, azimuth_deg: 20, elevation_deg: 35}, {t: 2.5, speed: 4, from: a}]
)";
  const Scenario s = testing::LoadText(text, "busy");
  RunOptions options;
  options.frame_mode = FrameMode::kBlank;
  const RunResult first = RunScenario(s, options), second = RunScenario(s, options);
  EXPECT_EQ(TruthCsv(first), TruthCsv(second));
  EXPECT_EQ(EstimatesCsv(s, first), EstimatesCsv(s, second));
  EXPECT_EQ(testing::WithoutTiming(MetricsJson(first)), testing::WithoutTiming(MetricsJson(second)));
  EXPECT_EQ(first.frames_rendered, 100);
  std::vector<std::string> names;
  for (const auto& kv : first.metrics) names.push_back(kv.first);
  EXPECT_EQ(names, MetricNames(s)) << "per-robot copies, ball, camera timing: as announced";
  EXPECT_TRUE(first.metrics.count("robot.b.control.goal_error_m"));
  EXPECT_GT(first.metrics.at("ball.bounces"), 0.0);
}

}  // namespace
}  // namespace omnisim::runner
