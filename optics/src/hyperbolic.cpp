#include "omnisim/optics/hyperbolic.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "pixel_solve.h"
#include "rim.h"

namespace omnisim::optics {

std::optional<ParamError> HyperbolicCamera::Validate(const Params& params) {
  if (auto e = ValidateImage(params.image)) return e;
  if (auto e = ValidatePinhole(params.pinhole)) return e;
  if (auto e = internal::RequirePositive(params.a, "mirror.a", "metres")) return e;
  if (auto e = internal::RequirePositive(params.b, "mirror.b", "metres")) return e;
  if (auto e = internal::RequirePositive(params.rim_radius, "mirror.rim_radius", "metres")) {
    return e;
  }
  if (!std::isfinite(params.blind_radius) || params.blind_radius < 0.0 ||
      params.blind_radius >= params.rim_radius) {
    return ParamError{"mirror.blind_radius", "must be >= 0 and < mirror.rim_radius (metres)"};
  }
  if (!params.mirror_offset.allFinite() || params.mirror_offset.norm() > 0.01) {
    return ParamError{"mirror.offset_m", "must be finite and at most 0.01 m long"};
  }
  constexpr double kMaxTilt = 10.0 * 3.14159265358979323846 / 180.0;
  if (!params.mirror_tilt.allFinite() || params.mirror_tilt.cwiseAbs().maxCoeff() > kMaxTilt) {
    return ParamError{"mirror.tilt_deg", "each tilt must be finite and at most 10 degrees"};
  }
  const double c = std::hypot(params.a, params.b);
  const double rim = params.rim_radius;
  const double z_rim = -c + params.a * std::sqrt(1.0 + (rim * rim) / (params.b * params.b));
  return internal::ValidateRimVisible(params.image, params.pinhole, rim / (z_rim + 2.0 * c),
                                      "mirror.rim_radius");
}

HyperbolicCamera::HyperbolicCamera(const Params& params)
    : params_(params), c_(std::hypot(params.a, params.b)) {
  if (auto e = Validate(params)) throw std::invalid_argument(e->key + ": " + e->rule);
  aligned_ = params.mirror_offset.isZero(0.0) && params.mirror_tilt.isZero(0.0);
  if (!aligned_) {
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(params.mirror_tilt.x(), Vec3::UnitX()) *
                               Eigen::AngleAxisd(params.mirror_tilt.y(), Vec3::UnitY()))
                                  .toRotationMatrix();
    lens_rotation_ = r.transpose();
    lens_position_ = lens_rotation_ * (Vec3(0.0, 0.0, -2.0 * c_) - params.mirror_offset);
  }
}

bool HyperbolicCamera::OnMirror(const Vec3& m) const {
  const double radius = std::hypot(m.x(), m.y());
  return radius >= params_.blind_radius && radius <= params_.rim_radius;
}

std::optional<Vec2> HyperbolicCamera::Project(const Vec3& p_sensor) const {
  if (!p_sensor.allFinite()) return std::nullopt;
  if (!aligned_) {
    const double scale = p_sensor.cwiseAbs().maxCoeff();
    if (!(scale > 0.0)) return std::nullopt;
    return MisalignedProject((p_sensor / scale).normalized(), scale * (p_sensor / scale).norm());
  }
  // Normalise a scaled copy: p_sensor.norm() overflows to inf beyond about 1e154 m, which
  // turned the direction into zero and imaged such points at the principal point.
  const double scale = p_sensor.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return std::nullopt;
  const Vec3 d = (p_sensor / scale).normalized();
  const double distance = scale * (p_sensor / scale).norm();  // may be inf: beyond the mirror
  // The line P -> F1 meets the upper sheet at s * d, s = b^2 / (a - c dz) (docs/cameras.md);
  // directions at or above the asymptote (dz >= a / c) never meet it.
  const double denom = params_.a - c_ * d.z();
  if (!(denom > 0.0)) return std::nullopt;
  const double s = params_.b * params_.b / denom;
  if (!(distance > s)) return std::nullopt;  // the point is inside the mirror, not seen by it
  const Vec3 m = s * d;
  if (!OnMirror(m)) return std::nullopt;
  const Vec2 px = params_.pinhole.Project(m - pinhole_position());
  if (!params_.image.Contains(px)) return std::nullopt;
  return px;
}

std::optional<Vec3> HyperbolicCamera::MirrorPoint(const Vec2& px) const {
  if (!px.allFinite() || !params_.image.Contains(px)) return std::nullopt;
  if (!aligned_) return MisalignedMirrorPoint(px, true);
  const Vec3 q = params_.pinhole.Direction(px).normalized();
  // F2 + t q meets the upper sheet at t = b^2 / (c qz - a) for a unit q (docs/cameras.md);
  // rays outside the sheet's asymptotic cone seen from F2 miss it.
  const double denom = c_ * q.z() - params_.a;
  if (!(denom > 0.0)) return std::nullopt;
  const Vec3 m = pinhole_position() + (params_.b * params_.b / denom) * q;
  if (!OnMirror(m)) return std::nullopt;
  return m;
}

