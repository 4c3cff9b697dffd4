// The goal of the `goal` world element (docs/scenes.md) as boxes, written once: the world
// file reader builds its primitives from it, and vision's synthetic field draws the same goal.
//
// Goal frame: origin at the middle of the goal mouth on the goal line, x from the field into
// the goal, y to the left post (seen from the field), z up. The opening is exactly
// width x height and the back wall's inner face is `depth` behind the goal line. Two square
// posts (post_thickness) stand on the goal line beside the opening and the crossbar lies on
// them: the frame. The back wall and two side walls (wall_thickness) close the goal.
#pragma once

#include <array>

#include <Eigen/Core>

namespace omnisim::scene {

// The defaults of the goal element's optional keys (the RoboCup MSL goal of 2004).
constexpr double kGoalPostThickness = 0.10;  // m: the square posts and the crossbar
constexpr double kGoalWallThickness = 0.02;  // m: the back and side walls

struct GoalGeometry {
  double width = 0.0;   // m: the opening between the posts' inner faces
  double height = 0.0;  // m: the opening, floor to the crossbar's underside
  double depth = 0.0;   // m: goal line to the back wall's inner face
  double post_thickness = kGoalPostThickness;  // m
  double wall_thickness = kGoalWallThickness;  // m
};

// One axis-aligned box of a goal, goal frame, from corner `lo` to corner `hi`.
struct GoalBox {
  Eigen::Vector3d lo, hi;  // m
  bool frame = false;      // true: a post or the crossbar (frame_colour); false: a wall (colour)
};

// The left post, the right post, the crossbar, the back wall, the left and the right side wall.
inline std::array<GoalBox, 6> GoalBoxes(const GoalGeometry& g) {
  const double t = g.post_thickness, wt = g.wall_thickness, y0 = 0.5 * g.width;
  const double h = g.height, d = g.depth;
  return {{
      {{-0.5 * t, y0, 0.0}, {0.5 * t, y0 + t, h}, true},
      {{-0.5 * t, -y0 - t, 0.0}, {0.5 * t, -y0, h}, true},
      {{-0.5 * t, -y0 - t, h}, {0.5 * t, y0 + t, h + t}, true},
      {{d, -y0 - wt, 0.0}, {d + wt, y0 + wt, h}, false},
      {{0.5 * t, y0, 0.0}, {d, y0 + wt, h}, false},
      {{0.5 * t, -y0 - wt, 0.0}, {d, -y0, h}, false},
  }};
}

}  // namespace omnisim::scene
