// The vertical stereo rig's calibration in the loop, from the frames the software gets
// (issue 14: the software has only the camera files, its belief; the physical cameras differ).
// Two things the radial epipolar match (MatchRadial) cannot tolerate are measured, and a third
// that eq. (1) cannot (docs/vstereo_method.md, "Calibration in the loop"):
//
// - Each camera's image centre, the principal point: from the dark disc at the mirror's middle
//   (the lens's own reflection and the blind centre, EstimateCentreDisc), in each of a camera's
//   first `centre_frames` frames; the median of the centres found so far replaces the camera
//   file's principal point. A 1 px centre error turns the azimuth of a ball r px from the
//   centre by 1 / r rad: 2 degrees at 30 px, twice the match's tolerance.
// - The upper camera's azimuths against the lower one's: the two cameras see the same four
//   posts on one vertical axis, so a post's azimuth is the same in both (within the mounts'
//   millimetres at metres: hundredths of a degree). Upper minus lower is fitted over the posts
//   both see as d(az) = offset + c cos(az) + s sin(az): the offset is the mounts' relative
//   yaw; c and s what the centre and a misaligned mirror leave after the disc (a misaligned
//   mirror turns azimuths by about a degree times the cosine of the azimuth against its
//   direction, nearly the same at every image radius: tests/vision/vstereo_calibration_test.cpp).
//   In each of the first `azimuth_pairs` frame pairs; the median of each term over them turns
//   the upper camera's detections onto the lower camera's azimuths before the match.
//
// - Each camera's elevations, from the posts' tops (issue 14, `elevation_pairs`): what the two
//   above leave goes straight into eq. (1) (dL = L^2 / B del: a degree at L = 1.8 m is 190 mm).
//   Once the rig's pose is known from the posts' bearings, each post's top (known height, known
//   place in the survey) has an expected elevation in each camera; its measured one is the
//   sub-pixel half-level crossing of the post's colour against the wall behind it along its
//   radial line (MeasurePostTop). Measured minus expected over the posts is fitted per camera
//   as e0 + c cos(az) + s sin(az) (a tilted mirror or mount, a vertical shift of the mirror: the
//   same form as the azimuths'), each term the median over the first `elevation_pairs` frame
//   pairs, and every ball's and obstacle's ray is moved down by it before eq. (1).
//
// All are deterministic (a fixed RANSAC seed, medians of what was seen in order).
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "omnisim/core/param_error.h"
#include "omnisim/optics/camera.h"
#include "omnisim/vision/calibration.h"
#include "omnisim/vision/vstereo_detector.h"

namespace omnisim::vision {

struct VStereoCalibrationOptions {
  int centre_frames = 0;  // frames per camera measured for its centre (0: the camera file's)
  int azimuth_pairs = 0;  // frame pairs measured for the relative azimuth (0: none)
  // The disc's fit (EstimateCentreDisc); x_scale and max_radius_px come from the camera.
  CircleEstimationOptions disc{180, -1.0, 0.5, 200, 2, 12345};
  // A frame's centre counts when at least this share of its lines fit the disc.
  double min_inlier_share = 0.5;

  std::optional<core::ParamError> Validate() const;
};

// The hyperbolic camera with its principal point moved to `centre` (std::invalid_argument for
// another model).
optics::Camera WithPrincipalPoint(const optics::Camera& camera, const Eigen::Vector2d& centre);

// The image radius (rows) of the mirror's blind centre as `camera` images it: its mirror point
// at blind_radius seen from the pinhole (std::invalid_argument for a camera that is not
// hyperbolic or has no blind centre).
double BlindDiscRadiusPx(const optics::Camera& camera);

// One frame's mirror centre: EstimateCentreDisc about the camera's principal point, with
// x_scale = fx / fy and the disc looked for up to 1.5 times its believed radius plus 2 px;
// nullopt when not found, or when its radius is not within 25 % of the believed one.
std::optional<Eigen::Vector2d> MeasureMirrorCentre(const cv::Mat& bgr, const optics::Camera& believed,
                                                   const VStereoCalibrationOptions& options = {});

// The centre of one camera: the median of its first frames' centres.
class MirrorCentreCalibration {
 public:
  MirrorCentreCalibration(const optics::Camera& believed, const VStereoCalibrationOptions& options);
  // Measures the frame while fewer than centre_frames were tried; true when the centre moved.
  bool Add(const cv::Mat& bgr);
  const optics::Camera& camera() const { return camera_; }  // the belief with the centre so far
  Eigen::Vector2d shift() const { return centre_ - believed_centre_; }  // px, from the file's
  int tried() const { return tried_; }
  int found() const { return static_cast<int>(xs_.size()); }

