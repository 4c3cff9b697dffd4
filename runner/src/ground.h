// Where on a world's floor a robot, an occluder, a waypoint or an area may be (issue 19: a robot
// inside a wall, outside the world or at 1e300 m ran): within +-kMaxCoordinate and over the
// world's ground (its carpet, its hall floor), clear of its obstacles. Internal to runner: the
// scenario reader and the built-in controllers share it.
#pragma once

#include <string>
#include <vector>

#include "omnisim/scene/world.h"
#include "omnisim/sim/world.h"

namespace omnisim::runner {

// The largest coordinate (m) of a place in a scenario: 10 km, as a world file's.
inline constexpr double kMaxCoordinate = 1e4;

// Horizontal distance (m) from `p` to an obstacle collider's footprint, for a body `height`
// tall standing on the floor; +inf for a collider the body passes under or over, and for ground.
// The scenario reader's clearances (shots, random placements) and Ground::ObstacleAt share it.
double ObstacleDistance(const sim::StaticCollider& c, const sim::Vec2& p, double height);

class Ground {
 public:
  explicit Ground(const scene::World& world);

  // "" when (x, y) is a place on the floor: both coordinates within +-kMaxCoordinate, and over
  // one of the world's ground colliders (anywhere when it has none: the empty world); else the
  // rule it breaks, opened by `what` ("the start").
  std::string Problem(const sim::Vec2& p, const std::string& what) const;
  // "" when the rectangle [lo, hi] lies within the ground's bounding rectangle (and +-10 km).
  std::string BoxProblem(const sim::Vec2& lo, const sim::Vec2& hi, const std::string& what) const;
  // The name of a world obstacle that a body standing at `p`, `radius` around its centre and
  // `height` tall, overlaps; "" for none.
  std::string ObstacleAt(const sim::Vec2& p, double radius, double height) const;

 private:
  std::string world_;
  std::vector<sim::StaticCollider> ground_;
  std::vector<sim::StaticCollider> obstacles_;
  bool unbounded_ = false;  // a ground without edges (a half space), or no ground at all
  sim::Vec2 min_, max_;     // the ground's bounding rectangle, when bounded
};

}  // namespace omnisim::runner
