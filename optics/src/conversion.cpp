#include "omnisim/optics/conversion.h"

#include <cmath>

namespace omnisim::optics {

UnifiedFromHyperbolicResult UnifiedFromHyperbolic(const HyperbolicCamera::Params& h) {
  const double a = h.a, b = h.b;
  const double c = std::hypot(a, b);
  const double e = c / a;
  const double k = b * b / (a * a + c * c);
  UnifiedFromHyperbolicResult out;
  UnifiedCamera::Params& p = out.params;
  p.image = h.image;
  p.pinhole = {h.pinhole.fx * k, -h.pinhole.fy * k, h.pinhole.cx, h.pinhole.cy};
  p.xi = 2.0 * e / (1.0 + e * e);
  // The angle from -z of the mirror point at radius r: z(r) = -c + a sqrt(1 + r^2 / b^2).
  const auto theta_at = [&](double r) {
    const double z = -c + a * std::sqrt(1.0 + r * r / (b * b));
    return std::atan2(r, -z);
  };
  p.max_theta = theta_at(h.rim_radius);
  p.min_theta = h.blind_radius > 0.0 ? theta_at(h.blind_radius) : 0.0;
  out.unified_R_hyperbolic = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return out;
}

}  // namespace omnisim::optics
