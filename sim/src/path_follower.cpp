#include "omnisim/sim/path_follower.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace omnisim::sim {

std::optional<core::ParamError> PathFollowerConfig::Validate() const {
  const std::pair<const char*, double> values[] = {{"cruise_speed", cruise_speed},
                                                   {"lookahead", lookahead},
                                                   {"max_omega", max_omega},
                                                   {"goal_tolerance", goal_tolerance},
                                                   {"slowdown_distance", slowdown_distance}};
  for (const auto& [key, v] : values) {
    if (!std::isfinite(v) || v <= 0.0) return core::ParamError{key, "must be > 0"};
  }
  return std::nullopt;
}

PathFollower::PathFollower(std::vector<Vec2> world_path, const PathFollowerConfig& config)
    : path_(std::move(world_path)), config_(config) {
  if (const auto error = config.Validate()) {
    throw std::invalid_argument("path_follower." + error->Message());
  }
  if (path_.size() < 2) throw std::invalid_argument("path_follower: at least two waypoints");
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < path_.size(); ++i)
    cumulative_.push_back(cumulative_.back() + (path_[i] - path_[i - 1]).norm());
}

Vec2 PathFollower::PointAt(double s) const {
  s = std::clamp(s, 0.0, cumulative_.back());
  for (std::size_t i = 1; i < path_.size(); ++i) {
    if (s <= cumulative_[i] || i + 1 == path_.size()) {
      const double segment = cumulative_[i] - cumulative_[i - 1];
      const double t = segment > 0.0 ? (s - cumulative_[i - 1]) / segment : 1.0;
      return path_[i - 1] + std::clamp(t, 0.0, 1.0) * (path_[i] - path_[i - 1]);
    }
  }
  return path_.back();
}

Twist2 PathFollower::Command(const Pose2& world_T_robot) {
  const Vec2 p = world_T_robot.translation();
  if (done_ || (p - path_.back()).norm() < config_.goal_tolerance) {
    done_ = true;
    return {};
  }
  // Project onto the path, never moving backwards (a loop in the path is not skipped).
  double best_s = progress_;
  double best_distance = (PointAt(progress_) - p).norm();
  for (std::size_t i = 1; i < path_.size(); ++i) {
    if (cumulative_[i] < progress_) continue;
    const Vec2 a = path_[i - 1];
    const Vec2 ab = path_[i] - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double s = cumulative_[i - 1] + t * std::sqrt(len2);
    const double distance = (a + t * ab - p).norm();
    if (s >= progress_ && distance < best_distance) {
      best_distance = distance;
      best_s = s;
    }
  }
  progress_ = best_s;

  const Vec2 world_p_aim = PointAt(progress_ + config_.lookahead);
  const Vec2 robot_p_aim = world_T_robot.Inverse() * world_p_aim;
  const double distance_to_goal = (path_.back() - p).norm();
  double speed = config_.cruise_speed *
                 std::min(1.0, std::max(distance_to_goal, 0.5 * config_.goal_tolerance) /
                                   config_.slowdown_distance);
  const double aim2 = robot_p_aim.squaredNorm();
  if (robot_p_aim.x() <= 0.0 || aim2 < 1e-12) {
    // Aim point beside or behind: turn in place towards it.
    const double turn = std::atan2(robot_p_aim.y(), robot_p_aim.x());
    return {0.0, 0.0, std::clamp(2.0 * turn, -config_.max_omega, config_.max_omega)};
  }
  const double curvature = 2.0 * robot_p_aim.y() / aim2;
  double omega = curvature * speed;
  if (std::abs(omega) > config_.max_omega) {
    omega = std::copysign(config_.max_omega, omega);
    speed = std::abs(omega / curvature);
  }
  return {speed, 0.0, omega};
}

}  // namespace omnisim::sim
