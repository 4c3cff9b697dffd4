#include "omnisim/localization/gamallo_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include <Eigen/Dense>

#include "omnisim/core/math.h"

namespace omnisim::localization {
namespace {

int ShareOf(double share, int count) {
  return static_cast<int>(std::floor(share * count + 1e-9));
}

// The best `keep` of `set`, best first; ties keep their order (the grid's, then the children's).
void KeepBest(std::vector<ScoredPose>* set, int keep) {
  // Sort keys: the merit, +infinity where it is undefined (no match ranks last), then the index.
  std::vector<std::pair<double, int>> keys(set->size());
  for (std::size_t i = 0; i < set->size(); ++i) {
    const std::optional<double> m = (*set)[i].merit();
    keys[i] = {m ? *m : std::numeric_limits<double>::infinity(), static_cast<int>(i)};
  }
  const int n = std::min<int>(keep, static_cast<int>(keys.size()));
  std::nth_element(keys.begin(), keys.begin() + n - 1, keys.end());
  std::sort(keys.begin(), keys.begin() + n);
  std::vector<ScoredPose> best;
  best.reserve(n);
  for (int i = 0; i < n; ++i) best.push_back((*set)[keys[i].second]);
  *set = std::move(best);
}

// Uniform in [-1, 1) from 53 random bits: the same numbers on every standard library.
double Symmetric(std::mt19937_64& rng) {
  return 2.0 * (static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0)) - 1.0;
}

}  // namespace

std::optional<core::ParamError> SearchOptions::Validate() const {
  using core::ParamError;
  if (!(grid_step > 0.0) || !std::isfinite(grid_step)) return ParamError{"grid_step", "must be > 0 (m)"};
  if (!(grid_heading_step_deg > 0.0 && grid_heading_step_deg <= 360.0)) {
    return ParamError{"grid_heading_step_deg", "must lie in (0, 360]"};
  }
  const double turns = 360.0 / grid_heading_step_deg;
  if (std::abs(turns - std::round(turns)) > 1e-9) return ParamError{"grid_heading_step_deg", "must divide 360"};
  if (particles < 1) return ParamError{"particles", "must be >= 1"};
  if (iterations < 0) return ParamError{"iterations", "must be >= 0"};
  if (!(best_share > 0.0 && best_share <= 1.0)) return ParamError{"best_share", "must lie in (0, 1]"};
  if (children_per_best < 0) return ParamError{"children_per_best", "must be >= 0"};
  if (!(rest_share >= 0.0 && rest_share <= 1.0)) return ParamError{"rest_share", "must lie in [0, 1]"};
  if (!(position_noise >= 0.0) || !std::isfinite(position_noise)) {
    return ParamError{"position_noise", "must be >= 0 (m)"};
  }
  if (!(heading_noise_deg >= 0.0 && heading_noise_deg <= 180.0)) {
    return ParamError{"heading_noise_deg", "must lie in [0, 180]"};
  }
  if (!(group_share > 0.0 && group_share <= 1.0)) return ParamError{"group_share", "must lie in (0, 1]"};
  if (!(group_link_m > 0.0) || !std::isfinite(group_link_m)) return ParamError{"group_link_m", "must be > 0"};
  if (!(group_link_deg > 0.0 && group_link_deg <= 180.0)) {
    return ParamError{"group_link_deg", "must lie in (0, 180]"};
  }
  if (!(second_group_min_share > 0.0 && second_group_min_share <= 0.5)) {
    return ParamError{"second_group_min_share", "must lie in (0, 0.5]"};
  }
  if (refine_iterations < 1) return ParamError{"refine_iterations", "must be >= 1"};
  if (!(tilt_prior_deg > 0.0 && tilt_prior_deg <= 10.0)) return ParamError{"tilt_prior_deg", "must lie in (0, 10]"};
  if (seed_detections < 0) return ParamError{"seed_detections", "must be >= 0"};
  return std::nullopt;
}

std::vector<int> GroupPoses(const std::vector<Pose2>& poses, double link_m, double link_rad) {
  const int n = static_cast<int>(poses.size());
  std::vector<int> group(n, -1);
  int groups = 0;
  for (int seed = 0; seed < n; ++seed) {
    if (group[seed] >= 0) continue;
    group[seed] = groups;
    std::vector<int> stack{seed};
    while (!stack.empty()) {
      const int a = stack.back();
      stack.pop_back();
      for (int b = 0; b < n; ++b) {
        if (group[b] >= 0) continue;
        if (PositionDistance(poses[a], poses[b]) <= link_m &&
            HeadingDistance(poses[a], poses[b]) <= link_rad) {
          group[b] = groups;
          stack.push_back(b);
        }
      }
    }
    ++groups;
  }
  return group;
}

