#include "omnisim/pipelines/world_maps.h"

#include <cmath>
#include <optional>

#include "omnisim/config/input_error.h"

namespace omnisim::pipelines {
namespace {

using localization::GoalColour;

std::optional<GoalColour> ColourOfName(const std::string& name) {
  if (name == "goal_yellow" || name == "yellow") return GoalColour::kYellow;
  if (name == "goal_blue" || name == "blue") return GoalColour::kBlue;
  return std::nullopt;
}

config::InputError ErrorAt(const std::string& file, const scene::ElementSource& source,
                           const std::string& key, const std::string& rule) {
  return config::InputError(file, source.line, source.path.empty() ? key : source.path + "." + key, rule);
}

}  // namespace

localization::FieldMap FieldMapFromWorld(const scene::World& world, const std::string& world_file) {
  localization::FieldMap map;
  for (const scene::GoalLandmark& g : world.landmarks.goals) {
    localization::FieldGoal goal;
    goal.name = g.name;
    const std::optional<GoalColour> colour = ColourOfName(g.name);
    if (!colour) {
      throw ErrorAt(world_file, g.source, "name",
                    "a goal must be named goal_yellow or goal_blue for localization");
    }
    goal.colour = *colour;
    goal.mouth_centre = g.mouth_centre;
    goal.into = {std::cos(g.yaw), std::sin(g.yaw)};
    goal.width = g.geometry.width;
    goal.height = g.geometry.height;
    goal.depth = g.geometry.depth;
    map.goals.push_back(goal);
  }
  for (const scene::CornerPostLandmark& p : world.landmarks.corner_posts) {
    localization::CornerPost post;
    post.name = p.name;
    post.position = p.position;
    post.radius = p.radius;
    post.height = p.height;
    const std::optional<GoalColour> side = p.bands.empty() ? std::nullopt : ColourOfName(p.bands.front());
    if (!side) {
      throw ErrorAt(world_file, p.source, "bands",
                    "the bottom band must be goal_yellow, yellow, goal_blue or blue");
    }
    post.side = *side;
    map.posts.push_back(post);
  }
  std::string error;
  if (!map.IsValid(&error)) {
    // A rule about the map as a whole: at the first landmark's line.
    const scene::Landmarks& l = world.landmarks;
    const int line = !l.goals.empty() ? l.goals.front().source.line
                                      : (!l.corner_posts.empty() ? l.corner_posts.front().source.line : 0);
    throw config::InputError(world_file, line, "objects", "a field map for localization: " + error);
  }
  return map;
}

localization::BeaconMap BeaconMapFromWorld(const scene::World& world, const std::string& world_file) {
  localization::BeaconMap map;
  for (const scene::LightLandmark& light : world.landmarks.lights) {
    map.beacons.push_back({light.label, light.position});
  }
  std::string error;
  if (!map.IsValid(&error)) {
    const int line = world.landmarks.lights.empty() ? 0 : world.landmarks.lights.front().source.line;
    throw config::InputError(world_file, line, "objects", "a beacon map for localization: " + error);
  }
  return map;
}

}  // namespace omnisim::pipelines
