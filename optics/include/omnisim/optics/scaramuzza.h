// Scaramuzza's omnidirectional model (2006), exactly as the OCamCalib toolbox's cam2world and
// world2cam use it: a central camera for catadioptric and fisheye cameras alike.
//
// Frame: OCamCalib's own. x along the image rows (down), y along the columns (right), z = x x y,
// pointing back out of the camera: the image centre sees -z. A pixel (u, v) = (column, row)
// is taken to the sensor plane by the inverse of the affine map
//   [row - xc; column - yc] = [c d; e 1] [x'; y']
// and seen along (x', y', f(rho)), rho = sqrt(x'^2 + y'^2), f(rho) = pol[0] + pol[1] rho + ...
// (pol[0] < 0; the "forward" polynomial, ocam_model.ss). The inverse polynomial
// rho = invpol[0] + invpol[1] t + ..., t = atan(z / sqrt(x^2 + y^2)), is OCamCalib's fitted
// approximation of the inverse, for world2cam; omnisim keeps it for export, but its Project
// inverts the forward polynomial exactly (safeguarded Newton to 1e-15 rad), so that Project and
// Unproject are each other's inverse.
// Valid region: directions at min_theta <= theta <= max_theta from the optical axis -z, imaged
// inside the image. theta(rho) = atan2(rho, -f(rho)) must increase strictly from the centre to
// max_theta, or to the image's farthest corner if that comes first (checked by Validate).
#pragma once

#include <vector>

#include "omnisim/optics/types.h"

namespace omnisim::optics {

class ScaramuzzaCamera {
 public:
  struct Params {
    ImageSize image;
    std::vector<double> pol;     // forward polynomial, lowest degree first; pol[0] < 0
    std::vector<double> invpol;  // inverse polynomial, lowest degree first (may be empty)
    double xc = 0.0;  // centre row, pixels (OCamCalib's order: row first)
    double yc = 0.0;  // centre column, pixels
    double c = 1.0, d = 0.0, e = 0.0;  // affine: [row; col] = [c d; e 1] [x'; y'] + centre
    double min_theta = 0.0;  // radians from the optical axis -z
    double max_theta = 0.0;  // radians from the optical axis -z
  };

  static std::optional<ParamError> Validate(const Params& params);
  // Throws std::invalid_argument when Validate(params) fails.
  explicit ScaramuzzaCamera(const Params& params);

  std::optional<Vec2> Project(const Vec3& p_sensor) const;
  // Central model: the ray starts at (0, 0, 0).
  std::optional<Ray> Unproject(const Vec2& px) const;

  double Forward(double rho) const;  // f(rho)
  // The angle from -z of the pixel at sensor-plane radius rho: atan2(rho, -f(rho)).
  double AngleAt(double rho) const;
  // rho with AngleAt(rho) = theta, for theta in the field.
  std::optional<double> RadiusAt(double theta) const;
  // OCamCalib's world2cam through the inverse polynomial, (u, v) = (column, row): the
  // approximation it ships, for comparing with Project. nullopt without invpol.
  std::optional<Vec2> ProjectWithInversePolynomial(const Vec3& p_sensor) const;

  const Params& params() const { return params_; }
  const ImageSize& image() const { return params_.image; }

 private:
  Params params_;
  double max_rho_ = 0.0;    // rho of the field's edge
  double max_angle_ = 0.0;  // AngleAt(max_rho_), <= max_theta
};

}  // namespace omnisim::optics
