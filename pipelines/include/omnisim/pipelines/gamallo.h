// Gamallo, Quintia, Regueiro and Mucientes (seed 003) as runner stages (docs/gamallo_method.md
// has the method, docs/results/gamallo.md the measured results):
//
//   perception:   {type: gamallo_lights, threshold: 128, max_zenith_deg: 70}
//   localization: {type: gamallo_global}
//   localization: {type: gamallo_mcl}
//
// perception "gamallo_lights": vision::CeilingLightDetector on every frame of the robot's
// upward fisheye (its only camera, or the one `camera:` names). Its PerceptionOutput carries a
// GamalloLights in `observations` and one Detection "light" per kept light (pixel, unit ray).
//   Keys (all optional): camera, threshold, min_area, max_area, max_zenith_deg
//   (vision/ceiling_lights.h). Metrics: gamallo.vision.frames, gamallo.vision.lights.mean,
//   gamallo.vision.time_ms.mean.
//
// localization "gamallo_global": the paper's search (localization::GamalloSearch) from scratch
// on every image, scored as gamallo.global; the controller gets the latest result carried from
// its frame's stamp to the tick by the odometry since (invalid, the robot holds still, until
// the first result).
// localization "gamallo_mcl": the same search on every image (scored as gamallo.global too) and
// the Monte Carlo filter (localization::GamalloMcl) that it initialises and resets, scored as
// gamallo.mcl; the controller gets the filter's estimate.
//   The beacon map is the world's lights (BeaconMapFromWorld, world_maps.h), the free space
//   GamalloFreeSpace(world, clearance).
//   Keys: camera, clearance (m the free space keeps from
//   the world's obstacles, 0.35), max_zenith_deg (Map(P)'s horizon limit: the detector's plus a
//   margin, 72), threshold_px (THRESHOLD, 20), the search's grid_step, grid_heading_step_deg,
//   particles, iterations, position_noise, heading_noise_deg, and beyond the paper
//   seed_detections (0), refine, refine_tilt (false), tilt_prior_deg (1); seed (1, the
//   resampling noise's); paper_baseline (false: also run the search exactly as published and
//   score it as gamallo.paper); gamallo_mcl also mcl_particles, sigma_px, outlier_share,
//   likelihood_exponent, reset_share (localization/gamallo_*.h). With refine on, the MCL's mode
//   is polished on each image like the search's best.
//   Metrics: gamallo.global.time_ms.mean (the search per image, wall clock),
//   gamallo.global.symmetric_share (share of images whose best particles form two groups),
//   gamallo.global.images, gamallo.global.evaluations.mean, gamallo.paper.time_ms.mean and
//   gamallo.paper.symmetric_share (with paper_baseline), gamallo.mcl.time_ms.mean (gamallo_mcl),
//   plus the scored ones of gamallo.global, gamallo.paper and gamallo.mcl
//   (NAME.position_error_m.{mean,p95,max}, NAME.heading_error_deg.{mean,p95,max}, NAME.count).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "omnisim/localization/gamallo_map.h"
#include "omnisim/runner/registry.h"
#include "omnisim/scene/world.h"

namespace omnisim::pipelines {

// What perception "gamallo_lights" hands its estimators (PerceptionOutput::observations).
struct GamalloLights {
  std::vector<Eigen::Vector2d> pixels;  // px: the kept lights' centroids, highest flux first
  int near_horizon = 0;                 // lights set apart by the horizon rule
};

void AddGamallo(runner::Registry* registry);

// The free space the localization stages search: the world's ground rectangle less
// `clearance`, minus the footprint of every colliding obstacle lower than 2 m grown by it.
localization::FreeSpace GamalloFreeSpace(const scene::World& world, double clearance);

// The metric names of the stages (for the registry and docs).
const std::vector<std::string>& GamalloPerceptionMetrics();
const std::vector<std::string>& GamalloGlobalMetrics();
const std::vector<std::string>& GamalloMclMetrics();

}  // namespace omnisim::pipelines
