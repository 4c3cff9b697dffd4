// Bodies built from a few parameters: RoboCup Middle Size League robots, the museum guide robot
// and the ball. Body frame: origin on the floor under the body's centre (the ball: its centre),
// x forward, z up. Every part carries the body's name, the object name of the id legend.
#pragma once

#include <optional>
#include <string>

#include "omnisim/optics/types.h"
#include "omnisim/scene/pillar.h"
#include "omnisim/scene/world.h"

namespace omnisim::scene {

enum class Team { kCyan, kMagenta };

// "cyan" or "magenta"; nullopt for anything else.
std::optional<Team> TeamFromName(const std::string& name);
Eigen::Vector3f TeamColour(Team team);

// A MSL robot of the 2004 rules: a black body within 0.5 x 0.5 x 0.8 m, a team-colour band
// around it, and a camera mast with a mirror on top. The mirror and the top of the mast are
// self_view = false (a camera mounted on this robot does not see them; other robots do). An
// optional support pillar (pillar.h) stands beside the mast; every camera sees it, its own too.
struct MslRobotParams {
  std::string name = "robot";
  Team team = Team::kCyan;
  double footprint_x = 0.45;    // m, body length along x; (0, 0.5]
  double footprint_y = 0.45;    // m, body width along y; (0, 0.5]
  double height = 0.50;         // m, top of the black body; (0, 0.8]
  double mast_height = 0.70;    // m, floor to the mast top = the mirror's lowest point; > height
  double mirror_radius = 0.04;  // m, (0, 0.25]
  double mirror_height = 0.03;  // m, vertical extent of the mirror; mirror top <= 1.0 m
  std::optional<PillarParams> pillar;  // none by default

  static std::optional<optics::ParamError> Validate(const MslRobotParams& params);
};
Body MakeMslRobot(const MslRobotParams& params);

// The guide robot of the Domus museum (Gamallo et al.): a cylindrical robot with a mast that
// holds the ceiling camera 1.8 m above the floor (Sec. I: "1.5 m above the robot").
struct GuideRobotParams {
  std::string name = "guide";
  double radius = 0.30;          // m, base radius; (0, 1]
  double height = 0.30;          // m, top of the robot's body; (0, 2]
  double mast_height = 1.78;     // m, top of the camera housing; > height, <= 3
  Eigen::Vector3f colour{0.80f, 0.80f, 0.78f};

  static std::optional<optics::ParamError> Validate(const GuideRobotParams& params);
};
Body MakeGuideRobot(const GuideRobotParams& params);

// An orange MSL ball (FIFA size 5: diameter 0.22 m), one sphere at the body origin. The
// radius is a world file's default for its `ball:`; the physics' ball (sim::kFifaSize5Radius)
// is the same size, which a test checks, and a run takes the world's ball for both.
inline constexpr double kMslBallRadius = 0.11;
Eigen::Vector3f BallColour();  // orange
Body MakeBall(const std::string& name = "ball", double radius = kMslBallRadius);

enum class RobotKind { kMsl, kGuide };

// The body of a robot as a scene or scenario file describes it (docs/scenes.md);
// ReadRobotBodyParams (scene_file.h) reads it.
struct RobotBodyParams {
  RobotKind kind = RobotKind::kMsl;
  MslRobotParams msl;      // kind msl
  GuideRobotParams guide;  // kind guide
};

}  // namespace omnisim::scene
