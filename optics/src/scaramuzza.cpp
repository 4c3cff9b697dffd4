#include "omnisim/optics/scaramuzza.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "central.h"
#include "omnisim/core/math.h"
#include "solve.h"

namespace omnisim::optics {
namespace {

constexpr int kMonotonicSamples = 4000;
constexpr std::size_t kMaxDegree = 20;

double Poly(const std::vector<double>& c, double x) {
  double y = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) y = y * x + *it;
  return y;
}

double PolySlope(const std::vector<double>& c, double x) {
  double y = 0.0;
  for (std::size_t i = c.size(); i-- > 1;) y = y * x + static_cast<double>(i) * c[i];
  return y;
}

double Angle(const ScaramuzzaCamera::Params& p, double rho) { return std::atan2(rho, -Poly(p.pol, rho)); }

// The largest sensor-plane radius of any image corner (plus a pixel): beyond it nothing is imaged.
double ImageReach(const ScaramuzzaCamera::Params& p) {
  const double det = p.c - p.d * p.e;
  double reach = 0.0;
  for (const double col : {-0.5, p.image.width - 0.5}) {
    for (const double row : {-0.5, p.image.height - 0.5}) {
      const double dr = row - p.xc, dc = col - p.yc;
      const double x = (dr - p.d * dc) / det, y = (-p.e * dr + p.c * dc) / det;
      reach = std::max(reach, std::hypot(x, y));
    }
  }
  return reach + 1.0;
}

}  // namespace

std::optional<ParamError> ScaramuzzaCamera::Validate(const Params& p) {
  if (auto e = ValidateImage(p.image)) return e;
  if (p.pol.empty() || p.pol.size() > kMaxDegree + 1) {
    return ParamError{"scaramuzza.pol", "must hold 1 to " + std::to_string(kMaxDegree + 1) + " coefficients"};
  }
  if (p.invpol.size() > 2 * kMaxDegree) {
    return ParamError{"scaramuzza.invpol", "must hold at most " + std::to_string(2 * kMaxDegree) + " coefficients"};
  }
  for (std::size_t i = 0; i < p.pol.size(); ++i) {
    if (auto e = internal::RequireFinite(p.pol[i], "scaramuzza.pol[" + std::to_string(i) + "]")) return e;
  }
  for (std::size_t i = 0; i < p.invpol.size(); ++i) {
    if (auto e = internal::RequireFinite(p.invpol[i], "scaramuzza.invpol[" + std::to_string(i) + "]")) return e;
  }
  if (!(p.pol[0] < 0.0)) {
    return ParamError{"scaramuzza.pol[0]", "must be < 0: the image centre sees -z, OCamCalib's convention"};
  }
  for (const auto& [value, key] : {std::pair{p.xc, "scaramuzza.xc"}, std::pair{p.yc, "scaramuzza.yc"},
                                   std::pair{p.c, "scaramuzza.c"}, std::pair{p.d, "scaramuzza.d"},
                                   std::pair{p.e, "scaramuzza.e"}}) {
    if (auto e = internal::RequireFinite(value, key)) return e;
  }
  if (!(p.c - p.d * p.e > 1e-6)) return ParamError{"scaramuzza.c", "the affine matrix [c d; e 1] must have c - d e > 0"};
  if (auto e = internal::ValidateField(p.min_theta, p.max_theta, core::kPi, "scaramuzza")) return e;
  // theta(rho) must increase strictly from the centre until max_theta or the image's reach.
  const double reach = ImageReach(p);
  double previous = 0.0;
  for (int i = 1; i <= kMonotonicSamples; ++i) {
    const double rho = reach * i / kMonotonicSamples;
    const double angle = Angle(p, rho);
    const double f = Poly(p.pol, rho);
    const double slope = -f + rho * PolySlope(p.pol, rho);  // sign of d theta / d rho
    if (!(angle > previous) || !(slope > 0.0)) {
      return ParamError{"scaramuzza.pol",
                        "theta(rho) = atan2(rho, -f(rho)) must increase strictly from the image centre, but it stops "
                        "increasing at rho = " + std::to_string(rho) + " px (theta = " +
                            std::to_string(previous * 180.0 / core::kPi) +
                            " degrees); lower scaramuzza.max_theta_deg below that"};
    }
    if (angle >= p.max_theta) break;
    previous = angle;
  }
  return std::nullopt;
}

