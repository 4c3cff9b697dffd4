// Reading the pieces world and scene files share: colours, materials, poses and the element
// list (`objects:` of a world, `props:` of a scene). Internal to the scene library.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "omnisim/config/yaml_reader.h"
#include "omnisim/scene/world.h"

namespace omnisim::scene::detail {

using Palette = std::map<std::string, Eigen::Vector3f>;

// white, black, grey, orange, yellow, blue, cyan, magenta, red, green (docs/scenes.md).
Palette BuiltinPalette();
// `palette: {NAME: [r, g, b], ...}`: adds to (or overrides) `palette`.
void ReadPalette(config::MapReader& section, Palette* palette);

// `key: NAME` (a palette entry) or `key: [r, g, b]` in [0, 1].
Eigen::Vector3f ReadColour(config::MapReader& reader, const std::string& key,
                           const Palette& palette);

// `key: NAME`, a name of letters, digits, '_' and '-' (object names end up in id legends).
bool IsName(const std::string& name);
std::string ReadName(config::MapReader& reader, const std::string& key = "name");

// A number that must be > 0 / >= 0.
// The largest coordinate or length (m) a world or scene file may give: 10 km.
inline constexpr double kMaxWorldCoordinate = 1e4;

// A length (m) in (0, kMaxWorldCoordinate].
double Positive(config::MapReader& reader, const std::string& key);
double OptionalPositive(config::MapReader& reader, const std::string& key, double fallback);

// `key: [x, y, z]`; `key: [x, y]` too when `z_default` is given (z = *z_default).
Eigen::Vector3d ReadPoint(config::MapReader& reader, const std::string& key,
                          const double* z_default = nullptr);
Eigen::Vector2d ReadPoint2(config::MapReader& reader, const std::string& key);

// `position: [x, y, z]` and optional `rpy_deg: [r, p, y]` of this mapping: parent_T_child.
Eigen::Isometry3d ReadPlacement(config::MapReader& reader);

// Appends the primitives of every element of the list `key` (`- box: {...}`, ...), and the
// landmark records of its goals, corner posts and lights to `landmarks`.
void ReadElements(config::MapReader& reader, const std::string& key, const Palette& palette,
                  std::vector<Primitive>* primitives, Landmarks* landmarks);

// The element types ReadElements knows, for messages and docs.
const std::vector<std::string>& ElementTypes();

}  // namespace omnisim::scene::detail
