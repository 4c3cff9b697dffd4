// Path following for the museum robot's differential base: pure pursuit on a polyline.
//
// The controller reads a pose (truth or an estimate: the caller decides) and returns a velocity
// command (v, 0, omega) in the robot frame. It aims at the point one lookahead distance further
// along the path than the robot's projection onto it, and steers on the arc through that point
// (curvature 2 y / L^2 in the robot frame). It slows down over the last metre, turns in place when
// the aim point is behind, and stops within goal_tolerance of the last waypoint.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "omnisim/core/param_error.h"
#include "omnisim/sim/types.h"

namespace omnisim::sim {

struct PathFollowerConfig {
  double cruise_speed = 0.4;     // m/s
  double lookahead = 0.5;        // m
  double max_omega = 1.0;        // rad/s
  double goal_tolerance = 0.05;  // m
  double slowdown_distance = 1.0;  // m before the goal where the speed ramps to zero

  // The first broken rule (key "cruise_speed", "lookahead", ...), or nothing.
  std::optional<core::ParamError> Validate() const;
};

class PathFollower {
 public:
  // world_path: at least two waypoints (m, world frame).
  PathFollower(std::vector<Vec2> world_path, const PathFollowerConfig& config);

  Twist2 Command(const Pose2& world_T_robot);
  bool done() const { return done_; }
  // Distance along the path of the robot's projection (m).
  double progress() const { return progress_; }
  double length() const { return cumulative_.back(); }

 private:
  Vec2 PointAt(double s) const;

  std::vector<Vec2> path_;
  std::vector<double> cumulative_;  // m, path length at each waypoint
  PathFollowerConfig config_;
  double progress_ = 0.0;
  bool done_ = false;
};

}  // namespace omnisim::sim
