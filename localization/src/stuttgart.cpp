#include "omnisim/localization/stuttgart.h"

#include <cmath>

#include <Eigen/Dense>

#include "omnisim/core/math.h"

namespace omnisim::localization {
namespace {

using Vec3 = StuttgartVec3;

bool Finite(const StuttgartVec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

double AngleBetween(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// The robot-frame unit ray through pixel px, or nullopt.
std::optional<Vec3> RobotDirection(const MountedCamera& mounted, const StuttgartVec2& px) {
  const std::optional<optics::Ray> ray = mounted.camera->Unproject(px);
  if (!ray) return std::nullopt;
  return Vec3(mounted.robot_T_sensor.linear() * ray->direction);
}

// d(direction)/d(pixel axis) by a one-sided difference of `step` px (forward, else backward).
std::optional<Vec3> DirectionDerivative(const MountedCamera& mounted, const StuttgartVec2& px,
                                        const Vec3& direction, const StuttgartVec2& step) {
  for (const double sign : {1.0, -1.0}) {
    if (const std::optional<Vec3> d = RobotDirection(mounted, px + sign * step)) {
      return Vec3((*d - direction) / (sign * step.norm()));
    }
  }
  return std::nullopt;
}

bool WithinRange(double t, const StereoOptions& options) { return t > 0.0 && t <= options.max_range; }

}  // namespace

std::optional<core::ParamError> BallRayOptions::Validate() const {
  using core::ParamError;
  if (!(pixel_sigma > 0.0) || !std::isfinite(pixel_sigma)) return ParamError{"pixel_sigma", "must be > 0 (px)"};
  if (!(radius_sigma_px > 0.0) || !std::isfinite(radius_sigma_px)) {
    return ParamError{"radius_sigma_px", "must be > 0 (px)"};
  }
  if (rim_samples < 4) return ParamError{"rim_samples", "must be >= 4"};
  return std::nullopt;
}

std::optional<core::ParamError> StereoOptions::Validate() const {
  using core::ParamError;
  if (!(ball_radius > 0.0) || !std::isfinite(ball_radius)) return ParamError{"ball_radius", "must be > 0 (m)"};
  if (!(min_ray_angle_deg > 0.0 && min_ray_angle_deg < 90.0)) {
    return ParamError{"min_ray_angle_deg", "must lie in (0, 90)"};
  }
  if (!(max_range > ball_radius) || !std::isfinite(max_range)) {
    return ParamError{"max_range", "must be finite and > ball_radius (m)"};
  }
  return std::nullopt;
}

BallRay BallRay::Transformed(const Eigen::Isometry3d& a_T_frame) const {
  BallRay out = *this;
  out.origin = a_T_frame * origin;
  out.direction = a_T_frame.linear() * direction;
  out.direction_covariance = a_T_frame.linear() * direction_covariance * a_T_frame.linear().transpose();
  return out;
}

std::optional<double> BallRay::SizeRange(double ball_radius) const {
  if (!angular_radius || !(*angular_radius > 0.0) || !(*angular_radius < core::kHalfPi)) return std::nullopt;
  return ball_radius / std::sin(*angular_radius);
}

std::optional<BallRay> MakeBallRay(const BallDetection& detection, const MountedCamera& camera,
                                   double stamp, const BallRayOptions& options) {
  if (!camera.camera || !Finite(detection.centre_px) || !std::isfinite(stamp)) return std::nullopt;
  const std::optional<optics::Ray> centre = camera.camera->Unproject(detection.centre_px);
  if (!centre) return std::nullopt;

  BallRay ray;
  ray.stamp = stamp;
  ray.camera = camera.id;
  ray.origin = camera.robot_T_sensor * centre->origin;
  ray.direction = camera.robot_T_sensor.linear() * centre->direction;

  // The direction's covariance from the pixel noise, through the model's local Jacobian.
  const double h = 0.5;  // px
  const std::optional<Vec3> du = DirectionDerivative(camera, detection.centre_px, ray.direction, {h, 0.0});
  const std::optional<Vec3> dv = DirectionDerivative(camera, detection.centre_px, ray.direction, {0.0, h});
  if (!du || !dv) return std::nullopt;
  const double var = options.pixel_sigma * options.pixel_sigma;
  ray.direction_covariance = var * (*du * du->transpose() + *dv * dv->transpose());

  // The ball's silhouette is a circular cone about the centre's direction: the rays to the
  // fitted circle's points are fitted as one (their unit tips on a plane n . r = 1, the axis
  // n / |n|, the half-angle acos(1 / |n|)). Its axis replaces the centre pixel's ray, which a
  // circle fitted to an oblique (elliptic) image misplaces by up to ~0.2 degrees.
  const double rad_per_px = 0.5 * (du->norm() + dv->norm());
  if (detection.sensor_cone_axis && detection.sensor_cone_axis->allFinite() &&
      std::abs(detection.sensor_cone_axis->norm() - 1.0) < 1e-6 && detection.cone_half_angle > 0.0 &&
      detection.cone_half_angle < core::kHalfPi) {
    ray.direction = camera.robot_T_sensor.linear() * *detection.sensor_cone_axis;
    ray.angular_radius = detection.cone_half_angle;
    if (options.size_range) {
      ray.range_rel_sigma = options.radius_sigma_px * rad_per_px / std::tan(detection.cone_half_angle);
    }
  } else if (std::isfinite(detection.radius_px) && detection.radius_px > 0.0) {
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Vec3 atb = Vec3::Zero();
    int rays = 0;
    for (int k = 0; k < options.rim_samples; ++k) {
      const double a = core::kTwoPi * k / options.rim_samples;
      const StuttgartVec2 offset = detection.radius_px * StuttgartVec2(std::cos(a), std::sin(a));
      const std::optional<Vec3> r = RobotDirection(camera, detection.centre_px + offset);
      if (!r) continue;
      ata += *r * r->transpose();
      atb += *r;
      ++rays;
    }
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
    const Vec3 n = rays >= 3 && ldlt.info() == Eigen::Success ? Vec3(ldlt.solve(atb)) : Vec3::Zero();
    const double n_norm = n.norm();
    if (n.allFinite() && n_norm > 1.0) {
      const Vec3 axis = n / n_norm;
      const double alpha = std::acos(1.0 / n_norm);
      // Only a cone near the centre ray is the ball's (a few rim rays on one side fit anything).
      if (alpha > 0.0 && alpha < core::kHalfPi && AngleBetween(axis, ray.direction) < alpha) {
        ray.direction = axis;
        ray.angular_radius = alpha;
        if (options.size_range) {
          ray.range_rel_sigma = options.radius_sigma_px * rad_per_px / std::tan(alpha);
        }
      }
    }
  }
  return ray;
}

std::optional<StuttgartVec3> EstimateOmni(const BallRay& omni, const StereoOptions& options) {
  const double dz = omni.direction.z();
  if (!(dz < -1e-9)) return std::nullopt;  // level or upward: never meets the plane
  const double t = (options.ball_radius - omni.origin.z()) / dz;
  if (!WithinRange(t, options)) return std::nullopt;
  return Vec3(omni.origin + t * omni.direction);
}

std::optional<StuttgartVec3> EstimatePerspective(const BallRay& perspective, const StereoOptions& options) {
  const std::optional<double> range = perspective.SizeRange(options.ball_radius);
  if (!range || !WithinRange(*range, options)) return std::nullopt;
  return Vec3(perspective.origin + *range * perspective.direction);
}

std::optional<StuttgartVec3> EstimateTriangulation(const BallRay& omni, const BallRay& perspective,
                                                   const StereoOptions& options) {
  // Closest points o1 + t1 d1 and o2 + t2 d2 of two lines with unit directions.
  const Vec3& d1 = omni.direction;
  const Vec3& d2 = perspective.direction;
  const Vec3 w0 = omni.origin - perspective.origin;
  const double b = d1.dot(d2);
  const double denom = 1.0 - b * b;  // sin^2 of the angle between the rays
  const double min_sin = std::sin(options.min_ray_angle_deg * core::kDegToRad);
  if (!(denom > min_sin * min_sin)) return std::nullopt;
  const double d = d1.dot(w0);
  const double e = d2.dot(w0);
  const double t1 = (b * e - d) / denom;
  const double t2 = (e - b * d) / denom;
  if (!WithinRange(t1, options) || !WithinRange(t2, options)) return std::nullopt;
  return Vec3(0.5 * (omni.origin + t1 * d1 + perspective.origin + t2 * d2));
}

std::optional<StuttgartVec3> EstimateCombination(const BallRay& omni, const BallRay& perspective,
                                                 const StereoOptions& options) {
  const std::optional<StuttgartVec3> sized = EstimatePerspective(perspective, options);
  if (!sized) return std::nullopt;
  const StuttgartVec2 omni_h = omni.direction.head<2>();
  const double omni_h_norm = omni_h.norm();
  if (!(omni_h_norm > 1e-9)) return std::nullopt;  // straight down or up: no bearing
  const double distance = (sized->head<2>() - omni.origin.head<2>()).norm();  // d
  const StuttgartVec2 bearing = omni_h / omni_h_norm;                         // (cos phi, sin phi)
  const double height = omni.origin.z() + distance * omni.direction.z() / omni_h_norm;  // h
  const StuttgartVec2 ground = omni.origin.head<2>() + distance * bearing;
  return Vec3(ground.x(), ground.y(), height);
}


}  // namespace omnisim::localization
