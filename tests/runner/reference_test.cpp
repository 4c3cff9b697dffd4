// `reference:` (scenario.h Reference, docs/scenarios.md "The reference"): the scored errors are
// measured against the truth as a ground-truth instrument reads it (a laser localizer, a tape):
// seeded errors per robot and step for poses, per ball placement for the ball.
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ball_probe.h"
#include "omnisim/core/math.h"
#include "omnisim/runner/run.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

// One robot standing still for 5 s; its estimator says exactly where it stands (its known
// start) at every 10 ms update: 500 scored poses whose only error is the reference's.
std::string StandingRobot(const std::string& reference, int seed = 1) {
  return "world: robocup_msl_2004\nduration: 5.0\nseed: " + std::to_string(seed) +
         "\nrobots:\n  - name: a\n    team: cyan\n    start: {position: [0.0, 0.0], yaw_deg: 0}\n"
         "    localization: {type: tagged, value: 0, offset_m: 0}\n"
         "    controller: {type: scripted, commands: [{t: 0}]}\n" +
         reference;
}

TEST(Reference, APoseReadingHasTheStatedSpread) {
  const Registry registry = testing::RegistryWithTagged();
  const RunResult none = RunScenario(testing::LoadText(StandingRobot(""), "reference_none", registry));
  EXPECT_LT(none.metrics.at("tagged.pose.position_error_m.max"), 1e-4);  // the truth: no error
  const Scenario s = testing::LoadText(
      StandingRobot("reference: {position_sigma_m: 0.05, heading_sigma_deg: 1.0}\n"), "reference_pose", registry);
  ASSERT_TRUE(s.reference.has_value());
  const RunResult r = RunScenario(s);
  const auto& m = r.metrics;
  const double n = m.at("tagged.pose.count");
  ASSERT_GE(n, 400.0);
  // |N2(0, s)| has the mean s sqrt(pi / 2) and the standard deviation s sqrt(2 - pi / 2); the
  // tolerances are 4 standard errors of the mean over n readings.
  const double sigma = 0.05;
  EXPECT_NEAR(m.at("tagged.pose.position_error_m.mean"), sigma * std::sqrt(core::kPi / 2.0),
              4.0 * sigma * std::sqrt(2.0 - core::kPi / 2.0) / std::sqrt(n));
  // |N(0, 1 deg)|: mean sqrt(2 / pi), standard deviation sqrt(1 - 2 / pi).
  EXPECT_NEAR(m.at("tagged.pose.heading_error_deg.mean"), std::sqrt(2.0 / core::kPi),
              4.0 * std::sqrt(1.0 - 2.0 / core::kPi) / std::sqrt(n));
  // The same seed reads the same; another seed reads otherwise. truth.csv keeps the truth.
  const RunResult again = RunScenario(testing::LoadText(
      StandingRobot("reference: {position_sigma_m: 0.05, heading_sigma_deg: 1.0}\n"), "reference_again", registry));
  EXPECT_EQ(again.metrics.at("tagged.pose.position_error_m.mean"), m.at("tagged.pose.position_error_m.mean"));
  const RunResult other = RunScenario(testing::LoadText(
      StandingRobot("reference: {position_sigma_m: 0.05, heading_sigma_deg: 1.0}\n", 2), "reference_other", registry));
  EXPECT_NE(other.metrics.at("tagged.pose.position_error_m.mean"), m.at("tagged.pose.position_error_m.mean"));
  ASSERT_EQ(r.truth.size(), none.truth.size());
  for (std::size_t i = 0; i < r.truth.size(); ++i) EXPECT_EQ(r.truth[i].x, none.truth[i].x);
}

// The ball put down twice (ball_scenario_test's sweep): each placement is measured once, so the
// exact estimate's error is one value per placement; without placements, one per step.
const std::string kTwoPlacements = std::string(testing::kProbeRobot) + "reference: {ball_sigma_m: 0.02}\n";

TEST(Reference, ABallPlacementIsMeasuredOnce) {
  auto log = std::make_shared<testing::BallLog>();
  const Registry registry = testing::ProbeRegistry(log, Eigen::Vector3d::Zero());
  const Scenario placed = testing::LoadText(
      kTwoPlacements + "ball:\n  placements: {every_s: 0.5, positions: [[1, 3], [0, 3]]}\n", "reference_placed",
      registry);
  const RunResult r = RunScenario(placed, testing::RecordingBall(placed, log));
  std::map<int, std::set<double>> errors;  // placement -> the exact estimate's 3D errors
  for (const ScoredRow& row : r.scored) {
    if (row.name != "probe.ball3d") continue;
    const double e = std::hypot(row.x - row.truth_x, row.y - row.truth_y, *row.z - *row.truth_z);
    errors[static_cast<int>(std::floor(row.t / 0.5))].insert(std::round(e * 1e9));
  }
  ASSERT_EQ(errors.size(), 2u);
  for (const auto& [placement, values] : errors) EXPECT_EQ(values.size(), 1u) << "placement " << placement;
  EXPECT_GT(r.metrics.at("probe.ball3d.position_error_3d_m.max"), 1e-4);
  EXPECT_NE(*errors[0].begin(), *errors[1].begin());

  auto log2 = std::make_shared<testing::BallLog>();
  const Registry registry2 = testing::ProbeRegistry(log2, Eigen::Vector3d::Zero());
  const Scenario still = testing::LoadText(kTwoPlacements + "ball: {position: [1, 3]}\n", "reference_still",
                                           registry2);
  const RunResult s = RunScenario(still, testing::RecordingBall(still, log2));
  std::set<double> per_step;
  for (const ScoredRow& row : s.scored) {
    if (row.name == "probe.ball3d") per_step.insert(std::round(std::hypot(row.x - row.truth_x, row.y - row.truth_y) * 1e9));
  }
  EXPECT_EQ(per_step.size(), static_cast<std::size_t>(s.metrics.at("probe.ball3d.count")));
}

TEST(Reference, BadInputNamesTheKeyAndTheRule) {
  const Registry registry = testing::RegistryWithTagged();
  testing::ExpectLoadErrors("reference",
                            {{"negative", StandingRobot("reference: {position_sigma_m: -0.1}\n"), "reference.position_sigma_m", "must lie in"},
                             {"large", StandingRobot("reference: {heading_sigma_deg: 45}\n"), "reference.heading_sigma_deg", "must lie in [0, 10]"},
                             {"unknown", StandingRobot("reference: {sigma_m: 0.1}\n"), "reference.sigma_m", "unknown key"},
                             {"not_a_map", StandingRobot("reference: 0.1\n"), "reference", ""}},
                            registry);
}

}  // namespace
}  // namespace omnisim::runner
