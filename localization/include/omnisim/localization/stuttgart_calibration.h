// The perspective camera's pan and tilt from the omni camera (paper Sec. III.B): "using both
// camera systems it is possible to calibrate the pan and tilt of the perspective camera while the
// ball is near the robot, not moving and lying on the ground". The omni camera's ground estimate
// (EstimateOmni) is reliable there; the perspective mount is corrected so that its centre ray
// points at it.
//
// The corrected mount is robot_T_sensor' = Rz(pan) * robot_T_sensor * Rx(tilt), the camera
// turned in place about the robot's z axis (pan) and its own x axis (tilt, sensor x right), its
// position kept. Pan and tilt minimise, by Gauss-Newton, the squared angles between the rotated
// sensor rays and the directions from the camera to the omni positions. One sample fixes both;
// several positions average the noise (docs/stuttgart_method.md).
//
// Beyond the paper, PerspectiveRecalibrator watches for a knock during a run: fed pairs while the
// ball lies still on the floor (the caller decides, e.g. from the tracker's speed and height), it
// reports a knock when the bearing disagreement stays above knock_threshold_deg for
// knock_samples pairs in a row and re-estimates pan and tilt from those pairs; every later pair
// that agrees within the threshold refines the estimate from all pairs since the knock, until
// there are `window` of them.
#pragma once

#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omnisim/core/param_error.h"

namespace omnisim::localization {

struct PanTiltSample {
  Eigen::Vector3d robot_p_ball = Eigen::Vector3d::Zero();        // m, the omni ground estimate
  Eigen::Vector3d sensor_direction = Eigen::Vector3d::UnitZ();   // the perspective centre ray,
                                                                 // sensor frame (unit)
};

// A sample from the omni ground estimate and the perspective BallRay (robot frame) that was made
// with the mount robot_T_sensor: the ray turned back into the sensor frame.
PanTiltSample MakePanTiltSample(const Eigen::Vector3d& robot_p_ball, const Eigen::Vector3d& robot_direction,
                                const Eigen::Isometry3d& robot_T_sensor);

struct PanTiltOptions {
  bool estimate_tilt = true;  // false: pan only
  int iterations = 10;
  double max_correction_deg = 20.0;  // larger solutions are refused (a wrong pairing)

  std::optional<core::ParamError> Validate() const;
};

struct PanTiltCalibration {
  Eigen::Isometry3d robot_T_sensor = Eigen::Isometry3d::Identity();  // corrected mount
  double pan = 0.0;    // rad, about the robot's z axis
  double tilt = 0.0;   // rad, about the sensor's x axis
  double rms_residual = 0.0;  // rad, the angles left after the correction
  double rms_before = 0.0;    // rad, the angles with the mount given
  int samples = 0;
};

// nullopt for no samples, a sample behind or at the camera, or a solution beyond
// max_correction_deg.
std::optional<PanTiltCalibration> CalibratePanTilt(const Eigen::Isometry3d& robot_T_sensor,
                                                   const std::vector<PanTiltSample>& samples,
                                                   const PanTiltOptions& options = {});

// The angle (rad) between the mount's ray for a sample and the direction to its omni position,
// and the bearing (azimuth about the robot's z) part of it, signed (omni minus perspective).
struct RayDisagreement {
  double angle = 0.0;
  double bearing = 0.0;
};
std::optional<RayDisagreement> Disagreement(const Eigen::Isometry3d& robot_T_sensor,
                                            const PanTiltSample& sample);

struct RecalibratorOptions {
  double knock_threshold_deg = 0.5;  // bearing disagreement that counts towards a knock
  int knock_samples = 10;            // that many in a row make a knock
  int window = 60;                   // pairs used for the re-estimate, at most
  PanTiltOptions pan_tilt;

  std::optional<core::ParamError> Validate() const;
};

struct RecalibrationStep {
  bool knock = false;     // this pair completed a knock detection
  bool changed = false;   // the mount was re-estimated now
  double bearing_error = 0.0;  // rad, this pair's bearing disagreement with the mount before it
};

class PerspectiveRecalibrator {
 public:
  // Throws std::invalid_argument for invalid options.
  PerspectiveRecalibrator(const Eigen::Isometry3d& robot_T_sensor, RecalibratorOptions options = {});

  // One pair while the ball lies still on the floor. A sample that gives no disagreement (behind
  // the camera) is ignored (bearing_error 0, nothing changes).
  RecalibrationStep Add(const PanTiltSample& sample);

  const Eigen::Isometry3d& robot_T_sensor() const { return robot_T_sensor_; }
  int recalibrations() const { return recalibrations_; }
  std::optional<PanTiltCalibration> last() const { return last_; }

 private:
  bool Recalibrate(const std::vector<PanTiltSample>& samples);

  RecalibratorOptions options_;
  Eigen::Isometry3d robot_T_sensor_;
  Eigen::Isometry3d base_;                 // the mount before the last knock
  std::deque<PanTiltSample> run_;          // consecutive pairs above the threshold
  std::deque<PanTiltSample> since_knock_;  // the pairs since the last knock, at most `window`
  int recalibrations_ = 0;
  std::optional<PanTiltCalibration> last_;
};

}  // namespace omnisim::localization
