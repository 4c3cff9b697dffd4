// Gamallo et al.'s minimizing process (Sec. IV-B, Algorithm 3): global localization from one
// image, with no motion model, by a particle search over poses for the minimum of M(P)
// (gamallo_merit.h).
//
//   1. initialized sample: a grid every `grid_step` metres and `grid_heading_step_deg` degrees
//      over the free space (2 m and 10 degrees in the paper); every pose is evaluated and the
//      best `particles` (200) are kept;
//   2. resample, `iterations` times (6): from each of the best `best_share` (15 %) of the set,
//      `children_per_best` (5) new poses with uniform noise in [-position_noise,
//      position_noise] m on x and y and [-heading_noise_deg, heading_noise_deg] on the heading;
//      from each of the best `rest_share` (25 %) of the rest, one new pose; the new poses are
//      evaluated and the best `particles` of old and new are kept (Sec. IV-B: "only the top
//      positions of zeta according to M(P) are selected"). A new pose that leaves the free
//      space is drawn again (at most 20 times, else dropped): particles are positions in the
//      environment;
//   3. the estimate is the best particle (eq. (6)).
// With 200 particles an iteration evaluates 5 x 30 + 42 = 192 new poses.
//
// Symmetry (Fig. 9(j)): the best `group_share` of the final set are grouped, two particles
// joining one group when they lie within `group_link_m` and `group_link_deg` of each other
// (single linkage). The image is reported symmetric when a second group holds at least
// `second_group_min_share` of them: the particles split into two sets, the ceiling looks alike
// from both.
//
// Beyond the paper, `seed_detections` adds poses made from the image to the grid. Of the that
// many detections nearest the image centre, every pair (j, k) and every pair of beacons (a, b)
// above the lens gives at most one pose: the detections' rays, scaled to the beacons' heights
// above the lens, are the beacons' horizontal offsets o_j, o_k in the sensor frame; when
// |o_k - o_j| matches |B_b - B_a| (within 0.2 m plus what 1.5 degrees of ray error make of
// them), the heading turns o_k - o_j onto B_b - B_a and the lens sits at B_a - R o_j. These
// poses are exact where the grid is 2 m and 10 degrees coarse: a low ceiling (the mezzanine's
// type B lights, 1.4 m above the lens) moves its lights by some 100 px per metre, and the
// paper's grid rarely lands within THRESHOLD of them.
//
// Beyond the paper, `refine` polishes the best particle by Gauss-Newton on the pixel distances
// of its matched pairs (Algorithm 2's matches at that particle), through the full camera model.
// With `refine_tilt` it also estimates the camera support's roll and pitch (about the robot's
// base, with a Gaussian prior of tilt_prior_deg): a tilt shifts every light by about the same
// pixels, a move shifts the lights near the zenith most, so a dozen lights tell the two apart,
// and the swing of the irregular floor (Sec. VI) stops being read as a position error. The
// result is kept when it lowers the squared pixel error and stays in the free space.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "omnisim/core/param_error.h"
#include "omnisim/localization/gamallo_merit.h"

namespace omnisim::localization {

struct SearchOptions {
  double grid_step = 2.0;               // m
  double grid_heading_step_deg = 10.0;  // deg, divides 360
  int particles = 200;
  int iterations = 6;
  double best_share = 0.15;
  int children_per_best = 5;
  double rest_share = 0.25;
  double position_noise = 0.5;     // m, half-width of the uniform noise
  double heading_noise_deg = 5.0;  // deg, half-width
  double group_share = 0.15;
  double group_link_m = 1.0;
  double group_link_deg = 20.0;
  double second_group_min_share = 0.2;
  int seed_detections = 0;  // beyond the paper; 0: the paper's grid alone
  bool refine = false;      // beyond the paper
  int refine_iterations = 10;
  bool refine_tilt = false;     // beyond the paper, with refine
  double tilt_prior_deg = 1.0;  // deg, standard deviation of the tilt's prior

  // Nothing, or the first broken rule, keyed by the field ("grid_heading_step_deg").
  std::optional<core::ParamError> Validate() const;
};

struct ScoredPose {
  Pose2 world_T_robot;
  MeritTerms terms;
  std::optional<double> merit() const { return terms.merit(); }
};

struct PoseGroup {
  Pose2 best;          // the group's best particle
  std::optional<double> merit;
  int size = 0;        // particles of the grouped top share in it
};

struct SearchResult {
  ScoredPose best;            // the estimate (eq. (6)), refined when `refine` is on
  ScoredPose best_unrefined;  // the search's best particle
  Vec2 tilt = Vec2::Zero();   // rad: roll, pitch that refine_tilt estimated (0 otherwise)
  int evaluations = 0;        // poses evaluated, grid included
  int grid_poses = 0;
  int seed_poses = 0;         // from seed_detections
  std::vector<ScoredPose> initial;    // the set kept after the grid, best first
  std::vector<ScoredPose> particles;  // the final set, best first
  std::vector<PoseGroup> groups;      // of the final set's top share, largest first
  bool symmetric = false;
  // Defined when some pose matched at least one detection.
  bool found() const { return best.terms.matched > 0; }
};

class GamalloSearch {
 public:
  // Throws std::invalid_argument for invalid options or free space (or what MeritEvaluator
  // rejects).
  GamalloSearch(const BeaconMap& map, const CeilingCameraSetup& setup, const FreeSpace& area,
                MeritOptions merit, SearchOptions options);

  // One image's detections (px) -> the pose. `seed` drives the resampling noise (the runner
  // passes the scenario seed and the frame's index): the same seed, the same result.
  SearchResult Search(const std::vector<Vec2>& detected, std::uint64_t seed);

  const std::vector<Pose2>& grid() const { return grid_; }
  // The refinement (refine, refine_tilt) of any pose against the last Search's detections: for
  // a filter's estimate. The pose itself when refine is off or nothing improves.
  ScoredPose Polish(const Pose2& world_T_robot) const;
  // The poses seed_detections makes from these detections (px).
  std::vector<Pose2> SeedPoses(const std::vector<Vec2>& detected) const;
  const MeritEvaluator& evaluator() const { return evaluator_; }
  const FreeSpace& area() const { return area_; }
  const SearchOptions& options() const { return options_; }

 private:
  ScoredPose Refine(const ScoredPose& start, Vec2* tilt) const;

  MeritEvaluator evaluator_;
  FreeSpace area_;
  SearchOptions options_;
  std::vector<Pose2> grid_;
  std::vector<Vec2> grid_positions_;
  std::vector<double> grid_headings_;  // rad
  std::vector<double> grid_cos_, grid_sin_;
};

// Groups poses (best first) as the symmetry report does: single linkage within link_m and
// link_rad. Returns each pose's group, numbered by first appearance.
std::vector<int> GroupPoses(const std::vector<Pose2>& poses, double link_m, double link_rad);

}  // namespace omnisim::localization
