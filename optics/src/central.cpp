#include "central.h"

#include <sstream>

#include "omnisim/core/math.h"

namespace omnisim::optics::internal {

std::optional<ParamError> ValidateField(double min_theta, double max_theta, double limit,
                                        const std::string& section) {
  const double deg = 180.0 / core::kPi;
  if (!std::isfinite(max_theta) || !(max_theta > 0.0) || !(max_theta < limit)) {
    std::ostringstream rule;
    rule << "must lie strictly between 0 and " << limit * deg
         << " degrees (beyond that this model's projection is not one-to-one)";
    return ParamError{section + ".max_theta_deg", rule.str()};
  }
  if (!std::isfinite(min_theta) || min_theta < 0.0 || !(min_theta < max_theta)) {
    return ParamError{section + ".min_theta_deg", "must be >= 0 and < max_theta_deg"};
  }
  return std::nullopt;
}

}  // namespace omnisim::optics::internal
