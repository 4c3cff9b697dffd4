#include "omnisim/localization/field_map.h"

#include <cmath>
#include <limits>
#include <set>

namespace omnisim::localization {

const char* GoalColourName(GoalColour colour) {
  return colour == GoalColour::kYellow ? "yellow" : "blue";
}

std::optional<core::ParamError> FieldMap::Validate() const {
  using core::ParamError;
  std::set<std::string> names;
  int yellow = 0, blue = 0;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const FieldGoal& g = goals[i];
    const std::string key = "goals[" + std::to_string(i) + "].";
    const std::string which = " (goal '" + g.name + "')";
    (g.colour == GoalColour::kYellow ? yellow : blue)++;
    if (!(g.width > 0.0)) return ParamError{key + "width", "must be > 0" + which};
    if (!(g.height > 0.0)) return ParamError{key + "height", "must be > 0" + which};
    if (!(g.depth >= 0.0)) return ParamError{key + "depth", "must be >= 0" + which};
    if (!g.mouth_centre.allFinite()) return ParamError{key + "mouth_centre", "must be finite" + which};
    if (!(std::abs(g.into.norm() - 1.0) < 1e-9)) return ParamError{key + "into", "must be a unit vector" + which};
    if (!names.insert(g.name).second) {
      return ParamError{key + "name", "landmark name given twice: " + g.name};
    }
  }
  if (yellow != 1 || blue != 1) return ParamError{"goals", "a field map needs exactly one goal of each colour"};
  for (std::size_t i = 0; i < posts.size(); ++i) {
    const CornerPost& p = posts[i];
    const std::string key = "posts[" + std::to_string(i) + "].";
    const std::string which = " (post '" + p.name + "')";
    if (!(p.radius > 0.0)) return ParamError{key + "radius", "must be > 0" + which};
    if (!(p.height > 0.0)) return ParamError{key + "height", "must be > 0" + which};
    if (!p.position.allFinite()) return ParamError{key + "position", "must be finite" + which};
    if (!names.insert(p.name).second) {
      return ParamError{key + "name", "landmark name given twice: " + p.name};
    }
  }
  return std::nullopt;
}

const FieldGoal* FieldMap::Goal(GoalColour colour) const {
  for (const FieldGoal& g : goals) {
    if (g.colour == colour) return &g;
  }
  return nullptr;
}

std::vector<const CornerPost*> FieldMap::PostsOnSide(GoalColour side) const {
  std::vector<const CornerPost*> out;
  for (const CornerPost& p : posts) {
    if (p.side == side) out.push_back(&p);
  }
  return out;
}

namespace {
template <class F>
void ForEachLandmarkPoint(const FieldMap& map, F f) {
  for (const FieldGoal& g : map.goals) {
    f(g.LeftPost());
    f(g.RightPost());
    f(g.BackLeft());
    f(g.BackRight());
  }
  for (const CornerPost& p : map.posts) f(p.position);
}
}  // namespace

Vec2 FieldMap::lower_corner() const {
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  ForEachLandmarkPoint(*this, [&](const Vec2& p) { lo = lo.cwiseMin(p); });
  return lo;
}

Vec2 FieldMap::upper_corner() const {
  Vec2 hi = Vec2::Constant(-std::numeric_limits<double>::infinity());
  ForEachLandmarkPoint(*this, [&](const Vec2& p) { hi = hi.cwiseMax(p); });
  return hi;
}

bool FieldMap::Contains(const Vec2& p_world, double margin) const {
  const Vec2 lo = lower_corner(), hi = upper_corner();
  return p_world.x() >= lo.x() - margin && p_world.x() <= hi.x() + margin &&
         p_world.y() >= lo.y() - margin && p_world.y() <= hi.y() + margin;
}

}  // namespace omnisim::localization
