#include "omnisim/sim/wheels.h"

#include <algorithm>
#include <cmath>

#include "omnisim/core/math.h"

namespace omnisim::sim {

std::vector<Wheel> OmniWheels(int count, double base_radius, double wheel_radius,
                              double first_angle) {
  std::vector<Wheel> wheels;
  for (int i = 0; i < count; ++i) {
    const double angle = first_angle + 2.0 * core::kPi * i / count;
    Wheel wheel;
    wheel.robot_p_wheel = base_radius * Vec2(std::cos(angle), std::sin(angle));
    wheel.robot_drive_dir = Vec2(-std::sin(angle), std::cos(angle));
    wheel.radius = wheel_radius;
    wheels.push_back(wheel);
  }
  return wheels;
}

std::vector<Wheel> DifferentialWheels(double track, double wheel_radius) {
  Wheel left{Vec2(0.0, 0.5 * track), Vec2::UnitX(), wheel_radius};
  Wheel right{Vec2(0.0, -0.5 * track), Vec2::UnitX(), wheel_radius};
  return {left, right};
}

Eigen::MatrixXd WheelJacobian(const std::vector<Wheel>& wheels) {
  Eigen::MatrixXd jacobian(static_cast<Eigen::Index>(wheels.size()), 3);
  for (std::size_t i = 0; i < wheels.size(); ++i) {
    const Wheel& w = wheels[i];
    const Vec2& d = w.robot_drive_dir;
    const Vec2& p = w.robot_p_wheel;
    // (omega z x p) . d = omega (-p.y, p.x) . d = omega (p.x d.y - p.y d.x).
    const auto row = static_cast<Eigen::Index>(i);
    jacobian(row, 0) = d.x() / w.radius;
    jacobian(row, 1) = d.y() / w.radius;
    jacobian(row, 2) = (p.x() * d.y() - p.y() * d.x()) / w.radius;
  }
  return jacobian;
}

double WheelBaseRadius(const std::vector<Wheel>& wheels) {
  double radius = 0.0;
  for (const Wheel& w : wheels) radius = std::max(radius, w.robot_p_wheel.norm());
  return radius;
}

}  // namespace omnisim::sim
