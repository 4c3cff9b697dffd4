// The maps a robot's software knows a priori, built from the world the scenario loaded
// (scene::World::landmarks), so that a world file is read once and by one parser:
//
//   FieldMapFromWorld   Sun et al.'s field map: the world's `goal` and `corner_post` elements.
//                       A goal's colour is told by its object name (goal_yellow, goal_blue), a
//                       post's side by its bottom band (goal_yellow or yellow, goal_blue or
//                       blue).
//   BeaconMapFromWorld  Gamallo et al.'s beacon map: the world's lights (`light` and
//                       `light_table` elements), each named by its label (a table's key, "E1").
//
// Both throw config::InputError at the world file's line and key of the element that breaks a
// rule (a goal whose colour cannot be told, a map that is not valid).
#pragma once

#include <string>

#include "omnisim/localization/field_map.h"
#include "omnisim/localization/gamallo_map.h"
#include "omnisim/scene/world.h"

namespace omnisim::pipelines {

localization::FieldMap FieldMapFromWorld(const scene::World& world, const std::string& world_file);
localization::BeaconMap BeaconMapFromWorld(const scene::World& world, const std::string& world_file);

}  // namespace omnisim::pipelines
