// Beyond the paper: an extended Kalman filter over the pose (x, y, yaw) that fuses the
// odometry with every landmark measurement over time.
//
//   predict  the odometry's motion since the last frame, with noise that grows with the
//            distance and the rotation driven, plus a little per second (slip, pushes);
//   update   every measurement of the frame (measurement.h: goal post edges, corner posts,
//            ranges), each gated first: an innovation beyond `gate_sigma` standard
//            deviations of its prediction is rejected, so a single bad blob moves nothing;
//            the accepted ones update the pose together, by an iterated EKF step;
//   recover  the frame's case estimate (frame_localizer.h) initialises the filter, and
//            re-initialises it when the filter has rejected most of what it saw for
//            `reset_after_frames` frames in a row while those frames' case estimates agree
//            with each other (a kidnapped robot, a wrong start).
// Without landmarks the filter is dead reckoning whose covariance grows: Case IV degrades
// gracefully and says by how much.
#pragma once

#include <deque>
#include <optional>

#include "omnisim/core/param_error.h"
#include "omnisim/localization/cases.h"
#include "omnisim/localization/frame_localizer.h"
#include "omnisim/localization/measurement.h"
#include "omnisim/localization/observation.h"

namespace omnisim::localization {

// Frame-localizer options with the least-squares refinement on.
inline FrameLocalizerOptions RefiningFrameOptions() {
  FrameLocalizerOptions options;
  options.refine = true;
  return options;
}

struct PoseFilterOptions {
  // Odometry noise per frame (variances grow linearly with distance d and rotation |dtheta|).
  double translation_variance_per_metre = 4e-3;   // m^2 / m (about 6 cm after 1 m)
  double rotation_variance_per_radian = 2e-3;     // rad^2 / rad
  double rotation_variance_per_metre = 1e-3;      // rad^2 / m
  double position_variance_per_second = 1e-4;     // m^2 / s: unmodelled slip and pushes
  double yaw_variance_per_second = 1e-5;          // rad^2 / s
  double gate_sigma = 3.5;          // innovations beyond this many sigma are rejected
  int reset_after_frames = 3;       // consecutive disagreeing frames before a re-initialisation
  double reset_agreement_m = 0.5;   // how close those frames' case estimates must agree
  int iterations = 3;               // iterated-EKF steps per update
  // The case estimates that (re)initialise the filter: refined by least squares.
  FrameLocalizerOptions frame = RefiningFrameOptions();

  // Nothing when every option is in range; otherwise the first broken rule, keyed by the field
  // ("gate_sigma").
  std::optional<core::ParamError> Validate() const;
};

struct FilterEstimate {
  bool initialised = false;
  Pose2 world_T_robot;
  Mat3 covariance = Mat3::Identity();  // m^2, rad^2
  double time = 0.0;                   // s
  double time_since_update = 0.0;      // s since a landmark measurement was accepted
  LocalizationCase frame_case = LocalizationCase::kNone;  // the frame-by-frame case
  int accepted = 0;                    // measurements used this frame
  int rejected = 0;                    // measurements gated out this frame
  bool reinitialised = false;          // this frame (re)initialised the filter
};

class PoseFilter {
 public:
  // Throws std::invalid_argument when the map or the options are not valid.
  explicit PoseFilter(FieldMap map, PoseFilterOptions options = {});

  // Starts from a known pose (otherwise the first case estimate starts the filter).
  void Initialise(const Pose2& world_T_robot, const Mat3& covariance, double time);

  FilterEstimate Step(const Observations& observations, const OdometryReading& odometry);

  const FilterEstimate& estimate() const { return estimate_; }
  const PoseFilterOptions& options() const { return options_; }

 private:
  void Predict(const Pose2& motion, double dt);
  void Update(const Observations& observations);
  bool ShouldReinitialise(const std::optional<CaseEstimate>& fix);

  PoseFilterOptions options_;
  FrameLocalizer frame_;  // stateless use: Solve() and IdentifyPosts() only
  FilterEstimate estimate_;
  std::optional<OdometryReading> last_odometry_;
  double last_update_time_ = 0.0;
  // Case estimates of the recent disagreeing frames, carried along by the odometry.
  std::deque<Pose2> disagreeing_;
};

}  // namespace omnisim::localization
