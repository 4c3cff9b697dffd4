// Calibration without interaction: the image centre (x0, y0) and the rim radius r0 from an
// image alone. The paper's user clicks the centre and the radius (Sec. 3.1); here the mirror
// rim is the boundary between the bright mirror and the dark camera housing around it:
//
//   1. threshold the grey image (Otsu, or a given level): dark = outside the mirror;
//   2. a first centre and radius from the bright region's centroid and area;
//   3. along `rays` radial lines, the outermost dark-to-bright crossing, located to a fraction
//      of a pixel where the grey level passes midway between the local outside and inside
//      levels (so the antialiased rim is found at its 50 % coverage, whatever the scene's
//      brightness there); lines that leave the image first give no point (a rim the image
//      border cuts);
//   4. a robust circle fit: RANSAC over three-point circles, then least squares (algebraic,
//      then geometric) on the inliers, so dark objects at the rim (black robots) do not pull;
//   5. steps 3-4 again from the new centre.
// The inner radius (the dark blind zone round the centre, when there is one) comes from the
// same crossings walking outwards from the centre (their median).
#pragma once

#include <cstdint>
#include <optional>

#include <opencv2/core.hpp>

#include "omnisim/vision/panorama.h"

namespace omnisim::vision {

struct CircleEstimationOptions {
  int rays = 360;
  double dark_threshold = -1.0;  // grey level (0-255) below which is outside; < 0: Otsu
  double inlier_px = 1.0;        // RANSAC inlier distance
  int ransac_iterations = 300;
  int passes = 2;                // steps 3-4 repeated from the refined centre
  std::uint64_t seed = 12345;    // RANSAC's draws (core::Rng): fixed, so one image, one answer
};

struct CircleEstimate {
  ImageCircle circle;      // centre, rim (outer) radius and, if found, the inner radius
  int edge_points = 0;     // rim crossings found
  int inliers = 0;         // of those, on the fitted circle
  double rms_px = 0.0;     // RMS distance of the inliers from the circle
};

// nullopt when the image shows no dark surround to find a rim in.
std::optional<CircleEstimate> EstimateImageCircle(const cv::Mat& bgr,
                                                  const CircleEstimationOptions& options = {});

}  // namespace omnisim::vision
