// Ceiling lights in an upward-looking fisheye image (Gamallo et al., seed 003, Sec. IV and
// Fig. 7): the beacons their localizer matches against the map (docs/gamallo_method.md).
//
// Behind an IR-pass filter the lights are the only bright things in the image, so detection is
//   1. grey levels (BGR images: cv::cvtColor to grey), cv::threshold at `threshold`;
//   2. cv::connectedComponentsWithStats (8-connectivity); components smaller than `min_area`
//      are noise, larger than `max_area` are not a lamp (a window band, a flooded image);
//   3. the sub-pixel centroid of each component, weighted by intensity above the threshold,
//      sum (I - threshold) (u, v) / sum (I - threshold), in the camera's pixel convention
//      (pixel centres at integers, docs/cameras.md);
//   4. the horizon rule of Fig. 7's shaded region: the centroid's ray (the camera model's
//      Unproject) makes the zenith angle with the optical axis; a light further than
//      `max_zenith_deg` from it is near the horizon and is set apart (`near_horizon`), as is a
//      centroid the model does not see through. For the fisheye, whose radius grows with the
//      angle, this is an image-radius rule: r > r(max_zenith) is rejected
//      (CeilingLightDetector::horizon_radius_px()).
// Nothing here knows the map: the same image gives the same lights wherever the robot is.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "omnisim/core/param_error.h"
#include "omnisim/optics/camera.h"

namespace omnisim::vision {

struct CeilingLightOptions {
  double threshold = 128.0;      // grey level in [0, 255): pixels strictly above it are light
  int min_area = 2;              // px: smaller components are noise
  int max_area = 4000;           // px: larger components are not one lamp
  double max_zenith_deg = 70.0;  // (0, 180): lights further from the optical axis are dropped

  // The first option out of range (its key and the rule), or nothing.
  std::optional<core::ParamError> Validate() const;
};

struct CeilingLight {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // px: intensity-weighted centroid (u, v)
  // Unit ray through `pixel`, sensor frame; absent when the model sees nothing there.
  std::optional<Eigen::Vector3d> sensor_direction;
  double zenith = 0.0;  // rad: angle between the ray and the optical axis (+z); 0 without a ray
  int area = 0;         // px
  double peak = 0.0;    // highest grey level of the component
  double flux = 0.0;    // sum of (grey - threshold) over the component
};

struct CeilingLightDetections {
  std::vector<CeilingLight> lights;        // kept, highest flux first
  std::vector<CeilingLight> near_horizon;  // beyond max_zenith_deg or without a ray
  int too_small = 0;                       // components below min_area
  int too_large = 0;                       // components above max_area
};

class CeilingLightDetector {
 public:
  // Throws std::invalid_argument when the options are not valid or the camera is null.
  CeilingLightDetector(std::shared_ptr<const optics::Camera> camera, CeilingLightOptions options);

  // `image`: CV_8UC1 grey or CV_8UC3 BGR, of the camera's size (std::invalid_argument
  // otherwise).
  CeilingLightDetections Detect(const cv::Mat& image) const;

  // The image radius (px from the image of the optical axis) of a ray at max_zenith_deg, along
  // +u, where the camera model has one (a fisheye: lights beyond it are near the horizon).
  std::optional<double> horizon_radius_px() const { return horizon_radius_px_; }
  const CeilingLightOptions& options() const { return options_; }

 private:
  std::shared_ptr<const optics::Camera> camera_;
  CeilingLightOptions options_;
  double cos_max_zenith_ = 0.0;
  std::optional<double> horizon_radius_px_;
};

}  // namespace omnisim::vision
