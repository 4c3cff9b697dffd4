// The perspective camera's pan and tilt from the omni camera (localization/stuttgart_calibration.h,
// the paper's Sec. III.B): a knocked front camera recovered from still ground balls.
#include "omnisim/localization/stuttgart_calibration.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/localization/stuttgart.h"
#include "stuttgart_fixtures.h"

namespace omnisim::localization {
namespace {

using testing::Knocked;
using Vec3 = Eigen::Vector3d;

constexpr double kDeg = core::kDegToRad;

// Ground balls 1.4 to 2.6 m ahead, within 10 degrees of ahead: still, near the robot.
std::vector<Vec3> GroundBalls() {
  std::vector<Vec3> balls;
  for (const double d : {1.4, 2.0, 2.6}) {
    for (const double phi : {-10.0, 0.0, 10.0}) {
      balls.emplace_back(d * std::cos(phi * kDeg), d * std::sin(phi * kDeg), kStuttgartBallRadius);
    }
  }
  return balls;
}

// The pair the pipeline would make: the omni ground estimate and the front camera's ray as seen
// through the true (knocked) mount but expressed with the mount the robot believes in.
std::optional<PanTiltSample> Sample(const Vec3& robot_p_ball, const Eigen::Isometry3d& true_mount,
                                    const Eigen::Isometry3d& believed_mount, double sigma_px, core::Rng* rng) {
  const testing::DetectionNoise noise{sigma_px, sigma_px};
  MountedCamera front = testing::StuttgartFront();
  front.robot_T_sensor = true_mount;
  const std::optional<BallRay> omni = testing::ObserveBall(testing::StuttgartOmni(), robot_p_ball, 0.0, noise, rng);
  const std::optional<BallDetection> seen = testing::DetectBall(front, robot_p_ball, kStuttgartBallRadius, noise, rng);
  if (!omni || !seen) return std::nullopt;
  front.robot_T_sensor = believed_mount;  // the pipeline's BallRay uses what it believes
  const std::optional<BallRay> ray = MakeBallRay(*seen, front, 0.0);
  const std::optional<Vec3> ground = EstimateOmni(*omni);
  if (!ray || !ground) return std::nullopt;
  return MakePanTiltSample(*ground, ray->direction, believed_mount);
}

double PanOf(const Eigen::Isometry3d& mount, const Eigen::Isometry3d& nominal) {
  const Vec3 ahead = mount.linear() * Vec3::UnitZ();
  const Vec3 ahead0 = nominal.linear() * Vec3::UnitZ();
  return std::atan2(ahead.y(), ahead.x()) - std::atan2(ahead0.y(), ahead0.x());
}

TEST(StuttgartCalibration, RecoversAKnockedPanAndTiltFromNoiselessSamples) {
  const Eigen::Isometry3d nominal = testing::StuttgartFront().robot_T_sensor;
  for (const auto& [pan, tilt] : {std::pair{3.0, 0.0}, std::pair{-3.0, 1.5}, std::pair{0.0, -2.0}}) {
    const Eigen::Isometry3d knocked = Knocked(nominal, pan * kDeg, tilt * kDeg);
    std::vector<PanTiltSample> samples;
    for (const Vec3& p : GroundBalls()) {
      if (const std::optional<PanTiltSample> s = Sample(p, knocked, nominal, 0.0, nullptr)) samples.push_back(*s);
    }
    ASSERT_GE(samples.size(), 6u);
    const std::optional<PanTiltCalibration> c = CalibratePanTilt(nominal, samples);
    ASSERT_TRUE(c);
    std::printf("knock pan %.1f tilt %.1f deg: recovered %.4f %.4f deg, residual %.4f deg (before %.3f)\n", pan, tilt,
                c->pan / kDeg, c->tilt / kDeg, c->rms_residual / kDeg, c->rms_before / kDeg);
    EXPECT_NEAR(c->pan / kDeg, pan, 0.1);
    EXPECT_NEAR(c->tilt / kDeg, tilt, 0.1);
    EXPECT_LT(c->rms_residual / kDeg, 0.05);
    EXPECT_GT(c->rms_before, c->rms_residual);
    EXPECT_LT(Eigen::AngleAxisd(c->robot_T_sensor.linear().transpose() * knocked.linear()).angle() / kDeg, 0.1);
    EXPECT_TRUE(c->robot_T_sensor.translation().isApprox(nominal.translation()));
    EXPECT_EQ(c->samples, static_cast<int>(samples.size()));
  }
}

TEST(StuttgartCalibration, AveragesPixelNoiseOverManySamples) {
  const Eigen::Isometry3d nominal = testing::StuttgartFront().robot_T_sensor;
  const Eigen::Isometry3d knocked = Knocked(nominal, 3.0 * kDeg, 1.0 * kDeg);
  core::Rng rng(5);
  std::vector<PanTiltSample> samples;
  for (int repeat = 0; repeat < 5; ++repeat) {
    for (const Vec3& p : GroundBalls()) {
      if (const std::optional<PanTiltSample> s = Sample(p, knocked, nominal, 0.5, &rng)) samples.push_back(*s);
    }
  }
  const std::optional<PanTiltCalibration> c = CalibratePanTilt(nominal, samples);
  ASSERT_TRUE(c);
  std::printf("0.5 px noise, %d samples: pan %.3f tilt %.3f deg (true 3, 1)\n", c->samples, c->pan / kDeg, c->tilt / kDeg);
  EXPECT_NEAR(c->pan / kDeg, 3.0, 0.1);
  EXPECT_NEAR(c->tilt / kDeg, 1.0, 0.2);
  PanTiltOptions pan_only;
  pan_only.estimate_tilt = false;
  const std::optional<PanTiltCalibration> p = CalibratePanTilt(nominal, samples, pan_only);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->tilt, 0.0);
  EXPECT_NEAR(p->pan / kDeg, 3.0, 0.15);
}

TEST(StuttgartCalibration, RefusesWhatCannotBeSolved) {
  const Eigen::Isometry3d nominal = testing::StuttgartFront().robot_T_sensor;
  EXPECT_FALSE(CalibratePanTilt(nominal, {}));
  // A ball behind the camera.
  EXPECT_FALSE(CalibratePanTilt(nominal, {PanTiltSample{Vec3(-2.0, 0.0, 0.11), Vec3::UnitZ()}}));
  // At the camera.
  EXPECT_FALSE(CalibratePanTilt(nominal, {PanTiltSample{nominal.translation(), Vec3::UnitZ()}}));
  // A correction beyond max_correction_deg (a wrong pairing): 40 degrees to the side.
  const Vec3 aside = nominal.translation() + 2.0 * Vec3(std::cos(40 * kDeg), std::sin(40 * kDeg), 0.0);
  EXPECT_FALSE(CalibratePanTilt(nominal, {PanTiltSample{aside, Vec3::UnitZ()}}));
  EXPECT_FALSE(Disagreement(nominal, PanTiltSample{Vec3(-2.0, 0.0, 0.11), Vec3::UnitZ()}));
  PanTiltOptions bad;
  bad.iterations = 0;
  EXPECT_EQ(bad.Validate()->key, "iterations");
  RecalibratorOptions rbad;
  rbad.window = 2;
  EXPECT_EQ(rbad.Validate()->key, "window");
  EXPECT_THROW(PerspectiveRecalibrator(nominal, rbad), std::invalid_argument);
}

// During a run: the ball lies still at a few places; the front camera is knocked by 3 degrees
// part way. The recalibrator holds still before, detects the knock, and brings the bearing error
// under the 0.3 degrees.
TEST(StuttgartRecalibrator, DetectsAKnockAndRecovers) {
  const Eigen::Isometry3d nominal = testing::StuttgartFront().robot_T_sensor;
  const Eigen::Isometry3d knocked = Knocked(nominal, 3.0 * kDeg, 0.0);
  PerspectiveRecalibrator recalibrator(nominal);
  core::Rng rng(9);
  const std::vector<Vec3> balls = GroundBalls();
  int knocks = 0, changes = 0, first_knock = -1, pairs = 0;
  for (int i = 0; i < 200; ++i) {
    const bool after = i >= 60;
    const Vec3& p = balls[(i / 20) % balls.size()];  // still for 20 frames at each place
    const std::optional<PanTiltSample> s = Sample(p, after ? knocked : nominal, recalibrator.robot_T_sensor(), 0.3, &rng);
    if (!s) continue;
    ++pairs;
    const RecalibrationStep step = recalibrator.Add(*s);
    if (!after) {
      EXPECT_FALSE(step.knock) << i;
      EXPECT_FALSE(step.changed) << i;
    }
    if (step.knock) {
      ++knocks;
      if (first_knock < 0) first_knock = i;
    }
    changes += step.changed ? 1 : 0;
  }
  ASSERT_GT(pairs, 150);
  std::printf("knock at pair 60 detected at %d; %d knock(s), %d re-estimates; pan now %.3f deg (true 3)\n",
              first_knock, knocks, changes, PanOf(recalibrator.robot_T_sensor(), nominal) / kDeg);
  EXPECT_GE(first_knock, 60);
  EXPECT_LE(first_knock, 60 + RecalibratorOptions{}.knock_samples);
  EXPECT_EQ(knocks, 1);
  EXPECT_GT(changes, 1);
  EXPECT_NEAR(PanOf(recalibrator.robot_T_sensor(), nominal) / kDeg, 3.0, 0.15);
  // The bearing error now, over every place, noiseless.
  for (const Vec3& p : balls) {
    const std::optional<PanTiltSample> s = Sample(p, knocked, recalibrator.robot_T_sensor(), 0.0, nullptr);
    ASSERT_TRUE(s);
    const std::optional<RayDisagreement> d = Disagreement(recalibrator.robot_T_sensor(), *s);
    ASSERT_TRUE(d);
    EXPECT_LT(std::abs(d->bearing) / kDeg, 0.3);
  }
}

}  // namespace
}  // namespace omnisim::localization