GamalloSearch::GamalloSearch(const BeaconMap& map, const CeilingCameraSetup& setup,
                             const FreeSpace& area, MeritOptions merit, SearchOptions options)
    : evaluator_(map, setup, area, merit), area_(area), options_(options) {
  if (const auto error = options_.Validate()) {
    throw std::invalid_argument("SearchOptions: " + error->Message());
  }
  // The grid, centred in the free space's rectangle.
  const double step = options_.grid_step;
  const Vec2 span = area_.max - area_.min;
  const int nx = static_cast<int>(std::floor(span.x() / step + 1e-9)) + 1;
  const int ny = static_cast<int>(std::floor(span.y() / step + 1e-9)) + 1;
  const Vec2 origin = area_.min + 0.5 * (span - step * Vec2(nx - 1, ny - 1));
  const int headings = static_cast<int>(std::lround(360.0 / options_.grid_heading_step_deg));
  for (int k = 0; k < headings; ++k) {
    grid_headings_.push_back(WrapAngle(-core::kPi + (k + 1) * options_.grid_heading_step_deg * core::kDegToRad));
    grid_cos_.push_back(std::cos(grid_headings_.back()));
    grid_sin_.push_back(std::sin(grid_headings_.back()));
  }
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const Vec2 p = origin + step * Vec2(ix, iy);
      if (!area_.Contains(p)) continue;
      grid_positions_.push_back(p);
      for (double yaw : grid_headings_) grid_.push_back({p.x(), p.y(), yaw});
    }
  }
  if (grid_.empty()) throw std::invalid_argument("GamalloSearch: the free space holds no grid pose");
}

SearchResult GamalloSearch::Search(const std::vector<Vec2>& detected, std::uint64_t seed) {
  evaluator_.SetDetections(detected);
  std::mt19937_64 rng(seed);
  SearchResult result;
  auto evaluate = [&](const Pose2& pose) {
    ++result.evaluations;
    return ScoredPose{pose, evaluator_.Evaluate(pose)};
  };
  // 1. Initialized sample: the grid, one shared pass per position for its headings.
  std::vector<ScoredPose> set;
  set.reserve(grid_.size());
  std::vector<MeritTerms> terms(grid_headings_.size());
  for (const Vec2& p : grid_positions_) {
    evaluator_.EvaluateHeadings(p, grid_cos_.data(), grid_sin_.data(), static_cast<int>(grid_headings_.size()),
                                terms.data());
    for (std::size_t k = 0; k < grid_headings_.size(); ++k) {
      set.push_back({{p.x(), p.y(), grid_headings_[k]}, terms[k]});
    }
  }
  result.evaluations += static_cast<int>(grid_.size());
  result.grid_poses = static_cast<int>(grid_.size());
  if (options_.seed_detections > 0) {
    for (const Pose2& pose : SeedPoses(detected)) {
      set.push_back(evaluate(pose));
      ++result.seed_poses;
    }
  }
  KeepBest(&set, options_.particles);
  result.initial = set;
  // 2. Resample.
  const double heading_noise = options_.heading_noise_deg * core::kDegToRad;
  auto child_of = [&](const Pose2& parent) -> std::optional<Pose2> {
    for (int attempt = 0; attempt < 20; ++attempt) {
      const double dx = options_.position_noise * Symmetric(rng);
      const double dy = options_.position_noise * Symmetric(rng);
      const double dyaw = heading_noise * Symmetric(rng);
      const Pose2 child{parent.x + dx, parent.y + dy, WrapAngle(parent.yaw + dyaw)};
      if (area_.Contains(child.translation())) return child;
    }
    return std::nullopt;
  };
  for (int iteration = 0; iteration < options_.iterations; ++iteration) {
    const int n = static_cast<int>(set.size());
    const int best = std::max(1, ShareOf(options_.best_share, n));
    const int rest = ShareOf(options_.rest_share, n - best);
    std::vector<ScoredPose> next = set;
    for (int i = 0; i < best; ++i) {
      for (int c = 0; c < options_.children_per_best; ++c) {
        if (const auto child = child_of(set[i].world_T_robot)) next.push_back(evaluate(*child));
      }
    }
    for (int i = best; i < best + rest; ++i) {
      if (const auto child = child_of(set[i].world_T_robot)) next.push_back(evaluate(*child));
    }
    KeepBest(&next, options_.particles);
    set = std::move(next);
  }
  result.particles = set;
  result.best_unrefined = set.front();
  result.best = options_.refine ? Refine(set.front(), &result.tilt) : set.front();

  // Symmetry: group the top share.
  const int top = std::max(1, ShareOf(options_.group_share, static_cast<int>(set.size())));
  std::vector<Pose2> poses;
  for (int i = 0; i < top; ++i) poses.push_back(set[i].world_T_robot);
  const std::vector<int> group = GroupPoses(poses, options_.group_link_m,
                                            options_.group_link_deg * core::kDegToRad);
  const int groups = *std::max_element(group.begin(), group.end()) + 1;
  result.groups.resize(groups);
  for (int i = top - 1; i >= 0; --i) {  // best last, so that `best` ends as each group's best
    PoseGroup& g = result.groups[group[i]];
    g.best = set[i].world_T_robot;
    g.merit = set[i].merit();
    ++g.size;
  }
  std::stable_sort(result.groups.begin(), result.groups.end(),
                   [](const PoseGroup& a, const PoseGroup& b) { return a.size > b.size; });
  result.symmetric = groups >= 2 && result.groups[1].size >= options_.second_group_min_share * top;
  return result;
}

