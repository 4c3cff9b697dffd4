#include "omnisim/localization/measurement.h"

#include <cmath>

#include <Eigen/Dense>

namespace omnisim::localization {
namespace {

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Distance along the ray o + s d (s > 0) to the segment a-b, if it hits it.
std::optional<double> RaySegment(const Vec2& o, const Vec2& d, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double denom = Cross(d, e);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double s = Cross(a - o, e) / denom;
  const double t = Cross(a - o, d) / denom;
  if (s <= 0.0 || t < 0.0 || t > 1.0) return std::nullopt;
  return s;
}

std::optional<double> PredictRaw(const ScalarMeasurement& m, const Pose2& pose) {
  switch (m.kind) {
    case ScalarMeasurement::Kind::kBearingToPoint: {
      const Vec2 d = m.point - pose.translation();
      if (d.squaredNorm() < 1e-12) return std::nullopt;
      return WrapAngle(std::atan2(d.y(), d.x()) - pose.yaw);
    }
    case ScalarMeasurement::Kind::kRangeToPoint:
      return (m.point - pose.translation()).norm() - m.surface_offset;
    case ScalarMeasurement::Kind::kRangeIntoGoal:
      return RayIntoGoal(*m.goal, pose.translation(), pose.yaw + m.ray_bearing);
  }
  return std::nullopt;
}

bool IsBearing(const ScalarMeasurement& m) {
  return m.kind == ScalarMeasurement::Kind::kBearingToPoint;
}

}  // namespace

std::optional<double> RayIntoGoal(const FieldGoal& goal, const Vec2& p_world, double angle) {
  const Vec2 d(std::cos(angle), std::sin(angle));
  std::optional<double> best;
  const Vec2 walls[3][2] = {{goal.LeftPost(), goal.BackLeft()},
                            {goal.BackLeft(), goal.BackRight()},
                            {goal.RightPost(), goal.BackRight()}};
  for (const auto& wall : walls) {
    const auto s = RaySegment(p_world, d, wall[0], wall[1]);
    if (s && (!best || *s < *best)) best = s;
  }
  return best;
}

std::optional<double> Predict(const ScalarMeasurement& m, const Pose2& world_T_robot,
                              Eigen::RowVector3d* jacobian) {
  const auto value = PredictRaw(m, world_T_robot);
  if (!value || !jacobian) return value;
  const Vec2 d = m.point - world_T_robot.translation();
  switch (m.kind) {
    case ScalarMeasurement::Kind::kBearingToPoint: {
      const double r2 = d.squaredNorm();
      *jacobian << d.y() / r2, -d.x() / r2, -1.0;
      break;
    }
    case ScalarMeasurement::Kind::kRangeToPoint: {
      const double r = d.norm();
      *jacobian << -d.x() / r, -d.y() / r, 0.0;
      break;
    }
    case ScalarMeasurement::Kind::kRangeIntoGoal: {
      // Piecewise smooth (three walls): central differences.
      const double h = 1e-6;
      for (int i = 0; i < 3; ++i) {
        Vec3 plus = world_T_robot.vector(), minus = world_T_robot.vector();
        plus[i] += h;
        minus[i] -= h;
        const auto vp = PredictRaw(m, Pose2{plus.x(), plus.y(), plus.z()});
        const auto vm = PredictRaw(m, Pose2{minus.x(), minus.y(), minus.z()});
        (*jacobian)[i] = (vp && vm) ? (*vp - *vm) / (2.0 * h) : 0.0;
      }
      break;
    }
  }
  return value;
}

std::optional<double> Innovation(const ScalarMeasurement& m, const Pose2& world_T_robot,
                                 Eigen::RowVector3d* jacobian) {
  const auto predicted = Predict(m, world_T_robot, jacobian);
  if (!predicted) return std::nullopt;
  const double diff = m.value - *predicted;
  return IsBearing(m) ? WrapAngle(diff) : diff;
}

std::vector<ScalarMeasurement> MeasurementsOf(
    const Observations& observations, const FieldMap& map,
    const std::vector<const CornerPost*>& post_identities, const MeasurementOptions& options) {
  std::vector<ScalarMeasurement> out;
  auto bearing = [&](const Vec2& point, double value, double sigma, std::string label) {
    ScalarMeasurement m;
    m.kind = ScalarMeasurement::Kind::kBearingToPoint;
    m.point = point;
    m.value = value;
    m.sigma = sigma;
    m.label = std::move(label);
    out.push_back(m);
  };
  for (const GoalObservation& g : observations.goals) {
    const FieldGoal* goal = map.Goal(g.colour);
    if (!goal) continue;
    if (!g.ccw_edge_occluded) {
      bearing(goal->LeftPost(), g.bearing_ccw, options.edge_bearing_sigma, goal->name + ".left");
    }
    if (!g.cw_edge_occluded) {
      bearing(goal->RightPost(), g.bearing_cw, options.edge_bearing_sigma, goal->name + ".right");
    }
    auto into_goal = [&](double ray_bearing, double value, double sigma, std::string label) {
      ScalarMeasurement m;
      m.kind = ScalarMeasurement::Kind::kRangeIntoGoal;
      m.goal = goal;
      m.ray_bearing = ray_bearing;
      m.value = value;
      m.sigma = std::max(sigma, options.min_range_sigma);
      m.label = std::move(label);
      out.push_back(m);
    };
    if (options.use_goal_ranges && g.range_centre) {
      into_goal(g.range_bearing, *g.range_centre, g.range_centre_sigma, goal->name + ".range");
    }
    if (options.use_goal_edge_ranges && g.range_cw && !g.cw_edge_occluded) {
      into_goal(g.range_cw_bearing, *g.range_cw, g.range_cw_sigma, goal->name + ".range_right");
    }
    if (options.use_goal_edge_ranges && g.range_ccw && !g.ccw_edge_occluded) {
      into_goal(g.range_ccw_bearing, *g.range_ccw, g.range_ccw_sigma, goal->name + ".range_left");
    }
  }
  for (std::size_t i = 0; i < observations.posts.size() && i < post_identities.size(); ++i) {
    const CornerPost* post = post_identities[i];
    if (!post) continue;
    const PostObservation& p = observations.posts[i];
    bearing(post->position, p.bearing, options.post_bearing_sigma, post->name + ".bearing");
    if (options.use_post_ranges && p.range) {
      ScalarMeasurement m;
      m.kind = ScalarMeasurement::Kind::kRangeToPoint;
      m.point = post->position;
      m.surface_offset = post->radius;
      m.value = *p.range;
      m.sigma = std::max(p.range_sigma, options.min_range_sigma);
      m.label = post->name + ".range";
      out.push_back(m);
    }
  }
  return out;
}

double NormalisedRms(const std::vector<ScalarMeasurement>& measurements,
                     const Pose2& world_T_robot) {
  if (measurements.empty()) return 0.0;
  double sum = 0.0;
  for (const ScalarMeasurement& m : measurements) {
    const auto v = Innovation(m, world_T_robot);
    const double z = v ? *v / m.sigma : 10.0;
    sum += z * z;
  }
  return std::sqrt(sum / static_cast<double>(measurements.size()));
}

std::optional<RefineResult> RefinePose(const std::vector<ScalarMeasurement>& measurements,
                                       const Pose2& initial, const RefineOptions& options) {
  if (measurements.size() < 3) return std::nullopt;
  Pose2 pose = initial;
  RefineResult result;
  Mat3 normal = Mat3::Zero();
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    normal.setZero();
    Vec3 rhs = Vec3::Zero();
    int used = 0;
    for (const ScalarMeasurement& m : measurements) {
      Eigen::RowVector3d jac;
      const auto v = Innovation(m, pose, &jac);
      if (!v) continue;
      const double z = std::abs(*v) / m.sigma;
      const double huber = z <= options.huber_k ? 1.0 : options.huber_k / z;
      const double w = huber / (m.sigma * m.sigma);
      normal += w * jac.transpose() * jac;
      rhs += w * jac.transpose() * (*v);
      ++used;
    }
    if (used < 3) return std::nullopt;
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(normal);
    if (!(eig.eigenvalues()(0) > 1e-9 * eig.eigenvalues()(2))) return std::nullopt;
    const Vec3 step = normal.ldlt().solve(rhs);
    // Keep each step in the region where the linearisation holds.
    double scale = 1.0;
    if (step.head<2>().norm() > 2.0) scale = std::min(scale, 2.0 / step.head<2>().norm());
    if (std::abs(step.z()) > 0.5) scale = std::min(scale, 0.5 / std::abs(step.z()));
    pose = Pose2::FromVector(pose.vector() + scale * step);
    result.measurements = used;
    if (scale == 1.0 && step.norm() < options.tolerance) {
      result.converged = true;
      break;
    }
  }
  if (!pose.translation().allFinite()) return std::nullopt;
  result.world_T_robot = pose;
  result.covariance = normal.inverse();
  result.rms_normalised = NormalisedRms(measurements, pose);
  if (!result.converged) {
    // Gauss-Newton near the optimum converges quadratically; a long tail means a flat valley.
    result.converged = result.rms_normalised < 10.0;
  }
  return result;
}

}  // namespace omnisim::localization
