#include "omnisim/sim/ball.h"

#include <cmath>

namespace omnisim::sim {

std::optional<core::ParamError> BallSpec::Validate() const {
  if (!std::isfinite(radius) || radius <= 0.0) return core::ParamError{"radius", "must be > 0"};
  if (!std::isfinite(mass) || mass <= 0.0) return core::ParamError{"mass", "must be > 0"};
  if (!std::isfinite(inertia_factor) || inertia_factor <= 0.0 || inertia_factor > 1.0)
    return core::ParamError{"inertia_factor", "must be in (0, 1]"};
  if (!std::isfinite(drag_coefficient) || drag_coefficient < 0.0)
    return core::ParamError{"drag_coefficient", "must be >= 0"};
  if (!std::isfinite(magnus_lift_slope) || magnus_lift_slope < 0.0)
    return core::ParamError{"magnus_lift_slope", "must be >= 0"};
  if (!std::isfinite(magnus_max_lift) || magnus_max_lift < 0.0)
    return core::ParamError{"magnus_max_lift", "must be >= 0"};
  return std::nullopt;
}

}  // namespace omnisim::sim
