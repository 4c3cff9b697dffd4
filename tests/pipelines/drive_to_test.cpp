// internal::DriveTo (pipelines/src/drive_to.h), the controllers' drive to a point, against the
// wheels' own limits: the commanded velocity is followed at most max_acceleration (as
// sim::Simulation's wheels do), one command per 1/30 s frame, applied 20 ms late.
#include <algorithm>
#include <cmath>
#include <deque>

#include <gtest/gtest.h>

#include "drive_to.h"

namespace omnisim::pipelines::internal {
namespace {

struct Drive {
  double overshoot = 0.0;     // m, beyond the target along the way
  double settled_at = -1.0;   // s, from when the robot stays within 1 cm of the target
};

// A robot on the y axis, at rest or moving at v0, sent to y = target.
Drive DriveAlongY(double target, double v0, const sim::RobotLimits& limits) {
  const double dt = 0.001, frame = 1.0 / 30.0, latency = 0.02;
  double y = 0.0, v = v0, next_frame = 0.0;
  std::deque<std::pair<double, double>> pending;  // (when it applies, commanded vy)
  double command = v0;
  Drive run;
  for (int i = 0; i < 4000; ++i) {
    const double t = i * dt;
    if (t >= next_frame - 1e-12) {
      const sim::Twist2 cmd = DriveTo(core::Pose2{0.0, y, 0.0}, Eigen::Vector2d(0.0, target), 0.0,
                                      6.0, 4.0, limits);
      pending.emplace_back(t + latency, cmd.vy);
      next_frame += frame;
    }
    while (!pending.empty() && pending.front().first <= t + 1e-12) {
      command = pending.front().second;
      pending.pop_front();
    }
    v += std::clamp(command - v, -limits.max_acceleration * dt, limits.max_acceleration * dt);
    y += v * dt;
    run.overshoot = std::max(run.overshoot, (y - target) * (target > 0 ? 1.0 : -1.0));
    if (std::abs(y - target) > 0.01) run.settled_at = -1.0;
    else if (run.settled_at < 0.0) run.settled_at = t;
  }
  return run;
}

TEST(DriveTo, ArrivesWithoutOvershootWithinTheAccelerationLimit) {
  const sim::RobotLimits limits;  // 3.5 m/s, 3 m/s^2
  for (double target : {0.1, 0.6, 1.2, -0.8}) {
    const Drive run = DriveAlongY(target, 0.0, limits);
    EXPECT_LT(run.overshoot, 0.02) << target;
    ASSERT_GT(run.settled_at, 0.0) << target;
    // Bang-bang at 3 m/s^2 needs 2 sqrt(d / a); the 80 % braking and the latency add a little.
    EXPECT_LT(run.settled_at, 2.0 * std::sqrt(std::abs(target) / limits.max_acceleration) + 0.45)
        << target;
  }
}

TEST(DriveTo, BrakesInTimeWhenItArrivesFast) {
  // Already running at the speed limit towards a target 2.5 m away: the stopping distance at
  // 3 m/s^2 is 2.04 m, so it must start braking about at once.
  const Drive run = DriveAlongY(2.5, 3.5, sim::RobotLimits{});
  EXPECT_LT(run.overshoot, 0.05);
  EXPECT_GT(run.settled_at, 0.0);
}

TEST(DriveTo, TurnsTowardsTheHeadingWithinItsLimit) {
  const sim::RobotLimits limits;
  const sim::Twist2 cmd =
      DriveTo(core::Pose2{1.0, 2.0, 0.0}, Eigen::Vector2d(1.0, 2.0), 1.0, 6.0, 4.0, limits);
  EXPECT_EQ(cmd.vx, 0.0);
  EXPECT_EQ(cmd.vy, 0.0);
  EXPECT_DOUBLE_EQ(cmd.omega, std::min(4.0, limits.max_omega));
  // In the robot frame: a robot facing +y sent towards +y drives forward (+x).
  const sim::Twist2 ahead = DriveTo(core::Pose2{0.0, 0.0, 0.5 * M_PI}, Eigen::Vector2d(0.0, 3.0),
                                    0.5 * M_PI, 6.0, 4.0, limits);
  EXPECT_NEAR(ahead.vx, limits.max_speed, 1e-9);
  EXPECT_NEAR(ahead.vy, 0.0, 1e-9);
}

}  // namespace
}  // namespace omnisim::pipelines::internal
