// Measurement models: what a robot at a given pose would observe of the field map, for the
// least-squares refinement of a frame's pose and for the filter's updates.
//
// Every observation becomes scalar measurements with a standard deviation:
//   - bearing to a point: a goal's left or right post (an edge not marked occluded), a corner
//     post's axis;
//   - range to a corner post's surface: |post - robot| - radius;
//   - range to a goal's interior along a bearing: the camera sees the goal's coloured back
//     and side walls, not its mouth, so the range read at the blob's centroid is predicted by
//     casting that bearing's ray into the goal's three walls (docs/sun2004_method.md); the
//     ranges next to the blob's two edges likewise, each along its own column's bearing
//     (MeasurementOptions::use_goal_edge_ranges).
// Bearings are compared wrapped into (-pi, pi].
#pragma once

#include <string>
#include <vector>

#include "omnisim/core/math.h"
#include "omnisim/localization/field_map.h"
#include "omnisim/localization/observation.h"
#include "omnisim/localization/pose.h"

namespace omnisim::localization {

struct ScalarMeasurement {
  enum class Kind { kBearingToPoint, kRangeToPoint, kRangeIntoGoal };
  Kind kind = Kind::kBearingToPoint;
  Vec2 point;                   // world, m: kBearingToPoint, kRangeToPoint
  double surface_offset = 0.0;  // m subtracted from a point range (a post's radius)
  const FieldGoal* goal = nullptr;  // kRangeIntoGoal
  double ray_bearing = 0.0;     // rad, robot frame: kRangeIntoGoal's ray
  double value = 0.0;           // rad or m: what was measured
  double sigma = 0.0;           // same unit: its standard deviation, > 0
  std::string label;            // "goal_yellow.left", "post_1.range": for reports
};

// The predicted value of a measurement at a pose, and its Jacobian with respect to
// (x, y, yaw) when `jacobian` is given. nullopt when it cannot be predicted (a goal ray that
// misses the goal, a point under the robot).
std::optional<double> Predict(const ScalarMeasurement& m, const Pose2& world_T_robot,
                              Eigen::RowVector3d* jacobian = nullptr);
// measured - predicted (bearings wrapped); nullopt as for Predict.
std::optional<double> Innovation(const ScalarMeasurement& m, const Pose2& world_T_robot,
                                 Eigen::RowVector3d* jacobian = nullptr);

// Range from `p_world` along the world direction `angle` to the first of a goal's three
// walls (inner faces); nullopt when the ray misses them.
std::optional<double> RayIntoGoal(const FieldGoal& goal, const Vec2& p_world, double angle);

struct MeasurementOptions {
  double edge_bearing_sigma = 0.6 * core::kPi / 180.0;  // rad: a goal post's edge in the panorama
  double post_bearing_sigma = 0.6 * core::kPi / 180.0;  // rad: a corner post's centre
  double min_range_sigma = 0.02;                   // m: floor under every range sigma
  bool use_goal_ranges = true;
  // The floor contacts next to a goal blob's edges: off, as they cost Case I more than they
  // give Case II on the rendered grid (docs/results/sun2004.md).
  bool use_goal_edge_ranges = false;
  bool use_post_ranges = true;
};

// The measurements of one frame. `post_identities[i]` names the map post that observation
// posts[i] is (nullptr: leave that observation out).
std::vector<ScalarMeasurement> MeasurementsOf(
    const Observations& observations, const FieldMap& map,
    const std::vector<const CornerPost*>& post_identities, const MeasurementOptions& options);

struct RefineOptions {
  int max_iterations = 20;
  double huber_k = 2.0;  // residuals beyond k sigma are down-weighted (robust to one bad blob)
  double tolerance = 1e-9;  // stop when the step is this small (m, rad)
};

struct RefineResult {
  Pose2 world_T_robot;
  Mat3 covariance = Mat3::Identity();  // of (x, y, yaw) from the final normal equations
  double rms_normalised = 0.0;  // sqrt(mean((innovation / sigma)^2)) at the solution
  int measurements = 0;
  bool converged = false;
};

// Gauss-Newton with Huber weights from `initial`. nullopt with fewer than 3 usable
// measurements or a singular system (the geometry does not fix the pose).
std::optional<RefineResult> RefinePose(const std::vector<ScalarMeasurement>& measurements,
                                       const Pose2& initial, const RefineOptions& options = {});

// sqrt(mean((innovation / sigma)^2)) of the measurements at a pose (unpredictable ones are
// counted as 10 sigma).
double NormalisedRms(const std::vector<ScalarMeasurement>& measurements,
                     const Pose2& world_T_robot);

}  // namespace omnisim::localization
