#include "omnisim/localization/vstereo.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "omnisim/core/math.h"
#include "omnisim/core/pose2.h"

namespace omnisim::localization {
namespace {

using core::ParamError;
using Eigen::Vector3d;

bool IsUnit(const Vector3d& v) { return v.allFinite() && std::abs(v.norm() - 1.0) <= 1e-6; }

std::optional<ParamError> RequirePositive(double value, const char* key) {
  if (!std::isfinite(value) || !(value > 0.0)) return ParamError{key, "must be finite and > 0"};
  return std::nullopt;
}

std::optional<ParamError> RequireNonNegative(double value, const char* key) {
  if (!std::isfinite(value) || value < 0.0) return ParamError{key, "must be finite and >= 0"};
  return std::nullopt;
}

std::optional<ParamError> Prefixed(std::optional<ParamError> error, const std::string& prefix) {
  if (error) error->key = prefix + error->key;
  return error;
}

void Refuse(StereoRefusal reason, StereoRefusal* why) {
  if (why) *why = reason;
}

// Elevation of the hyperbolic mirror's point at radius r, seen from the focus F1.
double MirrorElevation(const optics::HyperbolicCamera::Params& p, double c, double r) {
  const double z = -c + p.a * std::sqrt(1.0 + (r * r) / (p.b * p.b));
  return std::atan2(z, r);
}

}  // namespace

std::optional<ParamError> VerticalRig::Validate() const {
  if (!std::isfinite(bz_lower)) return ParamError{"bz_lower", "must be finite (m)"};
  if (!std::isfinite(bz_upper)) return ParamError{"bz_upper", "must be finite (m)"};
  if (!(bz_upper > bz_lower)) return ParamError{"bz_upper", "must be above bz_lower (m)"};
  return std::nullopt;
}

std::optional<ParamError> ElevationBand::Validate() const {
  const auto in_range = [](double e) { return std::isfinite(e) && std::abs(e) <= core::kHalfPi; };
  if (!in_range(min_elevation))
    return ParamError{"min_elevation", "must be in [-pi/2, pi/2] (rad)"};
  if (!in_range(max_elevation))
    return ParamError{"max_elevation", "must be in [-pi/2, pi/2] (rad)"};
  if (!(min_elevation < max_elevation)) {
    return ParamError{"max_elevation", "must be above min_elevation"};
  }
  return std::nullopt;
}

std::optional<ParamError> CommonView::Validate() const {
  if (auto e = Prefixed(lower.Validate(), "lower.")) return e;
  return Prefixed(upper.Validate(), "upper.");
}

std::optional<ElevationBand> HyperbolicElevationBand(const optics::HyperbolicCamera& camera,
                                                     int azimuth_samples) {
  const optics::HyperbolicCamera::Params& p = camera.params();
  ElevationBand band;
  band.min_elevation = MirrorElevation(p, camera.c(), p.blind_radius);
  band.max_elevation = MirrorElevation(p, camera.c(), p.rim_radius);
  // The band describes the camera only if every azimuth sees all of it: directions just inside
  // both limits must be imaged all round.
  constexpr double kInside = 1e-6;  // rad
  constexpr double kFar = 100.0;    // m, well beyond the mirror
  const int n = std::max(azimuth_samples, 4);
  for (int i = 0; i < n; ++i) {
    const double azimuth = core::kTwoPi * i / n;
    for (const double e : {band.min_elevation + kInside, band.max_elevation - kInside}) {
      if (!camera.Project(kFar * DirectionOf(azimuth, e))) return std::nullopt;
    }
  }
  return band;
}

const char* ToString(StereoRefusal refusal) {
  switch (refusal) {
    case StereoRefusal::kNone:
      return "none";
    case StereoRefusal::kNotFinite:
      return "not finite";
    case StereoRefusal::kOnAxis:
      return "on the axis";
    case StereoRefusal::kAzimuthMismatch:
      return "azimuths disagree";
    case StereoRefusal::kParallel:
      return "parallel rays";
    case StereoRefusal::kDiverging:
      return "rays meet behind the cameras";
    case StereoRefusal::kTooFar:
      return "too far";
    case StereoRefusal::kOutsideCommonView:
      return "outside the common view";
  }
  return "unknown";
}

bool CommonView::Sees(const VerticalRig& rig, const Vector3d& p_robot, double radius,
                      StereoRefusal* why) const {
  if (!p_robot.allFinite() || !std::isfinite(radius) || radius < 0.0) {
    Refuse(StereoRefusal::kNotFinite, why);
    return false;
  }
  const std::pair<double, const ElevationBand*> cameras[] = {{rig.bz_lower, &lower},
                                                             {rig.bz_upper, &upper}};
  for (const auto& [bz, band] : cameras) {
    const Vector3d v = p_robot - Vector3d(0.0, 0.0, bz);
    const double rho = std::hypot(v.x(), v.y());
    const double d = v.norm();
    if (!(rho > 0.0)) {
      Refuse(StereoRefusal::kOnAxis, why);
      return false;
    }
    if (!(d > radius)) {  // the focus is inside the ball
      Refuse(StereoRefusal::kOutsideCommonView, why);
      return false;
    }
    const double elevation = std::atan2(v.z(), rho);
    const double alpha = radius > 0.0 ? std::asin(radius / d) : 0.0;
    if (elevation - alpha < band->min_elevation || elevation + alpha > band->max_elevation) {
      Refuse(StereoRefusal::kOutsideCommonView, why);
      return false;
    }
  }
  Refuse(StereoRefusal::kNone, why);
  return true;
}

std::optional<ParamError> CoaxialStereoOptions::Validate() const {
  if (auto e = RequirePositive(min_radial, "min_radial")) return e;
  if (!std::isfinite(max_azimuth_difference) || !(max_azimuth_difference > 0.0) ||
      max_azimuth_difference > core::kPi) {
    return ParamError{"max_azimuth_difference", "must be in (0, pi] (rad)"};
  }
  if (auto e = RequirePositive(min_parallax, "min_parallax")) return e;
  if (auto e = RequirePositive(max_distance, "max_distance")) return e;
  if (auto e = RequireNonNegative(lower.elevation_sigma, "lower.elevation_sigma")) return e;
  if (auto e = RequireNonNegative(lower.azimuth_sigma, "lower.azimuth_sigma")) return e;
  if (auto e = RequireNonNegative(upper.elevation_sigma, "upper.elevation_sigma")) return e;
  if (auto e = RequireNonNegative(upper.azimuth_sigma, "upper.azimuth_sigma")) return e;
  if (common_view) {
    if (auto e = Prefixed(common_view->Validate(), "common_view.")) return e;
  }
  return RequireNonNegative(object_radius, "object_radius");
}

std::optional<StereoPoint> TriangulateCoaxial(const VerticalRig& rig, const Vector3d& e_lower,
                                              const Vector3d& e_upper,
                                              const CoaxialStereoOptions& options,
                                              StereoRefusal* why) {
  if (auto e = rig.Validate()) throw std::invalid_argument("VerticalRig: " + e->Message());
  if (auto e = options.Validate()) {
    throw std::invalid_argument("CoaxialStereoOptions: " + e->Message());
  }
  if (!IsUnit(e_lower) || !IsUnit(e_upper)) {
    Refuse(StereoRefusal::kNotFinite, why);
    return std::nullopt;
  }
  const double rho1 = std::hypot(e_lower.x(), e_lower.y());
  const double rho2 = std::hypot(e_upper.x(), e_upper.y());
  if (rho1 < options.min_radial || rho2 < options.min_radial) {
    Refuse(StereoRefusal::kOnAxis, why);
    return std::nullopt;
  }
  const double az1 = Azimuth(e_lower);
  const double azimuth_difference = core::WrapAngle(Azimuth(e_upper) - az1);
  if (std::abs(azimuth_difference) > options.max_azimuth_difference) {
    Refuse(StereoRefusal::kAzimuthMismatch, why);
    return std::nullopt;
  }
  const double el1 = std::atan2(e_lower.z(), rho1);
  const double el2 = std::atan2(e_upper.z(), rho2);
  const double parallax = el1 - el2;
  if (std::abs(parallax) < options.min_parallax) {
    Refuse(StereoRefusal::kParallel, why);
    return std::nullopt;
  }
  if (parallax < 0.0) {
    Refuse(StereoRefusal::kDiverging, why);
    return std::nullopt;
  }
  // Eq. (1), radial form: rho_i in place of ex_i (header). den > 0 because el1 > el2.
  const double bz1 = rig.bz_lower, bz2 = rig.bz_upper, baseline = rig.baseline();
  const double den = rho2 * e_lower.z() - e_upper.z() * rho1;
  const double t1 = rho2 * baseline / den;
  StereoPoint out;
  out.p_robot = Vector3d(e_lower.x() * t1, e_lower.y() * t1,
                         (e_lower.z() * rho2 * bz2 - e_upper.z() * rho1 * bz1) / den);
  out.distance = rho1 * t1;
  out.azimuth = az1;
  out.height = out.p_robot.z();
  out.parallax = parallax;
  out.azimuth_difference = azimuth_difference;
  if (!out.p_robot.allFinite() || out.distance > options.max_distance) {
    Refuse(StereoRefusal::kTooFar, why);
    return std::nullopt;
  }
  if (options.common_view && !options.common_view->Sees(rig, out.p_robot, options.object_radius)) {
    Refuse(StereoRefusal::kOutsideCommonView, why);
    return std::nullopt;
  }
  // First-order covariance in q = (az_1, el_1, el_2): L = B / (tan el1 - tan el2),
  // dL/del1 = -L^2 sec^2 el1 / B, dL/del2 = L^2 sec^2 el2 / B; X = L cos az1, Y = L sin az1,
  // Z = bz1 + L tan el1.
  const double L = out.distance;
  const double sec1 = 1.0 / (std::cos(el1) * std::cos(el1));
  const double sec2 = 1.0 / (std::cos(el2) * std::cos(el2));
  const double dL1 = -L * L * sec1 / baseline;
  const double dL2 = L * L * sec2 / baseline;
  const double ca = std::cos(az1), sa = std::sin(az1), t_el1 = std::tan(el1);
  Eigen::Matrix3d J;
  J << -L * sa, ca * dL1, ca * dL2,  //
      L * ca, sa * dL1, sa * dL2,    //
      0.0, t_el1 * dL1 + L * sec1, t_el1 * dL2;
  const Vector3d variances(options.lower.azimuth_sigma * options.lower.azimuth_sigma,
                           options.lower.elevation_sigma * options.lower.elevation_sigma,
                           options.upper.elevation_sigma * options.upper.elevation_sigma);
  out.covariance = J * variances.asDiagonal() * J.transpose();
  out.distance_sigma = std::sqrt(dL1 * dL1 * variances[1] + dL2 * dL2 * variances[2]);
  out.height_sigma = std::sqrt(out.covariance(2, 2));
  Refuse(StereoRefusal::kNone, why);
  return out;
}

std::optional<ElevationInterval> EpipolarElevations(
    const VerticalRig& rig, RigCamera from, double elevation, double min_distance,
    double max_distance, const std::optional<ElevationBand>& other_band) {
  if (rig.Validate()) return std::nullopt;
  if (!std::isfinite(elevation) || !(std::abs(elevation) < core::kHalfPi)) return std::nullopt;
  if (!std::isfinite(min_distance) || !std::isfinite(max_distance) || !(min_distance > 0.0) ||
      !(max_distance >= min_distance)) {
    return std::nullopt;
  }
  const double bz_from = from == RigCamera::kLower ? rig.bz_lower : rig.bz_upper;
  const double bz_other = from == RigCamera::kLower ? rig.bz_upper : rig.bz_lower;
  const double k = bz_from - bz_other;
  const double t = std::tan(elevation);
  const double e_near = std::atan(t + k / min_distance);
  const double e_far = std::atan(t + k / max_distance);
  ElevationInterval out{std::min(e_near, e_far), std::max(e_near, e_far)};
  if (other_band) {
    out.min_elevation = std::max(out.min_elevation, other_band->min_elevation);
    out.max_elevation = std::min(out.max_elevation, other_band->max_elevation);
    if (!(out.min_elevation <= out.max_elevation)) return std::nullopt;
  }
  return out;
}

std::optional<EpipolarSegment> EpipolarSegmentPx(const optics::Camera& camera, double azimuth,
                                                 const ElevationInterval& interval) {
  constexpr double kFar = 100.0;  // m: a point along the direction, beyond any mirror
  if (!std::isfinite(azimuth)) return std::nullopt;
  const auto from = camera.Project(kFar * DirectionOf(azimuth, interval.min_elevation));
  const auto to = camera.Project(kFar * DirectionOf(azimuth, interval.max_elevation));
  if (!from || !to) return std::nullopt;
  return EpipolarSegment{*from, *to};
}

Vector3d DirectionOf(double azimuth, double elevation) {
  const double c = std::cos(elevation);
  return {c * std::cos(azimuth), c * std::sin(azimuth), std::sin(elevation)};
}

double Azimuth(const Vector3d& direction) {
  if (direction.x() == 0.0 && direction.y() == 0.0) return 0.0;
  return core::WrapAngle(std::atan2(direction.y(), direction.x()));
}

double Elevation(const Vector3d& direction) {
  const double rho = std::hypot(direction.x(), direction.y());
  if (rho == 0.0 && direction.z() == 0.0) return 0.0;
  return std::atan2(direction.z(), rho);
}

}  // namespace omnisim::localization
