// `kicker:` and `match:` (scenario.h): a robot's automatic kicker fires when the ball lies at
// it, a ball that enters a goal scores for that goal and is put back on the restart point.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/config/input_error.h"
#include "omnisim/runner/run.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

// A robot 1.5 m before the yellow goal (its line at x = 6) drives at the ball, 0.7 m ahead; its
// kicker sends it into the goal. No cameras: the kicker is hardware, the drive open loop.
std::string KickScenario(const std::string& kicker, const std::string& match) {
  return R"(
world: robocup_msl_2004
duration: 3.0
seed: 1
robots:
  - name: striker
    team: cyan
    start: {position: [4.5, 0.2], yaw_deg: 0}
    localization: {type: odometry}
    controller: {type: scripted, commands: [{t: 0, vx: 1.0}, {t: 1.2, vx: 0}]}
)" + kicker + R"(
ball:
  position: [5.2, 0.2]
)" + match;
}

TEST(Match, TheKickerFiresAtTheBallAndAGoalIsCountedAndRestarted) {
  const Scenario s = testing::LoadText(
      KickScenario("    kicker: {speed: 6, recharge_s: 5}", "match: {restart_s: 0.5, restart_at: [0, 0]}\n"), "kick");
  const RunResult r = RunScenario(s);
  EXPECT_EQ(r.metrics.at("match.kicks"), 1.0);  // the recharge holds the second
  EXPECT_EQ(r.metrics.at("match.goals.goal_yellow"), 1.0);
  EXPECT_EQ(r.metrics.at("match.goals.goal_blue"), 0.0);
  EXPECT_EQ(r.metrics.at("match.goals_total"), 1.0);
  // Put back on the centre spot, at rest, half a second after the goal: its last two rows.
  std::vector<const TruthRow*> ball;
  for (const TruthRow& row : r.truth) {
    if (r.entities[static_cast<std::size_t>(row.entity)] == "ball") ball.push_back(&row);
  }
  ASSERT_GE(ball.size(), 2u);
  for (const TruthRow* row : {ball[ball.size() - 2], ball.back()}) {
    EXPECT_NEAR(row->x, 0.0, 1e-6);
    EXPECT_NEAR(row->y, 0.0, 1e-6);
  }
}

// The ball's fastest speed between truth rows (0.01 s apart), m/s; the restart's jump back to
// the centre spot left out.
double MaxBallSpeed(const RunResult& r) {
  const TruthRow* last = nullptr;
  double fastest = 0.0;
  for (const TruthRow& row : r.truth) {
    if (r.entities[static_cast<std::size_t>(row.entity)] != "ball") continue;
    const double step = last ? std::hypot(row.x - last->x, row.y - last->y) : 0.0;
    if (last && row.t > last->t && step < 0.5) fastest = std::max(fastest, step / (row.t - last->t));
    last = &row;
  }
  return fastest;
}

TEST(Match, ABallOverTheTouchLineIsOutAndPutBack) {
  // The same kick, the robot turned to the touch line (y = 4), 0.7 m from it.
  std::string text = KickScenario("    kicker: {speed: 6}", "match: {restart_s: 0.2, field: [12, 8]}\n");
  const auto replace = [&text](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("start: {position: [4.5, 0.2], yaw_deg: 0}", "start: {position: [0.0, 2.5], yaw_deg: 90}");
  replace("position: [5.2, 0.2]", "position: [0.0, 3.2]");
  const RunResult r = RunScenario(testing::LoadText(text, "out"));
  EXPECT_EQ(r.metrics.at("match.kicks"), 1.0);
  EXPECT_EQ(r.metrics.at("match.outs"), 1.0);
  EXPECT_EQ(r.metrics.at("match.goals_total"), 0.0);
}

TEST(Match, WithoutAKickerTheBallIsOnlyPushed) {
  const Scenario kicked = testing::LoadText(KickScenario("    kicker: {speed: 6}", "match: {}\n"), "kicked");
  const Scenario pushed = testing::LoadText(KickScenario("", "match: {}\n"), "pushed");
  const RunResult with = RunScenario(kicked), without = RunScenario(pushed);
  EXPECT_EQ(without.metrics.at("match.kicks"), 0.0);
  std::printf("[ measure ] the ball's top speed: kicked %.2f m/s, pushed %.2f m/s\n", MaxBallSpeed(with),
              MaxBallSpeed(without));
  EXPECT_GT(MaxBallSpeed(with), 5.0);
  EXPECT_LT(MaxBallSpeed(without), 2.0);
}

TEST(Match, BadInputNamesTheKeyAndTheRule) {
  const struct {
    std::string kicker, match, key, rule;
  } rows[] = {
      {"    kicker: {speed: 0}", "", "robots[0].kicker.speed", "must lie in (0, 20]"},
      {"    kicker: {reach: 2}", "", "robots[0].kicker.reach", "must lie in (0, 1]"},
      {"    kicker: {kick: 1}", "", "robots[0].kicker.kick", "unknown key"},
      {"", "match: {restart_at: [0, 1e9]}\n", "match.restart_at", "must lie in [-100, 100]"},
      {"", "match: {restart_s: -1}\n", "match.restart_s", "must lie in [0, 60]"},
      {"", "match: {field: [12, 0]}\n", "match.field", "must lie in (0, 200]"},
  };
  for (const auto& row : rows) {
    SCOPED_TRACE(row.key);
    try {
      testing::LoadText(KickScenario(row.kicker, row.match), "bad");
      ADD_FAILURE() << "accepted";
    } catch (const config::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(row.key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(row.rule), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace omnisim::runner
