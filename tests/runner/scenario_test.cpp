// Scenario files: the shipped ones load, defaults, the world's colliders, robot bodies.
#include <algorithm>
#include <filesystem>
#include <optional>
#include <variant>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/runner/scenario.h"
#include "omnisim/runner/world_physics.h"
#include "omnisim/scene/world_file.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

namespace fs = std::filesystem;
using testing::LoadText;

bool Contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

TEST(Scenario, EveryShippedScenarioLoads) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(testing::SourceDir() + "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario s = LoadScenarioFile(entry.path().string());
    EXPECT_EQ(s.name, entry.path().stem().string()) << "a shipped scenario is named after its file";
    EXPECT_FALSE(s.description.empty());
    names.push_back(s.name);
  }
  for (const char* required : {"default", "waypoint_odometry", "kick_chip", "museum_guide"}) {
    EXPECT_TRUE(Contains(names, required)) << required;
  }
}

TEST(Scenario, DefaultScenarioIsTheIssuesClosedLoop) {
  const Scenario s = LoadScenarioFile(testing::SourceDir() + "/scenarios/default.yaml");
  ASSERT_EQ(s.robots.size(), 1u);
  const ScenarioRobot& r = s.robots[0];
  // RFC Stuttgart's rig: the omni and the front camera, unsynchronized, on vision.
  ASSERT_EQ(r.cameras.size(), 2u);
  EXPECT_EQ(r.cameras[0].camera->camera.model_name(), "hyperbolic");
  EXPECT_EQ(r.cameras[1].camera->camera.model_name(), "perspective");
  for (const CameraMount& m : r.cameras) {
    EXPECT_EQ(m.camera->camera.image().width, 640);
    EXPECT_EQ(m.camera->camera.image().height, 480);
    EXPECT_DOUBLE_EQ(m.rate_hz, 30.0);
  }
  EXPECT_NE(r.cameras[0].phase_s, r.cameras[1].phase_s);
  EXPECT_EQ(r.perception.type, "stuttgart_ball");
  EXPECT_EQ(r.localization.type, "stuttgart");
  EXPECT_EQ(r.controller.type, "ball_intercept");
  EXPECT_GE(s.occluders.size(), 2u);
  ASSERT_EQ(s.ball.kicks.size(), 1u);
  EXPECT_GT(s.ball.kicks[0].elevation, 0.2) << "a chip kick";
  EXPECT_GE(s.duration, 10.0);
  EXPECT_LE(s.duration, 20.0);
}

