#include "omnisim/vision/ball_tracker.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace omnisim::vision {
namespace {

// Constant-velocity transition and white-acceleration process noise over dt.
void Transition(double dt, double accel_sigma, Eigen::Matrix4d* F, Eigen::Matrix4d* Q) {
  F->setIdentity();
  (*F)(0, 2) = dt;
  (*F)(1, 3) = dt;
  const double q = accel_sigma * accel_sigma;
  const double a = dt * dt * dt * dt / 4.0, b = dt * dt * dt / 2.0, c = dt * dt;
  Q->setZero();
  for (int i = 0; i < 2; ++i) {
    (*Q)(i, i) = q * a;
    (*Q)(i, i + 2) = (*Q)(i + 2, i) = q * b;
    (*Q)(i + 2, i + 2) = q * c;
  }
}

}  // namespace

WorldBall BallInWorld(const localization::BallObservation& ball,
                      const localization::Pose2& world_T_robot, double bearing_sigma) {
  const Vec2 p_robot(ball.range * std::cos(ball.bearing), ball.range * std::sin(ball.bearing));
  return {world_T_robot * p_robot, std::hypot(ball.range_sigma, ball.range * bearing_sigma)};
}

std::optional<BallState> FitBallHistory(const std::deque<TimedPosition>& history) {
  if (history.size() < 2) return std::nullopt;
  const double t0 = history.back().time;
  double st = 0.0, stt = 0.0;
  Vec2 sp = Vec2::Zero(), stp = Vec2::Zero();
  for (const TimedPosition& h : history) {
    const double t = h.time - t0;
    st += t;
    stt += t * t;
    sp += h.position;
    stp += t * h.position;
  }
  const double n = static_cast<double>(history.size());
  const double det = n * stt - st * st;
  if (!(std::abs(det) > 1e-12)) return std::nullopt;
  BallState s;
  s.time = t0;
  s.velocity = (n * stp - st * sp) / det;
  s.position = (sp - st * s.velocity) / n;  // the line's value at t0
  return s;
}

std::optional<core::ParamError> BallTrackerOptions::Validate() const {
  using core::ParamError;
  if (!(acceleration_sigma > 0.0)) return ParamError{"acceleration_sigma", "must be > 0"};
  if (!(gate_sigma > 0.0)) return ParamError{"gate_sigma", "must be > 0"};
  if (max_rejections < 1) return ParamError{"max_rejections", "must be >= 1"};
  if (!(max_gap > 0.0)) return ParamError{"max_gap", "must be > 0"};
  return std::nullopt;
}

BallTracker::BallTracker(BallTrackerOptions options) : options_(options) {
  if (const auto error = options_.Validate()) {
    throw std::invalid_argument("BallTrackerOptions: " + error->Message());
  }
}

bool BallTracker::Update(double time, const Vec2& position, double sigma) {
  const double r = std::max(sigma, 1e-3);
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * r * r;
  if (!has_track_ || time - time_ > options_.max_gap) {
    has_track_ = true;
    rejections_ = 0;
    time_ = time;
    x_ << position, 0.0, 0.0;
    covariance_.setZero();
    covariance_.topLeftCorner<2, 2>() = R;
    covariance_.bottomRightCorner<2, 2>() = Eigen::Matrix2d::Identity() * 4.0;  // (2 m/s)^2
    return true;
  }
  Eigen::Matrix4d F, Q;
  Transition(time - time_, options_.acceleration_sigma, &F, &Q);
  const Eigen::Vector4d x = F * x_;
  const Eigen::Matrix4d P = F * covariance_ * F.transpose() + Q;
  const Vec2 innovation = position - x.head<2>();
  const Eigen::Matrix2d S = P.topLeftCorner<2, 2>() + R;
  const double d2 = innovation.dot(S.ldlt().solve(innovation));
  if (d2 > options_.gate_sigma * options_.gate_sigma) {
    if (++rejections_ < options_.max_rejections) return false;
    // The ball really is somewhere else (a kick, a long occlusion): start again there.
    has_track_ = false;
    return Update(time, position, sigma);
  }
  rejections_ = 0;
  Eigen::Matrix<double, 4, 2> K = P.leftCols<2>() * S.inverse();
  x_ = x + K * innovation;
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = H(1, 1) = 1.0;
  const Eigen::Matrix4d I_KH = Eigen::Matrix4d::Identity() - K * H;
  covariance_ = I_KH * P * I_KH.transpose() + K * R * K.transpose();
  time_ = time;
  return true;
}

std::optional<BallState> BallTracker::Predict(double time) const {
  if (!has_track_) return std::nullopt;
  const double dt = time - time_;
  return BallState{time, x_.head<2>() + dt * x_.tail<2>(), x_.tail<2>()};
}

std::optional<BallState> BallTracker::state() const { return Predict(time_); }

}  // namespace omnisim::vision