ScoredPose GamalloSearch::Polish(const Pose2& world_T_robot) const {
  const ScoredPose start{world_T_robot, evaluator_.Evaluate(world_T_robot)};
  if (!options_.refine) return start;
  Vec2 tilt;
  return Refine(start, &tilt);
}

std::vector<Pose2> GamalloSearch::SeedPoses(const std::vector<Vec2>& detected) const {
  const CeilingProjector& projector = evaluator_.projector();
  const CeilingCameraSetup& setup = projector.setup();
  // The detections nearest the image centre, as rays per metre of height (sensor frame).
  std::vector<int> order(detected.size());
  std::iota(order.begin(), order.end(), 0);
  const Vec2 centre = projector.centre();
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return (detected[a] - centre).squaredNorm() < (detected[b] - centre).squaredNorm();
  });
  struct Ray2 {
    Vec2 per_metre;   // horizontal offset per metre of height
    double slope;     // d|offset| / d(angle) per metre of height: 1 / cos^2(zenith)
  };
  std::vector<Ray2> rays;
  for (int k = 0; k < static_cast<int>(order.size()) && static_cast<int>(rays.size()) < options_.seed_detections; ++k) {
    const auto ray = setup.camera->Unproject(detected[order[k]]);
    if (!ray || !(ray->direction.z() > 0.0)) continue;
    rays.push_back({ray->direction.head<2>() / ray->direction.z(), 1.0 / std::pow(ray->direction.z(), 2)});
  }
  const double angle_error = 1.5 * core::kDegToRad;
  const BeaconMap& map = evaluator_.map();
  std::vector<double> dz(map.beacons.size());
  for (std::size_t i = 0; i < dz.size(); ++i) dz[i] = map.beacons[i].world_p.z() - projector.lens_height();
  std::vector<Pose2> seeds;
  for (std::size_t j = 0; j < rays.size(); ++j) {
    for (std::size_t k = j + 1; k < rays.size(); ++k) {
      for (std::size_t a = 0; a < dz.size(); ++a) {
        if (!(dz[a] > 0.0)) continue;
        const Vec2 oj = dz[a] * rays[j].per_metre;
        for (std::size_t b = 0; b < dz.size(); ++b) {
          if (b == a || !(dz[b] > 0.0)) continue;
          const Vec2 ok = dz[b] * rays[k].per_metre;
          const Vec2 sensor = ok - oj;
          const Vec2 world = map.beacons[b].world_p.head<2>() - map.beacons[a].world_p.head<2>();
          const double tolerance = 0.2 + angle_error * (dz[a] * rays[j].slope + dz[b] * rays[k].slope);
          if (std::abs(sensor.norm() - world.norm()) > tolerance || sensor.norm() < 1e-6) continue;
          const double yaw = std::atan2(world.y(), world.x()) - std::atan2(sensor.y(), sensor.x());
          const double c = std::cos(yaw), s = std::sin(yaw);
          const Vec2 lens = map.beacons[a].world_p.head<2>() - Vec2(c * oj.x() - s * oj.y(), s * oj.x() + c * oj.y());
          const Pose2 robot = setup.WorldTRobot({lens.x(), lens.y(), WrapAngle(yaw)});
          if (area_.Contains(robot.translation())) seeds.push_back(robot);
        }
      }
    }
  }
  return seeds;
}

