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

// The mirror's centre from the dark disc at its middle (the lens's own reflection and the
// mirror's blind centre, blind_radius: a mirror camera images nothing of the world there), for
// mirrors whose rim cannot be found (a rim against a dark sky, or against the dark housing it
// is mounted in):
//
//   1. the level between the disc and its surround: a quarter of the way from the darkest
//      percent to the median grey level of a window about `guess` (the believed principal
//      point) twice the disc's largest radius (the disc is the window's darkest and a small
//      part of it);
//   2. from the centroid of the dark region nearest the guess, along `fit.rays` radial lines,
//      the first sample above that level, then the sub-pixel crossing of the midway grey
//      level (as EstimateImageCircle's rim);
//   3. the same robust circle fit as the rim's (RANSAC, then least squares), in rows: x is
//      divided by x_scale = fx / fy first, so that a camera with non-square pixels images the
//      disc as a circle;
//   4. steps 2-3 again from the new centre (`fit.passes`).
// The result: circle.cx, cy the disc's centre (px), outer_radius its radius in rows. nullopt
// when no dark region lies in the window, when the circle is not smaller than max_radius_px,
// or when fewer than half the lines cross its edge.
struct CentreDiscOptions {
  double x_scale = 1.0;         // fx / fy
  double max_radius_px = 20.0;  // rows: the largest disc looked for
  CircleEstimationOptions fit{180, -1.0, 0.5, 200, 2, 12345};  // rays, (unused), inlier_px, RANSAC, passes, seed
};

std::optional<CircleEstimate> EstimateCentreDisc(const cv::Mat& bgr, const cv::Point2d& guess,
                                                 const CentreDiscOptions& options = {});

}  // namespace omnisim::vision
