#include "omnisim/optics/fisheye.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "omnisim/core/math.h"
#include "solve.h"

namespace omnisim::optics {
namespace {

constexpr double kThetaTolerance = 1e-12;  // radians, Unproject's inversion accuracy
constexpr int kMonotonicSamples = 20000;

double RadiusOf(const FisheyeCamera::Params& p, double theta) {
  return p.a * std::tan(theta / p.b) + p.c * std::sin(theta / p.d);
}

double SlopeOf(const FisheyeCamera::Params& p, double theta) {
  const double cos_b = std::cos(theta / p.b);
  return p.a / (p.b * cos_b * cos_b) + p.c / p.d * std::cos(theta / p.d);
}

}  // namespace

std::optional<ParamError> FisheyeCamera::Validate(const Params& params) {
  if (auto e = ValidateImage(params.image)) return e;
  const struct {
    double value;
    const char* key;
  } finite[] = {{params.a, "lens.a"},   {params.b, "lens.b"},   {params.c, "lens.c"},
                {params.d, "lens.d"},   {params.u0, "lens.u0"}, {params.v0, "lens.v0"},
                {params.beta, "lens.beta"}, {params.max_theta, "lens.max_theta_deg"}};
  for (const auto& f : finite) {
    if (!std::isfinite(f.value)) return ParamError{f.key, "must be a finite number"};
  }
  if (params.max_theta <= 0.0 || params.max_theta >= core::kPi) {
    return ParamError{"lens.max_theta_deg", "must lie strictly between 0 and 180 degrees"};
  }
  if (params.b <= 0.0) return ParamError{"lens.b", "must be > 0"};
  if (params.d <= 0.0) return ParamError{"lens.d", "must be > 0"};
  if (params.beta <= 0.0) return ParamError{"lens.beta", "must be > 0"};
  if (params.max_theta / params.b >= core::kPi / 2.0) {
    return ParamError{"lens.b",
                      "must exceed 2 max_theta / pi, so that tan(theta / b) stays finite up to "
                      "max_theta"};
  }
  if (!params.image.Contains({params.u0, params.v0})) {
    return ParamError{"lens.u0", "the principal point (u0, v0) must lie inside the image"};
  }
  // r(theta) must increase strictly on [0, max_theta], so that every image radius belongs to
  // exactly one theta. r is smooth; a dense check of both slope and increments suffices.
  if (const auto theta = internal::FirstNonIncreasing([&params](double t) { return RadiusOf(params, t); },
                                                      [&params](double t) { return SlopeOf(params, t); },
                                                      params.max_theta, kMonotonicSamples)) {
    std::ostringstream rule;
    rule << "r(theta) = a tan(theta / b) + c sin(theta / d) must increase strictly on "
            "[0, max_theta], but it stops increasing at theta = "
         << *theta * 180.0 / core::kPi << " degrees";
    return ParamError{"lens", rule.str()};
  }
  return std::nullopt;
}

FisheyeCamera::FisheyeCamera(const Params& params) : params_(params) {
  if (auto e = Validate(params)) throw std::invalid_argument(e->key + ": " + e->rule);
  max_radius_ = Radius(params.max_theta);
}

double FisheyeCamera::Radius(double theta) const { return RadiusOf(params_, theta); }

double FisheyeCamera::RadiusSlope(double theta) const { return SlopeOf(params_, theta); }

std::optional<double> FisheyeCamera::Theta(double radius) const {
  if (!std::isfinite(radius) || radius < 0.0 || radius > max_radius_) return std::nullopt;
  // r is increasing, so r(theta) - radius changes sign once on [0, max_theta].
  return internal::SolveIncreasing([this](double t) { return Radius(t); },
                                   [this](double t) { return RadiusSlope(t); }, radius, params_.max_theta,
                                   params_.max_theta * radius / max_radius_,
                                   [](double) { return 0.01 * kThetaTolerance; });
}

std::optional<Vec2> FisheyeCamera::Project(const Vec3& p_sensor) const {
  if (!p_sensor.allFinite()) return std::nullopt;
  const double rho = std::hypot(p_sensor.x(), p_sensor.y());
  if (!(rho > 0.0) && !(p_sensor.z() > 0.0)) return std::nullopt;  // origin, or straight back
  const double theta = std::atan2(rho, p_sensor.z());
  if (theta > params_.max_theta) return std::nullopt;
  const double r = Radius(theta);
  const double cos_phi = rho > 0.0 ? p_sensor.x() / rho : 1.0;
  const double sin_phi = rho > 0.0 ? p_sensor.y() / rho : 0.0;
  const Vec2 px(params_.u0 + r * cos_phi, params_.v0 + params_.beta * r * sin_phi);
  if (!params_.image.Contains(px)) return std::nullopt;
  return px;
}

std::optional<Ray> FisheyeCamera::Unproject(const Vec2& px) const {
  if (!px.allFinite() || !params_.image.Contains(px)) return std::nullopt;
  const double x = px.x() - params_.u0;
  const double y = (px.y() - params_.v0) / params_.beta;
  const double r = std::hypot(x, y);
  const auto theta = Theta(r);
  if (!theta) return std::nullopt;
  const double sin_theta = std::sin(*theta);
  const double cos_phi = r > 0.0 ? x / r : 1.0;
  const double sin_phi = r > 0.0 ? y / r : 0.0;
  return Ray{Vec3::Zero(),
             Vec3(sin_theta * cos_phi, sin_theta * sin_phi, std::cos(*theta)).normalized()};
}

}  // namespace omnisim::optics
