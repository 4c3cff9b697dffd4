#include "omnisim/optics/double_sphere.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "central.h"

namespace omnisim::optics {

double DoubleSphereCamera::ThetaLimit(double xi, double alpha) {
  const double w1 = alpha <= 0.5 ? alpha / (1.0 - alpha) : (1.0 - alpha) / alpha;
  const double w2 = (w1 + xi) / std::sqrt(2.0 * w1 * xi + xi * xi + 1.0);
  return std::acos(std::clamp(-w2, -1.0, 1.0));
}

std::optional<ParamError> DoubleSphereCamera::Validate(const Params& p) {
  if (auto e = ValidateImage(p.image)) return e;
  if (auto e = ValidatePinhole(p.pinhole)) return e;
  if (!std::isfinite(p.xi) || !(p.xi > -1.0) || p.xi > 1.0) {
    return ParamError{"double_sphere.xi", "must lie in (-1, 1]"};
  }
  if (!std::isfinite(p.alpha) || p.alpha < 0.0 || !(p.alpha < 1.0)) {
    return ParamError{"double_sphere.alpha", "must lie in [0, 1)"};
  }
  return internal::ValidateField(p.min_theta, p.max_theta, ThetaLimit(p.xi, p.alpha), "double_sphere");
}

DoubleSphereCamera::DoubleSphereCamera(const Params& params) : params_(params) {
  if (auto e = Validate(params)) throw std::invalid_argument(e->key + ": " + e->rule);
}

std::optional<Vec2> DoubleSphereCamera::Project(const Vec3& p_sensor) const {
  const auto d = internal::UnitDirection(p_sensor);
  if (!d) return std::nullopt;
  const double theta = internal::ThetaOf(*d);
  if (theta < params_.min_theta || theta > params_.max_theta) return std::nullopt;
  const double xi = params_.xi, alpha = params_.alpha;
  const double zs = xi + d->z();  // d1 = 1
  const double d2 = std::sqrt(d->x() * d->x() + d->y() * d->y() + zs * zs);
  const double denom = alpha * d2 + (1.0 - alpha) * zs;
  if (!(denom > 0.0)) return std::nullopt;
  const Pinhole& k = params_.pinhole;
  const Vec2 px(k.cx + k.fx * d->x() / denom, k.cy + k.fy * d->y() / denom);
  if (!px.allFinite() || !params_.image.Contains(px)) return std::nullopt;
  return px;
}

std::optional<Ray> DoubleSphereCamera::Unproject(const Vec2& px) const {
  if (!px.allFinite() || !params_.image.Contains(px)) return std::nullopt;
  const Pinhole& k = params_.pinhole;
  const double xi = params_.xi, alpha = params_.alpha;
  const double mx = (px.x() - k.cx) / k.fx;
  const double my = (px.y() - k.cy) / k.fy;
  const double r2 = mx * mx + my * my;
  const double inner = 1.0 - (2.0 * alpha - 1.0) * r2;
  if (!(inner >= 0.0)) return std::nullopt;
  const double mz = (1.0 - alpha * alpha * r2) / (alpha * std::sqrt(inner) + 1.0 - alpha);
  const double disc = mz * mz + (1.0 - xi * xi) * r2;
  if (!(disc >= 0.0) || !(mz * mz + r2 > 0.0)) return std::nullopt;
  const double s = (mz * xi + std::sqrt(disc)) / (mz * mz + r2);
  const auto d = Normalized(Vec3(s * mx, s * my, s * mz - xi));
  if (!d) return std::nullopt;
  const double theta = internal::ThetaOf(*d);
  if (theta < params_.min_theta || theta > params_.max_theta) return std::nullopt;
  // Pixels beyond the image of the model's field lift to directions that project elsewhere.
  const auto back = Project(*d);
  if (!back || (*back - px).norm() > 1e-6) return std::nullopt;
  return Ray{Vec3::Zero(), *d};
}

}  // namespace omnisim::optics
