// The EKF beyond the paper: it ignores one bad blob the frame-by-frame method jumps on,
// recovers from a kidnapped start, degrades gracefully without landmarks (its covariance says
// how much), and beats the frame-by-frame method on a noisy drive.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/localization/frame_localizer.h"
#include "omnisim/localization/pose_filter.h"
#include "synthetic_observations.h"

namespace omnisim::localization {
namespace {

using testing::MslField;
using testing::Observe;

constexpr double kDt = 1.0 / 15.0;  // the paper's 15 frames per second

// A drive: the true poses and what a slightly noisy odometry reports, frame by frame.
struct Drive {
  std::vector<Pose2> truth;
  std::vector<OdometryReading> odometry;
};

// Drives `frames` frames with a constant body twist (per second) from `start`, with odometry
// noise of `noise` (relative, on each increment).
Drive MakeDrive(const Pose2& start, const Vec3& twist, int frames, double noise,
                std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Drive d;
  Pose2 truth = start, odom{};
  for (int i = 0; i < frames; ++i) {
    d.truth.push_back(truth);
    d.odometry.push_back({i * kDt, odom});
    const Pose2 step{twist.x() * kDt, twist.y() * kDt, twist.z() * kDt};
    truth = truth * step;
    const double scale = std::hypot(step.x, step.y) + 0.2 * std::abs(step.yaw);
    odom = odom * Pose2{step.x + noise * scale * normal(rng), step.y + noise * scale * normal(rng),
                        step.yaw + noise * scale * normal(rng)};
  }
  return d;
}

TEST(PoseFilterOptions, RejectsOptionsOutOfRange) {
  PoseFilterOptions options;
  EXPECT_FALSE(options.Validate().has_value());
  options.gate_sigma = 0.0;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->key, "gate_sigma");
  EXPECT_EQ(options.Validate()->Message(), "gate_sigma: must be > 0");
  EXPECT_THROW(PoseFilter(MslField(), options), std::invalid_argument);
}

TEST(PoseFilter, StartsFromTheFirstCaseEstimate) {
  PoseFilter filter(MslField());
  Observations nothing;
  EXPECT_FALSE(filter.Step(nothing, {0.0, Pose2{}}).initialised);
  const Pose2 truth{3.0, -2.0, 1.0};
  const auto e = filter.Step(Observe(MslField(), truth, kDt), {kDt, Pose2{}});
  EXPECT_TRUE(e.initialised);
  EXPECT_TRUE(e.reinitialised);
  EXPECT_EQ(e.frame_case, LocalizationCase::kI);
  EXPECT_LT(PositionDistance(e.world_T_robot, truth), 1e-6);
}

TEST(PoseFilter, OneBadBlobDoesNotThrowTheRobotAcrossTheField) {
  const FieldMap map = MslField();
  PoseFilter filter(map);
  FrameLocalizer paper(map);
  std::mt19937 rng(3);
  const testing::ObservationNoise noise{0.3 * core::kDegToRad, 0.02};
  const Pose2 truth{-2.0, 1.0, 0.3};
  FilterEstimate before;
  for (int i = 0; i < 20; ++i) {
    before = filter.Step(Observe(map, truth, i * kDt, noise, &rng), {i * kDt, Pose2{}});
  }
  // The bad frame: the blue goal blob is really something else, 40 degrees off and nearer.
  auto bad = Observe(map, truth, 20 * kDt, noise, &rng);
  for (GoalObservation& g : bad.goals) {
    if (g.colour != GoalColour::kBlue) continue;
    g.bearing_cw += 40 * core::kDegToRad;
    g.bearing_ccw += 40 * core::kDegToRad;
    g.bearing_centroid += 40 * core::kDegToRad;
    g.range_bearing += 40 * core::kDegToRad;
    *g.range_centre *= 0.5;
  }
  bad.posts.clear();
  const auto after = filter.Step(bad, {20 * kDt, Pose2{}});
  const auto jumped = paper.Step(bad, {20 * kDt, Pose2{}});
  std::printf("bad blob: filter moved %.3f m (rejected %d), frame-by-frame error %.2f m\n",
              PositionDistance(after.world_T_robot, before.world_T_robot), after.rejected,
              PositionDistance(jumped.world_T_robot, truth));
  EXPECT_GE(after.rejected, 2);  // both edges (the halved range's ray misses the goal)
  EXPECT_LT(PositionDistance(after.world_T_robot, truth), 0.05);
  EXPECT_LT(HeadingDistance(after.world_T_robot, truth), 1.0 * core::kDegToRad);
  EXPECT_GT(PositionDistance(jumped.world_T_robot, truth), 0.5);
}

TEST(PoseFilter, RecoversFromAKidnappedStart) {
  const FieldMap map = MslField();
  PoseFilter filter(map);
  std::mt19937 rng(7);
  const Drive drive = MakeDrive(Pose2{-3.0, -1.0, 0.2}, Vec3(0.8, 0.0, 0.3), 40, 0.02, rng);
  // The filter believes, confidently, it is 2.5 m and 50 degrees away.
  const Pose2 wrong = drive.truth[0] * Pose2{2.0, 1.5, 50 * core::kDegToRad};
  filter.Initialise(wrong, Vec3(0.01, 0.01, 0.001).asDiagonal(), 0.0);
  const testing::ObservationNoise noise{0.3 * core::kDegToRad, 0.03};
  int recovered_at = -1;
  for (int i = 1; i < static_cast<int>(drive.truth.size()); ++i) {
    const auto obs = Observe(map, drive.truth[i], i * kDt, noise, &rng);
    const auto e = filter.Step(obs, drive.odometry[i]);
    if (recovered_at < 0 && PositionDistance(e.world_T_robot, drive.truth[i]) < 0.1) {
      recovered_at = i;
    }
    if (recovered_at >= 0) {
      EXPECT_LT(PositionDistance(e.world_T_robot, drive.truth[i]), 0.15) << "frame " << i;
    }
  }
  std::printf("kidnapped start: within 0.1 m at frame %d\n", recovered_at);
  ASSERT_GE(recovered_at, 0);
  EXPECT_LE(recovered_at, 6);
}

TEST(PoseFilter, DegradesGracefullyWithoutLandmarks) {
  const FieldMap map = MslField();
  PoseFilter filter(map);
  std::mt19937 rng(13);
  const Drive drive = MakeDrive(Pose2{0.0, -2.0, 0.0}, Vec3(1.0, 0.0, 0.5), 75, 0.03, rng);
  filter.Initialise(drive.truth[0], Vec3(1e-4, 1e-4, 1e-5).asDiagonal(), 0.0);
  double previous_trace = 0.0, blind_error = 0.0;
  int within_3_sigma = 0;
  const int blind_from = 10, blind_to = 55;  // 3 s without any landmark
  for (int i = 1; i < static_cast<int>(drive.truth.size()); ++i) {
    Observations obs;
    obs.time = i * kDt;
    if (i < blind_from || i >= blind_to) obs = Observe(map, drive.truth[i], i * kDt);
    const auto e = filter.Step(obs, drive.odometry[i]);
    const double error = PositionDistance(e.world_T_robot, drive.truth[i]);
    const double trace = e.covariance.topLeftCorner<2, 2>().trace();
    if (i > blind_from && i < blind_to) {
      EXPECT_EQ(e.frame_case, LocalizationCase::kIV);
      EXPECT_GT(trace, previous_trace) << "the covariance grows while blind, frame " << i;
      EXPECT_NEAR(e.time_since_update, (i - blind_from + 1) * kDt, 1e-9);
      if (error <= 3.0 * std::sqrt(trace)) ++within_3_sigma;
      EXPECT_LT(error, 0.5);
      blind_error = error;
    }
    if (i == blind_to + 2) {
      std::printf("blind 3 s: error at the end %.3f m; %.3f m two frames after\n",
                  blind_error, error);
      EXPECT_LT(error, 0.05);
    }
    previous_trace = trace;
  }
  EXPECT_GE(within_3_sigma, (blind_to - blind_from - 1) * 9 / 10);
}

TEST(PoseFilter, BeatsTheFrameByFrameMethodOnANoisyDrive) {
  const FieldMap map = MslField();
  PoseFilter filter(map);
  FrameLocalizer paper(map);
  std::mt19937 rng(17);
  const Drive drive = MakeDrive(Pose2{-4.0, 2.0, -0.4}, Vec3(1.0, 0.2, 0.2), 150, 0.02, rng);
  const testing::ObservationNoise noise{0.5 * core::kDegToRad, 0.05};
  double filter_sum = 0.0, paper_sum = 0.0;
  int n = 0;
  for (int i = 0; i < static_cast<int>(drive.truth.size()); ++i) {
    const auto obs = testing::WithoutPosts(Observe(map, drive.truth[i], i * kDt, noise, &rng));
    const auto f = filter.Step(obs, drive.odometry[i]);
    const auto p = paper.Step(obs, drive.odometry[i]);
    if (i < 15) continue;  // one second to converge
    filter_sum += PositionDistance(f.world_T_robot, drive.truth[i]);
    paper_sum += PositionDistance(p.world_T_robot, drive.truth[i]);
    ++n;
  }
  std::printf("noisy drive, mean error: filter %.3f m, frame-by-frame %.3f m\n", filter_sum / n,
              paper_sum / n);
  EXPECT_LT(filter_sum / n, 0.5 * paper_sum / n);
  EXPECT_LT(filter_sum / n, 0.10);
}

}  // namespace
}  // namespace omnisim::localization
