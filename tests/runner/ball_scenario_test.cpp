// What the RFC Stuttgart scenarios need of the runner: 3D ball scored estimates with the paper's
// robot-frame errors, `props:` (a stand that holds the ball), and the ball's `placements:`.
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "omnisim/config/input_error.h"
#include "omnisim/core/math.h"
#include "omnisim/runner/outputs.h"
#include "omnisim/runner/run.h"
#include "ball_probe.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

using testing::BallLog;
using testing::Blank;
using testing::ProbeRegistry;
using testing::RecordingBall;

// A robot at (1, 1) facing +y and the ball placed at (1, 3) (2 m straight ahead), then at
// (0, 3) (2 m ahead, 1 m to the robot's left); frames at 0.05, 0.15, ... s.
const std::string kBallSweep = std::string(testing::kProbeRobot) + R"(ball:
  placements: {every_s: 0.5, positions: [[1, 3], [0, 3]]}
expect:
  probe.shifted.rel_error_pct.avg: {max: 100}
)";

TEST(Ball3dScoring, APerfectEstimateHasNoErrorAndAKnownOffsetItsKnownErrors) {
  auto log = std::make_shared<BallLog>();
  // 0.1 m along world +y (the robot's forward axis) and 0.05 m up.
  const Eigen::Vector3d offset(0.0, 0.1, 0.05);
  const Registry registry = ProbeRegistry(log, offset);
  const Scenario s = testing::LoadText(kBallSweep, "ball3d", registry);
  // The declared names are the scenario's: expect: accepts them, MetricNames lists them.
  const std::vector<std::string> names = MetricNames(s);
  for (const char* n : {"probe.shifted.abs_error.phi", "probe.shifted.rel_error_pct.avg", "probe.shifted.rms_3d_m",
                        "probe.ball3d.position_error_3d_m.p95", "probe.ball2d.position_error_m.max"}) {
    EXPECT_TRUE(std::binary_search(names.begin(), names.end(), n)) << n;
  }
  const RunResult r = RunScenario(s, RecordingBall(s, log));
  const std::map<std::string, double>& m = r.metrics;
  ASSERT_EQ(m.at("probe.ball3d.count"), 10.0);
  for (const char* n : {"position_error_m.max", "position_error_3d_m.max", "rms_3d_m", "abs_error.x", "abs_error.z",
                        "abs_error.h", "abs_error.d", "abs_error.phi", "rel_error_pct.avg"}) {
    EXPECT_NEAR(m.at(std::string("probe.ball3d.") + n), 0.0, 1e-9) << n;
  }
  // The offset in the robot's frame: 0.1 m forward (z), none lateral (x), 0.05 m up (h).
  const double radius = s.ball.radius;
  const double d1 = 2.0, d2 = std::sqrt(5.0);  // true distances of the two placements
  const double d_error2 = std::hypot(2.1, 1.0) - d2;
  const double phi2 = std::atan2(1.0, 2.0) * core::kRadToDeg, phi_error2 = phi2 - std::atan2(1.0, 2.1) * core::kRadToDeg;
  const double tol = 1e-4;  // the resting ball's centre against its nominal place
  EXPECT_NEAR(m.at("probe.shifted.position_error_m.mean"), 0.1, 1e-9);
  EXPECT_NEAR(m.at("probe.shifted.position_error_3d_m.max"), std::hypot(0.1, 0.05), 1e-9);
  EXPECT_NEAR(m.at("probe.shifted.rms_3d_m"), std::hypot(0.1, 0.05), 1e-9);
  EXPECT_NEAR(m.at("probe.shifted.abs_error.z"), 0.1, 1e-9);
  EXPECT_NEAR(m.at("probe.shifted.abs_error.x"), 0.0, 1e-9);
  EXPECT_NEAR(m.at("probe.shifted.abs_error.h"), 0.05, 1e-9);
  EXPECT_NEAR(m.at("probe.shifted.abs_error.d"), 0.5 * (0.1 + d_error2), tol);
  EXPECT_NEAR(m.at("probe.shifted.abs_error.phi"), 0.5 * phi_error2, tol);
  // Relative: x of the first placement is 0 (below 0.05 m) and does not count; phi of the
  // first is 0 deg (below 2 deg) and does not count.
  EXPECT_NEAR(m.at("probe.shifted.rel_error_pct.x"), 0.0, 1e-9);
  EXPECT_NEAR(m.at("probe.shifted.rel_error_pct.z"), 100.0 * 0.1 / 2.0, tol);
  EXPECT_NEAR(m.at("probe.shifted.rel_error_pct.h"), 100.0 * 0.05 / radius, 1e-2);
  const double rel_d = 0.5 * (100.0 * 0.1 / d1 + 100.0 * d_error2 / d2);
  const double rel_phi = 100.0 * phi_error2 / phi2;
  EXPECT_NEAR(m.at("probe.shifted.rel_error_pct.d"), rel_d, tol);
  EXPECT_NEAR(m.at("probe.shifted.rel_error_pct.phi"), rel_phi, 1e-2);
  EXPECT_NEAR(m.at("probe.shifted.rel_error_pct.avg"),
              (0.0 + 5.0 + m.at("probe.shifted.rel_error_pct.h") + rel_d + m.at("probe.shifted.rel_error_pct.phi")) / 5.0,
              tol);
  // 2D entries keep their metrics and no 3D ones.
  EXPECT_NEAR(m.at("probe.ball2d.position_error_m.max"), 0.0, 1e-9);
  EXPECT_EQ(m.count("probe.ball2d.rms_3d_m"), 0u);
  EXPECT_TRUE(r.passed);

  // scored.csv: z and truth_z appended, empty for the 2D entries.
  const std::string csv = ScoredCsv(s, r);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,robot,name,x,y,yaw,truth_x,truth_y,truth_yaw,position_error,heading_error_deg,z,truth_z");
  const std::size_t shifted = csv.find("\n0.05,r1,probe.shifted,");
  ASSERT_NE(shifted, std::string::npos) << csv;
  const std::string row = csv.substr(shifted + 1, csv.find('\n', shifted + 1) - shifted - 1);
  const double truth_z = log->At(0.05).z();
  char tail[64];
  std::snprintf(tail, sizeof tail, ",%.6f,%.6f", truth_z + 0.05, truth_z);
  EXPECT_EQ(row.substr(row.size() - std::string(tail).size()), tail) << row;
  const std::size_t flat = csv.find("\n0.05,r1,probe.ball2d,");
  ASSERT_NE(flat, std::string::npos);
  EXPECT_EQ(csv.substr(csv.find('\n', flat + 1) - 2, 2), ",,");
}

