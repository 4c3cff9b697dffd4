#include "omnisim/scene/robot.h"

#include <algorithm>
#include <cmath>

namespace omnisim::scene {
namespace {

// The top of the mast that a camera mounted on the robot does not see (around its viewpoint).
constexpr double kMastTopLength = 0.08;
constexpr double kMastRadius = 0.015;
constexpr double kBandHeight = 0.10;   // team-colour band around the body
constexpr double kBandOverhang = 0.005;

Primitive Part(const std::string& name, Shape shape, const Eigen::Vector3d& centre_body,
               const Eigen::Vector3d& size, const Eigen::Vector3f& colour, float specular = 0.0f) {
  Primitive p;
  p.name = name;
  p.shape = shape;
  p.world_T_body = Eigen::Isometry3d::Identity();
  p.world_T_body.translation() = centre_body;
  p.size = size;
  p.material.colour = colour;
  p.material.specular = specular;
  return p;
}

// A vertical cylinder from z0 to z1.
Primitive Column(const std::string& name, double radius, double z0, double z1,
                 const Eigen::Vector3f& colour, float specular = 0.0f) {
  return Part(name, Shape::kCylinder, {0.0, 0.0, 0.5 * (z0 + z1)}, {radius, radius, z1 - z0},
              colour, specular);
}

bool InRange(double value, double lo, double hi) { return value > lo && value <= hi; }

}  // namespace

std::optional<Team> TeamFromName(const std::string& name) {
  if (name == "cyan") return Team::kCyan;
  if (name == "magenta") return Team::kMagenta;
  return std::nullopt;
}

Eigen::Vector3f TeamColour(Team team) {
  return team == Team::kCyan ? Eigen::Vector3f(0.00f, 0.75f, 0.85f)
                             : Eigen::Vector3f(0.85f, 0.05f, 0.65f);
}

Eigen::Vector3f BallColour() { return {1.00f, 0.45f, 0.05f}; }

std::optional<optics::ParamError> MslRobotParams::Validate(const MslRobotParams& p) {
  if (!InRange(p.footprint_x, 0.0, 0.5) || !InRange(p.footprint_y, 0.0, 0.5)) {
    return optics::ParamError{"footprint", "each side must lie in (0, 0.5] m (MSL rules)"};
  }
  if (!InRange(p.height, 0.0, 0.8)) {
    return optics::ParamError{"height", "must lie in (0, 0.8] m (MSL rules)"};
  }
  if (!(p.mast_height > p.height) || !std::isfinite(p.mast_height)) {
    return optics::ParamError{"mast_height", "must be above the body's height"};
  }
  if (!InRange(p.mirror_radius, 0.0, 0.25)) {
    return optics::ParamError{"mirror_radius", "must lie in (0, 0.25] m"};
  }
  if (!InRange(p.mirror_height, 0.0, 0.25) || p.mast_height + p.mirror_height > 1.0) {
    return optics::ParamError{"mirror_height",
                              "must lie in (0, 0.25] m with the mirror's top at most 1 m high"};
  }
  if (p.pillar) {
    if (std::optional<optics::ParamError> e = PillarParams::Validate(*p.pillar, p.footprint_x, p.footprint_y)) {
      return optics::ParamError{"pillar." + e->key, e->rule};
    }
  }
  return std::nullopt;
}

Body MakeMslRobot(const MslRobotParams& p) {
  Body body;
  body.name = p.name;
  const Eigen::Vector3f black(0.04f, 0.04f, 0.04f);
  const Eigen::Vector3f mast(0.20f, 0.20f, 0.20f);
  const Eigen::Vector3f chrome(0.78f, 0.78f, 0.80f);
  body.parts.push_back(Part(p.name, Shape::kBox, {0.0, 0.0, 0.5 * p.height},
                            {p.footprint_x, p.footprint_y, p.height}, black, 0.1f));
  // The band: just proud of the body on all four sides, its top 5 cm below the body's top.
  const double band_top = p.height - std::min(0.05, 0.1 * p.height);
  const double band_h = std::min(kBandHeight, 0.5 * p.height);
  Primitive band = Part(p.name, Shape::kBox, {0.0, 0.0, band_top - 0.5 * band_h},
                        {p.footprint_x + 2 * kBandOverhang, p.footprint_y + 2 * kBandOverhang, band_h},
                        TeamColour(p.team));
  band.collides = false;
  body.parts.push_back(band);
  const double top_start = std::max(p.height, p.mast_height - kMastTopLength);
  if (top_start > p.height) body.parts.push_back(Column(p.name, kMastRadius, p.height, top_start, mast));
  Primitive mast_top = Column(p.name, kMastRadius, top_start, p.mast_height, mast);
  mast_top.self_view = false;
  body.parts.push_back(mast_top);
  Primitive mirror =
      Column(p.name, p.mirror_radius, p.mast_height, p.mast_height + p.mirror_height, chrome, 0.9f);
  mirror.self_view = false;
  body.parts.push_back(mirror);
  if (p.pillar) {
    const PillarParams& q = *p.pillar;
    body.parts.push_back(Part(p.name, Shape::kCylinder, {q.offset.x(), q.offset.y(), 0.5 * (q.from_z + q.to_z)},
                              {q.radius, q.radius, q.to_z - q.from_z}, q.colour, 0.3f));
  }
  return body;
}

std::optional<optics::ParamError> GuideRobotParams::Validate(const GuideRobotParams& p) {
  if (!InRange(p.radius, 0.0, 1.0)) return optics::ParamError{"radius", "must lie in (0, 1] m"};
  if (!InRange(p.height, 0.0, 2.0)) return optics::ParamError{"height", "must lie in (0, 2] m"};
  if (!(p.mast_height > p.height) || p.mast_height > 3.0) {
    return optics::ParamError{"mast_height", "must be above the body's height and at most 3 m"};
  }
  return std::nullopt;
}

Body MakeGuideRobot(const GuideRobotParams& p) {
  Body body;
  body.name = p.name;
  const Eigen::Vector3f dark(0.15f, 0.15f, 0.15f);
  // A dark bumper ring at the bottom, the body above it.
  const double bumper = std::min(0.08, 0.5 * p.height);
  body.parts.push_back(Column(p.name, p.radius, 0.0, bumper, dark));
  body.parts.push_back(Column(p.name, p.radius * 0.95, bumper, p.height, p.colour, 0.2f));
  const double housing_start = std::max(p.height, p.mast_height - 0.06);
  if (housing_start > p.height) {
    body.parts.push_back(Column(p.name, 0.025, p.height, housing_start, dark));
  }
  // The camera housing at the mast's top: a ceiling camera on this robot does not see it.
  Primitive housing = Column(p.name, 0.04, housing_start, p.mast_height, dark);
  housing.self_view = false;
  body.parts.push_back(housing);
  return body;
}

Body MakeBall(const std::string& name, double radius) {
  Body body;
  body.name = name;
  Primitive sphere =
      Part(name, Shape::kSphere, Eigen::Vector3d::Zero(), {radius, radius, radius}, BallColour(), 0.5f);
  body.parts.push_back(sphere);
  return body;
}

}  // namespace omnisim::scene
