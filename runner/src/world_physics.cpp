#include "omnisim/runner/world_physics.h"

#include <cmath>

namespace omnisim::runner {
namespace {

sim::Shape ShapeOf(const scene::Primitive& p) {
  switch (p.shape) {
    case scene::Shape::kBox:
      return sim::BoxShape{p.size};
    case scene::Shape::kCylinder:
      return sim::CylinderShape{p.size.x(), p.size.z()};
    case scene::Shape::kSphere:
      return sim::SphereShape{p.size.x()};
    case scene::Shape::kDisc:
    case scene::Shape::kAnnulus:
      return sim::CylinderShape{p.size.x(), 0.002};
  }
  return sim::BoxShape{p.size};
}

}  // namespace

double HalfHeight(const scene::Primitive& p) {
  const Eigen::Matrix3d r = p.world_T_body.linear();
  const double axial = std::abs(r(2, 2));
  const double radial = std::sqrt(std::max(0.0, 1.0 - axial * axial));
  switch (p.shape) {
    case scene::Shape::kBox:
      return 0.5 * (std::abs(r(2, 0)) * p.size.x() + std::abs(r(2, 1)) * p.size.y() +
                    std::abs(r(2, 2)) * p.size.z());
    case scene::Shape::kCylinder:
      return 0.5 * axial * p.size.z() + radial * p.size.x();
    case scene::Shape::kSphere:
      return p.size.x();
    case scene::Shape::kDisc:
    case scene::Shape::kAnnulus:
      return radial * p.size.x() + 0.001 * axial;
  }
  return 0.0;
}

double CircumscribedRadius(const sim::RobotSpec& spec) {
  if (const auto* circle = std::get_if<sim::CircleFootprint>(&spec.footprint)) return circle->radius;
  const auto& rectangle = std::get<sim::RectangleFootprint>(spec.footprint);
  return 0.5 * std::hypot(rectangle.length, rectangle.width);
}


sim::WorldDescription PhysicsWorld(const scene::World& world,
                                   const std::map<std::string, sim::Material>& overrides) {
  sim::WorldDescription out;
  for (std::size_t i = 0; i < world.primitives.size(); ++i) {
    const scene::Primitive& p = world.primitives[i];
    if (!p.collides) continue;
    sim::StaticCollider c;
    c.name = p.name + "#" + std::to_string(i);
    c.shape = ShapeOf(p);
    c.world_T_body = p.world_T_body;
    const double top = p.world_T_body.translation().z() + HalfHeight(p);
    c.role = top <= kGroundTop ? sim::ColliderRole::kGround : sim::ColliderRole::kObstacle;
    const auto it = overrides.find(p.name);
    if (it != overrides.end()) {
      c.material = it->second;
    } else if (c.role == sim::ColliderRole::kGround) {
      c.material = sim::CarpetMaterial();
    } else {
      c.material = sim::PostMaterial();
    }
    out.colliders.push_back(std::move(c));
  }
  return out;
}

scene::Body RobotBodyOf(const std::string& name, const RobotBody& body) {
  if (body.kind == RobotKind::kGuide) {
    scene::GuideRobotParams p = body.guide;
    p.name = name;
    return scene::MakeGuideRobot(p);
  }
  scene::MslRobotParams p = body.msl;
  p.name = name;
  return scene::MakeMslRobot(p);
}

sim::RobotSpec RobotSpecOf(const std::string& name, const RobotBody& body, const sim::Pose2& start,
                           double ball_radius) {
  if (body.kind == RobotKind::kGuide) {
    sim::RobotSpec spec = sim::MuseumRobotSpec(name, start);
    spec.footprint = sim::CircleFootprint{body.guide.radius};
    spec.height = body.guide.height;
    spec.robot_p_kicker = sim::Vec2(body.guide.radius + ball_radius + 0.01, 0.0);
    return spec;
  }
  sim::RobotSpec spec = sim::MslRobotSpec(name, start);
  spec.footprint = sim::RectangleFootprint{body.msl.footprint_x, body.msl.footprint_y};
  spec.height = body.msl.height;
  spec.robot_p_kicker = sim::Vec2(0.5 * body.msl.footprint_x + ball_radius + 0.01, 0.0);
  return spec;
}

}  // namespace omnisim::runner
