// What perception hands to localization, once per frame: the landmarks seen, with their
// bearings and (where measured) ranges, and the odometry of the same instant.
//
// Robot frame: x ahead, y to the left; a bearing is the counter-clockwise angle from +x, in
// (-pi, pi]. A range is a ground distance (m) from the robot's vertical axis to the landmark's
// visible bottom, the floor contact point the camera sees, along the stated bearing; a
// corner post's range is to its surface, not its axis. Each range carries its standard
// deviation, which perception derives from its distance calibration (it grows quickly with
// distance for an omnidirectional camera).
//
// These types belong to localization so that vision produces them and localization never
// depends on vision (or OpenCV).
#pragma once

#include <optional>
#include <vector>

#include "omnisim/localization/field_map.h"
#include "omnisim/localization/pose.h"

namespace omnisim::localization {

// The shape of a landmark's colour blob in the cylindrical panorama (Sun et al. Sec. 2.3).
struct BlobShape {
  int area_px = 0;          // pixels
  double k = 0.0;           // area ratio A / (bounding-box width x height), (0, 1]
  double e = 0.0;           // eigen-area r (theta_r - theta_l) / 180, r = bottom in rows
  // Where the area centroid lies between the blob's edges: -1 at the clockwise edge, +1 at
  // the counter-clockwise edge, 0 in the middle. The nearer post of a goal seen obliquely looks
  // taller, so the centroid leans towards it (the paper's Type I / Type II).
  double centroid_lean = 0.0;
};

struct GoalObservation {
  GoalColour colour = GoalColour::kYellow;
  double bearing_cw = 0.0;        // rad: the clockwise edge, the goal's right post
  double bearing_ccw = 0.0;       // rad: the counter-clockwise edge, its left post
  bool cw_edge_occluded = false;  // an edge next to an occluder (robot) is not the post's
  bool ccw_edge_occluded = false;
  double bearing_centroid = 0.0;       // rad: the blob's area centroid
  // m: the blob's bottom (its floor contact) along range_bearing, the centroid's column or,
  // where a robot stands in front of the goal's bottom there, the nearest column that shows
  // the floor contact; absent when none does.
  std::optional<double> range_centre;
  double range_bearing = 0.0;          // rad
  double range_centre_sigma = 0.0;     // m
  std::optional<double> range_min;     // m: the blob's nearest floor contact
  double range_min_sigma = 0.0;        // m
  // m: the floor contact next to the clockwise and the counter-clockwise edge (the lowest of
  // the three columns inside each edge, seen at range_cw_bearing, range_ccw_bearing); the
  // nearer post's is the shorter.
  std::optional<double> range_cw, range_ccw;
  double range_cw_sigma = 0.0, range_ccw_sigma = 0.0;      // m
  double range_cw_bearing = 0.0, range_ccw_bearing = 0.0;  // rad
  BlobShape shape;

  double subtended() const;  // rad: bearing_ccw - bearing_cw, wrapped into [0, 2 pi)
};

struct PostObservation {
  GoalColour side = GoalColour::kYellow;  // colour of the bottom band
  // False when the side cannot be told: only two bands seen and the lower one's bottom hidden
  // (by a robot in front), so it may be the middle band. Any post may then be this one.
  bool side_known = true;
  double bearing = 0.0;                   // rad: the post's axis
  std::optional<double> range;            // m: to the post's surface
  double range_sigma = 0.0;               // m
  BlobShape shape;
};

struct BallObservation {
  double bearing = 0.0;      // rad
  double range = 0.0;        // m: ground distance to the ball's centre
  double range_sigma = 0.0;  // m
  BlobShape shape;
  bool split_at_seam = false;  // the panorama cut the ball in two and it was merged back
};

// Anything dark and big enough to be a robot; not a landmark. Bearings of its two edges.
struct ObstacleObservation {
  double bearing_cw = 0.0;       // rad
  double bearing_ccw = 0.0;      // rad
  std::optional<double> range;   // m: its bottom at the blob's centre
};

struct Observations {
  double time = 0.0;  // s
  std::vector<GoalObservation> goals;  // at most one per colour
  std::vector<PostObservation> posts;
  std::optional<BallObservation> ball;
  std::vector<ObstacleObservation> obstacles;

  const GoalObservation* Goal(GoalColour colour) const;  // nullptr when not seen
};

// The odometry at the frame's instant: the cumulative pose in the odometry frame (the robot's
// start pose). Estimators use the motion between consecutive readings, so the odometry frame
// itself never matters.
struct OdometryReading {
  double time = 0.0;  // s
  Pose2 odom_T_robot;
};

}  // namespace omnisim::localization
