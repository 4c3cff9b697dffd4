// The Kannala-Brandt fisheye model (2006) as OpenCV's fisheye module uses it
// (cv::fisheye::projectPoints, the "equidistant" model of Kalibr): a central camera.
//
// Frame: OpenCV's camera frame, x right, y down, z along the optical axis. For a point at angle
// theta from +z and azimuth phi = atan2(y, x):
//   theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
//   u = cx + fx theta_d cos(phi),  v = cy + fy theta_d sin(phi)
// (cv::fisheye's skew alpha is 0 here). cv::fisheye computes theta as atan(r) of the point
// divided by z, so it images z > 0 only; omnisim's model takes theta from the direction and is
// the same formula up to max_theta, which may exceed 90 degrees.
// Valid region: min_theta <= theta <= max_theta, inside the image. theta_d must increase
// strictly on [0, max_theta] (checked by Validate), so that Unproject's safeguarded Newton
// inversion is unique.
#pragma once

#include "omnisim/optics/types.h"

namespace omnisim::optics {

class KannalaBrandtCamera {
 public:
  struct Params {
    ImageSize image;
    Pinhole pinhole;  // fx, fy > 0, cx, cy; pixels
    double k1 = 0.0, k2 = 0.0, k3 = 0.0, k4 = 0.0;
    double min_theta = 0.0;  // radians from +z
    double max_theta = 0.0;  // radians from +z, < pi
  };

  static std::optional<ParamError> Validate(const Params& params);
  // Throws std::invalid_argument when Validate(params) fails.
  explicit KannalaBrandtCamera(const Params& params);

  std::optional<Vec2> Project(const Vec3& p_sensor) const;
  // Central model: the ray starts at the lens centre (0, 0, 0).
  std::optional<Ray> Unproject(const Vec2& px) const;

  double ThetaD(double theta) const;       // theta_d(theta), normalised image units
  double ThetaDSlope(double theta) const;  // d theta_d / d theta
  // theta with theta_d(theta) = theta_d, for 0 <= theta_d <= theta_d(max_theta).
  std::optional<double> Theta(double theta_d) const;

  const Params& params() const { return params_; }
  const ImageSize& image() const { return params_.image; }

 private:
  Params params_;
  double max_theta_d_ = 0.0;
};

}  // namespace omnisim::optics
