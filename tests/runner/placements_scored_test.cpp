// Two runner features the paper pipelines rely on: `placements:` (a sweep over poses, the robot
// moved without its encoders noticing) and scored estimates (Estimate::scored, scored against
// the truth at their stamps, not at the tick they arrive).
#include <cmath>
#include <memory>
#include <tuple>

#include <gtest/gtest.h>

#include "omnisim/config/input_error.h"
#include "omnisim/core/math.h"
#include "omnisim/runner/run.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

TEST(Placements, TheRobotStandsAtEachPoseInTurnAndOdometryDoesNotSeeTheJumps) {
  const Scenario s = testing::LoadText(R"(
world: robocup_msl_2004
duration: 1.8
seed: 2
metrics: [localization]
robots:
  - name: r1
    team: cyan
    placements: {every_s: 0.1, grid: {min: [-1, -1], max: [1, 1], step: 1, yaw_deg: [0, 90]}}
    localization: {type: odometry}
    controller: {type: scripted, commands: [{t: 0}]}
)",
                                       "placements");
  ASSERT_EQ(s.robots[0].placements.size(), 18u);
  // Row-major over the grid, headings innermost.
  EXPECT_DOUBLE_EQ(s.robots[0].placements[0].x, -1.0);
  EXPECT_DOUBLE_EQ(s.robots[0].placements[1].yaw, 0.5 * core::kPi);
  EXPECT_DOUBLE_EQ(s.robots[0].placements[2].x, 0.0);
  EXPECT_DOUBLE_EQ(s.robots[0].placements[6].y, 0.0);

  const RunResult r = RunScenario(s, {});
  int checked = 0;
  for (const TruthRow& row : r.truth) {
    if (row.entity != 0) continue;
    // Mid-dwell rows (t = k * 0.1 + 0.05): the robot rests at placement k.
    const double k = std::floor(row.t / 0.1 + 1e-9);
    if (std::abs(row.t - (k * 0.1 + 0.05)) > 1e-9 || k > 17) continue;
    const sim::Pose2& p = s.robots[0].placements[static_cast<std::size_t>(k)];
    EXPECT_NEAR(row.x, p.x, 1e-6) << "t = " << row.t;
    EXPECT_NEAR(row.y, p.y, 1e-6) << "t = " << row.t;
    EXPECT_NEAR(std::remainder(row.yaw - p.yaw, 2 * core::kPi), 0.0, 1e-6) << "t = " << row.t;
    ++checked;
  }
  EXPECT_EQ(checked, 18);
  // The encoders saw no motion: dead reckoning stays at the start, so its final error is the
  // distance from the first placement (-1, -1) to the last one, (1, 1) from t = 1.7 on.
  EXPECT_NEAR(r.metrics.at("localization.position_error_m.final"), std::hypot(2.0, 2.0), 1e-6);
}

TEST(Placements, RandomPosesAreSeededAndInsideTheArea) {
  const auto load = [](int seed) {
    return testing::LoadText(R"(
world: robocup_msl_2004
duration: 10
seed: )" + std::to_string(seed) + R"(
robots:
  - name: r1
    team: cyan
    placements: {every_s: 0.1, random: {count: 50, min: [-3, -2], max: [3, 1]}}
    controller: {type: scripted, commands: [{t: 0}]}
)",
                             "random_placements");
  };
  const Scenario a = load(1), b = load(1), c = load(2);
  ASSERT_EQ(a.robots[0].placements.size(), 50u);
  double spread = 0.0;
  for (std::size_t k = 0; k < 50; ++k) {
    const sim::Pose2& p = a.robots[0].placements[k];
    EXPECT_GE(p.x, -3.0);
    EXPECT_LE(p.x, 3.0);
    EXPECT_GE(p.y, -2.0);
    EXPECT_LE(p.y, 1.0);
    EXPECT_EQ(p.x, b.robots[0].placements[k].x);
    EXPECT_EQ(p.yaw, b.robots[0].placements[k].yaw);
    spread += std::abs(p.x - c.robots[0].placements[k].x);
  }
  EXPECT_GT(spread, 10.0);  // another seed, other poses
}

// The largest distance the physics moved the robot from its placement, over the second half of
// each dwell: a pose overlapping an obstacle is pushed out of it.
double LargestPush(const Scenario& s, const RunResult& r) {
  const double every = s.robots[0].placement_period;
  double worst = 0.0;
  for (const TruthRow& row : r.truth) {
    if (row.entity != 0) continue;
    const double k = std::floor(row.t / every + 1e-9);
    if (row.t - k * every < 0.5 * every - 1e-9 || k >= static_cast<double>(s.robots[0].placements.size())) continue;
    const sim::Pose2& p = s.robots[0].placements[static_cast<std::size_t>(k)];
    worst = std::max(worst, std::hypot(row.x - p.x, row.y - p.y));
  }
  return worst;
}

