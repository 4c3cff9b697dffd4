#include "omnisim/sim/world.h"

#include <cmath>
#include <optional>
#include <set>
#include <string>

namespace omnisim::sim {

Material CarpetMaterial() {
  return {kCarpetBallRestitution, kCarpetBallFriction, kCarpetBallRollingResistance};
}
Material PostMaterial() { return {kPostBallRestitution, kPostBallFriction, 0.0}; }
Material NetMaterial() { return {kNetBallRestitution, kNetBallFriction, 0.0}; }

namespace {

using core::ParamError;

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

std::optional<ParamError> CheckMaterial(const Material& m) {
  if (!std::isfinite(m.restitution) || m.restitution < 0.0 || m.restitution > 1.0)
    return ParamError{"material.restitution", "must be in [0, 1]"};
  if (!std::isfinite(m.friction) || m.friction < 0.0)
    return ParamError{"material.friction", "must be >= 0"};
  if (!std::isfinite(m.rolling_resistance) || m.rolling_resistance < 0.0)
    return ParamError{"material.rolling_resistance", "must be >= 0"};
  return std::nullopt;
}

std::optional<ParamError> CheckShape(const Shape& shape) {
  if (const auto* box = std::get_if<BoxShape>(&shape)) {
    if (!Positive(box->size.x()) || !Positive(box->size.y()) || !Positive(box->size.z()))
      return ParamError{"shape.size", "box size must be > 0 along x, y and z"};
  } else if (const auto* cylinder = std::get_if<CylinderShape>(&shape)) {
    if (!Positive(cylinder->radius)) return ParamError{"shape.radius", "cylinder radius must be > 0"};
    if (!Positive(cylinder->height)) return ParamError{"shape.height", "cylinder height must be > 0"};
  } else if (const auto* sphere = std::get_if<SphereShape>(&shape)) {
    if (!Positive(sphere->radius)) return ParamError{"shape.radius", "sphere radius must be > 0"};
  }
  return std::nullopt;
}

bool IsRigid(const Eigen::Isometry3d& t) {
  if (!t.matrix().allFinite()) return false;
  const Eigen::Matrix3d r = t.linear();
  return (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 && r.determinant() > 0.0;
}

// The collider's rule under "colliders[i]", its name in the rule.
std::optional<ParamError> CheckCollider(const StaticCollider& c, std::size_t i,
                                        std::set<std::string>* names) {
  const std::string key = "colliders[" + std::to_string(i) + "]";
  const std::string which = " (collider '" + c.name + "')";
  if (c.name.empty()) return ParamError{key + ".name", "must not be empty"};
  if (!names->insert(c.name).second) return ParamError{key + ".name", "must be unique" + which};
  std::optional<ParamError> problem = CheckShape(c.shape);
  if (!problem) problem = CheckMaterial(c.material);
  if (!problem && !IsRigid(c.world_T_body))
    problem = ParamError{"world_T_body", "must be a finite rigid transform"};
  if (problem) return ParamError{key + "." + problem->key, problem->rule + which};
  return std::nullopt;
}

}  // namespace

std::optional<ParamError> WorldDescription::Validate() const {
  if (!gravity.allFinite()) return ParamError{"gravity", "must be finite"};
  if (!std::isfinite(air_density) || air_density < 0.0)
    return ParamError{"air_density", "must be >= 0"};
  std::set<std::string> names;
  for (std::size_t i = 0; i < colliders.size(); ++i) {
    if (std::optional<ParamError> problem = CheckCollider(colliders[i], i, &names)) return problem;
  }
  return std::nullopt;
}

}  // namespace omnisim::sim
