// Least-squares fits of the calibration toolboxes' models to any omnisim camera, for export
// where no exact conversion exists (the Pajdla-Bakstein lens to Kannala-Brandt or Scaramuzza,
// the non-central conical mirror to its best central approximation).
//
// The samples: a grid of pixels over the image (about 4000 of those that see something), and
// for each the source camera's ray. A central source gives its direction; a non-central one
// (the conical mirror) gives the points 0.5, 2 and 10 m along the ray, seen from the sensor
// origin, so that the residual says how far a central model is from the mirror at the
// distances a robot sees things. The fitted model images each sample's direction, turned into
// its frame (FitFrame), and the residual is that pixel's distance from the sample's pixel.
#pragma once

#include <string>

#include <Eigen/Core>

#include "omnisim/optics/camera.h"

namespace omnisim::optics {

// How a fit went: the residuals over its samples, in pixels.
struct FitReport {
  int samples = 0;
  double rms_px = 0.0;
  double max_px = 0.0;
  std::string method;  // one line: what was fitted and how
};

// The rotation (or, for a mirror image, reflection) taking the source camera's sensor frame to
// the target model's frame, chosen so that the target's axis is the one its image centre sees:
//   model "unified": mirrors (hyperbolic, conical) turn by pi about x, fy < 0 (a mirror image,
//     as UnifiedFromHyperbolic); the lens models keep their frame;
//   "kannala_brandt", "double_sphere" (fx, fy > 0): mirrors are reflected, z -> -z (the world
//     seen mirrored, as a toolbox's own calibration of a mirror camera describes it);
//   "scaramuzza": OCamCalib's frame, x down the rows, y along the columns, z backwards:
//     (x, y, z) -> (y, x, -z) for the lens models, (y, x, z) (a reflection) for mirrors.
Eigen::Matrix3d FitFrame(const Camera& source, const std::string& model);

struct FitResult {
  Camera camera;
  FitReport report;
};

// Fits `model` ("unified", "kannala_brandt" or "scaramuzza") to `source`. Throws
// std::runtime_error when no valid model results.
FitResult FitToolboxModel(const Camera& source, const std::string& model);

// The residuals of `target` against `source` over the same samples (an exact conversion's
// check).
FitReport MeasureFit(const Camera& source, const Camera& target, const Eigen::Matrix3d& target_R_source);

}  // namespace omnisim::optics
