// The unified model of Mei and Rives (2007), exactly as OpenCV's omnidir module uses it
// (cv::omnidir::projectPoints): a central camera; the model a catadioptric camera is usually
// calibrated with.
//
// Frame: OpenCV's camera frame, x right, y down, z along the optical axis. A point P is
// projected onto the unit sphere, Xs = P / |P|, then from (0, 0, -xi) onto the plane z = 1:
//   m = (Xs.x, Xs.y) / (Xs.z + xi)
// radial-tangential distortion (k1, k2, p1, p2; r2 = |m|^2):
//   xd = m.x (1 + k1 r2 + k2 r2^2) + 2 p1 m.x m.y + p2 (r2 + 2 m.x^2)
//   yd = m.y (1 + k1 r2 + k2 r2^2) + p1 (r2 + 2 m.y^2) + 2 p2 m.x m.y
// and the camera matrix K = [fx s cx; 0 fy cy]:  u = fx xd + s yd + cx,  v = fy yd + cy.
// fy < 0 is allowed: it describes a mirror image, which is what a catadioptric camera sees (the
// exact unified form of omnisim's hyperbolic mirror has fy' = -fy k, docs/cameras.md).
//
// Valid region: directions with min_theta <= theta <= max_theta from the +z axis, imaged inside
// the image. max_theta must stay below the model's own limit, acos(-xi) for xi <= 1 and
// acos(-1 / xi) for xi > 1, beyond which the projection is not one-to-one, and the distortion
// must stay one-to-one on the field (checked by Validate on a dense polar grid). Unproject
// removes the distortion by damped Newton iteration to 1e-15 and lifts m back to the sphere:
//   Xs = (xi + sqrt(1 + (1 - xi^2) r2)) / (r2 + 1) (m.x, m.y, 1) - (0, 0, xi).
#pragma once

#include "omnisim/optics/types.h"

namespace omnisim::optics {

class UnifiedCamera {
 public:
  struct Params {
    ImageSize image;
    Pinhole pinhole;         // fx > 0, fy != 0 (negative: a mirror image), cx, cy; pixels
    double skew = 0.0;       // s, K(0, 1), pixels
    double xi = 0.0;         // >= 0: 0 is a pinhole, 1 a parabolic mirror
    double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0;
    double min_theta = 0.0;  // radians from +z: nothing nearer the axis is imaged
    double max_theta = 0.0;  // radians from +z: the edge of the field
  };

  static std::optional<ParamError> Validate(const Params& params);
  // Throws std::invalid_argument when Validate(params) fails.
  explicit UnifiedCamera(const Params& params);

  std::optional<Vec2> Project(const Vec3& p_sensor) const;
  // Central model: the ray starts at the viewpoint (0, 0, 0).
  std::optional<Ray> Unproject(const Vec2& px) const;

  // The model's own largest theta (exclusive) for this xi.
  static double ThetaLimit(double xi);
  // The radial-tangential distortion of the normalised point m, and its Jacobian.
  Vec2 Distort(const Vec2& m) const;
  Eigen::Matrix2d DistortJacobian(const Vec2& m) const;

  const Params& params() const { return params_; }
  const ImageSize& image() const { return params_.image; }

 private:
  std::optional<Vec2> Undistort(const Vec2& xd) const;

  Params params_;
  double max_r_ = 0.0;  // |m| at max_theta
};

}  // namespace omnisim::optics
