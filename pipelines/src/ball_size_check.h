// Whether two cameras' circles of one ball agree in size with the point they triangulate to
// (not part of the interface; the vertical stereo's matcher and its tests share it).
#pragma once

#include <cmath>
#include <optional>

#include <Eigen/Core>

namespace omnisim::pipelines::internal {

// |ln q|, q the ball's radius from the first camera (its angular radius, half the angle the
// ball subtends, and its distance from `first_viewpoint`) over the radius from the second: 0
// when both circles fit the sphere at `point`. Nothing when an angular radius is not positive
// (no circle fitted) or a distance is zero.
inline std::optional<double> BallSizeMismatch(double first_angular_radius, const Eigen::Vector3d& first_viewpoint,
                                              double second_angular_radius, const Eigen::Vector3d& second_viewpoint,
                                              const Eigen::Vector3d& point) {
  if (!(first_angular_radius > 0.0) || !(second_angular_radius > 0.0)) return std::nullopt;
  const double first = std::sin(first_angular_radius) * (point - first_viewpoint).norm();
  const double second = std::sin(second_angular_radius) * (point - second_viewpoint).norm();
  if (!(first > 0.0) || !(second > 0.0)) return std::nullopt;
  return std::abs(std::log(first / second));
}

}  // namespace omnisim::pipelines::internal
