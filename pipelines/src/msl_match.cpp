// The MSL match's players (issue 18, scenario msl_match): a simple scripted game on each robot's
// own estimate of its pose and of the ball. Roles:
//   keeper    on its goal's line, between the ball and the goal's centre;
//   attacker  to a point behind the ball on the line from the opponents' goal through the ball,
//             then onto the ball facing that goal (the robot's kicker, scenario `kicker:`, fires
//             when the ball lies at it);
//   defender  its formation place, drawn towards the ball by `follow` of the way.
// Kick-off (`kickoff: wait`): while its ball estimate lies within 0.3 m of the centre spot, a
// player stays out of the centre circle (the MSL rule for the side not kicking off; here the
// scenario names that side, for every restart).
// A player keeps its last ball estimate for `ball_memory_s` (a ball right at a robot is hidden
// from its own omni camera by its body); without one it goes to its formation place and turns
// to look for the ball.
#include "omnisim/pipelines/msl_match.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omnisim/config/yaml_reader.h"
#include "omnisim/core/math.h"
#include "omnisim/scene/world.h"
#include "drive_to.h"
#include "stage_util.h"

namespace omnisim::pipelines {
namespace {

using internal::InRange;
using runner::Estimate;
using runner::Maker;
using runner::RobotContext;
using runner::StageSetup;

enum class Role { kKeeper, kAttacker, kDefender };

struct PlayerConfig {
  Role role = Role::kDefender;
  Eigen::Vector2d own_goal = Eigen::Vector2d::Zero();   // the mouth's centre of the goal defended
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();       // the mouth's centre of the goal attacked
  Eigen::Vector2d home = Eigen::Vector2d::Zero();       // the formation place
  double follow = 0.4;     // defender: share of the way from home to the ball
  double behind = 0.45;    // attacker: m behind the ball when lining up
  double line_up = 0.25;   // attacker: m from the lining-up point within which it goes for the ball
  double keeper_line = 0.5;  // keeper: m in front of its goal line
  double keeper_reach = 1.2;  // keeper: m either side of the goal's centre
  double ball_memory_s = 2.0;
  bool wait_at_kickoff = false;
  double centre_circle = 1.0;  // m, the radius the waiting side keeps out of
  double gain = 3.0;
  double heading_gain = 4.0;
};

class Player : public runner::Controller {
 public:
  Player(const PlayerConfig& c, const RobotContext& robot) : c_(c), limits_(robot.limits) {}

  sim::Twist2 Command(const runner::ControllerInput& in) override {
    const Estimate& e = in.estimate;
    if (!e.valid) return {};
    const Eigen::Vector2d me = e.world_T_robot.translation();
    if (e.world_p_ball) {
      last_ball_ = e.world_p_ball->head<2>();
      last_ball_t_ = in.t;
    }
    if (!last_ball_ || in.t - last_ball_t_ > c_.ball_memory_s) {
      // Look for the ball from the formation place: turn slowly.
      sim::Twist2 cmd = internal::DriveTo(e.world_T_robot, c_.home, e.world_T_robot.yaw, c_.gain, 0.0, limits_);
      cmd.omega = 0.6;
      return cmd;
    }
    const Eigen::Vector2d ball = *last_ball_;
    const auto facing = [&](const Eigen::Vector2d& to) {
      const Eigen::Vector2d d = to - me;
      return d.norm() > 1e-3 ? std::atan2(d.y(), d.x()) : e.world_T_robot.yaw;
    };
    if (c_.wait_at_kickoff && ball.norm() < 0.3 && c_.role != Role::kKeeper) {
      // Its formation place, pushed out of the centre circle.
      Eigen::Vector2d target = c_.home;
      if (target.norm() < c_.centre_circle + 0.3) {
        const Eigen::Vector2d out = target.norm() > 1e-6 ? target.normalized() : (me.normalized());
        target = (c_.centre_circle + 0.3) * out;
      }
      return internal::DriveTo(e.world_T_robot, target, facing(ball), c_.gain, c_.heading_gain, limits_);
    }
    switch (c_.role) {
      case Role::kKeeper: {
        const Eigen::Vector2d out = (Eigen::Vector2d(0.0, 0.0) - c_.own_goal).normalized();
        Eigen::Vector2d target = c_.own_goal + c_.keeper_line * out;
        target.y() = std::clamp(ball.y(), c_.own_goal.y() - c_.keeper_reach, c_.own_goal.y() + c_.keeper_reach);
        return internal::DriveTo(e.world_T_robot, target, facing(ball), c_.gain, c_.heading_gain, limits_);
      }
      case Role::kAttacker: {
        const Eigen::Vector2d shot = (c_.goal - ball).normalized();
        const Eigen::Vector2d lined = ball - c_.behind * shot;
        // Lined up, or already behind the ball and close to it: onto the ball.
        const bool behind_ball = (ball - me).dot(shot) > 0.0 && (ball - me).norm() < c_.behind;
        const bool ready = (me - lined).norm() < c_.line_up || behind_ball;
        const Eigen::Vector2d target = ready ? ball : lined;
        return internal::DriveTo(e.world_T_robot, target, std::atan2(shot.y(), shot.x()), c_.gain, c_.heading_gain,
                                 limits_);
      }
      case Role::kDefender:
        break;
    }
    const Eigen::Vector2d target = c_.home + c_.follow * (ball - c_.home);
    return internal::DriveTo(e.world_T_robot, target, facing(ball), c_.gain, c_.heading_gain, limits_);
  }

