// The landmarks localization knows: the field's two coloured goals and its corner posts.
//
// A FieldMap is data. Nothing in localization knows the size of a field: the runner fills the
// map from the loaded world (pipelines::FieldMapFromWorld takes the `goal` and `corner_post` elements of
// worlds/robocup_msl_2004.yaml), tests fill it the same way. World frame, metres.
//
//              left post (seen from the field, looking into the goal)
//                 o------------+  back-left corner
//   field   ->    |   interior |  depth
//   into --->  mouth_centre    +  back centre (on the back wall's inner face)
//                 |            |
//                 o------------+  back-right corner
//              right post
//
// Seen from anywhere on the field side of its goal line, a goal's left post lies
// counter-clockwise of its right post: it has the larger bearing.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "omnisim/core/param_error.h"
#include "omnisim/localization/pose.h"

namespace omnisim::localization {

// The two goal colours. A corner post's `side` is the colour of its bottom and top bands: the
// goal on its half of the field (the middle band has the other colour).
enum class GoalColour { kYellow, kBlue };

const char* GoalColourName(GoalColour colour);  // "yellow", "blue"

struct FieldGoal {
  std::string name;         // object name in the world file: "goal_yellow"
  GoalColour colour = GoalColour::kYellow;
  Vec2 mouth_centre;        // world, m: the middle of the goal mouth on the goal line
  Vec2 into{1.0, 0.0};      // world, unit: from the field into the goal
  double width = 0.0;       // m, the opening between the posts' inner faces
  double height = 0.0;      // m
  double depth = 0.0;       // m, goal line to the back wall's inner face

  Vec2 left() const { return {-into.y(), into.x()}; }  // unit, towards the left post
  Vec2 LeftPost() const { return mouth_centre + 0.5 * width * left(); }
  Vec2 RightPost() const { return mouth_centre - 0.5 * width * left(); }
  Vec2 BackCentre() const { return mouth_centre + depth * into; }
  Vec2 BackLeft() const { return LeftPost() + depth * into; }
  Vec2 BackRight() const { return RightPost() + depth * into; }
};

struct CornerPost {
  std::string name;          // "post_1"
  Vec2 position;             // world, m: the axis
  double radius = 0.0;       // m
  double height = 0.0;       // m
  GoalColour side = GoalColour::kYellow;  // bottom band's colour
};

struct FieldMap {
  std::vector<FieldGoal> goals;    // one per colour
  std::vector<CornerPost> posts;   // any number per side

  // Nothing when the map can be used: exactly one goal of each colour, goals with positive
  // sizes and a unit `into`, posts with positive sizes, distinct names. Otherwise the broken
  // rule, keyed by the field ("goals[1].width", "posts[0].name"; "goals" for the colours).
  std::optional<core::ParamError> Validate() const;

  const FieldGoal* Goal(GoalColour colour) const;  // nullptr when absent
  std::vector<const CornerPost*> PostsOnSide(GoalColour side) const;

  // The rectangle (axis-aligned, world) spanned by every landmark: goal mouths, backs and
  // posts. A robot must stand inside it (plus a margin) for an estimate to be plausible.
  Vec2 lower_corner() const;
  Vec2 upper_corner() const;
  bool Contains(const Vec2& p_world, double margin) const;
};

}  // namespace omnisim::localization
