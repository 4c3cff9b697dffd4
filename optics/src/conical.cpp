#include "omnisim/optics/conical.h"

#include <stdexcept>

#include "omnisim/core/math.h"
#include "rim.h"

namespace omnisim::optics {

std::optional<ParamError> ConicalCamera::Validate(const Params& params) {
  if (auto e = ValidateImage(params.image)) return e;
  if (auto e = ValidatePinhole(params.pinhole)) return e;
  if (!std::isfinite(params.half_angle) || params.half_angle <= 0.0 ||
      params.half_angle >= core::kPi / 2.0) {
    return ParamError{"mirror.half_angle_deg",
                      "must lie strictly between 0 and 90 degrees (the angle between the axis "
                      "and the cone's surface)"};
  }
  if (auto e = internal::RequirePositive(params.base_radius, "mirror.base_radius", "metres")) {
    return e;
  }
  if (auto e = internal::RequirePositive(params.pinhole_distance, "mirror.pinhole_distance",
                                         "metres")) {
    return e;
  }
  if (!std::isfinite(params.blind_radius) || params.blind_radius < 0.0 ||
      params.blind_radius >= params.base_radius) {
    return ParamError{"mirror.blind_radius", "must be >= 0 and < mirror.base_radius (metres)"};
  }
  const double height = params.base_radius / std::tan(params.half_angle);
  return internal::ValidateRimVisible(params.image, params.pinhole,
                                      params.base_radius / (height + params.pinhole_distance),
                                      "mirror.base_radius");
}

ConicalCamera::ConicalCamera(const Params& params) : params_(params) {
  if (auto e = Validate(params)) throw std::invalid_argument(e->key + ": " + e->rule);
}

bool ConicalCamera::OnMirror(double radius) const {
  return radius >= params_.blind_radius && radius <= params_.base_radius && radius > 0.0;
}

std::optional<Vec2> ConicalCamera::Project(const Vec3& p_sensor) const {
  if (!p_sensor.allFinite()) return std::nullopt;
  // Work in the plane through the axis and the point: coordinates (r, z).
  const double r = std::hypot(p_sensor.x(), p_sensor.y());
  if (!(r > 1e-12 * std::max(1.0, std::abs(p_sensor.z())))) {
    return std::nullopt;  // on the axis: imaged as a whole circle, not as one pixel
  }
  const double sin_tau = std::sin(params_.half_angle);
  const double cos_tau = std::cos(params_.half_angle);
  const double dist = params_.pinhole_distance;
  // Signed distance from the generator line r cos(tau) - z sin(tau) = 0; > 0 on the air side.
  const double h = r * cos_tau - p_sensor.z() * sin_tau;
  if (!(h > 0.0)) return std::nullopt;
  // Mirror image of the point across the generator, then the segment pinhole -> image meets
  // the generator at the reflection point.
  const double r_image = r - 2.0 * h * cos_tau;
  const double z_image = p_sensor.z() + 2.0 * h * sin_tau;
  const double t = dist * sin_tau / (dist * sin_tau + h);
  const double r_m = t * r_image;
  const double z_m = -dist + t * (z_image + dist);
  if (!OnMirror(r_m)) return std::nullopt;
  const double scale = r_m / r;
  const Vec3 q(p_sensor.x() * scale, p_sensor.y() * scale, z_m + dist);
  const Vec2 px = params_.pinhole.Project(q);
  if (!params_.image.Contains(px)) return std::nullopt;
  return px;
}

std::optional<Vec3> ConicalCamera::MirrorPoint(const Vec2& px) const {
  if (!px.allFinite() || !params_.image.Contains(px)) return std::nullopt;
  const Vec3 q = params_.pinhole.Direction(px);  // qz = 1
  const double rho = std::hypot(q.x(), q.y());
  const double tan_tau = std::tan(params_.half_angle);
  // pinhole + t q on the cone: t rho = (-dist + t) tan(tau).
  const double denom = tan_tau - rho;
  if (!(denom > 0.0) || !(rho > 0.0)) return std::nullopt;  // misses the cone, or the apex
  const double t = params_.pinhole_distance * tan_tau / denom;
  if (!OnMirror(t * rho)) return std::nullopt;
  return pinhole_position() + t * q;
}

std::optional<Ray> ConicalCamera::Unproject(const Vec2& px) const {
  const auto m = MirrorPoint(px);
  if (!m) return std::nullopt;
  const Vec3 incoming = (*m - pinhole_position()).normalized();
  const Vec3 n = MirrorNormal(*m);
  const Vec3 reflected = incoming - 2.0 * incoming.dot(n) * n;
  return Ray{*m, reflected.normalized()};
}

Vec3 ConicalCamera::MirrorNormal(const Vec3& p_mirror) const {
  const double r = std::hypot(p_mirror.x(), p_mirror.y());
  const double cos_tau = std::cos(params_.half_angle);
  return Vec3(cos_tau * p_mirror.x() / r, cos_tau * p_mirror.y() / r,
              -std::sin(params_.half_angle));
}

Vec3 ConicalCamera::VirtualPinhole(const Vec3& p_mirror) const {
  const Vec3 pinhole = pinhole_position();
  const Vec3 n = MirrorNormal(p_mirror);
  return pinhole - 2.0 * (pinhole - p_mirror).dot(n) * n;
}

double ConicalCamera::VirtualPinholeDistance(const Vec3& p_mirror) const {
  return (p_mirror - VirtualPinhole(p_mirror)).norm();
}

ViewpointCircle ConicalCamera::viewpoint_circle() const {
  const double d = params_.pinhole_distance;
  const double tau = params_.half_angle;
  return {Vec3(0.0, 0.0, -d * std::cos(2.0 * tau)), d * std::sin(2.0 * tau)};
}

}  // namespace omnisim::optics
