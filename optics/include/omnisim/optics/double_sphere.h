// The double sphere model of Usenko, Demmel and Cremers (2018), as basalt and Kalibr ("ds")
// use it: a central camera for wide fisheye lenses, in closed form both ways.
//
// Frame: OpenCV's camera frame, x right, y down, z along the optical axis. For P = (x, y, z):
//   d1 = |P|,  d2 = sqrt(x^2 + y^2 + (xi d1 + z)^2)
//   u = fx x / (alpha d2 + (1 - alpha)(xi d1 + z)) + cx,  v likewise with fy, y, cy
// Unproject (mx = (u - cx) / fx, my = (v - cy) / fy, r2 = mx^2 + my^2):
//   mz = (1 - alpha^2 r2) / (alpha sqrt(1 - (2 alpha - 1) r2) + 1 - alpha)
//   P ~ (mz xi + sqrt(mz^2 + (1 - xi^2) r2)) / (mz^2 + r2) (mx, my, mz) - (0, 0, xi)
// Valid region: the paper's z > -w2 d1, w1 = alpha / (1 - alpha) for alpha <= 0.5, else
// (1 - alpha) / alpha, w2 = (w1 + xi) / sqrt(2 w1 xi + xi^2 + 1); that is theta < acos(-w2)
// from +z. omnisim also bounds the field by min_theta <= theta <= max_theta (max_theta below
// that limit) and the image.
#pragma once

#include "omnisim/optics/types.h"

namespace omnisim::optics {

class DoubleSphereCamera {
 public:
  struct Params {
    ImageSize image;
    Pinhole pinhole;  // fx, fy > 0, cx, cy; pixels
    double xi = 0.0;     // in (-1, 1]
    double alpha = 0.0;  // in [0, 1)
    double min_theta = 0.0;  // radians from +z
    double max_theta = 0.0;  // radians from +z
  };

  static std::optional<ParamError> Validate(const Params& params);
  // Throws std::invalid_argument when Validate(params) fails.
  explicit DoubleSphereCamera(const Params& params);

  std::optional<Vec2> Project(const Vec3& p_sensor) const;
  // Central model: the ray starts at (0, 0, 0).
  std::optional<Ray> Unproject(const Vec2& px) const;

  // The model's own largest theta (exclusive): acos(-w2).
  static double ThetaLimit(double xi, double alpha);

  const Params& params() const { return params_; }
  const ImageSize& image() const { return params_.image; }

 private:
  Params params_;
};

}  // namespace omnisim::optics
