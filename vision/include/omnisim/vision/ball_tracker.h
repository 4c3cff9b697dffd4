// Ball tracking (Sun et al. Sec. 3.1: "by keeping a history list of positions ... the heading
// and velocities can be determined in order to predict the ball's position").
//
// The ball's ground position in the world comes from its bearing and calibrated range in the
// robot frame, moved by the robot's pose estimate: p_world = world_T_robot * p_robot
// (BallInWorld). Two estimators of its velocity:
//   FitBallHistory  the paper's history list: a least-squares straight line, position and
//                   velocity at the newest time, over the last N positions;
//   BallTracker     a constant-velocity Kalman filter over (x, y, vx, vy) with white
//                   acceleration noise, each measurement weighted by its range's standard
//                   deviation and gated, so one wrong orange blob does not move the ball.
#pragma once

#include <deque>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "omnisim/core/param_error.h"
#include "omnisim/localization/observation.h"
#include "omnisim/localization/pose.h"

namespace omnisim::vision {

using Vec2 = Eigen::Vector2d;

// The ball in the world (and its position standard deviation, m, from the range's and a
// bearing sigma), from a robot-frame observation and the robot's pose.
struct WorldBall {
  Vec2 position;   // m
  double sigma = 0.0;  // m
};
WorldBall BallInWorld(const localization::BallObservation& ball,
                      const localization::Pose2& world_T_robot,
                      double bearing_sigma = 0.01);

struct TimedPosition {
  double time = 0.0;  // s
  Vec2 position;      // m
};

struct BallState {
  double time = 0.0;  // s
  Vec2 position;      // m
  Vec2 velocity;      // m/s
  // Where the ball will be `dt` seconds later at this velocity.
  Vec2 Predict(double dt) const { return position + dt * velocity; }
};

// Least-squares line through the history (at least 2 positions at distinct times).
std::optional<BallState> FitBallHistory(const std::deque<TimedPosition>& history);

struct BallTrackerOptions {
  double acceleration_sigma = 1.0;  // m/s^2: white acceleration noise (rolling, deflections)
  double gate_sigma = 4.0;          // measurements beyond this many sigma are rejected
  int max_rejections = 3;           // ... unless this many in a row: then restart there
  double max_gap = 1.0;             // s without a measurement before the track is dropped

  // The first option out of range (its key and the rule), or nothing.
  std::optional<core::ParamError> Validate() const;
};

class BallTracker {
 public:
  // Throws std::invalid_argument for invalid options.
  explicit BallTracker(BallTrackerOptions options = {});

  // Feeds a world position with its standard deviation; returns false when it was gated out.
  bool Update(double time, const Vec2& position, double sigma);
  // The state moved on to `time` (no update), nullopt without a track.
  std::optional<BallState> Predict(double time) const;
  std::optional<BallState> state() const;
  const Eigen::Matrix4d& covariance() const { return covariance_; }
  void Reset() { has_track_ = false; }

 private:
  BallTrackerOptions options_;
  bool has_track_ = false;
  int rejections_ = 0;
  double time_ = 0.0;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();  // x, y, vx, vy
  Eigen::Matrix4d covariance_ = Eigen::Matrix4d::Identity();
};

}  // namespace omnisim::vision
