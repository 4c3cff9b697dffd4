#include "omnisim/pipelines/world_maps.h"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "omnisim/config/input_error.h"
#include "omnisim/core/param_error.h"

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

// The index i of a map rule's key "list[i].rest" (`rest` gets the part after the dot), or nullopt
// when the key is not under `list`.
std::optional<std::size_t> ElementOf(const std::string& key, const std::string& list, std::string* rest) {
  const std::string head = list + "[";
  if (key.compare(0, head.size(), head) != 0) return std::nullopt;
  const std::size_t close = key.find(']', head.size());
  if (close == std::string::npos) return std::nullopt;
  *rest = close + 1 < key.size() && key[close + 1] == '.' ? key.substr(close + 2) : "";
  return static_cast<std::size_t>(std::stoul(key.substr(head.size(), close - head.size())));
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
  if (const std::optional<core::ParamError> error = map.Validate()) {
    // A rule about one landmark: at its element's key (the map's goals and posts are the world's,
    // in order; the map's mouth_centre and into are the element's position and yaw_deg).
    const scene::Landmarks& l = world.landmarks;
    std::string rest;
    const auto file_key = [&rest] {
      return rest == "mouth_centre" ? std::string("position") : rest == "into" ? std::string("yaw_deg") : rest;
    };
    if (const auto i = ElementOf(error->key, "goals", &rest); i && *i < l.goals.size()) {
      throw ErrorAt(world_file, l.goals[*i].source, file_key(), "a field map for localization: " + error->rule);
    }
    if (const auto i = ElementOf(error->key, "posts", &rest); i && *i < l.corner_posts.size()) {
      throw ErrorAt(world_file, l.corner_posts[*i].source, rest, "a field map for localization: " + error->rule);
    }
    // A rule about the map as a whole: at the first landmark's line.
    const int line = !l.goals.empty() ? l.goals.front().source.line
                                      : (!l.corner_posts.empty() ? l.corner_posts.front().source.line : 0);
    throw config::InputError(world_file, line, "objects", "a field map for localization: " + error->Message());
  }
  return map;
}

localization::BeaconMap BeaconMapFromWorld(const scene::World& world, const std::string& world_file) {
  localization::BeaconMap map;
  for (const scene::LightLandmark& light : world.landmarks.lights) {
    map.beacons.push_back({light.label, light.position});
  }
  if (const std::optional<core::ParamError> error = map.Validate()) {
    // A rule about one beacon: at its light's element (a light_table's beacons share one), the
    // map's key in the rule; else at the first light's line.
    const std::vector<scene::LightLandmark>& lights = world.landmarks.lights;
    std::string rest;
    if (const auto i = ElementOf(error->key, "beacons", &rest); i && *i < lights.size()) {
      const scene::ElementSource& source = lights[*i].source;
      throw config::InputError(world_file, source.line, source.path.empty() ? "objects" : source.path,
                               "a beacon map for localization: " + error->Message());
    }
    const int line = lights.empty() ? 0 : lights.front().source.line;
    throw config::InputError(world_file, line, "objects", "a beacon map for localization: " + error->Message());
  }
  return map;
}

}  // namespace omnisim::pipelines
