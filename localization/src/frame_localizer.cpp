#include "omnisim/localization/frame_localizer.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "omnisim/core/math.h"

namespace omnisim::localization {

FrameLocalizer::FrameLocalizer(FieldMap map, FrameLocalizerOptions options)
    : map_(std::move(map)), options_(options) {
  if (const auto error = map_.Validate()) throw std::invalid_argument("FieldMap: " + error->Message());
}

std::vector<const CornerPost*> FrameLocalizer::CandidatesFor(const PostObservation& seen) const {
  if (seen.side_known) return map_.PostsOnSide(seen.side);
  std::vector<const CornerPost*> all;
  for (const CornerPost& p : map_.posts) all.push_back(&p);
  return all;
}

std::vector<const CornerPost*> FrameLocalizer::IdentifyPosts(const Observations& observations,
                                                             const Pose2& world_T_robot) const {
  std::vector<const CornerPost*> out;
  for (const PostObservation& seen : observations.posts) {
    const CornerPost* best = nullptr;
    double best_error = core::kPi;
    for (const CornerPost* post : CandidatesFor(seen)) {
      const Vec2 d = post->position - world_T_robot.translation();
      const double error =
          std::abs(WrapAngle(std::atan2(d.y(), d.x()) - world_T_robot.yaw - seen.bearing));
      if (error < best_error) {
        best_error = error;
        best = post;
      }
    }
    out.push_back(best);
  }
  return out;
}

// Plausibility, the optional refinement, and the covariance of a closed-form pose.
std::optional<CaseEstimate> FrameLocalizer::Finish(LocalizationCase which, const Pose2& pose,
                                                   const Observations& observations) const {
  if (!pose.translation().allFinite() || !std::isfinite(pose.yaw)) return std::nullopt;
  if (!map_.Contains(pose.translation(), options_.field_margin)) return std::nullopt;
  CaseEstimate estimate;
  estimate.which = which;
  estimate.world_T_robot = pose;
  estimate.time = observations.time;
  auto measurements =
      MeasurementsOf(observations, map_, IdentifyPosts(observations, pose), options_.measurement);
  if (options_.refine) {
    if (auto refined = RefinePose(measurements, pose, options_.refine_options)) {
      if (map_.Contains(refined->world_T_robot.translation(), options_.field_margin)) {
        estimate.world_T_robot = refined->world_T_robot;
        estimate.refined = true;
        // Posts are identified again at the refined pose.
        measurements = MeasurementsOf(observations, map_,
                                      IdentifyPosts(observations, estimate.world_T_robot),
                                      options_.measurement);
      }
    }
  }
  // Covariance from the measurement Jacobians at the pose (a closed form's own errors
  // propagate the same way to first order); a diffuse one where they do not fix the pose.
  Mat3 normal = Mat3::Zero();
  for (const ScalarMeasurement& m : measurements) {
    Eigen::RowVector3d jac;
    if (Predict(m, estimate.world_T_robot, &jac)) {
      normal += jac.transpose() * jac / (m.sigma * m.sigma);
    }
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(normal);
  if (eig.eigenvalues()(0) > 1e-9 * std::max(1.0, eig.eigenvalues()(2))) {
    estimate.covariance = normal.inverse();
  } else {
    estimate.covariance = Vec3(4.0, 4.0, 1.0).asDiagonal();
  }
  estimate.rms_normalised = NormalisedRms(measurements, estimate.world_T_robot);
  return estimate;
}

std::optional<CaseEstimate> FrameLocalizer::SolveCaseIIIBest(const Observations& observations,
                                                             const GoalObservation& goal) const {
  std::optional<CaseEstimate> best;
  for (const PostObservation& seen : observations.posts) {
    for (const CornerPost* post : CandidatesFor(seen)) {
      const auto pose = SolveCaseIII(goal, seen, *post, map_);
      if (!pose) continue;
      auto estimate = Finish(LocalizationCase::kIII, *pose, observations);
      if (estimate && (!best || estimate->rms_normalised < best->rms_normalised)) {
        best = estimate;
      }
    }
  }
  return best;
}

std::optional<CaseEstimate> FrameLocalizer::Solve(const Observations& observations) const {
  const GoalObservation* yellow = observations.Goal(GoalColour::kYellow);
  const GoalObservation* blue = observations.Goal(GoalColour::kBlue);
  if (yellow && blue) {
    if (const auto pose = SolveCaseI(*yellow, *blue, map_)) {
      if (auto estimate = Finish(LocalizationCase::kI, *pose, observations)) return estimate;
    }
  }
  if (yellow && blue && (!yellow->range_centre || !blue->range_centre)) {
    // Without both ranges (a robot hides a goal's bottom): both goals' posts seen at their
    // bearings still fix the pose, by resection from three of the four.
    std::vector<Vec2> points;
    std::vector<double> bearings;
    for (const GoalObservation* g : {yellow, blue}) {
      const FieldGoal* goal = map_.Goal(g->colour);
      if (!g->ccw_edge_occluded) {
        points.push_back(goal->LeftPost());
        bearings.push_back(g->bearing_ccw);
      }
      if (!g->cw_edge_occluded) {
        points.push_back(goal->RightPost());
        bearings.push_back(g->bearing_cw);
      }
    }
    std::optional<CaseEstimate> best;
    for (std::size_t skip = 0; points.size() >= 3 && skip < points.size(); ++skip) {
      Vec2 p[3];
      double b[3];
      int k = 0;
      for (std::size_t i = 0; i < points.size() && k < 3; ++i) {
        if (i == skip && points.size() > 3) continue;
        p[k] = points[i];
        b[k++] = bearings[i];
      }
      const auto pose = ResectThreeBearings(p, b);
      if (!pose) continue;
      auto estimate = Finish(LocalizationCase::kI, *pose, observations);
      if (estimate && (!best || estimate->rms_normalised < best->rms_normalised)) best = estimate;
      if (points.size() == 3) break;
    }
    if (best) return best;
  }
  // One goal (or both, when Case I failed): the better-conditioned goal first, the wider one.
  std::vector<const GoalObservation*> goals;
  for (const GoalObservation* g : {yellow, blue}) {
    if (g) goals.push_back(g);
  }
  if (goals.size() == 2 && goals[1]->subtended() > goals[0]->subtended()) {
    std::swap(goals[0], goals[1]);
  }
  for (const GoalObservation* g : goals) {
    if (auto estimate = SolveCaseIIIBest(observations, *g)) return estimate;
  }
  for (const GoalObservation* g : goals) {
    // The paper picks the candidate by the blob's shape type; refined, by the edge ranges.
    const auto pose = options_.refine ? SolveCaseIIByEdgeRanges(*g, map_) : SolveCaseII(*g, map_);
    if (pose) {
      if (auto estimate = Finish(LocalizationCase::kII, *pose, observations)) return estimate;
    }
  }
  return std::nullopt;
}

CaseEstimate FrameLocalizer::Step(const Observations& observations,
                                  const OdometryReading& odometry) {
  const std::optional<OdometryReading> previous = last_odometry_;
  last_odometry_ = odometry;
  if (auto fix = Solve(observations)) {
    last_ = *fix;
    last_fix_time_ = observations.time;
    return last_;
  }
  if (!last_.valid()) {
    CaseEstimate none;
    none.time = observations.time;
    return none;
  }
  // Case IV: dead reckoning from the last estimate.
  if (previous) {
    last_.world_T_robot =
        last_.world_T_robot * Between(previous->odom_T_robot, odometry.odom_T_robot);
  }
  last_.which = LocalizationCase::kIV;
  last_.time = observations.time;
  last_.time_since_fix = observations.time - last_fix_time_;
  last_.refined = false;
  last_.rms_normalised = 0.0;
  return last_;
}

}  // namespace omnisim::localization
