// Metrics of several robots (docs/scenarios.md, "Metrics of several robots"): with more than one
// robot, each robot's stage metrics also come under robot.NAME.; a stage's own value under its
// plain name is the mean over the robots that write it, and a scored estimate's plain name
// pools every robot's samples. One robot's value never stands for all.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/config/yaml_reader.h"
#include "omnisim/runner/registry.h"
#include "omnisim/runner/run.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

// Believes the robot stands `offset_m` ahead (world x) of its known start, and says so as the
// scored pose "tagged.pose" at every update; reports `value` and its update count.
class TaggedEstimator : public Estimator {
 public:
  TaggedEstimator(const RobotContext& robot, double value, double offset)
      : start_(robot.known_world_T_robot_start), value_(value), offset_(offset) {}

  Estimate Update(const EstimatorInput& in) override {
    ++updates_;
    Estimate e;
    e.stamp = in.t;
    e.valid = true;
    e.world_T_robot = start_;
    e.world_T_robot.x += offset_;
    ScoredEstimate scored;
    scored.name = "tagged.pose";
    scored.stamp = in.t;
    scored.world_T_robot = e.world_T_robot;
    e.scored.push_back(scored);
    return e;
  }
  void AddMetrics(MetricValues* m) const override {
    (*m)["tagged.value"] = value_;
    (*m)["tagged.updates"] = updates_;
  }

 private:
  sim::Pose2 start_;
  double value_, offset_;
  int updates_ = 0;
};

Registry RegistryWithTagged() {
  Registry registry = Registry::WithBuiltins();
  std::vector<std::string> names = {"tagged.value", "tagged.updates"};
  for (std::string& n : ScoredMetricNames("tagged.pose", ScoredKind::kPose)) names.push_back(std::move(n));
  registry.AddEstimator("tagged", {"test only: a fixed offset and a fixed value",
                                   [](config::MapReader& p, const StageSetup&) -> Maker<Estimator> {
                                     const double value = p.Number("value");
                                     const double offset = p.Number("offset_m");
                                     return [value, offset](const RobotContext& robot) {
                                       return std::make_unique<TaggedEstimator>(robot, value, offset);
                                     };
                                   },
                                   names, false});
  return registry;
}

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
