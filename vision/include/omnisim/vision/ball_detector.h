// The ball in one camera image, from pixels only (RFC Stuttgart, seed 001, Sec. III): a circle
// fitted to the outline of the ball-coloured blob, with sub-pixel accuracy, for any camera
// (the omni camera's circular image with its rim and blind centre, or a perspective camera).
//
// Detection, per image:
//   1. seeds: the colour classes (ColourLut) on a coarse grid of every `seed_step_px`-th pixel
//      of the valid image; 8-connected groups of ball-class grid points are candidates;
//   2. around each candidate, at full resolution in a window: the ball-class component(s),
//      their boundary pixels (ball pixels with a 4-neighbour of another class);
//   3. each boundary pixel gives a sub-pixel edge point on the line from a rough centre through
//      it: along that line (in linear light, `srgb`) every colour is split into the local ball
//      colour (inside), at any brightness (the sphere is shaded), and the local background
//      colour (outside), which gives the ball's share a in [0, 1] of each sample (an
//      anti-aliased edge pixel is a mix of the two); the edge lies where the integral of a
//      says (exact for a linear ramp, unbiased for a blurred edge), taken over
//      `edge_window_px` either side of a's steepest fall between the levels there, so that
//      the ball's highlight further in and a change of background further out (a far ball
//      just above the goal's floor edge) do not move it. Points whose profile touches an
//      invalid pixel (outside the image, outside the valid mask: the mirror's rim, its blind
//      centre) are never used: the ball is cut there;
//   4. a robust circle: the best-supported circle through triplets of edge points spread along
//      the outline (deterministic consensus), then an algebraic (Kasa) fit and a geometric
//      Gauss-Newton refinement on the inliers, repeated while points leave; with a camera model
//      this runs on the edge points' rays (BallImageGeometry::camera), else in the image. The
//      reported image circle is the least-squares circle through the kept points. Points on an
//      occlusion boundary (a robot in front) lie inside the true circle and drop out by
//      residual, so a partly occluded ball, or one cut by the border or the rim, is fitted
//      from its visible arc;
//   5. accepted when the fit has enough points (`min_boundary_points`), covers enough of the
//      circle (`min_arc_fraction`), fits (`max_rms_px`), has few points outside it (a square or
//      a line is no ball: `max_outside_share`) and has a radius in range; otherwise
//      the candidate is not seen (counted in BallDetections). Never NaN.
// Pixels follow the camera convention (optics/types.h): pixel (row i, column j) is centred at
// (u, v) = (j, i).
//
// Base point, the ball's ground contact as the paper uses it: a perspective camera's lowest
// point of the circle, centre + (0, r); the omni camera's point of the circle nearest the
// image centre (the image of the mirror axis, the nadir), centre + r * unit(image_centre -
// centre).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "omnisim/core/param_error.h"
#include "omnisim/optics/camera.h"
#include "omnisim/vision/colour.h"

namespace omnisim::vision {

struct BallDetectorOptions {
  int seed_step_px = 4;             // [1, 16]: coarse grid; balls of radius >= 0.75 step are seeded
  int min_pixels = 20;              // ball-class pixels of a blob (at full resolution)
  int min_thickness_px = 4;         // the blob's bounding box is at least this wide and tall
  double min_radius_px = 3.0;       // fitted radius range
  double max_radius_px = 200.0;
  int min_boundary_points = 10;     // edge points the final fit keeps
  double min_arc_fraction = 0.3;    // (0, 1]: share of the circle's boundary the kept points cover
  // Residuals are in pixels: of the image, or with a camera model of the plane the fit runs in
  // (scaled to the image's pixels there, the geometric mean of the pitches along u and v).
  double max_rms_px = 0.6;          // rms residual of the kept points
  double inlier_px = 0.6;           // |residual| under which an edge point supports a circle
  // (0, 1]: at most this share of the edge points may lie outside the circle (residual above
  // inlier_px): a ball's colour never reaches beyond its outline (an occluder's edge lies inside).
  double max_outside_share = 0.1;
  double profile_half_width_px = 2.5;  // [1, 8]: edge profile from -w to +w around the boundary
  // 0 or [0.5, 8]: the edge integral's half-window around the profile's steepest fall; 0: the
  // whole profile (the detector before 2026-12-23). 1.25: chosen on stuttgart_kick's far balls
  // (docs/results/stuttgart.md, "The far ball's size").
  double edge_window_px = 1.25;
  int max_edge_points = 120;        // >= min_boundary_points: a longer outline is subsampled evenly
  double min_contrast = 40.0;       // BGR distance (8-bit units) between ball and background
  // The image is sRGB-encoded and its edges mix ball and background in linear light, as the
  // renderer and a camera do (the profiles are decoded first); false: the 8-bit values mix
  // linearly (cv::circle's anti-aliasing).
  bool srgb = true;
  int max_candidates = 8;           // >= 1: the blobs examined, largest seed group first