 private:
  optics::Camera believed_, camera_;
  VStereoCalibrationOptions options_;
  Eigen::Vector2d believed_centre_, centre_;
  std::vector<double> xs_, ys_;
  int tried_ = 0;
};

// The medians of three terms over the values added so far (the calibrations below).
class TermMedians {
 public:
  Eigen::Vector3d Add(const Eigen::Vector3d& terms);  // the medians with these included
  int count() const { return static_cast<int>(seen_[0].size()); }

 private:
  std::array<std::vector<double>, 3> seen_;
};

// The upper camera's azimuth minus the lower's, as a function of the (lower) azimuth, rad.
struct AzimuthDifference {
  double offset_rad = 0.0, cos_rad = 0.0, sin_rad = 0.0;
  double At(double azimuth) const { return offset_rad + cos_rad * std::cos(azimuth) + sin_rad * std::sin(azimuth); }
};

// Upper minus lower azimuth of the posts both cameras see (sensor frames, which the rig's
// belief holds parallel): with three or four posts the three terms by least squares, with two
// the offset alone (their circular mean); nullopt with fewer.
std::optional<AzimuthDifference> PostAzimuthDifference(const VStereoDetections& lower,
                                                       const VStereoDetections& upper);

// The upper camera's azimuths against the lower's: each term the median over the first pairs.
class RelativeAzimuthCalibration {
 public:
  explicit RelativeAzimuthCalibration(int pairs) : pairs_(pairs) {}
  // Measures the pair while fewer than `pairs` pairs gave a difference.
  void Add(const VStereoDetections& lower, const VStereoDetections& upper);
  const AzimuthDifference& difference() const { return difference_; }  // zero until a pair gave one
  int found() const { return terms_.count(); }

 private:
  int pairs_;
  TermMedians terms_;
  AzimuthDifference difference_;
};

// The upper camera's detections put onto the lower camera's azimuths: each ray turned about
// the common axis (sensor z) by -difference.At(its azimuth), its azimuth with it; the pixels
// stay where they were seen.
VStereoDetections AlignedToLower(VStereoDetections upper, const AzimuthDifference& difference);

// A camera's elevation error, measured minus true, as a function of the azimuth, rad.
struct ElevationError {
  double offset_rad = 0.0, cos_rad = 0.0, sin_rad = 0.0;
  double At(double azimuth) const { return offset_rad + cos_rad * std::cos(azimuth) + sin_rad * std::sin(azimuth); }
};

// The elevation (sensor frame, rad) of the top edge of `post` as `camera` images it: along three
// radial lines through the post's centre line (its azimuth and +-0.4 of its half-width), from 3
// elevation pitches below the blob's highest pixel to 3 above, the image sampled bilinearly in
// linear light every 0.1 pitch and each sample split between the post's colour (the mean 2 to 3
// pitches inside) and the background's (2 to 3 pitches outside); the edge is where the lines'
// mean share first falls through one half. nullopt when the post is not seen, a line leaves
// the image, the two colours differ by less than `min_contrast` (linear, Euclidean) or no
// crossing is found.
std::optional<double> MeasurePostTop(const cv::Mat& bgr, const optics::Camera& camera, const VStereoPost& post,
                                     double min_contrast = 0.05);

// One post's top as one camera measured it and as the rig's pose predicts it.
struct PostTopElevation {
  double azimuth_rad = 0.0;   // the post's azimuth in that camera's sensor frame
  double measured_rad = 0.0;  // MeasurePostTop
  double expected_rad = 0.0;  // atan2(height - camera height, horizontal distance - post radius)
};

// The elevation of a vertical cylinder's top edge as seen from a viewpoint at `camera_height`
// whose axis is `horizontal_distance` from the cylinder's: the near point of its rim,
// atan2(height - camera_height, distance - radius) (the highest of the rim's points when the
// viewpoint is below the top; the far point, distance + radius, when above it).
double ExpectedPostTop(double horizontal_distance, double height, double radius, double camera_height);

// measured - expected over the posts fitted as e0 + c cos(az) + s sin(az): the three terms by
// least squares with 3 or more posts, the offset alone (the mean) with 1 or 2; nullopt with none.
std::optional<ElevationError> FitElevationError(const std::vector<PostTopElevation>& tops);

// One camera's elevation error: each term the median over the first `pairs` frame pairs that gave one.
class ElevationCalibration {
 public:
  explicit ElevationCalibration(int pairs) : pairs_(pairs) {}
  // Fits the pair's tops while fewer than `pairs` pairs gave an error.
  void Add(const std::vector<PostTopElevation>& tops);
  const ElevationError& error() const { return error_; }  // zero until a pair gave one
  int found() const { return terms_.count(); }

 private:
  int pairs_;
  TermMedians terms_;
  ElevationError error_;
};

// The detections' blobs (balls and obstacles) with their elevation corrected: each ray turned
// about the horizontal axis across its azimuth by -error.At(its azimuth), azimuth kept; the
// posts and the pixels stay as they were seen.
VStereoDetections ElevationCorrected(VStereoDetections seen, const ElevationError& error);

}  // namespace omnisim::vision
