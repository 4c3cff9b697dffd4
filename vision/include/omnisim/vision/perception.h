// The perception step of Sun et al.'s system, once per frame: omni image in, landmark
// observations out (localization/observation.h).
//
//   1. the cylindrical projection (panorama.h): 320x240 -> 360x104;
//   2. every panorama pixel classified through the colour lookup table (colour.h);
//   3. blobs of the goal colours, the ball and the robots, the seam mended (blobs.h);
//   4. goal-coloured blobs stacked at one azimuth (overlapping columns, similar widths), at
//      least two of alternating colours touching each other, are a corner post's bands; the
//      colour of its bottom band names its side (unknown when only two bands show and the
//      lower one's floor contact is hidden: it may be the middle band);
//   5. of the other goal-coloured blobs, those with eigen-area E >= min_goal_e are goal
//      candidates (posts' bands and noise have small E). Per colour, goal fragments split by a
//      robot standing in front are joined (their gap is mostly robot pixels), and the largest
//      candidate is the goal. An edge with robot pixels right beside it is marked occluded
//      (it is the robot's edge, not the post's);
//   6. the largest ball-coloured blob that fills its box like a ball (K >= ball_min_k);
//   7. robot-coloured blobs big enough are obstacles; one spanning half the panorama is the
//      robot's own body and is dropped.
// Bearings: a blob column's azimuth plus `sensor_yaw` (the camera's yaw on the robot; the
// mirror axis is taken to be the robot's vertical axis, as in the paper). Ranges: the image
// radius of a blob's bottom (the floor contact) through `floor_range`, the ball's centroid
// radius through `ball_range`, each with a standard deviation |d distance / d radius| x
// `radius_sigma_px`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "omnisim/core/param_error.h"
#include "omnisim/localization/observation.h"
#include "omnisim/vision/blobs.h"
#include "omnisim/vision/colour.h"
#include "omnisim/vision/panorama.h"
#include "omnisim/vision/range_calibration.h"

namespace omnisim::vision {

struct PerceptionOptions {
  BlobOptions blobs;             // merge_seam; the minimum areas are the per-class ones below
  double min_goal_e = 2.5;       // eigen-area threshold: goals >= 3.4 over the field (tests)
  int min_goal_area = 30;        // px
  int min_post_band_area = 2;    // px
  int min_ball_area = 3;         // px
  double ball_min_k = 0.4;       // a ball blob fills at least this share of its box
  int min_robot_area = 30;       // px
  double own_body_columns = 0.5;  // robot blobs wider than this share of the panorama: self
  double max_goal_gap_deg = 25.0;  // goal fragments at most this far apart may be joined
  double occluder_share = 0.3;   // robot pixels beside an edge that make it occluded
  double radius_sigma_px = 0.5;  // uncertainty of a blob's bottom radius
  // Where the floor contact lies below a blob's last row, in rows: the boundary pixel, half
  // landmark and half carpet, has a colour of neither class, so the last row of the blob is
  // on average half a row above the contact (measured on synthetic frames: ranges 1-9 % too
  // long without it).
  double bottom_offset_rows = 0.5;
  double sensor_yaw = 0.0;       // rad: the camera's yaw in the robot frame

  // The first option out of range (its key and the rule), or nothing.
  std::optional<core::ParamError> Validate() const;
};

// Everything a frame produced, for pictures and tests.
struct PerceptionDebug {
  cv::Mat panorama;                 // CV_8UC3, the cylindrical projection
  cv::Mat labels;                   // CV_8UC1, ColourClass per panorama pixel
  std::vector<Blob> goal_blobs;     // the blobs taken as goals (joined fragments: one)
  std::vector<Blob> post_bands;     // the bands of the posts found, bottom band first
  std::vector<Blob> ball_blobs;     // every ball-coloured blob, largest first
  std::vector<Blob> robot_blobs;    // obstacles kept
};

class Sun2004Perception {
 public:
  // Throws std::invalid_argument for invalid options.
  Sun2004Perception(CylindricalProjection projection, ColourLut colours, RangeCurve floor_range,
                    RangeCurve ball_range, PerceptionOptions options = {});

  // image: CV_8UC3 BGR, the projection's source size (throws std::invalid_argument if not).
  localization::Observations Process(const cv::Mat& image, double time,
                                     PerceptionDebug* debug = nullptr) const;

  // The observations of an already classified panorama (steps 3-7).
  localization::Observations FromLabels(const cv::Mat& labels, double time,
                                        PerceptionDebug* debug = nullptr) const;

  const CylindricalProjection& projection() const { return projection_; }
  const ColourLut& colours() const { return colours_; }
  const RangeCurve& floor_range() const { return floor_range_; }
  const RangeCurve& ball_range() const { return ball_range_; }
  const PerceptionOptions& options() const { return options_; }

 private:
  CylindricalProjection projection_;
  ColourLut colours_;
  RangeCurve floor_range_;
  RangeCurve ball_range_;
  PerceptionOptions options_;
};

// The paper's Fig. 5 comparison for one frame: the area ratio K of the yellow goal, the blue
// goal and the ball (index 0, 1, 2) in the panorama (the blobs the perception kept: debug's
// goal_blobs, and the ball blob when a ball was observed) and in the original circular image
// (the largest blob of the class inside the projection's ring, vision/blobs.h). Absent where
// the landmark was not found.
struct KComparison {
  std::optional<double> panorama[3];
  std::optional<double> original[3];
};
KComparison CompareK(const Sun2004Perception& perception, const cv::Mat& image,
                     const localization::Observations& observations, const PerceptionDebug& debug);

// The perception of a mirror camera mounted `sensor_height` above the floor on the robot's
// axis: the paper's table (FromCircle) over the camera's ring (CylindricalProjection::RingOf)
// at PaperPanoramaSize, the given colour classes, and camera-model range curves for floor
// contacts and for a ball of `ball_radius`.
Sun2004Perception MakeSun2004Perception(const optics::Camera& camera, double sensor_height,
                                        double ball_radius, const ColourThresholds& colours,
                                        PerceptionOptions options = {});

}  // namespace omnisim::vision
