#include "omnisim/core/pose2.h"

#include <cmath>

#include "omnisim/core/math.h"

namespace omnisim::core {

double WrapAngle(double angle) {
  // std::remainder is exact and lands in [-pi, pi]; only -pi itself needs moving.
  double a = std::remainder(angle, kTwoPi);
  if (a <= -kPi) a += kTwoPi;
  return a;
}

double CircularMean(const double* angles, const double* weights, int count) {
  double s = 0.0, c = 0.0;
  for (int i = 0; i < count; ++i) {
    s += weights[i] * std::sin(angles[i]);
    c += weights[i] * std::cos(angles[i]);
  }
  return WrapAngle(std::atan2(s, c));
}

Pose2 Pose2::FromVector(const Vec3& v) { return {v.x(), v.y(), WrapAngle(v.z())}; }

Vec2 Pose2::operator*(const Vec2& p) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
}

Pose2 Pose2::operator*(const Pose2& b_T_c) const {
  const Vec2 t = (*this) * b_T_c.translation();
  return {t.x(), t.y(), WrapAngle(yaw + b_T_c.yaw)};
}

Pose2 Pose2::Inverse() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {-(c * x + s * y), -(-s * x + c * y), WrapAngle(-yaw)};
}

Eigen::Isometry3d Pose2::ToIsometry3() const {
  Eigen::Isometry3d a_T_b = Eigen::Isometry3d::Identity();
  a_T_b.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  a_T_b.translation() = Vec3(x, y, 0.0);
  return a_T_b;
}

Pose2 Between(const Pose2& a_T_b, const Pose2& a_T_c) { return a_T_b.Inverse() * a_T_c; }

double PositionDistance(const Pose2& a, const Pose2& b) {
  return (a.translation() - b.translation()).norm();
}

double HeadingDistance(const Pose2& a, const Pose2& b) { return std::abs(WrapAngle(a.yaw - b.yaw)); }

Pose2 ExpSE2(const Twist2& body_increment) {
  const double theta = body_increment.omega;
  double a = 1.0;  // sin(theta) / theta
  double b = 0.0;  // (1 - cos(theta)) / theta
  if (std::abs(theta) > 1e-9) {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta;
  } else {
    a = 1.0 - theta * theta / 6.0;
    b = theta / 2.0;
  }
  const double vx = body_increment.vx;
  const double vy = body_increment.vy;
  return {a * vx - b * vy, b * vx + a * vy, WrapAngle(theta)};
}

}  // namespace omnisim::core
