// Shared inputs of the Gamallo et al. tests: the shipped fisheye and beacon table, the Domus
// hall's free space typed in from worlds/museum_domus.yaml, and synthetic detections (the
// beacons' true pixels with noise, drops and clutter, the horizon left out as vision does).
#pragma once

#include <memory>
#include <random>
#include <vector>

#include "omnisim/localization/gamallo_map.h"

namespace omnisim::localization::testing {

std::shared_ptr<const optics::Camera> GamalloFisheye();  // cameras/gamallo_fisheye.yaml
BeaconMap DomusBeacons();                               // Gamallo et al.'s Table I
// The hall x -9.0..30.5, y -13.5..6.0, less 0.3 m, minus the columns and exhibits grown by
// 0.3 m (the guide robot's radius).
FreeSpace DomusFreeSpace();
// A ceiling with a half-turn symmetry about (10, 0): ten beacons 8.5 to 9.5 m up, each with a
// twin at 2c - p. A robot at c + q, heading a, sees exactly what one at c - q, heading
// a + 180 degrees, sees.
BeaconMap HalfTurnSymmetricMap();
// The camera 1.8 m up, looking up, with the given map limit (degrees).
CeilingCameraSetup GamalloSetup(double max_zenith_deg = 72.0);

struct DetectionNoise {
  double sigma_px = 0.0;
  double drop_share = 0.0;   // each light is missed with this probability
  int clutter = 0;           // false detections, uniform over the image circle
  double max_zenith_deg = 70.0;  // the detector's horizon limit
  double roll_deg = 0.0;         // the camera support's swing about the robot's base
  double pitch_deg = 0.0;
};

// The pixels a detector would report for the pose, shuffled.
std::vector<Vec2> SyntheticDetections(const BeaconMap& map, const Pose2& world_T_robot,
                                      const DetectionNoise& noise, std::mt19937* rng);

}  // namespace omnisim::localization::testing
