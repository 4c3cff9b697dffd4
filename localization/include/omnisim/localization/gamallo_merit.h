// Gamallo et al.'s merit function (Sec. IV-A, eq. (5), Algorithm 2): how well the ceiling map
// projection Map(P) of a candidate pose explains the lights detected in the image.
//
//   M(P) = eps_P / N_P
//
// How we read Algorithm 2 (docs/gamallo_method.md): its double loop runs over the detected
// beacons j and, inside, over the projected beacons i, adding ||Proj(B_i) - Detected(B_j)|| when
// it is below THRESHOLD (a match, N_P += 1) and THRESHOLD otherwise. Taken literally every
// non-matching pair adds THRESHOLD, so a detection would be charged once per beacon it does not
// match, and eps_P would count the map's size as often as the image's. The paper's own example
// (Fig. 8: N(P) = 3, eps_P = r13 + r24 + r32 + THRESHOLD) charges each *detection* once: its
// distance to the beacon it matches, or THRESHOLD when none is near. So the inner loop finds
// each detection's nearest projected beacon:
//
//   for every detection j:  e_j = min_i ||Proj(B_i) - Detected(B_j)||   (px)
//                           e_j < THRESHOLD:  eps_P += e_j,  N_P += 1
//                           otherwise:        eps_P += THRESHOLD
//
// A projected beacon that no detection is near costs nothing (an occluded or switched-off
// light), and two detections may match the same beacon, as in the paper. With N_P = 0 the
// merit is undefined (nullopt): the pose explains nothing and ranks last. Lower is better: a
// pose that matches all D detections has M = their mean distance in pixels; every detection
// it misses adds THRESHOLD / N_P.
//
// Detections and Map(P) both leave out the horizon (Fig. 7's shaded region): vision drops
// lights beyond the zenith limit, and Map(P) keeps beacons up to the limit plus
// `map_zenith_margin` so that a light detected just inside the limit still finds its beacon.
//
// MeritEvaluator is the fast path, for thousands of poses per image: the beacons that can be
// seen at all from each 1 m cell of the free space are listed once (beacons higher above the
// lens are seen further away); per pose it projects those through CeilingProjector's table and
// runs the matching over float arrays the compiler vectorizes.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "omnisim/core/param_error.h"
#include "omnisim/localization/gamallo_map.h"

namespace omnisim::localization {

struct MeritOptions {
  double threshold_px = 20.0;  // THRESHOLD, px: the paper gives no value (docs/gamallo_method.md)

  // Nothing, or the broken rule (key "threshold_px").
  std::optional<core::ParamError> Validate() const;
};

struct MeritTerms {
  double eps = 0.0;  // px: eps_P
  int matched = 0;   // N_P
  int detections = 0;

  // M(P) = eps_P / N_P; nullopt when N_P = 0.
  std::optional<double> merit() const {
    if (matched == 0) return std::nullopt;
    return eps / matched;
  }
};

// Lower merit first; an undefined merit (no match) after every defined one.
bool MeritBetter(const std::optional<double>& a, const std::optional<double>& b);

// Algorithm 2 (as read above) on a Map(P) and the detected pixels: the reference.
MeritTerms EvaluateMerit(const std::vector<Vec2>& projected, const std::vector<Vec2>& detected,
                         const MeritOptions& options);

class MeritEvaluator {
 public:
  // `setup.max_zenith` is the map's limit: the detector's limit plus the margin. Throws
  // std::invalid_argument for an invalid map, setup, free space or options.
  MeritEvaluator(const BeaconMap& map, const CeilingCameraSetup& setup, const FreeSpace& area,
                 MeritOptions options);

  // The image's detections (px), used by every Evaluate until the next call.
  void SetDetections(const std::vector<Vec2>& detected);
  int detection_count() const { return count_; }
  Vec2 Detection(int j) const { return {detected_u_[j], detected_v_[j]}; }

  // M(P)'s terms for the robot pose.
  MeritTerms Evaluate(const Pose2& world_T_robot) const;
  // The same for poses that share a position and differ in heading (the grid's): one
  // visibility and table pass for all of them; out[k] for yaws[k].
  void EvaluateHeadings(const Vec2& world_p_robot, const double* yaws, int count,
                        MeritTerms* out) const;
  // The same with the headings given by their cosines and sines (the grid's, computed once).
  void EvaluateHeadings(const Vec2& world_p_robot, const double* cos_yaw, const double* sin_yaw,
                        int count, MeritTerms* out) const;
  // Each detection's distance (px) to its nearest projected beacon, capped at `cap_px`
  // (`out` gets detection_count() values); returns how many beacons were projected.
  int NearestDistances(const Pose2& world_T_robot, double cap_px, double* out) const;
  // The matched pairs (detection index, beacon index) of Algorithm 2 for a pose.
  std::vector<std::pair<int, int>> Matches(const Pose2& world_T_robot) const;

  const CeilingProjector& projector() const { return projector_; }
  const BeaconMap& map() const { return map_; }
  const MeritOptions& options() const { return options_; }

 private:
  // Map(P) in two steps: the visible beacons' world offsets and radial scales for a lens
  // position (the same for every heading; returns their count), then their pixels for a sensor
  // heading; then each detection's nearest squared distance (best_) and Algorithm 2's terms.
  int PrepareLens(double sx, double sy, int* beacon_index) const;
  void ProjectPrepared(int n, double cos_yaw, double sin_yaw) const;
  void NearestPrepared(int n, float cap2) const;
  MeritTerms TermsFromNearest() const;
  const std::vector<int>& CellBeacons(double x, double y) const;

  BeaconMap map_;
  CeilingProjector projector_;
  MeritOptions options_;
  // Beacons as float arrays (world x, y, 1 / dz, 1 / dz^2), dz above the lens.
  std::vector<float> bx_, by_, inv_dz_, inv_dz2_;
  std::vector<int> map_index_;    // array index -> index into map_.beacons
  std::vector<int> all_beacons_;  // every array index, for poses outside the cells' grid
  Vec2 cell_origin_ = Vec2::Zero();
  double cell_size_ = 1.0;
  int cells_x_ = 0, cells_y_ = 0;
  std::vector<std::vector<int>> cells_;
  int count_ = 0;
  std::vector<float> detected_u_, detected_v_;  // padded to a multiple of 8
  mutable std::vector<float> pu_, pv_, dx_, dy_, ku_, kv_, best_;  // scratch
};

}  // namespace omnisim::localization
