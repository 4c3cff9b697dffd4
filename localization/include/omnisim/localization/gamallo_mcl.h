// Beyond the paper: Monte Carlo localization on the ceiling lights, which Gamallo et al. list
// as future work (Sec. VI): the robot's odometry as the motion model, and a likelihood from the
// same matching as the merit function (docs/gamallo_method.md).
//
//   predict   every particle moves by the odometry's increment (robot frame) with Gaussian
//             noise: sigma_xy^2 = translation_variance_per_metre d + min_position_sigma^2,
//             sigma_yaw^2 = rotation_variance_per_radian |dyaw| + rotation_variance_per_metre d
//             + min_heading_sigma^2 (d the distance driven);
//   weight    for every detection j, e_j the distance (px) to its nearest projected beacon of
//             the particle's Map(P) (MeritEvaluator::NearestDistances), each detection a beacon
//             seen with Gaussian pixel noise or clutter spread over the image circle:
//               p(e_j) = (1 - outlier_share) N2(e_j; sigma_px) + outlier_share / A,
//             N2 the 2D isotropic normal density, A the image circle's area (px^2); the
//             particle's log weight adds likelihood_exponent sum_j log p(e_j) (an exponent
//             < 1 tempers the likelihood for errors common to all lights, the camera swing);
//             projected beacons that nobody detected cost nothing (occlusion, lights off);
//   resample  systematic resampling when the effective sample size falls below
//             resample_ess_share of the particles;
//   reset     (sensor resetting) `reset_share` of the particles, with the lowest weights, are
//             drawn around the paper's search result of the same image (its final particle
//             set, GamalloSearch), so that a wrong start or a kidnapped robot is recovered and
//             both groups of a symmetric view stay represented until the odometry tells them
//             apart.
// The first image initialises the particles from the search result (its final set, each
// particle the centre of `particles / set size` draws with `init_position_sigma` and
// `init_heading_sigma_deg`): the global part is the paper's, the tracking is the filter's.
//
// The estimate is the weighted mean (circular for the heading) of the particles within
// `estimate_radius_m` and `estimate_radius_deg` of the heaviest 1 m x 1 m x 30 degree bin's
// weighted mean: the mode, not a mean across two symmetric groups.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "omnisim/core/param_error.h"
#include "omnisim/localization/gamallo_merit.h"
#include "omnisim/localization/gamallo_search.h"

namespace omnisim::localization {

struct MclOptions {
  int particles = 1000;
  double sigma_px = 3.0;
  double outlier_share = 0.2;
  double likelihood_exponent = 0.5;
  double translation_variance_per_metre = 0.01;  // m^2 / m
  double rotation_variance_per_radian = 0.01;    // rad^2 / rad
  double rotation_variance_per_metre = 0.002;    // rad^2 / m
  double min_position_sigma = 0.02;              // m per prediction
  double min_heading_sigma_deg = 0.3;            // deg per prediction
  double resample_ess_share = 0.5;
  double reset_share = 0.05;
  double init_position_sigma = 0.3;     // m
  double init_heading_sigma_deg = 3.0;  // deg
  double estimate_radius_m = 1.0;
  double estimate_radius_deg = 30.0;

  // Nothing, or the first broken rule, keyed by the field ("outlier_share").
  std::optional<core::ParamError> Validate() const;
};

struct Particle {
  Pose2 world_T_robot;
  double log_weight = 0.0;
};

struct MclEstimate {
  bool initialised = false;
  Pose2 world_T_robot;
  double spread_m = 0.0;    // weighted RMS distance of the mode's particles from the estimate
  double mode_share = 0.0;  // weight in the mode, of the total
  int updates = 0;          // images used
  bool resampled = false;   // the last update resampled
};

class GamalloMcl {
 public:
  // Throws std::invalid_argument for invalid options (or what MeritEvaluator rejects).
  GamalloMcl(const BeaconMap& map, const CeilingCameraSetup& setup, const FreeSpace& area,
             MeritOptions merit, MclOptions options, std::uint64_t seed);

  // Moves every particle by the odometry increment `motion` (robot frame: Between of two
  // odom_T_robot readings). Does nothing before initialisation.
  void Predict(const Pose2& motion);
  // One image: its detections (px) and the paper's search result on them, which initialises
  // the filter on the first image and seeds the reset particles afterwards.
  MclEstimate Update(const std::vector<Vec2>& detected, const SearchResult& search);

  const MclEstimate& estimate() const { return estimate_; }
  const std::vector<Particle>& particles() const { return particles_; }
  const MclOptions& options() const { return options_; }
  // sum_j log p(e_j) of the detections for one pose (the measurement model, without the
  // exponent).
  double LogLikelihood(const std::vector<Vec2>& detected, const Pose2& world_T_robot);

 private:
  void InitialiseFrom(const SearchResult& search);
  Pose2 DrawAround(const Pose2& centre, double sigma_m, double sigma_rad);
  void Resample();
  void ComputeEstimate();
  double LogLikelihoodOfDetections(const Pose2& world_T_robot);  // those SetDetections holds

  MeritEvaluator evaluator_;
  FreeSpace area_;
  MclOptions options_;
  std::mt19937_64 rng_;
  std::vector<Particle> particles_;
  MclEstimate estimate_;
  double log_outlier_ = 0.0;   // log(outlier_share / A)
  double log_inlier_ = 0.0;    // log((1 - outlier_share) / (2 pi sigma^2))
  std::vector<double> scratch_;
};

}  // namespace omnisim::localization
