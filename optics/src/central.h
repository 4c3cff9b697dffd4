// Helpers shared by the central toolbox models (unified, kannala_brandt, double_sphere,
// scaramuzza). Internal to optics.
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "omnisim/optics/types.h"

namespace omnisim::optics::internal {

// The unit direction of p, computed on a scaled copy so that neither 1e-300 nor 1e300 m
// overflows or underflows; nullopt for non-finite input and the origin.
inline std::optional<Vec3> UnitDirection(const Vec3& p) {
  if (!p.allFinite()) return std::nullopt;
  const double scale = p.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return std::nullopt;
  return (p / scale).normalized();
}

// Angle (radians) between a unit direction and the +z axis.
inline double ThetaOf(const Vec3& d) { return std::atan2(std::hypot(d.x(), d.y()), d.z()); }

// The field of a toolbox model: the directions min_theta <= theta <= max_theta from its axis.
// `limit`: the model's own largest angle (exclusive), beyond which its projection is not
// one-to-one.
std::optional<ParamError> ValidateField(double min_theta, double max_theta, double limit,
                                        const std::string& section);

// Finite number check, for a parameter's key.
inline std::optional<ParamError> RequireFinite(double value, const std::string& key) {
  if (std::isfinite(value)) return std::nullopt;
  return ParamError{key, "must be a finite number"};
}

}  // namespace omnisim::optics::internal
