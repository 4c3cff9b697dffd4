// Metrics of several robots (docs/scenarios.md, "Metrics of several robots"): with more than one
// robot, each robot's stage metrics also come under robot.NAME.; a stage's own value under its
// plain name is the mean over the robots that write it, and a scored estimate's plain name
// pools every robot's samples. One robot's value never stands for all.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/runner/registry.h"
#include "omnisim/runner/run.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

using testing::RegistryWithTagged;

std::string Robot(const std::string& name, double y, double value, double offset) {
  return "  - name: " + name + "\n    team: cyan\n    start: {position: [0.0, " + std::to_string(y) +
         "], yaw_deg: 0}\n    localization: {type: tagged, value: " + std::to_string(value) +
         ", offset_m: " + std::to_string(offset) + "}\n    controller: {type: scripted, commands: [{t: 0}]}\n";
}

std::string Scenario(const std::string& robots) {
  return "world: robocup_msl_2004\nduration: 0.5\nseed: 1\nrobots:\n" + robots;
}

TEST(StageMetrics, SeveralRobotsEachKeepTheirOwnAndThePlainNameIsTheirMean) {
  const Registry registry = RegistryWithTagged();
  const runner::Scenario s = testing::LoadText(
      Scenario(Robot("a", -1.0, 1.0, 0.1) + Robot("b", 1.0, 3.0, 0.3)), "tagged_two", registry);
  const RunResult r = RunScenario(s);
  const auto& m = r.metrics;
  EXPECT_DOUBLE_EQ(m.at("robot.a.tagged.value"), 1.0);
  EXPECT_DOUBLE_EQ(m.at("robot.b.tagged.value"), 3.0);
  EXPECT_DOUBLE_EQ(m.at("tagged.value"), 2.0);  // the mean, not the last robot's 3
  EXPECT_EQ(m.at("robot.a.tagged.updates"), m.at("robot.b.tagged.updates"));
  // The scored pose: each robot's own error from its own samples; the plain name pools both.
  EXPECT_NEAR(m.at("robot.a.tagged.pose.position_error_m.mean"), 0.1, 1e-6);
  EXPECT_NEAR(m.at("robot.b.tagged.pose.position_error_m.mean"), 0.3, 1e-6);
  EXPECT_NEAR(m.at("robot.b.tagged.pose.position_error_m.max"), 0.3, 1e-6);
  EXPECT_NEAR(m.at("tagged.pose.position_error_m.mean"), 0.2, 1e-6);
  EXPECT_NEAR(m.at("tagged.pose.position_error_m.max"), 0.3, 1e-6);
  EXPECT_EQ(m.at("tagged.pose.count"), m.at("robot.a.tagged.pose.count") + m.at("robot.b.tagged.pose.count"));
  // What MetricNames declares is what the run writes, the per-robot names included.
  const std::vector<std::string> declared = MetricNames(s);
  for (const auto& [name, value] : m) {
    if (name.rfind("timing.", 0) == 0) continue;
    EXPECT_TRUE(std::binary_search(declared.begin(), declared.end(), name)) << name << " written, not declared";
  }
  for (const char* name : {"robot.a.tagged.value", "robot.b.tagged.pose.heading_error_deg.mean"}) {
    EXPECT_TRUE(std::binary_search(declared.begin(), declared.end(), std::string(name))) << name;
  }
}

TEST(StageMetrics, OneRobotWritesOnlyThePlainNames) {
  const Registry registry = RegistryWithTagged();
  const runner::Scenario s = testing::LoadText(Scenario(Robot("a", -1.0, 1.0, 0.1)), "tagged_one", registry);
  const RunResult r = RunScenario(s);
  EXPECT_DOUBLE_EQ(r.metrics.at("tagged.value"), 1.0);
  EXPECT_NEAR(r.metrics.at("tagged.pose.position_error_m.mean"), 0.1, 1e-6);
  for (const auto& [name, value] : r.metrics) EXPECT_NE(name.rfind("robot.", 0), 0u) << name;
  const std::vector<std::string> declared = MetricNames(s);
  for (const std::string& name : declared) EXPECT_NE(name.rfind("robot.", 0), 0u) << name;
}

}  // namespace
}  // namespace omnisim::runner
