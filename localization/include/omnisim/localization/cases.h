// Sun, Cao and Hong (2004), Sec. 3.2: the pose of the robot from the landmarks of one frame,
// in four cases by what is visible. docs/sun2004_method.md derives every formula and draws
// the figures; the paper's OCR garbles them, so the geometry there is ours where it had to be.
//
//   Case I   both goals: the triangle robot-goal-goal from the two goal ranges and the known
//            distance between the goals (law of cosines), the side of the goal-goal line from
//            the order of the bearings, the heading from the bearings (paper Fig. 9).
//   Case II  one goal: the goal's posts are seen an angle gamma apart, so the robot lies on the
//            circle through both posts with inscribed angle gamma; the range to the nearer post
//            cuts it in two candidate poses, mirror images across the goal's axis, and the
//            blob's shape type (which post looks taller) picks one (paper Figs. 10, 11).
//   Case III a goal and a corner post: three known points seen at three bearings fix the pose
//            without any range (the intersection of two inscribed-angle circles).
//   Case IV  no landmark: the last pose moved on by the odometry, with the time since the
//            last fix (the filter of pose_filter.h does better).
#pragma once

#include <optional>

#include "omnisim/localization/field_map.h"
#include "omnisim/localization/observation.h"
#include "omnisim/localization/pose.h"

namespace omnisim::localization {

enum class LocalizationCase { kNone = 0, kI = 1, kII = 2, kIII = 3, kIV = 4 };

const char* CaseName(LocalizationCase which);  // "none", "I", "II", "III", "IV"

struct CaseEstimate {
  LocalizationCase which = LocalizationCase::kNone;  // kNone: no estimate (nothing seen yet)
  Pose2 world_T_robot;
  Mat3 covariance = Mat3::Identity();  // approximate, of (x, y, yaw): m^2, rad^2
  double time = 0.0;                   // s
  double time_since_fix = 0.0;         // s since the last Case I-III estimate; 0 for those
  bool refined = false;                // least squares over every measurement of the frame
  double rms_normalised = 0.0;         // consistency of the frame's measurements at the pose

  bool valid() const { return which != LocalizationCase::kNone; }
};

// Centre of the circle through a and b on which b is seen `angle` (rad, in (-pi, pi), not 0)
// counter-clockwise of a: the locus of a robot that measures that bearing difference.
Vec2 InscribedCircleCentre(const Vec2& a, const Vec2& b, double angle);

// Case I (paper Sec. 3.2.1). Uses each goal's range_centre and bearing_centroid, taken to
// refer to the goal's back centre; nullopt without both ranges or for a degenerate triangle.
std::optional<Pose2> SolveCaseI(const GoalObservation& yellow, const GoalObservation& blue,
                                const FieldMap& map);

// Case II (paper Sec. 3.2.2): the two candidates. Type I: the left (counter-clockwise) post is
// the nearer one, at range_min; Type II: the right post is. A candidate is absent when its
// construction has no solution on the field side of the goal line.
struct CaseIICandidates {
  std::optional<Pose2> type_i;
  std::optional<Pose2> type_ii;
};
CaseIICandidates SolveCaseIICandidates(const GoalObservation& goal, const FieldMap& map);
// The candidate the blob's shape picks: Type I when the centroid leans counter-clockwise
// (shape.centroid_lean > 0), as the nearer post looks taller. Falls back to the other one.
std::optional<Pose2> SolveCaseII(const GoalObservation& goal, const FieldMap& map);
// Beyond the paper: the candidate whose nearer post is the edge with the shorter floor-contact
// range (range_cw, range_ccw), which the floor geometry gives directly; the shape type when an
// edge range is missing or the two agree within their standard deviations.
std::optional<Pose2> SolveCaseIIByEdgeRanges(const GoalObservation& goal, const FieldMap& map);

// The pose from three known points seen at three bearings (rad, robot frame): the second
// intersection of two inscribed-angle circles through a shared point, the best-conditioned
// of the three choices. nullopt when the robot and the points are (nearly) on one circle.
std::optional<Pose2> ResectThreeBearings(const Vec2 points_world[3], const double bearings[3]);

// Case III (paper Sec. 3.2.3): a goal's two posts and a corner post, by resection; `post` is
// the map's post the observation is taken to be.
std::optional<Pose2> SolveCaseIII(const GoalObservation& goal, const PostObservation& seen,
                                  const CornerPost& post, const FieldMap& map);

}  // namespace omnisim::localization