ScaramuzzaCamera::ScaramuzzaCamera(const Params& params) : params_(params) {
  if (auto e = Validate(params)) throw std::invalid_argument(e->key + ": " + e->rule);
  const double reach = ImageReach(params);
  if (Angle(params, reach) <= params.max_theta) {
    max_rho_ = reach;
  } else {
    double lo = 0.0, hi = reach;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (Angle(params, mid) <= params.max_theta ? lo : hi) = mid;
    }
    max_rho_ = lo;
  }
  max_angle_ = std::min(Angle(params, max_rho_), params.max_theta);
}

double ScaramuzzaCamera::Forward(double rho) const { return Poly(params_.pol, rho); }

double ScaramuzzaCamera::AngleAt(double rho) const { return Angle(params_, rho); }

std::optional<double> ScaramuzzaCamera::RadiusAt(double theta) const {
  if (!std::isfinite(theta) || theta < 0.0 || theta > max_angle_) return std::nullopt;
  const auto slope = [this](double rho) {
    const double fr = Forward(rho);
    return (-fr + rho * PolySlope(params_.pol, rho)) / (rho * rho + fr * fr);
  };
  return internal::SolveIncreasing([this](double rho) { return AngleAt(rho); }, slope, theta, max_rho_,
                                   max_rho_ * theta / std::max(max_angle_, 1e-300),
                                   [](double rho) { return 1e-15 * (1.0 + rho); });
}

std::optional<Vec2> ScaramuzzaCamera::Project(const Vec3& p_sensor) const {
  const auto dir = internal::UnitDirection(p_sensor);
  if (!dir) return std::nullopt;
  const double norm = std::hypot(dir->x(), dir->y());
  const double theta = std::atan2(norm, -dir->z());
  if (theta < params_.min_theta || theta > params_.max_theta) return std::nullopt;
  const auto rho = RadiusAt(theta);
  if (!rho) return std::nullopt;
  const double cos_phi = norm > 0.0 ? dir->x() / norm : 1.0;
  const double sin_phi = norm > 0.0 ? dir->y() / norm : 0.0;
  const double x = *rho * cos_phi, y = *rho * sin_phi;
  const Vec2 px(params_.e * x + y + params_.yc, params_.c * x + params_.d * y + params_.xc);
  if (!px.allFinite() || !params_.image.Contains(px)) return std::nullopt;
  return px;
}

std::optional<Vec2> ScaramuzzaCamera::ProjectWithInversePolynomial(const Vec3& p) const {
  if (params_.invpol.empty() || !p.allFinite()) return std::nullopt;
  const double norm = std::hypot(p.x(), p.y());
  if (!(norm > 0.0)) return Vec2(params_.yc, params_.xc);
  const double rho = Poly(params_.invpol, std::atan(p.z() / norm));
  const double x = p.x() / norm * rho, y = p.y() / norm * rho;
  return Vec2(params_.e * x + y + params_.yc, params_.c * x + params_.d * y + params_.xc);
}

std::optional<Ray> ScaramuzzaCamera::Unproject(const Vec2& px) const {
  if (!px.allFinite() || !params_.image.Contains(px)) return std::nullopt;
  const double det = params_.c - params_.d * params_.e;
  const double dr = px.y() - params_.xc, dc = px.x() - params_.yc;
  const double x = (dr - params_.d * dc) / det;
  const double y = (-params_.e * dr + params_.c * dc) / det;
  const double rho = std::hypot(x, y);
  if (!(rho <= max_rho_)) return std::nullopt;
  const auto d = Normalized(Vec3(x, y, Forward(rho)));
  if (!d) return std::nullopt;
  const double theta = std::atan2(std::hypot(d->x(), d->y()), -d->z());
  if (theta < params_.min_theta || theta > params_.max_theta) return std::nullopt;
  return Ray{Vec3::Zero(), *d};
}

}  // namespace omnisim::optics