TEST(Scenario, DefaultsAndUnits) {
  const Scenario s = LoadText(R"(
world: robocup_msl_2004
duration: 2
robots:
  - name: a
    team: cyan
    start: {position: [1, 2], yaw_deg: 90}
    controller: {type: scripted, commands: [{t: 0, vx: 1}]}
)");
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_DOUBLE_EQ(s.time_step, 0.001);
  EXPECT_DOUBLE_EQ(s.output_interval, 0.01);
  ASSERT_EQ(s.robots.size(), 1u);
  const ScenarioRobot& r = s.robots[0];
  EXPECT_EQ(r.perception.type, "none");
  EXPECT_EQ(r.localization.type, "odometry");
  EXPECT_DOUBLE_EQ(r.control_rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(r.processing_time, 0.0);
  EXPECT_NEAR(r.spec.initial_world_T_robot.yaw, core::kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(r.spec.initial_world_T_robot.x, 1.0);
  // The world's ball, on the centre spot.
  EXPECT_TRUE(s.ball.present);
  EXPECT_NEAR(s.ball.position.z(), 0.11, 1e-12);
  EXPECT_EQ(s.metric_groups, MetricGroups());
}

TEST(Scenario, RobotPhysicsMatchesTheRenderedBody) {
  const Scenario s = LoadText(R"(
world: robocup_msl_2004
duration: 1
robots:
  - {name: m, team: magenta, start: {position: [0, 2]}, footprint: [0.4, 0.3], height: 0.55,
     controller: {type: scripted, commands: [{t: 0}]}}
  - {name: g, kind: guide, radius: 0.35, height: 0.4, start: {position: [0, -2]},
     controller: {type: scripted, commands: [{t: 0}]}}
)");
  const sim::RobotSpec& m = s.robots[0].spec;
  ASSERT_TRUE(std::holds_alternative<sim::RectangleFootprint>(m.footprint));
  EXPECT_DOUBLE_EQ(std::get<sim::RectangleFootprint>(m.footprint).length, 0.4);
  EXPECT_DOUBLE_EQ(std::get<sim::RectangleFootprint>(m.footprint).width, 0.3);
  EXPECT_DOUBLE_EQ(m.height, 0.55);
  EXPECT_EQ(m.drive, sim::DriveKind::kOmni);
  EXPECT_GT(m.robot_p_kicker.x(), 0.2 + 0.11) << "the kicker is in front of the body";
  const sim::RobotSpec& g = s.robots[1].spec;
  ASSERT_TRUE(std::holds_alternative<sim::CircleFootprint>(g.footprint));
  EXPECT_DOUBLE_EQ(std::get<sim::CircleFootprint>(g.footprint).radius, 0.35);
  EXPECT_DOUBLE_EQ(g.height, 0.4);
  EXPECT_EQ(g.drive, sim::DriveKind::kDifferential);
  EXPECT_GT(g.mount_swing.roll_stddev, 0.0) << "the museum robot's camera support swings";
  // And the rendered bodies carry the same footprint.
  const scene::Body body = RobotBodyOf("m", s.robots[0].body);
  EXPECT_DOUBLE_EQ(body.parts[0].size.x(), 0.4);
  EXPECT_DOUBLE_EQ(body.parts[0].size.z(), 0.55);
}

TEST(Scenario, WorldCollidersComeFromTheWorldFile) {
  const scene::World world = scene::LoadWorld("robocup_msl_2004");
  const sim::WorldDescription w = PhysicsWorld(world);
  const std::optional<core::ParamError> error = w.Validate();
  EXPECT_FALSE(error.has_value()) << error->Message();
  int ground = 0, goal = 0, posts = 0, lines = 0;
  for (const sim::StaticCollider& c : w.colliders) {
    const std::string name = c.name.substr(0, c.name.find('#'));
    if (c.role == sim::ColliderRole::kGround) {
      ++ground;
      EXPECT_TRUE(name == "carpet" || name == "floor") << name;
      EXPECT_DOUBLE_EQ(c.material.restitution, sim::kCarpetBallRestitution);
    }
    if (name.rfind("goal_", 0) == 0) {
      ++goal;
      EXPECT_EQ(c.role, sim::ColliderRole::kObstacle);
      EXPECT_DOUBLE_EQ(c.material.restitution, sim::kPostBallRestitution);
    }
    if (name.rfind("post_", 0) == 0) ++posts;
    if (name == "field_line") ++lines;
  }
  EXPECT_EQ(ground, 7) << "the hall floor's four boxes around the carpet and three carpet boxes";
  EXPECT_GE(goal, 2 * 5) << "posts, crossbar, back and side walls of both goals";
  EXPECT_EQ(posts, 4 * 3) << "four corner posts of three bands";
  EXPECT_EQ(lines, 0) << "painted lines do not collide";
}

TEST(Scenario, MaterialOverridesApplyByObjectName) {
  const Scenario s = LoadText(R"(
world: robocup_msl_2004
duration: 1
physics: {materials: {carpet: {restitution: 0.3, friction: 0.7, rolling_resistance: 0.2}}}
)");
  int carpets = 0;
  for (const sim::StaticCollider& c : s.physics_world.colliders) {
    if (c.name.rfind("carpet#", 0) != 0) continue;
    ++carpets;
    EXPECT_DOUBLE_EQ(c.material.restitution, 0.3);
    EXPECT_DOUBLE_EQ(c.material.friction, 0.7);
    EXPECT_DOUBLE_EQ(c.material.rolling_resistance, 0.2);
  }
  EXPECT_EQ(carpets, 3);
}

TEST(Scenario, MetricNamesFollowTheScenario) {
  const Scenario s = LoadScenarioFile(testing::SourceDir() + "/scenarios/default.yaml");
  const std::vector<std::string> names = MetricNames(s);
  for (const char* m : {"localization.position_error_m.mean", "localization.position_error_m.p95",
                        "localization.position_error_m.max", "localization.heading_error_deg.mean",
                        "timing.render_ms.mean", "timing.realtime_factor", "stuttgart.tracker.rms_3d_m",
                        "ball.max_height_m", "odometry.position_error_m.final"}) {
    EXPECT_TRUE(Contains(names, m)) << m;
  }
  const Scenario none = LoadText("world: empty\nduration: 1\nmetrics: [timing]\n");
  const std::vector<std::string> few = MetricNames(none);
  EXPECT_FALSE(Contains(few, "timing.render_ms.mean")) << "no camera, no render time";
  EXPECT_FALSE(Contains(few, "localization.position_error_m.mean")) << "no robot";
  EXPECT_FALSE(Contains(few, "ball.max_height_m")) << "no ball in the empty world";
  EXPECT_TRUE(Contains(few, "timing.realtime_factor"));
}

TEST(Scenario, FindsScenariosByNameOrPath) {
  const std::optional<std::string> f = FindScenarioFile("default");
  ASSERT_TRUE(f);
  EXPECT_EQ(fs::path(*f).filename(), "default.yaml");
  EXPECT_TRUE(FindScenarioFile(testing::SourceDir() + "/scenarios/kick_chip.yaml"));
  EXPECT_FALSE(FindScenarioFile("no_such_scenario"));
  const std::vector<ScenarioListing> list = ListScenarios();
  ASSERT_GE(list.size(), 4u);
  EXPECT_TRUE(std::is_sorted(list.begin(), list.end(),
                             [](const ScenarioListing& a, const ScenarioListing& b) { return a.name < b.name; }));
}

}  // namespace
}  // namespace omnisim::runner
