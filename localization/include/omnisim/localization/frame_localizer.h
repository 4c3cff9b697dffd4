// The paper's frame-by-frame localization (Sun et al. Sec. 3.2): each frame picks its case by
// what is visible and computes the pose from that frame alone; with no landmark it moves the
// last pose on by the odometry (Case IV).
//
// Per frame, in order:  both goals -> Case I;  one goal and a corner post -> Case III;
// one goal -> Case II;  otherwise -> Case IV. A case whose solution fails or lies outside the
// field (the landmarks' rectangle plus a margin) falls through to the next one. Case I without
// both goal ranges resects the pose from three of the goals' four post bearings.
//
// With `refine` on (beyond the paper), every case's closed-form pose seeds a robust least-
// squares fit over all the frame's measurements (measurement.h): every goal edge, corner post
// and range, each weighted by its standard deviation.
#pragma once

#include <optional>

#include "omnisim/localization/cases.h"
#include "omnisim/localization/field_map.h"
#include "omnisim/localization/measurement.h"
#include "omnisim/localization/observation.h"

namespace omnisim::localization {

struct FrameLocalizerOptions {
  bool refine = false;         // false: the paper's closed forms only
  double field_margin = 0.5;   // m around the landmarks' rectangle
  MeasurementOptions measurement;
  RefineOptions refine_options;
};

class FrameLocalizer {
 public:
  // Throws std::invalid_argument when the map is not valid (FieldMap::Validate).
  explicit FrameLocalizer(FieldMap map, FrameLocalizerOptions options = {});

  // One frame: the case estimate from the observations, or Case IV from the last estimate and
  // the odometry since. Before the first fix the estimate is kNone.
  CaseEstimate Step(const Observations& observations, const OdometryReading& odometry);

  // Cases I-III from one frame alone, without state (nullopt: none applies).
  std::optional<CaseEstimate> Solve(const Observations& observations) const;

  // The map posts an observation may be: those on its side (all when its side is unknown).
  std::vector<const CornerPost*> CandidatesFor(const PostObservation& seen) const;
  // For each post observation, the candidate whose bearing from `world_T_robot` is closest
  // to the observed one.
  std::vector<const CornerPost*> IdentifyPosts(const Observations& observations,
                                               const Pose2& world_T_robot) const;

  const FieldMap& map() const { return map_; }
  const FrameLocalizerOptions& options() const { return options_; }

 private:
  std::optional<CaseEstimate> Finish(LocalizationCase which, const Pose2& pose,
                                     const Observations& observations) const;
  std::optional<CaseEstimate> SolveCaseIIIBest(const Observations& observations,
                                               const GoalObservation& goal) const;

  FieldMap map_;
  FrameLocalizerOptions options_;
  CaseEstimate last_;
  double last_fix_time_ = 0.0;
  std::optional<OdometryReading> last_odometry_;
};

}  // namespace omnisim::localization
