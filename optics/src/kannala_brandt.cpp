#include "omnisim/optics/kannala_brandt.h"

#include <cmath>
#include <stdexcept>

#include "central.h"
#include "omnisim/core/math.h"
#include "solve.h"

namespace omnisim::optics {
namespace {

constexpr int kMonotonicSamples = 4000;

double ThetaDOf(const KannalaBrandtCamera::Params& p, double t) {
  const double t2 = t * t;
  return t * (1.0 + t2 * (p.k1 + t2 * (p.k2 + t2 * (p.k3 + t2 * p.k4))));
}

double SlopeOf(const KannalaBrandtCamera::Params& p, double t) {
  const double t2 = t * t;
  return 1.0 + t2 * (3.0 * p.k1 + t2 * (5.0 * p.k2 + t2 * (7.0 * p.k3 + t2 * 9.0 * p.k4)));
}

}  // namespace

std::optional<ParamError> KannalaBrandtCamera::Validate(const Params& p) {
  if (auto e = ValidateImage(p.image)) return e;
  if (auto e = ValidatePinhole(p.pinhole)) return e;
  for (const auto& [value, key] :
       {std::pair{p.k1, "kannala_brandt.k1"}, std::pair{p.k2, "kannala_brandt.k2"},
        std::pair{p.k3, "kannala_brandt.k3"}, std::pair{p.k4, "kannala_brandt.k4"}}) {
    if (auto e = internal::RequireFinite(value, key)) return e;
  }
  if (auto e = internal::ValidateField(p.min_theta, p.max_theta, core::kPi, "kannala_brandt")) return e;
  if (const auto theta = internal::FirstNonIncreasing([&p](double t) { return ThetaDOf(p, t); },
                                                      [&p](double t) { return SlopeOf(p, t); }, p.max_theta,
                                                      kMonotonicSamples)) {
    return ParamError{"kannala_brandt",
                      "theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8) must increase "
                      "strictly on [0, max_theta], but it stops increasing at theta = " +
                          std::to_string(*theta * 180.0 / core::kPi) + " degrees; lower kannala_brandt.max_theta_deg"};
  }
  return std::nullopt;
}

KannalaBrandtCamera::KannalaBrandtCamera(const Params& params) : params_(params) {
  if (auto e = Validate(params)) throw std::invalid_argument(e->key + ": " + e->rule);
  max_theta_d_ = ThetaD(params.max_theta);
}

double KannalaBrandtCamera::ThetaD(double theta) const { return ThetaDOf(params_, theta); }

double KannalaBrandtCamera::ThetaDSlope(double theta) const { return SlopeOf(params_, theta); }

std::optional<double> KannalaBrandtCamera::Theta(double theta_d) const {
  if (!std::isfinite(theta_d) || theta_d < 0.0 || theta_d > max_theta_d_) return std::nullopt;
  return internal::SolveIncreasing([this](double t) { return ThetaD(t); },
                                   [this](double t) { return ThetaDSlope(t); }, theta_d, params_.max_theta,
                                   params_.max_theta * theta_d / max_theta_d_, [](double) { return 1e-16; });
}

std::optional<Vec2> KannalaBrandtCamera::Project(const Vec3& p_sensor) const {
  const auto d = internal::UnitDirection(p_sensor);
  if (!d) return std::nullopt;
  const double rho = std::hypot(d->x(), d->y());
  const double theta = std::atan2(rho, d->z());
  if (theta < params_.min_theta || theta > params_.max_theta) return std::nullopt;
  const double r = ThetaD(theta);
  const double cos_phi = rho > 0.0 ? d->x() / rho : 1.0;
  const double sin_phi = rho > 0.0 ? d->y() / rho : 0.0;
  const Pinhole& k = params_.pinhole;
  const Vec2 px(k.cx + k.fx * r * cos_phi, k.cy + k.fy * r * sin_phi);
  if (!params_.image.Contains(px)) return std::nullopt;
  return px;
}

std::optional<Ray> KannalaBrandtCamera::Unproject(const Vec2& px) const {
  if (!px.allFinite() || !params_.image.Contains(px)) return std::nullopt;
  const Pinhole& k = params_.pinhole;
  const double x = (px.x() - k.cx) / k.fx;
  const double y = (px.y() - k.cy) / k.fy;
  const double r = std::hypot(x, y);
  const auto theta = Theta(r);
  if (!theta || *theta < params_.min_theta) return std::nullopt;
  const double sin_theta = std::sin(*theta);
  const double cos_phi = r > 0.0 ? x / r : 1.0;
  const double sin_phi = r > 0.0 ? y / r : 0.0;
  return Ray{Vec3::Zero(),
             Vec3(sin_theta * cos_phi, sin_theta * sin_phi, std::cos(*theta)).normalized()};
}

}  // namespace omnisim::optics