namespace {

// The pixel of a beacon for the robot pose q = (x, y, yaw, roll, pitch): the base turned by
// yaw, then tilted by roll about its x and pitch about its y axis (the camera support's swing
// about the base), then the nominal mount; through the full camera model.
std::optional<Vec2> TiltedPixel(const CeilingCameraSetup& setup, const Eigen::Matrix<double, 5, 1>& q,
                                const Vec3& world_p) {
  Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
  world_T_base.translation() = Vec3(q[0], q[1], 0.0);
  world_T_base.linear() = (Eigen::AngleAxisd(q[2], Vec3::UnitZ()) * Eigen::AngleAxisd(q[3], Vec3::UnitX()) *
                           Eigen::AngleAxisd(q[4], Vec3::UnitY()))
                              .toRotationMatrix();
  const Vec3 p_sensor = (world_T_base * setup.robot_T_sensor).inverse() * world_p;
  if (!(p_sensor.z() > 0.0)) return std::nullopt;
  return setup.camera->Project(p_sensor);
}

}  // namespace

ScoredPose GamalloSearch::Refine(const ScoredPose& start, Vec2* tilt) const {
  *tilt = Vec2::Zero();
  if (start.terms.matched < 3) return start;
  const CeilingCameraSetup& setup = evaluator_.projector().setup();
  const BeaconMap& map = evaluator_.map();
  const auto matches = evaluator_.Matches(start.world_T_robot);
  const int params = options_.refine_tilt ? 5 : 3;
  using Vec5 = Eigen::Matrix<double, 5, 1>;
  using Mat5 = Eigen::Matrix<double, 5, 5>;
  Vec5 q;
  q << start.world_T_robot.x, start.world_T_robot.y, start.world_T_robot.yaw, 0.0, 0.0;
  // The tilt's prior, in the residuals' units: 1 px of image noise against tilt_prior_deg.
  const double prior = 1.0 / std::pow(options_.tilt_prior_deg * core::kDegToRad, 2);
  auto cost = [&](const Vec5& x, Mat5* JtJ, Vec5* Jtr) {
    double sum = 0.0;
    if (JtJ) {
      JtJ->setZero();
      Jtr->setZero();
    }
    const double h[5] = {1e-5, 1e-5, 1e-6, 1e-6, 1e-6};
    for (const auto& [j, b] : matches) {
      const Vec3& world_p = map.beacons[b].world_p;
      const auto base = TiltedPixel(setup, x, world_p);
      if (!base) return std::numeric_limits<double>::infinity();
      const Vec2 r = evaluator_.Detection(j) - *base;
      sum += r.squaredNorm();
      if (!JtJ) continue;
      Eigen::Matrix<double, 2, 5> J = Eigen::Matrix<double, 2, 5>::Zero();
      for (int k = 0; k < params; ++k) {
        Vec5 moved_q = x;
        moved_q[k] += h[k];
        const auto moved = TiltedPixel(setup, moved_q, world_p);
        if (!moved) return std::numeric_limits<double>::infinity();
        J.col(k) = (*moved - *base) / h[k];
      }
      *JtJ += J.transpose() * J;
      *Jtr += J.transpose() * r;
    }
    sum += prior * (x[3] * x[3] + x[4] * x[4]);
    if (JtJ) {
      for (int k = 3; k < params; ++k) {
        (*JtJ)(k, k) += prior;
        (*Jtr)[k] -= prior * x[k];
      }
    }
    return sum;
  };
  double current = cost(q, nullptr, nullptr);
  const double initial = current;
  // Levenberg-Marquardt: Gauss-Newton steps, damped until they lower the cost.
  double damping = 1e-3;
  for (int iteration = 0; iteration < options_.refine_iterations; ++iteration) {
    Mat5 JtJ;
    Vec5 Jtr;
    if (!std::isfinite(cost(q, &JtJ, &Jtr))) break;
    for (int k = params; k < 5; ++k) JtJ(k, k) = 1.0;  // unused parameters stay at 0
    bool improved = false;
    Vec5 step = Vec5::Zero();
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Mat5 A = JtJ;
      for (int k = 0; k < 5; ++k) A(k, k) *= 1.0 + damping;
      step = A.ldlt().solve(Jtr);
      if (!step.allFinite()) break;
      const double c = cost(q + step, nullptr, nullptr);
      if (c < current) {
        q += step;
        current = c;
        damping = std::max(1e-6, damping * 0.1);
        improved = true;
      } else {
        damping *= 10.0;
      }
    }
    if (!improved || step.head<2>().norm() < 1e-6) break;
  }
  const Pose2 pose{q[0], q[1], WrapAngle(q[2])};
  // Kept when it explains the same matches better and stays in the free space, near the start.
  if (!(current < initial) || !area_.Contains(pose.translation()) ||
      PositionDistance(pose, start.world_T_robot) > options_.position_noise + 0.5) {
    return start;
  }
  *tilt = Vec2(q[3], q[4]);
  return ScoredPose{pose, evaluator_.Evaluate(pose)};
}

}  // namespace omnisim::localization
