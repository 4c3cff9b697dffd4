#include "ground.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <variant>

#include "omnisim/runner/world_physics.h"

namespace omnisim::runner {
namespace {

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string Point(const sim::Vec2& p) { return "(" + Fmt(p.x()) + ", " + Fmt(p.y()) + ")"; }

// The collider's reach seen from above: its corners (a box) or its circle's square (a cylinder,
// a sphere); false for a half space.
bool Extent(const sim::StaticCollider& c, sim::Vec2* lo, sim::Vec2* hi) {
  const Eigen::Vector3d centre = c.world_T_body.translation();
  double rx = 0.0, ry = 0.0;
  if (const auto* box = std::get_if<sim::BoxShape>(&c.shape)) {
    const Eigen::Matrix3d abs = c.world_T_body.linear().cwiseAbs();
    const Eigen::Vector3d half = abs * (0.5 * box->size);
    rx = half.x();
    ry = half.y();
  } else if (const auto* cylinder = std::get_if<sim::CylinderShape>(&c.shape)) {
    rx = ry = cylinder->radius;
  } else if (const auto* sphere = std::get_if<sim::SphereShape>(&c.shape)) {
    rx = ry = sphere->radius;
  } else {
    return false;
  }
  *lo = sim::Vec2(centre.x() - rx, centre.y() - ry);
  *hi = sim::Vec2(centre.x() + rx, centre.y() + ry);
  return true;
}

// Whether (x, y) lies over ground collider `c` (seen from above; any point over a half space).
bool Over(const sim::StaticCollider& c, const sim::Vec2& p) {
  const Eigen::Vector3d local = c.world_T_body.inverse() * Eigen::Vector3d(p.x(), p.y(), c.world_T_body.translation().z());
  if (const auto* box = std::get_if<sim::BoxShape>(&c.shape)) {
    return std::abs(local.x()) <= 0.5 * box->size.x() && std::abs(local.y()) <= 0.5 * box->size.y();
  }
  if (const auto* cylinder = std::get_if<sim::CylinderShape>(&c.shape)) return local.head<2>().norm() <= cylinder->radius;
  return std::holds_alternative<sim::HalfSpaceShape>(c.shape);
}

}  // namespace

double ObstacleDistance(const sim::StaticCollider& c, const sim::Vec2& p, double height) {
  constexpr double kFar = std::numeric_limits<double>::infinity();
  if (c.role != sim::ColliderRole::kObstacle) return kFar;
  const Eigen::Vector3d centre = c.world_T_body.translation();
  const auto overlaps = [&](double half_z) { return centre.z() - half_z < height && centre.z() + half_z > 0.0; };
  if (const auto* box = std::get_if<sim::BoxShape>(&c.shape)) {
    if (!overlaps(0.5 * box->size.z())) return kFar;
    const Eigen::Vector3d local = c.world_T_body.inverse() * Eigen::Vector3d(p.x(), p.y(), centre.z());
    const double dx = std::max(0.0, std::abs(local.x()) - 0.5 * box->size.x());
    const double dy = std::max(0.0, std::abs(local.y()) - 0.5 * box->size.y());
    return std::hypot(dx, dy);
  }
  if (const auto* cylinder = std::get_if<sim::CylinderShape>(&c.shape)) {
    if (!overlaps(0.5 * cylinder->height)) return kFar;
    return std::max(0.0, (p - centre.head<2>()).norm() - cylinder->radius);
  }
  if (const auto* sphere = std::get_if<sim::SphereShape>(&c.shape)) {
    if (!overlaps(sphere->radius)) return kFar;
    return std::max(0.0, (p - centre.head<2>()).norm() - sphere->radius);
  }
  return kFar;
}

Ground::Ground(const scene::World& world) : world_(world.name) {
  for (sim::StaticCollider& c : PhysicsWorld(world).colliders) {
    (c.role == sim::ColliderRole::kGround ? ground_ : obstacles_).push_back(std::move(c));
  }
  unbounded_ = ground_.empty();
  min_ = sim::Vec2::Constant(std::numeric_limits<double>::infinity());
  max_ = -min_;
  for (const sim::StaticCollider& c : ground_) {
    sim::Vec2 lo, hi;
    if (!Extent(c, &lo, &hi)) {
      unbounded_ = true;
      continue;
    }
    min_ = min_.cwiseMin(lo);
    max_ = max_.cwiseMax(hi);
  }
}

std::string Ground::Problem(const sim::Vec2& p, const std::string& what) const {
  if (!(std::abs(p.x()) <= kMaxCoordinate && std::abs(p.y()) <= kMaxCoordinate)) {
    return what + " " + Point(p) + " is beyond +-" + Fmt(kMaxCoordinate) + " m: a place must lie within 10 km";
  }
  if (unbounded_) return "";
  for (const sim::StaticCollider& c : ground_) {
    if (Over(c, p)) return "";
  }
  return what + " " + Point(p) + " is outside the world '" + world_ + "': no ground under it (its ground spans x [" +
         Fmt(min_.x()) + ", " + Fmt(max_.x()) + "], y [" + Fmt(min_.y()) + ", " + Fmt(max_.y()) + "] m)";
}

std::string Ground::BoxProblem(const sim::Vec2& lo, const sim::Vec2& hi, const std::string& what) const {
  for (const sim::Vec2& corner : {lo, hi}) {
    if (!(std::abs(corner.x()) <= kMaxCoordinate && std::abs(corner.y()) <= kMaxCoordinate)) {
      return what + " reaches " + Point(corner) + ", beyond +-" + Fmt(kMaxCoordinate) + " m: a place must lie within 10 km";
    }
  }
  if (unbounded_) return "";
  if (lo.x() < min_.x() || lo.y() < min_.y() || hi.x() > max_.x() || hi.y() > max_.y()) {
    return what + " [" + Point(lo) + ", " + Point(hi) + "] reaches outside the world '" + world_ +
           "' (its ground spans x [" + Fmt(min_.x()) + ", " + Fmt(max_.x()) + "], y [" + Fmt(min_.y()) + ", " +
           Fmt(max_.y()) + "] m)";
  }
  return "";
}

std::string Ground::ObstacleAt(const sim::Vec2& p, double radius, double height) const {
  for (const sim::StaticCollider& c : obstacles_) {
    if (ObstacleDistance(c, p, height) < radius) return c.name.substr(0, c.name.rfind('#'));
  }
  return "";
}

}  // namespace omnisim::runner
