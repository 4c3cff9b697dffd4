// Sun et al.'s calibration as the paper describes it (Sec. 2.2 and 3.1: "placing a ball at known
// distances in the field and reading the pixel value of the ball blob ... and using Lagrangian
// interpolation for other pixels"), from calibration frames: a marker standing on the floor at
// known distances (and azimuths) from the robot, one image each. The marker is the runner's
// orange box (docs/scenarios.md, "Calibration frames"), not the ball: its blob's bottom is its
// floor contact, read exactly as a goal's or a post's, where a rendered ball's shaded underside
// is not classified and puts its blob's bottom several pixels off its contact.
//
//   1. the image circle (centre x0, y0 and the rim) from the images alone (EstimateImageCircle
//      on every frame, the median of each value), where the paper's user clicks it;
//   2. the paper's panorama table (CylindricalProjection::FromCircle) over that circle, its rows
//      one pixel of radius each as the paper's r0 + j (j = 1..H), ending at the rim: the inner
//      radius is the rim less H (the dark edge the images show nearer the centre is the robot's
//      own body, at 19 px for sun2004_conical, which the panorama would otherwise squeeze in);
//   3. in each frame the marker's blob (the largest ball-coloured blob that fills its box, within
//      `max_azimuth_error_deg` of where the marker was put): the image radius of its bottom
//      (Sun2004Perception's bottom row + bottom_offset_rows), averaged over the azimuths of one
//      distance, so a centre error's first-order effect cancels;
//   4. the paper's table: the Lagrange polynomial through the nodes (radius -> distance), for
//      floor contacts (goals, posts);
//   5. a better table from the same nodes, for the refined variants: the believed camera
//      model's floor curve at the nominal mounting height with one unknown, the image's scale
//      (a focal-length error scales every radius), fitted in closed form; it extrapolates beyond
//      the nodes as the model does, where the Lagrange table stops. The ball's table (its
//      centre, both variants: the localization does not use it) is the model's at that scale;
//   6. the residual of each floor table at the held-out (`check`) distances.
// Nothing here reads the camera the images were rendered with: only the images, the known
// distances, the colour classes and (for step 5 alone) the believed model.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "omnisim/optics/camera.h"
#include "omnisim/vision/colour.h"
#include "omnisim/vision/panorama.h"
#include "omnisim/vision/perception.h"
#include "omnisim/vision/range_calibration.h"

namespace omnisim::vision {

struct CalibrationImage {
  cv::Mat image;             // CV_8UC3 BGR
  double distance_m = 0.0;   // the marker's floor contact (its near face) from the mirror axis
  double azimuth_rad = 0.0;  // the marker's direction in the robot frame
  bool check = false;        // held out from the fit, to judge it
};

struct Sun2004CalibrationOptions {
  double max_azimuth_error_deg = 15.0;  // the marker's blob must lie this close to where it was put
};

// A floor table's residual at the held-out distances.
struct CalibrationResidual {
  int checks = 0;         // held-out distances whose marker was found and read by the table
  int missing = 0;        // held-out distances whose marker was found but lies outside the table
  double mean_m = 0.0;
  double max_m = 0.0;
};

struct Sun2004Calibration {
  ImageCircle circle;          // estimated (median over the frames); inner = rim - H
  int circle_frames = 0;       // frames whose rim was found
  int frames = 0;              // calibration frames given
  int markers_found = 0;       // frames whose marker's blob was found
  std::vector<RangeSample> floor_nodes;   // fit distances, radii averaged over the azimuths
  std::vector<RangeSample> floor_checks;  // held-out distances
  std::optional<RangeCurve> paper_floor;    // Lagrange (the paper's); always set
  std::optional<RangeCurve> refined_floor;  // the believed model, radii scaled; always set
  std::optional<RangeCurve> ball;           // the ball's centre: the believed model, radii scaled
  double refined_scale = 1.0;  // the image scale the floor nodes fit (true focal / believed)
  CalibrationResidual paper_residual, refined_residual;
};

// Throws std::invalid_argument when the circle is found in no frame, when fewer than three
// fit distances show the marker, or when the nodes do not make a table (radii that do not
// increase with the distance).
Sun2004Calibration CalibrateSun2004(const std::vector<CalibrationImage>& images, const optics::Camera& believed,
                                    double sensor_height, double sensor_yaw, double ball_radius,
                                    const ColourThresholds& colours, const PerceptionOptions& perception,
                                    const Sun2004CalibrationOptions& options = {});

// The perception with the calibration's circle, the ball's table and the paper's (Lagrange) or
// the refined floor table.
Sun2004Perception PaperPerception(const Sun2004Calibration& c, cv::Size image, const ColourThresholds& colours,
                                  const PerceptionOptions& options);
Sun2004Perception RefinedPerception(const Sun2004Calibration& c, cv::Size image, const ColourThresholds& colours,
                                    const PerceptionOptions& options);

}  // namespace omnisim::vision