TEST(Placements, RandomPosesWithAClearanceKeepOffTheObstacles) {
  // 300 poses over the whole museum hall (walls, columns, exhibits), each held 0.05 s.
  const auto load = [](const std::string& clearance) {
    return testing::LoadText(R"(
world: museum_domus
duration: 15.1
seed: 4
robots:
  - name: guide
    kind: guide
    placements: {every_s: 0.05, random: {count: 300, min: [-8.9, -13.4], max: [30.4, 5.9])" + clearance + R"(}}
    controller: {type: scripted, commands: [{t: 0}]}
)",
                             "random_clearance");
  };
  const Scenario without = load(""), with = load(", clearance: 0.05");
  // Without the rule some poses overlap an obstacle and the physics pushes the robot out;
  // with it, every pose is kept as drawn.
  EXPECT_GT(LargestPush(without, RunScenario(without, {})), 0.01);
  EXPECT_LT(LargestPush(with, RunScenario(with, {})), 1e-6);
  // A clearance no pose can keep is an error, not a shorter list.
  try {
    load(", clearance: 9");
    ADD_FAILURE() << "loaded";
  } catch (const config::InputError& e) {
    EXPECT_EQ(e.key(), "robots[0].placements.random.clearance") << e.what();
    EXPECT_NE(e.rule().find("keep 9 m from the world's obstacles"), std::string::npos) << e.what();
  }
}

// Test-only estimator: on every perception output, the true pose at the output's stamp (from
// the TruthLog) as "probe.exact", the same moved by (0.3, 0.4) m and turned by 2 degrees as
// "probe.offset", a ball 0.5 m from the true ball as "probe.ball", and the truth moved 0.5 m on
// every other frame as "probe.half" with a failure line of 0.25 m.
class ProbeEstimator : public Estimator {
 public:
  ProbeEstimator(std::shared_ptr<testing::TruthLog> log, const RobotContext& robot)
      : log_(std::move(log)), robot_(robot.robot) {}
  Estimate Update(const EstimatorInput& input) override {
    Estimate e;
    e.stamp = input.t;
    e.valid = true;
    e.world_T_robot = log_->At(robot_, input.t);
    for (const PerceptionOutput& p : input.perceptions) {
      const sim::Pose2 truth = log_->At(robot_, p.stamp);
      e.scored.push_back({"probe.exact", p.stamp, truth, std::nullopt});
      e.scored.push_back({"probe.offset", p.stamp,
                          sim::Pose2{truth.x + 0.3, truth.y + 0.4, truth.yaw + 2.0 * core::kPi / 180.0},
                          std::nullopt});
      e.scored.push_back({"probe.ball", p.stamp, std::nullopt, Eigen::Vector2d(0.5, 1.0)});
      // Every other frame 0.5 m off, with a failure line of 0.25 m: NAME.failure_rate 0.5.
      ScoredEstimate half{"probe.half", p.stamp, sim::Pose2{truth.x + 0.5 * (frames_ % 2), truth.y, truth.yaw},
                          std::nullopt};
      half.failure_over_m = 0.25;
      e.scored.push_back(half);
      ++frames_;
    }
    return e;
  }

 private:
  std::shared_ptr<testing::TruthLog> log_;
  std::string robot_;
  int frames_ = 0;
};

TEST(ScoredEstimates, AreScoredAgainstTheTruthAtTheirStamp) {
  auto log = std::make_shared<testing::TruthLog>();
  Registry registry = testing::RegistryWithTestEstimators(log);
  registry.AddEstimator("probe", {"test only",
                                  [log](config::MapReader&, const StageSetup&) -> Maker<Estimator> {
                                    return [log](const RobotContext& robot) {
                                      return std::make_unique<ProbeEstimator>(log, robot);
                                    };
                                  },
                                  {},
                                  false});
  // The robot drives at 1.5 m/s and its frames arrive 0.2 s late: scored at arrival, the
  // exact estimate would be 0.3 m off.
  const Scenario s = testing::LoadText(R"(
world: robocup_msl_2004
duration: 3
seed: 1
robots:
  - name: r1
    team: cyan
    start: {position: [-4, -2], yaw_deg: 0}
    cameras:
      - {name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.8]}, rate_hz: 10}
    processing_time: 0.2
    localization: {type: probe}
    controller: {type: waypoint, speed: 1.5, waypoints: [{position: [2, -2]}]}
