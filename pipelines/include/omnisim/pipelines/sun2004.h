// Sun, Cao and Hong (2004) as runner stages (docs/sun2004_method.md has the method, docs/
// results/sun2004.md the measured results):
//
//   perception:   {type: sun2004, colours: colours/sun2004_conical.yaml}
//   localization: {type: sun2004, use: fused}
//
// perception "sun2004": vision::Sun2004Perception on every frame of the robot's mirror camera
// (its only camera, or the one `camera:` names): the paper's cylindrical projection at the
// paper's panorama size, the colour classes of the `colours` thresholds file, and range curves
// from the camera model at the camera's nominal mounting height (the floor for landmarks, the
// ball's centre height for the ball). Its PerceptionOutput carries the localization::
// Observations (goals, corner posts, the ball, obstacles) in `observations`, and one Detection
// per goal, post and ball at the pixel of its floor contact (the ball's centre).
//   Calibration (runner::Perception::Calibrate): when the camera has `calibration_frames:`
//   (docs/scenarios.md), vision::CalibrateSun2004 on them: the image circle from the images,
//   the paper's Lagrange table radius -> floor distance fitted on the marker's blob bottom at
//   the known distances, and for the refined variants the believed model at the image scale
//   those nodes fit. The paper's localizer then reads only the Lagrange table (over the found
//   circle), the refined ones and the filter the fitted model; the estimator gets both
//   readings of each frame (the ball's range is the fitted model's in both). Without
//   calibration frames both read the believed model over its ring. Metrics
//   sun2004.calibration.{frames,markers_found,nodes,range_max_m,circle.{cx_px,cy_px,outer_px,
//   inner_px},refined.scale} and per table (paper, refined) .checks, .checks_outside,
//   .residual_m.{mean,max}: the floor-range residual at the held-out `check_m` distances.
//   Keys (all optional but `colours`): camera, ball_radius (m; the world's ball),
//   min_goal_e, bottom_offset_rows, radius_sigma_px, merge_seam (vision/perception.h),
//   compare_original (false; an evaluation: the area ratio K of the goals and the ball in the
//   panorama and in the original image every frame, the paper's Fig. 5, not timed).
//   Metrics: timing.vision_ms.mean, sun2004.vision.frames; with compare_original
//   sun2004.k.{panorama,original}.{goal_yellow,goal_blue,ball}.{count,mean,cv} (cv: the
//   standard deviation over the frames divided by the mean).
//
// localization "sun2004": it takes the "sun2004" perception's two readings of a frame (the
// paper's tables for the paper's localizer, the refined ones for the rest), or a plain
// localization::Observations from another perception for all of them. Per frame result, with
// the odometry interpolated to the frame's
// stamp, four estimates side by side:
//   the paper's frame-by-frame localizer, its closed forms as printed (localization::
//     FrameLocalizer, Cases I-IV), scored as sun2004.paper.frame and, by the case that made
//     it, sun2004.paper.case_I .. sun2004.paper.case_IV;
//   the same four cases with every closed form refined by least squares over all the frame's
//     measurements (FrameLocalizerOptions::refine), scored as sun2004.frame and
//     sun2004.case_I .. sun2004.case_IV;
//   the EKF (localization::PoseFilter), scored as sun2004.fused;
//   the ball tracker (vision::BallTracker) on the `use` estimate, scored as sun2004.ball.
// The controller gets the `use` estimate carried from the frame's stamp to the tick by the
// odometry since; invalid (the robot holds still) until the first fix.
//   Keys: use (fused | frame | paper; fused), start (unknown | known: whether the filter
//   starts from the scenario's start pose; unknown, a global localization), forced_cases
//   (false; an evaluation: on every frame, Case II from each goal seen alone and Case III
//   from it with the frame's posts, the other goal dropped, solved by both localizers and
//   scored as sun2004.forced.case_II, sun2004.forced.case_III, sun2004.paper.forced.*; on a
//   field with the corner posts in view Case II hardly ever happens by itself).
//   Metrics: sun2004.case_share.{none,I,II,III,IV} and sun2004.paper.case_share.* (share of
//   frames in each case), sun2004.frames, timing.localization_ms.mean (all three
//   localizers and the ball tracker), plus the scored ones above (NAME.position_error_m.{mean,
//   p95,max}, NAME.heading_error_deg.{mean,p95,max}, NAME.count).
#pragma once

#include "omnisim/runner/registry.h"

namespace omnisim::pipelines {

void AddSun2004(runner::Registry* registry);

// The metric names of the two stages (for the registry and docs).
const std::vector<std::string>& Sun2004PerceptionMetrics();
const std::vector<std::string>& Sun2004LocalizationMetrics();

}  // namespace omnisim::pipelines
