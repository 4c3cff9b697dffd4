// Omni-directional vertical stereo (seed 002) as runner stages: two coaxial hyperbolic cameras
// (docs/vstereo_method.md has the method, docs/results/vstereo.md the measured results):
//
//   perception:   {type: vstereo, colours: colours/vstereo.yaml, pillar_sectors: [[168, -168]]}
//   localization: {type: vstereo}
//   controller:   {type: vstereo_avoid, goal: [1.5, 0], clearance: 0.5}
//
// perception "vstereo": vision::VStereoDetector on every frame of the robot's `lower` and `upper`
// cameras (default names "lower", "upper"; hyperbolic cameras), from pixels only, with the colour
// classes of the `colours` file (learned from scenarios/vstereo_training.yaml). The lower
// camera's blocked sectors (the support pillar, Sec. 3) are keys, never read from the scene:
// `pillar_sectors: [[FROM_DEG, TO_DEG], ...]`, each counter-clockwise from FROM to TO in the
// lower camera's sensor frame (wrapping through 180 when FROM > TO), each in [-180, 180].
// Its PerceptionOutput carries the frame's vision::VStereoDetections (and which camera) in `observations` and a Detection per seen
// ball ("ball", its unit ray in `sensor_direction`) and per seen post (the post's class name).
//   Keys: colours (required), lower, upper, pillar_sectors ([]), sector_margin_deg (0.5),
//   ball_moments (true: vision::BallMomentOptions, the outline re-measured by colour share),
//   ball_model (true: vision::BallModelOptions, the small ball's cone fitted by the camera model
//   to its pixels' colour share, and far balls seeded below the class's saturation),
//   ball_model_blur_px (0.5, [0, 10]: the cameras' sensor blur sigma the model assumes),
//   centre_frames (0, [0, 1000]: the calibration in the loop, each camera's principal point the
//   median of its first N frames' mirror centres, vision::MirrorCentreCalibration).
//   Metrics: vstereo.vision.frames.{lower,upper}, vstereo.vision.balls_seen.{lower,upper}
//   (seen balls per frame, mean), vstereo.vision.posts_seen.{lower,upper} (mean),
//   vstereo.vision.time_ms.mean (detection per frame, wall clock); with centre_frames,
//   vstereo.calibration.centre_frames.{lower,upper} (frames whose centre was found) and
//   vstereo.calibration.centre_shift_px.{lower,upper}.{x,y} (the centre used minus the file's).
//
// localization "vstereo": pairs the lower and the upper frame of one stamp (both cameras at the
// same rate and phase; frames whose stamps differ by more than `pair_tolerance` are not
// paired), then per pair:
//   obstacles   vision::MatchRadial, then localization::TriangulateCoaxial (eq. (1)) on the
//               robot-frame rays (each camera's nominal mount; the rig's foci are the mounts'
//               heights; both mounts on one vertical axis, unrotated about x and y), refused
//               outside the common view of the two cameras' bands for a ball of the world's
//               radius; every accepted point scored as the 3D ball estimate vstereo.obstacle,
//               in the world frame through the pose `obstacle_pose` names (fused: the filter's;
//               odometry: dead reckoning from the known start, for a robot standing still).
//   pose        the four posts' bearings (the lower camera's, or the upper one's where the
//               lower one does not see a post; an inverse-variance mean where both do):
//     vstereo.paper  eq. (2), localization::SolvePaperEq2, when all four are seen and the fix
//                    is not singular (`sign_rule`: paper or predicted);
//     vstereo.lsq    localization::SolveBearingPose over every seen post (>= 3); where that fix
//                    is unobservable or its position sigma exceeds `lsq_max_sigma` (on and near
//                    the singular circle, the danger circle of resection: docs/vstereo_method.md)
//                    it is solved again with the filter's prediction as a PosePrior;
//     vstereo.fused  localization::BearingPoseFilter from the known start: the odometry's
//                    increment between frame pairs, then the bearings.
//   Also scored: vstereo.odometry (dead reckoning from the known start, the paper's Fig. 10
//   baseline) at every pair; vstereo.lsq.on_circle, .near_circle, .off_circle: the same fixes binned by the
//   filter's predicted distance from the singular circle (within `on_band`, within `near_band`,
//   beyond), so that the accuracy on and off the circle can be read apart.
//   The controller gets the fused pose carried by the odometry to now and, in world_p_ball,
//   the nearest obstacle of the latest pair (kept until a later pair sees one).
//   Keys: lower, upper, half_length (2.010), half_width (1.000) (the post rectangle, m),
//   pair_tolerance (s, 0.005), obstacle_pose (fused), sign_rule (paper), lsq_max_sigma (m,
//   0.1), on_band (m, 0.1), near_band (m, 0.45), bearing_sigma_floor (rad, 0.002: the bearings'
//   sigma is the detector's, at least this), max_conditioning (m/rad, 20: eq. (2)'s singular
//   threshold, localization::PaperEq2Options), filter_bearing_sigma (rad, 0.005: the filter's
//   bearing sigma), azimuth_pairs (0, [0, 1000]: the calibration in the loop, the upper
//   camera's azimuths put onto the lower's by the posts both see in the first N pairs,
//   vision::RelativeAzimuthCalibration; metrics vstereo.calibration.azimuth_pairs and
//   vstereo.calibration.relative_azimuth_deg, _cos_deg, _sin_deg), elevation_pairs (0,
//   [0, 1000]: each camera's elevation error from the posts' tops, surveyed post_height (m, 1.0)
//   and post_radius (m, 0.05), on the first N pairs' least-squares pose, taken off the balls'
//   and obstacles' rays, vision::ElevationCalibration; metrics
//   vstereo.calibration.elevation_pairs.{lower,upper}, elevation_deg, elevation_cos_deg,
//   elevation_sin_deg of each).
//   Metrics: vstereo.frame_pairs, vstereo.unpaired_frames, vstereo.matches,
//   vstereo.obstacles (accepted triangulations), vstereo.refused.<reason> (eq. (1)'s refusals,
//   localization::StereoRefusal), vstereo.paper.four_posts (pairs with all four posts),
//   vstereo.paper.singular_share (of those, the share eq. (2) reports singular),
//   vstereo.lsq.prior_share (of the lsq fixes, the share that needed the prior),
//   vstereo.fused.bearings_rejected, vstereo.nan_count (non-finite values produced, never
//   emitted; 0), vstereo.time_ms.mean (per frame pair, wall clock), plus the scored ones.
//
// controller "vstereo_avoid": drives the robot (holonomic, heading held) from its known start
// to `goal` on the estimate's pose; while the straight way to the goal passes closer than
// `clearance` (m, centre to centre) to the estimated obstacle, it heads along the tangent of
// that circle on the goal's side (away from the obstacle when inside it). Done within
// `tolerance` of the goal. Course: start, goal (the runner's control.* metrics).
//   Keys: goal (required, [x, y]), clearance (0.5), speed (m/s, 0.3), gain (1/s, 1.5),
//   tolerance (m, 0.02).
#pragma once

#include <string>
#include <vector>

#include "omnisim/runner/registry.h"

namespace omnisim::pipelines {

void AddVStereo(runner::Registry* registry);

// The metric names of the stages (for the registry and docs).
const std::vector<std::string>& VStereoPerceptionMetrics();
const std::vector<std::string>& VStereoLocalizationMetrics();

}  // namespace omnisim::pipelines
