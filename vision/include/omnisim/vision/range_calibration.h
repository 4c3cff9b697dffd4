// Distance calibration (Sun et al. Sec. 3.1, Fig. 6): image radius (px from the image centre)
// -> ground distance (m), learned from an object placed at known distances.
//
//   Lagrange       the paper's: the polynomial through every node (degree n - 1). Exact at
//                  the nodes; between them it swings (Runge), worst in the far range where
//                  a pixel is half a metre and the nodes' noise is amplified.
//   MonotoneCubic  a piecewise cubic through the nodes with Fritsch-Carlson slopes
//                  (PCHIP): exact at the nodes, never overshoots, increasing like the truth.
//   CameraModel    physically based: the camera model's own radius -> distance curve for
//                  points at a known height, with the one unknown, the mirror's height above
//                  the floor, fitted to the nodes by least squares. Not exact at noisy nodes,
//                  but smooth and right between and beyond them.
// docs/sun2004_method.md compares the three with numbers from the tests.
//
// Radii are measured along the image's +u from the principal point (the camera-model curve
// samples that line); for the paper's square pixels any direction is the same.
#pragma once

#include <optional>
#include <vector>

#include "omnisim/optics/camera.h"

namespace omnisim::vision {

struct RangeSample {
  double radius_px = 0.0;   // image radius of the object's reference point
  double distance_m = 0.0;  // its ground distance from the mirror axis
};

// The Lagrange polynomial through `nodes` (distinct radii) evaluated at `radius_px`.
double LagrangeInterpolate(const std::vector<RangeSample>& nodes, double radius_px);

class RangeCurve {
 public:
  enum class Method { kLagrange, kMonotoneCubic, kCameraModel };

  // Throw std::invalid_argument for fewer than 2 nodes (3 for Lagrange), repeated radii or
  // distances that do not increase with the radius.
  static RangeCurve Lagrange(std::vector<RangeSample> nodes);
  static RangeCurve MonotoneCubic(std::vector<RangeSample> nodes);
  // The model curve for points `point_height` m above the floor, with the sensor origin
  // (the cone's apex, the mirror's focus) at the fitted height; nodes as above (at least 1).
  static RangeCurve CameraModel(const optics::Camera& camera, double point_height,
                                std::vector<RangeSample> nodes);
  // The model curve at a known mounting height (no fitting).
  static RangeCurve CameraModelAt(const optics::Camera& camera, double sensor_height,
                                  double point_height);

  // The same curve for an image `scale` times as large (a focal length `scale` times as long):
  // Distance(scale r) of the result is Distance(r) of this one. Not for Lagrange curves.
  RangeCurve ScaledRadius(double scale) const;

  // The distance (m) at an image radius, nullopt outside the curve's valid radii: the nodes'
  // span widened by `extrapolation_px` (Lagrange, MonotoneCubic), or where the model's ray
  // reaches the point height (CameraModel).
  std::optional<double> Distance(double radius_px) const;
  // d distance / d radius (m per px) at a radius inside the valid span; 0 outside.
  double Slope(double radius_px) const;

  Method method() const { return method_; }
  // The calibration nodes the curve was made from (for CameraModel: those it was fitted to).
  const std::vector<RangeSample>& nodes() const {
    return method_ == Method::kCameraModel ? fit_nodes_ : nodes_;
  }
  double sensor_height() const { return sensor_height_; }  // CameraModel: fitted, m
  double min_radius() const { return min_radius_; }
  double max_radius() const { return max_radius_; }
  double extrapolation_px = 1.0;

 private:
  RangeCurve() = default;
  double Evaluate(double radius_px) const;  // inside the valid span

  Method method_ = Method::kMonotoneCubic;
  std::vector<RangeSample> nodes_;    // sorted by radius (for CameraModel: a dense table)
  std::vector<RangeSample> fit_nodes_;  // CameraModel: the calibration nodes
  std::vector<double> slopes_;        // MonotoneCubic (and the CameraModel table)
  double sensor_height_ = 0.0;
  double min_radius_ = 0.0, max_radius_ = 0.0;
};

// The model's ground distance of a point at `point_height` above the floor seen at image
// radius `radius_px` (along +u), the sensor origin `sensor_height` above the floor; nullopt
// when that pixel has no ray or its ray never reaches that height.
std::optional<double> ModelDistance(const optics::Camera& camera, double sensor_height,
                                    double point_height, double radius_px);
// The image radius (along +u) at which the model sees a point at ground distance `distance`
// and height `point_height`; nullopt when it is not imaged.
std::optional<double> ModelRadius(const optics::Camera& camera, double sensor_height,
                                  double point_height, double distance);

}  // namespace omnisim::vision
