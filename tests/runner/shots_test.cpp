// Seeded shots at a goal (`ball: {shots: ...}`) and the goal-defence metrics of a robot that
// `defends:` it: the draws, their determinism, the classification, bad input.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "omnisim/config/input_error.h"
#include "omnisim/core/math.h"
#include "omnisim/runner/outputs.h"
#include "omnisim/runner/run.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

// A robot standing still at `keeper` (x, y) defends the blue goal (mouth (-6, 0), 2 m x 1 m)
// against `count` shots.
std::string Keeper(const std::string& keeper, int seed, int count = 12, const std::string& extra = "") {
  return R"(
world: robocup_msl_2004
duration: )" + std::to_string(0.5 + 2.0 * count) + R"(
seed: )" + std::to_string(seed) + R"(
robots:
  - name: keeper
    team: cyan
    start: {position: )" + keeper + R"(, yaw_deg: 0}
    controller: {type: scripted, commands: [{t: 0}]}
    defends: {goal: goal_blue, score_as: test.keeper}
ball:
  shots: {count: )" + std::to_string(count) + R"(, every_s: 2.0, goal: goal_blue)" + extra + R"(}
)";
}

RunOptions Blank() {
  RunOptions options;
  options.frame_mode = FrameMode::kBlank;
  return options;
}

TEST(Shots, AreDrawnInFrontOfTheGoalWithinTheirRanges) {
  const Scenario s = testing::LoadText(Keeper("[5, 3]", 1, 40, ", chip_share: 0.5, aim_margin: 0.3"), "shots_ranges");
  ASSERT_TRUE(s.ball.shots.has_value());
  const std::vector<Shot>& shots = s.ball.shots->shots;
  ASSERT_EQ(shots.size(), 40u);
  ASSERT_EQ(s.ball.kicks.size(), 40u);  // each shot is a kick from its point
  int chips = 0, wide = 0;
  for (std::size_t k = 0; k < shots.size(); ++k) {
    const Shot& shot = shots[k];
    SCOPED_TRACE(k);
    EXPECT_DOUBLE_EQ(shot.t, 0.5 + 2.0 * static_cast<double>(k));
    const double r = std::hypot(shot.from.x() + 6.0, shot.from.y());
    EXPECT_GE(r, 3.0);
    EXPECT_LE(r, 8.0);
    // In front of the goal (within 60 deg of its axis) and on the 12 x 8 m carpet.
    EXPECT_GE(shot.from.x() + 6.0, r * std::cos(60.0 * core::kDegToRad) - 1e-9);
    EXPECT_LE(std::abs(shot.from.y()), 4.0 - s.ball.radius);
    EXPECT_DOUBLE_EQ(shot.from.z(), s.ball.radius);
    EXPECT_LE(std::abs(shot.aim_y), 1.0 + 0.3);
    wide += std::abs(shot.aim_y) > 1.0 ? 1 : 0;
    EXPECT_GE(shot.speed, 6.0);
    EXPECT_LE(shot.speed, 11.0);
    const double elevation = shot.elevation * core::kRadToDeg;
    if (shot.chip) {
      ++chips;
      EXPECT_GE(elevation, 20.0);
      EXPECT_LE(elevation, 40.0);
    } else {
      EXPECT_GE(elevation, 0.0);
      EXPECT_LE(elevation, 4.0);
    }
    // Aimed at the point on the goal line (x = -6) at aim_y.
    const double along = (-6.0 - shot.from.x()) / std::cos(shot.azimuth);
    EXPECT_NEAR(shot.from.y() + along * std::sin(shot.azimuth), -shot.aim_y, 1e-9);  // goal y points to -world y
    EXPECT_EQ(s.ball.kicks[k].time, shot.t);
    EXPECT_EQ(*s.ball.kicks[k].world_p_ball, shot.from);
  }
  EXPECT_GT(chips, 10);
  EXPECT_LT(chips, 30);
  EXPECT_GT(wide, 0);  // the margin lets some shots miss
}

TEST(Shots, WithoutAKeeperInTheWayEveryShotOnTargetIsAGoal) {
  // The keeper stands far from the goal: the run's ball flies as the ball-only simulation does.
  const Scenario s = testing::LoadText(Keeper("[5, 3]", 2), "shots_no_keeper");
  const RunResult r = RunScenario(s, Blank());
  ASSERT_EQ(r.shots.size(), 12u);
  int on_target = 0;
  for (const ShotRow& row : r.shots) {
    EXPECT_EQ(row.outcome, row.on_target ? "goal" : "off_target") << row.t;
    on_target += row.on_target ? 1 : 0;
  }
  EXPECT_GT(on_target, 0);
  EXPECT_LT(on_target, 12);
  EXPECT_EQ(r.metrics.at("test.keeper.shots"), 12.0);
  EXPECT_EQ(r.metrics.at("test.keeper.on_target"), on_target);
  EXPECT_EQ(r.metrics.at("test.keeper.goals"), on_target);
  EXPECT_EQ(r.metrics.at("test.keeper.saved"), 0.0);
  EXPECT_EQ(r.metrics.at("test.keeper.save_rate"), 0.0);
}