  // The first option out of range (its key and the rule), or nothing.
  std::optional<core::ParamError> Validate() const;
};

struct BallCandidate {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // px (u, v): the fitted circle's centre
  double radius_px = 0.0;                            // px: its radius
  Eigen::Vector2d base = Eigen::Vector2d::Zero();    // px (u, v): the base point (see above)
  int boundary_points = 0;   // edge points the final fit used
  int dropped_points = 0;    // edge points rejected by residual (occlusion boundary, clutter)
  int cut_points = 0;        // boundary pixels not used: their profiles reach the border or the mask
  double arc_fraction = 0.0;  // [0, 1]: share of the circle covered by the used points
  double rms_px = 0.0;        // rms geometric residual of the used points (in the fit's plane)
  int pixel_count = 0;        // ball-class pixels of the blob
  bool cut = false;       // the circle reaches outside the valid image (border, rim, centre)
  bool occluded = false;  // points were dropped by residual: a part of the outline is hidden
  // With a central camera model (BallImageGeometry::camera): the cone of rays to the ball's
  // outline, fitted on the viewing sphere, where a sphere's outline is exactly a circle (its
  // image is not: off-axis a perspective camera stretches it into an ellipse, a mirror bends
  // it). The unit ray (sensor frame) to the ball's centre and the cone's half-angle: the ball
  // of radius R is at R / sin(angular_radius_rad) along the ray.
  std::optional<Eigen::Vector3d> centre_ray;
  double angular_radius_rad = 0.0;  // 0 without a camera
};

struct BallDetections {
  std::vector<BallCandidate> balls;  // seen, most ball-class pixels first (empty: not seen)
  // Candidates not seen, by the first rule they broke:
  int too_small = 0;       // fewer than min_pixels, thinner than min_thickness_px
  int too_few_points = 0;  // fewer than min_boundary_points edge points (before or after the fit)
  int short_arc = 0;       // kept points cover less than min_arc_fraction of the circle
  int bad_fit = 0;  // no consensus circle, rms above max_rms_px, radius out of range, too many
                    // points outside (max_outside_share)
};

// Where an image shows something and which point of the ball is its base.
struct BallImageGeometry {
  enum class Base { kLowestPoint, kTowardsImageCentre };

  cv::Mat valid;  // CV_8UC1, 0 where the image shows nothing; empty: every pixel is valid
  Base base = Base::kLowestPoint;
  Eigen::Vector2d image_centre = Eigen::Vector2d::Zero();  // px: for kTowardsImageCentre
  // The camera model, when known: with a central one (every model but the conical mirror) the
  // robust fit runs on the viewing sphere (in the plane tangent at the ball's direction, in
  // pixel units there), which is exact for a sphere's outline, and gives the centre ray.
  std::optional<optics::Camera> camera;

  // From a camera model: valid where Unproject gives a ray (a mirror camera: inside the rim,
  // outside the blind centre; no mask where every pixel has one); a perspective camera's base
  // is the lowest point, the mirror and fisheye cameras' the point towards the principal point
  // (the image of the axis); the camera is kept.
  static BallImageGeometry FromCamera(const optics::Camera& camera);
};

class BallDetector {
 public:
  // Throws std::invalid_argument when the options are not valid or the mask is not CV_8UC1.
  BallDetector(BallImageGeometry geometry, BallDetectorOptions options);

  // `bgr`: CV_8UC3, the mask's size when there is a mask (std::invalid_argument otherwise).
  BallDetections Detect(const cv::Mat& bgr, const ColourLut& colours) const;

  const BallImageGeometry& geometry() const { return geometry_; }
  const BallDetectorOptions& options() const { return options_; }

 private:
  BallImageGeometry geometry_;
  BallDetectorOptions options_;
  cv::Mat grid_valid_;  // CV_8UC1: the valid mask at the seed grid's points (empty: no mask)
};

}  // namespace omnisim::vision
