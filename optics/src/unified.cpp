#include "omnisim/optics/unified.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "central.h"
#include "omnisim/core/math.h"

namespace omnisim::optics {
namespace {

constexpr int kGridRadii = 96;
constexpr int kGridAngles = 96;

Vec2 DistortOf(const UnifiedCamera::Params& p, const Vec2& m) {
  const double r2 = m.squaredNorm();
  const double radial = 1.0 + p.k1 * r2 + p.k2 * r2 * r2;
  return {m.x() * radial + 2.0 * p.p1 * m.x() * m.y() + p.p2 * (r2 + 2.0 * m.x() * m.x()),
          m.y() * radial + p.p1 * (r2 + 2.0 * m.y() * m.y()) + 2.0 * p.p2 * m.x() * m.y()};
}

Eigen::Matrix2d JacobianOf(const UnifiedCamera::Params& p, const Vec2& m) {
  const double x = m.x(), y = m.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + p.k1 * r2 + p.k2 * r2 * r2;
  const double dr = p.k1 + 2.0 * p.k2 * r2;  // d radial / d r2
  Eigen::Matrix2d j;
  j(0, 0) = radial + 2.0 * x * x * dr + 2.0 * p.p1 * y + 6.0 * p.p2 * x;
  j(0, 1) = 2.0 * x * y * dr + 2.0 * p.p1 * x + 2.0 * p.p2 * y;
  j(1, 0) = 2.0 * x * y * dr + 2.0 * p.p1 * x + 2.0 * p.p2 * y;
  j(1, 1) = radial + 2.0 * y * y * dr + 6.0 * p.p1 * y + 2.0 * p.p2 * x;
  return j;
}

// |m| of the direction at theta: sin(theta) / (cos(theta) + xi).
double RadiusAt(double xi, double theta) { return std::sin(theta) / (std::cos(theta) + xi); }

bool HasDistortion(const UnifiedCamera::Params& p) {
  return p.k1 != 0.0 || p.k2 != 0.0 || p.p1 != 0.0 || p.p2 != 0.0;
}

}  // namespace

double UnifiedCamera::ThetaLimit(double xi) {
  return xi <= 1.0 ? std::acos(-xi) : std::acos(-1.0 / xi);
}

std::optional<ParamError> UnifiedCamera::Validate(const Params& p) {
  if (auto e = ValidateImage(p.image)) return e;
  if (!std::isfinite(p.pinhole.fx) || !(p.pinhole.fx > 0.0)) {
    return ParamError{"pinhole.fx", "must be a finite number > 0 (pixels)"};
  }
  if (!std::isfinite(p.pinhole.fy) || p.pinhole.fy == 0.0) {
    return ParamError{"pinhole.fy", "must be a finite number other than 0 (pixels; < 0: a mirror image)"};
  }
  if (auto e = internal::RequireFinite(p.pinhole.cx, "pinhole.cx")) return e;
  if (auto e = internal::RequireFinite(p.pinhole.cy, "pinhole.cy")) return e;
  if (auto e = internal::RequireFinite(p.skew, "unified.s")) return e;
  if (!std::isfinite(p.xi) || p.xi < 0.0 || p.xi > 1e3) {
    return ParamError{"unified.xi", "must lie in [0, 1000]"};
  }
  for (const auto& [value, key] : {std::pair{p.k1, "unified.k1"}, std::pair{p.k2, "unified.k2"},
                                   std::pair{p.p1, "unified.p1"}, std::pair{p.p2, "unified.p2"}}) {
    if (auto e = internal::RequireFinite(value, key)) return e;
  }
  if (auto e = internal::ValidateField(p.min_theta, p.max_theta, ThetaLimit(p.xi), "unified")) return e;
  if (!HasDistortion(p)) return std::nullopt;
  // The distortion must be one-to-one on the disk |m| <= r(max_theta): its Jacobian's
  // determinant positive everywhere, and |D(m)| increasing along every radius.
  for (int a = 0; a < kGridAngles; ++a) {
    const double phi = 2.0 * core::kPi * a / kGridAngles;
    const Vec2 w(std::cos(phi), std::sin(phi));
    double previous = 0.0;
    for (int i = 1; i <= kGridRadii; ++i) {
      const double theta = p.max_theta * i / kGridRadii;
      const Vec2 m = RadiusAt(p.xi, theta) * w;
      const double along = DistortOf(p, m).dot(w);
      if (!(JacobianOf(p, m).determinant() > 0.0) || !(along > previous)) {
        return ParamError{"unified",
                          "the distortion (k1, k2, p1, p2) must be one-to-one over the field, but it folds over at "
                          "theta = " + std::to_string(theta * 180.0 / core::kPi) +
                              " degrees; lower unified.max_theta_deg below that"};
      }
      previous = along;
    }
  }
  return std::nullopt;
}

UnifiedCamera::UnifiedCamera(const Params& params) : params_(params) {
  if (auto e = Validate(params)) throw std::invalid_argument(e->key + ": " + e->rule);
  max_r_ = RadiusAt(params.xi, params.max_theta);
}

Vec2 UnifiedCamera::Distort(const Vec2& m) const { return DistortOf(params_, m); }

Eigen::Matrix2d UnifiedCamera::DistortJacobian(const Vec2& m) const { return JacobianOf(params_, m); }

std::optional<Vec2> UnifiedCamera::Project(const Vec3& p_sensor) const {
  const auto d = internal::UnitDirection(p_sensor);
  if (!d) return std::nullopt;
  const double theta = internal::ThetaOf(*d);
  if (theta < params_.min_theta || theta > params_.max_theta) return std::nullopt;
  const double denom = d->z() + params_.xi;
  if (!(denom > 0.0)) return std::nullopt;
  const Vec2 xd = Distort(Vec2(d->x() / denom, d->y() / denom));
  const Pinhole& k = params_.pinhole;
  const Vec2 px(k.fx * xd.x() + params_.skew * xd.y() + k.cx, k.fy * xd.y() + k.cy);
  if (!px.allFinite() || !params_.image.Contains(px)) return std::nullopt;
  return px;
}

std::optional<Vec2> UnifiedCamera::Undistort(const Vec2& xd) const {
  if (!HasDistortion(params_)) return xd;
  Vec2 m = xd;
  double residual = (Distort(m) - xd).norm();
  for (int i = 0; i < 100 && residual > 0.0; ++i) {
    const Eigen::Matrix2d j = DistortJacobian(m);
    const double det = j.determinant();
    if (!(std::abs(det) > 1e-300)) return std::nullopt;
    const Vec2 step = j.inverse() * (Distort(m) - xd);
    // Damped: halve the step until the residual falls (strong distortion far out).
    double scale = 1.0;
    Vec2 next = m - step;
    double next_residual = (Distort(next) - xd).norm();
    while (!(next_residual < residual) && scale > 1e-6) {
      scale *= 0.5;
      next = m - scale * step;
      next_residual = (Distort(next) - xd).norm();
    }
    if (!(next_residual < residual)) break;
    m = next;
    residual = next_residual;
    if (step.norm() * scale < 1e-16 * (1.0 + m.norm())) break;
  }
  if (!(residual <= 1e-12 * (1.0 + xd.norm()))) return std::nullopt;
  if (!(m.norm() <= max_r_ * (1.0 + 1e-9))) return std::nullopt;  // beyond the one-to-one disk
  return m;
}

std::optional<Ray> UnifiedCamera::Unproject(const Vec2& px) const {
  if (!px.allFinite() || !params_.image.Contains(px)) return std::nullopt;
  const Pinhole& k = params_.pinhole;
  const double yd = (px.y() - k.cy) / k.fy;
  const double xd = (px.x() - k.cx - params_.skew * yd) / k.fx;
  const auto m = Undistort(Vec2(xd, yd));
  if (!m) return std::nullopt;
  const double r2 = m->squaredNorm();
  const double disc = 1.0 + (1.0 - params_.xi * params_.xi) * r2;
  if (!(disc >= 0.0)) return std::nullopt;
  const double t = (params_.xi + std::sqrt(disc)) / (r2 + 1.0);
  const auto d = Normalized(Vec3(t * m->x(), t * m->y(), t - params_.xi));
  if (!d) return std::nullopt;
  const double theta = internal::ThetaOf(*d);
  if (theta < params_.min_theta || theta > params_.max_theta) return std::nullopt;
  return Ray{Vec3::Zero(), *d};
}

}  // namespace omnisim::optics
