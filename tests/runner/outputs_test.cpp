// The files of `omnisim run` and `omnisim list`: headers, rows, metric names, exit codes, the
// rendered frames, atomic output folders.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "cli_runner.h"
#include "omnisim/runner/outputs.h"
#include "omnisim/runner/scenario.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

namespace fs = std::filesystem;
using omnisim::testing::CliResult;
using omnisim::testing::RunOmnisim;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  return fields;
}

TEST(Outputs, FilesHaveTheDocumentedColumnsAndRows) {
  const std::string out = testing::TempFolder("outputs") + "/run";
  const std::string file = testing::ShippedWithoutExpect("waypoint_odometry");
  const CliResult r = RunOmnisim("run '" + file + "' --duration 2 --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"truth.csv", "estimates.csv", "metrics.json", "world.json"}) {
    EXPECT_TRUE(fs::is_regular_file(out + "/" + f)) << f;
  }
  EXPECT_FALSE(fs::exists(out + "/trajectory.png")) << "drawn by omnisim report from world.json (docs/reports.md)";
  EXPECT_FALSE(fs::exists(out + "/frames")) << "waypoint_odometry has no camera";

  const std::vector<std::string> truth = Lines(testing::ReadFile(out + "/truth.csv"));
  ASSERT_FALSE(truth.empty());
  EXPECT_EQ(truth[0], "t,entity,x,y,z,roll,pitch,yaw");
  // Every 10 ms from 0 to 2 s inclusive, for r1 and the ball.
  EXPECT_EQ(truth.size(), 1u + 201u * 2u);
  EXPECT_EQ(Fields(truth[1]), (std::vector<std::string>{"0", "r1", "-2.500000", "-1.000000", "0.000000",
                                                        "0.000000", "0.000000", "0.000000"}));
  EXPECT_EQ(Fields(truth[2])[1], "ball");
  EXPECT_EQ(Fields(truth.back())[0], "2");
  for (std::size_t i = 1; i < truth.size(); ++i) ASSERT_EQ(Fields(truth[i]).size(), 8u) << truth[i];

  const std::vector<std::string> est = Lines(testing::ReadFile(out + "/estimates.csv"));
  ASSERT_GT(est.size(), 1u);
  EXPECT_EQ(est[0], "t,robot,quantity,estimate,truth,error,age");
  // At 100 Hz for 2 s: 200 control ticks, each with x, y and yaw.
  EXPECT_EQ(est.size(), 1u + 200u * 3u);
  EXPECT_EQ(Fields(est[1])[2], "x");
  EXPECT_EQ(Fields(est[2])[2], "y");
  EXPECT_EQ(Fields(est[3])[2], "yaw");
  for (std::size_t i = 1; i < est.size(); ++i) {
    const std::vector<std::string> f = Fields(est[i]);
    ASSERT_EQ(f.size(), 7u);
    EXPECT_NEAR(std::stod(f[3]) - std::stod(f[4]), std::stod(f[5]), 2e-6) << est[i];
  }

  const testing::MetricsFile m = testing::ParseMetricsJson(testing::ReadFile(out + "/metrics.json"));
  EXPECT_EQ(m.scenario, "waypoint_odometry");
  EXPECT_EQ(m.seed, 1);
  EXPECT_EQ(m.belief, "calibrated");
  for (const char* name : {"localization.position_error_m.mean", "localization.position_error_m.p95",
                           "localization.position_error_m.max", "localization.heading_error_deg.mean",
                           "timing.realtime_factor", "control.cross_track_error_m.mean", "run.steps"}) {
    EXPECT_TRUE(m.metrics.count(name)) << name;
  }
  EXPECT_LE(m.metrics.at("localization.position_error_m.mean"), m.metrics.at("localization.position_error_m.p95"));
  EXPECT_LE(m.metrics.at("localization.position_error_m.p95"), m.metrics.at("localization.position_error_m.max"));
  EXPECT_EQ(m.metrics.at("run.steps"), 2000.0);
  // The names are exactly those MetricNames() announces.
  Scenario s = LoadScenarioFile(testing::SourceDir() + "/scenarios/waypoint_odometry.yaml");
  std::vector<std::string> names;
  for (const auto& kv : m.metrics) names.push_back(kv.first);
  EXPECT_EQ(names, MetricNames(s));

  // The summary table on stdout; no progress bar when stderr is not a terminal.
  EXPECT_NE(r.out.find("localization.position_error_m.mean"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wrote " + out), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;

  // world.json: the map the report draws (docs/scenarios.md, "Outputs").
  const std::string world = testing::ReadFile(out + "/world.json");
  EXPECT_EQ(world.rfind("{\n  \"format\": \"omnisim_world_map\",\n  \"version\": 1,\n  \"world\": \"robocup_msl_2004\",\n", 0),
            0u) << world.substr(0, 200);
  EXPECT_NE(world.find("{\"name\": \"carpet\", \"kind\": \"solid\", \"colour\": \"#"), std::string::npos);
  EXPECT_NE(world.find("\"polygon\": [[6.0000, 4.0000], [-6.0000, 4.0000], [-6.0000, -4.0000], [6.0000, -4.0000]]"),
            std::string::npos) << "the 12 x 8 m carpet";
  EXPECT_NE(world.find("\"kind\": \"paint\""), std::string::npos) << "the field lines";
  EXPECT_NE(world.find("\"ring\": {\"centre\": [0.0000, 0.0000]"), std::string::npos) << "the centre circle";
  EXPECT_NE(world.find("{\"kind\": \"corner_post\", \"name\": \"post_1\", \"label\": \"post_1\", \"position\": [6.5000, 4.5000, 0.0000]}"),
            std::string::npos);
  EXPECT_NE(world.find("{\"name\": \"r1\", \"kind\": \"robot\", \"course\": [[-2.5000, -1.0000], [0.5000, -1.0000]"),
            std::string::npos);
  EXPECT_NE(world.find("{\"name\": \"ball\", \"kind\": \"ball\"}"), std::string::npos);
  EXPECT_EQ(world.substr(world.size() - 26), "\"ball_radius_m\": 0.1100\n}\n");
}

// A number is never cut (issue 19's row: a %.6f of 1e62 was cut at a 64-byte buffer).
TEST(Outputs, ALongNumberIsWrittenWhole) {
  RunResult r;
  r.entities = {"r1"};
  r.truth.push_back(TruthRow{0.5, 0, 1e62, -2.5, 0.0, 0.0, 0.0, 0.0});
  const std::string csv = TruthCsv(r);
  char expected[128];
  std::snprintf(expected, sizeof expected, "%.6f", 1e62);
  EXPECT_GT(std::strlen(expected), 64u);
  EXPECT_NE(csv.find(std::string(expected) + ",-2.500000"), std::string::npos) << csv;
}

TEST(Outputs, AMissedExpectationExitsOneAndStillWrites) {
  std::string text = testing::ReadFile(testing::SourceDir() + "/scenarios/waypoint_odometry.yaml");
  text = text.substr(0, text.find("expect:")) +
         "expect:\n  localization.position_error_m.max: {max: 0.000001}\n  run.steps: {min: 1}\n";
  const std::string file = omnisim::testing::WriteTempFile("missed.yaml", text);
  const std::string out = testing::TempFolder("missed") + "/run";
  const CliResult r = RunOmnisim("run '" + file + "' --duration 2 --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("expectation missed: localization.position_error_m.max"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("MISSED"), std::string::npos);
  EXPECT_NE(r.out.find("run.steps >= 1"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(out + "/metrics.json"));

  // And met: exit 0.
  const CliResult ok = RunOmnisim("run waypoint_odometry --out '" + out + "'");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("control.courses_done >= 1"), std::string::npos) << ok.out;
}

TEST(Outputs, ListNamesEveryScenarioWithItsDescription) {
  const CliResult r = RunOmnisim("list");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int count = 0;
  for (const auto& entry : fs::directory_iterator(testing::SourceDir() + "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const Scenario s = LoadScenarioFile(entry.path().string());
    bool found = false;
    for (const std::string& line : Lines(r.out)) {
      if (line.rfind(s.name + " ", 0) == 0 && line.find(s.description) != std::string::npos) found = true;
    }
    EXPECT_TRUE(found) << s.name << " missing from\n" << r.out;
  }
  EXPECT_EQ(static_cast<int>(Lines(r.out).size()), count);
}

TEST(Outputs, APreviousRunIsReplacedWhole) {
  const std::string out = testing::TempFolder("replace") + "/run";
  const std::string first = testing::ShippedWithoutExpect("default");
  const std::string second = testing::ShippedWithoutExpect("waypoint_odometry");
  ASSERT_EQ(RunOmnisim("run '" + first + "' --duration 0.2 --out '" + out + "'").exit_code, 0);
  EXPECT_TRUE(fs::is_directory(out + "/frames"));
  ASSERT_EQ(RunOmnisim("run '" + second + "' --duration 0.5 --out '" + out + "'").exit_code, 0);
  EXPECT_FALSE(fs::exists(out + "/frames")) << "the old run's frames went with it";
  EXPECT_EQ(testing::ParseMetricsJson(testing::ReadFile(out + "/metrics.json")).scenario, "waypoint_odometry");
  for (const auto& entry : fs::directory_iterator(fs::path(out).parent_path())) {
    EXPECT_EQ(entry.path().filename(), "run") << "no staging folder left: " << entry.path();
  }
}

// One closed loop with real rendered frames, at low resolution: a 160 x 120 omni camera at
// 10 Hz for 1 s, every 5th frame written with its id image.
TEST(Outputs, RenderedFramesFlowThroughTheLoop) {
  const std::string camera = testing::LowResCameraFile();
  const Scenario s = testing::LoadText(R"(
world: robocup_msl_2004
duration: 1
robots:
  - name: r1
    team: cyan
    start: {position: [-1, 0]}
    cameras: [{name: omni, file: ')" + camera + R"(', pose: {position: [0, 0, 0.8]}, rate_hz: 10}]
    controller: {type: scripted, commands: [{t: 0, vx: 0.5}]}
frames: {every: 5, ids: true}
)",
                                       "rendered");
  const std::string folder = testing::TempFolder("frames");
  RunOptions options;
  options.frames_folder = folder + "/frames";
  const RunResult r = RunScenario(s, options);
  EXPECT_EQ(r.frames_rendered, 10);
  EXPECT_EQ(r.frames_written, 2);
  EXPECT_GT(r.metrics.at("timing.render_ms.mean"), 0.0);
  const cv::Mat image = cv::imread(folder + "/frames/r1.omni_000005.png");
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 160);
  EXPECT_EQ(image.rows, 120);
  // The carpet is in view: many pixels are clearly green.
  int green = 0;
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const cv::Vec3b px = image.at<cv::Vec3b>(v, u);
      if (px[1] > px[0] + 30 && px[1] > px[2] + 30) ++green;
    }
  }
  EXPECT_GT(green, 500);
  const cv::Mat ids = cv::imread(folder + "/frames/r1.omni_000005_ids.png", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(ids.empty());
  EXPECT_EQ(ids.type(), CV_16UC1);
}

}  // namespace
}  // namespace omnisim::runner