TEST(Ball3dScoring, AnEntryWithTwoFieldsIsALogicError) {
  class Broken : public Estimator {
   public:
    Estimate Update(const EstimatorInput& input) override {
      Estimate e;
      ScoredEstimate both{"broken", input.t, std::nullopt, Eigen::Vector2d(0, 0)};
      both.world_p_ball_3d = Eigen::Vector3d(0, 0, 0.1);
      e.scored.push_back(both);
      return e;
    }
  };
  Registry registry = Registry::WithBuiltins();
  registry.AddEstimator("broken", {"test only",
                                   [](config::MapReader&, const StageSetup&) -> Maker<Estimator> {
                                     return [](const RobotContext&) { return std::make_unique<Broken>(); };
                                   },
                                   {}, false});
  std::string text = kBallSweep;
  text.replace(text.find("ball_probe"), 10, "broken");
  text.erase(text.find("expect:"));
  const Scenario s = testing::LoadText(text, "broken", registry);
  EXPECT_THROW(RunScenario(s, Blank()), std::logic_error);
}

// A cylinder stand 0.3 m high at (2, 0); the ball placed on it, then on the floor.
const char* kStand = R"(
world: robocup_msl_2004
duration: 1.5
seed: 1
props:
  - cylinder: {name: stand_1, position: [2, 0, 0.15], radius: 0.03, height: 0.3, colour: grey}
ball:
  placements: {every_s: 1.0, positions: [[2, 0, 0.415], [-1, 2]]}
)";

double BallZAt(const RunResult& r, double t) {
  for (const TruthRow& row : r.truth) {
    if (r.entities[static_cast<std::size_t>(row.entity)] == "ball" && std::abs(row.t - t) < 1e-9) return row.z;
  }
  ADD_FAILURE() << "no ball row at t = " << t;
  return 0.0;
}

TEST(Props, AStandIsRenderedAndHoldsTheBall) {
  const Scenario s = testing::LoadText(kStand, "stand");
  int rendered = 0, colliders = 0;
  for (const scene::Primitive& p : s.world.primitives) rendered += p.name == "stand_1" ? 1 : 0;
  for (const sim::StaticCollider& c : s.physics_world.colliders) colliders += c.name.rfind("stand_1#", 0) == 0 ? 1 : 0;
  EXPECT_EQ(rendered, 1);
  EXPECT_EQ(colliders, 1);
  const RunResult r = RunScenario(s, Blank());
  // On the stand: the centre 0.3 m + radius up, still there after 0.9 s.
  EXPECT_NEAR(BallZAt(r, 0.9), 0.3 + s.ball.radius, 0.005);
  // The second placement: on the floor at (-1, 2), the jump followed by truth.csv.
  for (const TruthRow& row : r.truth) {
    if (r.entities[static_cast<std::size_t>(row.entity)] != "ball" || std::abs(row.t - 1.2) > 1e-9) continue;
    EXPECT_NEAR(row.x, -1.0, 1e-3);
    EXPECT_NEAR(row.y, 2.0, 1e-3);
    EXPECT_NEAR(row.z, s.ball.radius, 2e-3);
  }
  // Without the stand the ball falls to the floor (still bouncing, well below the stand's top).
  std::string text = kStand;
  text.erase(text.find("props:"), text.find("ball:") - text.find("props:"));
  const RunResult fallen = RunScenario(testing::LoadText(text, "no_stand"), Blank());
  EXPECT_LT(BallZAt(fallen, 0.9), 0.2);
}

