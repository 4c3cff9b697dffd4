#include "omnisim/runner/builtins.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "ground.h"
#include "omnisim/core/math.h"
#include "omnisim/runner/registry.h"

namespace omnisim::runner {
namespace {

double Clamp(double v, double lo, double hi) { return std::max(lo, std::min(hi, v)); }

std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

double InRange(config::MapReader& r, const std::string& key, double fallback, double lo,
               double hi) {
  const double v = r.OptionalNumber(key).value_or(fallback);
  if (!(v > lo && v <= hi)) {
    throw r.Error(key, "must lie in (" + Fmt(lo) + ", " + Fmt(hi) + "], but it is " + Fmt(v));
  }
  return v;
}

// The waypoints lie on the world's floor (issue 19: a waypoint at 1e300 m ran).
WaypointConfig ReadWaypointConfig(config::MapReader& p, const scene::World* world) {
  const std::optional<Ground> ground = world ? std::optional<Ground>(*world) : std::nullopt;
  WaypointConfig c;
  std::vector<config::MapReader> list = p.MapList("waypoints");
  if (list.empty()) throw p.Error("waypoints", "must list at least one waypoint");
  for (config::MapReader& w : list) {
    Waypoint wp;
    const std::vector<double> xy = w.NumberList("position", 2);
    wp.position = sim::Vec2(xy[0], xy[1]);
    if (ground) {
      const std::string problem = ground->Problem(wp.position, "the waypoint");
      if (!problem.empty()) throw w.Error("position", problem);
    }
    if (std::optional<double> yaw = w.OptionalNumber("yaw_deg")) wp.yaw = sim::WrapAngle(*yaw * core::kDegToRad);
    w.Finish();
    c.waypoints.push_back(wp);
  }
  c.speed = InRange(p, "speed", c.speed, 0.0, 10.0);
  c.acceleration = InRange(p, "acceleration", c.acceleration, 0.0, 20.0);
  c.tolerance = InRange(p, "tolerance", c.tolerance, 0.0, 5.0);
  c.final_tolerance = InRange(p, "final_tolerance", c.final_tolerance, 0.0, 5.0);
  c.position_gain = InRange(p, "position_gain", c.position_gain, 0.0, 100.0);
  c.heading_gain = InRange(p, "heading_gain", c.heading_gain, 0.0, 100.0);
  c.max_omega = InRange(p, "max_omega", c.max_omega, 0.0, 50.0);
  c.lookahead = InRange(p, "lookahead", c.lookahead, 0.0, 10.0);
  return c;
}

std::vector<ScriptedCommand> ReadScript(config::MapReader& p) {
  std::vector<ScriptedCommand> commands;
  std::vector<config::MapReader> list = p.MapList("commands");
  if (list.empty()) throw p.Error("commands", "must list at least one command");
  for (std::size_t i = 0; i < list.size(); ++i) {
    config::MapReader& c = list[i];
    ScriptedCommand sc;
    sc.t = c.Number("t");
    if (sc.t < 0.0) throw c.Error("t", "must be >= 0, but it is " + Fmt(sc.t));
    if (!commands.empty() && !(sc.t > commands.back().t)) {
      throw c.Error("t", "must be later than the previous command's t (" + Fmt(commands.back().t) +
                             ")");
    }
    sc.command_robot.vx = c.OptionalNumber("vx").value_or(0.0);
    sc.command_robot.vy = c.OptionalNumber("vy").value_or(0.0);
    sc.command_robot.omega = c.OptionalNumber("omega_deg").value_or(0.0) * core::kDegToRad;
    c.Finish();
    commands.push_back(sc);
  }
  return commands;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

PerceptionOutput NonePerception::Process(const CameraFrame& frame) {
  PerceptionOutput out;
  out.stamp = frame.stamp;
  out.camera = frame.camera;
  return out;
}

OdometryEstimator::OdometryEstimator(const sim::Pose2& known_world_T_robot_start)
    : world_T_odom_(known_world_T_robot_start) {}

Estimate OdometryEstimator::Update(const EstimatorInput& input) {
  Estimate e;
  e.stamp = input.odometry.stamp;
  e.valid = true;
  e.world_T_robot = world_T_odom_ * input.odometry.odom_T_robot;
  return e;
}

WaypointController::WaypointController(const WaypointConfig& config, const RobotContext& robot)
    : config_(config),
      drive_(robot.drive),
      start_(robot.known_world_T_robot_start.translation()),
      target_yaw_(robot.known_world_T_robot_start.yaw) {
  if (drive_ == sim::DriveKind::kDifferential) {
    std::vector<sim::Vec2> path{start_};
    for (const Waypoint& w : config_.waypoints) {
      if ((w.position - path.back()).norm() > 1e-6) path.push_back(w.position);
    }
    if (path.size() < 2) path.push_back(start_ + sim::Vec2(1e-3, 0.0));
    sim::PathFollowerConfig pf;
    pf.cruise_speed = config_.speed;
    pf.lookahead = config_.lookahead;
    pf.max_omega = config_.max_omega;
    pf.goal_tolerance = config_.final_tolerance;
    follower_.emplace(path, pf);
  }
}

std::vector<sim::Vec2> WaypointController::Course() const {
  std::vector<sim::Vec2> course{start_};
  for (const Waypoint& w : config_.waypoints) course.push_back(w.position);
  return course;
}

int WaypointController::WaypointsReached() const {
  if (done_) return static_cast<int>(config_.waypoints.size());
  if (follower_) {
    // Waypoints whose cumulative path length lies behind the follower's progress.
    int reached = 0;
    double s = 0.0;
    sim::Vec2 prev = start_;
    for (const Waypoint& w : config_.waypoints) {
      s += (w.position - prev).norm();
      prev = w.position;
      if (s <= follower_->progress() + config_.tolerance) ++reached;
    }
    return std::min(reached, static_cast<int>(config_.waypoints.size()) - 1);
  }
  return static_cast<int>(target_);
}

sim::Twist2 WaypointController::OmniCommand(const sim::Pose2& pose) {
  const sim::Vec2 p = pose.translation();
  const std::size_t last = config_.waypoints.size() - 1;
  while (target_ < last && (config_.waypoints[target_].position - p).norm() < config_.tolerance) {
    if (config_.waypoints[target_].yaw) target_yaw_ = *config_.waypoints[target_].yaw;
    ++target_;
  }
  const Waypoint& wp = config_.waypoints[target_];
  if (wp.yaw) target_yaw_ = *wp.yaw;
  const sim::Vec2 to_go = wp.position - p;
  const double d = to_go.norm();
  double v = 0.0;
  if (target_ < last) {
    const sim::Vec2 prev = target_ == 0 ? start_ : config_.waypoints[target_ - 1].position;
    const sim::Vec2 in = wp.position - prev;
    const sim::Vec2 out = config_.waypoints[target_ + 1].position - wp.position;
    double corner = 0.0;
    if (in.norm() > 1e-9 && out.norm() > 1e-9) {
      corner = config_.speed * std::max(0.0, in.dot(out) / (in.norm() * out.norm()));
    }
    v = std::min(config_.speed, std::sqrt(corner * corner + 2.0 * config_.acceleration * d));
  } else {
    v = std::min({config_.speed, std::sqrt(2.0 * config_.acceleration * d),
                  config_.position_gain * d});
    const bool heading_ok =
        !wp.yaw || std::abs(sim::WrapAngle(*wp.yaw - pose.yaw)) < 2.0 * core::kDegToRad;
    if (d < config_.final_tolerance && heading_ok) done_ = true;
  }
  sim::Vec2 world_v = sim::Vec2::Zero();
  if (d > 1e-12) world_v = to_go * (v / d);
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  sim::Twist2 cmd;
  cmd.vx = c * world_v.x() + s * world_v.y();
  cmd.vy = -s * world_v.x() + c * world_v.y();
  cmd.omega = Clamp(config_.heading_gain * sim::WrapAngle(target_yaw_ - pose.yaw),
                    -config_.max_omega, config_.max_omega);
  return cmd;
}

sim::Twist2 WaypointController::Command(const ControllerInput& input) {
  if (!input.estimate.valid) return {};
  if (follower_) {
    const sim::Twist2 cmd = follower_->Command(input.estimate.world_T_robot);
    if (follower_->done()) done_ = true;
    return cmd;
  }
  return OmniCommand(input.estimate.world_T_robot);
}

ScriptedController::ScriptedController(std::vector<ScriptedCommand> commands)
    : commands_(std::move(commands)) {}

sim::Twist2 ScriptedController::Command(const ControllerInput& input) {
  sim::Twist2 cmd;
  for (const ScriptedCommand& c : commands_) {
    if (c.t <= input.t + 1e-9) cmd = c.command_robot;
  }
  return cmd;
}

// ---------------------------------------------------------------------------------------------

void AddBuiltins(Registry* registry) {
  registry->AddPerception(
      "none", {"no image processing (frames are still rendered, so their cost is real)",
               [](config::MapReader&, const StageSetup&) -> Maker<Perception> {
                 return [](const RobotContext&) { return std::make_unique<NonePerception>(); };
               },
               {},
               false});
  registry->AddEstimator(
      "odometry",
      {"dead reckoning from the known start pose and the wheel encoders (no truth)",
       [](config::MapReader&, const StageSetup&) -> Maker<Estimator> {
         return [](const RobotContext& robot) {
           return std::make_unique<OdometryEstimator>(robot.known_world_T_robot_start);
         };
       },
       {},
       false});
  registry->AddController(
      "waypoint", {"drives through waypoints on the estimated pose",
                   [](config::MapReader& params, const StageSetup& setup) -> Maker<Controller> {
                     const WaypointConfig config = ReadWaypointConfig(params, setup.world);
                     return [config](const RobotContext& robot) {
                       return std::make_unique<WaypointController>(config, robot);
                     };
                   },
                   {},
                   true});
  registry->AddController(
      "scripted", {"time-stamped velocity commands, open loop (ignores the estimate)",
                   [](config::MapReader& params, const StageSetup&) -> Maker<Controller> {
                     const std::vector<ScriptedCommand> script = ReadScript(params);
                     return [script](const RobotContext&) {
                       return std::make_unique<ScriptedController>(script);
                     };
                   },
                   {},
                   false});
}

}  // namespace omnisim::runner