std::optional<Ray> HyperbolicCamera::Unproject(const Vec2& px) const {
  if (!aligned_) {
    const auto d = MisalignedDirection(px, true);
    if (!d) return std::nullopt;
    return Ray{Vec3::Zero(), *d};
  }
  const auto m = MirrorPoint(px);
  if (!m) return std::nullopt;
  return Ray{Vec3::Zero(), m->normalized()};
}

Vec3 HyperbolicCamera::MirrorNormal(const Vec3& p_mirror) const {
  const double a2 = params_.a * params_.a;
  const double b2 = params_.b * params_.b;
  // Minus the gradient of (z + c)^2 / a^2 - r^2 / b^2: towards the pinhole's side.
  return Vec3(p_mirror.x() / b2, p_mirror.y() / b2, -(p_mirror.z() + c_) / a2).normalized();
}

std::optional<Vec3> HyperbolicCamera::MisalignedMirrorPoint(const Vec2& px, bool within_rim) const {
  // The lens's ray O + t q against the upper sheet (z + c)^2 / a^2 - (x^2 + y^2) / b^2 = 1:
  // A t^2 + B t + C = 0; the first hit with z + c > 0 in front of the lens.
  const Vec3 q = lens_rotation_ * params_.pinhole.Direction(px).normalized();
  const Vec3& o = lens_position_;
  const double a2 = params_.a * params_.a, b2 = params_.b * params_.b;
  const double oz = o.z() + c_;
  const double qa = q.z() * q.z() / a2 - (q.x() * q.x() + q.y() * q.y()) / b2;
  const double qb = 2.0 * (oz * q.z() / a2 - (o.x() * q.x() + o.y() * q.y()) / b2);
  const double qc = oz * oz / a2 - (o.x() * o.x() + o.y() * o.y()) / b2 - 1.0;
  double roots[2];
  int n = 0;
  if (std::abs(qa) < 1e-300) {
    if (qb != 0.0) roots[n++] = -qc / qb;
  } else {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (!(disc >= 0.0)) return std::nullopt;
    // The numerically stable pair of roots.
    const double k = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
    roots[n++] = k / qa;
    if (k != 0.0) roots[n++] = qc / k;
  }
  std::sort(roots, roots + n);
  for (int i = 0; i < n; ++i) {
    const double t = roots[i];
    if (!(t > 0.0) || !std::isfinite(t)) continue;
    const Vec3 m = o + t * q;
    if (m.z() + c_ <= 0.0) continue;  // the lower sheet
    if (within_rim && !OnMirror(m)) return std::nullopt;
    return m;
  }
  return std::nullopt;
}

std::optional<Vec3> HyperbolicCamera::MisalignedDirection(const Vec2& px, bool within) const {
  if (!px.allFinite() || (within && !params_.image.Contains(px))) return std::nullopt;
  const auto m = MisalignedMirrorPoint(px, within);
  if (!m) return std::nullopt;
  const Vec3 q = (*m - lens_position_).normalized();
  const Vec3 n = MirrorNormal(*m);
  const Vec3 r = (q - 2.0 * q.dot(n) * n).normalized();
  if (!r.allFinite()) return std::nullopt;
  return r;
}

std::optional<Vec2> HyperbolicCamera::MisalignedProject(const Vec3& d, double distance) const {
  // Gauss-Newton on the pixel: the direction error in a plane across d, from the aligned
  // mirror's pixel of d (where the lens sees d with the mirror aligned).
  const double denom = params_.a - c_ * d.z();
  if (!(denom > 0.0)) return std::nullopt;
  Vec2 px = params_.pinhole.Project(params_.b * params_.b / denom * d - Vec3(0.0, 0.0, -2.0 * c_));
  if (!px.allFinite()) return std::nullopt;
  // A basis across d.
  const Vec3 e1 = (std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(d).normalized();
  const Vec3 e2 = d.cross(e1);
  // The iteration may pass beyond the rim or the image: only its end must lie within.
  const auto residual = [&](const Vec2& p) -> std::optional<Vec2> {
    const auto r = MisalignedDirection(p, false);
    if (!r || !(r->dot(d) > 0.0)) return std::nullopt;
    return Vec2(r->dot(e1), r->dot(e2));
  };
  const auto solved = internal::SolvePixel(residual, px, 20, 1e-10);
  if (!solved) return std::nullopt;
  px = *solved;
  const auto f = residual(px);
  if (!f || f->norm() > 1e-11) return std::nullopt;  // not converged: not imaged
  if (!MisalignedDirection(px, true)) return std::nullopt;  // beyond the rim or the image
  const auto m = MisalignedMirrorPoint(px, true);
  if (!m || !(distance > m->norm())) return std::nullopt;  // inside the mirror
  return px;
}

}  // namespace omnisim::optics
