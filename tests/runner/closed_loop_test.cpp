// The closed loop: driving on odometry alone ends where the noise model says; on a perfect
// estimate the robot ends on the waypoint; latency costs tracking accuracy.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/runner/run.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

constexpr double kCourseLength = 6.0;  // m, (-4, -2) -> (2, -2)

// One MSL robot drives 6 m straight along +x to a single waypoint, then holds it.
std::string StraightCourse(const std::string& odometry, const std::string& localization, int seed) {
  return R"(
world: robocup_msl_2004
duration: 7
seed: )" + std::to_string(seed) + R"(
metrics: [localization, control, odometry]
robots:
  - name: r1
    team: cyan
    start: {position: [-4, -2], yaw_deg: 0}
    odometry: )" + odometry + R"(
    localization: )" + localization + R"(
    controller: {type: waypoint, speed: 1.5, waypoints: [{position: [2, -2]}]}
)";
}

struct Drift {
  double rms_goal = 0.0;      // m, RMS of |true final position - waypoint| over seeds
  double rms_lateral = 0.0;   // m, RMS of the final y error
  double mean_distance = 0.0;  // m driven (truth)
  double max_belief = 0.0;    // m, largest |estimate - waypoint| at the end
};

Drift DriveOnOdometry(const std::string& odometry, int seeds) {
  Drift d;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Scenario s = testing::LoadText(StraightCourse(odometry, "{type: odometry}", seed), "drift");
    const RunResult r = RunScenario(s, {});
    const double goal = r.metrics.at("control.goal_error_m");
    d.rms_goal += goal * goal;
    double y = 0.0;  // the robot's last row (the ball's rows follow the robot's)
    for (const TruthRow& row : r.truth) {
      if (row.entity == 0) y = row.y;
    }
    d.rms_lateral += (y + 2.0) * (y + 2.0);
    d.mean_distance += r.metrics.at("control.distance_m");
    // The robot believes it reached the waypoint: |estimate - truth| = |waypoint - truth|.
    d.max_belief = std::max(d.max_belief, std::abs(r.metrics.at("localization.position_error_m.final") - goal));
  }
  d.rms_goal = std::sqrt(d.rms_goal / seeds);
  d.rms_lateral = std::sqrt(d.rms_lateral / seeds);
  d.mean_distance /= seeds;
  return d;
}

// Translation noise only: each axis' variance grows by k per metre, so after D metres the final
// error has E|e|^2 = 2 k D. 32 seeds estimate the RMS to about 9 % (1 / sqrt(4 N)); the
// tolerance is 30 %, over 3 standard deviations.
TEST(ClosedLoop, OdometryDriftMatchesTranslationNoise) {
  const double k = 0.0004;  // (2 cm)^2 per metre
  const Drift d = DriveOnOdometry("{translation_variance_per_metre: 0.0004, rotation_variance_per_radian: 0, "
                                  "rotation_variance_per_metre: 0}",
                                  32);
  const double predicted = std::sqrt(2.0 * k * d.mean_distance);
  EXPECT_NEAR(d.mean_distance, kCourseLength, 0.1);
  EXPECT_NEAR(d.rms_goal / predicted, 1.0, 0.30) << "RMS " << d.rms_goal << " m, predicted " << predicted;
  std::printf("translation noise: final error RMS %.4f m over 32 seeds, predicted %.4f m (ratio %.3f)\n",
              d.rms_goal, predicted, d.rms_goal / predicted);
  EXPECT_LT(d.max_belief, 0.01) << "the robot ends where it believes the waypoint is";
}

// Heading noise only: the heading random-walks by k_rt per metre and the lateral error is its
// integral, RMS sqrt(k_rt D^3 / 3) (docs/physics.md). 32 seeds: about 13 % (1 / sqrt(2 N));
// tolerance 40 %.
TEST(ClosedLoop, OdometryDriftMatchesHeadingNoise) {
  const double k = std::pow(core::kPi / 180.0, 2);  // (1 degree)^2 per metre
  const Drift d = DriveOnOdometry("{translation_variance_per_metre: 0, rotation_variance_per_radian: 0, "
                                  "rotation_variance_per_metre: 0.000304617}",
                                  32);
  const double D = d.mean_distance;
  const double predicted = std::sqrt(k * D * D * D / 3.0);
  EXPECT_NEAR(d.rms_lateral / predicted, 1.0, 0.40) << "RMS " << d.rms_lateral << " m, predicted " << predicted;
  std::printf("heading noise: final lateral error RMS %.4f m over 32 seeds, predicted %.4f m (ratio %.3f)\n",
              d.rms_lateral, predicted, d.rms_lateral / predicted);
  EXPECT_LT(d.max_belief, 0.01);
}