TEST(BallPlacements, AKickActsOnThePlacedBall) {
  const Scenario s = testing::LoadText(R"(
world: robocup_msl_2004
duration: 1.0
ball:
  placements: {every_s: 0.5, positions: [[0, 0], [1, -1]]}
  kicks: [{t: 0.5, speed: 2, azimuth_deg: 90}]
)",
                                       "kick_placed");
  ASSERT_EQ(s.ball.placements.size(), 2u);
  EXPECT_EQ(s.ball.position, s.ball.placements[0]);
  const RunResult r = RunScenario(s, Blank());
  for (const TruthRow& row : r.truth) {
    if (r.entities[static_cast<std::size_t>(row.entity)] != "ball") continue;
    if (std::abs(row.t - 0.4) < 1e-9) {
      EXPECT_NEAR(std::hypot(row.x, row.y), 0.0, 1e-3);
    }
    // Rolling towards +y from (1, -1) after the kick at 0.5 s.
    if (std::abs(row.t - 0.7) < 1e-9) {
      EXPECT_NEAR(row.x, 1.0, 0.01);
      EXPECT_GT(row.y, -1.0 + 0.2);
    }
  }
}

TEST(BallPlacements, SettleLeavesTheFramesJustAfterAJumpUnscored) {
  auto log = std::make_shared<BallLog>();
  const Registry registry = ProbeRegistry(log, Eigen::Vector3d::Zero());
  std::string text = kBallSweep;
  text.replace(text.find("positions: [[1, 3], [0, 3]]}"), std::strlen("positions: [[1, 3], [0, 3]]}"),
               "positions: [[1, 3], [0, 3]], settle_s: 0.2}");
  const Scenario s = testing::LoadText(text, "settle", registry);
  EXPECT_EQ(s.ball.placement_settle, 0.2);
  const RunResult r = RunScenario(s, RecordingBall(s, log));
  // Frames at 0.05, 0.15, ..., 0.95 s; the ball is placed at 0 (the start) and again at
  // 0.5 s: the frames at 0.05, 0.15, 0.55 and 0.65 s are not scored, 3D or 2D.
  EXPECT_EQ(r.metrics.at("probe.ball3d.count"), 6.0);
  EXPECT_EQ(r.metrics.at("probe.ball2d.count"), 6.0);
  for (const ScoredRow& row : r.scored) EXPECT_FALSE(row.t < 0.2 || (row.t > 0.5 && row.t < 0.7)) << row.t;
}

TEST(BallPlacements, BadInputNamesFileLineKeyAndRule) {
  const std::string head = "world: robocup_msl_2004\nduration: 2\n";
  const std::vector<testing::BadCase> cases = {
      {"both", head + "ball:\n  position: [0, 0]\n  placements: {every_s: 1, positions: [[0, 0]]}\n", "ball.position",
       "drop 'position'"},
      {"period", head + "ball:\n  placements: {every_s: 0, positions: [[0, 0]]}\n", "ball.placements.every_s",
       "must lie in (0, 3600]"},
      {"empty", head + "ball:\n  placements: {every_s: 1, positions: []}\n", "ball.placements.positions",
       "at least one"},
      {"outside", head + "ball:\n  placements:\n    every_s: 1\n    positions:\n      - [0, 0]\n      - [40, 0]\n",
       "ball.placements.positions[1]", "not over the world's ground"},
      {"sunk", head + "ball:\n  placements: {every_s: 1, positions: [[0, 0, 0.05]]}\n",
       "ball.placements.positions[0]", "at least its radius"},
      {"settle", head + "ball:\n  placements: {every_s: 1, positions: [[0, 0]], settle_s: 1}\n",
       "ball.placements.settle_s", "must lie in [0, every_s)"},
      {"not_a_point", head + "ball:\n  placements: {every_s: 1, positions: [[0]]}\n",
       "ball.placements.positions[0]", "a list of 2 to 3 numbers"},
      {"too_many", head + "ball:\n  placements: {every_s: 1, positions: [[0, 0], [1, 0], [2, 0], [3, 0]]}\n",
       "ball.placements.positions", "need a duration of at least 3 s"},
      {"unknown_prop", head + "props:\n  - cone: {name: c, position: [0, 0, 0]}\n", "props[0].cone",
       "unknown element type"},
      {"bad_prop", head + "props:\n  - cylinder: {name: s, position: [0, 0, 0.1], radius: -1, height: 0.2}\n",
       "props[0].cylinder.radius", ""},
  };
  testing::ExpectLoadErrors("bad_ball", cases);
  // The line of the broken list item is its own.
  try {
    LoadScenarioString(cases[3].text, "outside.yaml");
  } catch (const config::InputError& e) {
    EXPECT_EQ(e.line(), 8);
  }
}

}  // namespace
}  // namespace omnisim::runner
