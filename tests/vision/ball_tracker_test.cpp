// Ball tracking: velocity and prediction on a straight and a curved synthetic track, from the
// paper's history fit and from the Kalman filter; an outlier is ignored; a kick restarts.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/vision/ball_tracker.h"

namespace omnisim::vision {
namespace {

constexpr double kDt = 1.0 / 15.0;

TEST(FitBallHistory, ExactOnANoiselessLine) {
  std::deque<TimedPosition> history;
  for (int i = 0; i < 6; ++i) history.push_back({i * kDt, Vec2(1.0 + 2.0 * i * kDt, -0.5 * i * kDt)});
  const auto s = FitBallHistory(history);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->velocity.x(), 2.0, 1e-12);
  EXPECT_NEAR(s->velocity.y(), -0.5, 1e-12);
  EXPECT_NEAR((s->position - history.back().position).norm(), 0.0, 1e-12);
  EXPECT_FALSE(FitBallHistory({{0.0, Vec2(1, 1)}}).has_value());
}

TEST(BallTracker, StraightTrackWithNoise) {
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.02);  // 2 cm
  BallTracker tracker;
  std::deque<TimedPosition> history;
  const Vec2 v(1.5, -0.6);
  double kf_error = 0.0, fit_error = 0.0;
  int n = 0;
  for (int i = 0; i < 45; ++i) {
    const double t = i * kDt;
    const Vec2 truth = Vec2(-2.0, 1.0) + t * v;
    const Vec2 seen = truth + Vec2(noise(rng), noise(rng));
    tracker.Update(t, seen, 0.02);
    history.push_back({t, seen});
    if (history.size() > 8) history.pop_front();
    if (i < 15) continue;  // one second to settle
    kf_error += (tracker.state()->velocity - v).norm();
    fit_error += (FitBallHistory(history)->velocity - v).norm();
    ++n;
  }
  std::printf("straight track: mean velocity error KF %.3f m/s, 8-point fit %.3f m/s\n",
              kf_error / n, fit_error / n);
  EXPECT_LT(kf_error / n, 0.1);
  EXPECT_LT(fit_error / n, 0.15);
  const auto ahead = tracker.Predict(45 * kDt + 0.3);
  EXPECT_LT((ahead->position - (Vec2(-2.0, 1.0) + (45 * kDt + 0.3) * v)).norm(), 0.06);
}

TEST(BallTracker, CurvedTrack) {
  std::mt19937 rng(8);
  std::normal_distribution<double> noise(0.0, 0.02);
  BallTracker tracker;
  const double radius = 1.5, speed = 1.0;  // 1 m/s round a 1.5 m circle
  auto truth = [&](double t) {
    const double a = speed * t / radius;
    return Vec2(radius * std::cos(a), radius * std::sin(a));
  };
  double position_error = 0.0, prediction_error = 0.0;
  int n = 0;
  for (int i = 0; i < 90; ++i) {
    const double t = i * kDt;
    tracker.Update(t, truth(t) + Vec2(noise(rng), noise(rng)), 0.02);
    if (i < 15) continue;
    position_error += (tracker.state()->position - truth(t)).norm();
    prediction_error += (tracker.Predict(t + 0.2)->position - truth(t + 0.2)).norm();
    ++n;
  }
  std::printf("curved track: mean position error %.3f m, 0.2 s prediction error %.3f m\n",
              position_error / n, prediction_error / n);
  EXPECT_LT(position_error / n, 0.03);
  EXPECT_LT(prediction_error / n, 0.08);
}

TEST(BallTracker, IgnoresAnOutlierAndRestartsAfterAKick) {
  BallTracker tracker;
  for (int i = 0; i < 10; ++i) tracker.Update(i * kDt, Vec2(0.1 * i, 0.0), 0.02);
  EXPECT_FALSE(tracker.Update(10 * kDt, Vec2(3.0, 2.0), 0.02));  // an orange shirt
  EXPECT_NEAR(tracker.state()->position.x(), 0.9, 0.05);
  // The ball really moved: three consistent far measurements restart the track there.
  tracker.Update(11 * kDt, Vec2(4.0, -2.0), 0.02);
  tracker.Update(12 * kDt, Vec2(4.0, -2.0), 0.02);
  EXPECT_TRUE(tracker.Update(13 * kDt, Vec2(4.0, -2.0), 0.02));
  EXPECT_NEAR((tracker.state()->position - Vec2(4.0, -2.0)).norm(), 0.0, 0.05);
}

TEST(BallTrackerOptions, RejectsOptionsOutOfRange) {
  BallTrackerOptions options;
  options.max_gap = 0.0;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->Message(), "max_gap: must be > 0");
  EXPECT_THROW(BallTracker{options}, std::invalid_argument);
}

TEST(BallInWorld, RotatesAndTranslates) {
  localization::BallObservation ball;
  ball.bearing = core::kPi / 2;
  ball.range = 2.0;
  ball.range_sigma = 0.1;
  const WorldBall w = BallInWorld(ball, localization::Pose2{1.0, 1.0, core::kPi / 2}, 0.0);
  EXPECT_NEAR(w.position.x(), -1.0, 1e-12);
  EXPECT_NEAR(w.position.y(), 1.0, 1e-12);
  EXPECT_NEAR(w.sigma, 0.1, 1e-12);
}

}  // namespace
}  // namespace omnisim::vision
