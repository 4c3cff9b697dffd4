#include "omnisim/sim/odometry.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <Eigen/QR>

#include "omnisim/core/math.h"

namespace omnisim::sim {

OdometryNoise TypicalOmniOdometryNoise() {
  OdometryNoise noise;
  noise.translation_variance_per_metre = 0.02 * 0.02;  // (2 cm)^2 per m
  noise.translation_variance_per_radian = 0.0;
  noise.rotation_variance_per_radian = 0.02 * 0.02;    // (2 % of 1 rad)^2 per rad
  const double one_degree = core::kPi / 180.0;
  noise.rotation_variance_per_metre = one_degree * one_degree;  // (1 deg)^2 per m
  return noise;
}

std::optional<core::ParamError> OdometryConfig::Validate() const {
  const std::pair<const char*, double> variances[] = {
      {"translation_variance_per_metre", noise.translation_variance_per_metre},
      {"translation_variance_per_radian", noise.translation_variance_per_radian},
      {"rotation_variance_per_radian", noise.rotation_variance_per_radian},
      {"rotation_variance_per_metre", noise.rotation_variance_per_metre}};
  for (const auto& [key, v] : variances) {
    if (!std::isfinite(v) || v < 0.0) return core::ParamError{key, "must be >= 0"};
  }
  if (!std::isfinite(wheel_radius_scale) || wheel_radius_scale <= 0.0)
    return core::ParamError{"wheel_radius_scale", "must be > 0"};
  if (encoder_ticks_per_revolution < 0)
    return core::ParamError{"encoder_ticks_per_revolution", "must be >= 0"};
  return std::nullopt;
}

Odometry::Odometry(const std::vector<Wheel>& true_wheels, const OdometryConfig& config,
                   std::uint64_t seed, const Pose2& odom_T_robot_start)
    : config_(config), odom_T_robot_(odom_T_robot_start), rng_(seed) {
  if (const auto error = config.Validate()) throw std::invalid_argument("odometry." + error->Message());
  if (true_wheels.empty()) throw std::invalid_argument("odometry needs at least one wheel");
  std::vector<Wheel> believed = true_wheels;
  for (Wheel& w : believed) w.radius *= config.wheel_radius_scale;
  // Minimum-norm least squares: a differential base's vy column is zero and comes out as 0.
  believed_jacobian_pinv_ =
      WheelJacobian(believed).completeOrthogonalDecomposition().pseudoInverse();
  last_reading_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(true_wheels.size()));
}

double Odometry::Quantize(double angle) const {
  if (config_.encoder_ticks_per_revolution == 0) return angle;
  const double tick = 2.0 * core::kPi / config_.encoder_ticks_per_revolution;
  return std::floor(angle / tick) * tick;
}

void Odometry::Update(const Eigen::VectorXd& wheel_angles) {
  if (wheel_angles.size() != last_reading_.size())
    throw std::invalid_argument("odometry: one encoder angle per wheel expected");
  Eigen::VectorXd reading = wheel_angles;
  for (Eigen::Index i = 0; i < reading.size(); ++i) reading(i) = Quantize(reading(i));
  const Eigen::Vector3d increment = believed_jacobian_pinv_ * (reading - last_reading_);
  last_reading_ = reading;

  const double d = std::hypot(increment(0), increment(1));
  const double turn = std::abs(increment(2));
  const OdometryNoise& n = config_.noise;
  const double translation_sigma =
      std::sqrt(n.translation_variance_per_metre * d + n.translation_variance_per_radian * turn);
  const double rotation_sigma =
      std::sqrt(n.rotation_variance_per_radian * turn + n.rotation_variance_per_metre * d);
  // Always three draws, so the random stream does not depend on whether the robot moved.
  const double nx = rng_.Normal();
  const double ny = rng_.Normal();
  const double nt = rng_.Normal();
  Twist2 noisy{increment(0) + translation_sigma * nx, increment(1) + translation_sigma * ny,
               increment(2) + rotation_sigma * nt};
  odom_T_robot_ = odom_T_robot_ * ExpSE2(noisy);
  distance_ += d;
  rotation_ += turn;
}

}  // namespace omnisim::sim