 private:
  PlayerConfig c_;
  sim::RobotLimits limits_;
  std::optional<Eigen::Vector2d> last_ball_;  // m, world
  double last_ball_t_ = 0.0;                  // s
};

Eigen::Vector2d GoalMouth(config::MapReader& p, const std::string& key, const scene::World& world,
                          const std::string& world_file) {
  const std::string name = p.String(key);
  for (const scene::GoalLandmark& g : world.landmarks.goals) {
    if (g.name == name) return g.mouth_centre;
  }
  throw p.Error(key, "the world " + world_file + " has no goal '" + name + "'");
}

Maker<runner::Controller> PlayerFactory(config::MapReader& p, const StageSetup& setup) {
  PlayerConfig c;
  const std::string role = p.String("role");
  if (role == "keeper") {
    c.role = Role::kKeeper;
  } else if (role == "attacker") {
    c.role = Role::kAttacker;
  } else if (role == "defender") {
    c.role = Role::kDefender;
  } else {
    throw p.Error("role", "must be keeper, attacker or defender, but it is '" + role + "'");
  }
  const scene::World& world = internal::WorldOf(setup);
  c.own_goal = GoalMouth(p, "defends", world, setup.world_file);
  c.goal = GoalMouth(p, "attacks", world, setup.world_file);
  if ((c.goal - c.own_goal).norm() < 1e-6) throw p.Error("attacks", "must be another goal than 'defends'");
  const std::vector<double> home = p.NumberList("home", 2);
  for (const double v : home) {
    if (!(std::abs(v) <= 100.0)) throw p.Error("home", "every coordinate must lie in [-100, 100] m");
  }
  c.home = Eigen::Vector2d(home[0], home[1]);
  c.follow = InRange(p, "follow", c.follow, 0.0, 1.0);
  c.behind = InRange(p, "behind", c.behind, 0.1, 3.0);
  c.line_up = InRange(p, "line_up", c.line_up, 0.01, 3.0);
  c.keeper_line = InRange(p, "keeper_line", c.keeper_line, 0.0, 3.0);
  c.keeper_reach = InRange(p, "keeper_reach", c.keeper_reach, 0.0, 5.0);
  c.ball_memory_s = InRange(p, "ball_memory_s", c.ball_memory_s, 0.0, 60.0);
  const std::string kickoff = p.OptionalString("kickoff").value_or("take");
  if (kickoff != "take" && kickoff != "wait") {
    throw p.Error("kickoff", "must be take or wait, but it is '" + kickoff + "'");
  }
  c.wait_at_kickoff = kickoff == "wait";
  c.gain = InRange(p, "gain", c.gain, 0.1, 50.0);
  c.heading_gain = InRange(p, "heading_gain", c.heading_gain, 0.0, 50.0);
  return [c](const RobotContext& robot) { return std::make_unique<Player>(c, robot); };
}

}  // namespace

void AddMslMatch(runner::Registry* registry) {
  registry->AddController("msl_player",
                          {"an MSL player of a scripted game: keeper, attacker or defender, on its own estimates",
                           PlayerFactory, {}, false});
}

}  // namespace omnisim::pipelines
