// RFC Stuttgart (seed 001) as runner stages: an omnidirectional and a perspective camera in
// stereo for a flying ball (docs/stuttgart_method.md has the method, docs/results/stuttgart.md
// the measured results):
//
//   perception:   {type: stuttgart_ball, colours: colours/stuttgart.yaml}
//   localization: {type: stuttgart, use: tracker}
//   controller:   {type: stuttgart_keeper, goal: goal_blue}
//   controller:   {type: ball_intercept}
//
// perception "stuttgart_ball": vision::BallDetector on every frame of the robot's two cameras
// (`omni`, default "omni", a mirror camera; `front`, default "front", a perspective camera),
// from pixels only, with the colour classes of the `colours` thresholds file (learned by
// `omnisim learn-colours` from scenarios/stuttgart_training.yaml). Its PerceptionOutput
// carries the best vision::BallCandidate (or none) in `observations` and one Detection "ball" at the fitted
// circle's centre (its unit ray in `sensor_direction`).
//   Keys (all optional but `colours`): omni, front, seed_step_px, min_arc_fraction,
//   max_rms_px, min_boundary_points (vision/ball_detector.h), landmarks (false; true: also
//   Sun et al.'s goals and corner posts in every omni frame, vision::Sun2004Perception with the
//   same colours file, which must have the goal classes; for `pose: landmarks`).
//   Metrics: stuttgart.vision.frames.{omni,front}, stuttgart.vision.seen_share.{omni,front},
//   stuttgart.vision.time_ms.mean (detection per frame, wall clock),
//   stuttgart.vision.landmarks_ms.mean (the landmarks per omni frame).
//
// localization "stuttgart": the robot's pose by dead reckoning from the scenario's start pose
// (the paper's robot localizes itself by other means) or, with `pose: landmarks`, from the
// goals and posts in the omni image, and the ball from each camera frame's
// detection as a localization::BallRay at the frame's stamp (the nominal mounts; the front
// camera's as recalibrated, with `recalibrate`), five estimates side by side, each scored in
// 3D at its frame's stamp (runner: NAME.position_error_3d_m.*, NAME.abs_error.*,
// NAME.rel_error_pct.*):
//   PREFIX.omni           every omni frame: the ball assumed on the floor;
//   PREFIX.perspective    every front frame: range from the ball's size;
//   PREFIX.triangulation  every frame, paired with the other camera's latest frame (no older
//                         than pair_max_age): the closest point of the two rays;
//   PREFIX.combination    the same pairs: bearing from the omni camera, distance from the
//                         front camera's size range, height from the omni ray;
//   PREFIX.tracker        every frame: the ballistic filter (localization::BallTracker) that
//                         fuses both cameras at their own stamps.
// PREFIX is `name_prefix` (default "stuttgart"; "stuttgart.kick", "stuttgart.keeper" in those
// scenarios). The controller gets the `use` estimate (tracker by default; or omni,
// perspective, triangulation, combination, with the velocity from that method's last
// estimates over velocity_window seconds) in Estimate::world_p_ball / world_v_ball (and, for
// the tracker, the spin its model carries in world_omega_ball).
//   Keys: name_prefix, use, omni, front, pair_max_age (s, 0.05), velocity_window (s, 0.15),
//   pixel_sigma (px, 0.5), radius_sigma_px (px, 0.1: the detected radius, which weighs the
//   perspective size range in the tracker), recalibrate (false: beyond the paper, the online recalibration of
//   the front camera's pan and tilt from the omni camera while the ball lies still on the
//   floor, localization::PerspectiveRecalibrator), still_speed (m/s under which the tracked
//   ball counts as still, 0.1), pose (odometry: dead reckoning from the known start; landmarks:
//   localization::PoseFilter, Sun et al.'s EKF, on the goals and corner posts that the
//   perception's `landmarks: true` finds in the omni image, from the known start; each fix
//   scored as PREFIX.pose), goal_obstacles (true: the tracker's ball model bounces off the
//   world's goals, their posts, crossbars and walls as boxes from the field map).
//   Metrics: stuttgart.frames.{omni,front}, stuttgart.tracker.starts,
//   stuttgart.calibration.{recalibrations,pan_deg,tilt_deg,first_knock_s},
//   timing.localization_ms.mean, plus the scored ones above.
//
// controller "stuttgart_keeper": a goalkeeper on the line `line_offset` (m, 0.4) in front of
// the world's goal `goal`. While the estimated ball moves towards the goal it drives to where
// the predicted path (localization::PredictPlaneCrossing: drag, bounces) crosses its line;
// otherwise it stands between the ball and the goal's centre. Keys: goal, line_offset,
// gain (1/s, 6), reach (m beyond each post it may go, 0.2), min_approach_speed (m/s, 0.5).
//
// controller "ball_intercept": drives to where the estimated ball will land (PredictLanding),
// or, while it rolls, to `standoff` (m, 0.45) short of it; a ball lying still (slower than
// `still_speed`, 0.3 m/s) is waited for. Always facing it. Keys: standoff, still_speed,
// gain (1/s, 3), heading_gain (1/s, 4).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "omnisim/runner/registry.h"
#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"

namespace omnisim::pipelines {

void AddStuttgart(runner::Registry* registry);

// `omnisim stuttgart-calibrate` (the paper's Sec. III.B): the front camera's pan and tilt from
// the omni camera while the ball lies still on the ground near the robot. Runs `scenario` with
// robot `robot`'s localization replaced by a collector: every omni frame whose ball, and the
// front camera's latest ball (no older than 0.05 s), have not moved since their previous
// frames (2 cm, 0.3 degrees) gives a sample, the omni camera's ground position (EstimateOmni)
// against the front camera's centre ray; localization::CalibratePanTilt solves for the
// corrected mount. The robot's perception must be "stuttgart_ball". Throws
// config::InputError (file: the scenario) for a robot that is missing or lacks the rig, and
// std::runtime_error when no sample was collected or the solution was refused.
struct FrontCameraCalibration {
  std::string robot, camera;
  Eigen::Isometry3d nominal = Eigen::Isometry3d::Identity();     // robot_T_sensor, as mounted
  Eigen::Isometry3d calibrated = Eigen::Isometry3d::Identity();  // robot_T_sensor, corrected
  double pan_deg = 0.0, tilt_deg = 0.0;
  double rms_before_deg = 0.0, rms_after_deg = 0.0;  // the rays' disagreement with the omni's
  int samples = 0;
};
FrontCameraCalibration CalibrateFrontCamera(const runner::Scenario& scenario, const std::string& robot,
                                            const runner::RunOptions& options = {});

// The metric names of the stages (for the registry and docs). The localization's depend on
// its name prefix.
const std::vector<std::string>& StuttgartPerceptionMetrics();
std::vector<std::string> StuttgartLocalizationMetrics(const std::string& prefix);

}  // namespace omnisim::pipelines