ball: {position: [0, 0.5]}
)",
                                       "scored", registry);
  log->Reset(s);
  const RunResult r = RunScenario(s, testing::OptionsRecording(log));
  // Frames at 0, 0.1, ..., 2.9 s; those of the last 0.2 s have not arrived by the end.
  EXPECT_EQ(r.metrics.at("probe.exact.count"), 28.0);
  EXPECT_NEAR(r.metrics.at("probe.exact.position_error_m.max"), 0.0, 1e-9);
  EXPECT_NEAR(r.metrics.at("probe.exact.heading_error_deg.max"), 0.0, 1e-9);
  EXPECT_NEAR(r.metrics.at("probe.offset.position_error_m.mean"), 0.5, 1e-9);
  EXPECT_NEAR(r.metrics.at("probe.offset.position_error_m.p95"), 0.5, 1e-9);
  EXPECT_NEAR(r.metrics.at("probe.offset.heading_error_deg.mean"), 2.0, 1e-9);
  // The ball lies still at (0, 0.5): 0.5 m from the reported (0.5, 1.0)... along a diagonal.
  EXPECT_NEAR(r.metrics.at("probe.ball.position_error_m.mean"), std::hypot(0.5, 0.5), 1e-6);
  EXPECT_EQ(r.metrics.count("probe.ball.heading_error_deg.mean"), 0u);
  // A failure line (ScoredEstimate::failure_over_m) adds NAME.failure_rate; none, no rate.
  EXPECT_EQ(r.metrics.at("probe.half.count"), 28.0);
  EXPECT_EQ(r.metrics.at("probe.half.failure_rate"), 0.5);
  EXPECT_NEAR(r.metrics.at("probe.half.position_error_m.mean"), 0.25, 1e-9);
  EXPECT_EQ(r.metrics.count("probe.exact.failure_rate"), 0u);
}

std::string MuseumWithLightsOff(const std::string& lights_off, int seed = 1) {
  return R"(
world: museum_domus
duration: 1
seed: )" + std::to_string(seed) + R"(
lights_off: )" + lights_off + R"(
robots:
  - {name: guide, kind: guide, start: {position: [5, -5]}, controller: {type: scripted, commands: [{t: 0}]}}
)";
}

std::vector<std::string> DarkLights(const Scenario& s) {
  std::vector<std::string> dark;
  for (const scene::Primitive& p : s.world.primitives) {
    if (p.name.rfind("light_", 0) == 0 && p.name != "light_fixture" && p.material.emission == 0.0f) {
      dark.push_back(p.name);
    }
  }
  return dark;
}

TEST(LightsOff, NamedLightsStopEmittingAndKeepTheirPlace) {
  const Scenario s = testing::LoadText(MuseumWithLightsOff("{names: [light_E1, light_B11]}"), "lights_named");
  EXPECT_EQ(s.lights_off.names, (std::vector<std::string>{"light_E1", "light_B11"}));
  EXPECT_EQ(DarkLights(s), (std::vector<std::string>{"light_E1", "light_B11"}));
  int lit = 0;
  for (const scene::Primitive& p : s.world.primitives) lit += p.material.emission > 0.0f ? 1 : 0;
  EXPECT_EQ(lit, 28);  // Table I's 30 lights, two off
}

TEST(LightsOff, ARandomShareIsSeeded) {
  const Scenario a = testing::LoadText(MuseumWithLightsOff("{share: 0.2}", 1), "lights_a");
  const Scenario b = testing::LoadText(MuseumWithLightsOff("{share: 0.2}", 1), "lights_b");
  const Scenario c = testing::LoadText(MuseumWithLightsOff("{count: 6}", 2), "lights_c");
  EXPECT_EQ(a.lights_off.names.size(), 6u);  // 20 % of 30
  EXPECT_EQ(a.lights_off.names, b.lights_off.names);
  EXPECT_NE(a.lights_off.names, c.lights_off.names);
  EXPECT_EQ(DarkLights(c).size(), 6u);
}

TEST(LightsOff, BadSectionsNameTheKey) {
  for (const auto& [text, key, rule] :
       {std::tuple<const char*, const char*, const char*>{"{names: [light_Z9]}", "lights_off.names", "is not a light"},
        {"{count: 31}", "lights_off.count", "must lie in [0, 30]"},
        {"{share: 1.5}", "lights_off.share", "must lie in [0, 1]"},
        {"{count: 2, share: 0.1}", "lights_off", "exactly one of"},
        {"{names: [light_E1], colour: red}", "lights_off.colour", "unknown key"}}) {
    SCOPED_TRACE(text);
    try {
      testing::LoadText(MuseumWithLightsOff(text), "lights_bad");
      ADD_FAILURE() << "loaded";
    } catch (const config::InputError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_NE(e.rule().find(rule), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace omnisim::runner