TEST(Shots, AKeeperInTheMouthSavesSomeAndTheSameSeedGivesTheSameShotsCsv) {
  const Scenario s = testing::LoadText(Keeper("[-5.6, 0]", 3), "shots_keeper");
  const RunResult a = RunScenario(s, Blank());
  const RunResult b = RunScenario(testing::LoadText(Keeper("[-5.6, 0]", 3), "shots_keeper_again"), Blank());
  const RunResult c = RunScenario(testing::LoadText(Keeper("[-5.6, 0]", 4), "shots_keeper_other"), Blank());
  const std::string csv = ShotsCsv(a);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,from_x,from_y,aim_y,speed,elevation_deg,on_target,outcome");
  EXPECT_EQ(csv, ShotsCsv(b));
  EXPECT_NE(csv, ShotsCsv(c));
  const double saved = a.metrics.at("test.keeper.saved"), on_target = a.metrics.at("test.keeper.on_target");
  EXPECT_GT(saved, 0.0);
  EXPECT_DOUBLE_EQ(a.metrics.at("test.keeper.save_rate"), saved / on_target);
  EXPECT_EQ(saved + a.metrics.at("test.keeper.goals"), on_target);  // nothing off target went in
  // The names are declared: MetricNames lists them, expect: may use them.
  const std::vector<std::string> names = MetricNames(s);
  for (const char* q : {"shots", "on_target", "saved", "goals", "save_rate"}) {
    EXPECT_TRUE(std::binary_search(names.begin(), names.end(), std::string("test.keeper.") + q)) << q;
  }
  // shots.csv is among the run's files.
  const std::string dir = testing::TempFolder("shots_files");
  WriteRunFiles(s, a, dir);
  EXPECT_EQ(testing::ReadFile(dir + "/shots.csv"), csv);
}

TEST(Shots, NoShotOnTargetWritesNoSaveRate) {
  // Every shot a steep chip (60-70 deg at 11 m/s from 7-8 m): each flies over the 1 m bar.
  const Scenario s = testing::LoadText(
      Keeper("[5, 3]", 5, 4, ", chip_share: 1, chip_elevation_deg: [60, 70], speed: [11, 11], distance: [7, 8]"),
      "shots_none_on_target");
  const RunResult r = RunScenario(s, Blank());
  EXPECT_EQ(r.metrics.at("test.keeper.on_target"), 0.0);
  EXPECT_EQ(r.metrics.count("test.keeper.save_rate"), 0u);
}

TEST(Shots, BadInputNamesFileLineKeyAndRule) {
  const auto replace = [](std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  };
  const std::string good = Keeper("[5, 3]", 1, 3);
  const std::vector<testing::BadCase> cases = {
      {"goal", replace(good, "goal: goal_blue}\n", "goal: goal_red}\n"), "ball.shots.goal", "not a goal of world"},
      {"count", replace(good, "count: 3", "count: 4"), "ball.shots.count", "not inside the duration"},
      {"count_zero", replace(good, "count: 3", "count: 0"), "ball.shots.count", "must lie in [1, 100000]"},
      {"every", replace(good, "every_s: 2.0", "every_s: 0"), "ball.shots.every_s", "must lie in (0, 3600]"},
      {"range", good.substr(0, good.size() - 2) + ", speed: [9, 6]}\n", "ball.shots.speed", "low <= high"},
      {"share", good.substr(0, good.size() - 2) + ", chip_share: 2}\n", "ball.shots.chip_share", "must lie in [0, 1]"},
      {"unknown", good.substr(0, good.size() - 2) + ", spin: 3}\n", "ball.shots.spin", "unknown key"},
      {"far", good.substr(0, good.size() - 2) + ", distance: [20, 30]}\n", "ball.shots.distance", "in 1000 draws"},
      {"with_placements", replace(good, "  shots:", "  placements: {every_s: 1, positions: [[0, 0]]}\n  shots:"),
       "ball.shots", "placements or shots"},
      {"defends_no_shots", replace(good, "  shots: {count: 3, every_s: 2.0, goal: goal_blue}", "  position: [0, 0]"),
       "robots[0].defends", "needs shots"},
      {"defends_other_goal", replace(good, "defends: {goal: goal_blue", "defends: {goal: goal_yellow"),
       "robots[0].defends.goal", "the shots go at 'goal_blue'"},
      {"score_as", replace(good, "score_as: test.keeper", "score_as: 'test..keeper'"), "robots[0].defends.score_as",
       "dotted name"},
  };
  testing::ExpectLoadErrors("bad_shots", cases);
}

}  // namespace
}  // namespace omnisim::runner