// The same course on the test-only perfect estimator (the true pose) ends on the waypoint
// within 1 cm, where the odometry estimator with the same (typical) noise does not.
TEST(ClosedLoop, PerfectEstimatorEndsOnTheWaypoint) {
  double odometry_rms = 0.0;
  for (int seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(seed);
    auto log = std::make_shared<testing::TruthLog>();
    const Registry registry = testing::RegistryWithTestEstimators(log);
    const Scenario s = testing::LoadText(StraightCourse("{}", "{type: perfect}", seed), "perfect", registry);
    log->Reset(s);
    const RunResult r = RunScenario(s, testing::OptionsRecording(log));
    EXPECT_LT(r.metrics.at("control.goal_error_m"), 0.01);
    EXPECT_EQ(r.metrics.at("control.courses_done"), 1.0);
    EXPECT_LT(r.metrics.at("localization.position_error_m.max"), 1e-9);

    const Scenario o = testing::LoadText(StraightCourse("{}", "{type: odometry}", seed), "odometry");
    const RunResult ro = RunScenario(o, {});
    odometry_rms += std::pow(ro.metrics.at("control.goal_error_m"), 2);
  }
  EXPECT_GT(std::sqrt(odometry_rms / 6), 0.03) << "typical noise drifts by centimetres over 6 m";
  std::printf("typical noise, 6 seeds: final error RMS %.4f m on odometry\n", std::sqrt(odometry_rms / 6));
}

// A square course at 1.5 m/s on the perfect estimator, which takes the true pose at the stamp
// of the latest perception output: with a longer processing time the controller acts on older
// poses, and both the estimate's error and the true path's distance from the course grow.
TEST(ClosedLoop, LatencyCostsTrackingAccuracy) {
  auto run = [](double processing_time) {
    auto log = std::make_shared<testing::TruthLog>();
    const Registry registry = testing::RegistryWithTestEstimators(log);
    const Scenario s = testing::LoadText(R"(
world: robocup_msl_2004
duration: 12
metrics: [localization, control]
robots:
  - name: r1
    team: cyan
    start: {position: [-2.5, -1.0], yaw_deg: 0}
    cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.8]}, rate_hz: 30}]
    processing_time: )" + std::to_string(processing_time) + R"(
    localization: {type: perfect, mode: frames}
    controller:
      type: waypoint
      speed: 1.5
      waypoints: [{position: [0.5, -1.0]}, {position: [0.5, 1.0]}, {position: [-2.5, 1.0]}, {position: [-2.5, -1.0]}]
)",
                                         "latency", registry);
    log->Reset(s);
    return RunScenario(s, testing::OptionsRecording(log));
  };
  const RunResult fast = run(0.0), slow = run(0.1), slower = run(0.25);
  const auto m = [](const RunResult& r, const char* name) { return r.metrics.at(name); };
  EXPECT_LT(m(fast, "localization.position_error_m.mean"), m(slow, "localization.position_error_m.mean"));
  EXPECT_LT(m(slow, "localization.position_error_m.mean"), m(slower, "localization.position_error_m.mean"));
  EXPECT_LT(m(fast, "control.cross_track_error_m.mean"), m(slow, "control.cross_track_error_m.mean"));
  EXPECT_LT(m(slow, "control.cross_track_error_m.mean"), m(slower, "control.cross_track_error_m.mean"));
  EXPECT_LT(m(fast, "control.cross_track_error_m.max"), m(slower, "control.cross_track_error_m.max"));
  // The estimate's age: up to a frame period without processing time, plus the processing time.
  double max_age_fast = 0.0, min_age_slower = 1e9;
  for (const EstimateRow& e : fast.estimates) max_age_fast = std::max(max_age_fast, e.age);
  for (const EstimateRow& e : slower.estimates) {
    if (e.t > 0.5) min_age_slower = std::min(min_age_slower, e.age);
  }
  EXPECT_LE(max_age_fast, 1.0 / 30.0 + 0.011);
  EXPECT_GE(min_age_slower, 0.25 - 1e-9);
  std::printf("latency 0 / 0.1 / 0.25 s: position error mean %.4f / %.4f / %.4f m, cross-track mean %.4f / %.4f / %.4f m\n",
              m(fast, "localization.position_error_m.mean"), m(slow, "localization.position_error_m.mean"),
              m(slower, "localization.position_error_m.mean"), m(fast, "control.cross_track_error_m.mean"),
              m(slow, "control.cross_track_error_m.mean"), m(slower, "control.cross_track_error_m.mean"));
}

}  // namespace
}  // namespace omnisim::runner
